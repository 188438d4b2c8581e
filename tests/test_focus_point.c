/*
 * test_focus_point.c: a focus point (eq. 1, section 5) against
 * hand-computed values. Centre (50, 50) in the frame 0..100 x 0..100,
 * R0 = 25, R1 = 37.5: along the axes r_max = 50, s0 = 1/2, s1 = 3/4.
 */
#include "fl_test.h"

static fl_model *one_point(double r_old, double r_new)
{
    fl_error err;
    fl_model *m = fl_model_new(0.0, 0.0, 100.0, 100.0, &err);
    assert_non_null(m);
    assert_int_equal(fl_model_add_focus_point(m, 50.0, 50.0, r_old, r_new, &err), FL_OK);
    return m;
}

static void test_focus_point_moves_points_radially(void **state)
{
    (void)state;
    fl_model *m = one_point(25.0, 37.5);
    /* r = 12.5: s = 1/4, D = 7/16, 21.875 from the centre */
    FL_ASSERT_WARP(m, 62.5, 50.0, 71.875, 50.0, 1e-12);
    FL_ASSERT_WARP(m, 50.0, 37.5, 50.0, 28.125, 1e-12);
    /* r = 34.375: s = 11/16, D = 7/8, 43.75 from the centre */
    FL_ASSERT_WARP(m, 84.375, 50.0, 93.75, 50.0, 1e-12);
    FL_ASSERT_WARP(m, 15.625, 50.0, 6.25, 50.0, 1e-12);
    fl_model_free(m);
}

static void test_focus_point_inner_circle_becomes_outer_circle(void **state)
{
    (void)state;
    fl_model *m = one_point(25.0, 37.5);
    FL_ASSERT_WARP(m, 75.0, 50.0, 87.5, 50.0, 1e-12);
    FL_ASSERT_WARP(m, 50.0, 25.0, 50.0, 12.5, 1e-12);
    /* on the diagonal r_max = 50 sqrt 2; at r = R0 the point still goes
     * to R1, whatever r_max is (D(s0) = s1) */
    const double k = 25.0 / sqrt(2.0), k1 = 37.5 / sqrt(2.0);
    FL_ASSERT_WARP(m, 50.0 + k, 50.0 + k, 50.0 + k1, 50.0 + k1, 1e-12);
    fl_model_free(m);
}

static void test_focus_point_leaves_centre_border_and_outside(void **state)
{
    (void)state;
    fl_model *m = one_point(25.0, 37.5);
    FL_ASSERT_WARP(m, 50.0, 50.0, 50.0, 50.0, 0.0);
    FL_ASSERT_WARP(m, 100.0, 50.0, 100.0, 50.0, 0.0);
    FL_ASSERT_WARP(m, 100.0, 100.0, 100.0, 100.0, 0.0);
    FL_ASSERT_WARP(m, 120.0, 50.0, 120.0, 50.0, 0.0);
    fl_model_free(m);
}

static void test_focus_point_does_nothing_where_s1_reaches_1(void **state)
{
    (void)state;
    /* R1 = 50 = r_max along the axes, but not along the diagonal */
    fl_model *m = one_point(25.0, 50.0);
    FL_ASSERT_WARP(m, 60.0, 50.0, 60.0, 50.0, 0.0);
    FL_ASSERT_WARP(m, 50.0, 40.0, 50.0, 40.0, 0.0);
    double x = 60.0, y = 60.0;
    assert_int_equal(fl_warp_xy(m, &x, sizeof x, &y, sizeof y, 1, NULL, NULL), FL_OK);
    assert_true(x > 60.0 && y > 60.0);
    FL_ASSERT_NEAR(x, y, 1e-12);
    fl_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_focus_point_moves_points_radially),
        cmocka_unit_test(test_focus_point_inner_circle_becomes_outer_circle),
        cmocka_unit_test(test_focus_point_leaves_centre_border_and_outside),
        cmocka_unit_test(test_focus_point_does_nothing_where_s1_reaches_1),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
