/*
 * blend.c: the polyfocal blend of eqs. (7)-(8),
 * P' = P + sum_i c_i Delta_i with c_i = r_i^-2 / sum_j r_j^-2,
 * over all foci, including those whose area of influence misses P.
 */
#include "fl_flow.h"

#include <math.h>

void fl_blend_foci(const fl_frame *frame, const fl_focus *foci, size_t n,
                   double *x, double *y)
{
    const double px = *x, py = *y;
    if (!fl_frame_contains_strictly(frame, px, py))
        return;

    /* The weights are kept relative to the smallest r^2 seen so far, so
     * that r^-2 cannot overflow however close P is to a focus. */
    double best = INFINITY, sw = 0.0, sx = 0.0, sy = 0.0;
    for (size_t i = 0; i < n; i++) {
        const fl_focus *f = &foci[i];
        double r2;
        const fl_vec delta =
            f->kind == FL_FOCUS_POINT
                ? fl_focus_point_eval(f, frame, px, py, &r2)
                : fl_focus_line_eval(f, frame, px, py, &r2);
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

void fl_model_warp_point(const fl_model *model, double *x, double *y)
{
    if (model->blend == FL_BLEND_FLOW)
        fl_flow_warp_point(model->flow, x, y);
    else
        fl_blend_foci(&model->frame, model->foci, model->n_foci, x, y);
}

fl_status fl_model_ready(const fl_model *model, const char *who,
                         fl_error *err)
{
    if (model->blend == FL_BLEND_FLOW && !model->flow)
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "%s: the model uses the flow blend and is not "
                            "prepared: call fl_model_prepare after the last "
                            "fl_model_add_*",
                            who);
    return FL_OK;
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
    const fl_status st = fl_model_ready(model, "fl_warp_xy", err);
    if (st != FL_OK)
        return st;
    size_t bad = 0;
    for (size_t i = 0; i < n; i++) {
        double *px = at(x, x_stride, i), *py = at(y, y_stride, i);
        if (!isfinite(*px) || !isfinite(*py)) {
            bad++;
            continue;
        }
        fl_model_warp_point(model, px, py);
    }
    if (n_non_finite)
        *n_non_finite = bad;
    return FL_OK;
}
