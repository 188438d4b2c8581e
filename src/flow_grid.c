/*
 * flow_grid.c: the flow model's node grid. Tiles of FL_TILE x FL_TILE nodes
 * are allocated only within reach of the route, and the smooth route
 * distance is sampled there once; everything else reads it back through
 * a cubic convolution (value and gradient) or bilinearly.
 */
#include "fl_flow.h"

#include <math.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdlib.h>

fl_flow_node *fl_flow_node_at(const fl_flow *f, long i, long j)
{
    if (i < 0 || j < 0 || i >= f->ni || j >= f->nj)
        return NULL;
    fl_flow_node *t = f->tiles[(j / FL_TILE) * f->ti + i / FL_TILE];
    return t ? &t[(j % FL_TILE) * FL_TILE + i % FL_TILE] : NULL;
}

void fl_flow_node_xy(const fl_flow *f, long i, long j, double *x, double *y)
{
    *x = f->x0 + (double)i * f->p.h;
    *y = f->y0 + (double)j * f->p.h;
}

/* Keys' cubic convolution weights (a = -1/2) and their t-derivatives for
 * the nodes -1, 0, 1, 2 of a cell, t in [0, 1). */
static void keys(double t, double w[4], double dw[4])
{
    const double t2 = t * t, t3 = t2 * t;
    w[0] = 0.5 * (-t3 + 2.0 * t2 - t);
    w[1] = 0.5 * (3.0 * t3 - 5.0 * t2 + 2.0);
    w[2] = 0.5 * (-3.0 * t3 + 4.0 * t2 + t);
    w[3] = 0.5 * (t3 - t2);
    dw[0] = 0.5 * (-3.0 * t2 + 4.0 * t - 1.0);
    dw[1] = 0.5 * (9.0 * t2 - 10.0 * t);
    dw[2] = 0.5 * (-9.0 * t2 + 8.0 * t + 1.0);
    dw[3] = 0.5 * (3.0 * t2 - 2.0 * t);
}

/* The 4x4 nodes around (x, y) and the cubic convolution's weights along
 * x and y (and their derivatives); 0 where a node is missing. */
typedef struct stencil {
    const fl_flow_node *n[4][4]; /* [row b][column a] */
    double wx[4], dwx[4], wy[4], dwy[4];
} stencil;

static int stencil_at(const fl_flow *f, double x, double y, stencil *st)
{
    const double u = (x - f->x0) / f->p.h, v = (y - f->y0) / f->p.h;
    if (!(u >= 1.0 && v >= 1.0 && u < (double)(f->ni - 2) &&
          v < (double)(f->nj - 2)))
        return 0;
    const long i = (long)u, j = (long)v;
    const long ti = (i - 1) / FL_TILE, tj = (j - 1) / FL_TILE;
    const fl_flow_node *tile = f->tiles[tj * f->ti + ti];
    if (tile && (i + 2) / FL_TILE == ti && (j + 2) / FL_TILE == tj) {
        /* all 16 in one tile (most of the time) */
        const fl_flow_node *n0 =
            tile + ((j - 1) % FL_TILE) * FL_TILE + (i - 1) % FL_TILE;
        for (int b = 0; b < 4; b++)
            for (int a = 0; a < 4; a++)
                st->n[b][a] = n0 + b * FL_TILE + a;
    } else {
        for (int b = 0; b < 4; b++)
            for (int a = 0; a < 4; a++) {
                st->n[b][a] = fl_flow_node_at(f, i - 1 + a, j - 1 + b);
                if (!st->n[b][a])
                    return 0;
            }
    }
    keys(u - (double)i, st->wx, st->dwx);
    keys(v - (double)j, st->wy, st->dwy);
    return 1;
}

int fl_flow_sample(const fl_flow *f, double x, double y, double *c,
                   double *gx, double *gy)
{
    stencil st;
    if (!stencil_at(f, x, y, &st))
        return 0;
    double q = 0.0, qx = 0.0, qy = 0.0;
    for (int b = 0; b < 4; b++) {
        double row = 0.0, drow = 0.0;
        for (int a = 0; a < 4; a++) {
            row += st.wx[a] * st.n[b][a]->q;
            drow += st.dwx[a] * st.n[b][a]->q;
        }
        q += st.wy[b] * row;
        qx += st.wy[b] * drow;
        qy += st.dwy[b] * row;
    }
    if (q < 1e-18)
        q = 1e-18;
    const double cc = sqrt(q);
    *c = cc;
    *gx = qx / f->p.h / (2.0 * cc);
    *gy = qy / f->p.h / (2.0 * cc);
    return 1;
}

int fl_flow_interp_disp(const fl_flow *f, double x, double y, double *dx,
                        double *dy)
{
    stencil st;
    if (!stencil_at(f, x, y, &st))
        return 0;
    double sx = 0.0, sy = 0.0;
    for (int b = 0; b < 4; b++) {
        double rx = 0.0, ry = 0.0;
        for (int a = 0; a < 4; a++) {
            rx += st.wx[a] * st.n[b][a]->dx;
            ry += st.wx[a] * st.n[b][a]->dy;
        }
        sx += st.wy[b] * rx;
        sy += st.wy[b] * ry;
    }
    *dx = sx;
    *dy = sy;
    return 1;
}

int fl_flow_sample_exact(const fl_flow *f, double x, double y, double *c,
                         double *gx, double *gy)
{
    const double u = (x - f->x0) / f->p.h, v = (y - f->y0) / f->p.h;
    if (!(u >= 0.0 && v >= 0.0 && u < (double)f->ni && v < (double)f->nj))
        return 0;
    const long t = ((long)v / FL_TILE) * f->ti + (long)u / FL_TILE;
    if (!f->tiles[t])
        return 0;
    /* the terms' own gradients: one pass over them (on the route c = 0
     * with no direction, and nothing moves) */
    return fl_sdist_eval_near_grad(&f->field, &f->near[t], x, y, c, gx, gy);
}

typedef struct tiles_job {
    fl_flow *flow;
    const size_t *tiles;
    fl_flow_node_fn fn;
    void *arg;
} tiles_job;

/* fn on every node of tile t. */
static void for_tile_nodes(fl_flow *f, size_t t, fl_flow_node_fn fn, void *arg)
{
    const long a = (long)(t % (size_t)f->ti), b = (long)(t / (size_t)f->ti);
    for (long jj = 0; jj < FL_TILE; jj++)
        for (long ii = 0; ii < FL_TILE; ii++) {
            const long i = a * FL_TILE + ii, j = b * FL_TILE + jj;
            double x, y;
            fl_flow_node_xy(f, i, j, &x, &y);
            fn(f, &f->tiles[t][jj * FL_TILE + ii], i, j, x, y, arg);
        }
}

static void run_tile(void *ctx, size_t k)
{
    tiles_job *job = ctx;
    if (fl_watch_stopped(job->flow->watch))
        return; /* cancelled: the loop runs out at once */
    for_tile_nodes(job->flow, job->tiles[k], job->fn, job->arg);
    fl_watch_step(job->flow->watch);
}

/* FL_ERR_CANCELLED when the set-up was asked to stop (its loops then left
 * their work undone), else FL_OK. */
static fl_status cancelled(const fl_flow *f, fl_error *err)
{
    return fl_watch_stopped(f->watch)
               ? fl_set_error(err, FL_ERR_CANCELLED, "the flow model's set-up was cancelled")
               : FL_OK;
}

fl_status fl_flow_for_nodes(fl_flow *f, const size_t *tiles, size_t n,
                            int n_threads, fl_flow_node_fn fn, void *arg,
                            fl_error *err)
{
    size_t *all = NULL;
    if (!tiles) {
        all = malloc((size_t)(f->ti * f->tj) * sizeof *all);
        if (!all)
            return fl_set_error(err, FL_ERR_NO_MEMORY,
                                "out of memory for the flow model");
        n = 0;
        for (long k = 0; k < f->ti * f->tj; k++)
            if (f->tiles[k])
                all[n++] = (size_t)k;
        tiles = all;
    }
    tiles_job job = {f, tiles, fn, arg};
    fl_watch_stage_units(f->watch, (long)n);
    fl_parallel_for(n, n_threads, run_tile, &job);
    free(all);
    return cancelled(f, err);
}

static double field_of(const fl_flow_node *n, size_t field)
{
    return *(const double *)(const void *)((const char *)n + field);
}

/* The cell of (x, y) and the offsets in it; 0 outside the grid. */
static int cell_at(const fl_flow *f, double x, double y, long *i, long *j, double *s,
                   double *t)
{
    const double u = (x - f->x0) / f->p.h, v = (y - f->y0) / f->p.h;
    if (!(u >= 0.0 && v >= 0.0 && u < (double)(f->ni - 1) &&
          v < (double)(f->nj - 1)))
        return 0;
    *i = (long)u;
    *j = (long)v;
    *s = u - (double)*i;
    *t = v - (double)*j;
    return 1;
}

/* The four nodes of the cell of (x, y), n[q] at (i + (q & 1), j + (q >> 1)),
 * and the offsets in it; 0 outside the grid or where a node is missing. */
static int cell_nodes(const fl_flow *f, double x, double y, long *i, long *j,
                      double *s, double *t, const fl_flow_node *n[4])
{
    if (!cell_at(f, x, y, i, j, s, t))
        return 0;
    for (int q = 0; q < 4; q++)
        if (!(n[q] = fl_flow_node_at(f, *i + (q & 1), *j + (q >> 1))))
            return 0;
    return 1;
}

/* How a cell's nodes are read. */
typedef enum { READ_PLAIN, READ_SIDE, READ_NEAR } cell_read;

static void read_cell(const fl_flow *f, double x, double y, const size_t *fields,
                      int k, const double *missing, cell_read how, double *out);

double fl_flow_bilinear(const fl_flow *f, double x, double y, size_t field,
                        double missing)
{
    double v;
    read_cell(f, x, y, &field, 1, &missing, READ_PLAIN, &v);
    return v;
}

int fl_flow_crosses(const fl_flow *f, const size_t *seg, size_t n, double px,
                    double py, double qx, double qy)
{
    for (size_t k = 0; k < n; k++) {
        const double *s = f->field.seg + FL_SEG * seg[k];
        /* P and Q on either side of the segment's line or on it, and its
         * ends on either side of PQ's or on it */
        const double ex = s[2] - s[0], ey = s[3] - s[1];
        const double p_side = ex * (py - s[1]) - ey * (px - s[0]);
        const double q_side = ex * (qy - s[1]) - ey * (qx - s[0]);
        const double a_side = (qx - px) * (s[1] - py) - (qy - py) * (s[0] - px);
        const double b_side = (qx - px) * (s[3] - py) - (qy - py) * (s[2] - px);
        if (p_side == 0.0 && q_side == 0.0) {
            /* on the segment's line: whether the two overlap */
            const double tp = (px - s[0]) * ex + (py - s[1]) * ey;
            const double tq = (qx - s[0]) * ex + (qy - s[1]) * ey;
            const double len2 = ex * ex + ey * ey;
            if (fmax(tp, tq) >= 0.0 && fmin(tp, tq) <= len2)
                return 1;
        } else if (p_side * q_side <= 0.0 && a_side * b_side <= 0.0) {
            return 1;
        }
    }
    return 0;
}

size_t fl_flow_segments_in_box(const fl_flow *f, long i, long j, double x0,
                               double y0, double x1, double y1, size_t *seg,
                               size_t max)
{
    if (i < 0 || j < 0 || i >= f->ni || j >= f->nj)
        return 0;
    const fl_sdist_near *near = &f->near[(j / FL_TILE) * f->ti + i / FL_TILE];
    size_t n = 0;
    for (size_t k = 0; k < near->n_seg && n < max; k++) {
        const double *g = f->field.seg + FL_SEG * near->seg[k];
        /* g[7..10]: the segment's box */
        if (g[9] >= x0 && g[7] <= x1 && g[10] >= y0 && g[8] <= y1)
            seg[n++] = near->seg[k];
    }
    return n;
}

/* Reads fields[0..k) (k at most 3) of the cell of (x, y) into out[]
 * (missing[m] where there is no cell). */
static void read_cell(const fl_flow *f, double x, double y, const size_t *fields,
                      int k, const double *missing, cell_read how, double *out)
{
    long i, j;
    double s, t;
    const fl_flow_node *n[4];
    if (!cell_nodes(f, x, y, &i, &j, &s, &t, n)) {
        for (int m = 0; m < k; m++)
            out[m] = missing[m];
        return;
    }
    if (how == READ_NEAR) {
        /* a cell that the route meets, or whose nodes lie within h/4 of
         * it, has a node nearer than 2 h; elsewhere both readings are the
         * same */
        how = READ_PLAIN;
        for (int q = 0; q < 4; q++)
            if (n[q]->q < 4.0 * f->p.h * f->p.h)
                how = READ_SIDE;
    }
    if (how == READ_PLAIN) {
        for (int m = 0; m < k; m++)
            out[m] = (1.0 - t) * ((1.0 - s) * field_of(n[0], fields[m]) +
                                  s * field_of(n[1], fields[m])) +
                     t * ((1.0 - s) * field_of(n[2], fields[m]) +
                          s * field_of(n[3], fields[m]));
        return;
    }
    /* the segments of d_s that meet the cell (its nodes' tile lists the
     * terms near it), where every line from (x, y) to a node lies */
    double x0, y0;
    fl_flow_node_xy(f, i, j, &x0, &y0);
    size_t seg[FL_CELL_SEGMENTS];
    const size_t n_seg = fl_flow_segments_in_box(f, i, j, x0, y0, x0 + f->p.h,
                                                 y0 + f->p.h, seg,
                                                 FL_CELL_SEGMENTS);
    double sum[3] = {0.0, 0.0, 0.0}, wsum = 0.0;
    for (int q = 0; q < 4; q++) {
        const int a = q & 1, b = q >> 1;
        double nx, ny;
        fl_flow_node_xy(f, i + a, j + b, &nx, &ny);
        if (!fl_flow_crosses(f, seg, n_seg, x, y, nx, ny)) {
            /* a node next to the route traced its cap from where the
             * spline of d_s is poor: within h/4 of it, it counts less */
            const double u = sqrt(n[q]->q) / (0.25 * f->p.h);
            const double trust = u >= 1.0 ? 1.0 : u * u * (3.0 - 2.0 * u);
            const double w = trust * (a ? s : 1.0 - s) * (b ? t : 1.0 - t);
            for (int m = 0; m < k; m++)
                sum[m] += w * field_of(n[q], fields[m]);
            wsum += w;
        }
    }
    for (int m = 0; m < k; m++)
        out[m] = wsum > 0.0 ? sum[m] / wsum : 0.0;
}

double fl_flow_bilinear_side(const fl_flow *f, double x, double y, size_t field,
                             double missing)
{
    double v;
    read_cell(f, x, y, &field, 1, &missing, READ_SIDE, &v);
    return v;
}

void fl_flow_bilinear_fields(const fl_flow *f, double x, double y, const size_t *fields,
                             int k, const double *missing, int side, double *out)
{
    read_cell(f, x, y, fields, k, missing, side ? READ_SIDE : READ_PLAIN, out);
}

void fl_flow_bilinear_near_pair(const fl_flow *f, double x, double y,
                                size_t field_a, size_t field_b, double missing,
                                double *a, double *b)
{
    const size_t fields[2] = {field_a, field_b};
    const double none[2] = {missing, missing};
    double v[2];
    read_cell(f, x, y, fields, 2, none, READ_NEAR, v);
    *a = v[0];
    *b = v[1];
}

/* Filling tiles: each lists the terms within the field's window of it,
 * then samples d_s at its nodes from them. */
typedef struct fill_job {
    fl_flow *flow;
    const size_t *tiles;
    atomic_int failed; /* out of memory for a tile's list */
} fill_job;

static void fill_node(fl_flow *f, fl_flow_node *n, long i, long j, double x,
                      double y, void *arg)
{
    (void)i;
    (void)j;
    const double cap = 4.0 * f->p.fmax;
    double d = fl_sdist_eval_near(&f->field, arg, x, y);
    if (d > cap)
        d = cap;
    *n = (fl_flow_node){.q = d * d, .ell = f->p.fmax};
}

static void fill_tile(void *ctx, size_t k)
{
    fill_job *job = ctx;
    fl_flow *f = job->flow;
    const size_t t = job->tiles[k];
    if (fl_watch_stopped(f->watch))
        return;
    const long a = (long)(t % (size_t)f->ti), b = (long)(t / (size_t)f->ti);
    const double side = FL_TILE * f->p.h;
    fl_sdist_near terms;
    if (fl_sdist_near_init(&terms, &f->field, f->x0 + ((double)a + 0.5) * side,
                           f->y0 + ((double)b + 0.5) * side,
                           side * 0.7071067811865476, f->field.r1, f->field.r2,
                           NULL) != FL_OK) {
        atomic_store(&job->failed, 1);
        return;
    }
    for_tile_nodes(f, t, fill_node, &terms);
    fl_sdist_near_free(&terms);
    fl_watch_step(f->watch);
}

/* Allocates and fills the listed tiles. */
static fl_status activate(fl_flow *f, size_t *list, size_t n, int n_threads,
                          fl_error *err)
{
    for (size_t k = 0; k < n; k++) {
        f->tiles[list[k]] =
            malloc((size_t)FL_TILE * FL_TILE * sizeof(fl_flow_node));
        if (!f->tiles[list[k]])
            return fl_set_error(err, FL_ERR_NO_MEMORY,
                                "out of memory for the flow model's grid");
    }
    fill_job job = {.flow = f, .tiles = list};
    atomic_init(&job.failed, 0);
    fl_watch_stage_units(f->watch, (long)n);
    fl_parallel_for(n, n_threads, fill_tile, &job);
    if (atomic_load(&job.failed))
        return fl_set_error(err, FL_ERR_NO_MEMORY,
                            "out of memory for the flow model's grid");
    return cancelled(f, err);
}

/* Non-zero when a node of active tile (a, b) within 4 nodes of its side
 * towards (a + da, b + db) lies below level `level`. */
static int low_near_side(const fl_flow *f, long a, long b, int da, int db,
                         double level)
{
    const fl_flow_node *t = f->tiles[b * f->ti + a];
    const double l2 = level * level;
    for (long jj = 0; jj < FL_TILE; jj++) {
        if ((db < 0 && jj >= 4) || (db > 0 && jj < FL_TILE - 4))
            continue;
        for (long ii = 0; ii < FL_TILE; ii++) {
            if ((da < 0 && ii >= 4) || (da > 0 && ii < FL_TILE - 4))
                continue;
            if (t[jj * FL_TILE + ii].q < l2)
                return 1;
        }
    }
    return 0;
}

fl_status fl_flow_grid_build(fl_flow *f, int n_threads, fl_error *err)
{
    const size_t nt = (size_t)f->ti * (size_t)f->tj;
    f->tiles = calloc(nt, sizeof *f->tiles);
    size_t *list = malloc(nt * sizeof *list);
    unsigned char *want = calloc(nt, 1);
    fl_status st = FL_OK;
    if (!f->tiles || !list || !want) {
        st = fl_set_error(err, FL_ERR_NO_MEMORY,
                          "out of memory for the flow model's grid");
        goto done;
    }
    const double h = f->p.h, side = FL_TILE * h;
    const double reach = f->p.band + 6.0 * h + side * 0.7071067811865476;
    size_t n = 0;
    for (long b = 0; b < f->tj; b++)
        for (long a = 0; a < f->ti; a++) {
            const double cx = f->x0 + ((double)a + 0.5) * side;
            const double cy = f->y0 + ((double)b + 0.5) * side;
            if (fl_sdist_route_distance(&f->field, cx, cy) < reach)
                list[n++] = (size_t)(b * f->ti + a);
        }
    /* Grow until every node near the region's border is beyond the band:
     * d_s is a soft minimum and can lie below the true distance. */
    while (n > 0) {
        st = activate(f, list, n, n_threads, err);
        if (st != FL_OK)
            goto done;
        n = 0;
        for (long b = 0; b < f->tj; b++)
            for (long a = 0; a < f->ti; a++) {
                if (!f->tiles[b * f->ti + a])
                    continue;
                for (int db = -1; db <= 1; db++)
                    for (int da = -1; da <= 1; da++) {
                        const long na = a + da, nb = b + db;
                        if ((da == 0 && db == 0) || na < 0 || nb < 0 ||
                            na >= f->ti || nb >= f->tj)
                            continue;
                        const size_t k = (size_t)(nb * f->ti + na);
                        if (f->tiles[k] || want[k])
                            continue;
                        if (low_near_side(f, a, b, da, db,
                                          f->p.band + 4.0 * h)) {
                            want[k] = 1;
                            list[n++] = k;
                        }
                    }
            }
    }
    /* the terms near every tile, for the exact d_s near the route */
    if (st == FL_OK) {
        f->near = calloc(nt, sizeof *f->near);
        if (!f->near)
            st = fl_set_error(err, FL_ERR_NO_MEMORY,
                              "out of memory for the flow model's grid");
        for (size_t k = 0; st == FL_OK && k < nt; k++) {
            if (!f->tiles[k])
                continue;
            const long a = (long)(k % (size_t)f->ti), b = (long)(k / (size_t)f->ti);
            st = fl_sdist_near_init(&f->near[k], &f->field,
                                    f->x0 + ((double)a + 0.5) * side,
                                    f->y0 + ((double)b + 0.5) * side,
                                    side * 0.7071067811865476, f->p.near_r1,
                                    f->p.near_r2, err);
        }
    }
done:
    free(list);
    free(want);
    return st;
}
