/*
 * focusline_demo: builds a model of a generated example map (a route with
 * two turns through a 1 km map sheet, a focus point and a free focus line),
 * warps a street grid through it and prints what moved.
 */
#include "focusline.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define GRID 21 /* grid lines each way, 50 m apart */

int main(void)
{
    fl_error err;
    fl_model *model = fl_model_new(0.0, 0.0, 1000.0, 1000.0, &err);
    if (!model) {
        fprintf(stderr, "focusline_demo: %s\n", err.message);
        return 1;
    }
    const double rx[] = {150.0, 450.0, 450.0, 800.0};
    const double ry[] = {200.0, 200.0, 600.0, 750.0};
    size_t added = 0;
    if (fl_model_add_polyline(model, FL_FOCUS_ROUTE, rx, sizeof rx[0], ry,
                              sizeof ry[0], 4, 8.0, 40.0, 40.0, &added,
                              &err) != FL_OK ||
        fl_model_add_focus_point(model, 700.0, 300.0, 20.0, 45.0, &err) != FL_OK ||
        fl_model_add_focus_line(model, 200.0, 800.0, 400.0, 800.0, 8.0, 30.0,
                                30.0, &err) != FL_OK) {
        fprintf(stderr, "focusline_demo: %s\n", err.message);
        fl_model_free(model);
        return 1;
    }
    printf("focusline %s demo\n", fl_version());
    printf("frame 0 0 1000 1000 m; route of 4 vertices -> %zu focus lines "
           "(W0 8 m, W1 40 m, damping 40 m), 1 focus point, 1 free focus "
           "line: %zu foci\n",
           added, fl_model_focus_count(model));

    /* Warp the grid's vertices and the densified grid lines. */
    double xy[2 * GRID * GRID];
    for (int j = 0; j < GRID; j++)
        for (int i = 0; i < GRID; i++) {
            xy[2 * (j * GRID + i)] = 50.0 * i;
            xy[2 * (j * GRID + i) + 1] = 50.0 * j;
        }
    double orig[2 * GRID * GRID];
    for (size_t k = 0; k < sizeof xy / sizeof xy[0]; k++)
        orig[k] = xy[k];
    fl_warp_xy(model, &xy[0], 2 * sizeof(double), &xy[1], 2 * sizeof(double),
               GRID * GRID, NULL, NULL);
    double max_shift = 0.0;
    size_t moved = 0, worst = 0;
    for (size_t k = 0; k < GRID * GRID; k++) {
        const double d = hypot(xy[2 * k] - orig[2 * k], xy[2 * k + 1] - orig[2 * k + 1]);
        moved += d > 1e-9;
        if (d > max_shift) {
            max_shift = d;
            worst = k;
        }
    }
    printf("grid of %d x %d vertices: %zu moved, largest shift %.3f m at "
           "(%.0f %.0f) -> (%.3f %.3f)\n",
           GRID, GRID, moved, max_shift, orig[2 * worst], orig[2 * worst + 1],
           xy[2 * worst], xy[2 * worst + 1]);

    fl_path path;
    fl_path_init(&path);
    size_t in_vertices = 0, out_vertices = 0;
    for (int j = 0; j < GRID; j++) {
        const double lx[2] = {0.0, 1000.0}, ly[2] = {50.0 * j, 50.0 * j};
        if (fl_warp_densify(model, lx, sizeof lx[0], ly, sizeof ly[0], 2, 0.1,
                            0, &path, NULL, &err) != FL_OK) {
            fprintf(stderr, "focusline_demo: %s\n", err.message);
            break;
        }
        in_vertices += 2;
        out_vertices += path.n;
    }
    printf("%d horizontal grid lines densified at 0.1 m: %zu vertices in, "
           "%zu out\n",
           GRID, in_vertices, out_vertices);
    fl_path_free(&path);
    fl_model_free(model);
    return 0;
}
