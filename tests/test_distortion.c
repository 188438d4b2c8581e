/*
 * test_distortion.c: the distortion function D of eq. (6), docs/model.md.
 */
#include "fl_test.h"

static const double params[][2] = {
    {0.5, 0.75}, {0.1, 0.3}, {0.02, 0.1}, {0.3, 0.31}, {0.05, 0.9}, {0.4, 0.4},
};
#define N_PARAMS (sizeof params / sizeof params[0])

/* The paper's printed second branch, for comparison (s0 < s1 only). */
static double printed_form(double s, double s0, double s1)
{
    if (s <= s0)
        return (s0 - s1) / (s0 * s0) * s * s + (2.0 * s1 / s0 - 1.0) * s;
    const double g = (s0 - s1) / ((1.0 - s1) * (1.0 - s1));
    const double h = 2.0 * (1.0 - s0) / (1.0 - s1) - 1.0;
    return (h - sqrt(h * h + 4.0 * g * (1.0 - s))) / (2.0 * g) + 1.0;
}

static void test_D_maps_0_to_0_and_1_to_1(void **state)
{
    (void)state;
    for (size_t i = 0; i < N_PARAMS; i++) {
        FL_ASSERT_NEAR(fl_distortion(0.0, params[i][0], params[i][1]), 0.0, 0.0);
        FL_ASSERT_NEAR(fl_distortion(1.0, params[i][0], params[i][1]), 1.0, 0.0);
    }
}

static void test_D_maps_s0_to_s1(void **state)
{
    (void)state;
    for (size_t i = 0; i < N_PARAMS; i++)
        FL_ASSERT_NEAR(fl_distortion(params[i][0], params[i][0], params[i][1]),
                       params[i][1], 1e-15);
}

/* D'(s0) = 1 from both sides: second-order one-sided differences. */
static void test_D_has_slope_1_at_s0_from_both_sides(void **state)
{
    (void)state;
    for (size_t i = 0; i < N_PARAMS; i++) {
        const double s0 = params[i][0], s1 = params[i][1];
        const double h = 1e-4 * s0;
        const double d0 = fl_distortion(s0, s0, s1);
        const double left = (3.0 * d0 - 4.0 * fl_distortion(s0 - h, s0, s1) +
                             fl_distortion(s0 - 2.0 * h, s0, s1)) / (2.0 * h);
        const double right = (-3.0 * d0 + 4.0 * fl_distortion(s0 + h, s0, s1) -
                              fl_distortion(s0 + 2.0 * h, s0, s1)) / (2.0 * h);
        FL_ASSERT_NEAR(left, 1.0, 1e-6);
        FL_ASSERT_NEAR(right, 1.0, 1e-6);
    }
}

/* D'(0) = f = 2 s1 / s0 - 1, the magnification at the focus. */
static void test_D_slope_at_0_is_the_magnification_f(void **state)
{
    (void)state;
    const double h = 1e-7;
    for (size_t i = 0; i < N_PARAMS; i++) {
        const double s0 = params[i][0], s1 = params[i][1];
        const double slope = (4.0 * fl_distortion(h, s0, s1) -
                              fl_distortion(2.0 * h, s0, s1)) / (2.0 * h);
        FL_ASSERT_NEAR(slope, 2.0 * s1 / s0 - 1.0, 1e-6);
    }
}

static void test_D_is_strictly_increasing(void **state)
{
    (void)state;
    for (size_t i = 0; i < N_PARAMS; i++) {
        double prev = fl_distortion(0.0, params[i][0], params[i][1]);
        for (int k = 1; k <= 100000; k++) {
            const double d = fl_distortion(k / 100000.0, params[i][0], params[i][1]);
            if (!(d > prev)) {
                print_error("D(%g; %g, %g) = %.17g is not above D at the "
                            "previous sample (%.17g)\n",
                            k / 100000.0, params[i][0], params[i][1], d, prev);
                fail();
            }
            prev = d;
        }
    }
}

static void test_D_is_the_identity_when_s0_equals_s1(void **state)
{
    (void)state;
    for (int k = 0; k <= 1000; k++) {
        const double s = k / 1000.0;
        FL_ASSERT_NEAR(fl_distortion(s, 0.3, 0.3), s, 0.0);
        FL_ASSERT_NEAR(fl_distortion_shift(s, 0.3, 0.3), 0.0, 0.0);
    }
}

/* Hand-computed: s0 = 1/2, s1 = 3/4 give e = -1, f = 2, g = -4, h = 3. */
static void test_D_hand_computed_values(void **state)
{
    (void)state;
    /* first branch: -1 * 0.0625 + 2 * 0.25 */
    FL_ASSERT_NEAR(fl_distortion(0.25, 0.5, 0.75), 0.4375, 1e-15);
    /* second branch: (3 - sqrt(9 - 16 * 0.3125)) / -8 + 1 = 0.875 */
    FL_ASSERT_NEAR(fl_distortion(0.6875, 0.5, 0.75), 0.875, 1e-15);
}

static void test_D_equals_the_printed_form_of_eq_6(void **state)
{
    (void)state;
    for (size_t i = 0; i < N_PARAMS; i++) {
        const double s0 = params[i][0], s1 = params[i][1];
        if (s0 == s1)
            continue;
        for (int k = 0; k <= 1000; k++) {
            const double s = k / 1000.0;
            FL_ASSERT_NEAR(fl_distortion(s, s0, s1), printed_form(s, s0, s1), 1e-12);
        }
    }
}

/* As s1 -> s0 the shift D(s) - s shrinks in proportion to s1 - s0: the
 * computed shift divided by (s1 - s0) must converge, not dissolve into
 * rounding noise as the printed form does. */
static void test_D_keeps_precision_near_s0_equal_s1(void **state)
{
    (void)state;
    const double s0 = 0.3;
    for (int k = 1; k < 100; k++) {
        const double s = k / 100.0;
        /* divide by the s1 - s0 that the doubles really hold */
        const double coarse_ds = (s0 + 1e-6) - s0, fine_ds = (s0 + 1e-13) - s0;
        const double coarse = fl_distortion_shift(s, s0, s0 + coarse_ds) / coarse_ds;
        const double fine = fl_distortion_shift(s, s0, s0 + fine_ds) / fine_ds;
        FL_ASSERT_NEAR(fine, coarse, 1e-5 * fabs(coarse) + 1e-300);
        /* the shift is never lost against the identity */
        assert_true(fine > 0.0 || s == 1.0);
    }
}

static void test_D_rejects_parameters_out_of_range(void **state)
{
    (void)state;
    assert_true(isnan(fl_distortion(0.5, 0.0, 0.5)));  /* s0 <= 0 */
    assert_true(isnan(fl_distortion(0.5, 0.4, 0.3)));  /* s1 < s0 */
    assert_true(isnan(fl_distortion(0.5, 0.4, 1.0)));  /* s1 >= 1 */
    assert_true(isnan(fl_distortion(NAN, 0.4, 0.5)));
    assert_true(isnan(fl_distortion_shift(0.5, 0.4, 0.3)));
    /* s outside [0, 1] is clamped */
    FL_ASSERT_NEAR(fl_distortion(-0.5, 0.4, 0.5), 0.0, 0.0);
    FL_ASSERT_NEAR(fl_distortion(1.5, 0.4, 0.5), 1.0, 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_D_maps_0_to_0_and_1_to_1),
        cmocka_unit_test(test_D_maps_s0_to_s1),
        cmocka_unit_test(test_D_has_slope_1_at_s0_from_both_sides),
        cmocka_unit_test(test_D_slope_at_0_is_the_magnification_f),
        cmocka_unit_test(test_D_is_strictly_increasing),
        cmocka_unit_test(test_D_is_the_identity_when_s0_equals_s1),
        cmocka_unit_test(test_D_hand_computed_values),
        cmocka_unit_test(test_D_equals_the_printed_form_of_eq_6),
        cmocka_unit_test(test_D_keeps_precision_near_s0_equal_s1),
        cmocka_unit_test(test_D_rejects_parameters_out_of_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
