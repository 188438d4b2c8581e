/*
 * test_flow_legs.c: the ridges between close legs of the route
 * (src/flow_legs.c), which the flow model moves the legs apart from: where
 * they run, and the gap each piece carries.
 */
#include "fl_test.h"

#include "fl_flow.h"

#include <math.h>
#include <stdlib.h>

/* W0 8, W1 40: half-widths 4 and 20. */
#define HALF_OLD 4.0
#define HALF_NEW 20.0

/* The route's segments along the polyline x, y of n vertices. */
static fl_focus *polyline(const double *x, const double *y, size_t n)
{
    fl_focus *r = calloc(n - 1, sizeof *r);
    assert_non_null(r);
    for (size_t i = 0; i + 1 < n; i++) {
        r[i].kind = FL_FOCUS_ROUTE;
        fl_focus_set_ends(&r[i], x[i], y[i], x[i + 1], y[i + 1]);
        r[i].w0 = HALF_OLD;
        r[i].w1 = HALF_NEW;
    }
    return r;
}

/* The ridges of the route along x, y (n vertices), but for legs along
 * the rings; the caller frees them. */
static fl_focus *ridges_beside(const double *x, const double *y, size_t n,
                               const fl_ring *rings, size_t n_rings, size_t *n_out)
{
    fl_focus *route = polyline(x, y, n);
    fl_focus *ridges = NULL;
    fl_error err;
    assert_int_equal(fl_flow_leg_foci(route, n - 1, HALF_OLD, HALF_NEW, rings, n_rings,
                                      &ridges, n_out, &err),
                     FL_OK);
    free(route);
    return ridges;
}

static fl_focus *ridges_of(const double *x, const double *y, size_t n, size_t *n_out)
{
    return ridges_beside(x, y, n, NULL, 0, n_out);
}

static void ridge_box(const fl_focus *g, size_t n, double *xmin, double *xmax,
                      double *ymin, double *ymax)
{
    *xmin = *ymin = INFINITY;
    *xmax = *ymax = -INFINITY;
    for (size_t k = 0; k < n; k++) {
        *xmin = fmin(*xmin, fmin(g[k].ax, g[k].bx));
        *xmax = fmax(*xmax, fmax(g[k].ax, g[k].bx));
        *ymin = fmin(*ymin, fmin(g[k].ay, g[k].by));
        *ymax = fmax(*ymax, fmax(g[k].ay, g[k].by));
    }
}

/* A U-turn whose second leg ends at x = 100 beside the first, which goes
 * on to x = 0: the first leg's samples beyond x = 100 have the second
 * leg's end within 2 w1, but nothing lies between the two there. The
 * ridge runs midway (y = 7.5) and stops where the second leg ends (the
 * samples are 5 m apart); paired with that end, as before, it ran on to
 * x = 81.4, the midpoint of (62.8, 0) and (100, 15), 40 m apart. */
static void test_a_ridge_ends_where_the_other_leg_ends(void **state)
{
    (void)state;
    const double x[4] = {0.0, 400.0, 400.0, 100.0}, y[4] = {0.0, 0.0, 15.0, 15.0};
    size_t n = 0;
    fl_focus *ridges = ridges_of(x, y, 4, &n);
    assert_int_equal(n, 1);
    double xmin, xmax, ymin, ymax;
    ridge_box(ridges, n, &xmin, &xmax, &ymin, &ymax);
    assert_true(xmin >= 97.5 && xmin <= 105.0);
    assert_true(xmax > 390.0 && xmax < 400.0);
    FL_ASSERT_NEAR(ymin, 7.5, 1e-9);
    FL_ASSERT_NEAR(ymax, 7.5, 1e-9);
    FL_ASSERT_NEAR(2.0 * ridges[0].w0, 15.0, 1e-9); /* the gap */
    FL_ASSERT_NEAR(ridges[0].w1, 1.8 * HALF_NEW, 1e-12);
    free(ridges);
}

/* Two U-turns of one route, 15 m and 30 m wide, 1000 m apart: two runs,
 * each ridge carrying its own gap (the legs' flow moves each by its own,
 * tests/test_flow.c). */
static void test_each_ridge_carries_its_own_gap(void **state)
{
    (void)state;
    const double x[8] = {0.0, 400.0, 400.0, 0.0, 0.0, 400.0, 400.0, 0.0};
    const double y[8] = {15.0, 15.0, 0.0, 0.0, -1000.0, -1000.0, -1030.0, -1030.0};
    size_t n = 0;
    fl_focus *ridges = ridges_of(x, y, 8, &n);
    assert_int_equal(n, 2);
    for (size_t k = 0; k < n; k++) {
        const int upper = ridges[k].ay > -500.0;
        FL_ASSERT_NEAR(ridges[k].ay, upper ? 7.5 : -1015.0, 1e-9);
        FL_ASSERT_NEAR(ridges[k].by, upper ? 7.5 : -1015.0, 1e-9);
        FL_ASSERT_NEAR(2.0 * ridges[k].w0, upper ? 15.0 : 30.0, 1e-9);
    }
    free(ridges);
}

/* A route along half of a roundabout's outer path (radius 33 m), across
 * its road and back along the inner path (19 m), as a walk round
 * Gärtnerplatz in Munich does: the two arcs, 14 m apart, pair as close
 * legs, unless the route runs along rings that stay round (either of
 * them is enough: the partner on a ring pairs with nothing either); a
 * ring elsewhere changes nothing. */
static void test_legs_along_a_roundabout_stay(void **state)
{
    (void)state;
    enum { ARC = 16, N = 2 * (ARC + 1) };
    double x[N], y[N];
    for (int k = 0; k <= ARC; k++) {
        const double a = 3.14159265358979323846 * k / ARC;
        x[k] = 33.0 * cos(a);
        y[k] = 33.0 * sin(a);
        x[N - 1 - k] = 19.0 * cos(a);
        y[N - 1 - k] = 19.0 * sin(a);
    }
    const double c = cos(3.14159265358979323846 / (2.0 * ARC));
    const fl_ring rings[3] = {{0.0, 0.0, 33.0 * c, 33.0}, {0.0, 0.0, 19.0 * c, 19.0},
                              {500.0, 0.0, 33.0 * c, 33.0}};
    size_t n = 0;
    fl_focus *ridges = ridges_of(x, y, N, &n);
    assert_true(n >= 1);
    free(ridges);
    ridges = ridges_beside(x, y, N, rings, 2, &n);
    assert_int_equal(n, 0);
    assert_null(ridges);
    ridges = ridges_beside(x, y, N, rings + 1, 1, &n);
    assert_int_equal(n, 0);
    ridges = ridges_beside(x, y, N, rings + 2, 1, &n);
    assert_true(n >= 1);
    free(ridges);
}

static void test_wide_pairs_make_runs_of_their_own(void **state)
{
    (void)state;
    /* a V whose legs are 30 m apart at its connecting leg and 54 m at its
     * open end: they pass W1 = 40 m 167 m from the open end */
    const double x[4] = {0.0, 400.0, 400.0, 0.0}, y[4] = {0.0, 0.0, 30.0, 54.0};
    size_t n = 0;
    fl_focus *ridges = ridges_of(x, y, 4, &n);
    assert_true(n >= 2);
    int wide = 0, narrow = 0;
    for (size_t k = 0; k < n; k++) {
        const int w = fl_flow_ridge_wide(&ridges[k]);
        wide += w;
        narrow += !w;
        /* wide: the narrowest gap along the piece at least W1 */
        assert_int_equal(w, 2.0 * ridges[k].w0 >= 2.0 * HALF_NEW);
        assert_true(2.0 * ridges[k].w0 < 3.0 * HALF_NEW);
        /* a run (segments that share their ends) is all wide or all not */
        if (k > 0 && ridges[k - 1].bx == ridges[k].ax && ridges[k - 1].by == ridges[k].ay)
            assert_int_equal(fl_flow_ridge_wide(&ridges[k - 1]), w);
    }
    assert_true(wide >= 1 && narrow >= 1);
    free(ridges);
    /* legs 45 and 58 m apart: one wide pair; 62 m apart: none (beyond
     * 3 w1 = 60 m) */
    const double gaps[2] = {45.0, 58.0};
    for (int k = 0; k < 2; k++) {
        const double yk[4] = {0.0, 0.0, gaps[k], gaps[k]};
        ridges = ridges_of(x, yk, 4, &n);
        assert_int_equal(n, 1);
        assert_true(fl_flow_ridge_wide(&ridges[0]));
        FL_ASSERT_NEAR(2.0 * ridges[0].w0, gaps[k], 1e-9);
        free(ridges);
    }
    const double y62[4] = {0.0, 0.0, 62.0, 62.0};
    ridges = ridges_of(x, y62, 4, &n);
    assert_int_equal(n, 0);
    free(ridges);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_ridge_ends_where_the_other_leg_ends),
        cmocka_unit_test(test_each_ridge_carries_its_own_gap),
        cmocka_unit_test(test_legs_along_a_roundabout_stay),
        cmocka_unit_test(test_wide_pairs_make_runs_of_their_own),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
