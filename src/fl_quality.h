/*
 * fl_quality.h: measuring what a warp did to a map, with GEOS (quality.c).
 * Not installed. The measures are defined in docs/quality.md.
 */
#ifndef FL_QUALITY_H
#define FL_QUALITY_H

#include "focusline.h"
#include "focusline_ogr.h"

#include <ogr_api.h>

typedef struct fl_quality fl_quality;

/* A quality accumulator for a model (the caller keeps it) with route
 * half-widths w0, w1 and the densify tolerance of the output (0: none):
 * new crossings and invalid polygons of parts closer than it before are
 * counted apart as well. The fold grids are warped on n_threads threads
 * (0: one per core). NULL after a CPLError. Release with
 * fl_quality_free. */
fl_quality *fl_quality_new(const fl_model *model, double w0, double w1,
                           double tolerance, int n_threads);

/* Releases q. Accepts NULL. */
void fl_quality_free(fl_quality *q);

/* Adds a route line (working CRS, linear; the caller keeps it): distances
 * to the route are measured to all route lines added. Returns 0 after a
 * CPLError. */
int fl_quality_add_route(fl_quality *q, OGRGeometryH route);

/* What a feature is to the report. */
enum {
    FL_QUALITY_FEATURE = 0, /* an ordinary feature */
    FL_QUALITY_ROUTE = 1,   /* the route: left out of the corridor and shape
                             * measures */
    FL_QUALITY_KEPT = 2     /* a roundabout kept with the route: route
                             * information, left out of the corridor measure;
                             * its roundness is measured */
};

/* Adds one feature's geometry before and after the warp (working CRS,
 * linear; the caller keeps both); role is an FL_QUALITY_* value, ring the
 * kept roundabout (0, 1, ...) the feature is all or part of, for
 * FL_QUALITY_KEPT. Returns 0 after a CPLError. */
int fl_quality_add(fl_quality *q, OGRGeometryH before, OGRGeometryH after,
                   int role, int ring, const char *layer, long long fid);

/* Computes what needs everything (folds, crossings, junctions) and fills
 * the counts of *stats, reporting its progress to progress (NULL: none)
 * from 0 to 1 on this thread. Returns 0 after a CPLError, or when
 * progress returned FALSE (which says why). */
int fl_quality_finish(fl_quality *q, fl_warp_stats *stats, GDALProgressFunc progress,
                      void *progress_data);

/* Writes the report as JSON to path (after fl_quality_finish); messages
 * name it shown (the name the user gave). 0 after a CPLError. */
int fl_quality_write_json(const fl_quality *q, const char *path, const char *shown,
                          const fl_warp_stats *stats);

/* Number of corridor intrusions and fold cells recorded, and their
 * locations (working CRS), for the conflicts layer. */
size_t fl_quality_intrusion_count(const fl_quality *q);
void fl_quality_intrusion(const fl_quality *q, size_t i, double *x, double *y,
                          double *d_before, double *d_after, double *moved,
                          const char **layer, long long *fid);
size_t fl_quality_fold_count(const fl_quality *q);
void fl_quality_fold(const fl_quality *q, size_t i, double *x, double *y);
/* The new crossings recorded: a point where the pair meets after the warp
 * (NaN when GEOS gives none), the two lines' layers (q's strings) and fids,
 * and their distance before (-1 when unknown). */
size_t fl_quality_crossing_count(const fl_quality *q);
void fl_quality_crossing(const fl_quality *q, size_t i, double *x, double *y,
                         const char **layer_a, long long *fid_a, const char **layer_b,
                         long long *fid_b, double *d_before);
/* The polygons made invalid recorded: where GEOS finds the warped polygon
 * invalid (NaN when it gives no location), its layer and fid, and GEOS's
 * reason (q's strings). */
size_t fl_quality_invalid_count(const fl_quality *q);
void fl_quality_invalid(const fl_quality *q, size_t i, double *x, double *y,
                        const char **layer, long long *fid, const char **reason);

/* The widened route symbol: the route buffered by w1, as an OGR polygon
 * (the caller's, release with OGR_G_DestroyGeometry), or NULL. */
OGRGeometryH fl_quality_corridor(const fl_quality *q);

#endif /* FL_QUALITY_H */
