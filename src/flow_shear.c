/*
 * flow_shear.c: close legs sheared apart, where the legs' flow cannot move
 * them (flow_legs_auto.c; docs/quality.md, "Legs sheared apart").
 *
 * The legs' flow pushes the map away from the ridge between two legs all
 * round it, so it also pushes the turn at the end of a run outwards
 * round the ridge's end, where the route's flow then folds the map. A
 * shear keeps every point's place along the ridge: in a piece's own
 * coordinates, x along it from its start and t across it, a point goes
 * from (x, t) to (x, t + D a(x) psi(t)). D is the push that takes the
 * legs, at t = +-g (the piece's half gap), to its new half width (1.8 w1,
 * as the legs' flow); a(x) is 1 along the piece and fades to 0 over
 * FL_SHEAR_FADE D beyond its ends; psi rises as (3 s - s^3) / 2 (s = |t| /
 * g) to 1 at the legs, with slope 0 there, and fades back to 0 over
 * FL_SHEAR_FADE D outside them, so the map across the piece is compressed
 * to no less than 1 - 1.5 / FL_SHEAR_FADE = 0.75 of its scale. Only t
 * changes, and increasingly, so one sheared piece is one-to-one whatever
 * a(x); the pieces' shifts are summed, divided by the sum of their a where
 * it exceeds 1 (pieces of a run overlap at its joints), and faded out at
 * the frame's border as the flow is.
 */
#include "fl_flow.h"

#include <math.h>

void fl_flow_shear_point(const fl_flow *f, double *x, double *y)
{
    double sx = 0.0, sy = 0.0, sa = 0.0;
    for (size_t k = 0; k < f->n_shear; k++) {
        const fl_focus *r = &f->shear[k];
        const double g = r->w0, D = r->w1 - r->w0;
        if (!(D > 0.0))
            continue;
        const double px = *x - r->ax, py = *y - r->ay;
        const double xl = px * r->ux + py * r->uy;
        const double t = -px * r->uy + py * r->ux;
        const double fade = FL_SHEAR_FADE * D;
        double a = 1.0;
        if (xl < 0.0)
            a = 1.0 - fl_smoothstep(-xl / fade);
        else if (xl > r->length)
            a = 1.0 - fl_smoothstep((xl - r->length) / fade);
        if (a <= 0.0)
            continue;
        const double at = fabs(t);
        double psi;
        if (at <= g) {
            const double u = at / g;
            psi = 0.5 * (3.0 * u - u * u * u);
        } else {
            psi = 1.0 - fl_smoothstep((at - g) / fade);
        }
        if (psi <= 0.0)
            continue;
        if (t < 0.0)
            psi = -psi;
        sx -= a * D * psi * r->uy;
        sy += a * D * psi * r->ux;
        sa += a;
    }
    if (sa == 0.0)
        return; /* no piece reaches (x, y) */
    if (sa > 1.0) {
        sx /= sa;
        sy /= sa;
    }
    const double b = fl_flow_border(f, *x, *y);
    *x += b * sx;
    *y += b * sy;
}
