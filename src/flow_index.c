/*
 * flow_index.c: items with a box (the zooms of acute turns by their
 * reach, the closed pockets of acute turns) by bucket of a uniform grid,
 * so that a point costs only the items near it, not all of them.
 */
#include "fl_flow.h"

#include <math.h>
#include <stdlib.h>

void fl_flow_box_index_free(fl_flow_box_index *ix)
{
    free(ix->first);
    free(ix->items);
    *ix = (fl_flow_box_index){0};
}

/* The bucket of (x, y), or -1 outside the index. */
static long bucket_of(const fl_flow_box_index *ix, double x, double y)
{
    const double u = (x - ix->x0) / ix->cell, v = (y - ix->y0) / ix->cell;
    if (!(u >= 0.0 && v >= 0.0 && u < (double)ix->nx && v < (double)ix->ny))
        return -1;
    return (long)v * ix->nx + (long)u;
}

fl_status fl_flow_box_index_build(fl_flow_box_index *ix, size_t n,
                                  fl_flow_box_of box_of, const void *items,
                                  const char *what, fl_error *err)
{
    *ix = (fl_flow_box_index){0};
    if (n == 0)
        return FL_OK;
    double xmin = INFINITY, ymin = INFINITY, xmax = -INFINITY, ymax = -INFINITY,
           cell = 0.0;
    for (size_t k = 0; k < n; k++) {
        double b[4], half;
        box_of(items, k, b, &half);
        xmin = fmin(xmin, b[0]);
        ymin = fmin(ymin, b[1]);
        xmax = fmax(xmax, b[2]);
        ymax = fmax(ymax, b[3]);
        cell = fmax(cell, half);
    }
    if (!(cell > 0.0))
        cell = 1.0; /* boxes of no size */
    /* buckets of the largest half size (a box meets at most 3 x 3 of
     * them), fewer when they would be too many */
    while ((xmax - xmin) / cell * ((ymax - ymin) / cell) > 4e6)
        cell *= 2.0;
    ix->x0 = xmin;
    ix->y0 = ymin;
    ix->cell = cell;
    ix->nx = (long)((xmax - xmin) / cell) + 1;
    ix->ny = (long)((ymax - ymin) / cell) + 1;
    const size_t nb = (size_t)(ix->nx * ix->ny);
    ix->first = calloc(nb + 1, sizeof *ix->first);
    if (!ix->first)
        return fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for the %s' index",
                            what);
    /* two passes: count, then fill (items in increasing order) */
    for (int pass = 0; pass < 2; pass++) {
        for (size_t k = 0; k < n; k++) {
            double b[4], half;
            box_of(items, k, b, &half);
            const long i0 = (long)((b[0] - xmin) / cell);
            const long i1 = (long)((b[2] - xmin) / cell);
            const long j0 = (long)((b[1] - ymin) / cell);
            const long j1 = (long)((b[3] - ymin) / cell);
            for (long j = j0; j <= j1 && j < ix->ny; j++)
                for (long i = i0; i <= i1 && i < ix->nx; i++) {
                    const size_t bk = (size_t)(j * ix->nx + i);
                    if (pass == 0)
                        ix->first[bk + 1]++;
                    else
                        ix->items[ix->first[bk]++] = k;
                }
        }
        if (pass == 0) {
            for (size_t bk = 0; bk < nb; bk++)
                ix->first[bk + 1] += ix->first[bk];
            ix->items = malloc((ix->first[nb] ? ix->first[nb] : 1) * sizeof *ix->items);
            if (!ix->items) {
                fl_flow_box_index_free(ix);
                return fl_set_error(err, FL_ERR_NO_MEMORY,
                                    "out of memory for the %s' index", what);
            }
        } else {
            /* first[b] now ends bucket b: shift back */
            for (size_t bk = nb; bk > 0; bk--)
                ix->first[bk] = ix->first[bk - 1];
            ix->first[0] = 0;
        }
    }
    return FL_OK;
}

const size_t *fl_flow_box_index_query(const fl_flow_box_index *ix, double x,
                                      double y, size_t *count)
{
    *count = 0;
    if (!ix->first)
        return NULL;
    const long b = bucket_of(ix, x, y);
    if (b < 0)
        return NULL;
    *count = ix->first[b + 1] - ix->first[b];
    return ix->items + ix->first[b];
}
