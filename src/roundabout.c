/*
 * roundabout.c: which closed rings of the data are roundabouts that the
 * route runs along, and which parts of them the route leaves.
 *
 * The flow blend keeps the route where it is and pushes everything else
 * out of the widened corridor, so a roundabout that the route follows for
 * part of its ring would lose its shape: the arc on the route stays, the
 * rest of the ring is pushed away from it. Treated as part of the route
 * (fl_model_add_kept_line), the rest of the ring stays too, and the map is
 * pushed away from the whole ring.
 */
#include "fl_roundabout.h"

#include <math.h>
#include <stdlib.h>

#define FL_RING_PI 3.14159265358979323846

/* Distance from (px, py) to the segment a-b. */
static double to_segment(double px, double py, double ax, double ay,
                         double bx, double by)
{
    const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
    double t = len2 > 0.0 ? ((px - ax) * dx + (py - ay) * dy) / len2 : 0.0;
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    return hypot(px - ax - t * dx, py - ay - t * dy);
}

/* Whether the segment p-q lies along a route line: both ends and its
 * middle within tol of the route. */
static int on_route(const fl_foci *foci, double px, double py, double qx,
                    double qy, double tol)
{
    const double pts[3][2] = {{px, py}, {0.5 * (px + qx), 0.5 * (py + qy)}, {qx, qy}};
    for (int k = 0; k < 3; k++) {
        int near = 0;
        for (size_t i = 0; i < foci->n_lines && !near; i++) {
            const fl_foci_line *l = &foci->lines[i];
            if (l->kind != FL_FOCUS_ROUTE)
                continue;
            for (size_t j = 1; j < l->n && !near; j++)
                near = to_segment(pts[k][0], pts[k][1], l->x[j - 1], l->y[j - 1],
                                  l->x[j], l->y[j]) <= tol;
        }
        if (!near)
            return 0;
    }
    return 1;
}

/* Twice the signed area and the centroid of the closed ring. */
static double ring_area2(const double *x, const double *y, size_t n,
                         double *cx, double *cy)
{
    double a2 = 0.0, sx = 0.0, sy = 0.0;
    /* relative to the first vertex, for precision in projected CRSs */
    for (size_t i = 0; i + 1 < n; i++) {
        const double x0 = x[i] - x[0], y0 = y[i] - y[0];
        const double x1 = x[i + 1] - x[0], y1 = y[i + 1] - y[0];
        const double c = x0 * y1 - x1 * y0;
        a2 += c;
        sx += (x0 + x1) * c;
        sy += (y0 + y1) * c;
    }
    if (a2 != 0.0) {
        *cx = x[0] + sx / (3.0 * a2);
        *cy = y[0] + sy / (3.0 * a2);
    } else {
        *cx = x[0];
        *cy = y[0];
    }
    return a2;
}

double fl_ring_spread(const double *x, const double *y, size_t n)
{
    double cx, cy;
    ring_area2(x, y, n, &cx, &cy);
    double lo = INFINITY, hi = 0.0, sum = 0.0;
    for (size_t i = 0; i + 1 < n; i++) {
        const double r = hypot(x[i] - cx, y[i] - cy);
        lo = r < lo ? r : lo;
        hi = r > hi ? r : hi;
        sum += r;
    }
    const double mean = sum / (double)(n - 1);
    return mean > 0.0 ? (hi - lo) / mean : 0.0;
}

int fl_roundabout_runs(const double *x, const double *y, size_t n,
                       const fl_foci *foci, double w_old, double w_new,
                       fl_ring_run_fn fn, void *ctx)
{
    if (n < 4 || x[0] != x[n - 1] || y[0] != y[n - 1])
        return 0;
    double perimeter = 0.0, cx, cy;
    for (size_t i = 0; i + 1 < n; i++)
        perimeter += hypot(x[i + 1] - x[i], y[i + 1] - y[i]);
    const double area = 0.5 * fabs(ring_area2(x, y, n, &cx, &cy));
    if (!(perimeter > 0.0) || 4.0 * FL_RING_PI * area / (perimeter * perimeter) < 0.85 ||
        perimeter / (2.0 * FL_RING_PI) > w_new)
        return 0;
    const size_t m = n - 1; /* segments */
    unsigned char *on = malloc(m);
    if (!on)
        return 0;
    double covered = 0.0;
    size_t first_on = m;
    for (size_t i = 0; i < m; i++) {
        on[i] = (unsigned char)on_route(foci, x[i], y[i], x[i + 1], y[i + 1], w_old / 16.0);
        if (on[i]) {
            covered += hypot(x[i + 1] - x[i], y[i + 1] - y[i]);
            if (first_on == m)
                first_on = i;
        }
    }
    int found = covered >= 0.1 * perimeter && covered < perimeter;
    if (found) {
        /* runs of segments off the route, walking round from a segment on
         * it so that no run wraps past the ring's closing vertex unseen */
        double *rx = malloc((m + 1) * sizeof *rx), *ry = malloc((m + 1) * sizeof *ry);
        found = rx && ry;
        size_t len = 0;
        for (size_t k = 1; found && k <= m; k++) {
            const size_t i = (first_on + k) % m;
            if (!on[i]) {
                if (len == 0) {
                    rx[0] = x[i];
                    ry[0] = y[i];
                    len = 1;
                }
                rx[len] = x[i + 1];
                ry[len] = y[i + 1];
                len++;
            } else if (len) {
                fn(ctx, rx, ry, len);
                len = 0;
            }
        }
        free(rx);
        free(ry);
    }
    free(on);
    return found;
}
