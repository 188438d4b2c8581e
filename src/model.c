/*
 * model.c: building a Focus Line model (frame and foci) with validation.
 */
#include "fl_flow.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

static const char *kind_name(fl_focus_kind kind)
{
    switch (kind) {
    case FL_FOCUS_ROUTE:
        return "route focus line";
    case FL_FOCUS_LINE:
        return "focus line";
    case FL_FOCUS_POINT:
        return "focus point";
    }
    return "focus";
}

fl_model *fl_model_new(double xmin, double ymin, double xmax, double ymax,
                       fl_error *err)
{
    if (!isfinite(xmin) || !isfinite(ymin) || !isfinite(xmax) ||
        !isfinite(ymax)) {
        fl_set_error(err, FL_ERR_NON_FINITE,
                     "frame: coordinates must be finite, got %g %g %g %g",
                     xmin, ymin, xmax, ymax);
        return NULL;
    }
    if (!(xmin < xmax) || !(ymin < ymax)) {
        fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                     "frame: empty or inverted (xmin %g, ymin %g, xmax %g, "
                     "ymax %g): need xmin < xmax and ymin < ymax",
                     xmin, ymin, xmax, ymax);
        return NULL;
    }
    fl_model *model = calloc(1, sizeof *model);
    if (!model) {
        fl_set_error(err, FL_ERR_NO_MEMORY, "frame: out of memory");
        return NULL;
    }
    model->frame.xmin = xmin;
    model->frame.ymin = ymin;
    model->frame.xmax = xmax;
    model->frame.ymax = ymax;
    model->separate_legs = FL_LEGS_AUTO;
    model->zoom_turns = 1;
    return model;
}

void fl_model_free(fl_model *model)
{
    if (!model)
        return;
    fl_flow_free(model->flow);
    free(model->foci);
    free(model->kept);
    free(model->rings);
    free(model->round);
    free(model);
}

/* Every change of the model drops what fl_model_prepare built. */
static void unprepare(fl_model *model)
{
    fl_flow_free(model->flow);
    model->flow = NULL;
}

fl_status fl_model_set_blend(fl_model *model, fl_blend blend, fl_error *err)
{
    if (!model)
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "fl_model_set_blend: NULL model");
    if (blend != FL_BLEND_PAPER && blend != FL_BLEND_FLOW)
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "fl_model_set_blend: unknown blend %d",
                            (int)blend);
    if (blend != model->blend)
        unprepare(model);
    model->blend = blend;
    return FL_OK;
}

fl_status fl_model_set_separate_legs(fl_model *model, int mode, fl_error *err)
{
    if (!model)
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "fl_model_set_separate_legs: NULL model");
    const int legs = mode == FL_LEGS_KEEP || mode == FL_LEGS_AUTO ? mode
                                                                  : FL_LEGS_SEPARATE;
    if (legs != model->separate_legs)
        unprepare(model);
    model->separate_legs = legs;
    return FL_OK;
}

fl_status fl_model_set_zoom_turns(fl_model *model, int on, fl_error *err)
{
    if (!model)
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "fl_model_set_zoom_turns: NULL model");
    if ((on != 0) != model->zoom_turns)
        unprepare(model);
    model->zoom_turns = on != 0;
    return FL_OK;
}

fl_blend fl_model_get_blend(const fl_model *model)
{
    return model ? model->blend : FL_BLEND_PAPER;
}

fl_status fl_model_prepare(fl_model *model, int n_threads, fl_error *err)
{
    return fl_model_prepare_watched(model, n_threads, NULL, err);
}

fl_status fl_model_prepare_watched(fl_model *model, int n_threads,
                                   fl_watch *watch, fl_error *err)
{
    if (!model)
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "fl_model_prepare: NULL model");
    unprepare(model);
    if (model->blend != FL_BLEND_FLOW)
        return FL_OK;
    model->watch = watch;
    const fl_status st = fl_flow_build(model, n_threads, &model->flow, err);
    model->watch = NULL;
    return st;
}

void fl_model_flow_stats(const fl_model *model, long *folds_left,
                         int *repair_rounds)
{
    const fl_flow *f = model ? model->flow : NULL;
    if (folds_left)
        *folds_left = f ? f->folds_left : 0;
    if (repair_rounds)
        *repair_rounds = f ? f->repair_rounds : 0;
}

void fl_model_legs_stats(const fl_model *model, size_t *runs, size_t *moved)
{
    const fl_flow *f = model ? model->flow : NULL;
    if (runs)
        *runs = f ? f->leg_runs : 0;
    if (moved)
        *moved = f ? f->leg_runs_moved : 0;
}

void fl_model_turns_stats(const fl_model *model, size_t *acute, size_t *zoomed,
                          size_t *by_half)
{
    const fl_flow *f = model ? model->flow : NULL;
    if (acute)
        *acute = f ? f->n_acute_turns : 0;
    if (zoomed)
        *zoomed = f ? f->n_turns : 0;
    if (by_half) {
        *by_half = 0;
        for (size_t k = 0; f && k < f->n_turns; k++)
            *by_half += (size_t)f->turns[k].by_half;
    }
}

void fl_model_roundabouts_stats(const fl_model *model, size_t *enlarged,
                                size_t *together)
{
    const fl_flow *f = model ? model->flow : NULL;
    size_t all = 0, nested = 0;
    for (size_t k = 0; f && k < f->n_rings; k++) {
        all += (size_t)f->rings[k].n_nest;
        nested += f->rings[k].n_nest > 1 ? (size_t)f->rings[k].n_nest : 0;
    }
    if (enlarged)
        *enlarged = all;
    if (together)
        *together = nested;
}

void fl_model_legs_pieces(const fl_model *model, size_t *pieces, size_t *moved)
{
    const fl_flow *f = model ? model->flow : NULL;
    if (pieces)
        *pieces = f ? f->leg_pieces : 0;
    if (moved)
        *moved = f ? f->leg_pieces_moved : 0;
}

void fl_model_legs_sheared(const fl_model *model, size_t *sheared)
{
    const fl_flow *f = model ? model->flow : NULL;
    *sheared = f ? f->n_shear : 0;
}

/* Makes room for `extra` more segments in *array (n used, *capacity
 * allocated); `what` names them in the message. */
static fl_status grow_segments(fl_focus **array, size_t *capacity, size_t n,
                               size_t extra, const char *what, fl_error *err)
{
    if (*capacity - n >= extra)
        return FL_OK;
    size_t want = *capacity ? *capacity : 16;
    while (want - n < extra) {
        if (want > SIZE_MAX / 2 / sizeof(fl_focus))
            return fl_set_error(err, FL_ERR_NO_MEMORY, "too many %s", what);
        want *= 2;
    }
    fl_focus *grown = realloc(*array, want * sizeof *grown);
    if (!grown)
        return fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for %zu %s",
                            want, what);
    *array = grown;
    *capacity = want;
    return FL_OK;
}

/* Makes room for `extra` more foci. */
static fl_status reserve(fl_model *model, size_t extra, fl_error *err)
{
    unprepare(model);
    return grow_segments(&model->foci, &model->capacity, model->n_foci, extra,
                         "foci", err);
}

/* W0 > 0, W1 >= W0, a >= 0, all finite (R0, R1 for a focus point). */
static fl_status check_widths(fl_focus_kind kind, double w_old, double w_new,
                              double damping, fl_error *err)
{
    const char *name = kind_name(kind);
    const int point = kind == FL_FOCUS_POINT;
    const char *old_name = point ? "old radius R0" : "old width W0";
    const char *new_name = point ? "new radius R1" : "new width W1";
    if (!isfinite(w_old) || !isfinite(w_new) || !isfinite(damping))
        return fl_set_error(err, FL_ERR_NON_FINITE,
                            "%s: %s, %s and damping must be finite", name,
                            old_name, new_name);
    if (!(w_old > 0.0))
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "%s: %s must be > 0, got %g", name, old_name,
                            w_old);
    if (!(w_new >= w_old))
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "%s: %s (%g) must not be smaller than %s (%g)",
                            name, new_name, w_new, old_name, w_old);
    if (!(damping >= 0.0))
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "%s: damping length must be >= 0, got %g", name,
                            damping);
    return FL_OK;
}

static double coord(const double *base, size_t stride, size_t i)
{
    return *(const double *)(const void *)((const char *)base + i * stride);
}

static void push_segment(fl_model *model, fl_focus_kind kind, double ax,
                         double ay, double bx, double by, double w_old,
                         double w_new, double damping)
{
    fl_focus *f = &model->foci[model->n_foci++];
    f->kind = kind;
    fl_focus_set_ends(f, ax, ay, bx, by);
    f->w0 = w_old / 2.0;
    f->w1 = w_new / 2.0;
    f->damping = damping;
}

fl_status fl_model_add_polyline(fl_model *model, fl_focus_kind kind,
                                const double *x, size_t x_stride,
                                const double *y, size_t y_stride, size_t n,
                                double w_old, double w_new, double damping,
                                size_t *n_added, fl_error *err)
{
    if (n_added)
        *n_added = 0;
    if (!model || !x || !y)
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "fl_model_add_polyline: NULL model or array");
    if (kind != FL_FOCUS_ROUTE && kind != FL_FOCUS_LINE)
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "fl_model_add_polyline: kind must be a route or "
                            "a focus line, got %d",
                            (int)kind);
    const char *name = kind_name(kind);
    if (n < 2)
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "%s: a line needs at least 2 vertices, got %zu",
                            name, n);
    fl_status st = check_widths(kind, w_old, w_new, damping, err);
    if (st != FL_OK)
        return st;

    size_t segments = 0;
    for (size_t i = 0; i < n; i++) {
        const double xi = coord(x, x_stride, i), yi = coord(y, y_stride, i);
        if (!isfinite(xi) || !isfinite(yi))
            return fl_set_error(err, FL_ERR_NON_FINITE,
                                "%s: vertex %zu is not finite (%g %g)", name,
                                i, xi, yi);
        if (i == 0)
            continue;
        const double dx = xi - coord(x, x_stride, i - 1);
        const double dy = yi - coord(y, y_stride, i - 1);
        if (!isfinite(hypot(dx, dy)))
            return fl_set_error(err, FL_ERR_NON_FINITE,
                                "%s: segment %zu has a length too large to "
                                "represent", name, i - 1);
        if (dx != 0.0 || dy != 0.0)
            segments++;
    }
    st = reserve(model, segments, err);
    if (st != FL_OK)
        return st;

    for (size_t i = 1; i < n; i++) {
        const double ax = coord(x, x_stride, i - 1), ay = coord(y, y_stride, i - 1);
        const double bx = coord(x, x_stride, i), by = coord(y, y_stride, i);
        if (ax != bx || ay != by) /* zero-length segments are skipped */
            push_segment(model, kind, ax, ay, bx, by, w_old, w_new, damping);
    }
    if (n_added)
        *n_added = segments;
    return FL_OK;
}

fl_status fl_model_add_focus_line(fl_model *model, double x1, double y1,
                                  double x2, double y2, double w_old,
                                  double w_new, double damping, fl_error *err)
{
    if (isfinite(x1) && isfinite(y1) && x1 == x2 && y1 == y2)
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "focus line: zero length (both ends at %g %g)",
                            x1, y1);
    const double x[2] = {x1, x2}, y[2] = {y1, y2};
    return fl_model_add_polyline(model, FL_FOCUS_LINE, x, sizeof x[0], y,
                                 sizeof y[0], 2, w_old, w_new, damping, NULL,
                                 err);
}

fl_status fl_model_add_focus_point(fl_model *model, double cx, double cy,
                                   double r_old, double r_new, fl_error *err)
{
    if (!model)
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "fl_model_add_focus_point: NULL model");
    if (!isfinite(cx) || !isfinite(cy))
        return fl_set_error(err, FL_ERR_NON_FINITE,
                            "focus point: centre is not finite (%g %g)", cx,
                            cy);
    fl_status st = check_widths(FL_FOCUS_POINT, r_old, r_new, 0.0, err);
    if (st == FL_OK)
        st = reserve(model, 1, err);
    if (st != FL_OK)
        return st;
    fl_focus *f = &model->foci[model->n_foci++];
    *f = (fl_focus){.kind = FL_FOCUS_POINT,
                    .ax = cx, .ay = cy, .bx = cx, .by = cy,
                    .w0 = r_old, .w1 = r_new};
    return FL_OK;
}

size_t fl_model_focus_count(const fl_model *model)
{
    return model ? model->n_foci : 0;
}

void fl_model_frame(const fl_model *model, double *xmin, double *ymin,
                    double *xmax, double *ymax)
{
    const fl_frame none = {0.0, 0.0, 0.0, 0.0};
    const fl_frame *f = model ? &model->frame : &none;
    if (xmin)
        *xmin = f->xmin;
    if (ymin)
        *ymin = f->ymin;
    if (xmax)
        *xmax = f->xmax;
    if (ymax)
        *ymax = f->ymax;
}

fl_status fl_model_focus(const fl_model *model, size_t index,
                         fl_focus_info *info, fl_error *err)
{
    if (!model || !info)
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "fl_model_focus: NULL model or info");
    if (index >= model->n_foci)
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "fl_model_focus: index %zu out of range (model "
                            "has %zu foci)",
                            index, model->n_foci);
    const fl_focus *f = &model->foci[index];
    const double scale = f->kind == FL_FOCUS_POINT ? 1.0 : 2.0;
    info->kind = f->kind;
    info->x1 = f->ax;
    info->y1 = f->ay;
    info->x2 = f->bx;
    info->y2 = f->by;
    info->w_old = f->w0 * scale;
    info->w_new = f->w1 * scale;
    info->damping = f->damping;
    return FL_OK;
}

fl_status fl_model_add_kept_line(fl_model *model, const double *x,
                                 size_t x_stride, const double *y,
                                 size_t y_stride, size_t n, fl_error *err)
{
    if (!model || !x || !y)
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "fl_model_add_kept_line: NULL model or array");
    if (n < 2)
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "kept line: a line needs at least 2 vertices, "
                            "got %zu", n);
    for (size_t i = 0; i < n; i++) {
        const double xi = coord(x, x_stride, i), yi = coord(y, y_stride, i);
        if (!isfinite(xi) || !isfinite(yi))
            return fl_set_error(err, FL_ERR_NON_FINITE,
                                "kept line: vertex %zu is not finite (%g %g)",
                                i, xi, yi);
        if (i > 0 && !isfinite(hypot(xi - coord(x, x_stride, i - 1),
                                     yi - coord(y, y_stride, i - 1))))
            return fl_set_error(err, FL_ERR_NON_FINITE,
                                "kept line: segment %zu has a length too "
                                "large to represent", i - 1);
    }
    unprepare(model);
    const fl_status st = grow_segments(&model->kept, &model->kept_capacity,
                                       model->n_kept, n, "kept segments", err);
    if (st != FL_OK)
        return st;
    for (size_t i = 1; i < n; i++) {
        const double ax = coord(x, x_stride, i - 1), ay = coord(y, y_stride, i - 1);
        const double bx = coord(x, x_stride, i), by = coord(y, y_stride, i);
        if (ax == bx && ay == by)
            continue;
        fl_focus *k = &model->kept[model->n_kept++];
        *k = (fl_focus){.kind = FL_FOCUS_ROUTE};
        fl_focus_set_ends(k, ax, ay, bx, by);
    }
    return FL_OK;
}

/* The circle fitted to a ring given by the API (who names the function
 * in messages), appended to *rings. */
static fl_status add_ring(fl_model *model, fl_ring **rings, size_t *n_rings,
                          const char *who, const double *x, size_t x_stride,
                          const double *y, size_t y_stride, size_t n,
                          fl_error *err)
{
    if (!model || !x || !y)
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "%s: NULL model or array", who);
    double *px = malloc((n ? n : 1) * sizeof *px);
    double *py = malloc((n ? n : 1) * sizeof *py);
    if (!px || !py) {
        free(px);
        free(py);
        return fl_set_error(err, FL_ERR_NO_MEMORY,
                            "out of memory for a roundabout");
    }
    fl_status st = FL_OK;
    for (size_t i = 0; i < n && st == FL_OK; i++) {
        px[i] = coord(x, x_stride, i);
        py[i] = coord(y, y_stride, i);
        if (!isfinite(px[i]) || !isfinite(py[i]))
            st = fl_set_error(err, FL_ERR_NON_FINITE,
                              "roundabout: vertex %zu is not finite (%g %g)",
                              i, px[i], py[i]);
    }
    fl_ring ring;
    if (st == FL_OK && (n < 3 || !fl_ring_circle(px, py, n, &ring)))
        st = fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                          "roundabout: a ring needs at least 3 vertices "
                          "not on one line, got %zu", n);
    free(px);
    free(py);
    if (st != FL_OK)
        return st;
    fl_ring *grown = realloc(*rings, (*n_rings + 1) * sizeof *grown);
    if (!grown)
        return fl_set_error(err, FL_ERR_NO_MEMORY,
                            "out of memory for a roundabout");
    unprepare(model);
    *rings = grown;
    grown[(*n_rings)++] = ring;
    return FL_OK;
}

fl_status fl_model_add_roundabout(fl_model *model, const double *x,
                                  size_t x_stride, const double *y,
                                  size_t y_stride, size_t n, fl_error *err)
{
    return add_ring(model, model ? &model->rings : NULL,
                    model ? &model->n_rings : NULL, "fl_model_add_roundabout",
                    x, x_stride, y, y_stride, n, err);
}

fl_status fl_model_add_round_ring(fl_model *model, const double *x,
                                  size_t x_stride, const double *y,
                                  size_t y_stride, size_t n, fl_error *err)
{
    return add_ring(model, model ? &model->round : NULL,
                    model ? &model->n_round : NULL, "fl_model_add_round_ring",
                    x, x_stride, y, y_stride, n, err);
}

size_t fl_model_round_ring_count(const fl_model *model)
{
    return model ? model->n_round : 0;
}

size_t fl_model_roundabout_count(const fl_model *model)
{
    return model ? model->n_rings : 0;
}

size_t fl_model_kept_count(const fl_model *model)
{
    return model ? model->n_kept : 0;
}
