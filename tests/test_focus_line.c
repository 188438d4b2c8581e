/*
 * test_focus_line.c: one route focus line, core and damping sections
 * (eqs. 1-4 read as in docs/model.md), against hand-computed values.
 *
 * The set-up: frame 0..100 x 0..64, route segment (20, 32)-(80, 32),
 * W0 = 32, W1 = 48, so w0 = 16, w1 = 24 and, with r_max = 32 on both sides,
 * s0 = 1/2 and s1 = 3/4: D(1/4) = 7/16 and D(11/16) = 7/8 by hand
 * (test_distortion.c). Damping length a = 16.
 */
#include "fl_test.h"

static fl_model *one_line(double damping, double w_new)
{
    fl_error err;
    fl_model *m = fl_model_new(0.0, 0.0, 100.0, 64.0, &err);
    assert_non_null(m);
    const double x[2] = {20.0, 80.0}, y[2] = {32.0, 32.0};
    size_t added = 0;
    assert_int_equal(fl_model_add_polyline(m, FL_FOCUS_ROUTE, x, sizeof x[0],
                                           y, sizeof y[0], 2, 32.0, w_new,
                                           damping, &added, &err),
                     FL_OK);
    assert_int_equal(added, 1);
    return m;
}

static void test_core_moves_points_perpendicular_to_the_line(void **state)
{
    (void)state;
    fl_model *m = one_line(16.0, 48.0);
    /* r = 8: s = 1/4, D r_max = 14, shift 6 */
    FL_ASSERT_WARP(m, 50.0, 40.0, 50.0, 46.0, 1e-12);
    FL_ASSERT_WARP(m, 50.0, 24.0, 50.0, 18.0, 1e-12);
    /* r = 22: s = 11/16, D r_max = 28, shift 6 */
    FL_ASSERT_WARP(m, 50.0, 54.0, 50.0, 60.0, 1e-12);
    FL_ASSERT_WARP(m, 30.0, 10.0, 30.0, 4.0, 1e-12);
    /* core ends: lambda = 0 and lambda = L get the full shift */
    FL_ASSERT_WARP(m, 20.0, 40.0, 20.0, 46.0, 1e-12);
    FL_ASSERT_WARP(m, 80.0, 40.0, 80.0, 46.0, 1e-12);
    fl_model_free(m);
}

static void test_corridor_w0_becomes_w1(void **state)
{
    (void)state;
    fl_model *m = one_line(16.0, 48.0);
    /* r = w0 = 16 goes to w1 = 24 on both sides */
    FL_ASSERT_WARP(m, 50.0, 48.0, 50.0, 56.0, 1e-12);
    FL_ASSERT_WARP(m, 50.0, 16.0, 50.0, 8.0, 1e-12);
    fl_model_free(m);
}

static void test_damping_scales_by_DMP_d_and_sin_tau(void **state)
{
    (void)state;
    fl_model *m = one_line(16.0, 48.0);
    /* t = 8 = a/2: DMP_d = 2/8 - 3/4 + 1 = 1/2; r = 8, |P - B| = 8 sqrt 2,
     * |sin tau| = 1/sqrt 2; core shift 6: 6 * 1/2 * 1/sqrt 2 */
    FL_ASSERT_WARP(m, 88.0, 40.0, 88.0, 40.0 + 3.0 / sqrt(2.0), 1e-12);
    FL_ASSERT_WARP(m, 12.0, 40.0, 12.0, 40.0 + 3.0 / sqrt(2.0), 1e-12);
    FL_ASSERT_WARP(m, 88.0, 24.0, 88.0, 24.0 - 3.0 / sqrt(2.0), 1e-12);
    /* t = 4: DMP_d = 2/64 - 3/16 + 1 = 27/32; |P - B| = sqrt(80) */
    FL_ASSERT_WARP(m, 84.0, 40.0, 84.0, 40.0 + 6.0 * 27.0 / 32.0 * 8.0 / sqrt(80.0), 1e-12);
    fl_model_free(m);
}

static void test_nothing_moves_outside_the_area_of_influence(void **state)
{
    (void)state;
    fl_model *m = one_line(16.0, 48.0);
    FL_ASSERT_WARP(m, 96.0, 40.0, 96.0, 40.0, 0.0); /* t = a: DMP_d = 0 */
    FL_ASSERT_WARP(m, 97.0, 40.0, 97.0, 40.0, 0.0);
    FL_ASSERT_WARP(m, 3.0, 50.0, 3.0, 50.0, 0.0);
    fl_model_free(m);
    /* without damping the area of influence ends at the core */
    m = one_line(0.0, 48.0);
    FL_ASSERT_WARP(m, 80.0, 40.0, 80.0, 46.0, 1e-12);
    FL_ASSERT_WARP(m, 80.5, 40.0, 80.5, 40.0, 0.0);
    FL_ASSERT_WARP(m, 19.5, 40.0, 19.5, 40.0, 0.0);
    fl_model_free(m);
}

static void test_nothing_moves_on_the_line(void **state)
{
    (void)state;
    fl_model *m = one_line(16.0, 48.0);
    FL_ASSERT_WARP(m, 50.0, 32.0, 50.0, 32.0, 0.0);
    FL_ASSERT_WARP(m, 20.0, 32.0, 20.0, 32.0, 0.0);
    FL_ASSERT_WARP(m, 90.0, 32.0, 90.0, 32.0, 0.0); /* damping, on the axis */
    fl_model_free(m);
}

static void test_nothing_moves_outside_the_frame_or_on_its_border(void **state)
{
    (void)state;
    fl_model *m = one_line(16.0, 48.0);
    FL_ASSERT_WARP(m, 50.0, 70.0, 50.0, 70.0, 0.0);
    FL_ASSERT_WARP(m, 50.0, -3.0, 50.0, -3.0, 0.0);
    FL_ASSERT_WARP(m, 50.0, 64.0, 50.0, 64.0, 0.0);
    FL_ASSERT_WARP(m, 50.0, 0.0, 50.0, 0.0, 0.0);
    FL_ASSERT_WARP(m, 0.0, 40.0, 0.0, 40.0, 0.0);
    FL_ASSERT_WARP(m, 100.0, 40.0, 100.0, 40.0, 0.0);
    fl_model_free(m);
}

static void test_nothing_moves_where_s1_reaches_1(void **state)
{
    (void)state;
    /* w1 = 32 = r_max: the new corridor does not fit */
    fl_model *m = one_line(16.0, 64.0);
    FL_ASSERT_WARP(m, 50.0, 40.0, 50.0, 40.0, 0.0);
    FL_ASSERT_WARP(m, 50.0, 20.0, 50.0, 20.0, 0.0);
    fl_model_free(m);
    /* just below: it moves */
    m = one_line(16.0, 63.0);
    double x = 50.0, y = 40.0;
    assert_int_equal(fl_warp_xy(m, &x, sizeof x, &y, sizeof y, 1, NULL, NULL), FL_OK);
    assert_true(y > 46.0);
    fl_model_free(m);
}

/* r_max runs from the foot Q along the direction away from the line to the
 * border on that side: nearer borders mean a different s0, s1. */
static void test_r_max_is_measured_on_each_side(void **state)
{
    (void)state;
    fl_error err;
    /* line at y = 16 in 0..100 x 0..64: r_max is 48 above and 16 below */
    fl_model *m = fl_model_new(0.0, 0.0, 100.0, 64.0, &err);
    assert_int_equal(fl_model_add_focus_line(m, 20.0, 16.0, 80.0, 16.0, 8.0,
                                             12.0, 0.0, &err),
                     FL_OK);
    /* below, r = 4: s = 1/4, s0 = 1/4, s1 = 3/8 -> D r_max = 6 */
    FL_ASSERT_WARP(m, 50.0, 12.0, 50.0, 10.0, 1e-12);
    /* above, r = 4: s = s0 = 1/12, s1 = 1/8 -> D r_max = 6 too (r = w0) */
    FL_ASSERT_WARP(m, 50.0, 20.0, 50.0, 22.0, 1e-12);
    /* above, r = 2: q = 1/2, shift = (s1 - s0) q (2 - q) r_max = 2 * 3/4 */
    FL_ASSERT_WARP(m, 50.0, 18.0, 50.0, 19.5, 1e-12);
    fl_model_free(m);
}

/* The ends of a slanted segment: rounding puts the foot of B a hair past B,
 * into the damping section, at distance 0 from the end. */
static void test_segment_ends_stay_where_they_are(void **state)
{
    (void)state;
    fl_error err;
    unsigned seed = 12345;
    for (int k = 0; k < 2000; k++) {
        fl_model *m = fl_model_new(0.0, 0.0, 100.0, 100.0, &err);
        double v[4];
        for (int i = 0; i < 4; i++) {
            seed = seed * 1103515245u + 12345u;
            v[i] = 5.0 + 90.0 * (double)(seed >> 8) / 16777216.0;
        }
        assert_int_equal(fl_model_add_focus_line(m, v[0], v[1], v[2], v[3], 8.0, 40.0,
                                                 40.0, &err),
                         FL_OK);
        FL_ASSERT_WARP(m, v[0], v[1], v[0], v[1], 0.0);
        FL_ASSERT_WARP(m, v[2], v[3], v[2], v[3], 0.0);
        fl_model_free(m);
    }
    fl_model *m = fl_model_new(0.0, 0.0, 100.0, 100.0, &err);
    assert_int_equal(fl_model_add_focus_line(m, 10.0, 10.0, 22.0, 17.0, 8.0, 40.0, 40.0,
                                             &err),
                     FL_OK);
    FL_ASSERT_WARP(m, 22.0, 17.0, 22.0, 17.0, 0.0);
    fl_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_core_moves_points_perpendicular_to_the_line),
        cmocka_unit_test(test_corridor_w0_becomes_w1),
        cmocka_unit_test(test_damping_scales_by_DMP_d_and_sin_tau),
        cmocka_unit_test(test_nothing_moves_outside_the_area_of_influence),
        cmocka_unit_test(test_nothing_moves_on_the_line),
        cmocka_unit_test(test_nothing_moves_outside_the_frame_or_on_its_border),
        cmocka_unit_test(test_nothing_moves_where_s1_reaches_1),
        cmocka_unit_test(test_r_max_is_measured_on_each_side),
        cmocka_unit_test(test_segment_ends_stay_where_they_are),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
