/*
 * flow_rings.c: roundabouts on the route enlarged about their centre, for
 * the flow model (docs/quality.md, "Roundabouts").
 *
 * The flow keeps the route where it is, so a roundabout the route runs
 * along keeps its radius R while its ring is drawn W1 wide: the widened
 * ring covers its inside up to R - w1 from the centre, and what lies
 * inside (a park, a fountain, paths) cannot leave it; the gradient lines
 * of d_s meet at the centre, where d_s is only about 0.68 R, so the flow
 * has no room to push it. The paper's answer (section 5) is a focus point
 * that enlarges the roundabout. Here every roundabout found on the route
 * (fl_model_add_roundabout) is enlarged by a radial map about the centre
 * of its fitted circle that keeps its inside as it is and widens the
 * band of route information along the inner side of the ring by
 * w1 / w0, as the flow widens it elsewhere:
 *   r <= a = R_lo - w0:   psi(r) = r
 *   a < r <= R_lo:        psi(r) = r + delta (r - a)^2 / w0^2
 *   R_lo < r <= R_hi:     psi(r) = r + delta
 *   R_hi < r:             psi(r) = r + delta (1 - 3 u^2 + 2 u^3),
 *                         u = (r - R_hi) / L, up to u = 1
 * with delta = w1 - w0, R_lo and R_hi the least and greatest distance of
 * the ring's vertices from the centre (the ring moves out by delta
 * exactly, as round as it was) and L = 4 delta (the radial slope stays at
 * least 0.625). The slope inside the band rises from 1 to 1 + 2 delta / w0,
 * the slope of the flow's own level map at the route. psi is increasing:
 * the map is one-to-one and keeps every ray from the centre, so roads
 * entering the roundabout radially stay on their lines. Inside the moved
 * ring the flow then does nothing (its level map starts at c1 there,
 * flow.c): what lies inside is already w1 from the ring.
 * A ring is enlarged only when that keeps the route's shape: where the
 * route runs near the ring without being on it (along it, past it), the
 * radial shift would push the route sideways by up to w1 - w0
 * (fl_flow_ring_keeps_route, as the zoom of a turn is refused where it
 * would bend the route, flow_turns.c).
 *
 * Rings nested about one centre (a path round a fountain inside the ring
 * of the road, both on the route) are enlarged together by one radial
 * map about the outermost's centre (fl_flow_ring_make_nest): enlarged
 * alone, the inner ring's shift would push the route along the outer one
 * sideways, and the outer one's leaves everything inside it where it is,
 * in both rings' corridors. Every band of w0 that faces what lies inside
 * or between the rings widens to w1: each ring's inner band, and every
 * ring's but the outermost's outer band, where the shift rises by
 * delta (1 - (1 - x)^2), x = (r - R_hi) / w0 across it (the slope
 * 1 + 2 delta / w0 at the ring again, 1 at the band's end). Between the
 * bands the shift is constant, so each ring moves out by the same shift
 * all round, and what lies between two rings farther than w0 from both
 * ends w1 from both. n rings move the outermost out by (2 n - 1) delta,
 * faded as above over L = 4 times that; the rings must lie at least
 * 2 w0 apart, so that the bands do not overlap. A ring whose centre lies
 * off the common one by e is taken as lying e farther in and out.
 */
#include "fl_flow.h"

#include <math.h>

/* Completes g, whose bands (ramp_at[0..n_ramps)) and outermost ring
 * (r_lo, r_hi) are set: where nothing moves, the outermost ring's shift
 * and its fade; 0 when the map would reach the frame's border. */
static int ring_finish(const fl_frame *frame, fl_flow_ring *g)
{
    g->a = g->ramp_at[0];
    g->shift = g->n_ramps * g->delta;
    g->fade = 4.0 * g->shift;
    return fl_frame_holds_disc(frame, g->cx, g->cy, g->r_hi + g->fade);
}

int fl_flow_ring_make(const fl_frame *frame, double cx, double cy, double r_lo,
                      double r_hi, double w0, double w1, fl_flow_ring *out)
{
    return fl_flow_ring_make_nest(frame, cx, cy, &r_lo, &r_hi, 1, w0, w1, out);
}

int fl_flow_ring_make_nest(const fl_frame *frame, double cx, double cy,
                           const double *lo, const double *hi, int n, double w0,
                           double w1, fl_flow_ring *out)
{
    const double delta = w1 - w0;
    if (!(delta > 0.0) || n < 1 || n > FL_FLOW_RING_NEST || !(lo[0] > w0))
        return 0; /* no inside beyond the ring's route information */
    fl_flow_ring g = {.cx = cx, .cy = cy, .r_lo = lo[n - 1], .r_hi = hi[n - 1],
                      .delta = delta, .w0 = w0, .n_nest = n};
    for (int k = 0; k < n; k++) {
        if (!(hi[k] >= lo[k]) || (k && !(lo[k] - w0 >= hi[k - 1] + w0)))
            return 0; /* the bands would overlap */
        g.nest_lo[k] = lo[k];
        g.nest_hi[k] = hi[k];
        if (k) {
            g.ramp_at[g.n_ramps] = hi[k - 1];
            g.ramp_in[g.n_ramps++] = 0;
        }
        g.ramp_at[g.n_ramps] = lo[k] - w0;
        g.ramp_in[g.n_ramps++] = 1;
    }
    if (!ring_finish(frame, &g))
        return 0; /* the frame's border does not move */
    *out = g;
    return 1;
}

/* The radial shift psi(r) - r: each band's ramp by delta, delta x^2 on a
 * ring's inner side, delta (1 - (1 - x)^2) on its outer side (x the
 * offset into the band over w0), so that the slope is 1 + 2 delta / w0
 * at the ring and 1 at the band's other end; beyond the outermost ring
 * the shift fades out. */
static double ring_shift(const fl_flow_ring *g, double r)
{
    if (r <= g->a)
        return 0.0;
    if (r <= g->r_hi) {
        double s = 0.0;
        for (int k = 0; k < g->n_ramps; k++) {
            if (r <= g->ramp_at[k])
                break;
            double x = (r - g->ramp_at[k]) / g->w0;
            if (x > 1.0)
                x = 1.0;
            s += g->ramp_in[k] ? g->delta * x * x
                               : g->delta * (1.0 - (1.0 - x) * (1.0 - x));
        }
        return s;
    }
    const double u = (r - g->r_hi) / g->fade;
    if (u >= 1.0)
        return 0.0;
    return g->shift * (1.0 - u * u * (3.0 - 2.0 * u));
}

void fl_flow_ring_map(const fl_flow_ring *g, double *x, double *y)
{
    const double dx = *x - g->cx, dy = *y - g->cy;
    const double r = hypot(dx, dy);
    if (!(r > g->a) || r >= g->r_hi + g->fade)
        return;
    const double k = ring_shift(g, r) / r;
    *x += k * dx;
    *y += k * dy;
}

int fl_flow_ring_keeps_route(const fl_flow_ring *g, const fl_focus *route,
                             size_t n)
{
    const double moved = 0.25 * g->w0, band = 0.25 * g->w0;
    const double cos_limit = sqrt(0.5); /* 45 degrees */
    for (size_t i = 0; i < n; i++) {
        const fl_focus *s = &route[i];
        const double ux = s->bx - s->ax, uy = s->by - s->ay;
        const double len = hypot(ux, uy);
        if (!(len > 0.0))
            continue;
        const long steps = (long)ceil(len / band);
        for (long k = 0; k <= steps; k++) {
            const double t = (double)k / (double)steps;
            const double dx = s->ax + t * ux - g->cx, dy = s->ay + t * uy - g->cy;
            const double r = hypot(dx, dy);
            int on_ring = 0;
            for (int j = 0; j < g->n_nest && !on_ring; j++)
                on_ring = r >= g->nest_lo[j] - band && r <= g->nest_hi[j] + band;
            if (on_ring)
                continue; /* on a ring: it moves out with it */
            if (!(ring_shift(g, r) > moved))
                continue;
            if (fabs(dx * ux + dy * uy) < cos_limit * r * len)
                return 0; /* pushed sideways: across the route */
        }
    }
    return 1;
}

int fl_flow_ring_inside(const fl_flow_ring *g, double x, double y)
{
    const double rr = g->r_lo + g->shift;
    const double dx = x - g->cx, dy = y - g->cy;
    return dx * dx + dy * dy < rr * rr;
}
