/*
 * bench_warp: warps 1 million points (or argv[1]) through models of 10, 100
 * and 1,000 route focus lines and prints the throughput in point x focus
 * evaluations per second. fl_warp_xy does not allocate.
 *
 * Usage: bench_warp [points] [repeats]
 */
#define _POSIX_C_SOURCE 199309L
#include "focusline.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define FRAME 10000.0 /* a 10 km map sheet */

/* A fixed pseudo-random sequence in [0, 1), so every run warps the same map. */
static double next_unit(uint64_t *state)
{
    *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*state >> 11) / 9007199254740992.0;
}

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* A winding route of n_segments segments of about 60 m inside the frame. */
static fl_model *route_model(size_t n_segments)
{
    fl_error err;
    fl_model *m = fl_model_new(0.0, 0.0, FRAME, FRAME, &err);
    double *x = malloc((n_segments + 1) * sizeof *x);
    double *y = malloc((n_segments + 1) * sizeof *y);
    if (!m || !x || !y) {
        fprintf(stderr, "bench_warp: out of memory\n");
        exit(1);
    }
    uint64_t rng = 42;
    double heading = 0.3;
    x[0] = 0.2 * FRAME;
    y[0] = 0.2 * FRAME;
    for (size_t i = 1; i <= n_segments; i++) {
        heading += (next_unit(&rng) - 0.5) * 1.2;
        double nx = x[i - 1] + 60.0 * cos(heading), ny = y[i - 1] + 60.0 * sin(heading);
        if (nx < 0.1 * FRAME || nx > 0.9 * FRAME || ny < 0.1 * FRAME || ny > 0.9 * FRAME) {
            heading += 3.14159265358979; /* turn back at the margin */
            nx = x[i - 1] + 60.0 * cos(heading);
            ny = y[i - 1] + 60.0 * sin(heading);
        }
        x[i] = nx;
        y[i] = ny;
    }
    if (fl_model_add_polyline(m, FL_FOCUS_ROUTE, x, sizeof x[0], y, sizeof y[0],
                              n_segments + 1, 8.0, 40.0, 40.0, NULL, &err) != FL_OK) {
        fprintf(stderr, "bench_warp: %s\n", err.message);
        exit(1);
    }
    free(x);
    free(y);
    return m;
}

int main(int argc, char **argv)
{
    const size_t n_points = argc > 1 ? (size_t)strtoull(argv[1], NULL, 10) : 1000000;
    const int repeats = argc > 2 ? atoi(argv[2]) : 1;
    double *xy = malloc(2 * n_points * sizeof *xy);
    double *orig = malloc(2 * n_points * sizeof *orig);
    if (!xy || !orig || n_points == 0) {
        fprintf(stderr, "usage: bench_warp [points > 0] [repeats]\n");
        return 1;
    }
    uint64_t rng = 7;
    for (size_t i = 0; i < 2 * n_points; i++)
        orig[i] = next_unit(&rng) * FRAME;

    printf("focusline %s: fl_warp_xy, %zu points in a %.0f m frame, best of %d\n",
           fl_version(), n_points, FRAME, repeats);
    printf("%8s %12s %14s %18s\n", "foci", "seconds", "points/s", "points x foci/s");
    const size_t sizes[] = {10, 100, 1000};
    for (size_t s = 0; s < 3; s++) {
        fl_model *m = route_model(sizes[s]);
        const size_t foci = fl_model_focus_count(m);
        double best = INFINITY, moved = 0.0;
        for (int r = 0; r < repeats; r++) {
            for (size_t i = 0; i < 2 * n_points; i++)
                xy[i] = orig[i];
            const double t0 = now_seconds();
            fl_warp_xy(m, &xy[0], 2 * sizeof(double), &xy[1], 2 * sizeof(double), n_points,
                       NULL, NULL);
            const double dt = now_seconds() - t0;
            best = dt < best ? dt : best;
        }
        for (size_t i = 0; i < 2 * n_points; i++)
            moved += fabs(xy[i] - orig[i]);
        printf("%8zu %12.3f %14.3e %18.3e   (mean shift %.3f m)\n", foci, best,
               (double)n_points / best, (double)n_points * (double)foci / best,
               moved / (double)n_points);
        fl_model_free(m);
    }
    free(xy);
    free(orig);
    return 0;
}
