/*
 * focus_line.c: one focus line with its core and damping sections
 * (eqs. 1-4), read as in docs/model.md: the damping factors scale the
 * displacement p' - p, not the position vector (the misprint of eq. 2).
 */
#include "fl_internal.h"

#include <math.h>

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

    /* eq. (8): r_i is the distance to the core segment A-B */
    const double lc = lambda < 0.0 ? 0.0 : (lambda > f->length ? f->length : lambda);
    const double cx = vx - lc * f->ux, cy = vy - lc * f->uy;
    *dist2 = cx * cx + cy * cy;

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
        const double ex = lambda < 0.0 ? f->ax : f->bx;
        const double ey = lambda < 0.0 ? f->ay : f->by;
        k *= damping_by_distance(t, f->damping) * (r / hypot(px - ex, py - ey));
    }
    const fl_vec delta = {k * mx, k * my};
    return delta;
}
