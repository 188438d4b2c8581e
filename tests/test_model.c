/*
 * test_model.c: building a model: validation with clear errors, zero-length
 * segments, the focus list, and the calling conventions of fl_warp_xy
 * (strides, Z left alone, non-finite input).
 */
#include "fl_test.h"

#include <stdio.h>

static void test_frame_must_be_finite_and_not_empty(void **state)
{
    (void)state;
    fl_error err;
    assert_null(fl_model_new(0.0, 0.0, 0.0, 10.0, &err));
    assert_int_equal(err.status, FL_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "frame: empty or inverted"));
    assert_null(fl_model_new(0.0, 10.0, 10.0, 0.0, &err));
    assert_non_null(strstr(err.message, "frame: empty or inverted"));
    assert_null(fl_model_new(NAN, 0.0, 10.0, 10.0, &err));
    assert_int_equal(err.status, FL_ERR_NON_FINITE);
    assert_non_null(strstr(err.message, "frame: coordinates must be finite"));
    assert_null(fl_model_new(0.0, 0.0, INFINITY, 10.0, NULL)); /* err optional */
    fl_model *m = fl_model_new(-1.0, -2.0, 3.0, 4.0, &err);
    double a, b, c, d;
    fl_model_frame(m, &a, &b, &c, &d);
    FL_ASSERT_NEAR(a, -1.0, 0.0);
    FL_ASSERT_NEAR(b, -2.0, 0.0);
    FL_ASSERT_NEAR(c, 3.0, 0.0);
    FL_ASSERT_NEAR(d, 4.0, 0.0);
    fl_model_free(m);
    fl_model_free(NULL);
}

static void test_widths_and_damping_are_validated(void **state)
{
    (void)state;
    fl_error err;
    fl_model *m = fl_model_new(0.0, 0.0, 100.0, 100.0, &err);
    const double x[2] = {10.0, 90.0}, y[2] = {50.0, 50.0};
#define ADD(w0, w1, a) \
    fl_model_add_polyline(m, FL_FOCUS_ROUTE, x, sizeof x[0], y, sizeof y[0], 2, w0, w1, a, NULL, &err)
    FL_ASSERT_ERROR(ADD(0.0, 10.0, 5.0), err, FL_ERR_INVALID_ARGUMENT,
                    "route focus line: old width W0 must be > 0, got 0");
    FL_ASSERT_ERROR(ADD(-2.0, 10.0, 5.0), err, FL_ERR_INVALID_ARGUMENT,
                    "old width W0 must be > 0, got -2");
    FL_ASSERT_ERROR(ADD(8.0, 6.0, 5.0), err, FL_ERR_INVALID_ARGUMENT,
                    "new width W1 (6) must not be smaller than old width W0 (8)");
    FL_ASSERT_ERROR(ADD(8.0, 16.0, -1.0), err, FL_ERR_INVALID_ARGUMENT,
                    "damping length must be >= 0, got -1");
    FL_ASSERT_ERROR(ADD(8.0, NAN, 1.0), err, FL_ERR_NON_FINITE, "must be finite");
    FL_ASSERT_ERROR(ADD(8.0, 16.0, INFINITY), err, FL_ERR_NON_FINITE, "must be finite");
#undef ADD
    FL_ASSERT_ERROR(fl_model_add_focus_line(m, 1.0, 1.0, 5.0, 5.0, 4.0, 2.0, 0.0, &err),
                    err, FL_ERR_INVALID_ARGUMENT, "focus line: new width W1");
    FL_ASSERT_ERROR(fl_model_add_focus_point(m, 50.0, 50.0, 0.0, 3.0, &err), err,
                    FL_ERR_INVALID_ARGUMENT, "focus point: old radius R0 must be > 0");
    FL_ASSERT_ERROR(fl_model_add_focus_point(m, 50.0, 50.0, 5.0, 3.0, &err), err,
                    FL_ERR_INVALID_ARGUMENT,
                    "new radius R1 (3) must not be smaller than old radius R0 (5)");
    FL_ASSERT_ERROR(fl_model_add_focus_point(m, NAN, 50.0, 5.0, 6.0, &err), err,
                    FL_ERR_NON_FINITE, "focus point: centre is not finite");
    /* nothing was added by any failed call */
    assert_int_equal(fl_model_focus_count(m), 0);
    /* W1 = W0 is allowed: the focus moves nothing */
    assert_int_equal(fl_model_add_focus_point(m, 50.0, 50.0, 5.0, 5.0, &err), FL_OK);
    FL_ASSERT_WARP(m, 57.0, 52.0, 57.0, 52.0, 1e-13);
    fl_model_free(m);
}

static void test_polyline_input_is_validated(void **state)
{
    (void)state;
    fl_error err;
    fl_model *m = fl_model_new(0.0, 0.0, 100.0, 100.0, &err);
    const double x[3] = {10.0, NAN, 90.0}, y[3] = {50.0, 50.0, 50.0};
    FL_ASSERT_ERROR(fl_model_add_polyline(m, FL_FOCUS_ROUTE, x, sizeof x[0], y,
                                          sizeof y[0], 3, 8.0, 16.0, 4.0, NULL, &err),
                    err, FL_ERR_NON_FINITE, "route focus line: vertex 1 is not finite");
    FL_ASSERT_ERROR(fl_model_add_polyline(m, FL_FOCUS_LINE, x, sizeof x[0], y,
                                          sizeof y[0], 1, 8.0, 16.0, 4.0, NULL, &err),
                    err, FL_ERR_INVALID_ARGUMENT, "at least 2 vertices, got 1");
    FL_ASSERT_ERROR(fl_model_add_polyline(m, FL_FOCUS_POINT, x, sizeof x[0], y,
                                          sizeof y[0], 3, 8.0, 16.0, 4.0, NULL, &err),
                    err, FL_ERR_INVALID_ARGUMENT, "kind must be a route or a focus line");
    FL_ASSERT_ERROR(fl_model_add_polyline(NULL, FL_FOCUS_ROUTE, x, sizeof x[0], y,
                                          sizeof y[0], 3, 8.0, 16.0, 4.0, NULL, &err),
                    err, FL_ERR_INVALID_ARGUMENT, "NULL");
    const double big[2] = {-1e308, 1e308}, zero[2] = {50.0, 50.0};
    FL_ASSERT_ERROR(fl_model_add_polyline(m, FL_FOCUS_ROUTE, big, sizeof big[0], zero,
                                          sizeof zero[0], 2, 8.0, 16.0, 4.0, NULL, &err),
                    err, FL_ERR_NON_FINITE, "length too large");
    FL_ASSERT_ERROR(fl_model_add_focus_line(m, 5.0, 5.0, 5.0, 5.0, 1.0, 2.0, 0.0, &err),
                    err, FL_ERR_INVALID_ARGUMENT, "focus line: zero length");
    assert_int_equal(fl_model_focus_count(m), 0);
    fl_model_free(m);
}

static void test_zero_length_route_segments_are_skipped(void **state)
{
    (void)state;
    fl_error err;
    fl_model *m = fl_model_new(0.0, 0.0, 100.0, 100.0, &err);
    /* interleaved x, y: the stride is two doubles */
    const double xy[] = {10, 10, 10, 10, 40, 10, 40, 10, 40, 10, 40, 60, 40, 60};
    size_t added = 99;
    assert_int_equal(fl_model_add_polyline(m, FL_FOCUS_ROUTE, &xy[0], 2 * sizeof(double),
                                           &xy[1], 2 * sizeof(double), 7, 4.0, 8.0,
                                           10.0, &added, &err),
                     FL_OK);
    assert_int_equal(added, 2);
    assert_int_equal(fl_model_focus_count(m), 2);
    fl_focus_info info;
    assert_int_equal(fl_model_focus(m, 1, &info, &err), FL_OK);
    assert_int_equal(info.kind, FL_FOCUS_ROUTE);
    FL_ASSERT_NEAR(info.x1, 40.0, 0.0);
    FL_ASSERT_NEAR(info.y1, 10.0, 0.0);
    FL_ASSERT_NEAR(info.x2, 40.0, 0.0);
    FL_ASSERT_NEAR(info.y2, 60.0, 0.0);
    FL_ASSERT_NEAR(info.w_old, 4.0, 0.0);
    FL_ASSERT_NEAR(info.w_new, 8.0, 0.0);
    FL_ASSERT_ERROR(fl_model_focus(m, 2, &info, &err), err, FL_ERR_INVALID_ARGUMENT,
                    "index 2 out of range (model has 2 foci)");
    /* a route of one repeated vertex adds nothing, and is not an error */
    const double px[2] = {5.0, 5.0}, py[2] = {7.0, 7.0};
    assert_int_equal(fl_model_add_polyline(m, FL_FOCUS_ROUTE, px, sizeof px[0], py,
                                           sizeof py[0], 2, 4.0, 8.0, 0.0, &added, &err),
                     FL_OK);
    assert_int_equal(added, 0);
    assert_int_equal(fl_model_focus_count(m), 2);
    fl_model_free(m);
}

static void test_warp_strides_leave_z_alone_and_count_non_finite(void **state)
{
    (void)state;
    fl_error err;
    fl_model *m = fl_model_new(0.0, 0.0, 100.0, 64.0, &err);
    assert_int_equal(fl_model_add_focus_line(m, 20.0, 32.0, 80.0, 32.0, 32.0, 48.0,
                                             16.0, &err),
                     FL_OK);
    /* x y z triples */
    double xyz[] = {50.0, 40.0, 7.0, 50.0, 54.0, -3.0, NAN, 1.0, 2.0, 30.0, INFINITY, 5.0};
    size_t bad = 0;
    assert_int_equal(fl_warp_xy(m, &xyz[0], 3 * sizeof(double), &xyz[1],
                                3 * sizeof(double), 4, &bad, &err),
                     FL_OK);
    assert_int_equal(bad, 2);
    FL_ASSERT_NEAR(xyz[1], 46.0, 1e-12);
    FL_ASSERT_NEAR(xyz[4], 60.0, 1e-12);
    FL_ASSERT_NEAR(xyz[2], 7.0, 0.0);
    FL_ASSERT_NEAR(xyz[5], -3.0, 0.0);
    FL_ASSERT_NEAR(xyz[8], 2.0, 0.0);
    assert_true(isnan(xyz[6]));
    FL_ASSERT_NEAR(xyz[7], 1.0, 0.0);
    FL_ASSERT_NEAR(xyz[9], 30.0, 0.0);
    /* separate x and y arrays */
    double xs[2] = {50.0, 50.0}, ys[2] = {40.0, 54.0};
    assert_int_equal(fl_warp_xy(m, xs, sizeof xs[0], ys, sizeof ys[0], 2, NULL, NULL), FL_OK);
    FL_ASSERT_NEAR(ys[0], 46.0, 1e-12);
    FL_ASSERT_NEAR(ys[1], 60.0, 1e-12);
    FL_ASSERT_ERROR(fl_warp_xy(NULL, xs, 8, ys, 8, 2, NULL, &err), err,
                    FL_ERR_INVALID_ARGUMENT, "fl_warp_xy: NULL");
    assert_int_equal(fl_warp_xy(m, NULL, 8, NULL, 8, 0, NULL, &err), FL_OK);
    fl_model_free(m);
}

static void test_status_strings_and_version(void **state)
{
    (void)state;
    assert_string_equal(fl_status_string(FL_OK), "success");
    assert_string_equal(fl_status_string(FL_ERR_INVALID_ARGUMENT), "invalid argument");
    assert_string_equal(fl_status_string(FL_ERR_NON_FINITE), "non-finite value");
    assert_string_equal(fl_status_string(FL_ERR_NO_MEMORY), "out of memory");
    char want[32];
    snprintf(want, sizeof want, "%d.%d.%d", FL_VERSION_MAJOR, FL_VERSION_MINOR,
             FL_VERSION_PATCH);
    assert_string_equal(fl_version(), want);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_frame_must_be_finite_and_not_empty),
        cmocka_unit_test(test_widths_and_damping_are_validated),
        cmocka_unit_test(test_polyline_input_is_validated),
        cmocka_unit_test(test_zero_length_route_segments_are_skipped),
        cmocka_unit_test(test_warp_strides_leave_z_alone_and_count_non_finite),
        cmocka_unit_test(test_status_strings_and_version),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
