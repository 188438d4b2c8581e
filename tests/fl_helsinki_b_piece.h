/*
 * fl_helsinki_b_piece.h: a piece of a route derived from the Helsinki
 * data (helsinki_b of docs/quality.md, shifted to the origin), 28
 * vertices, with concave corners and vertices a few centimetres apart:
 * the flow casts creases from its corners, its repair works for several
 * rounds, and its map ends the old symbol's edge short of the new width
 * in many places. For the tests of the flow model.
 */
#ifndef FL_HELSINKI_B_PIECE_H
#define FL_HELSINKI_B_PIECE_H

#include <stddef.h>

static const double helsinki_b_x[] = {-85.31, -85.26, -83.53, -83.04, -82.94, -77.3, -74.99,
                                      -31.32, -2.7,   -2.47,  -2.14,  7.17,   7.31,  7.91,
                                      18.33,  52.67,  59.03,  61.72,  61.96,  55.11, 34.22,
                                      17.19,  17.17,  9.53,   9.47,   10.43,  11.42, 13.13};
static const double helsinki_b_y[] = {134.49, 110.59, 97.64, 81.56, 78.29, 78.37, 75.29,
                                      75.96,  76.79,  70.52, 47.25, 47.59, 40.3,  8.52,
                                      9.23,   9.27,   10.77, 0.53,  -0.67, -3.55, -3.67,
                                      -3.7,   -9.06,  -9.12, -11.48, -54.2, -98.0, -163.48};
#define HELSINKI_B_N (sizeof helsinki_b_x / sizeof helsinki_b_x[0])

#ifdef FL_INTERNAL_H
/* A flow model of the route x, y (n vertices; W0 8 m, W1 40 m, frame
 * +-1000 m) with its legs kept (the route's flow alone, repaired once),
 * prepared on 2 threads; the caller frees it. For the tests that look
 * into the flow (with fl_test.h and fl_internal.h included first). */
static inline fl_model *prepared_route_model(const double *x, const double *y, size_t n)
{
    fl_error err;
    fl_model *m = fl_model_new(-1000.0, -1000.0, 1000.0, 1000.0, &err);
    assert_non_null(m);
    assert_int_equal(fl_model_add_polyline(m, FL_FOCUS_ROUTE, x, sizeof x[0], y, sizeof y[0],
                                           n, 8.0, 40.0, 40.0, NULL, &err),
                     FL_OK);
    assert_int_equal(fl_model_set_blend(m, FL_BLEND_FLOW, &err), FL_OK);
    assert_int_equal(fl_model_set_separate_legs(m, FL_LEGS_KEEP, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 2, &err), FL_OK);
    assert_non_null(m->flow);
    return m;
}
#endif

#endif /* FL_HELSINKI_B_PIECE_H */
