/*
 * blend.c: the polyfocal blend of eqs. (7)-(8),
 * P' = P + sum_i c_i Delta_i with c_i = r_i^-2 / sum_j r_j^-2,
 * over all foci, including those whose area of influence misses P.
 */
#include "fl_internal.h"

#include <math.h>

void fl_blend_point(const fl_model *model, double *x, double *y)
{
    const double px = *x, py = *y;
    if (!fl_frame_contains_strictly(&model->frame, px, py))
        return;

    /* The weights are kept relative to the smallest r^2 seen so far, so
     * that r^-2 cannot overflow however close P is to a focus. */
    double best = INFINITY, sw = 0.0, sx = 0.0, sy = 0.0;
    for (size_t i = 0; i < model->n_foci; i++) {
        const fl_focus *f = &model->foci[i];
        double r2;
        const fl_vec delta =
            f->kind == FL_FOCUS_POINT
                ? fl_focus_point_eval(f, &model->frame, px, py, &r2)
                : fl_focus_line_eval(f, &model->frame, px, py, &r2);
        if (r2 == 0.0)
            return; /* P lies on focus i: P' = P + Delta_i = P */
        if (r2 < best) {
            const double rescale = r2 / best; /* 0 for the first focus */
            sw *= rescale;
            sx *= rescale;
            sy *= rescale;
            best = r2;
        }
        const double w = best / r2;
        sw += w;
        sx += w * delta.x;
        sy += w * delta.y;
    }
    if (sw > 0.0) {
        *x = px + sx / sw;
        *y = py + sy / sw;
    }
}

static double *at(double *base, size_t stride, size_t i)
{
    return (double *)(void *)((char *)base + i * stride);
}

fl_status fl_warp_xy(const fl_model *model, double *x, size_t x_stride,
                     double *y, size_t y_stride, size_t n,
                     size_t *n_non_finite, fl_error *err)
{
    if (n_non_finite)
        *n_non_finite = 0;
    if (!model || ((!x || !y) && n > 0))
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "fl_warp_xy: NULL model or coordinate array");
    size_t bad = 0;
    for (size_t i = 0; i < n; i++) {
        double *px = at(x, x_stride, i), *py = at(y, y_stride, i);
        if (!isfinite(*px) || !isfinite(*py)) {
            bad++;
            continue;
        }
        fl_blend_point(model, px, py);
    }
    if (n_non_finite)
        *n_non_finite = bad;
    return FL_OK;
}
