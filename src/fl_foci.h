/*
 * fl_foci.h: the foci of a run, gathered in the working CRS before the
 * frame is known (foci.c). Not installed.
 */
#ifndef FL_FOCI_H
#define FL_FOCI_H

#include "focusline.h"

#include <ogr_api.h>

typedef struct fl_foci_line {
    fl_focus_kind kind; /* FL_FOCUS_ROUTE or FL_FOCUS_LINE */
    double *x, *y;      /* vertices, working CRS */
    size_t n;
    double w_old, w_new, damping; /* working units */
} fl_foci_line;

typedef struct fl_foci_point {
    double x, y, r_old, r_new;
} fl_foci_point;

typedef struct fl_foci {
    fl_foci_line *lines;
    size_t n_lines;
    fl_foci_line *kept;  /* lines the flow keeps like the route (the rest of
                          * a roundabout's ring), kind FL_FOCUS_ROUTE */
    size_t n_kept;
    fl_foci_line *rings; /* roundabouts' whole rings, to be enlarged */
    size_t n_rings;
    fl_foci_line *round; /* every roundabout's whole ring (the flow blend):
                          * no close legs along it move apart */
    size_t n_round;
    fl_foci_point *points;
    size_t n_points;
} fl_foci;

/* Releases what foci holds and empties it. */
void fl_foci_clear(fl_foci *foci);

/* Adds every line string of g (a linear geometry in the working CRS; points
 * and polygons are ignored) that has two distinct vertices as one polyline.
 * Returns the number added. */
size_t fl_foci_add_lines(fl_foci *foci, OGRGeometryH g, fl_focus_kind kind,
                         double w_old, double w_new, double damping);

/* Adds one two-vertex line. */
void fl_foci_add_segment(fl_foci *foci, double x1, double y1, double x2,
                         double y2, double w_old, double w_new,
                         double damping);

void fl_foci_add_point(fl_foci *foci, double x, double y, double r_old,
                       double r_new);

/* Adds a kept line (copies x, y[0..n)). */
void fl_foci_add_kept(fl_foci *foci, const double *x, const double *y, size_t n);

/* Adds a roundabout's ring to enlarge (copies x, y[0..n)). */
void fl_foci_add_ring(fl_foci *foci, const double *x, const double *y, size_t n);

/* Adds a roundabout's ring to keep round (copies x, y[0..n)). */
void fl_foci_add_round(fl_foci *foci, const double *x, const double *y, size_t n);

/* The bounding box of the foci (of the route lines only when route_only).
 * Returns 0 when there is nothing of that kind. */
int fl_foci_extent(const fl_foci *foci, int route_only, OGREnvelope *env);

/* A model with the frame, every focus and the kept lines; NULL after a CPLError with the
 * library's message. Release with fl_model_free. */
fl_model *fl_foci_build_model(const fl_foci *foci, const double frame[4]);

#endif /* FL_FOCI_H */
