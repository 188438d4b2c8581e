/*
 * flow_turns.c: acute turns of the route zoomed about their apex, for the
 * flow model (docs/quality.md, "Acute turns").
 *
 * Inside a turn sharper than a right angle the new corridors of the two
 * arms overlap out to w1 / sin(h) from the apex (h: half the opening),
 * while what lies farther than w0 from both arms starts at w0 / sin(h).
 * A flow that pushes the map away from each arm cannot clear that overlap
 * (its gradient lines meet head on at the bisector), and no map that keeps
 * every route point in place can clear it without shearing the arms'
 * W0 / 2 bands by (w1 - w0) / tan(h) or more. A zoom about the apex can:
 * each arm is a ray from the apex, so a radial map keeps a straight arm on
 * its line (its points slide along it) and keeps the turn's angle, and
 * scaling the neighbourhood of the apex by w1 / w0 widens the route
 * information there to the new width exactly as the flow does elsewhere.
 *
 * The zoom moves a point at distance r from the apex radially by
 * omega(phi) psi(r): psi(r) = (w1 / w0 - 1) r up to r0 = w0 / sin(h) (a
 * uniform zoom: r0 goes to r1 = w1 / sin(h), the end of the overlap), then
 * a quadratic easing of the slope to 0 over w0 and a cubic fade to 0 at
 * rf, slow enough that the map's radial slope stays at least 0.5; omega
 * is 1 inside the turn and fades out over a right angle beyond each arm.
 * In polar coordinates the map is (r, phi) -> (r + omega psi, phi) with a
 * positive radial slope: one-to-one. The flow then runs on the zoomed map
 * with its level map widened by the zoom's local scale (flow.c), so that
 * what the zoom already widened is not pushed a second time.
 *
 * Turns of less than 80 degrees are zoomed, measured between the arms'
 * chords from the apex to arc length w1 (which see past a short first
 * segment); right angles, common in street grids and a hair either side
 * of 90 degrees after a reprojection, stay with the flow, which leaves
 * little inside them. A turn is zoomed only where the zoom keeps the
 * route's shape: a route point beyond the uniform part that it moves by
 * more than w0 / 4 and that lies more than 10 degrees off the arms'
 * chords (an arm that bends, the route coming back), or whose segment
 * would run more than 45 degrees off its ray after the zoom (an arm that
 * wiggles), leaves the turn to the flow, and so does a turn whose zoom
 * would reach the frame's border.
 *
 * The zoom's reach grows with its scale (about 17 w0 / sin(h) for
 * w1 / w0 = 5: 115 m at 73 degrees), so on a street network the full zoom
 * often meets the route bending away. Where it would, the half zoom (a
 * uniform scale of (1 + w1 / w0) / 2, 3 for 8 and 40 m, reaching about
 * 11 w0 / sin(h)) is tried with the same tests; the flow widens the rest,
 * its level map starting at c0 times the zoom's scale as with the full
 * zoom. Either zoom needs both arms to reach past the uniform part's image
 * r1: an arm that ends within it (the route ending just after the turn)
 * leaves the turn to the flow, as zooming there folded the map where the
 * short arm's end meets the other arm's corridor.
 *
 * A corner drawn with more than one vertex (a chamfer, a kerb rounded
 * with a few short segments) turns by little at each of them: where the
 * segments that meet at a vertex open more than 20 degrees wider than
 * the arms' chords, the apex is the point where the arms' lines (through
 * their points at arc lengths w1 and 2 w1) meet, if the vertex lies
 * within the zoom's uniform part about it; the straight arms are rays
 * from it, and the drawn corner is magnified with its shape. Zooms whose
 * apexes lie within each other's reach would zoom about points the other
 * has moved: of those, only the one at the vertex that turns most by
 * itself is kept (the others are left to it and the flow).
 */
#include "fl_flow.h"

#include <math.h>
#include <stdlib.h>

/* The radial shift psi(r) and its slope. */
static double turn_psi(const fl_flow_turn *t, double r, double *slope)
{
    const double k = t->r1 / t->r0 - 1.0;
    if (r <= t->r0) {
        *slope = k;
        return k * r;
    }
    const double x = r - t->r0;
    if (x <= t->ease) {
        *slope = k * (1.0 - x / t->ease);
        return k * (t->r0 + x - 0.5 * x * x / t->ease);
    }
    if (r >= t->rf) {
        *slope = 0.0;
        return 0.0;
    }
    const double top = k * (t->r0 + 0.5 * t->ease);
    const double len = t->rf - t->r0 - t->ease;
    const double u = (x - t->ease) / len;
    *slope = top * 6.0 * u * (u - 1.0) / len;
    return top * (2.0 * u * u * u - 3.0 * u * u + 1.0);
}

/* The angular weight omega at offset (dx, dy) from the apex. */
static double turn_weight(const fl_flow_turn *t, double dx, double dy)
{
    double a = atan2(dy, dx) - t->bisector;
    while (a > FL_PI)
        a -= 2.0 * FL_PI;
    while (a < -FL_PI)
        a += 2.0 * FL_PI;
    const double beyond = fabs(a) - t->half;
    return beyond <= 0.0 ? 1.0 : 1.0 - fl_smoothstep(beyond / t->fade_angle);
}

void fl_flow_turn_map(const fl_flow_turn *t, double *x, double *y)
{
    const double dx = *x - t->vx, dy = *y - t->vy;
    const double r2 = dx * dx + dy * dy;
    if (!(r2 > 0.0) || r2 >= t->rf * t->rf)
        return;
    const double om = turn_weight(t, dx, dy);
    if (!(om > 0.0))
        return;
    const double r = sqrt(r2);
    double slope;
    const double k = om * turn_psi(t, r, &slope) / r;
    *x += k * dx;
    *y += k * dy;
}

double fl_flow_turn_scale(const fl_flow_turn *t, double x, double y)
{
    const double dx = x - t->vx, dy = y - t->vy;
    const double r2 = dx * dx + dy * dy;
    if (r2 >= t->rf * t->rf)
        return 1.0;
    const double k = t->r1 / t->r0 - 1.0;
    if (!(r2 > 0.0))
        return 1.0 + k;
    const double om = turn_weight(t, dx, dy);
    if (!(om > 0.0))
        return 1.0;
    /* the radius r before the zoom: r + om psi(r) = rp, increasing in r
     * (slope >= 0.5), psi(r) <= k r; bracketed Newton */
    const double rp = sqrt(r2);
    double lo = rp / (1.0 + om * k), hi = rp, r = lo;
    for (int it = 0; it < 60; it++) {
        double slope;
        const double g = r + om * turn_psi(t, r, &slope) - rp;
        if (g > 0.0)
            hi = r;
        else
            lo = r;
        double next = r - g / (1.0 + om * slope);
        if (!(next > lo && next < hi))
            next = 0.5 * (lo + hi);
        const double step = fabs(next - r);
        r = next;
        if (step <= 1e-12 * rp)
            break;
    }
    return r > 0.0 ? rp / r : 1.0 + k;
}

typedef struct turns_ctx {
    const fl_frame *frame;
    const fl_focus *route;
    size_t n;
    double w0, w1;
    fl_flow_turn *out;
    size_t n_out, cap;
    size_t n_acute;              /* acute turns found */
    double last_x, last_y, last_r0; /* the last one's apex and r0 */
} turns_ctx;

/* The angle between the direction of (dx, dy) and angle a, in [0, pi]. */
static double angle_off(double dx, double dy, double a)
{
    double d = atan2(dy, dx) - a;
    while (d > FL_PI)
        d -= 2.0 * FL_PI;
    while (d < -FL_PI)
        d += 2.0 * FL_PI;
    return fabs(d);
}

/* The angle between the direction (ux, uy) at (x, y) and the ray from
 * the apex through (x, y), in [0, pi / 2]. */
static double off_ray(const fl_flow_turn *t, double x, double y, double ux, double uy)
{
    const double rx = x - t->vx, ry = y - t->vy;
    const double den = hypot(rx, ry) * hypot(ux, uy);
    return den > 0.0 ? acos(fmin(1.0, fabs(rx * ux + ry * uy) / den)) : 0.0;
}

/* Whether the zoom keeps the route's shape: near the apex (up to r0) it
 * is a uniform zoom, and farther out every route point that it moves by
 * more than w0 / 4 lies within 10 degrees of an arm's chord (seen from
 * the apex), so that the zoom slides it along the arm, and its segment
 * there runs within 45 degrees of the ray through it after the zoom.
 * The zoom's fade stretches the map across its rays by more than along
 * them, so a segment that crosses the rays is turned further across
 * them: an arm that wiggles (half a metre to either side every 2 m, as
 * a recorded track does: 27 degrees off its rays, 66 after the zoom)
 * would become a zigzag, while a straight arm stays on its ray (the
 * Munich route's zoomed turn: at most 31 degrees, a segment 98 m out
 * that runs 23 degrees off its ray). */
static int keeps_route(const fl_flow_turn *t, const turns_ctx *c)
{
    const double step = 0.25 * c->w0, small = 0.25 * c->w0, probe = 1e-3 * c->w0;
    const double near = t->r0, off_max = 10.0 * FL_PI / 180.0;
    const double across_max = 45.0 * FL_PI / 180.0;
    for (size_t k = 0; k < c->n; k++) {
        const fl_focus *s = &c->route[k];
        /* segments wholly beyond the zoom's reach */
        double lam = (t->vx - s->ax) * s->ux + (t->vy - s->ay) * s->uy;
        lam = lam < 0.0 ? 0.0 : (lam > s->length ? s->length : lam);
        if (hypot(s->ax + lam * s->ux - t->vx, s->ay + lam * s->uy - t->vy) >= t->rf)
            continue;
        const int m = 1 + (int)(s->length / step);
        for (int j = 0; j <= m; j++) {
            const double px = s->ax + (s->bx - s->ax) * j / m;
            const double py = s->ay + (s->by - s->ay) * j / m;
            double qx = px, qy = py;
            fl_flow_turn_map(t, &qx, &qy);
            const double dx = px - t->vx, dy = py - t->vy;
            if (hypot(qx - px, qy - py) <= small || hypot(dx, dy) <= near)
                continue;
            const double off = fmin(angle_off(dx, dy, t->bisector - t->half),
                                    angle_off(dx, dy, t->bisector + t->half));
            if (off > off_max)
                return 0;
            /* the segment's direction after the zoom, by a short probe */
            double ex = px + probe * s->ux, ey = py + probe * s->uy;
            fl_flow_turn_map(t, &ex, &ey);
            if (off_ray(t, qx, qy, ex - qx, ey - qy) > across_max)
                return 0;
        }
    }
    return 1;
}

/* The arm leaving by `end`: its points at arc lengths s and s + len. */
static void arm_line(const fl_route_graph *g, size_t end, double s, double len,
                     double p[4])
{
    fl_route_graph_arm_point(g, end, s, &p[0], &p[1]);
    fl_route_graph_arm_point(g, end, s + len, &p[2], &p[3]);
}

/* The corner of a turn drawn with more than one vertex: the point where
 * the lines of its arms (through their points at w1 and 2 w1) meet, on
 * the vertex's side of those points and within the uniform part of the
 * zoom about it (w0 / sin(half the lines' opening)) from the vertex. If
 * there is one, (vx, vy), the first arm's direction ua and the opening
 * become the lines'. */
static void corner_of(const fl_route_graph *g, size_t a, size_t b, double w0,
                      double w1, double *vx, double *vy, double *ua, double *open)
{
    double la[4], lb[4];
    arm_line(g, a, w1, w1, la);
    arm_line(g, b, w1, w1, lb);
    const double dax = la[2] - la[0], day = la[3] - la[1];
    const double dbx = lb[2] - lb[0], dby = lb[3] - lb[1];
    const double den = dax * dby - day * dbx;
    if (!(fabs(den) > 1e-9 * hypot(dax, day) * hypot(dbx, dby)))
        return; /* parallel */
    /* la0 + s da = lb0 + t db */
    const double ex = lb[0] - la[0], ey = lb[1] - la[1];
    const double s = (ex * dby - ey * dbx) / den, t = (ex * day - ey * dax) / den;
    const double ang_a = atan2(day, dax);
    double op = atan2(dby, dbx) - ang_a;
    if (op <= 0.0)
        op += 2.0 * FL_PI;
    if (!(s < 0.0 && t < 0.0 && op < FL_PI))
        return;
    const double cx = la[0] + s * dax, cy = la[1] + s * day;
    if (!(hypot(cx - *vx, cy - *vy) <= w0 / sin(0.5 * op)))
        return;
    *vx = cx;
    *vy = cy;
    *ua = ang_a;
    *open = op;
}

/* Whether the arm leaving by `end` is longer than d (its point at arc
 * length d is not its last vertex). */
static int arm_reaches(const fl_route_graph *g, size_t end, double d)
{
    double x0, y0, x1, y1;
    fl_route_graph_arm_point(g, end, d, &x0, &y0);
    fl_route_graph_arm_point(g, end, d * (1.0 + 1e-6), &x1, &y1);
    return x0 != x1 || y0 != y1;
}

static int turn_at(const fl_route_graph *g, size_t a, size_t b, double theta,
                   size_t degree, void *arg)
{
    turns_ctx *c = arg;
    const double open_max = 80.0 * FL_PI / 180.0;
    if (degree != 2 || theta >= FL_PI)
        return 1;
    /* the opening between the arms' chords from the apex to their points
     * at arc length w1 */
    double vx, vy, ax, ay, bx, by;
    fl_route_graph_end_xy(g, a, &vx, &vy);
    fl_route_graph_arm_point(g, a, c->w1, &ax, &ay);
    fl_route_graph_arm_point(g, b, c->w1, &bx, &by);
    double ua = atan2(ay - vy, ax - vx);
    double open = atan2(by - vy, bx - vx) - ua;
    if (open <= 0.0)
        open += 2.0 * FL_PI;
    if (theta - open > 20.0 * FL_PI / 180.0)
        corner_of(g, a, b, c->w0, c->w1, &vx, &vy, &ua, &open);
    if (!(open > 1e-6 && open < open_max))
        return 1;
    fl_flow_turn t;
    t.vx = vx;
    t.vy = vy;
    t.half = 0.5 * open;
    t.bisector = ua + t.half;
    t.r0 = c->w0 / sin(t.half);
    /* a corner drawn with several vertices is found at each of them, about
     * the same apex: counted once */
    if (!(c->n_acute && hypot(vx - c->last_x, vy - c->last_y) < fmax(t.r0, c->last_r0)))
        c->n_acute++;
    c->last_x = vx;
    c->last_y = vy;
    c->last_r0 = t.r0;
    t.ease = c->w0;
    t.fade_angle = 0.5 * FL_PI;
    t.own_opening = theta;
    /* the full zoom, else the half zoom */
    const double full = c->w1 / c->w0;
    const double scales[2] = {full, 0.5 * (1.0 + full)};
    int q = 0;
    for (; q < 2; q++) {
        t.r1 = t.r0 * scales[q];
        const double k = scales[q] - 1.0;
        /* the cubic fade's steepest slope is -1.5 top / len: -0.5 */
        t.rf = t.r0 + t.ease + 3.0 * k * (t.r0 + 0.5 * t.ease);
        /* the frame's border does not move: the zoom's reach stays inside */
        if (arm_reaches(g, a, t.r1) && arm_reaches(g, b, t.r1) &&
            fl_frame_holds_disc(c->frame, vx, vy, t.rf) && keeps_route(&t, c))
            break;
    }
    if (q == 2)
        return 1;
    t.by_half = q == 1;
    if (c->n_out == c->cap) {
        const size_t want = c->cap ? 2 * c->cap : 8;
        fl_flow_turn *grown = realloc(c->out, want * sizeof *grown);
        if (!grown)
            return 0;
        c->out = grown;
        c->cap = want;
    }
    c->out[c->n_out++] = t;

    return 1;
}

/* A zoom's rank where zooms clash: the vertex that turns most by itself
 * first, then the sharper zoom, then the route's order. */
typedef struct turn_rank {
    double own, half;
    size_t index;
} turn_rank;

static int by_rank(const void *pa, const void *pb)
{
    const turn_rank *a = pa, *b = pb;
    if (a->own != b->own)
        return a->own < b->own ? -1 : 1;
    if (a->half != b->half)
        return a->half < b->half ? -1 : 1;
    return a->index < b->index ? -1 : (a->index > b->index);
}

/* Drops the zooms whose apex lies within the reach of a kept one (or the
 * kept one's within theirs), taking them by rank; the kept stay in the
 * route's order. 0 out of memory. */
static int keep_apart(fl_flow_turn *t, size_t *n)
{
    if (*n < 2)
        return 1;
    turn_rank *rank = malloc(*n * sizeof *rank);
    unsigned char *kept = calloc(*n, 1);
    if (!rank || !kept) {
        free(rank);
        free(kept);
        return 0;
    }
    for (size_t i = 0; i < *n; i++)
        rank[i] = (turn_rank){t[i].own_opening, t[i].half, i};
    qsort(rank, *n, sizeof *rank, by_rank);
    size_t n_kept = 0; /* rank[0, n_kept) holds the kept */
    for (size_t k = 0; k < *n; k++) {
        const fl_flow_turn *p = &t[rank[k].index];
        int clash = 0;
        for (size_t q = 0; q < n_kept && !clash; q++) {
            const fl_flow_turn *o = &t[rank[q].index];
            clash = hypot(p->vx - o->vx, p->vy - o->vy) < fmax(p->rf, o->rf);
        }
        if (!clash) {
            kept[rank[k].index] = 1;
            rank[n_kept++] = rank[k];
        }
    }
    size_t m = 0;
    for (size_t i = 0; i < *n; i++)
        if (kept[i])
            t[m++] = t[i];
    *n = m;
    free(rank);
    free(kept);
    return 1;
}

fl_status fl_flow_turns(const fl_frame *frame, const fl_focus *route, size_t n,
                        double w0, double w1, fl_flow_turn **out,
                        size_t *n_out, size_t *n_acute, fl_error *err)
{
    *out = NULL;
    *n_out = 0;
    *n_acute = 0;
    if (n < 2 || !(w1 > w0))
        return FL_OK;
    turns_ctx c = {frame, route, n, w0, w1, NULL, 0, 0, 0, 0.0, 0.0, 0.0};
    const fl_status st = fl_route_visit_turns(route, n, turn_at, &c, err);
    if (st != FL_OK) {
        free(c.out);
        return st;
    }
    if (!keep_apart(c.out, &c.n_out)) {
        free(c.out);
        return fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for the route's turns");
    }
    *n_acute = c.n_acute;
    *out = c.out;
    *n_out = c.n_out;
    return FL_OK;
}

void fl_flow_turn_box(const void *turns, size_t k, double box[4], double *half)
{
    const fl_flow_turn *t = (const fl_flow_turn *)turns + k;
    box[0] = t->vx - t->rf;
    box[1] = t->vy - t->rf;
    box[2] = t->vx + t->rf;
    box[3] = t->vy + t->rf;
    *half = t->rf;
}
