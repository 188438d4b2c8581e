/*
 * test_reference_cases.c: warps the points of tests/data/reference_cases.txt
 * and compares them with what tests/reference/model_reference.py, an
 * independent implementation of the model, computed (within 1e-9 m).
 *
 * Usage: test_reference_cases <reference_cases.txt>
 */
#include "fl_test.h"

#include <stdio.h>
#include <stdlib.h>

typedef struct cases_file {
    const char *path;
} cases_file;

static void test_library_matches_independent_reference(void **state)
{
    const cases_file *cf = *state;
    FILE *fp = fopen(cf->path, "r");
    if (!fp) {
        print_error("cannot open %s\n", cf->path);
        fail();
    }
    char line[1024], name[1024] = "";
    fl_model *m = NULL;
    fl_error err;
    int n_cases = 0, n_points = 0, n_moved = 0;
    while (fgets(line, sizeof line, fp)) {
        double v[7];
        if (line[0] == '#' || line[0] == '\n')
            continue;
        if (strncmp(line, "case ", 5) == 0) {
            snprintf(name, sizeof name, "%s", line + 5);
            name[strcspn(name, "\n")] = '\0';
        } else if (sscanf(line, "frame %lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3]) == 4) {
            m = fl_model_new(v[0], v[1], v[2], v[3], &err);
            assert_non_null(m);
        } else if (sscanf(line, "route %lf %lf %lf %lf %lf %lf %lf", &v[0], &v[1], &v[2],
                          &v[3], &v[4], &v[5], &v[6]) == 7) {
            const double x[2] = {v[0], v[2]}, y[2] = {v[1], v[3]};
            assert_int_equal(fl_model_add_polyline(m, FL_FOCUS_ROUTE, x, sizeof x[0], y,
                                                   sizeof y[0], 2, v[4], v[5], v[6],
                                                   NULL, &err),
                             FL_OK);
        } else if (sscanf(line, "line %lf %lf %lf %lf %lf %lf %lf", &v[0], &v[1], &v[2],
                          &v[3], &v[4], &v[5], &v[6]) == 7) {
            assert_int_equal(fl_model_add_focus_line(m, v[0], v[1], v[2], v[3], v[4],
                                                     v[5], v[6], &err),
                             FL_OK);
        } else if (sscanf(line, "point %lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3]) == 4) {
            assert_int_equal(fl_model_add_focus_point(m, v[0], v[1], v[2], v[3], &err),
                             FL_OK);
        } else if (sscanf(line, "warp %lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3]) == 4) {
            double x = v[0], y = v[1];
            assert_int_equal(fl_warp_xy(m, &x, sizeof x, &y, sizeof y, 1, NULL, NULL),
                             FL_OK);
            if (!(fabs(x - v[2]) <= 1e-9 && fabs(y - v[3]) <= 1e-9)) {
                print_error("case \"%s\": warp(%.17g, %.17g) = (%.17g, %.17g), the "
                            "reference says (%.17g, %.17g)\n",
                            name, v[0], v[1], x, y, v[2], v[3]);
                fail();
            }
            n_points++;
            n_moved += hypot(v[2] - v[0], v[3] - v[1]) > 1e-6;
        } else if (strncmp(line, "end", 3) == 0) {
            fl_model_free(m);
            m = NULL;
            n_cases++;
        } else {
            print_error("%s: cannot read line: %s", cf->path, line);
            fail();
        }
    }
    fclose(fp);
    fl_model_free(m);
    /* the file really was read, and really tests displacements */
    assert_true(n_cases >= 4);
    assert_true(n_points >= 50);
    assert_true(n_moved >= 40);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: %s reference_cases.txt\n", argv[0]);
        return 1;
    }
    cases_file cf = {argv[1]};
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_prestate(test_library_matches_independent_reference, &cf),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
