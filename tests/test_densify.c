/*
 * test_densify.c: adaptive densification of warped vertex sequences.
 *
 * The set-up: frame 0..1000 x 0..1000, a route focus line (200, 500)-
 * (800, 500), W0 = 8, W1 = 40, damping 40.
 */
#include "fl_test.h"

#include <stdlib.h>

static fl_model *route_model(void)
{
    fl_error err;
    fl_model *m = fl_model_new(0.0, 0.0, 1000.0, 1000.0, &err);
    assert_non_null(m);
    assert_int_equal(fl_model_add_focus_line(m, 200.0, 500.0, 800.0, 500.0, 8.0, 40.0,
                                             40.0, &err),
                     FL_OK);
    return m;
}

static void warp1(const fl_model *m, double *x, double *y)
{
    assert_int_equal(fl_warp_xy(m, x, sizeof *x, y, sizeof *y, 1, NULL, NULL), FL_OK);
}

/* The largest distance between the true warped curve of the input (sampled
 * finely along each piece) and the output polyline piece it belongs to. */
static double max_deviation(const fl_model *m, const double *x, const double *y,
                            const fl_path *p)
{
    double worst = 0.0;
    for (size_t k = 0; k + 1 < p->n; k++) {
        const double s0 = p->source[k], s1 = p->source[k + 1];
        const size_t i = (size_t)floor(s0);
        for (int j = 1; j < 64; j++) {
            const double s = s0 + (s1 - s0) * j / 64.0, t = s - (double)i;
            double qx = x[i] + t * (x[i + 1] - x[i]), qy = y[i] + t * (y[i + 1] - y[i]);
            warp1(m, &qx, &qy);
            const double vx = p->x[k + 1] - p->x[k], vy = p->y[k + 1] - p->y[k];
            double u = ((qx - p->x[k]) * vx + (qy - p->y[k]) * vy) / (vx * vx + vy * vy);
            u = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
            const double d = hypot(qx - (p->x[k] + u * vx), qy - (p->y[k] + u * vy));
            worst = d > worst ? d : worst;
        }
    }
    return worst;
}

static void assert_input_vertices_kept(const fl_model *m, const double *x, const double *y,
                                       size_t n, const fl_path *p)
{
    size_t seen = 0;
    for (size_t k = 0; k < p->n; k++) {
        if (k > 0)
            assert_true(p->source[k] > p->source[k - 1]);
        if (p->source[k] != floor(p->source[k]))
            continue;
        const size_t i = (size_t)p->source[k];
        assert_int_equal(i, seen);
        double wx = x[i], wy = y[i];
        warp1(m, &wx, &wy);
        FL_ASSERT_NEAR(p->x[k], wx, 0.0);
        FL_ASSERT_NEAR(p->y[k], wy, 0.0);
        seen++;
    }
    assert_int_equal(seen, n);
}

static void test_densified_street_meets_the_tolerance(void **state)
{
    (void)state;
    fl_model *m = route_model();
    /* a street parallel to the route, 10 m off, and one crossing it */
    const double x[] = {100.0, 900.0, 900.0, 300.0};
    const double y[] = {510.0, 510.0, 560.0, 420.0};
    fl_path p;
    fl_path_init(&p);
    const double tolerances[] = {1.0, 0.1, 0.01};
    size_t previous = 0;
    for (size_t t = 0; t < 3; t++) {
        fl_error err;
        assert_int_equal(fl_warp_densify(m, x, sizeof x[0], y, sizeof y[0], 4,
                                         tolerances[t], 0, &p, NULL, &err),
                         FL_OK);
        assert_true(p.n > previous); /* finer tolerance, more vertices */
        previous = p.n;
        assert_input_vertices_kept(m, x, y, 4, &p);
        const double dev = max_deviation(m, x, y, &p);
        if (!(dev <= tolerances[t])) {
            print_error("tolerance %g: the warped curve is %g away from the "
                        "densified line of %zu vertices\n",
                        tolerances[t], dev, p.n);
            fail();
        }
    }
    fl_path_free(&p);
    fl_model_free(m);
}

/* A fan of streets at every angle through the route's end and core. */
static void test_fan_of_streets_meets_the_tolerance(void **state)
{
    (void)state;
    fl_model *m = route_model();
    fl_path p;
    fl_path_init(&p);
    for (int k = 0; k < 36; k++) {
        const double a = k * 5.0 * 3.14159265358979 / 180.0;
        for (int c = 0; c < 3; c++) {
            const double cx = 600.0 + 110.0 * c, cy = 505.0;
            const double x[] = {cx - 300.0 * cos(a), cx + 300.0 * cos(a)};
            const double y[] = {cy - 300.0 * sin(a), cy + 300.0 * sin(a)};
            const double tolerances[] = {0.5, 0.05};
            for (int t = 0; t < 2; t++) {
                assert_int_equal(fl_warp_densify(m, x, sizeof x[0], y, sizeof y[0], 2,
                                                 tolerances[t], 0, &p, NULL, NULL),
                                 FL_OK);
                const double dev = max_deviation(m, x, y, &p);
                if (!(dev <= tolerances[t])) {
                    print_error("street at %d degrees through (%g %g), tolerance %g: "
                                "%g off with %zu vertices\n",
                                k * 5, cx, cy, tolerances[t], dev, p.n);
                    fail();
                }
            }
        }
    }
    fl_path_free(&p);
    fl_model_free(m);
}

/* An edge crossing the focus line obliquely through its middle becomes an S
 * whose midpoint lies on the chord: it must still be densified. */
static void test_oblique_crossing_is_densified(void **state)
{
    (void)state;
    fl_model *m = route_model();
    const double x[] = {450.0, 550.0}, y[] = {450.0, 550.0};
    double mx = 500.0, my = 500.0;
    warp1(m, &mx, &my);
    FL_ASSERT_NEAR(mx, 500.0, 0.0); /* the midpoint does not move */
    FL_ASSERT_NEAR(my, 500.0, 0.0);
    fl_path p;
    fl_path_init(&p);
    assert_int_equal(fl_warp_densify(m, x, sizeof x[0], y, sizeof y[0], 2, 0.05, 0,
                                     &p, NULL, NULL),
                     FL_OK);
    assert_true(p.n > 8);
    assert_true(max_deviation(m, x, y, &p) <= 0.05);
    fl_path_free(&p);
    fl_model_free(m);
}

static void test_rings_stay_closed(void **state)
{
    (void)state;
    fl_model *m = route_model();
    /* a block reaching past the route's end: its long sides bend in the
     * damping section */
    const double x[] = {300.0, 900.0, 900.0, 300.0, 300.0};
    const double y[] = {480.0, 480.0, 540.0, 540.0, 480.0};
    fl_path p;
    fl_path_init(&p);
    assert_int_equal(fl_warp_densify(m, x, sizeof x[0], y, sizeof y[0], 5, 0.1, 0, &p,
                                     NULL, NULL),
                     FL_OK);
    assert_true(p.n > 5);
    FL_ASSERT_NEAR(p.x[p.n - 1], p.x[0], 0.0);
    FL_ASSERT_NEAR(p.y[p.n - 1], p.y[0], 0.0);
    FL_ASSERT_NEAR(p.source[p.n - 1], 4.0, 0.0);
    assert_input_vertices_kept(m, x, y, 5, &p);
    fl_path_free(&p);
    fl_model_free(m);
}

static void test_identity_regions_are_not_densified(void **state)
{
    (void)state;
    fl_model *m = route_model();
    /* beyond the damping section (x > 840), outside the frame, and across
     * the frame border: the map does not move there */
    const double x[] = {850.0, 990.0, 990.0, 1200.0, 1200.0, 850.0};
    const double y[] = {100.0, 100.0, 900.0, 900.0, -50.0, -50.0};
    fl_path p;
    fl_path_init(&p);
    assert_int_equal(fl_warp_densify(m, x, sizeof x[0], y, sizeof y[0], 6, 1e-6, 0, &p,
                                     NULL, NULL),
                     FL_OK);
    assert_int_equal(p.n, 6);
    for (size_t k = 0; k < 6; k++) {
        FL_ASSERT_NEAR(p.x[k], x[k], 0.0);
        FL_ASSERT_NEAR(p.y[k], y[k], 0.0);
        FL_ASSERT_NEAR(p.source[k], (double)k, 0.0);
    }
    fl_path_free(&p);
    fl_model_free(m);
}

static void test_no_tolerance_means_one_vertex_per_input_vertex(void **state)
{
    (void)state;
    fl_model *m = route_model();
    const double x[] = {100.0, 900.0, 500.0}, y[] = {510.0, 510.0, 300.0};
    fl_path p;
    fl_path_init(&p);
    const double none[] = {0.0, -1.0, INFINITY};
    for (size_t t = 0; t < 3; t++) {
        assert_int_equal(fl_warp_densify(m, x, sizeof x[0], y, sizeof y[0], 3, none[t],
                                         0, &p, NULL, NULL),
                         FL_OK);
        assert_int_equal(p.n, 3);
        assert_input_vertices_kept(m, x, y, 3, &p);
    }
    fl_error err;
    FL_ASSERT_ERROR(fl_warp_densify(m, x, sizeof x[0], y, sizeof y[0], 3, NAN, 0, &p,
                                    NULL, &err),
                    err, FL_ERR_INVALID_ARGUMENT, "tolerance is NaN");
    fl_path_free(&p);
    fl_model_free(m);
}

static void test_depth_bounds_the_vertices_added(void **state)
{
    (void)state;
    fl_model *m = route_model();
    const double x[] = {450.0, 550.0}, y[] = {450.0, 550.0};
    fl_path p;
    fl_path_init(&p);
    for (int depth = 1; depth <= 4; depth++) {
        assert_int_equal(fl_warp_densify(m, x, sizeof x[0], y, sizeof y[0], 2, 1e-9,
                                         depth, &p, NULL, NULL),
                         FL_OK);
        assert_int_equal(p.n, (size_t)(1 << depth) + 1);
    }
    fl_path_free(&p);
    fl_model_free(m);
}

static void test_non_finite_vertices_are_copied_and_counted(void **state)
{
    (void)state;
    fl_model *m = route_model();
    const double x[] = {300.0, NAN, 600.0, 700.0}, y[] = {480.0, 500.0, 520.0, 450.0};
    fl_path p;
    fl_path_init(&p);
    size_t bad = 0;
    assert_int_equal(fl_warp_densify(m, x, sizeof x[0], y, sizeof y[0], 4, 0.1, 0, &p,
                                     &bad, NULL),
                     FL_OK);
    assert_int_equal(bad, 1);
    /* edges 0-1 and 1-2 are copied, 2-3 is densified */
    assert_true(p.n > 4);
    FL_ASSERT_NEAR(p.source[1], 1.0, 0.0);
    assert_true(isnan(p.x[1]));
    FL_ASSERT_NEAR(p.source[2], 2.0, 0.0);
    fl_path_free(&p);
    fl_path_free(NULL);
    fl_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_densified_street_meets_the_tolerance),
        cmocka_unit_test(test_fan_of_streets_meets_the_tolerance),
        cmocka_unit_test(test_oblique_crossing_is_densified),
        cmocka_unit_test(test_rings_stay_closed),
        cmocka_unit_test(test_identity_regions_are_not_densified),
        cmocka_unit_test(test_no_tolerance_means_one_vertex_per_input_vertex),
        cmocka_unit_test(test_depth_bounds_the_vertices_added),
        cmocka_unit_test(test_non_finite_vertices_are_copied_and_counted),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
