/*
 * fl_test.h: assertions shared by the C tests. They print the expression,
 * the actual and the expected value on failure.
 */
#ifndef FL_TEST_H
#define FL_TEST_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "focusline.h"

#define FL_ASSERT_NEAR(actual, expected, tol)                                 \
    do {                                                                      \
        const double a_ = (actual), e_ = (expected), t_ = (tol);              \
        if (!(fabs(a_ - e_) <= t_)) {                                         \
            print_error("%s = %.17g\n  expected %s = %.17g\n  off by %.3g, "  \
                        "tolerance %.3g\n",                                   \
                        #actual, a_, #expected, e_, a_ - e_, t_);             \
            fail();                                                           \
        }                                                                     \
    } while (0)

/* Warps (x, y) with the model and compares with (ex, ey). */
#define FL_ASSERT_WARP(model, x, y, ex, ey, tol)                              \
    do {                                                                      \
        double wx_ = (x), wy_ = (y);                                          \
        assert_int_equal(fl_warp_xy((model), &wx_, sizeof wx_, &wy_,          \
                                    sizeof wy_, 1, NULL, NULL),               \
                         FL_OK);                                              \
        if (!(fabs(wx_ - (ex)) <= (tol) && fabs(wy_ - (ey)) <= (tol))) {      \
            print_error("warp(%s, %s) = (%.17g, %.17g)\n  expected (%.17g, "  \
                        "%.17g) from (%s, %s)\n  tolerance %.3g\n",           \
                        #x, #y, wx_, wy_, (double)(ex), (double)(ey), #ex,    \
                        #ey, (double)(tol));                                  \
            fail();                                                           \
        }                                                                     \
    } while (0)

/* Asserts that a call failed with the status and a message containing
 * the text. */
#define FL_ASSERT_ERROR(call, err, want_status, text)                         \
    do {                                                                      \
        (err).status = FL_OK;                                                 \
        (err).message[0] = '\0';                                              \
        const fl_status st_ = (call);                                         \
        if (st_ != (want_status) || (err).status != (want_status) ||          \
            !strstr((err).message, (text))) {                                 \
            print_error("%s\n  returned %d with message \"%s\"\n  expected "  \
                        "%d with a message containing \"%s\"\n",              \
                        #call, (int)st_, (err).message, (int)(want_status),   \
                        (text));                                              \
            fail();                                                           \
        }                                                                     \
    } while (0)

#endif /* FL_TEST_H */
