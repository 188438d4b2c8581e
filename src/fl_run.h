/*
 * fl_run.h: a run of fl_warp_dataset that another part of focusline drives
 * feature by feature (the OGR driver's warped views, view.c). Not
 * installed.
 */
#ifndef FL_RUN_H
#define FL_RUN_H

#include "fl_ogr_internal.h"

typedef struct fl_run fl_run;

/* Finds the route and the foci, chooses the working CRS and the frame, and
 * builds the model, as fl_warp_dataset does; nothing is written. o and the
 * sources stay the caller's and must outlive the run. NULL after a
 * CPLError. Release with fl_run_close. */
fl_run *fl_run_open(const fl_warp_options *o, int n_src, GDALDatasetH *src);
void fl_run_close(fl_run *r);

const fl_model *fl_run_model(const fl_run *r);
const fl_warp_stats *fl_run_stats(const fl_run *r);
/* Metres per unit of the working CRS. */
double fl_run_metres_per_unit(const fl_run *r);

/* How the geometries of one source layer are reprojected. */
typedef struct fl_run_layer {
    OGRSpatialReferenceH srs; /* output CRS (NULL for no geometry) */
    OGRCoordinateTransformationH to_work, to_out;
} fl_run_layer;

/* Prepares l for layer (of dataset ds; is_source: one of the run's
 * sources). Returns 0 after a CPLError. Release with fl_run_layer_clear. */
int fl_run_layer_prepare(fl_run *r, GDALDatasetH ds, OGRLayerH layer, int is_source,
                         fl_run_layer *l);
void fl_run_layer_clear(fl_run_layer *l);

/* Warps g (consumed) as fl_warp_dataset would write it; NULL when out of
 * memory. Not thread-safe for one run. */
OGRGeometryH fl_run_warp(fl_run *r, const fl_run_layer *l, OGRGeometryH g);

/* The CRS of the display layers and the transformation into it from the
 * working CRS (*ct NULL when none). Release with OSRRelease. */
OGRSpatialReferenceH fl_run_display_srs(const fl_run *r, OGRCoordinateTransformationH *ct);

#endif /* FL_RUN_H */
