/*
 * distortion.c: the distortion function D of the paper's eq. (6).
 *
 * The second branch is used in its conjugate form (docs/model.md): the
 * printed form divides 0 by 0 when s0 = s1. The shift D(s) - s is computed
 * from factored expressions that contain no difference of nearly equal
 * numbers, so a displacement stays exact however close s0 and s1 are.
 */
#include "fl_internal.h"

#include <math.h>

static int domain_ok(double s0, double s1)
{
    return s0 > 0.0 && s1 >= s0 && s1 < 1.0;
}

/* D(s) - s for s in [0, 1], 0 < s0 <= s1 < 1. */
static double shift(double s, double s0, double s1)
{
    double sh, slope;
    fl_distortion_shift_slope(s, s0, s1, &sh, &slope);
    return sh;
}

void fl_distortion_shift_slope(double s, double s0, double s1, double *shift_out,
                               double *slope)
{
    const double ds = s1 - s0;
    if (s <= s0) {
        /* e s^2 + f s - s = (s1 - s0) q (2 - q), q = s / s0 */
        const double q = s / s0;
        *shift_out = ds * q * (2.0 - q);
        *slope = 2.0 * (s0 - s1) / (s0 * s0) * s + 2.0 * s1 / s0 - 1.0;
        return;
    }
    /* D = 1 - 2x / (h + S), x = 1 - s, S = sqrt(h^2 + 4 g x);
     * D - s = x (h + S - 2) / (h + S), and
     * h + S - 2 = (s1 - s0) (2/b + 4 (s - s0) / (b^2 (S + 1))), b = 1 - s1;
     * D' = (2 (h + S) - 4 g x / S) / (h + S)^2 */
    const double x = 1.0 - s;
    const double b = 1.0 - s1;
    const double h = 2.0 * (1.0 - s0) / b - 1.0;
    const double g = (s0 - s1) / (b * b);
    const double root = sqrt(h * h + 4.0 * g * x);
    const double excess = ds * (2.0 / b + 4.0 * (s - s0) / (b * b * (root + 1.0)));
    const double hs = h + root;
    *shift_out = x * excess / hs;
    *slope = (2.0 * hs - 4.0 * g * x / root) / (hs * hs);
}

static double clamp01(double s)
{
    return s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
}

double fl_distortion_shift(double s, double s0, double s1)
{
    if (!domain_ok(s0, s1) || isnan(s))
        return NAN;
    return shift(clamp01(s), s0, s1);
}

double fl_distortion(double s, double s0, double s1)
{
    if (!domain_ok(s0, s1) || isnan(s))
        return NAN;
    s = clamp01(s);
    return s + shift(s, s0, s1);
}

double fl_radial_shift(double r, double r_max, double w0, double w1)
{
    if (!(r > 0.0) || !(r_max > r))
        return 0.0;
    const double s1 = w1 / r_max;
    if (!(s1 < 1.0))
        return 0.0; /* the new width does not fit between focus and border */
    return shift(r / r_max, w0 / r_max, s1) * r_max;
}
