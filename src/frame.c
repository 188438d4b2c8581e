/*
 * frame.c: the map sheet, an axis-aligned rectangle that does not move.
 */
#include "fl_internal.h"

#include <math.h>

int fl_frame_contains_strictly(const fl_frame *frame, double x, double y)
{
    return x > frame->xmin && x < frame->xmax && y > frame->ymin &&
           y < frame->ymax;
}

int fl_frame_holds_disc(const fl_frame *frame, double x, double y, double r)
{
    return x - r > frame->xmin && x + r < frame->xmax && y - r > frame->ymin &&
           y + r < frame->ymax;
}

/* The distance along one axis from q to the bound the direction m points
 * at, or +inf when m does not move along that axis. */
static double axis_exit(double q, double m, double lo, double hi)
{
    if (m > 0.0)
        return (hi - q) / m;
    if (m < 0.0)
        return (lo - q) / m;
    return INFINITY;
}

double fl_frame_ray_length(const fl_frame *frame, double qx, double qy,
                           double mx, double my)
{
    if (qx < frame->xmin || qx > frame->xmax || qy < frame->ymin ||
        qy > frame->ymax)
        return 0.0;
    const double tx = axis_exit(qx, mx, frame->xmin, frame->xmax);
    const double ty = axis_exit(qy, my, frame->ymin, frame->ymax);
    const double t = tx < ty ? tx : ty;
    return isfinite(t) ? t : 0.0;
}
