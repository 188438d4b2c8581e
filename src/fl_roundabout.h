/*
 * fl_roundabout.h: roundabouts on the route, found in the data so that the
 * flow blend keeps them round (roundabout.c). Not installed.
 */
#ifndef FL_ROUNDABOUT_H
#define FL_ROUNDABOUT_H

#include "fl_foci.h"

#include <stddef.h>

/* A roundabout's ring is at most FL_RING_MAX_TURN w_new long (its radius
 * at most the new width). */
#define FL_RING_MAX_TURN 6.283185307179586

/* The distance from (px, py) to the segment a-b (to a when they meet). */
double fl_segment_distance(double px, double py, double ax, double ay,
                           double bx, double by);

/* The distance from (x, y) to the nearest route line of foci (+inf
 * without one). */
double fl_foci_route_distance(const fl_foci *foci, double x, double y);

/* Receives one run of the ring that lies off the route: n >= 2 vertices. */
typedef void (*fl_ring_run_fn)(void *ctx, const double *x, const double *y,
                               size_t n);

/* Decides whether the closed ring (x, y)[0..n) (first vertex == last,
 * working CRS) is a roundabout that the route of `foci` runs along: round
 * (4 pi area / perimeter^2 at least 0.85), no larger than the new width
 * w_new in radius (perimeter / 2 pi), and at least a tenth of its
 * perimeter within w_old / 16 of a route line, but not all of it. If so,
 * calls fn for every run of the ring's segments that leave the route (the
 * part of the ring the route does not cover) and returns 1; else 0. */
int fl_roundabout_runs(const double *x, const double *y, size_t n,
                       const fl_foci *foci, double w_old, double w_new,
                       fl_ring_run_fn fn, void *ctx);

/* (max - min) / mean of the distances of the points (x, y)[0..n) from the
 * centre of the circle fitted to them (least squares, Kasa): 0 for points
 * on a circle, whatever their order. 0 for fewer than 3 points. */
double fl_ring_spread(const double *x, const double *y, size_t n);

/* A line string of the data that may be part of a roundabout's ring. */
typedef struct fl_ring_piece {
    double *x, *y; /* working CRS */
    size_t n;      /* >= 2, first != last */
} fl_ring_piece;

/* Receives a closed ring assembled from 2 or 3 pieces (their indices in
 * piece[0..n_pieces)), first vertex == last. */
typedef void (*fl_ring_fn)(void *ctx, const double *x, const double *y,
                           size_t n, const size_t *pieces, int n_pieces);

/* Finds the rings that 2 or 3 of the pieces close end to end (ends equal
 * exactly, as ways that share their nodes), no longer than max_length in
 * all, and calls fn once for each. Returns 0 when out of memory. */
int fl_ring_assemble(const fl_ring_piece *piece, size_t n_pieces,
                     double max_length, fl_ring_fn fn, void *ctx);

#endif /* FL_ROUNDABOUT_H */
