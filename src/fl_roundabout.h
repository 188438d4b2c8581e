/*
 * fl_roundabout.h: roundabouts on the route, found in the data so that the
 * flow blend keeps them round (roundabout.c). Not installed.
 */
#ifndef FL_ROUNDABOUT_H
#define FL_ROUNDABOUT_H

#include "fl_foci.h"

#include <stddef.h>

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

/* (max - min) / mean of the distances of the vertices (x, y)[0..n) from
 * their ring's area centroid: 0 for a circle's vertices. n >= 4, closed. */
double fl_ring_spread(const double *x, const double *y, size_t n);

#endif /* FL_ROUNDABOUT_H */
