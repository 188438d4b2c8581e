/*
 * flow_correct.c: the corridor's correction, a last map after the route's
 * map and its repair (docs/quality.md, "The corridor's correction").
 *
 * The route's map sends the edge of the old symbol (the points w0 from
 * the route before the warp) to w1 from the moved route where its level
 * map, the lines' lengths and the repair allow it; where the repair
 * smooths across the levels, or the gradient lines curve at a turn, the
 * edge ends a little short, and what lay just outside the old symbol
 * stays inside the new one. This map measures that and pushes the edge
 * out: it warps points of the edge (at w0 (1 + 1/100) from the route,
 * every w0/4 along both sides of each segment and round its ends, those
 * nearer another segment left out) by the route's map, and where one
 * ends closer than w1 (1 + 1/200) to the moved route (the true distance,
 * as the report measures), it asks for a push D along the gradient of
 * d_s that takes it there.
 *
 * A point at level c (d_s of the moved route) moves by D phi(c) along the
 * unit gradient, D and the fade's end E from the grid's nodes (a cubic
 * B-spline of the 4 x 4 nodes about it: smooth, and no larger than the
 * nodes' values). phi is 0 up to 2.5 h (5 m for W0 8 m and W1 40 m) from
 * the route, rises smoothly to 1 over the next 2 h, stays 1 to w1 and
 * falls smoothly to 0 at E, which is at most 2 w1 and
 * h/2 below the node's blockage cap (flow_cap.c: before a ridge between
 * legs, before the frame); D is at most 0.6 (E - w1), so that along a line
 * the map keeps at least a tenth of its scale (the fold guard below keeps
 * more: 0.4 of each cell's area), and it is faded out at the frame's
 * border as the flow is. A point on the route, and one in the
 * closed pocket of an acute turn, does not move.
 *
 * The pushes are given to the lines, not to places: each sample's line is
 * followed from its image to level w1/2 (its foot), and each node's line
 * too; a node takes the largest of the feet's pushes near its own foot (a
 * bump of radius 2 h, or 1.6 D for a larger push, so that D changes by
 * less than its own size across the lines). So D is about constant along
 * a line, and the map, which moves every point along its own line, keeps
 * the lines' order. What could still fold it is capped:
 * - the lines' bending: no point moves farther than 0.3 of the radius of
 *   curvature of its level line (where the lines converge) or of its
 *   gradient line (the push of a sample's line is capped over the whole
 *   line, and each node's by its own place);
 * - D's slope between nodes: at most 1/2 (two chamfer passes lower the
 *   larger of two neighbours);
 * - ridges: no push where |grad d_s| is below g_lo (0.3), the full push
 *   from g_hi (0.6), as the flow's blockage;
 * - a fold guard: the quality report's two fold grids (every w0/4 from the
 *   frame's corner, and about every w0 fitted to the frame), within 1.5 w1
 *   of the pushed samples, warped by the route's map once; wherever the
 *   correction turns a cell over, shrinks it below 0.4 of its area or
 *   turns a cell that the route's map folds 2 % further over, the push is
 *   halved round it (within 2 h) in the first 4 rounds and taken away
 *   after them (within 2 h, growing by h each round), and the cells are
 *   looked at again, up to 16 rounds (then the correction is dropped
 *   whole).
 * Three rounds measure the edge again through the correction and add what
 * is still missing (a sample's push is at most w1/3 in all).
 */
#include "fl_flow.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fl_parallel.h"

/* The stages' shares of the correction's part of the set-up's progress
 * (what they took on four derived routes): the edge's warp, the rounds of
 * measuring and pushing, the guard's warp of its grids, its rounds. */
#define STAGE_ROUNDS 0.15
#define STAGE_GUARD_WARP 0.3
#define STAGE_GUARD_ROUNDS 0.92

/* FL_ERR_CANCELLED when the set-up was asked to stop (the loops then left
 * their work undone), else FL_OK. */
static fl_status cancelled(const fl_flow *f, fl_error *err)
{
    return fl_watch_stopped(f->watch)
               ? fl_set_error(err, FL_ERR_CANCELLED,
                              "the flow model's set-up was cancelled (in the corridor's correction)")
               : FL_OK;
}

/* Rounds of measuring the edge and pushing it. */
#define CORRECT_ROUNDS 3
/* The fade ends ROOM_MARGIN h before a line's blockage cap, and a push is
 * at most ROOM_SHARE of the fade beyond w1 (docs/quality.md: 2 h and a
 * third before 2026-12-25, session 31; 3,065 intrusions on the 17
 * derived routes against 2,842 now, no more folded cells). */
#define ROOM_MARGIN 0.5
#define ROOM_SHARE 0.6
/* A line moves at most this share of its bending radius. */
#define BEND_SHARE 0.3

/* The push of one tile's nodes, and the fade's end level there. */
struct fl_flow_push {
    double d[FL_TILE * FL_TILE];
    double end[FL_TILE * FL_TILE];
};

typedef struct edge_sample {
    double x, y;   /* on the old symbol's edge, before the warp */
    double qx, qy; /* after the route's map */
    double push;   /* the push asked for so far */
} edge_sample;

typedef struct correct_ctx {
    fl_flow *f;
    const fl_focus *orig; /* the route before the warp */
    size_t n_orig;
    fl_flow_box_index orig_index, moved_index;
    double r_orig, r_moved; /* the indexes' boxes are grown by these */
    edge_sample *s;
    size_t n;
    double target; /* w1 (1 + 1/200) */
    double *ask;   /* per sample: push still missing this round */
} correct_ctx;

/* A segment's box grown by a margin, for the box index. */
typedef struct grown_box {
    double b[4];
} grown_box;

static void grown_box_of(const void *items, size_t k, double box[4], double *half)
{
    const grown_box *g = (const grown_box *)items + k;
    memcpy(box, g->b, sizeof g->b);
    *half = 0.5 * fmax(box[2] - box[0], box[3] - box[1]);
}

/* The box index of n segments, their boxes grown by r. */
static fl_status grown_index(fl_flow_box_index *ix, const fl_focus *seg, size_t n,
                             double r, fl_error *err)
{
    grown_box *g = malloc((n ? n : 1) * sizeof *g);
    if (!g)
        return fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for the corridor's correction");
    for (size_t k = 0; k < n; k++)
        g[k] = (grown_box){{fmin(seg[k].ax, seg[k].bx) - r, fmin(seg[k].ay, seg[k].by) - r,
                            fmax(seg[k].ax, seg[k].bx) + r, fmax(seg[k].ay, seg[k].by) + r}};
    const fl_status st = fl_flow_box_index_build(ix, n, grown_box_of, g, "the corridor's correction", err);
    free(g);
    return st;
}

/* The distance from (x, y) to the nearest of seg that the index lists
 * there (the index's boxes grown by r: beyond r, +inf), and the nearest
 * point in *nx, *ny. */
static double nearest(const fl_flow_box_index *ix, const fl_focus *seg, double x, double y,
                      double *nx, double *ny)
{
    size_t n;
    const size_t *k = fl_flow_box_index_query(ix, x, y, &n);
    double best = INFINITY;
    for (size_t i = 0; i < n; i++) {
        double t;
        const double d2 = fl_focus_nearest2(&seg[k[i]], x, y, &t);
        if (d2 < best) {
            best = d2;
            *nx = seg[k[i]].ax + t * (seg[k[i]].bx - seg[k[i]].ax);
            *ny = seg[k[i]].ay + t * (seg[k[i]].by - seg[k[i]].ay);
        }
    }
    return sqrt(best);
}

/* d_s of the moved route and its gradient at (x, y): from the grid, and
 * exactly near the route; 0 where the grid has no stencil. */
static int level_at(const fl_flow *f, double x, double y, double *c, double *gx, double *gy)
{
    if (!fl_flow_sample(f, x, y, c, gx, gy))
        return 0;
    const double near = 3.0 * f->p.h, far = 4.0 * f->p.h;
    if (*c >= far)
        return 1;
    double ec, ex, ey;
    if (!fl_flow_sample_exact(f, x, y, &ec, &ex, &ey))
        return 0;
    /* blended smoothly from the exact values to the grid's, as the
     * route's map is */
    const double w = fl_smoothstep((*c - near) / (far - near));
    *c = (1.0 - w) * ec + w * *c;
    *gx = (1.0 - w) * ex + w * *gx;
    *gy = (1.0 - w) * ey + w * *gy;
    return 1;
}

/* The profile of the push along a line: 0 up to z = min(2.5 h, 0.4 w1)
 * from the route (no point that near moves, and none there reads a node
 * across the route: the B-spline reaches 2 h), rising smoothly to 1 at
 * z + 2 h (at most 0.7 w1), 1 to w1, and 0 again from the fade's end e on. */
static double profile(const fl_flow *f, double c, double e)
{
    const double c1 = f->p.c1, z = fmin(2.5 * f->p.h, 0.4 * c1);
    const double lo = fmin(z + 2.0 * f->p.h, 0.7 * c1);
    if (c <= z || c >= e)
        return 0.0;
    if (c < lo)
        return fl_smoothstep((c - z) / (lo - z));
    if (c <= c1)
        return 1.0;
    return 1.0 - fl_smoothstep((c - c1) / (e - c1));
}

/* The uniform cubic B-spline's weights at t in [0, 1) for the nodes -1,
 * 0, 1, 2: positive and C2, so that the push is smooth (it smooths the
 * nodes' values rather than interpolating them). */
static void bspline(double t, double w[4])
{
    const double t2 = t * t, t3 = t2 * t;
    w[0] = (1.0 - 3.0 * t + 3.0 * t2 - t3) / 6.0;
    w[1] = (4.0 - 6.0 * t2 + 3.0 * t3) / 6.0;
    w[2] = (1.0 + 3.0 * t + 3.0 * t2 - 3.0 * t3) / 6.0;
    w[3] = t3 / 6.0;
}

/* The push and the fade's end at (x, y) from the 4 x 4 nodes about it
 * (a cubic B-spline); 0 where none of them pushes. */
static double push_at(const fl_flow *f, double x, double y, double *end)
{
    const double u = (x - f->x0) / f->p.h, v = (y - f->y0) / f->p.h;
    *end = f->p.c1;
    if (!(u >= 1.0 && v >= 1.0 && u < (double)(f->ni - 2) && v < (double)(f->nj - 2)))
        return 0.0;
    const long i = (long)u, j = (long)v;
    /* the 4 x 4 nodes lie in at most 2 x 2 tiles: none of them pushing,
     * as nearly everywhere, nothing moves (the warp asks every vertex) */
    const long ta = (i - 1) / FL_TILE, tb = (i + 2) / FL_TILE;
    const long sa = (j - 1) / FL_TILE, sb = (j + 2) / FL_TILE;
    if (!f->push[sa * f->ti + ta] && !f->push[sa * f->ti + tb] &&
        !f->push[sb * f->ti + ta] && !f->push[sb * f->ti + tb])
        return 0.0;
    double wx[4], wy[4];
    bspline(u - (double)i, wx);
    bspline(v - (double)j, wy);
    double d = 0.0, e = 0.0, any = 0.0;
    for (int b = 0; b < 4; b++)
        for (int a = 0; a < 4; a++) {
            const long ii = i - 1 + a, jj = j - 1 + b;
            const fl_flow_push *t = f->push[(jj / FL_TILE) * f->ti + ii / FL_TILE];
            double dn = 0.0, en = 2.0 * f->p.c1;
            if (t) {
                const size_t o = (size_t)((jj % FL_TILE) * FL_TILE + ii % FL_TILE);
                dn = t->d[o];
                en = t->end[o];
            }
            const double w = wx[a] * wy[b];
            d += w * dn;
            e += w * en;
            any += dn;
        }
    *end = e;
    return any > 0.0 ? d : 0.0;
}

void fl_flow_correct_point(const fl_flow *f, double *x, double *y)
{
    if (!f->push)
        return;
    double e;
    const double d = push_at(f, *x, *y, &e);
    if (!(d > 0.0))
        return;
    double c, gx, gy;
    if (!level_at(f, *x, *y, &c, &gx, &gy))
        return;
    const double phi = profile(f, c, e);
    if (phi <= 0.0)
        return;
    if (f->n_pockets && fl_flow_in_pocket(f, *x, *y))
        return;
    const double g = hypot(gx, gy);
    /* none where the lines meet head on (a ridge), as the flow's
     * blockage */
    const double meet = fl_smoothstep((g - f->p.g_lo) / (f->p.g_hi - f->p.g_lo));
    if (!(meet > 0.0))
        return;
    const double s = d * phi * meet * fl_flow_border(f, *x, *y) / g;
    *x += s * gx;
    *y += s * gy;
}

/* Sample i's place after the route's map. */
static void warp_sample(void *ctx, size_t i)
{
    correct_ctx *c = ctx;
    edge_sample *s = &c->s[i];
    if (fl_watch_stopped(c->f->watch))
        return; /* cancelled: the loop runs out at once */
    s->qx = s->x;
    s->qy = s->y;
    fl_flow_pre_map(c->f, &s->qx, &s->qy);
    double dx, dy;
    fl_flow_route_disp(c->f, s->qx, s->qy, &dx, &dy);
    s->qx += dx;
    s->qy += dy;
    fl_watch_step(c->f->watch);
}

/* The push sample i still misses through the correction so far: 0 where
 * it ends at least the target from the moved route. */
static void measure_sample(void *ctx, size_t i)
{
    correct_ctx *c = ctx;
    const edge_sample *s = &c->s[i];
    const fl_flow *f = c->f;
    c->ask[i] = 0.0;
    if (fl_watch_stopped(f->watch))
        return;
    double x = s->qx, y = s->qy;
    fl_flow_correct_point(f, &x, &y);
    double nx = x, ny = y;
    const double d = nearest(&c->moved_index, f->moved, x, y, &nx, &ny);
    if (!(d < c->target))
        return;
    if (f->n_pockets && fl_flow_in_pocket(f, x, y))
        return;
    double lc, gx, gy;
    if (!level_at(f, x, y, &lc, &gx, &gy) || !(d > 0.0))
        return;
    const double g = hypot(gx, gy);
    if (!(g > 1e-9))
        return;
    /* along the gradient the distance grows by cos of its angle to the
     * direction away from the nearest point, at least 0.3 of it */
    double cosa = ((x - nx) * gx + (y - ny) * gy) / (d * g);
    if (cosa < 0.3)
        cosa = 0.3;
    /* a point left near the route (no room there) is not pushed for */
    const double phi = profile(f, lc, 2.0 * f->p.c1);
    if (phi < 0.5)
        return;
    c->ask[i] = (c->target - d) / (cosa * phi);
}

/* The edge samples of the route before the warp: along both offsets of
 * every segment and round both ends, every w0/4, at w0 (1 + 1/100) from
 * the segment; those nearer another segment and those outside the frame
 * are left out. */
static fl_status edge_samples(correct_ctx *c, fl_error *err)
{
    const fl_flow *f = c->f;
    const double w0 = c->orig[0].w0, r = 1.01 * w0, step = 0.25 * w0;
    size_t cap = 0, n = 0;
    edge_sample *s = NULL;
    for (size_t k = 0; k < c->n_orig; k++) {
        const fl_focus *g = &c->orig[k];
        const size_t along = (size_t)ceil(g->length / step) + 1;
        const size_t round = (size_t)ceil(2.0 * FL_PI * r / step);
        const size_t want = n + 2 * along + 2 * round;
        if (want > cap) {
            cap = 2 * want;
            edge_sample *m = realloc(s, cap * sizeof *s);
            if (!m) {
                free(s);
                return fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for the corridor's correction");
            }
            s = m;
        }
        for (size_t a = 0; a < along + 2 * round; a++) {
            double x, y;
            for (int side = -1; side <= 1; side += 2) {
                if (a < along) {
                    const double t = along > 1 ? (double)a / (double)(along - 1) : 0.5;
                    x = g->ax + t * (g->bx - g->ax) - side * r * g->uy;
                    y = g->ay + t * (g->by - g->ay) + side * r * g->ux;
                } else {
                    if (side > 0)
                        continue;
                    const size_t b = a - along;
                    const double ang = 2.0 * FL_PI * (double)(b % round) / (double)round;
                    const double vx = b < round ? g->ax : g->bx, vy = b < round ? g->ay : g->by;
                    x = vx + r * cos(ang);
                    y = vy + r * sin(ang);
                }
                double nx, ny;
                if (!fl_frame_contains_strictly(&f->frame, x, y) ||
                    nearest(&c->orig_index, c->orig, x, y, &nx, &ny) < r * (1.0 - 1e-9))
                    continue;
                s[n++] = (edge_sample){x, y, x, y, 0.0};
            }
        }
    }
    c->s = s;
    c->n = n;
    return FL_OK;
}

/* How much the gradient lines bend at (x, y): the larger of the level
 * lines' convergence (-div of the unit gradient, where positive) and the
 * gradient lines' curvature, from the grid's gradient h/4 away; 0 where
 * the grid has no stencil. */
static double bending(const fl_flow *f, double x, double y)
{
    const double e = 0.25 * f->p.h;
    double u[4][2];
    const double off[4][2] = {{e, 0.0}, {-e, 0.0}, {0.0, e}, {0.0, -e}};
    for (int k = 0; k < 4; k++) {
        double c, gx, gy;
        if (!fl_flow_sample(f, x + off[k][0], y + off[k][1], &c, &gx, &gy))
            return 0.0;
        const double g = hypot(gx, gy);
        if (!(g > 1e-9))
            return 0.0;
        u[k][0] = gx / g;
        u[k][1] = gy / g;
    }
    const double uxx = (u[0][0] - u[1][0]) / (2.0 * e), uxy = (u[2][0] - u[3][0]) / (2.0 * e);
    const double uyx = (u[0][1] - u[1][1]) / (2.0 * e), uyy = (u[2][1] - u[3][1]) / (2.0 * e);
    const double nx = 0.25 * (u[0][0] + u[1][0] + u[2][0] + u[3][0]);
    const double ny = 0.25 * (u[0][1] + u[1][1] + u[2][1] + u[3][1]);
    const double converge = -(uxx + uyy);
    /* (n . grad) n, across n */
    const double ax = nx * uxx + ny * uxy, ay = nx * uyx + ny * uyy;
    const double bend = fabs(-ny * ax + nx * ay);
    return fmax(converge, bend);
}

#define TRACE_STEPS 200

/* Follows the gradient line through (*x, *y) up or down to level `level`
 * (steps of h/2, the last one cut to it); 0 where it meets a ridge or
 * leaves the grid first. */
static int to_level(const fl_flow *f, double *x, double *y, double level)
{
    const double step = 0.5 * f->p.h;
    for (int k = 0; k < TRACE_STEPS; k++) {
        double c, gx, gy;
        if (!fl_flow_sample(f, *x, *y, &c, &gx, &gy))
            return 0;
        const double g = hypot(gx, gy);
        if (!(g > 0.05))
            return 0; /* a ridge */
        const double need = (level - c) / g; /* along the unit gradient */
        if (fabs(need) <= step) {
            *x += need * gx / g;
            *y += need * gy / g;
            return 1;
        }
        const double s = need > 0.0 ? step : -step;
        *x += s * gx / g;
        *y += s * gy / g;
    }
    return 0;
}

/* The largest push of the line through (x, y), followed down to the
 * route and up to level top, that moves none of its points farther than
 * 0.3 of its bending radius. */
static double line_cap(const fl_flow *f, double x0, double y0, double top)
{
    const double step = 0.5 * f->p.h;
    double most = INFINITY;
    for (int dir = -1; dir <= 1; dir += 2) {
        double x = x0, y = y0;
        for (int k = 0; k < TRACE_STEPS; k++) {
            double c, gx, gy;
            if (!fl_flow_sample(f, x, y, &c, &gx, &gy))
                break;
            const double b = bending(f, x, y) * profile(f, c, top);
            if (b > 1e-12 && BEND_SHARE / b < most)
                most = BEND_SHARE / b;
            const double g = hypot(gx, gy);
            if ((dir > 0 && c > top) || (dir < 0 && c < step) || !(g > 0.05))
                break;
            x += dir * step * gx / g;
            y += dir * step * gy / g;
        }
    }
    return most;
}

/* A push carried along its line: where the line crosses level w1/2, its
 * size, and the radius over which it spreads across the lines there. */
typedef struct foot {
    double x, y, d, r;
} foot;

static void foot_box(const void *items, size_t k, double box[4], double *half)
{
    const foot *t = (const foot *)items + k;
    box[0] = t->x - t->r;
    box[1] = t->y - t->r;
    box[2] = t->x + t->r;
    box[3] = t->y + t->r;
    *half = t->r;
}

typedef struct fill_ctx {
    fl_flow *f;
    const foot *feet;
    const fl_flow_box_index *index;
    const long *tiles; /* the push tiles to fill */
} fill_ctx;

/* The push at every node of one push tile: the feet's bumps where the
 * node's own line crosses w1/2, the largest of them, at most ROOM_SHARE
 * (E - w1) for the fade's end E (at most 2 w1, and ROOM_MARGIN h below
 * the line's blockage cap). */
static void fill_tile(void *ctx, size_t n)
{
    const fill_ctx *c = ctx;
    fl_flow *f = c->f;
    const long k = c->tiles[n];
    fl_flow_push *t = f->push[k];
    const fl_flow_node *nodes = f->tiles[k];
    const long ti = k % f->ti, tj = k / f->ti;
    const double c1 = f->p.c1, h = f->p.h, top = 2.0 * c1, lo = 0.5 * c1;
    for (size_t o = 0; o < FL_TILE * FL_TILE; o++) {
        t->d[o] = 0.0;
        double e = top;
        if (nodes[o].ell - ROOM_MARGIN * h < e)
            e = nodes[o].ell - ROOM_MARGIN * h;
        t->end[o] = e;
        const double cn = sqrt(nodes[o].q);
        if (!(e > c1) || !(cn > 0.0) || cn >= e)
            continue;
        const long i = ti * FL_TILE + (long)(o % FL_TILE), j = tj * FL_TILE + (long)(o / FL_TILE);
        double x, y;
        fl_flow_node_xy(f, i, j, &x, &y);
        if (!to_level(f, &x, &y, lo))
            continue;
        size_t m;
        const size_t *near = fl_flow_box_index_query(c->index, x, y, &m);
        double d = 0.0;
        for (size_t q = 0; q < m; q++) {
            const foot *p = &c->feet[near[q]];
            const double u2 = ((x - p->x) * (x - p->x) + (y - p->y) * (y - p->y)) / (p->r * p->r);
            if (u2 < 1.0 && p->d * (1.0 - u2) * (1.0 - u2) > d)
                d = p->d * (1.0 - u2) * (1.0 - u2);
        }
        double most = ROOM_SHARE * (e - c1);
        if (d > 0.0) {
            /* and its own bending */
            fl_flow_node_xy(f, i, j, &x, &y);
            const double b = bending(f, x, y) * profile(f, cn, top);
            if (b > 1e-12 && BEND_SHARE / b < most)
                most = BEND_SHARE / b;
        }
        t->d[o] = d < most ? d : most;
    }
}

/* The push's slope between nodes, at most (a change of at most this
 * share of the distance: with phi at most 1, the map's scale along and
 * across the lines changes by at most as much). */
#define PUSH_SLOPE 0.5

/* The node (i, j)'s push, for changing; NULL without a push tile. */
static double *push_ref(fl_flow *f, long i, long j)
{
    if (i < 0 || j < 0 || i >= f->ni || j >= f->nj)
        return NULL;
    fl_flow_push *t = f->push[(j / FL_TILE) * f->ti + i / FL_TILE];
    return t ? &t->d[(j % FL_TILE) * FL_TILE + i % FL_TILE] : NULL;
}

/* Lowers the pushes until none exceeds a neighbour's by more than
 * PUSH_SLOPE times their distance (two chamfer passes over the grid,
 * forwards and backwards, with the 8 neighbours; a node without a push
 * tile pushes 0). */
static void limit_slope(fl_flow *f)
{
    const double h = f->p.h, a = PUSH_SLOPE * h, b = PUSH_SLOPE * h * sqrt(2.0);
    const long di[4] = {-1, -1, 0, 1}, dj[4] = {0, -1, -1, -1};
    const double step[4] = {a, b, a, b};
    for (int pass = 0; pass < 2; pass++) {
        const int s = pass ? -1 : 1;
        for (long jj = 0; jj < f->nj; jj++) {
            const long j = pass ? f->nj - 1 - jj : jj;
            for (long ii = 0; ii < f->ni; ii++) {
                const long i = pass ? f->ni - 1 - ii : ii;
                double *d = push_ref(f, i, j);
                if (!d) {
                    ii += FL_TILE - 1 - (pass ? (FL_TILE - 1 - i % FL_TILE) : i % FL_TILE);
                    continue;
                }
                if (!(*d > 0.0))
                    continue;
                for (int k = 0; k < 4; k++) {
                    const double *m = push_ref(f, i + s * di[k], j + s * dj[k]);
                    const double lim = (m ? *m : 0.0) + step[k];
                    if (*d > lim)
                        *d = lim;
                }
            }
        }
    }
}

typedef struct foot_ctx {
    fl_flow *f;
    const edge_sample *s;
    foot *feet;
} foot_ctx;

/* Sample i's foot: its image's line followed to w1/2, the push capped by
 * the line's bending; d = 0 where the line cannot be followed. */
static void find_foot(void *ctx, size_t i)
{
    const foot_ctx *c = ctx;
    const fl_flow *f = c->f;
    foot *t = &c->feet[i];
    *t = (foot){c->s[i].qx, c->s[i].qy, 0.0, 2.0 * f->p.h};
    if (!(c->s[i].push > 0.0) || !to_level(f, &t->x, &t->y, 0.5 * f->p.c1))
        return;
    const double most = line_cap(f, t->x, t->y, 2.0 * f->p.c1);
    t->d = c->s[i].push < most ? c->s[i].push : most;
    /* across the lines the bump's slope stays below 1 */
    t->r = fmax(2.0 * f->p.h, 1.6 * t->d);
}

/* The push of every node near the samples that ask for one (f->push). */
static fl_status fill_pushes(fl_flow *f, const edge_sample *s, size_t n, int n_threads,
                             fl_error *err)
{
    foot *feet = malloc(n * sizeof *feet);
    long *tiles = malloc((size_t)(f->ti * f->tj) * sizeof *tiles);
    unsigned char *want = calloc((size_t)(f->ti * f->tj), 1);
    fl_flow_box_index index = {0};
    fl_status st = FL_OK;
    if (!feet || !tiles || !want)
        st = fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for the corridor's correction");
    if (st == FL_OK) {
        foot_ctx fc = {f, s, feet};
        fl_parallel_for(n, n_threads, find_foot, &fc);
        /* the tiles within reach of a pushed image: 2 w1 along its line
         * and the bump's radius across it */
        const double T = FL_TILE * f->p.h;
        for (size_t i = 0; i < n; i++) {
            if (!(feet[i].d > 0.0))
                continue;
            const double reach = 2.0 * f->p.c1 + feet[i].r + 2.0 * f->p.h;
            const long a0 = (long)floor((s[i].qx - reach - f->x0) / T), a1 = (long)floor((s[i].qx + reach - f->x0) / T);
            const long b0 = (long)floor((s[i].qy - reach - f->y0) / T), b1 = (long)floor((s[i].qy + reach - f->y0) / T);
            for (long b = b0 < 0 ? 0 : b0; b <= b1 && b < f->tj; b++)
                for (long a = a0 < 0 ? 0 : a0; a <= a1 && a < f->ti; a++)
                    want[b * f->ti + a] = 1;
        }
        st = fl_flow_box_index_build(&index, n, foot_box, feet, "the corridor's correction", err);
    }
    size_t n_tiles = 0;
    for (long k = 0; st == FL_OK && k < f->ti * f->tj; k++) {
        if (!want[k] || !f->tiles[k]) {
            if (f->push[k])
                memset(f->push[k]->d, 0, sizeof f->push[k]->d);
            continue;
        }
        if (!f->push[k] && !(f->push[k] = malloc(sizeof *f->push[k])))
            st = fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for the corridor's correction");
        tiles[n_tiles++] = k;
    }
    if (st == FL_OK) {
        fill_ctx c = {f, feet, &index, tiles};
        fl_parallel_for(n_tiles, n_threads, fill_tile, &c);
        limit_slope(f);
    }
    fl_flow_box_index_free(&index);
    free(want);
    free(tiles);
    free(feet);
    return st;
}

/* The fold guard: the report's two fold grids (every w0 and every w0/4
 * from the frame's corner) in blocks of GUARD_BLOCK x GUARD_BLOCK cells
 * within GUARD_REACH w1 of the pushed samples (before the warp), their
 * nodes warped by the route's map once; a cell that the correction turns
 * over (either triangle) where the route's map alone does not takes the
 * push away round it, and the blocks are looked at again. */
#define GUARD_BLOCK 8
#define GUARD_REACH 1.5
#define GUARD_ROUNDS 16
#define GUARD_SHRINK 0.4
#define GUARD_HALVING 4

typedef struct guard_block {
    double x0, y0, gx, gy;  /* node (0, 0) and the cell */
    double xy[2 * (GUARD_BLOCK + 1) * (GUARD_BLOCK + 1)]; /* after the route's map */
} guard_block;

typedef struct guard_ctx {
    const fl_flow *f;
    guard_block *blocks;
    size_t n;
    double *at;          /* per block: where its first new fold lies (after
                          * the route's map), NaN: none */
} guard_ctx;

static void guard_warp(void *ctx, size_t k)
{
    guard_ctx *c = ctx;
    guard_block *b = &c->blocks[k];
    if (fl_watch_stopped(c->f->watch))
        return;
    for (int j = 0; j <= GUARD_BLOCK; j++)
        for (int i = 0; i <= GUARD_BLOCK; i++) {
            double *p = &b->xy[2 * (j * (GUARD_BLOCK + 1) + i)];
            p[0] = b->x0 + b->gx * i;
            p[1] = b->y0 + b->gy * j;
            fl_flow_pre_map(c->f, &p[0], &p[1]);
            double dx, dy;
            fl_flow_route_disp(c->f, p[0], p[1], &dx, &dy);
            p[0] += dx;
            p[1] += dy;
        }
    fl_watch_step(c->f->watch);
}

static double orient(const double *a, const double *b, const double *c)
{
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

static void guard_check(void *ctx, size_t k)
{
    guard_ctx *c = ctx;
    const guard_block *b = &c->blocks[k];
    c->at[2 * k] = c->at[2 * k + 1] = NAN;
    if (fl_watch_stopped(c->f->watch))
        return;
    double q[2 * (GUARD_BLOCK + 1) * (GUARD_BLOCK + 1)];
    memcpy(q, b->xy, sizeof q);
    for (int m = 0; m < (GUARD_BLOCK + 1) * (GUARD_BLOCK + 1); m++)
        fl_flow_correct_point(c->f, &q[2 * m], &q[2 * m + 1]);
    size_t found = 0;
    for (int j = 0; j < GUARD_BLOCK; j++)
        for (int i = 0; i < GUARD_BLOCK; i++) {
            const int n00 = 2 * (j * (GUARD_BLOCK + 1) + i), n10 = n00 + 2;
            const int n01 = n00 + 2 * (GUARD_BLOCK + 1), n11 = n01 + 2;
            const double *p = b->xy;
            const double a1 = orient(&p[n00], &p[n10], &p[n11]), a2 = orient(&p[n00], &p[n11], &p[n01]);
            const double b1 = orient(&q[n00], &q[n10], &q[n11]), b2 = orient(&q[n00], &q[n11], &q[n01]);
            if (a1 > 0.0 && a2 > 0.0) {
                /* turned over, or shrunk to less than GUARD_SHRINK of
                 * what the route's map leaves */
                if (b1 > GUARD_SHRINK * a1 && b2 > GUARD_SHRINK * a2)
                    continue;
            } else if (fmin(b1, b2) >= 1.02 * fmin(a1, a2)) {
                continue; /* folded by the route's map, and not more */
            }
            if (found++ == 0) {
                c->at[2 * k] = 0.25 * (p[n00] + p[n10] + p[n01] + p[n11]);
                c->at[2 * k + 1] = 0.25 * (p[n00 + 1] + p[n10 + 1] + p[n01 + 1] + p[n11 + 1]);
            }
        }
}

static int compare_u64(const void *a, const void *b)
{
    const uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

/* Keeps the share keep of the push within r of (x, y). */
static void unpush(fl_flow *f, double x, double y, double r, double keep)
{
    const double h = f->p.h;
    const long i0 = (long)floor((x - f->x0 - r) / h), i1 = (long)ceil((x - f->x0 + r) / h);
    const long j0 = (long)floor((y - f->y0 - r) / h), j1 = (long)ceil((y - f->y0 + r) / h);
    for (long j = j0; j <= j1; j++)
        for (long i = i0; i <= i1; i++) {
            double nx, ny;
            fl_flow_node_xy(f, i, j, &nx, &ny);
            double *d = push_ref(f, i, j);
            if (d && hypot(nx - x, ny - y) <= r)
                *d *= keep;
        }
}

static fl_status guard_folds(correct_ctx *c, int n_threads, fl_error *err)
{
    fl_flow *f = c->f;
    const double w0 = c->orig[0].w0, reach = GUARD_REACH * f->p.c1;
    fl_status st = FL_OK;
    guard_ctx g = {f, NULL, 0, NULL};
    for (int grid = 0; st == FL_OK && grid < 2; grid++) {
        /* the report's grids: every w0/4 from the frame's corner, and w0
         * made to fit the frame */
        const double fw = f->frame.xmax - f->frame.xmin, fh = f->frame.ymax - f->frame.ymin;
        const double gx = grid ? fw / ceil(fw / w0) : 0.25 * w0;
        const double gy = grid ? fh / ceil(fh / w0) : 0.25 * w0;
        const double spanx = GUARD_BLOCK * gx, spany = GUARD_BLOCK * gy;
        size_t n_keys = 0, cap = 0;
        uint64_t *keys = NULL;
        for (size_t i = 0; st == FL_OK && i < c->n; i++) {
            if (!(c->s[i].push > 0.0))
                continue;
            const long a0 = (long)floor((c->s[i].x - reach - f->frame.xmin) / spanx);
            const long a1 = (long)floor((c->s[i].x + reach - f->frame.xmin) / spanx);
            const long b0 = (long)floor((c->s[i].y - reach - f->frame.ymin) / spany);
            const long b1 = (long)floor((c->s[i].y + reach - f->frame.ymin) / spany);
            for (long b = b0 < 0 ? 0 : b0; b <= b1; b++)
                for (long a = a0 < 0 ? 0 : a0; a <= a1; a++) {
                    if (n_keys == cap) {
                        cap = cap ? 2 * cap : 1024;
                        uint64_t *m = realloc(keys, cap * sizeof *m);
                        if (!m) {
                            st = fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for the corridor's correction");
                            break;
                        }
                        keys = m;
                    }
                    keys[n_keys++] = ((uint64_t)b << 32) | (uint64_t)a;
                }
        }
        if (st == FL_OK && n_keys) {
            qsort(keys, n_keys, sizeof *keys, compare_u64);
            size_t u = 0;
            for (size_t i = 0; i < n_keys; i++)
                if (i == 0 || keys[i] != keys[i - 1])
                    keys[u++] = keys[i];
            guard_block *m = realloc(g.blocks, (g.n + u) * sizeof *m);
            if (!m)
                st = fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for the corridor's correction");
            else {
                g.blocks = m;
                for (size_t i = 0; i < u; i++) {
                    guard_block *bl = &g.blocks[g.n++];
                    bl->x0 = f->frame.xmin + spanx * (double)(keys[i] & 0xffffffffu);
                    bl->y0 = f->frame.ymin + spany * (double)(keys[i] >> 32);
                    bl->gx = gx;
                    bl->gy = gy;
                }
            }
        }
        free(keys);
    }
    if (st == FL_OK && g.n) {
        g.at = malloc(2 * g.n * sizeof *g.at);
        if (!g.at)
            st = fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for the corridor's correction");
    }
    if (st == FL_OK && g.n) {
        fl_watch_stage(f->watch, STAGE_GUARD_WARP, STAGE_GUARD_ROUNDS);
        fl_watch_stage_units(f->watch, (long)g.n);
        fl_parallel_for(g.n, n_threads, guard_warp, &g);
        fl_watch_stage(f->watch, STAGE_GUARD_ROUNDS, 1.0);
        for (int round = 0; round < GUARD_ROUNDS; round++) {
            st = cancelled(f, err);
            if (st != FL_OK)
                break;
            fl_parallel_for(g.n, n_threads, guard_check, &g);
            if ((st = cancelled(f, err)) != FL_OK)
                break;
            size_t n_at = 0;
            for (size_t k = 0; k < g.n; k++)
                if (!isnan(g.at[2 * k])) {
                    /* halved within 2 h in the first rounds, then taken
                     * away within a radius growing by h a round */
                    const int gentle = round < GUARD_HALVING;
                    unpush(f, g.at[2 * k], g.at[2 * k + 1],
                           (gentle ? 2.0 : (double)(round - GUARD_HALVING + 2)) * f->p.h,
                           gentle ? 0.5 : 0.0);
                    n_at++;
                }
            if (!n_at)
                break;
            limit_slope(f);
            if (round == GUARD_ROUNDS - 1)
                fl_flow_push_free(f); /* still folding: no correction */
        }
    }
    free(g.at);
    free(g.blocks);
    return st;
}

fl_status fl_flow_correct(fl_flow *f, const fl_model *model, int n_threads, fl_error *err)
{
    /* the route's flow only (the legs' flow keeps no moved route) */
    if (!f->tiles || !f->n_moved || !(f->p.c1 > f->p.w0))
        return FL_OK;
    size_t n_orig = 0;
    for (size_t i = 0; i < model->n_foci; i++)
        n_orig += model->foci[i].kind == FL_FOCUS_ROUTE;
    if (!n_orig)
        return FL_OK;
    fl_focus *orig = malloc(n_orig * sizeof *orig);
    if (!orig)
        return fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for the corridor's correction");
    n_orig = 0;
    for (size_t i = 0; i < model->n_foci; i++)
        if (model->foci[i].kind == FL_FOCUS_ROUTE)
            orig[n_orig++] = model->foci[i];
    correct_ctx c = {.f = f, .orig = orig, .n_orig = n_orig};
    c.r_orig = 1.02 * orig[0].w0;
    c.r_moved = 1.5 * f->p.c1;
    c.target = 1.005 * f->p.c1;
    fl_status st = grown_index(&c.orig_index, orig, n_orig, c.r_orig, err);
    if (st == FL_OK)
        st = grown_index(&c.moved_index, f->moved, f->n_moved, c.r_moved, err);
    if (st == FL_OK)
        st = edge_samples(&c, err);
    if (st == FL_OK && c.n) {
        c.ask = malloc(c.n * sizeof *c.ask);
        f->push = calloc((size_t)(f->ti * f->tj), sizeof *f->push);
        if (!c.ask || !f->push)
            st = fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for the corridor's correction");
    }
    if (st == FL_OK && c.n) {
        fl_watch_stage(f->watch, 0.0, STAGE_ROUNDS);
        fl_watch_stage_units(f->watch, (long)c.n);
        fl_parallel_for(c.n, n_threads, warp_sample, &c);
        fl_watch_stage(f->watch, STAGE_ROUNDS, STAGE_GUARD_WARP);
        st = cancelled(f, err);
        const double most = f->p.c1 / 3.0;
        for (int round = 0; st == FL_OK && round < CORRECT_ROUNDS; round++) {
            fl_parallel_for(c.n, n_threads, measure_sample, &c);
            if ((st = cancelled(f, err)) != FL_OK)
                break;
            size_t asked = 0;
            for (size_t i = 0; i < c.n; i++) {
                if (c.ask[i] > 0.0 && c.s[i].push < most) {
                    c.s[i].push = fmin(c.s[i].push + c.ask[i], most);
                    asked++;
                }
            }
            if (!asked)
                break;
            st = fill_pushes(f, c.s, c.n, n_threads, err);
        }
        if (st == FL_OK && f->push)
            st = guard_folds(&c, n_threads, err);
    }
    free(c.ask);
    free(c.s);
    fl_flow_box_index_free(&c.orig_index);
    fl_flow_box_index_free(&c.moved_index);
    free(orig);
    return st;
}

void fl_flow_push_free(fl_flow *f)
{
    if (!f->push)
        return;
    for (long k = 0; k < f->ti * f->tj; k++)
        free(f->push[k]);
    free(f->push);
    f->push = NULL;
}
