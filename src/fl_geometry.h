/*
 * fl_geometry.h: warping OGR geometries (geometry.c). Not installed.
 */
#ifndef FL_GEOMETRY_H
#define FL_GEOMETRY_H

#include "focusline.h"

#include <ogr_api.h>

/* Scratch space and counters for warping many geometries with one model.
 * Not shared between threads. */
typedef struct fl_geom_warper {
    const fl_model *model;
    double tolerance;       /* densify tolerance; <= 0: no densification */
    fl_path path;
    double *x, *y, *z, *m;  /* scratch coordinate arrays */
    size_t capacity;
    size_t n_vertices_in;   /* vertices read */
    size_t n_vertices_out;  /* vertices written */
    size_t n_non_finite;    /* vertices left alone for NaN or inf */
} fl_geom_warper;

/* Prepares w for model (which the caller keeps). */
void fl_geom_warper_init(fl_geom_warper *w, const fl_model *model,
                         double tolerance);
/* Releases the scratch space. Accepts NULL. */
void fl_geom_warper_clear(fl_geom_warper *w);
/* Warps g in place (already linear, in the working CRS). Returns 0 when
 * out of memory. */
int fl_geom_warp(fl_geom_warper *w, OGRGeometryH g);

#endif /* FL_GEOMETRY_H */
