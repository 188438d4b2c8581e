/*
 * focus_point.c: a focus point (eq. 1 with a point as centre, section 5):
 * the disc of radius R0 around C grows to radius R1.
 */
#include "fl_internal.h"

#include <math.h>

fl_vec fl_focus_point_eval(const fl_focus *f, const fl_frame *frame,
                           double px, double py, double *dist2)
{
    const fl_vec none = {0.0, 0.0};
    const double vx = px - f->ax, vy = py - f->ay;
    *dist2 = vx * vx + vy * vy;
    if (*dist2 == 0.0)
        return none;
    const double r = sqrt(*dist2);
    const double mx = vx / r, my = vy / r;
    const double k = fl_radial_shift(
        r, fl_frame_ray_length(frame, f->ax, f->ay, mx, my), f->w0, f->w1);
    const fl_vec delta = {k * mx, k * my};
    return delta;
}
