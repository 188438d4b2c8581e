/*
 * turn_probe.c: folds of the flow model next to the apex of one turn, on a
 * grid far finer than the report's (docs/quality.md, "Fine folds"). The
 * route is two arms of 300 m leaving (0, 0), one along +x and one at the
 * given opening; W0 8 m, W1 40 m, close legs kept. Prints the folded
 * triangles of a grid of the given step over [-half, half]^2 and the
 * smallest ratio of a triangle's warped area to its area before.
 *
 *     cc -std=c11 -O2 -I src -I build/src tools/quality_research/turn_probe.c \
 *        -o build/turn_probe build/src/libfocusline.so -lm \
 *        -Wl,-rpath,$PWD/build/src
 *     build/turn_probe <opening, degrees> [half, m] [step, m] [none]
 *
 * `none` leaves the turn to the flow (-turns none).
 */
#include "focusline.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: turn_probe <opening> [half] [step] [none]\n");
        return 1;
    }
    const double opening = atof(argv[1]) * 3.14159265358979323846 / 180.0;
    const double half = argc > 2 ? atof(argv[2]) : 3.0;
    const double step = argc > 3 ? atof(argv[3]) : 0.02;
    const int zoom = !(argc > 4 && strcmp(argv[4], "none") == 0);
    const double x[3] = {300.0, 0.0, 300.0 * cos(opening)};
    const double y[3] = {0.0, 0.0, 300.0 * sin(opening)};
    fl_error err;
    fl_model *m = fl_model_new(-1000.0, -1000.0, 1000.0, 1000.0, &err);
    if (!m || fl_model_add_polyline(m, FL_FOCUS_ROUTE, x, sizeof x[0], y, sizeof y[0], 3,
                                    8.0, 40.0, 40.0, NULL, &err) != FL_OK ||
        fl_model_set_blend(m, FL_BLEND_FLOW, &err) != FL_OK ||
        fl_model_set_separate_legs(m, FL_LEGS_KEEP, &err) != FL_OK ||
        fl_model_set_zoom_turns(m, zoom, &err) != FL_OK ||
        fl_model_prepare(m, 0, &err) != FL_OK) {
        fprintf(stderr, "turn_probe: %s\n", err.message);
        fl_model_free(m);
        return 1;
    }
    const long n = (long)(2.0 * half / step) + 1;
    double *px = malloc((size_t)(n * n) * sizeof *px);
    double *py = malloc((size_t)(n * n) * sizeof *py);
    if (!px || !py) {
        fprintf(stderr, "turn_probe: out of memory\n");
        return 1;
    }
    for (long j = 0; j < n; j++)
        for (long i = 0; i < n; i++) {
            px[j * n + i] = -half + (double)i * step;
            py[j * n + i] = -half + (double)j * step;
        }
    if (fl_warp_xy(m, px, sizeof *px, py, sizeof *py, (size_t)(n * n), NULL, &err) != FL_OK) {
        fprintf(stderr, "turn_probe: %s\n", err.message);
        return 1;
    }
    long folded = 0;
    double least = INFINITY, lx = 0.0, ly = 0.0;
    for (long j = 0; j + 1 < n; j++)
        for (long i = 0; i + 1 < n; i++) {
            const long a = j * n + i, b = a + 1, c = a + n + 1, d = a + n;
            const double t1 = (px[b] - px[a]) * (py[c] - py[a]) - (py[b] - py[a]) * (px[c] - px[a]);
            const double t2 = (px[c] - px[a]) * (py[d] - py[a]) - (py[c] - py[a]) * (px[d] - px[a]);
            const double r = fmin(t1, t2) / (step * step);
            if (r < least) {
                least = r;
                lx = -half + (double)i * step;
                ly = -half + (double)j * step;
            }
            folded += (t1 <= 0.0) + (t2 <= 0.0);
        }
    printf("opening %.1f, %s: %ld folded triangles, least area ratio %.4f at (%.2f, %.2f)\n",
           atof(argv[1]), zoom ? "zoom" : "-turns none", folded, least, lx, ly);
    free(px);
    free(py);
    fl_model_free(m);
    return 0;
}
