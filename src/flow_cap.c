/*
 * flow_cap.c: the blockage cap of a gradient line. Followed from the route
 * outwards, a gradient line of d_s runs freely where |grad d_s| is near 1
 * and meets the lines of another leg head on where |grad d_s| drops (the
 * ridge between two legs). The blockage B(c) = int_0^c beta(|g|) dc' with
 * beta = smoothstep((g_hi - |g|) / (g_hi - g_lo)) measures that; the cap is
 * the level where B reaches b_star, where the line leaves the frame, or
 * fmax. B is the integral of a continuous function, so the cap changes
 * continuously from one line to the next.
 */
#include "fl_flow.h"

#include <math.h>

static double smoothstep(double t)
{
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    return t * t * (3.0 - 2.0 * t);
}

static double beta(const fl_flow_params *p, double g2)
{
    return smoothstep((p->g_hi - sqrt(g2)) / (p->g_hi - p->g_lo));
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

double fl_flow_trace_cap(const fl_flow *f, double x, double y)
{
    const fl_flow_params *p = &f->p;
    const double floor_level = 0.5 * p->h, gmin2 = p->gmin * p->gmin;
    double c, gx, gy;
    if (!fl_flow_sample(f, x, y, &c, &gx, &gy))
        return p->fmax;
    double blocked = 0.0;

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
    }
    if (blocked >= p->b_star)
        return c; /* blocked below X: X stays where it is */

    /* Forwards, until the blockage is used up, the frame or fmax. */
    double fx = x, fy = y, ell = p->fmax;
    for (int it = 0; it < 800; it++) {
        double hx, hy, c2;
        if (!fl_flow_sample(f, fx, fy, &cc, &gx, &gy)) {
            ell = cc < p->fmax ? cc : p->fmax;
            break;
        }
        if (border_distance(&f->frame, fx, fy) <= 0.0 || cc >= p->fmax) {
            ell = cc < p->fmax ? cc : p->fmax;
            break;
        }
        const double dc = 0.25 * p->h + 0.05 * cc;
        double g2 = gx * gx + gy * gy;
        if (g2 < gmin2)
            g2 = gmin2;
        if (!fl_flow_sample(f, fx + 0.5 * dc * gx / g2, fy + 0.5 * dc * gy / g2,
                            &c2, &hx, &hy)) {
            ell = cc < p->fmax ? cc : p->fmax;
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
        fx += dc * hx / h2;
        fy += dc * hy / h2;
    }
    const double lo = c > p->fmax ? c : p->fmax;
    return ell < lo ? ell : lo;
}
