/*
 * densify.c: warping a vertex sequence with adaptive densification, so that
 * a straight input edge comes out as the curve the mapping makes of it.
 *
 * A piece of an edge is tested at every eighth of its length, not at the
 * midpoint alone: an edge crossing a focus line obliquely is warped into an
 * S whose midpoint lies exactly on the chord, and near a focus line the
 * mapping bends over a few widths W0, much less than a piece.
 */
#include "fl_internal.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

/* Deepest recursion allowed whatever the caller asks: 2^30 pieces an edge. */
#define FL_DENSIFY_DEPTH_LIMIT 30

/* The samples must lie within this share of the tolerance, so that the
 * curve between them stays within the whole of it. */
#define FL_DENSIFY_SAMPLE_SHARE 0.9

typedef struct edge_ctx {
    const fl_model *model;
    double x0, y0, x1, y1; /* the input edge */
    double base;           /* index of its first vertex */
    double tol2;           /* squared tolerance */
    fl_path *out;
} edge_ctx;

typedef struct sample {
    double t;    /* position along the input edge, 0..1 */
    double x, y; /* warped position */
} sample;

void fl_path_init(fl_path *path)
{
    if (!path)
        return;
    path->n = 0;
    path->capacity = 0;
    path->x = path->y = path->source = NULL;
}

void fl_path_free(fl_path *path)
{
    if (!path)
        return;
    free(path->x);
    free(path->y);
    free(path->source);
    fl_path_init(path);
}

static int path_push(fl_path *p, double x, double y, double source)
{
    if (p->n == p->capacity) {
        const size_t want = p->capacity ? 2 * p->capacity : 64;
        if (want > SIZE_MAX / sizeof(double) / 2)
            return 0;
        double *nx = realloc(p->x, want * sizeof *nx);
        if (!nx)
            return 0;
        p->x = nx;
        double *ny = realloc(p->y, want * sizeof *ny);
        if (!ny)
            return 0;
        p->y = ny;
        double *ns = realloc(p->source, want * sizeof *ns);
        if (!ns)
            return 0;
        p->source = ns;
        p->capacity = want;
    }
    p->x[p->n] = x;
    p->y[p->n] = y;
    p->source[p->n] = source;
    p->n++;
    return 1;
}

static sample warp_at(const edge_ctx *c, double t)
{
    sample s = {t, c->x0 + t * (c->x1 - c->x0), c->y0 + t * (c->y1 - c->y0)};
    fl_model_warp_point(c->model, &s.x, &s.y);
    return s;
}

/* Squared distance from q to the segment a-b. */
static double dist2_to_chord(sample q, sample a, sample b)
{
    const double vx = b.x - a.x, vy = b.y - a.y;
    const double len2 = vx * vx + vy * vy;
    double k = len2 > 0.0 ? ((q.x - a.x) * vx + (q.y - a.y) * vy) / len2 : 0.0;
    k = k < 0.0 ? 0.0 : (k > 1.0 ? 1.0 : k);
    const double dx = q.x - (a.x + k * vx), dy = q.y - (a.y + k * vy);
    return dx * dx + dy * dy;
}

static int near_chord(const edge_ctx *c, sample q, sample a, sample b)
{
    return dist2_to_chord(q, a, b) <= c->tol2;
}

/* Emits the inner vertices of the piece a..b, whose warped quarter points
 * q1, q3 and midpoint q2 are known. The piece stands when its warped points
 * at every eighth lie within the tolerance of its chord. */
static int refine(const edge_ctx *c, sample a, sample b, sample q1, sample q2,
                  sample q3, int depth)
{
    const sample e1 = warp_at(c, 0.5 * (a.t + q1.t));
    const sample e3 = warp_at(c, 0.5 * (q1.t + q2.t));
    const sample e5 = warp_at(c, 0.5 * (q2.t + q3.t));
    const sample e7 = warp_at(c, 0.5 * (q3.t + b.t));
    if (near_chord(c, e1, a, b) && near_chord(c, q1, a, b) &&
        near_chord(c, e3, a, b) && near_chord(c, q2, a, b) &&
        near_chord(c, e5, a, b) && near_chord(c, q3, a, b) &&
        near_chord(c, e7, a, b))
        return 1;
    if (depth == 0)
        return path_push(c->out, q2.x, q2.y, c->base + q2.t);
    return refine(c, a, q2, e1, q1, e3, depth - 1) &&
           path_push(c->out, q2.x, q2.y, c->base + q2.t) &&
           refine(c, q2, b, e5, q3, e7, depth - 1);
}

static double coord(const double *base, size_t stride, size_t i)
{
    return *(const double *)(const void *)((const char *)base + i * stride);
}

fl_status fl_warp_densify(const fl_model *model, const double *x,
                          size_t x_stride, const double *y, size_t y_stride,
                          size_t n, double tolerance, int max_depth,
                          fl_path *out, size_t *n_non_finite, fl_error *err)
{
    if (n_non_finite)
        *n_non_finite = 0;
    if (!model || !out || ((!x || !y) && n > 0))
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "fl_warp_densify: NULL model, array or path");
    if (isnan(tolerance))
        return fl_set_error(err, FL_ERR_INVALID_ARGUMENT,
                            "densify: tolerance is NaN");
    const fl_status ready = fl_model_ready(model, "fl_warp_densify", err);
    if (ready != FL_OK)
        return ready;
    out->n = 0;
    const int densify = tolerance > 0.0 && isfinite(tolerance);
    int depth = max_depth <= 0 ? FL_DENSIFY_MAX_DEPTH : max_depth;
    if (depth > FL_DENSIFY_DEPTH_LIMIT)
        depth = FL_DENSIFY_DEPTH_LIMIT;

    size_t bad = 0;
    sample prev = {0.0, 0.0, 0.0};
    int prev_finite = 0;
    for (size_t i = 0; i < n; i++) {
        const double xi = coord(x, x_stride, i), yi = coord(y, y_stride, i);
        const int finite = isfinite(xi) && isfinite(yi);
        sample cur = {1.0, xi, yi};
        if (finite)
            fl_model_warp_point(model, &cur.x, &cur.y);
        else
            bad++;

        if (i > 0 && densify && finite && prev_finite) {
            const edge_ctx c = {model,
                                coord(x, x_stride, i - 1),
                                coord(y, y_stride, i - 1),
                                xi,
                                yi,
                                (double)(i - 1),
                                (FL_DENSIFY_SAMPLE_SHARE * tolerance) *
                                    (FL_DENSIFY_SAMPLE_SHARE * tolerance),
                                out};
            const sample a = {0.0, prev.x, prev.y};
            if (!refine(&c, a, cur, warp_at(&c, 0.25), warp_at(&c, 0.5),
                        warp_at(&c, 0.75), depth - 1))
                goto no_memory;
        }
        if (!path_push(out, cur.x, cur.y, (double)i))
            goto no_memory;
        prev = cur;
        prev_finite = finite;
    }
    if (n_non_finite)
        *n_non_finite = bad;
    return FL_OK;

no_memory:;
    const size_t written = out->n;
    out->n = 0;
    return fl_set_error(err, FL_ERR_NO_MEMORY,
                        "densify: out of memory after %zu vertices", written);
}
