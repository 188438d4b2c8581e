/*
 * flow_cap.c: the blockage cap of a gradient line. Followed from the route
 * outwards, a gradient line of d_s runs freely where |grad d_s| is near 1
 * and meets the lines of another leg head on where |grad d_s| drops (the
 * ridge between two legs). The blockage B(c) = int_0^c beta(|g|) dc' with
 * beta = smoothstep((g_hi - |g|) / (g_hi - g_lo)) measures that; the cap is
 * the level where B reaches b_star, where the line leaves the frame, or
 * fmax. B is the integral of a continuous function, so the cap changes
 * continuously from one line to the next.
 *
 * The same traces give the levels at which the line is c0 and
 * reach_margin c1 long from the route (its arc length, the integral of
 * dc / |grad d_s|): the level map's start and target (flow.c), so that
 * the corridor is measured as a distance, where d_s runs lower than the
 * distance to the route (bends, vertices, other legs).
 *
 * The cap can still change within a few metres across lines: the lines that
 * pass through the blocked core inside a concave corner of the route, or
 * at the end of a ridge between legs, are capped low and carry that cap
 * out as a thin ray, 100 m and more, beside lines that run free, and the
 * map shears across the ray (a crease that folds 1 m cells; Helsinki's
 * derived helsinki_b route had one 130 m long). Away from the route the
 * caps are therefore smoothed across the lines (fl_flow_smooth_caps).
 */
#include "fl_flow.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>

static double beta(const fl_flow_params *p, double g2)
{
    return fl_smoothstep((p->g_hi - sqrt(g2)) / (p->g_hi - p->g_lo));
}

static double border_distance(const fl_frame *fr, double x, double y)
{
    double b = x - fr->xmin;
    if (fr->xmax - x < b)
        b = fr->xmax - x;
    if (y - fr->ymin < b)
        b = y - fr->ymin;
    if (fr->ymax - y < b)
        b = fr->ymax - y;
    return b;
}

/* A line that ends before it is long enough: the level it would reach at
 * the slope it had on average. */
static void extrapolate_reach(double *reach, const int *reached, const double *target,
                              double level, double arc, const fl_flow_params *p)
{
    const double full[2] = {p->c0, p->c1};
    for (int q = 0; q < 2; q++) {
        if (reached[q])
            continue;
        double r = arc > 0.0 ? level * target[q] / arc : full[q];
        reach[q] = r < full[q] ? r : full[q];
    }
}

double fl_flow_trace_cap(const fl_flow *f, double x, double y, int *by_frame,
                         double *reach)
{
    *by_frame = 0;
    /* the levels where the line is c0 and c1 long from the route */
    const double target[2] = {f->p.c0, f->p.reach_margin * f->p.c1};
    reach[0] = f->p.c0;
    reach[1] = f->p.c1;
    const fl_flow_params *p = &f->p;
    const double floor_level = 0.5 * p->h, gmin2 = p->gmin * p->gmin;
    double c, gx, gy;
    if (!fl_flow_sample(f, x, y, &c, &gx, &gy))
        return p->fmax;
    double blocked = 0.0;
    /* levels and arc lengths from X down the line */
    double lv[401], ar[401];
    int n_lv = 1;
    lv[0] = c;
    ar[0] = 0.0;

    /* Backwards, down to the route: the blockage below X. */
    double bx = x, by = y, cc = c;
    for (int it = 0; it < 400 && cc > floor_level; it++) {
        double hx, hy, c2;
        if (!fl_flow_sample(f, bx, by, &cc, &gx, &gy))
            break;
        double dc = 0.25 * p->h + 0.05 * cc;
        if (dc > cc - 0.9 * floor_level)
            dc = cc - 0.9 * floor_level;
        if (!(dc > 0.0))
            break;
        double g2 = gx * gx + gy * gy;
        if (g2 < gmin2)
            g2 = gmin2;
        if (!fl_flow_sample(f, bx - 0.5 * dc * gx / g2, by - 0.5 * dc * gy / g2,
                            &c2, &hx, &hy))
            break;
        double h2 = hx * hx + hy * hy;
        blocked += beta(p, h2) * dc;
        if (h2 < gmin2)
            h2 = gmin2;
        bx -= dc * hx / h2;
        by -= dc * hy / h2;
        cc -= dc;
        lv[n_lv] = cc;
        ar[n_lv] = ar[n_lv - 1] + dc / sqrt(h2);
        n_lv++;
    }
    /* the line's length from the route up to X (the rest below the last
     * level taken as straight) */
    const double arc_x = ar[n_lv - 1] + (cc > 0.0 ? cc : 0.0);
    double arc = arc_x;
    int reached[2] = {0, 0};
    for (int q = 0; q < 2; q++) {
        if (arc_x < target[q])
            continue;
        for (int k = 1; k < n_lv; k++)
            if (arc_x - ar[k] <= target[q]) {
                const double a0 = arc_x - ar[k - 1], a1 = arc_x - ar[k];
                const double t = a0 > a1 ? (a0 - target[q]) / (a0 - a1) : 0.0;
                reach[q] = lv[k - 1] + t * (lv[k] - lv[k - 1]);
                reached[q] = 1;
                break;
            }
        if (!reached[q]) {
            /* in the straight remainder below the last level taken, where
             * the level is the arc length from the route */
            reach[q] = target[q];
            reached[q] = 1;
        }
    }
    if (blocked >= p->b_star) {
        extrapolate_reach(reach, reached, target, c, arc_x, p);
        return c; /* blocked below X: X stays where it is */
    }

    /* Forwards, until the blockage is used up, the frame or fmax. */
    double fx = x, fy = y, ell = p->fmax;
    for (int it = 0; it < 800; it++) {
        double hx, hy, c2;
        if (!fl_flow_sample(f, fx, fy, &cc, &gx, &gy)) {
            ell = cc < p->fmax ? cc : p->fmax;
            *by_frame = cc < p->fmax; /* the grid ends: as at the frame */
            break;
        }
        if (border_distance(&f->frame, fx, fy) <= 0.0 || cc >= p->fmax) {
            ell = cc < p->fmax ? cc : p->fmax;
            *by_frame = cc < p->fmax;
            break;
        }
        const double dc = 0.25 * p->h + 0.05 * cc;
        double g2 = gx * gx + gy * gy;
        if (g2 < gmin2)
            g2 = gmin2;
        if (!fl_flow_sample(f, fx + 0.5 * dc * gx / g2, fy + 0.5 * dc * gy / g2,
                            &c2, &hx, &hy)) {
            ell = cc < p->fmax ? cc : p->fmax;
            *by_frame = cc < p->fmax;
            break;
        }
        double h2 = hx * hx + hy * hy;
        /* the blockage counts from the backward pass's floor level on, as
         * below X: on the route itself d_s has no direction */
        const double b = cc < floor_level ? 0.0 : beta(p, h2);
        if (b > 0.0 && (p->b_star - blocked) / b < dc) {
            const double hit = cc + (p->b_star - blocked) / b;
            ell = hit < p->fmax ? hit : p->fmax;
            break;
        }
        blocked += b * dc;
        if (h2 < gmin2)
            h2 = gmin2;
        for (int q = 0; q < 2; q++)
            if (!reached[q] && arc + dc / sqrt(h2) >= target[q]) {
                reach[q] = cc + dc * (target[q] - arc) / (dc / sqrt(h2));
                reached[q] = 1;
            }
        arc += dc / sqrt(h2);
        fx += dc * hx / h2;
        fy += dc * hy / h2;
    }
    extrapolate_reach(reach, reached, target, cc, arc, p);
    const double lo = c > p->fmax ? c : p->fmax;
    return ell < lo ? ell : lo;
}

/* The caps' smoothing: a separable Gaussian of the nodes' caps (pass 0
 * along x into tx, pass 1 along y into ty), then (pass 2) each node's cap
 * moved towards it by its weight at the node's level. */
typedef struct cap_smoothing {
    const double *w; /* kernel weights, 2 radius + 1 */
    long radius;
    int pass;
} cap_smoothing;

/* One pass of the Gaussian at node n (i, j): along x (pass 0) or y
 * (pass 1), fields[0..k) (k at most 2; offsets in fl_flow_node) of the
 * nodes in reach into out[]. The nodes below half this node's level are
 * left out (the weights normalised over the others), so that the values
 * of the route's own side are not mixed with those across it or next to
 * it; so are the nodes beyond the grid. The node itself always counts. */
static void gaussian_pass(const fl_flow *f, const cap_smoothing *sm,
                          const fl_flow_node *n, long i, long j, const size_t *fields,
                          int k, double *out)
{
    double sum[2] = {0.0, 0.0}, wsum = 0.0;
    for (long r = -sm->radius; r <= sm->radius; r++) {
        const fl_flow_node *m =
            sm->pass == 0 ? fl_flow_node_at(f, i + r, j) : fl_flow_node_at(f, i, j + r);
        if (!m || m->q < 0.25 * n->q)
            continue;
        const double w = sm->w[r + sm->radius];
        for (int c = 0; c < k; c++)
            sum[c] += w * *(const double *)((const char *)m + fields[c]);
        wsum += w;
    }
    for (int c = 0; c < k; c++)
        out[c] = sum[c] / wsum;
}

/* Runs the three passes of node_fn with a Gaussian of sigma (in node
 * spacings) on every core. */
static fl_status smooth_nodes(fl_flow *f, double sigma, fl_flow_node_fn node_fn,
                              int n_threads, const char *what, fl_error *err)
{
    const long radius = (long)(4.0 * sigma + 0.5);
    double *w = malloc((size_t)(2 * radius + 1) * sizeof *w);
    if (!w)
        return fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for the flow model's %s",
                            what);
    double sum = 0.0;
    for (long r = -radius; r <= radius; r++)
        sum += w[r + radius] = exp(-0.5 * (double)(r * r) / (sigma * sigma));
    for (long r = -radius; r <= radius; r++)
        w[r + radius] /= sum;
    cap_smoothing sm = {w, radius, 0};
    fl_status st = FL_OK;
    for (; st == FL_OK && sm.pass < 3; sm.pass++)
        st = fl_flow_for_nodes(f, NULL, 0, n_threads, node_fn, &sm, err);
    free(w);
    return st;
}

static void smooth_cap_node(fl_flow *f, fl_flow_node *n, long i, long j, double x,
                            double y, void *arg)
{
    (void)x;
    (void)y;
    const cap_smoothing *sm = arg;
    const fl_flow_params *p = &f->p;
    if (sm->pass == 2) {
        /* full weight from cap_hi up to cap_top - cap_fade, none from
         * cap_top on: next to the fade's end a cap raised a little moves
         * what stood still before, up to the grid's edge */
        const double c = sqrt(n->q);
        const double weight = fl_smoothstep((c - p->cap_lo) / (p->cap_hi - p->cap_lo)) *
                              fl_smoothstep((p->cap_top - c) / p->cap_fade);
        double smooth = n->ty;
        if (n->rx != 0.0 && smooth > n->ell)
            smooth = n->ell; /* a line that leaves the frame ends there */
        n->ell += weight * (smooth - n->ell);
        return;
    }
    const size_t field = sm->pass == 0 ? offsetof(fl_flow_node, ell) : offsetof(fl_flow_node, tx);
    gaussian_pass(f, sm, n, i, j, &field, 1, sm->pass == 0 ? &n->tx : &n->ty);
}

fl_status fl_flow_smooth_caps(fl_flow *f, int n_threads, fl_error *err)
{
    return smooth_nodes(f, f->p.cap_sigma / f->p.h, smooth_cap_node, n_threads,
                        "fade lengths", err);
}

/* The levels of the level map's start and target, smoothed across the
 * lines at every level: the same separable Gaussian as the caps' (reach
 * into tx and ty, reach0 into sx and sy, then back), of reach_sigma.
 * Taken from each node's own line alone, they change from line to line
 * where the route's vertices are dense, and the map, stretched ninefold
 * next to the route, shears with them (docs/quality.md). */
static void smooth_reach_node(fl_flow *f, fl_flow_node *n, long i, long j, double x,
                              double y, void *arg)
{
    (void)x;
    (void)y;
    const cap_smoothing *sm = arg;
    if (sm->pass == 2) {
        n->reach = n->ty;
        n->reach0 = n->sy;
        return;
    }
    const size_t first[2] = {offsetof(fl_flow_node, reach), offsetof(fl_flow_node, reach0)};
    const size_t second[2] = {offsetof(fl_flow_node, tx), offsetof(fl_flow_node, sx)};
    double v[2];
    gaussian_pass(f, sm, n, i, j, sm->pass == 0 ? first : second, 2, v);
    if (sm->pass == 0) {
        n->tx = v[0];
        n->sx = v[1];
    } else {
        n->ty = v[0];
        n->sy = v[1];
    }
}

fl_status fl_flow_smooth_reach(fl_flow *f, int n_threads, fl_error *err)
{
    if (!(f->p.reach_sigma > 0.0))
        return FL_OK;
    return smooth_nodes(f, f->p.reach_sigma / f->p.h, smooth_reach_node, n_threads,
                        "corridor levels", err);
}
