/*
 * test_blend.c: free focus lines and the polyfocal blend of eqs. (7)-(8),
 * with weights computed by hand here; tests/reference/model_reference.py
 * checks many foci (test_reference_cases.c).
 */
#include "fl_test.h"

static fl_model *frame_64(void)
{
    fl_error err;
    fl_model *m = fl_model_new(0.0, 0.0, 100.0, 64.0, &err);
    assert_non_null(m);
    return m;
}

/* A free focus line is computed exactly like a route focus line. */
static void test_free_focus_line_equals_route_focus_line(void **state)
{
    (void)state;
    fl_error err;
    fl_model *route = frame_64(), *free_line = frame_64();
    const double x[2] = {20.0, 80.0}, y[2] = {32.0, 32.0};
    assert_int_equal(fl_model_add_polyline(route, FL_FOCUS_ROUTE, x, sizeof x[0], y,
                                           sizeof y[0], 2, 32.0, 48.0, 16.0, NULL, &err),
                     FL_OK);
    assert_int_equal(fl_model_add_focus_line(free_line, 20.0, 32.0, 80.0, 32.0, 32.0,
                                             48.0, 16.0, &err),
                     FL_OK);
    fl_focus_info info;
    assert_int_equal(fl_model_focus(free_line, 0, &info, &err), FL_OK);
    assert_int_equal(info.kind, FL_FOCUS_LINE);
    FL_ASSERT_NEAR(info.w_old, 32.0, 0.0);
    FL_ASSERT_NEAR(info.w_new, 48.0, 0.0);
    FL_ASSERT_NEAR(info.damping, 16.0, 0.0);
    for (int j = 1; j < 64; j += 3)
        for (int i = 1; i < 100; i += 3) {
            double ax = i, ay = j, bx = i, by = j;
            fl_warp_xy(route, &ax, sizeof ax, &ay, sizeof ay, 1, NULL, NULL);
            fl_warp_xy(free_line, &bx, sizeof bx, &by, sizeof by, 1, NULL, NULL);
            FL_ASSERT_NEAR(bx, ax, 0.0);
            FL_ASSERT_NEAR(by, ay, 0.0);
        }
    FL_ASSERT_WARP(free_line, 50.0, 40.0, 50.0, 46.0, 1e-12);
    fl_model_free(route);
    fl_model_free(free_line);
}

/* Two collinear route segments meeting at (50, 32): P = (35, 40) is in the
 * core of the first (r1 = 8, shift 6) and in the damping section of the
 * second (t = 15 of a = 16, |P - A2| = 17, r2 = 17). */
static void test_blend_of_two_route_segments(void **state)
{
    (void)state;
    fl_error err;
    fl_model *m = frame_64();
    const double x[3] = {20.0, 50.0, 80.0}, y[3] = {32.0, 32.0, 32.0};
    size_t added = 0;
    assert_int_equal(fl_model_add_polyline(m, FL_FOCUS_ROUTE, x, sizeof x[0], y,
                                           sizeof y[0], 3, 32.0, 48.0, 16.0, &added,
                                           &err),
                     FL_OK);
    assert_int_equal(added, 2);
    const double u = 15.0 / 16.0;
    const double delta1 = 6.0;
    const double delta2 = (2.0 * u * u * u - 3.0 * u * u + 1.0) * (8.0 / 17.0) * 6.0;
    const double w1 = 1.0 / 64.0, w2 = 1.0 / 289.0;
    FL_ASSERT_WARP(m, 35.0, 40.0, 35.0, 40.0 + (w1 * delta1 + w2 * delta2) / (w1 + w2),
                   1e-12);
    /* symmetric point on the other segment */
    FL_ASSERT_WARP(m, 65.0, 40.0, 65.0, 40.0 + (w1 * delta1 + w2 * delta2) / (w1 + w2),
                   1e-12);
    fl_model_free(m);
}

/* A focus whose area of influence misses P still adds its weight. */
static void test_blend_counts_the_weight_of_foci_that_do_not_reach(void **state)
{
    (void)state;
    fl_error err;
    fl_model *m = frame_64();
    assert_int_equal(fl_model_add_focus_line(m, 20.0, 32.0, 40.0, 32.0, 32.0, 48.0,
                                             0.0, &err),
                     FL_OK);
    /* a vertical line at x = 90 from y = 50 to 60: P = (30, 40) is far
     * outside its area of influence (lambda < 0), at distance
     * |(30, 40) - (90, 50)| */
    assert_int_equal(fl_model_add_focus_line(m, 90.0, 50.0, 90.0, 60.0, 2.0, 4.0, 0.0,
                                             &err),
                     FL_OK);
    const double w1 = 1.0 / 64.0, w2 = 1.0 / (60.0 * 60.0 + 10.0 * 10.0);
    FL_ASSERT_WARP(m, 30.0, 40.0, 30.0, 40.0 + w1 * 6.0 / (w1 + w2), 1e-12);
    fl_model_free(m);
}

/* r_i = 0: a point on any focus stays where it is. */
static void test_blend_leaves_points_on_a_focus(void **state)
{
    (void)state;
    fl_error err;
    fl_model *m = frame_64();
    assert_int_equal(fl_model_add_focus_line(m, 20.0, 32.0, 80.0, 32.0, 32.0, 48.0,
                                             16.0, &err),
                     FL_OK);
    assert_int_equal(fl_model_add_focus_point(m, 50.0, 50.0, 4.0, 8.0, &err), FL_OK);
    FL_ASSERT_WARP(m, 50.0, 50.0, 50.0, 50.0, 0.0); /* the focus point's centre */
    FL_ASSERT_WARP(m, 30.0, 32.0, 30.0, 32.0, 0.0); /* on the line */
    fl_model_free(m);

    /* very close to a focus: r^-2 overflows a double, the blend must not.
     * At r = 1e-160 from the centre of a point with R1 = 2 R0 the
     * magnification is D'(0) = f = 3. */
    m = fl_model_new(-10.0, -10.0, 10.0, 10.0, &err);
    assert_int_equal(fl_model_add_focus_point(m, 0.0, 0.0, 1.0, 2.0, &err), FL_OK);
    assert_int_equal(fl_model_add_focus_point(m, 5.0, 5.0, 1.0, 2.0, &err), FL_OK);
    FL_ASSERT_WARP(m, 1e-160, 0.0, 3e-160, 0.0, 1e-174);
    fl_model_free(m);
}

/* A model with no foci moves nothing. */
static void test_blend_of_no_foci_is_the_identity(void **state)
{
    (void)state;
    fl_model *m = frame_64();
    FL_ASSERT_WARP(m, 12.5, 33.25, 12.5, 33.25, 0.0);
    fl_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_free_focus_line_equals_route_focus_line),
        cmocka_unit_test(test_blend_of_two_route_segments),
        cmocka_unit_test(test_blend_counts_the_weight_of_foci_that_do_not_reach),
        cmocka_unit_test(test_blend_leaves_points_on_a_focus),
        cmocka_unit_test(test_blend_of_no_foci_is_the_identity),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
