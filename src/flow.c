/*
 * flow.c: the flow model's map and its construction.
 *
 * A point at level c = d_s(P) (smooth_distance.c) moves along the gradient
 * lines of d_s, as the time-1 flow of
 *     v(X, t) = rho (Psi_F(z) - z) g / max(|g|^2, gmin^2),
 *     g = grad d_s, z = H_t^-1(c(X)), H_t(y) = y + t rho (Psi_F(y) - y),
 * so that where F is constant along the line it ends on the level
 * Psi_F(c) = F D(c/F; c0/F, c1/F), the paper's D (eq. 6) across a fade
 * length F. F is the soft minimum of fmax and the line's blockage cap
 * (flow_cap.c); rho fades the motion out where F leaves no room for the
 * new width, and bounds the compression at the fade end. v is Lipschitz,
 * so its exact flow is one-to-one and keeps the frame; what remains of
 * the discretisation's folds is repaired locally (flow_repair.c).
 *
 * The whole map of a point: the focus points (paper blend among them),
 * then the flow that moves close legs apart (flow_legs.c, when asked
 * for), then the turns' zooms and the roundabouts' enlargements, then the
 * route's flow and repair around the route as those moved it, then the
 * free focus lines (paper blend, moved along with the map). Near the
 * route the flow is integrated on the exact d_s, farther out the nodes'
 * displacements are interpolated (fl_flow_base).
 */
#include "fl_flow.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

/* The level map sends this share of the old half width to the new one
 * (c0 = 0.84 w0): a sample just outside w0 ends clearly outside w1. */
#define FL_FLOW_C0_SHARE 0.84

/* log 2, as log(1.0 + exp(-0.0)) gives it (both correctly rounded) */
#define FL_FLOW_LOG2 0.69314718055994530942

/* The level map's start and target are never taken below this share of
 * c0 and c1. */
#define FL_FLOW_REACH_FLOOR 0.5

/* Psi_F(y) - y = F (D(y/F) - y/F) and Psi_F'(y) = D'(y/F), y in [0, F]
 * (y beyond F: 0 and 1). */
static void psi_shift_slope(double c0, double c1, double y,
                            double fade, double *shift, double *slope)
{
    if (y >= fade) {
        *shift = 0.0;
        *slope = 1.0;
        return;
    }
    fl_distortion_shift_slope(y < 0.0 ? 0.0 : y / fade, c0 / fade,
                              c1 / fade, shift, slope);
    *shift *= fade;
}

/* The gradient line's cap at (x, y), level c, and the level map's start
 * and target there: the levels at which the line is c0 long (field
 * reach0), or reach_margin c1 (field reach), from the route, at most c0
 * and c1 themselves. Where the route bends, or other legs are near, d_s
 * is lower than the distance to the route (down to 0.6 of it inside a
 * U-turn): the level c1 lies farther than c1 from the route there, and
 * the map would push what lies next to the route farther than the
 * corridor needs, into room it does not have (docs/quality.md, "The
 * corridor measured along the lines"). */
static void line_levels(const fl_flow *f, double x, double y, double c, double *ell,
                        double *c0, double *c1)
{
    const fl_flow_params *p = &f->p;
    const size_t fields[3] = {offsetof(fl_flow_node, ell), offsetof(fl_flow_node, reach0),
                              offsetof(fl_flow_node, reach)};
    const double missing[3] = {p->fmax, p->c0, p->c1};
    /* without true_reach only the cap is read: c0 and c1 are the model's */
    const int k = p->true_reach ? 3 : 1;
    double v[3] = {p->fmax, p->c0, p->c1};
    fl_flow_bilinear_fields(f, x, y, fields, k, missing, c < 2.0 * p->h, v);
    *ell = v[0];
    for (int m = 1; m < k; m++) {
        if (v[m] > missing[m])
            v[m] = missing[m];
        if (v[m] < FL_FLOW_REACH_FLOOR * missing[m])
            v[m] = FL_FLOW_REACH_FLOOR * missing[m];
    }
    *c0 = v[1];
    *c1 = v[2];
}

/* Fade length F and motion weight rho at level c, for the line's cap ell
 * and the level map from c0 to c1; the motion fades in as F passes
 * room0 to room1 times room_c1. */
static void fade_at(const fl_flow *f, double ell, double c, double c0, double c1,
                    double room_c1, double *fade, double *rho)
{
    const fl_flow_params *p = &f->p;
    const double a1 = p->fmax;
    const double a2 = ell;
    /* the soft minimum m - T log(exp(-(a1 - m) / T) + exp(-(a2 - m) / T)),
     * whose term at the minimum is exp(-0) = 1 */
    const double m = a1 < a2 ? a1 : a2;
    const double gap = a1 < a2 ? a2 - m : a1 - m;
    /* the same values without exp and log where they are known: equal
     * arguments (an unblocked line: exp(-0) = 1, log 2), and arguments
     * more than 40 T apart (exp(-40) < 2^-53: 1 + it rounds to 1) */
    double F;
    if (gap == 0.0)
        F = m - p->temper * FL_FLOW_LOG2;
    else if (gap > 40.0 * p->temper)
        F = m;
    else
        F = m - p->temper * log(1.0 + exp(-gap / p->temper));
    if (F < c)
        F = c;
    const double floor_fade = c1 * 1.0001;
    double r = 0.0;
    if (F > floor_fade) {
        r = fl_smoothstep((F - p->room0 * room_c1) /
                       ((p->room1 - p->room0) * room_c1));
        /* the level map's slope at the fade end, 1 - r + r / hh, stays
         * at least kappa */
        const double s0 = c0 / F, s1 = c1 / F;
        const double hh = 2.0 * (1.0 - s0) / (1.0 - s1) - 1.0;
        double den = 1.0 - 1.0 / hh;
        if (den < 1e-12)
            den = 1e-12;
        const double bound = (1.0 - p->kappa) / den;
        if (bound < 1.0)
            r *= bound;
    }
    *fade = F > floor_fade ? F : floor_fade;
    *rho = r;
}

/* The legs' flow: where its level map starts at (x, y), c0 of a blend
 * of the pieces' own half gaps, weighted by (d^2 + h^2)^-3 with d the
 * distance to each piece: a piece's own value next to it, changing
 * smoothly between pieces. So a wide pair of legs is not pushed as if it
 * were the narrowest, and what lies between them is magnified less. */
static double own_c0(const fl_flow *f, double x, double y)
{
    const double e2 = f->p.h * f->p.h;
    double sw = 0.0, sc = 0.0;
    for (size_t i = 0; i < f->n_own; i++) {
        const fl_focus *g = &f->own[i];
        double t;
        const double d2 = fl_focus_nearest2(g, x, y, &t) + e2;
        const double w = 1.0 / (d2 * d2 * d2);
        sw += w;
        sc += w * g->w0;
    }
    return FL_FLOW_C0_SHARE * sc / sw;
}

/* The velocity at (x, y) and time t; *z is the warm start of the level
 * inverse and receives it. */
static void velocity(const fl_flow *f, double x, double y, double t,
                     int exact, double *z, double *vx, double *vy)
{
    const fl_flow_params *p = &f->p;
    double c, gx, gy;
    *vx = *vy = 0.0;
    /* an acute turn's closed pocket stays as it is */
    if (f->n_pockets && fl_flow_in_pocket(f, x, y))
        return;
    if (!(exact ? fl_flow_sample_exact(f, x, y, &c, &gx, &gy)
                : fl_flow_sample(f, x, y, &c, &gx, &gy)))
        return;
    double ell, c0, c1;
    line_levels(f, x, y, c, &ell, &c0, &c1);
    if (f->n_own)
        c0 = own_c0(f, x, y);
    /* where a turn's zoom widened the map by m, the level c0 m is what
     * the route's information reaches: the level map starts there */
    size_t n_near;
    const size_t *near = fl_flow_box_index_query(&f->turn_index, x, y, &n_near);
    for (size_t k = 0; k < n_near; k++)
        c0 *= fl_flow_turn_scale(&f->turns[near[k]], x, y);
    for (size_t k = 0; k < f->n_rings; k++)
        if (fl_flow_ring_inside(&f->rings[k], x, y))
            c0 = p->c1; /* an enlarged roundabout's inside stays */
    if (c0 > c1)
        c0 = c1;
    double F, rho;
    /* the room is measured against the corridor's half width (the target
     * without its margin) where the corridor is measured along the lines,
     * but next to a turn's zoom against the target: the zoom compresses
     * the map along its rays near the apex, and the flow pushing there
     * with less room folds it (docs/quality.md, "The corridor measured
     * along the lines") */
    const double room_c1 = p->true_reach && !n_near ? c1 / p->reach_margin : c1;
    fade_at(f, ell, c, c0, c1, room_c1, &F, &rho);
    if (c >= F || rho == 0.0)
        return;
    double w = *z;
    if (w < 0.0)
        w = 0.0;
    if (w > c)
        w = c;
    /* Newton on H_t(w) = c: at most three steps, fewer once H is within
     * rounding of 0 (at t = 0 the warm start c is exact) */
    double sh, sl;
    for (int it = 0;; it++) {
        psi_shift_slope(c0, c1, w, F, &sh, &sl);
        const double H = w + t * rho * sh - c;
        if (it == 3 || fabs(H) <= 1e-13 * (c + 1.0))
            break;
        const double dH = 1.0 + t * rho * (sl - 1.0);
        w -= H / dH;
        if (w < 0.0)
            w = 0.0;
        if (w > F)
            w = F;
    }
    *z = w;
    const double u = rho * sh;
    double g2 = gx * gx + gy * gy;
    if (g2 < p->gmin * p->gmin)
        g2 = p->gmin * p->gmin;
    *vx = u * gx / g2;
    *vy = u * gy / g2;
}

void fl_flow_displace(const fl_flow *f, double x, double y, int exact,
                      double *dx, double *dy)
{
    *dx = *dy = 0.0;
    double c, gx, gy;
    if (!fl_frame_contains_strictly(&f->frame, x, y) ||
        !(exact ? fl_flow_sample_exact(f, x, y, &c, &gx, &gy)
                : fl_flow_sample(f, x, y, &c, &gx, &gy)) ||
        c >= f->p.band)
        return;
    const double dt = 1.0 / f->p.steps;
    double px = x, py = y, z = c;
    for (int k = 0; k < f->p.steps; k++) {
        const double t = k * dt;
        double k1x, k1y, k2x, k2y, k3x, k3y, k4x, k4y;
        velocity(f, px, py, t, exact, &z, &k1x, &k1y);
        /* no motion at the start means none at any time there (on the
         * route, beyond the fade, without room or gradient: nothing in
         * the velocity depends on t then), so the point stays */
        if (k == 0 && k1x == 0.0 && k1y == 0.0)
            return;
        double z2 = z, z3 = z, z4 = z;
        velocity(f, px + 0.5 * dt * k1x, py + 0.5 * dt * k1y, t + 0.5 * dt,
                 exact, &z2, &k2x, &k2y);
        velocity(f, px + 0.5 * dt * k2x, py + 0.5 * dt * k2y, t + 0.5 * dt,
                 exact, &z3, &k3x, &k3y);
        velocity(f, px + dt * k3x, py + dt * k3y, t + dt, exact, &z4, &k4x,
                 &k4y);
        px += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        py += dt / 6.0 * (k1y + 2.0 * k2y + 2.0 * k3y + k4y);
    }
    *dx = px - x;
    *dy = py - y;
}

void fl_flow_base(const fl_flow *f, double x, double y, double *dx,
                  double *dy)
{
    double c, gx, gy;
    *dx = *dy = 0.0;
    const double border = fl_flow_border(f, x, y);
    if (border == 0.0 || !fl_flow_sample(f, x, y, &c, &gx, &gy) ||
        c >= f->p.band)
        return;
    const double near = 3.0 * f->p.h, far = 4.0 * f->p.h;
    double ix = 0.0, iy = 0.0, ex = 0.0, ey = 0.0;
    if (c > near && !fl_flow_interp_disp(f, x, y, &ix, &iy))
        return;
    if (c >= far) {
        *dx = border * ix;
        *dy = border * iy;
        return;
    }
    /* the exact integration, which the warp often asks again for the same
     * point (flow_memo.c) */
    if (!(f->memo && fl_flow_memo_get(f->memo, x, y, &ex, &ey))) {
        fl_flow_displace(f, x, y, 1, &ex, &ey);
        if (f->memo)
            fl_flow_memo_put(f->memo, x, y, ex, ey);
    }
    const double w = fl_smoothstep((c - near) / (far - near));
    *dx = border * ((1.0 - w) * ex + w * ix);
    *dy = border * ((1.0 - w) * ey + w * iy);
}

double fl_flow_border(const fl_flow *f, double x, double y)
{
    const fl_frame *fr = &f->frame;
    const double b = fmin(fmin(x - fr->xmin, fr->xmax - x),
                          fmin(y - fr->ymin, fr->ymax - y));
    return b > 0.0 ? fl_smoothstep(b / f->p.keep_level) : 0.0;
}

double fl_flow_keep(const fl_flow *f, double x, double y)
{
    double keep = fl_flow_border(f, x, y);
    double c, gx, gy;
    if (keep > 0.0 && f->n_pockets && fl_flow_in_pocket(f, x, y))
        return 0.0; /* a closed pocket stays, as the route does */
    if (keep > 0.0 && fl_flow_sample(f, x, y, &c, &gx, &gy) &&
        c < 3.0 * f->p.h && fl_flow_sample_exact(f, x, y, &c, &gx, &gy))
        keep *= fl_smoothstep(c / f->p.keep_level);
    return keep;
}

void fl_flow_route_disp(const fl_flow *f, double x, double y, double *dx,
                        double *dy)
{
    fl_flow_base(f, x, y, dx, dy);
    const double k = fl_flow_bilinear(f, x, y, offsetof(fl_flow_node, k), 0.0);
    if (k > 0.0) {
        /* the reference from this side of the route (flow_repair.c) */
        double sx, sy;
        fl_flow_bilinear_near_pair(f, x, y, offsetof(fl_flow_node, sx),
                                   offsetof(fl_flow_node, sy), 0.0, &sx, &sy);
        const double keep = fl_flow_keep(f, x, y);
        *dx = (1.0 - k) * *dx + k * keep * sx;
        *dy = (1.0 - k) * *dy + k * keep * sy;
    }
}

/* The route's map (flow plus repair), without the free foci. */
static void route_map(const fl_flow *f, double *x, double *y)
{
    double dx, dy;
    fl_flow_route_disp(f, *x, *y, &dx, &dy);
    *x += dx;
    *y += dy;
}

/* The zooms of the acute turns, one after the other. */
static void turns_map(const fl_flow *f, double *x, double *y)
{
    /* as applying every zoom in turn (each is the identity beyond its
     * reach): the next one that may reach the point where it is now */
    size_t done = 0; /* zooms [0, done) are behind */
    for (;;) {
        size_t n_near;
        const size_t *near = fl_flow_box_index_query(&f->turn_index, *x, *y, &n_near);
        size_t k = 0;
        while (k < n_near && near[k] < done)
            k++;
        if (k == n_near)
            return;
        const double px = *x, py = *y;
        for (; k < n_near; k++) {
            fl_flow_turn_map(&f->turns[near[k]], x, y);
            done = near[k] + 1;
            if (*x != px || *y != py)
                break; /* moved: look again where it is */
        }
    }
}

/* The enlargements of the roundabouts, one after the other. */
static void rings_map(const fl_flow *f, double *x, double *y)
{
    for (size_t k = 0; k < f->n_rings; k++)
        fl_flow_ring_map(&f->rings[k], x, y);
}

/* The legs moved apart: by the legs' flow, then by the shear. */
static void legs_map(const fl_flow *f, double *x, double *y)
{
    if (f->legs_flow)
        fl_flow_warp_point(f->legs_flow, x, y);
    if (f->n_shear)
        fl_flow_shear_point(f, x, y);
}

/* What comes before the route's map: the focus points (the paper's
 * blend), then the legs' flow and shears, then the turns' zooms and the
 * roundabouts' enlargements. */
void fl_flow_pre_map(const fl_flow *f, double *x, double *y)
{
    if (f->n_points)
        fl_blend_foci(&f->frame, f->points, f->n_points, x, y);
    legs_map(f, x, y);
    turns_map(f, x, y);
    rings_map(f, x, y);
}

/* Gives line g the ends A, B (and its direction and length); leaves it
 * as it was when they meet. */
static void with_ends(fl_focus *g, double ax, double ay, double bx, double by)
{
    if (ax != bx || ay != by)
        fl_focus_set_ends(g, ax, ay, bx, by);
}

void fl_flow_warp_point(const fl_flow *f, double *x, double *y)
{
    fl_flow_pre_map(f, x, y);
    if (f->tiles)
        route_map(f, x, y);
    if (f->push)
        fl_flow_correct_point(f, x, y);
    if (f->n_free)
        fl_blend_foci(&f->frame, f->free_foci, f->n_free, x, y);
}

static fl_flow_params params_for(double w0, double w1)
{
    fl_flow_params p;
    p.w0 = w0;
    p.c0 = FL_FLOW_C0_SHARE * w0;
    p.c1 = w1;
    p.fmax = 5.0 * w1;
    p.temper = 0.5 * w1;
    p.band = p.fmax + 3.0 * p.temper;
    p.gmin = 0.3;
    p.g_lo = 0.3;
    p.g_hi = 0.6;
    p.b_star = 0.75 * w0;
    p.room0 = 1.0;
    p.room1 = 1.3;
    p.kappa = 0.3;
    p.steps = 16;
    double h = 0.5 * w0;
    if (h < w1 / 20.0)
        h = w1 / 20.0;
    if (h > w1 / 5.0)
        h = w1 / 5.0;
    p.h = h;
    p.cap_sigma = 4.0 * h;
    p.cap_lo = 1.2 * w1;
    p.cap_hi = 2.2 * w1;
    p.cap_top = 0.9 * p.fmax;
    p.cap_fade = 0.2 * p.fmax;
    p.sigma = h;
    p.sigma_strong = 1.5 * h;
    p.gentle_rounds = 4;
    p.sided_rounds = 10;
    /* a window of 4 h (3 h before): its weight changes more slowly, so
     * blending in the reference folds less (docs/quality.md, "The
     * repair's own folds") */
    p.r_win = 4.0 * h;
    p.r_in = 1.5 * h;
    p.repair_sub = 4;
    /* sub-cells also where the flow alone bends within a cell by 10 cm
     * (for h = 2 m): it can fold between the nodes with no blend there
     * (docs/quality.md, "Folds between the nodes") */
    p.repair_bend = 0.05;
    p.repair_scan_all = 0;
    p.repair_iterations = 12;
    p.exact_level = 6.0 * h;
    p.near_r1 = 2.0 * w1;
    p.near_r2 = 3.0 * w1;
    /* beyond the grid's reach (band + 14 h + a tile's half diagonal) */
    p.field_r1 = 3.0 * p.fmax;
    p.field_r2 = 4.0 * p.fmax;
    p.keep_level = 2.0 * h;
    /* the route's flow sets it (not the legs' flow, which moves legs to
     * levels of its own) */
    p.true_reach = 0;
    p.reach_margin = 1.25;
    p.reach_sigma = 3.0 * h;
    return p;
}

static void cap_node(fl_flow *f, fl_flow_node *n, long i, long j, double x,
                     double y, void *arg)
{
    (void)i;
    (void)j;
    (void)arg;
    /* Only points below level fmax move, and the cap they read comes from
     * the corners of their cell, less than 2 h higher (|grad d_s| <= 1):
     * a node above fmax + 2 h needs no trace. */
    const double reach = f->p.fmax + 2.0 * f->p.h;
    int by_frame = 0;
    double r[2] = {f->p.c0, f->p.c1};
    n->ell = n->q < reach * reach ? fl_flow_trace_cap(f, x, y, &by_frame, r) : f->p.fmax;
    n->reach0 = r[0];
    n->reach = r[1];
    n->rx = by_frame;
}

static void flow_node(fl_flow *f, fl_flow_node *n, long i, long j, double x,
                      double y, void *arg)
{
    (void)i;
    (void)j;
    (void)arg;
    /* nodes whose displacement the near points' blend reads are
     * integrated on the exact d_s too */
    fl_flow_displace(f, x, y, n->q < f->p.exact_level * f->p.exact_level,
                     &n->dx, &n->dy);
    n->keep = fl_flow_keep(f, x, y);
    n->border = fl_flow_border(f, x, y);
}

/* After every node's displacement is known: the base map at the cells'
 * centres, for the repair's second grid. */
static void centre_node(fl_flow *f, fl_flow_node *n, long i, long j, double x,
                        double y, void *arg)
{
    (void)i;
    (void)j;
    (void)arg;
    fl_flow_base(f, x + 0.5 * f->p.h, y + 0.5 * f->p.h, &n->cx, &n->cy);
    n->ckeep = fl_flow_keep(f, x + 0.5 * f->p.h, y + 0.5 * f->p.h);
}

void fl_flow_free(fl_flow *f)
{
    if (!f)
        return;
    if (f->tiles)
        for (long k = 0; k < f->ti * f->tj; k++)
            free(f->tiles[k]);
    free(f->tiles);
    if (f->near)
        for (long k = 0; k < f->ti * f->tj; k++)
            fl_sdist_near_free(&f->near[k]);
    free(f->near);
    free(f->free_foci);
    free(f->points);
    fl_flow_free(f->legs_flow);
    free(f->turns);
    free(f->pockets);
    free(f->pocket_xy);
    free(f->rings);
    free(f->ridges);
    free(f->ridge_piece);
    free(f->shear);
    free(f->shear_piece);
    free(f->own);
    fl_flow_box_index_free(&f->turn_index);
    fl_flow_box_index_free(&f->pocket_index);
    fl_sdist_free(&f->field);
    fl_flow_memo_free(f->memo);
    fl_flow_push_free(f);
    free(f->moved);
    free(f);
}

/* A copy of free line src with its ends moved by pre_map and the route's
 * map; as it was if its ends meet. */
static fl_focus moved_line(const fl_flow *f, const fl_focus *src)
{
    double xy[4] = {src->ax, src->ay, src->bx, src->by};
    for (int e = 0; e < 2; e++) {
        fl_flow_pre_map(f, &xy[2 * e], &xy[2 * e + 1]);
        if (f->tiles)
            route_map(f, &xy[2 * e], &xy[2 * e + 1]);
    }
    fl_focus g = *src;
    with_ends(&g, xy[0], xy[1], xy[2], xy[3]);
    return g;
}

typedef struct pieces {
    fl_focus *seg;
    size_t n, cap;
} pieces;

static int push_piece(pieces *p, const fl_focus *like, double ax, double ay,
                      double bx, double by)
{
    const double len = hypot(bx - ax, by - ay);
    if (!(len > 0.0))
        return 1; /* collapsed: the neighbours still meet */
    if (p->n == p->cap) {
        const size_t want = p->cap ? 2 * p->cap : 64;
        fl_focus *g = realloc(p->seg, want * sizeof *g);
        if (!g)
            return 0;
        p->seg = g;
        p->cap = want;
    }
    p->seg[p->n] = *like;
    with_ends(&p->seg[p->n++], ax, ay, bx, by);
    return 1;
}

/* A map of points that moves the route before the flow. */
typedef void (*route_map_fn)(const fl_flow *f, const void *arg, double *x,
                             double *y);

/* Maps the piece t0..t1 of segment g (ends already mapped: a, b) by map,
 * split until the images of its quarter points lie within tol of the
 * chord (at most 12 halvings), so that the moved route follows the image
 * of the route. */
static int move_piece(const fl_flow *f, const fl_focus *g, route_map_fn map,
                      const void *arg, double t0, double t1, const double a[2],
                      const double b[2], double tol, int depth, pieces *out)
{
    double worst = 0.0, mid[2] = {0.0, 0.0};
    const double cx = b[0] - a[0], cy = b[1] - a[1];
    const double clen = hypot(cx, cy);
    for (int q = 1; q <= 3; q++) {
        const double t = t0 + (t1 - t0) * q / 4.0;
        double p[2] = {g->ax + t * (g->bx - g->ax), g->ay + t * (g->by - g->ay)};
        map(f, arg, &p[0], &p[1]);
        if (q == 2) {
            mid[0] = p[0];
            mid[1] = p[1];
        }
        const double d = clen > 0.0
                             ? fabs((p[0] - a[0]) * cy - (p[1] - a[1]) * cx) / clen
                             : hypot(p[0] - a[0], p[1] - a[1]);
        if (d > worst)
            worst = d;
    }
    if (worst <= tol || depth >= 12)
        return push_piece(out, g, a[0], a[1], b[0], b[1]);
    const double tm = 0.5 * (t0 + t1);
    return move_piece(f, g, map, arg, t0, tm, a, mid, tol, depth + 1, out) &&
           move_piece(f, g, map, arg, tm, t1, mid, b, tol, depth + 1, out);
}

/* The route segments moved by map, densified where it bends them;
 * replaces *route (owned) on success. */
static fl_status move_route_by(const fl_flow *f, fl_focus **route,
                               size_t *n_route, route_map_fn map,
                               const void *arg, fl_error *err)
{
    pieces out = {0};
    for (size_t k = 0; k < *n_route; k++) {
        const fl_focus *g = &(*route)[k];
        double a[2] = {g->ax, g->ay}, b[2] = {g->bx, g->by};
        map(f, arg, &a[0], &a[1]);
        map(f, arg, &b[0], &b[1]);
        if (!move_piece(f, g, map, arg, 0.0, 1.0, a, b, g->w0 / 800.0, 0, &out)) {
            free(out.seg);
            return fl_set_error(err, FL_ERR_NO_MEMORY,
                                "out of memory for the moved route");
        }
    }
    free(*route);
    *route = out.seg;
    *n_route = out.n;
    return FL_OK;
}

typedef struct foci_arg {
    const fl_focus *foci;
    size_t n;
} foci_arg;

static void map_by_foci(const fl_flow *f, const void *arg, double *x, double *y)
{
    const foci_arg *a = arg;
    fl_blend_foci(&f->frame, a->foci, a->n, x, y);
}

static void map_by_legs(const fl_flow *f, const void *arg, double *x, double *y)
{
    (void)arg;
    legs_map(f, x, y);
}

static void map_by_rings(const fl_flow *f, const void *arg, double *x, double *y)
{
    (void)arg;
    rings_map(f, x, y);
}

static void map_by_turns(const fl_flow *f, const void *arg, double *x, double *y)
{
    (void)arg;
    turns_map(f, x, y);
}

/* The route segments moved by the paper blend of foci[0..n). */
static fl_status move_route(const fl_flow *f, fl_focus **route, size_t *n_route,
                            const fl_focus *foci, size_t n, fl_error *err)
{
    const foci_arg a = {foci, n};
    return move_route_by(f, route, n_route, map_by_foci, &a, err);
}

/* The focus points (applied first, with the paper's blend among them: a
 * roundabout enlarged by one stays round, and the route through it goes
 * along) and the free focus lines (applied last, where the maps before
 * them took their features). */
static fl_status split_free_foci(fl_flow *f, const fl_model *model,
                                 fl_error *err)
{
    size_t n_lines = 0, n_points = 0;
    for (size_t i = 0; i < model->n_foci; i++) {
        n_lines += model->foci[i].kind == FL_FOCUS_LINE;
        n_points += model->foci[i].kind == FL_FOCUS_POINT;
    }
    f->points = malloc((n_points ? n_points : 1) * sizeof *f->points);
    f->free_foci = malloc((n_lines ? n_lines : 1) * sizeof *f->free_foci);
    if (!f->points || !f->free_foci)
        return fl_set_error(err, FL_ERR_NO_MEMORY,
                            "out of memory for the free foci");
    for (size_t i = 0; i < model->n_foci; i++)
        if (model->foci[i].kind == FL_FOCUS_POINT)
            f->points[f->n_points++] = model->foci[i];
    return FL_OK;
}

static void move_free_lines(fl_flow *f, const fl_model *model)
{
    for (size_t i = 0; i < model->n_foci; i++)
        if (model->foci[i].kind == FL_FOCUS_LINE)
            f->free_foci[f->n_free++] = moved_line(f, &model->foci[i]);
}

/* Appends extra[0..n) (the caller's) to the route *route (owned). */
static fl_status append_route(fl_focus **route, size_t *n_route,
                              const fl_focus *extra, size_t n, fl_error *err)
{
    if (n == 0)
        return FL_OK;
    fl_focus *all = realloc(*route, (*n_route + n) * sizeof *all);
    if (!all)
        return fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for the flow's route");
    memcpy(all + *n_route, extra, n * sizeof *extra);
    *route = all;
    *n_route += n;
    return FL_OK;
}

/* The kept lines (fl_model_add_kept_line) with the route's widths, moved
 * by the focus points and the legs' flow as the route was, appended to
 * the route: the flow keeps them and pushes the map away from them. */
static fl_status add_kept(const fl_flow *f, const fl_model *model,
                          fl_focus **route, size_t *n_route, fl_error *err)
{
    size_t n = model->n_kept;
    fl_focus *kept = malloc(n * sizeof *kept);
    if (!kept)
        return fl_set_error(err, FL_ERR_NO_MEMORY,
                            "out of memory for the kept lines");
    for (size_t i = 0; i < n; i++) {
        kept[i] = model->kept[i];
        kept[i].w0 = (*route)[0].w0;
        kept[i].w1 = (*route)[0].w1;
        kept[i].damping = (*route)[0].damping;
    }
    fl_status st = FL_OK;
    if (f->n_points)
        st = move_route(f, &kept, &n, f->points, f->n_points, err);
    if (st == FL_OK && (f->legs_flow || f->n_shear))
        st = move_route_by(f, &kept, &n, map_by_legs, NULL, err);
    if (st == FL_OK && f->n_turns)
        st = move_route_by(f, &kept, &n, map_by_turns, NULL, err);
    if (st == FL_OK && f->n_rings)
        st = move_route_by(f, &kept, &n, map_by_rings, NULL, err);
    if (st == FL_OK)
        st = append_route(route, n_route, kept, n, err);
    free(kept);
    return st;
}

/* The mouths of the route's acute turns (flow_mouths.c), appended to the
 * route as it was moved; the pockets they close are the flow's. */
static fl_status add_mouths(fl_flow *f, fl_focus **route, size_t *n_route,
                            fl_error *err)
{
    fl_focus *mouths = NULL;
    size_t n = 0;
    /* the legs' flow (its route the ridges between close legs, drawn
     * nowhere) closes its ridges' corners up to 100 degrees: its push
     * magnifies the map at a ridge several times on both sides, so a
     * corner of a right angle folds it (docs/quality.md, "Folds between
     * the nodes") */
    const double opening = (f->n_own ? 100.0 : 90.0) * FL_PI / 180.0;
    fl_status st = fl_flow_pockets(*route, *n_route, (*route)[0].w0, opening,
                                   &mouths, &n, &f->pockets, &f->pocket_xy, err);
    if (st == FL_OK)
        f->n_pockets = n;
    if (st == FL_OK)
        st = fl_flow_box_index_build(&f->pocket_index, n, fl_flow_pocket_box,
                                     f->pockets, "pockets", err);
    if (st == FL_OK)
        st = append_route(route, n_route, mouths, n, err);
    free(mouths);
    return st;
}

/* Drops the turns whose apex lies on an enlarged roundabout or within w1
 * of it (where the route enters or leaves it): the enlargement made room
 * there, and a zoom would bend the ring. */
static void drop_turns_at_rings(fl_flow *f, double w1)
{
    size_t kept = 0;
    for (size_t t = 0; t < f->n_turns; t++) {
        int at_ring = 0;
        for (size_t k = 0; k < f->n_rings && !at_ring; k++) {
            const fl_flow_ring *g = &f->rings[k];
            at_ring = hypot(f->turns[t].vx - g->cx, f->turns[t].vy - g->cy) <
                      g->r_hi + g->shift + w1;
        }
        if (!at_ring)
            f->turns[kept++] = f->turns[t];
    }
    f->n_turns = kept;
}

/* The nest of roundabouts about ring i's centre (cx[i], cy[i]): the
 * rings j whose centres lie within w0/2 of it and that lie more than
 * 2 w0 inside it, their radii about that centre taken e farther in and
 * out for a centre e off it (lo, hi, by radius, ring i last), and their
 * count with ring i; 0 when no ring lies inside it or more than
 * FL_FLOW_RING_NEST - 1 do (fl_flow_ring_make_nest checks the rest). */
static int ring_nest(const fl_model *model, const double *cx, const double *cy,
                     size_t i, double w0, double *lo, double *hi)
{
    const fl_ring *outer = &model->rings[i];
    int n = 0;
    size_t pick[FL_FLOW_RING_NEST - 1];
    for (size_t j = 0; j < model->n_rings; j++) {
        const double e = hypot(cx[j] - cx[i], cy[j] - cy[i]);
        const fl_ring *g = &model->rings[j];
        if (j == i || !(e <= 0.5 * w0) || !(g->r_hi + e + 2.0 * w0 <= outer->r_lo))
            continue;
        if (n == FL_FLOW_RING_NEST - 1)
            return 0;
        pick[n++] = j;
    }
    if (!n)
        return 0;
    /* by radius, the innermost first */
    for (int a = 1; a < n; a++)
        for (int b = a; b > 0 && model->rings[pick[b]].r_hi < model->rings[pick[b - 1]].r_hi; b--) {
            const size_t t = pick[b];
            pick[b] = pick[b - 1];
            pick[b - 1] = t;
        }
    for (int k = 0; k < n; k++) {
        const size_t j = pick[k];
        const double e = hypot(cx[j] - cx[i], cy[j] - cy[i]);
        lo[k] = model->rings[j].r_lo - e;
        hi[k] = model->rings[j].r_hi + e;
    }
    lo[n] = outer->r_lo;
    hi[n] = outer->r_hi;
    return n + 1;
}

/* The enlargements of the model's roundabouts that apply. */
static fl_status make_rings(fl_flow *f, const fl_model *model,
                            const fl_focus *route, size_t n_route, double w0,
                            double w1, fl_error *err)
{
    f->rings = malloc(2 * model->n_rings * sizeof *f->rings);
    double *cx = malloc(2 * model->n_rings * sizeof *cx);
    if (!f->rings || !cx) {
        free(cx);
        return fl_set_error(err, FL_ERR_NO_MEMORY,
                            "out of memory for the roundabouts");
    }
    double *cy = cx + model->n_rings;
    for (size_t i = 0; i < model->n_rings; i++) {
        cx[i] = model->rings[i].cx;
        cy[i] = model->rings[i].cy;
        if (f->n_points)
            fl_blend_foci(&f->frame, f->points, f->n_points, &cx[i], &cy[i]);
        legs_map(f, &cx[i], &cy[i]);
    }
    /* rings with others inside them about the same centre (a path round
     * the island's fountain inside the ring of the road) enlarged
     * together, where that fits and keeps the route's shape */
    for (size_t i = 0; i < model->n_rings; i++) {
        double lo[FL_FLOW_RING_NEST], hi[FL_FLOW_RING_NEST];
        const int n = ring_nest(model, cx, cy, i, w0, lo, hi);
        f->n_rings += (size_t)(n && fl_flow_ring_make_nest(&f->frame, cx[i], cy[i], lo, hi, n,
                                                           w0, w1, &f->rings[f->n_rings]) &&
                               fl_flow_ring_keeps_route(&f->rings[f->n_rings], route,
                                                        n_route));
    }
    for (size_t i = 0; i < model->n_rings; i++) {
        const fl_ring *g = &model->rings[i];
        f->n_rings += (size_t)(fl_flow_ring_make(&f->frame, cx[i], cy[i], g->r_lo,
                                                 g->r_hi, w0, w1,
                                                 &f->rings[f->n_rings]) &&
                               fl_flow_ring_keeps_route(&f->rings[f->n_rings],
                                                        route, n_route));
    }
    free(cx);
    /* of enlargements that meet (a ring nested in another, where the nest
     * does not apply), only the largest: a nest before its outermost ring
     * alone */
    size_t kept = 0;
    for (size_t i = 0; i < f->n_rings; i++) {
        const fl_flow_ring *g = &f->rings[i];
        int larger_near = 0;
        for (size_t j = 0; j < f->n_rings && !larger_near; j++) {
            const fl_flow_ring *h = &f->rings[j];
            larger_near = j != i &&
                          (h->r_hi > g->r_hi || (h->r_hi == g->r_hi && j < i)) &&
                          hypot(h->cx - g->cx, h->cy - g->cy) <
                              h->r_hi + h->fade + g->r_hi + g->fade;
        }
        if (!larger_near)
            f->rings[kept++] = *g;
    }
    f->n_rings = kept;
    return FL_OK;
}

/* The flow that moves close legs apart (flow_legs.c): the ridges between
 * them are the route of a flow model of their own, each piece with its
 * own gap as old width and 3.6 w1 as new width (flow_legs.c). Its level
 * map sends 0.84 of half a piece's gap to 1.8 w1 (blended between pieces,
 * own_c0), so the legs end farther than 1.8 w1 from the ridge; the rest
 * of that model (its grid, its blockage) takes the narrowest gap. It
 * keeps the ridges and the frame's border in place. */
static fl_status build_legs_flow(fl_flow *f, const fl_focus *ridges, size_t n,
                                 int n_threads, fl_error *err)
{
    fl_model *m = fl_model_new(f->frame.xmin, f->frame.ymin, f->frame.xmax,
                               f->frame.ymax, err);
    if (!m)
        return fl_set_error(err, FL_ERR_NO_MEMORY,
                            "out of memory for the legs' flow");
    fl_status st = fl_model_set_blend(m, FL_BLEND_FLOW, err);
    m->zoom_turns = 0;
    m->separate_legs = FL_LEGS_KEEP; /* the ridges have no legs of their own */
    m->own_widths = 1;
    for (size_t i = 0; st == FL_OK && i < n; i++) {
        const fl_focus *g = &ridges[i];
        const double x[2] = {g->ax, g->bx}, y[2] = {g->ay, g->by};
        st = fl_model_add_polyline(m, FL_FOCUS_ROUTE, x, sizeof x[0], y,
                                   sizeof y[0], 2, 2.0 * g->w0, 2.0 * g->w1,
                                   0.0, NULL, err);
    }
    /* the first 30 % of this build's share of the set-up's progress */
    double lo, hi;
    fl_watch_get_frame(f->watch, &lo, &hi);
    fl_watch_frame(f->watch, lo, lo + 0.3 * (hi - lo), NULL, NULL);
    m->watch = f->watch;
    if (st == FL_OK)
        st = fl_flow_build(m, n_threads, &f->legs_flow, err);
    fl_watch_frame(f->watch, lo + 0.3 * (hi - lo), hi, NULL, NULL);
    fl_model_free(m);
    return st;
}

/* Whether ridge segment k starts a new run (its start is not the end of
 * the one before). */
static int starts_run(const fl_focus *r, size_t k)
{
    return k == 0 || r[k - 1].bx != r[k].ax || r[k - 1].by != r[k].ay;
}

/* Keeps the ridge segments (the pieces of the runs) that choice uses (all
 * when it names none), their piece numbers in piece_of (n entries); counts
 * the runs and pieces found and moved into f. */
static size_t chosen_ridges(fl_flow *f, fl_focus *r, size_t *piece_of, size_t n,
                            const fl_legs_choice *choice)
{
    size_t kept = 0, run = 0;
    int run_moved = 0;
    f->leg_runs = f->leg_runs_moved = f->leg_pieces = f->leg_pieces_moved = 0;
    f->leg_pieces_wide = 0;
    for (size_t k = 0; k < n; k++) {
        if (starts_run(r, k) && k > 0) {
            run++;
            run_moved = 0;
        }
        unsigned char use = !choice->use ? 1 : k < choice->n_use ? choice->use[k] : 0;
        if (fl_flow_ridge_wide(&r[k])) {
            f->leg_pieces_wide++;
            if (!choice->with_wide)
                use = 0;
        }
        if (use == 1) {
            piece_of[kept] = k;
            r[kept++] = r[k];
        } else if (use == 2 && f->shear) {
            f->shear_piece[f->n_shear] = k;
            f->shear[f->n_shear++] = r[k];
        } else {
            continue;
        }
        f->leg_pieces_moved++;
        f->leg_runs_moved += !run_moved;
        run_moved = 1;
    }
    f->leg_runs = n ? run + 1 : 0;
    f->leg_pieces = n;
    return kept;
}

static fl_status build_with(const fl_model *model, const fl_legs_choice *legs,
                             double lo, double hi, int n_threads, fl_flow **out,
                             fl_error *err)
{
    *out = NULL;
    fl_flow *f = calloc(1, sizeof *f);
    fl_focus *route = NULL;
    if (!f)
        return fl_set_error(err, FL_ERR_NO_MEMORY,
                            "out of memory for the flow model");
    f->frame = model->frame;
    f->watch = model->watch;
    fl_status st = split_free_foci(f, model, err);
    if (st != FL_OK)
        goto fail;
    /* the route as the focus points left it */
    size_t n_route = 0;
    for (size_t i = 0; i < model->n_foci; i++)
        n_route += model->foci[i].kind == FL_FOCUS_ROUTE;
    route = malloc((n_route ? n_route : 1) * sizeof *route);
    if (!route) {
        st = fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for the flow model");
        goto fail;
    }
    n_route = 0;
    for (size_t i = 0; i < model->n_foci; i++)
        if (model->foci[i].kind == FL_FOCUS_ROUTE)
            route[n_route++] = model->foci[i];
    if (model->own_widths && n_route) {
        /* the legs' flow: each piece's own width for the level map, the
         * narrowest for the rest */
        f->own = malloc(n_route * sizeof *f->own);
        if (!f->own) {
            st = fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for the legs' flow");
            goto fail;
        }
        memcpy(f->own, route, n_route * sizeof *route);
        f->n_own = n_route;
        double narrowest = route[0].w0;
        for (size_t i = 1; i < n_route; i++)
            narrowest = fmin(narrowest, route[i].w0);
        for (size_t i = 0; i < n_route; i++)
            route[i].w0 = narrowest;
    }
    if (f->n_points)
        st = move_route(f, &route, &n_route, f->points, f->n_points, err);
    /* legs too close: moved apart next (found on the route as the points
     * left it) */
    if (st == FL_OK && legs->separate && n_route &&
        route[0].w1 > route[0].w0) {
        fl_focus *ridges = NULL;
        size_t n_ridges = 0;
        /* the roundabouts that stay round, as the points moved them */
        fl_ring *round = NULL;
        if (model->n_round) {
            round = malloc(model->n_round * sizeof *round);
            if (!round)
                st = fl_set_error(err, FL_ERR_NO_MEMORY,
                                  "out of memory for the roundabouts");
            for (size_t k = 0; round && k < model->n_round; k++) {
                round[k] = model->round[k];
                if (f->n_points)
                    fl_blend_foci(&f->frame, f->points, f->n_points,
                                  &round[k].cx, &round[k].cy);
            }
        }
        if (st == FL_OK)
            st = fl_flow_leg_foci(route, n_route, route[0].w0, route[0].w1,
                                  round, round ? model->n_round : 0, &ridges,
                                  &n_ridges, err);
        free(round);
        if (st == FL_OK && n_ridges) {
            f->ridge_piece = malloc(n_ridges * sizeof *f->ridge_piece);
            if (legs->use && memchr(legs->use, 2, legs->n_use)) {
                f->shear = malloc(n_ridges * sizeof *f->shear);
                f->shear_piece = malloc(n_ridges * sizeof *f->shear_piece);
                if (!f->shear || !f->shear_piece)
                    st = fl_set_error(err, FL_ERR_NO_MEMORY,
                                      "out of memory for the route's legs");
            }
            if (!f->ridge_piece)
                st = fl_set_error(err, FL_ERR_NO_MEMORY,
                                  "out of memory for the route's legs");
        }
        if (st == FL_OK && n_ridges)
            n_ridges = chosen_ridges(f, ridges, f->ridge_piece, n_ridges, legs);
        if (st == FL_OK && legs->attempt >= 0 && f->leg_pieces > 0)
            fl_watch_frame(f->watch, lo + (hi - lo) * (1.0 - ldexp(1.0, -legs->attempt)),
                           lo + (hi - lo) * (1.0 - ldexp(1.0, -legs->attempt - 1)),
                           NULL, NULL);
        if (st == FL_OK && n_ridges)
            st = build_legs_flow(f, ridges, n_ridges, n_threads, err);
        if (st == FL_OK && f->legs_flow) {
            f->ridges = ridges; /* kept: which legs moved where */
            f->n_ridges = n_ridges;
            ridges = NULL;
        } else if (!f->n_shear) {
            f->leg_runs_moved = f->leg_pieces_moved = 0;
        }
        free(ridges);
        if (st == FL_OK && (f->legs_flow || f->n_shear))
            st = move_route_by(f, &route, &n_route, map_by_legs, NULL, err);
    }
    /* the roundabouts to enlarge (centres as the points and legs moved
     * them) */
    if (st == FL_OK && model->n_rings && n_route)
        st = make_rings(f, model, route, n_route, route[0].w0, route[0].w1, err);
    /* acute turns zoomed next (found on the route as the legs left it),
     * but for those the roundabouts make room at */
    if (st == FL_OK && model->zoom_turns && n_route) {
        st = fl_flow_turns(&f->frame, route, n_route, route[0].w0, route[0].w1,
                           &f->turns, &f->n_turns, &f->n_acute_turns, err);
        if (st == FL_OK)
            drop_turns_at_rings(f, route[0].w1);
        if (st == FL_OK)
            st = fl_flow_box_index_build(&f->turn_index, f->n_turns, fl_flow_turn_box,
                                         f->turns, "turns", err);
        if (st == FL_OK && f->n_turns)
            st = move_route_by(f, &route, &n_route, map_by_turns, NULL, err);
    }
    /* the roundabouts enlarged last, about their centres as the turns
     * left them */
    for (size_t k = 0; st == FL_OK && k < f->n_rings; k++)
        turns_map(f, &f->rings[k].cx, &f->rings[k].cy);
    if (st == FL_OK && f->n_rings)
        st = move_route_by(f, &route, &n_route, map_by_rings, NULL, err);
    if (st == FL_OK && n_route && !model->own_widths) {
        /* the route as the route's map keeps it: the corridor's
         * correction measures against it */
        f->moved = malloc(n_route * sizeof *f->moved);
        if (!f->moved)
            st = fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for the flow model");
        else
            memcpy(f->moved, route, n_route * sizeof *route);
        f->n_moved = f->moved ? n_route : 0;
    }
    if (st == FL_OK && n_route && route[0].w1 > route[0].w0)
        st = add_mouths(f, &route, &n_route, err);
    if (st == FL_OK && n_route && model->n_kept)
        st = add_kept(f, model, &route, &n_route, err);
    if (st != FL_OK)
        goto fail;
    const fl_focus *first = n_route ? &route[0] : NULL;
    double xmin = INFINITY, ymin = INFINITY, xmax = -INFINITY, ymax = -INFINITY;
    for (size_t i = 0; i < n_route; i++) {
        const fl_focus *s = &route[i];
        xmin = fmin(xmin, fmin(s->ax, s->bx));
        xmax = fmax(xmax, fmax(s->ax, s->bx));
        ymin = fmin(ymin, fmin(s->ay, s->by));
        ymax = fmax(ymax, fmax(s->ay, s->by));
    }
    if (first && first->w1 > first->w0) {
        f->p = params_for(first->w0, first->w1);
        f->p.true_reach = !model->own_widths;
        st = fl_sdist_init(&f->field, route, n_route, first->w0, first->w1,
                           f->p.field_r1, f->p.field_r2, err);
        if (st != FL_OK)
            goto fail;
        const double h = f->p.h, m = f->p.band + 8.0 * h;
        double x0 = fmax(xmin - m, f->frame.xmin - 4.0 * h);
        double y0 = fmax(ymin - m, f->frame.ymin - 4.0 * h);
        double x1 = fmin(xmax + m, f->frame.xmax + 4.0 * h);
        double y1 = fmin(ymax + m, f->frame.ymax + 4.0 * h);
        if (x1 > x0 && y1 > y0) {
            f->x0 = x0;
            f->y0 = y0;
            f->ni = (long)ceil((x1 - x0) / h) + 1;
            f->nj = (long)ceil((y1 - y0) / h) + 1;
            f->ti = (f->ni + FL_TILE - 1) / FL_TILE;
            f->tj = (f->nj + FL_TILE - 1) / FL_TILE;
            /* the stages' shares of the progress: what they took on
             * Munich's route */
            fl_watch_stage(f->watch, 0.0, 0.17);
            st = fl_flow_grid_build(f, n_threads, err);
            if (st != FL_OK)
                goto fail;
            fl_watch_stage(f->watch, 0.17, 0.40);
            if (st == FL_OK)
                st = fl_flow_for_nodes(f, NULL, 0, n_threads, cap_node, NULL,
                                       err);
            if (st == FL_OK)
                st = fl_flow_smooth_caps(f, n_threads, err);
            if (st == FL_OK && f->p.true_reach)
                st = fl_flow_smooth_reach(f, n_threads, err);
            fl_watch_stage(f->watch, 0.40, 0.89);
            if (st == FL_OK)
                st = fl_flow_for_nodes(f, NULL, 0, n_threads, flow_node,
                                       NULL, err);
            fl_watch_stage(f->watch, 0.89, 0.97);
            if (st == FL_OK)
                st = fl_flow_for_nodes(f, NULL, 0, n_threads, centre_node,
                                       NULL, err);
            if (st != FL_OK)
                goto fail;
            fl_watch_stage(f->watch, 0.97, 1.0);
            st = fl_flow_repair(f, n_threads, err);
            if (st != FL_OK)
                goto fail;
        }
    }
    move_free_lines(f, model);
    free(route);
    *out = f;
    return FL_OK;
fail:
    free(route);
    fl_flow_free(f);
    return st;
}

fl_status fl_flow_build_with(const fl_model *model, const fl_legs_choice *legs,
                             int n_threads, fl_flow **out, fl_error *err)
{
    /* the frame of the set-up's progress this build was given, which a
     * try of the legs divides, and which it gives back */
    double lo, hi;
    fl_watch_get_frame(model->watch, &lo, &hi);
    const fl_status st = build_with(model, legs, lo, hi, n_threads, out, err);
    fl_watch_frame(model->watch, lo, hi, NULL, NULL);
    return st;
}
