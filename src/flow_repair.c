/*
 * flow_repair.c: the flow model's local fold repair.
 *
 * The flow of a Lipschitz field is one-to-one, but where it is strongly
 * non-linear over a few metres (the edge of a blocked zone, the bisector
 * of an acute turn, cells astride a sharp route vertex) a grid cell's
 * straight-edged image can still flip. Around every such cell the flow's
 * displacement is blended with a Gaussian-smoothed copy of itself:
 *     P' = P + (1 - k(P)) Delta(P) + k(P) keep(P) S(P),
 * k = 1 within r_in of a folded cell, falling smoothly to 0 at R. The
 * folds are looked for on the node grid, on the grid of cell centres and
 * on cells of 2 h with a node at each corner;
 * each round adds the cells still folded with a radius 1.5 times larger.
 * The copy is smoothed side by side of the route: a node takes only the
 * nodes whose straight line to it crosses no segment of d_s (weights
 * normalised over them), and points read it from their own side
 * (fl_flow_bilinear_near_pair), so that a side of a route line that the flow
 * does not move (blocked by another leg) or moves less does not take the
 * other side's push towards the line.
 * The first rounds' Gaussian is narrow (sigma = h): it keeps most of the
 * displacement, so that what the flow moved out of the corridor stays
 * out. What they leave folded is repaired with a wider one (1.5 h), from
 * a window of r_win again; what those rounds leave folded (up to round
 * sided_rounds) is repaired with the wider one smoothed across the route
 * too, from a window of r_win again. The reference moves to each copy
 * only across the windows of its rounds (so it stays continuous).
 * keep (fl_flow_keep) fades S out towards the route and the frame's
 * border, which never move.
 * k and S live on the nodes and are read bilinearly (S from the point's
 * side near the route), so the map checked here is the map applied.
 * Between the nodes the blend can still fold where it changes fastest:
 * its Jacobian holds (S - Delta) grad k, and S and Delta differ by metres
 * where the map bends strongly; and the flow itself can fold between the
 * nodes where it bends within a cell. So where the map is the nodes'
 * interpolation (every node of the cell beyond 4 h, where the applied map
 * costs no integration) and the flow bends within the cell (the
 * displacement integrated at the cell's centre departs from the mean of
 * its nodes' by repair_bend h or more), a cell also counts as folded when
 * one of its sub-cells of h / repair_sub flips under the map applied
 * (fl_flow_route_disp): the next round widens the window around it.
 * The folded cells are looked for tile by tile on every core, and after
 * the first look only in the tiles that a round's windows reached: a
 * round changes k and the reference nowhere else (fold_scan).
 */
#include "fl_flow.h"
#include "fl_parallel.h"

#include <math.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

static double smoothstep(double t)
{
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    return t * t * (3.0 - 2.0 * t);
}

typedef struct smoothing {
    const double *w; /* kernel weights, 2 radius + 1 */
    long radius;
    int pass;        /* 0: along x into t, 1: along y into s */
    int sided;       /* only the nodes on a node's side of the route */
} smoothing;

/* At most this many segments of d_s within a kernel's reach of a node
 * are looked at. */
#define SMOOTH_SEGMENTS 256

static void smooth_node(fl_flow *f, fl_flow_node *n, long i, long j, double x,
                        double y, void *arg)
{
    const smoothing *sm = arg;
    /* within the kernel's reach of the route, only the nodes on this
     * node's side of it, those whose straight line to it crosses no
     * segment of d_s, take part (weights normalised over them): a side
     * that does not move must not take the other side's push */
    const double h = f->p.h, reach = (double)sm->radius * h;
    size_t seg[SMOOTH_SEGMENTS], n_seg = 0;
    if (sm->sided && n->q < (reach + h) * (reach + h))
        n_seg = fl_flow_segments_in_box(f, i, j, x - reach, y - reach, x + reach,
                                        y + reach, seg, SMOOTH_SEGMENTS);
    double sx = 0.0, sy = 0.0, wsum = 0.0;
    for (long r = -sm->radius; r <= sm->radius; r++) {
        const long mi = sm->pass == 0 ? i + r : i, mj = sm->pass == 0 ? j : j + r;
        const fl_flow_node *m = fl_flow_node_at(f, mi, mj);
        const double w = sm->w[r + sm->radius];
        if (n_seg && r != 0) {
            double mx, my;
            fl_flow_node_xy(f, mi, mj, &mx, &my);
            if (fl_flow_crosses(f, seg, n_seg, x, y, mx, my))
                continue;
        }
        wsum += w;
        if (!m)
            continue; /* beyond the grid nothing moves */
        sx += w * (sm->pass == 0 ? m->dx : m->tx);
        sy += w * (sm->pass == 0 ? m->dy : m->ty);
    }
    if (n_seg) {
        sx /= wsum;
        sy /= wsum;
    }
    if (sm->pass == 0) {
        n->tx = sx;
        n->ty = sy;
    } else {
        n->rx = sx;
        n->ry = sy;
    }
}

/* Smooths every node's displacement into (rx, ry) with a Gaussian of
 * sigma (in metres), truncated at 4 sigma. */
static fl_status smooth_all(fl_flow *f, double sigma, int sided, int n_threads,
                            fl_error *err)
{
    const long radius = (long)(4.0 * sigma / f->p.h + 0.5);
    double *w = malloc((size_t)(2 * radius + 1) * sizeof *w);
    if (!w)
        return fl_set_error(err, FL_ERR_NO_MEMORY,
                            "out of memory for the flow model's repair");
    double sum = 0.0;
    const double s = sigma / f->p.h;
    for (long r = -radius; r <= radius; r++)
        sum += w[r + radius] = exp(-0.5 * (double)(r * r) / (s * s));
    for (long r = -radius; r <= radius; r++)
        w[r + radius] /= sum;
    smoothing sm = {w, radius, 0, sided};
    fl_status st = fl_flow_for_nodes(f, NULL, 0, n_threads, smooth_node, &sm, err);
    sm.pass = 1;
    if (st == FL_OK)
        st = fl_flow_for_nodes(f, NULL, 0, n_threads, smooth_node, &sm, err);
    free(w);
    return st;
}

/* The repaired displacement of node (i, j) (0, 0 where missing). */
static void node_disp(const fl_flow *f, long i, long j, double *dx,
                      double *dy, int *ok)
{
    const fl_flow_node *n = fl_flow_node_at(f, i, j);
    if (!n) {
        *dx = *dy = 0.0;
        *ok = 0;
        return;
    }
    *ok = 1;
    *dx = (1.0 - n->k) * n->border * n->dx + n->k * n->keep * n->sx;
    *dy = (1.0 - n->k) * n->border * n->dy + n->k * n->keep * n->sy;
}

/* The repaired displacement of the centre of cell (i, j). */
static void centre_disp(const fl_flow *f, long i, long j, double *dx,
                        double *dy, int *ok)
{
    const fl_flow_node *n[4] = {
        fl_flow_node_at(f, i, j), fl_flow_node_at(f, i + 1, j),
        fl_flow_node_at(f, i, j + 1), fl_flow_node_at(f, i + 1, j + 1)};
    *dx = *dy = 0.0;
    *ok = 0;
    if (!n[0] || !n[1] || !n[2] || !n[3])
        return;
    *ok = 1;
    double k = 0.0, x, y;
    for (int q = 0; q < 4; q++)
        k += 0.25 * n[q]->k;
    /* the reference as the map reads it there (route_map, flow.c) */
    fl_flow_node_xy(f, i, j, &x, &y);
    x += 0.5 * f->p.h;
    y += 0.5 * f->p.h;
    double sx, sy;
    fl_flow_bilinear_near_pair(f, x, y, offsetof(fl_flow_node, sx),
                               offsetof(fl_flow_node, sy), 0.0, &sx, &sy);
    *dx = (1.0 - k) * n[0]->cx + k * n[0]->ckeep * sx;
    *dy = (1.0 - k) * n[0]->cy + k * n[0]->ckeep * sy;
}

static double cross(const double *a, const double *b, const double *c)
{
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/* Non-zero when the quad p00 p10 p11 p01 (counter-clockwise before the
 * map) has a triangle that is flat or flipped after it. */
static int quad_folded(double p[4][2])
{
    return cross(p[0], p[1], p[2]) <= 0.0 || cross(p[0], p[2], p[3]) <= 0.0;
}

typedef struct centres {
    double *xy;
    size_t n, cap;
    size_t n_coarse; /* of them, cells of 2 h */
} centres;

static int push(centres *c, double x, double y)
{
    if (c->n == c->cap) {
        const size_t want = c->cap ? 2 * c->cap : 256;
        double *g = realloc(c->xy, 2 * want * sizeof *g);
        if (!g)
            return 0;
        c->xy = g;
        c->cap = want;
    }
    c->xy[2 * c->n] = x;
    c->xy[2 * c->n + 1] = y;
    c->n++;
    return 1;
}

/* A cell's corners, counter-clockwise from its lower left: the order of
 * quad_folded. */
static const int corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};

/* The largest sub-cell count of sub_folded. */
#define SUB_MAX 8

/* Whether the map applied flips one of the sub x sub sub-cells of the
 * node grid's cell (i, j), whose corner is (x, y): only where every node
 * lies beyond 4 h, where the map is the nodes' interpolation, and the
 * flow bends within the cell (repair_bend), where the flow and the
 * repair's blend can fold between the nodes. */
static int sub_folded(const fl_flow *f, long i, long j, double x, double y,
                      int sub)
{
    const double h = f->p.h;
    double ax = 0.0, ay = 0.0;
    const fl_flow_node *n0 = NULL;
    for (int q = 0; q < 4; q++) {
        const fl_flow_node *n = fl_flow_node_at(f, i + (q & 1), j + (q >> 1));
        if (!n || n->q < 16.0 * h * h)
            return 0;
        if (q == 0)
            n0 = n;
        ax += 0.25 * n->dx;
        ay += 0.25 * n->dy;
    }
    if (hypot(n0->cx - ax, n0->cy - ay) < f->p.repair_bend * h)
        return 0;
    double p[SUB_MAX + 1][SUB_MAX + 1][2];
    for (int b = 0; b <= sub; b++)
        for (int a = 0; a <= sub; a++) {
            const double px = x + h * a / sub, py = y + h * b / sub;
            double dx, dy;
            fl_flow_route_disp(f, px, py, &dx, &dy);
            p[b][a][0] = px + dx;
            p[b][a][1] = py + dy;
        }
    for (int b = 0; b < sub; b++)
        for (int a = 0; a < sub; a++) {
            double quad[4][2];
            for (int q = 0; q < 4; q++) {
                quad[q][0] = p[b + corner[q][1]][a + corner[q][0]][0];
                quad[q][1] = p[b + corner[q][1]][a + corner[q][0]][1];
            }
            if (quad_folded(quad))
                return 1;
        }
    return 0;
}

/* The repaired images of the corners of the cell of step nodes with
 * node (i, j), at (x, y), at its lower left corner, counter-clockwise
 * (quad_folded's order), and the sum of their displacements' absolute
 * coordinates; 0 where a corner node is missing. */
static int node_quad(const fl_flow *f, long i, long j, int step, double x, double y,
                     double p[4][2], double *moved)
{
    int all = 1;
    *moved = 0.0;
    for (int q = 0; q < 4; q++) {
        double dx, dy;
        int ok;
        node_disp(f, i + step * corner[q][0], j + step * corner[q][1], &dx, &dy, &ok);
        all &= ok;
        *moved += fabs(dx) + fabs(dy);
        p[q][0] = x + (double)step * corner[q][0] * f->p.h + dx;
        p[q][1] = y + (double)step * corner[q][1] * f->p.h + dy;
    }
    return all;
}

/* The centres of the folded cells of both grids in tile t (a, b), in
 * the order of its cells; 0 out of memory. */
static int tile_folds(const fl_flow *f, long t, centres *out)
{
    const double h = f->p.h;
    const int sub = f->p.repair_sub < SUB_MAX ? f->p.repair_sub : SUB_MAX;
    const long a = t % f->ti, b = t / f->ti;
    for (long jj = 0; jj < FL_TILE; jj++)
        for (long ii = 0; ii < FL_TILE; ii++) {
            const long i = a * FL_TILE + ii, j = b * FL_TILE + jj;
            if (i >= f->ni - 1 || j >= f->nj - 1)
                continue;
            double x, y, p[4][2], moved;
            fl_flow_node_xy(f, i, j, &x, &y);
            /* the node grid's cell (i, j) */
            int all = node_quad(f, i, j, 1, x, y, p, &moved);
            const int folded =
                all && ((moved > 0.0 && quad_folded(p)) ||
                        (sub > 0 && sub_folded(f, i, j, x, y, sub)));
            if (folded && !push(out, x + 0.5 * h, y + 0.5 * h))
                return 0;
            /* the dual cell around node (i, j): centres of the cells
             * (i-1, j-1), (i, j-1), (i, j), (i-1, j) */
            all = 1;
            moved = 0.0;
            for (int q = 0; q < 4; q++) {
                double dx, dy;
                int ok;
                const long ci = i - 1 + corner[q][0], cj = j - 1 + corner[q][1];
                centre_disp(f, ci, cj, &dx, &dy, &ok);
                all &= ok;
                moved += fabs(dx) + fabs(dy);
                p[q][0] = x + (corner[q][0] - 0.5) * h + dx;
                p[q][1] = y + (corner[q][1] - 0.5) * h + dy;
            }
            if (all && moved > 0.0 && quad_folded(p) && !push(out, x, y))
                return 0;
            /* the cell of twice the size with node (i, j) at its
             * corner: a map can bend enough over 2 h to flip it while
             * every cell of h stays upright (a report on a grid of
             * 2 h sees that); repaired as far as the rounds go */
            all = node_quad(f, i, j, 2, x, y, p, &moved);
            if (all && moved > 0.0 && quad_folded(p)) {
                if (!push(out, x + h, y + h))
                    return 0;
                out->n_coarse++;
            }
        }
    return 1;
}

/* The repair's scans for folded cells, tile by tile: what each active
 * tile held at the last scan, and which tiles the rounds since may have
 * changed. A cell's fold depends on the nodes within 2 of its corner
 * (the cell, its dual, its cell of 2 h), and a round changes k and the
 * reference only within its windows, so a tile that no window came near
 * holds what it held. */
typedef struct fold_scan {
    const fl_flow *f;
    long n_active;
    long *tiles;           /* the active tiles, in order */
    long *slot;            /* slot of each tile of the grid, -1: inactive */
    centres *of;           /* one per active tile */
    unsigned char *stale;  /* one per active tile: to scan again */
    long *todo;            /* the stale ones' slots */
    atomic_int failed;     /* out of memory in a tile's scan */
} fold_scan;

static void scan_free(fold_scan *sc)
{
    for (long k = 0; sc->of && k < sc->n_active; k++)
        free(sc->of[k].xy);
    free(sc->of);
    free(sc->tiles);
    free(sc->slot);
    free(sc->stale);
    free(sc->todo);
}

/* Every active tile, all stale; 0 out of memory. */
static int scan_init(const fl_flow *f, fold_scan *sc)
{
    const long n_tiles = f->ti * f->tj;
    *sc = (fold_scan){0};
    sc->f = f;
    atomic_init(&sc->failed, 0);
    for (long t = 0; t < n_tiles; t++)
        sc->n_active += f->tiles[t] != NULL;
    const size_t n = sc->n_active ? (size_t)sc->n_active : 1;
    sc->tiles = malloc(n * sizeof *sc->tiles);
    sc->slot = malloc((size_t)(n_tiles ? n_tiles : 1) * sizeof *sc->slot);
    sc->of = calloc(n, sizeof *sc->of);
    sc->stale = malloc(n);
    sc->todo = malloc(n * sizeof *sc->todo);
    if (!sc->tiles || !sc->slot || !sc->of || !sc->stale || !sc->todo)
        return 0;
    long k = 0;
    for (long t = 0; t < n_tiles; t++) {
        sc->slot[t] = f->tiles[t] ? k : -1;
        if (f->tiles[t])
            sc->tiles[k++] = t;
    }
    memset(sc->stale, 1, n);
    return 1;
}

/* Marks stale the tiles that the windows of radius around c's centres
 * reach, with the 2 nodes on which their cells' folds depend. */
static void scan_touch(const fl_flow *f, fold_scan *sc, const centres *c,
                       double radius)
{
    const double span = FL_TILE * f->p.h, grow = radius + 3.0 * f->p.h;
    for (size_t m = 0; m < c->n; m++) {
        const double cx = c->xy[2 * m], cy = c->xy[2 * m + 1];
        long a0 = (long)floor((cx - grow - f->x0) / span);
        long a1 = (long)floor((cx + grow - f->x0) / span);
        long b0 = (long)floor((cy - grow - f->y0) / span);
        long b1 = (long)floor((cy + grow - f->y0) / span);
        a0 = a0 < 0 ? 0 : a0;
        b0 = b0 < 0 ? 0 : b0;
        a1 = a1 >= f->ti ? f->ti - 1 : a1;
        b1 = b1 >= f->tj ? f->tj - 1 : b1;
        for (long b = b0; b <= b1; b++)
            for (long a = a0; a <= a1; a++) {
                const long k = sc->slot[b * f->ti + a];
                if (k >= 0)
                    sc->stale[k] = 1;
            }
    }
}

static void folds_of_tile(void *ctx, size_t i)
{
    fold_scan *sc = ctx;
    const long k = sc->todo[i];
    sc->of[k].n = sc->of[k].n_coarse = 0;
    if (!tile_folds(sc->f, sc->tiles[k], &sc->of[k]))
        atomic_store(&sc->failed, 1);
}

/* Collects the centres of the folded cells of both grids into out, in
 * the tiles' order (the same on any number of threads): the stale tiles
 * scanned again on every core, the others as they were; 0 out of
 * memory. */
static int find_folds(const fl_flow *f, int n_threads, fold_scan *sc, centres *out)
{
    out->n = out->n_coarse = 0;
    if (f->p.repair_scan_all)
        memset(sc->stale, 1, (size_t)sc->n_active);
    size_t n_todo = 0;
    for (long k = 0; k < sc->n_active; k++)
        if (sc->stale[k]) {
            sc->todo[n_todo++] = k;
            sc->stale[k] = 0;
        }
    fl_parallel_for(n_todo, n_threads, folds_of_tile, sc);
    if (atomic_load(&sc->failed))
        return 0;
    for (long k = 0; k < sc->n_active; k++) {
        for (size_t m = 0; m < sc->of[k].n; m++)
            if (!push(out, sc->of[k].xy[2 * m], sc->of[k].xy[2 * m + 1]))
                return 0;
        out->n_coarse += sc->of[k].n_coarse;
    }
    return 1;
}

/* k = max(k, smoothstep((R - d) / (R - r_in))) around every centre, and
 * the reference moved towards this round's smoothed copy by the same
 * weight (the strongest weight of the centres that reach the node). */
static void widen(fl_flow *f, const centres *c, double radius)
{
    const double h = f->p.h, r_in = f->p.r_in;
    const long reach = (long)ceil(radius / h) + 1;
    for (size_t m = 0; m < c->n; m++) {
        const double cx = c->xy[2 * m], cy = c->xy[2 * m + 1];
        const long ci = (long)floor((cx - f->x0) / h);
        const long cj = (long)floor((cy - f->y0) / h);
        for (long j = cj - reach; j <= cj + reach + 1; j++)
            for (long i = ci - reach; i <= ci + reach + 1; i++) {
                fl_flow_node *n = fl_flow_node_at(f, i, j);
                if (!n)
                    continue;
                double x, y;
                fl_flow_node_xy(f, i, j, &x, &y);
                const double d = hypot(x - cx, y - cy);
                if (d >= radius)
                    continue;
                const double k = smoothstep((radius - d) / (radius - r_in));
                if (k > n->k)
                    n->k = k;
                if (k > n->tx)
                    n->tx = k; /* scratch: this round's weight */
            }
    }
}

/* What reference_node does to a node's reference S. */
typedef enum {
    REF_START, /* S = the smoothed copy; clears the scratch */
    REF_CLEAR, /* clears the scratch (the round's weights) */
    REF_TAKE   /* S moves towards the round's smoothed copy by the round's
                * weight (in the scratch tx), which it clears */
} ref_step;

static void reference_node(fl_flow *f, fl_flow_node *n, long i, long j,
                           double x, double y, void *arg)
{
    (void)f;
    (void)i;
    (void)j;
    (void)x;
    (void)y;
    const ref_step step = *(const ref_step *)arg;
    if (step == REF_START) {
        n->sx = n->rx;
        n->sy = n->ry;
    } else if (step == REF_TAKE) {
        n->sx += n->tx * (n->rx - n->sx);
        n->sy += n->tx * (n->ry - n->sy);
    }
    n->tx = 0.0;
}

static fl_status reference_all(fl_flow *f, ref_step step, int n_threads,
                               fl_error *err)
{
    return fl_flow_for_nodes(f, NULL, 0, n_threads, reference_node, &step, err);
}

fl_status fl_flow_repair_around(fl_flow *f, const double *xy, size_t n,
                                double radius, int n_threads, fl_error *err)
{
    const centres c = {(double *)xy, n, n, 0};
    widen(f, &c, radius);
    return reference_all(f, REF_TAKE, n_threads, err);
}

fl_status fl_flow_repair(fl_flow *f, int n_threads, fl_error *err)
{
    centres c = {0};
    fold_scan scan;
    if (!scan_init(f, &scan)) {
        scan_free(&scan);
        return fl_set_error(err, FL_ERR_NO_MEMORY,
                            "out of memory for the flow model's repair");
    }
    fl_status st = smooth_all(f, f->p.sigma, 1, n_threads, err);
    if (st == FL_OK)
        st = reference_all(f, REF_START, n_threads, err);
    double r = f->p.r_win;
    f->repair_rounds = 0;
    while (st == FL_OK) {
        if (!find_folds(f, n_threads, &scan, &c)) {
            st = fl_set_error(err, FL_ERR_NO_MEMORY,
                              "out of memory for the flow model's repair");
            break;
        }
        if (c.n == 0 || f->repair_rounds == f->p.repair_iterations)
            break;
        /* folds that the gentle rounds left: smoothed more strongly, from
         * a small window again; those that this left, across the route
         * too, from a small window again */
        if (f->repair_rounds == f->p.gentle_rounds ||
            f->repair_rounds == f->p.sided_rounds) {
            st = smooth_all(f, f->p.sigma_strong,
                            f->repair_rounds < f->p.sided_rounds, n_threads, err);
            if (st == FL_OK)
                st = reference_all(f, REF_CLEAR, n_threads, err);
            if (st != FL_OK)
                break;
            r = f->p.r_win;
        }
        widen(f, &c, r);
        scan_touch(f, &scan, &c, r);
        st = reference_all(f, REF_TAKE, n_threads, err);
        r *= 1.5;
        f->repair_rounds++;
    }
    /* a cell of 2 h can stay flipped by the curvature of a map that is
     * one-to-one (its Jacobian positive): only cells of h count as left */
    if (st == FL_OK)
        f->folds_left = (long)(c.n - c.n_coarse);
    free(c.xy);
    scan_free(&scan);
    return st;
}
