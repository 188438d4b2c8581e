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
#include "fl_internal.h"
#include "fl_roundabout.h"

#include <math.h>
#include <stdlib.h>

#define FL_RING_PI 3.14159265358979323846

double fl_segment_distance(double px, double py, double ax, double ay,
                           double bx, double by)
{
    const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
    double t = len2 > 0.0 ? ((px - ax) * dx + (py - ay) * dy) / len2 : 0.0;
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    return hypot(px - ax - t * dx, py - ay - t * dy);
}

double fl_foci_route_distance(const fl_foci *foci, double x, double y)
{
    double best = INFINITY;
    for (size_t i = 0; i < foci->n_lines; i++) {
        const fl_foci_line *l = &foci->lines[i];
        if (l->kind != FL_FOCUS_ROUTE)
            continue;
        for (size_t j = 1; j < l->n; j++) {
            const double d =
                fl_segment_distance(x, y, l->x[j - 1], l->y[j - 1], l->x[j], l->y[j]);
            best = d < best ? d : best;
        }
    }
    return best;
}

/* Whether the segment p-q lies along a route line: both ends and its
 * middle within tol of the route. */
static int on_route(const fl_foci *foci, double px, double py, double qx,
                    double qy, double tol)
{
    return fl_foci_route_distance(foci, px, py) <= tol &&
           fl_foci_route_distance(foci, 0.5 * (px + qx), 0.5 * (py + qy)) <= tol &&
           fl_foci_route_distance(foci, qx, qy) <= tol;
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

int fl_ring_fit(const double *x, const double *y, size_t n, double *cx,
                double *cy, double *r_lo, double *r_hi, double *r_mean)
{
    if (n < 3)
        return 0;
    /* x^2 + y^2 + D x + E y + F = 0 in least squares, coordinates taken
     * from their mean for precision */
    double mx = 0.0, my = 0.0;
    for (size_t i = 0; i < n; i++) {
        mx += x[i];
        my += y[i];
    }
    mx /= (double)n;
    my /= (double)n;
    double sxx = 0.0, sxy = 0.0, syy = 0.0, sxz = 0.0, syz = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double u = x[i] - mx, v = y[i] - my, z = u * u + v * v;
        sxx += u * u;
        sxy += u * v;
        syy += v * v;
        sxz += u * z;
        syz += v * z;
    }
    /* with centred coordinates the normal equations give D, E from a 2x2
     * system (sum u = sum v = 0) */
    const double det = sxx * syy - sxy * sxy;
    if (!(fabs(det) > 0.0))
        return 0;
    const double d = -(sxz * syy - syz * sxy) / det;
    const double e = -(syz * sxx - sxz * sxy) / det;
    const double ux = -0.5 * d, uy = -0.5 * e;
    double lo = INFINITY, hi = 0.0, sum = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double r = hypot(x[i] - mx - ux, y[i] - my - uy);
        lo = r < lo ? r : lo;
        hi = r > hi ? r : hi;
        sum += r;
    }
    *cx = mx + ux;
    *cy = my + uy;
    *r_lo = lo;
    *r_hi = hi;
    *r_mean = sum / (double)n;
    return 1;
}

int fl_ring_circle(const double *x, const double *y, size_t n, fl_ring *ring)
{
    double mean;
    if (!fl_ring_fit(x, y, n, &ring->cx, &ring->cy, &ring->r_lo, &ring->r_hi, &mean))
        return 0;
    /* the ring's segments, not only its vertices, lie from r_lo out (their
     * chords dip inside the circle) */
    for (size_t i = 1; i < n; i++) {
        const double d = fl_segment_distance(ring->cx, ring->cy, x[i - 1], y[i - 1], x[i], y[i]);
        ring->r_lo = d < ring->r_lo ? d : ring->r_lo;
    }
    return 1;
}

double fl_ring_spread(const double *x, const double *y, size_t n)
{
    double cx, cy, lo, hi, mean;
    if (!fl_ring_fit(x, y, n, &cx, &cy, &lo, &hi, &mean))
        return 0.0;
    return mean > 0.0 ? (hi - lo) / mean : 0.0;
}

typedef struct piece_end {
    double x, y;
    size_t piece;
    int last; /* 0: the piece's first vertex, 1: its last */
} piece_end;

static int by_point(const void *a, const void *b)
{
    const piece_end *p = a, *q = b;
    if (p->x != q->x)
        return p->x < q->x ? -1 : 1;
    if (p->y != q->y)
        return p->y < q->y ? -1 : 1;
    return p->piece < q->piece ? -1 : (p->piece > q->piece);
}

static double piece_length(const fl_ring_piece *p)
{
    double len = 0.0;
    for (size_t i = 1; i < p->n; i++)
        len += hypot(p->x[i] - p->x[i - 1], p->y[i] - p->y[i - 1]);
    return len;
}

/* The pieces' ends at (x, y): ends[*from .. *to). */
static void ends_at(const piece_end *ends, size_t n, double x, double y,
                    size_t *from, size_t *to)
{
    size_t lo = 0, hi = n;
    while (lo < hi) { /* the first end not before (x, y) */
        const size_t mid = (lo + hi) / 2;
        if (ends[mid].x < x || (ends[mid].x == x && ends[mid].y < y))
            lo = mid + 1;
        else
            hi = mid;
    }
    *from = lo;
    while (lo < n && ends[lo].x == x && ends[lo].y == y)
        lo++;
    *to = lo;
}

/* Appends piece p to the ring, walked from its end `from_last` (1: from
 * its last vertex backwards), without its first vertex when skip. */
static size_t append(double *rx, double *ry, size_t len, const fl_ring_piece *p,
                     int from_last, int skip)
{
    for (size_t k = skip ? 1 : 0; k < p->n; k++) {
        const size_t i = from_last ? p->n - 1 - k : k;
        rx[len] = p->x[i];
        ry[len] = p->y[i];
        len++;
    }
    return len;
}

int fl_ring_assemble(const fl_ring_piece *piece, size_t n_pieces,
                     double max_length, fl_ring_fn fn, void *ctx)
{
    if (n_pieces < 2)
        return 1;
    piece_end *ends = malloc(2 * n_pieces * sizeof *ends);
    double *len = malloc(n_pieces * sizeof *len);
    size_t most = 0;
    for (size_t i = 0; i < n_pieces; i++)
        most = piece[i].n > most ? piece[i].n : most;
    double *rx = malloc(3 * most * sizeof *rx), *ry = malloc(3 * most * sizeof *ry);
    if (!ends || !len || !rx || !ry) {
        free(ends);
        free(len);
        free(rx);
        free(ry);
        return 0;
    }
    for (size_t i = 0; i < n_pieces; i++) {
        const fl_ring_piece *p = &piece[i];
        ends[2 * i] = (piece_end){p->x[0], p->y[0], i, 0};
        ends[2 * i + 1] = (piece_end){p->x[p->n - 1], p->y[p->n - 1], i, 1};
        len[i] = piece_length(p);
    }
    const size_t n_ends = 2 * n_pieces;
    qsort(ends, n_ends, sizeof *ends, by_point);
    for (size_t a = 0; a < n_pieces; a++) {
        const fl_ring_piece *pa = &piece[a];
        if (len[a] > max_length)
            continue;
        const double sx = pa->x[0], sy = pa->y[0];
        size_t b0, b1;
        ends_at(ends, n_ends, pa->x[pa->n - 1], pa->y[pa->n - 1], &b0, &b1);
        for (size_t eb = b0; eb < b1; eb++) {
            const size_t b = ends[eb].piece;
            if (b <= a || len[a] + len[b] > max_length)
                continue; /* each ring once, from its lowest piece */
            const fl_ring_piece *pb = &piece[b];
            const int b_rev = ends[eb].last; /* entered at its last vertex */
            const double ox = b_rev ? pb->x[0] : pb->x[pb->n - 1];
            const double oy = b_rev ? pb->y[0] : pb->y[pb->n - 1];
            if (ox == sx && oy == sy) {
                size_t n = append(rx, ry, 0, pa, 0, 0);
                n = append(rx, ry, n, pb, b_rev, 1);
                const size_t ids[2] = {a, b};
                fn(ctx, rx, ry, n, ids, 2);
                continue;
            }
            size_t c0, c1;
            ends_at(ends, n_ends, ox, oy, &c0, &c1);
            for (size_t ec = c0; ec < c1; ec++) {
                const size_t c = ends[ec].piece;
                if (c <= a || c == b || len[a] + len[b] + len[c] > max_length)
                    continue;
                const fl_ring_piece *pc = &piece[c];
                const int c_rev = ends[ec].last;
                const double qx = c_rev ? pc->x[0] : pc->x[pc->n - 1];
                const double qy = c_rev ? pc->y[0] : pc->y[pc->n - 1];
                if (qx != sx || qy != sy)
                    continue; /* not closed */
                size_t n = append(rx, ry, 0, pa, 0, 0);
                n = append(rx, ry, n, pb, b_rev, 1);
                n = append(rx, ry, n, pc, c_rev, 1);
                const size_t ids[3] = {a, b, c};
                fn(ctx, rx, ry, n, ids, 3);
            }
        }
    }
    free(ends);
    free(len);
    free(rx);
    free(ry);
    return 1;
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
        perimeter > FL_RING_MAX_TURN * w_new)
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
