/*
 * focus_line.c: one focus line with its core and damping sections
 * (eqs. 1-4), read as in docs/model.md: the damping factors scale the
 * displacement p' - p, not the position vector (the misprint of eq. 2).
 */
#include "fl_internal.h"

#include <math.h>

void fl_focus_set_ends(fl_focus *f, double ax, double ay, double bx, double by)
{
    const double length = hypot(bx - ax, by - ay);
    f->ax = ax;
    f->ay = ay;
    f->bx = bx;
    f->by = by;
    f->length = length;
    f->ux = (bx - ax) / length;
    f->uy = (by - ay) / length;
}

double fl_focus_nearest2(const fl_focus *f, double x, double y, double *t)
{
    double u = (x - f->ax) * f->ux + (y - f->ay) * f->uy;
    u = u < 0.0 ? 0.0 : (u > f->length ? f->length : u);
    *t = u;
    const double qx = f->ax + u * f->ux - x, qy = f->ay + u * f->uy - y;
    return qx * qx + qy * qy;
}

/* eq. (3) with u = t / a: 2u^3 - 3u^2 + 1 */
static double damping_by_distance(double t, double a)
{
    const double u = t / a;
    return 1.0 - u * u * (3.0 - 2.0 * u);
}

fl_vec fl_focus_line_eval(const fl_focus *f, const fl_frame *frame,
                          double px, double py, double *dist2)
{
    const fl_vec none = {0.0, 0.0};
    const double vx = px - f->ax, vy = py - f->ay;
    const double lambda = vx * f->ux + vy * f->uy;
    const double d = vy * f->ux - vx * f->uy; /* along n = (-uy, ux) */

    /* eq. (8): r_i is the distance to the core segment A-B; beyond an end,
     * measured from that end itself, so that the end is exactly at 0 */
    if ((vx == 0.0 && vy == 0.0) || (px == f->bx && py == f->by)) {
        *dist2 = 0.0; /* an end of the line, whatever rounding says */
        return none;
    }
    if (lambda <= 0.0)
        *dist2 = vx * vx + vy * vy;
    else if (lambda >= f->length)
        *dist2 = (px - f->bx) * (px - f->bx) + (py - f->by) * (py - f->by);
    else
        *dist2 = d * d;

    if (d == 0.0 || lambda < -f->damping || lambda > f->length + f->damping)
        return none; /* on the line, or outside the area of influence */

    const double sign = d > 0.0 ? 1.0 : -1.0;
    const double mx = -f->uy * sign, my = f->ux * sign;
    const double r = fabs(d);
    const double qx = f->ax + lambda * f->ux, qy = f->ay + lambda * f->uy;
    double k = fl_radial_shift(r, fl_frame_ray_length(frame, qx, qy, mx, my),
                               f->w0, f->w1);
    if (k == 0.0)
        return none;

    if (lambda < 0.0 || lambda > f->length) {
        /* damping section: DMP_d(t) * |sin tau|, tau seen from the core end */
        const double t = lambda < 0.0 ? -lambda : lambda - f->length;
        /* |sin tau| = r / |P - E|, with |P - E| = hypot(r, t): the same
         * number, but never below r, so rounding at the very end of the
         * core cannot divide by zero */
        k *= damping_by_distance(t, f->damping) * (r / hypot(r, t));
    }
    const fl_vec delta = {k * mx, k * my};
    return delta;
}
