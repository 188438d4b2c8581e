/*
 * test_flow_correct.c: the corridor's correction (src/flow_correct.c).
 * On a route whose concave corners make the route's map end the old
 * symbol's edge short of the new width, the correction pushes that edge
 * out to w1, moves no point of the route, and turns over no cell of the
 * quality report's fine grid that the route's map alone leaves in place.
 * The same map without the correction (its pushes taken away) is the
 * reference.
 */
#include "fl_test.h"

#include "fl_flow.h"
#include "fl_internal.h"
/* after fl_internal.h: its helper looks into the model */
#include "fl_helsinki_b_piece.h"

#include <math.h>
#include <stdlib.h>

/* The route: the Helsinki piece (fl_helsinki_b_piece.h). */
#define route_x helsinki_b_x
#define route_y helsinki_b_y
#define N_ROUTE HELSINKI_B_N
#define W0 4.0  /* half widths */
#define W1 20.0
#define MAX_EDGE 20000

static double distance_to(const double *x, const double *y, size_t n, double px, double py)
{
    double best = INFINITY;
    for (size_t i = 0; i + 1 < n; i++) {
        const double dx = x[i + 1] - x[i], dy = y[i + 1] - y[i];
        double t = ((px - x[i]) * dx + (py - y[i]) * dy) / (dx * dx + dy * dy);
        t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
        best = fmin(best, hypot(px - x[i] - t * dx, py - y[i] - t * dy));
    }
    return best;
}

/* The distance from (px, py) to the route as the route's map keeps it. */
static double distance_to_moved(const fl_flow *f, double px, double py)
{
    double best = INFINITY;
    for (size_t i = 0; i < f->n_moved; i++) {
        double t;
        best = fmin(best, sqrt(fl_focus_nearest2(&f->moved[i], px, py, &t)));
    }
    return best;
}

/* The points of the old symbol's edge (1.01 w0 from the route, every
 * 0.5 m along both sides of each segment, those nearer another segment
 * left out) after the whole map: their distances from the route into d;
 * their number. */
static size_t edge_after(const fl_flow *f, double *d)
{
    size_t n = 0;
    for (size_t i = 0; i + 1 < N_ROUTE; i++) {
        const double dx = route_x[i + 1] - route_x[i], dy = route_y[i + 1] - route_y[i];
        const double len = hypot(dx, dy), nx = -dy / len, ny = dx / len;
        for (double s = 0.0; s <= len; s += 0.5)
            for (int side = -1; side <= 1; side += 2) {
                double px = route_x[i] + s * dx / len + side * 1.01 * W0 * nx;
                double py = route_y[i] + s * dy / len + side * 1.01 * W0 * ny;
                if (distance_to(route_x, route_y, N_ROUTE, px, py) < 1.01 * W0 - 1e-9)
                    continue;
                fl_flow_warp_point(f, &px, &py);
                assert_true(n < MAX_EDGE);
                d[n++] = distance_to_moved(f, px, py);
            }
    }
    return n;
}

/* The cells of the report's fine grid (every w0/4 from the frame's
 * corner) within 2 w1 of the route whose warped triangles turn over,
 * counted into *folds, and whether each one does (into turned, cell by
 * cell). */
static void fine_folds(const fl_flow *f, unsigned char *turned, size_t *folds)
{
    const double step = 0.25 * W0, x0 = -1000.0, y0 = -1000.0;
    const long i0 = (long)floor((-140.0 - x0) / step), i1 = (long)ceil((110.0 - x0) / step);
    const long j0 = (long)floor((-210.0 - y0) / step), j1 = (long)ceil((180.0 - y0) / step);
    const long nx = i1 - i0;
    *folds = 0;
    double *lo = malloc(2 * (size_t)(nx + 1) * sizeof *lo);
    double *up = malloc(2 * (size_t)(nx + 1) * sizeof *up);
    assert_non_null(lo);
    assert_non_null(up);
    for (long j = j0; j <= j1; j++) {
        for (long i = i0; i <= i1; i++) {
            double *p = &up[2 * (i - i0)];
            p[0] = x0 + step * (double)i;
            p[1] = y0 + step * (double)j;
            fl_flow_warp_point(f, &p[0], &p[1]);
        }
        if (j > j0)
            for (long i = i0; i < i1; i++) {
                const double *a = &lo[2 * (i - i0)], *b = a + 2, *c = &up[2 * (i - i0)], *d = c + 2;
                const double o1 = (b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]);
                const double o2 = (d[0] - a[0]) * (c[1] - a[1]) - (d[1] - a[1]) * (c[0] - a[0]);
                const int t = !(o1 > 0.0 && o2 > 0.0);
                turned[(size_t)(j - 1 - j0) * (size_t)nx + (size_t)(i - i0)] = (unsigned char)t;
                *folds += (size_t)t;
            }
        double *s = lo;
        lo = up;
        up = s;
    }
    free(lo);
    free(up);
}

static void test_the_edge_is_pushed_out_to_the_new_width(void **state)
{
    (void)state;
    fl_model *m = prepared_route_model(route_x, route_y, N_ROUTE);
    fl_flow *f = m->flow;
    assert_non_null(f);
    assert_non_null(f->push);

    static double with[MAX_EDGE], without[MAX_EDGE];
    const size_t n = edge_after(f, with);
    double vx[N_ROUTE], vy[N_ROUTE];
    for (size_t i = 0; i < N_ROUTE; i++) {
        vx[i] = route_x[i];
        vy[i] = route_y[i];
        fl_flow_warp_point(f, &vx[i], &vy[i]);
    }
    const size_t cells = (size_t)(ceil((110.0 + 1000.0) / 1.0) - floor((-140.0 + 1000.0) / 1.0)) *
                         (size_t)(ceil((180.0 + 1000.0) / 1.0) - floor((-210.0 + 1000.0) / 1.0));
    unsigned char *turned_with = calloc(cells, 1), *turned_without = calloc(cells, 1);
    assert_non_null(turned_with);
    assert_non_null(turned_without);
    size_t folds_with, folds_without;
    fine_folds(f, turned_with, &folds_with);

    fl_flow_push_free(f); /* the same map without the correction */
    assert_int_equal(edge_after(f, without), n);
    fine_folds(f, turned_without, &folds_without);

    /* the route's map alone ends the edge up to 3 m short of w1 in many
     * places (at its concave corners, where the repair smooths); the
     * correction takes some of them out to w1, ends none of them nearer
     * the route, and brings no other point of the edge inside w1 */
    size_t near_misses = 0, cleared = 0;
    for (size_t k = 0; k < n; k++) {
        if (without[k] < W1 && without[k] > W1 - 3.0) {
            near_misses++;
            cleared += with[k] >= W1;
            assert_true(with[k] >= without[k] - 1e-9);
        }
        if (without[k] >= W1)
            assert_true(with[k] >= W1);
    }
    /* 106 and 23 of them (the rest lie where the fold guard takes the push
     * away, or where the lines' bending or the room caps it) */
    assert_true(near_misses >= 100);
    assert_true(cleared >= 20);
    /* no cell turned over that the route's map alone leaves in place */
    for (size_t k = 0; k < cells; k++)
        assert_true(!turned_with[k] || turned_without[k]);
    assert_true(folds_with <= folds_without);
    /* the route stays where the route's map puts it, to the bit */
    for (size_t i = 0; i < N_ROUTE; i++) {
        double x = route_x[i], y = route_y[i];
        fl_flow_warp_point(f, &x, &y);
        assert_true(x == vx[i] && y == vy[i]);
    }
    free(turned_with);
    free(turned_without);
    fl_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_edge_is_pushed_out_to_the_new_width),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
