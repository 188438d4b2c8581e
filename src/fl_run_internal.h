/*
 * fl_run_internal.h: what one run of fl_warp_dataset holds, shared by the
 * files that do its parts: warp_dataset.c (the run), roundabout_scan.c
 * (roundabouts found in the data), feature_batch.c (features warped in
 * batches on every thread). Not installed.
 */
#ifndef FL_RUN_INTERNAL_H
#define FL_RUN_INTERNAL_H

#include "fl_foci.h"
#include "fl_geometry.h"
#include "fl_ogr_internal.h"
#include "fl_output.h"
#include "fl_quality.h"
#include "fl_run.h"

#include <stdatomic.h>

/* One source layer and where it goes. */
typedef struct layer_job {
    OGRLayerH src, dst;
    const char *ds;  /* the source dataset's description */
    int *field_map;  /* source field i -> output field field_map[i] */
    int n_geom;      /* geometry fields written */
    int fid_field;   /* source field holding the output FID, or -1 */
    int new_fids;    /* the output refused a source FID: new ones from then on */
    OGRCoordinateTransformationH to_work, to_out;
} layer_job;

/* Everything one run holds. */
typedef struct fl_run run;
struct fl_run {
    const fl_warp_options *o;
    fl_warp_stats stats;
    GDALDatasetH route_ds;      /* -route, opened here; NULL otherwise */
    GDALDatasetH route_src_ds;  /* the dataset the route layer is in */
    OGRLayerH route_layer;      /* NULL: no route */
    OGRSpatialReferenceH s_srs; /* -s_srs */
    OGRSpatialReferenceH ref;   /* the reference CRS (route's, or first layer's) */
    OGRSpatialReferenceH work;  /* the working CRS */
    double w_old, w_new, damping, tolerance; /* working units */
    fl_foci foci;
    fl_model *model;
    fl_quality *quality;        /* NULL unless a quality report is asked for */
    char *report_tmp;           /* the report, written before the commit */
    fl_geom_warper warper;
    fl_output out;
    layer_job *jobs;
    size_t n_jobs;
    double progress_base, progress_span; /* the share of the current source */
    double fraction;            /* how much of the current dataset is read */
    const char *dest;           /* the destination name */
    long long n_unprojected;
    int usage;
    int in_transaction;         /* a group of features is open on the output */
    struct kept_ring {          /* roundabouts on the route, kept round */
        const char *ds;         /* the dataset's description (the run's) */
        char *layer;            /* layer name (owned) */
        long long fid;
        double key[4];          /* its ring's vertices, first vertex,
                                 * perimeter */
        int ring;               /* the ring it belongs to (pieces of one
                                 * ring share it) */
    } *rings;
    size_t n_rings;
    int n_ring_ids;
    int n_threads;              /* GDAL_NUM_THREADS (0: every core) */
    struct batch *batch;        /* features being read */
    struct batch *flight;       /* features being warped (r->task) */
    struct fl_parallel_task *task; /* the background warp of r->flight */
    int pipelined;              /* warps run in the background */
    fl_geom_warper *warpers;    /* one per thread of the batch warp */
    int n_warpers;
    struct batch **ahead;       /* batches read while the model is set up */
    size_t n_ahead;
    struct fl_parallel_task *prepare_task; /* the model's set-up */
    int prepare_pending;        /* started, not yet awaited */
    atomic_int prepare_done;    /* set by the set-up's thread at its end */
    fl_watch *watch;            /* the set-up's progress, while it runs */
    double setup_share;         /* of the run's progress, the set-up's */
    double reported;            /* the progress reported last */
    int report_again;           /* report it even when it has not moved */
    fl_status prepare_status;
    fl_error prepare_error;
};

#define FL_TRANSACTION_SIZE 100000
/* The flow model's set-up, as a share of a run's progress (on Munich it
 * takes about 60 % of the run, on a generated city of 2 million vertices
 * 85 %, on a route alone all of it). */
#define FL_SETUP_SHARE 0.5


/* warp_dataset.c */
typedef int (*feature_fn)(run *r, void *ctx, OGRLayerH layer, OGRFeatureH f);

/* Calls fn on every feature of layer (every layer when NULL) of ds, in
 * dataset order for formats that need it (OSM .pbf), keeping r->fraction
 * up to date; a read that GDAL reported as failed fails (CPLError). fn may
 * return 0 to stop; returns 0 then. */
int fl_run_for_each_feature(run *r, GDALDatasetH ds, OGRLayerH layer, feature_fn fn,
                            void *ctx);
/* The CRS of a layer (the caller's copy): -s_srs overrides the sources'
 * own and fills in for any input without one; NULL after a CPLError. */
OGRSpatialReferenceH fl_run_layer_srs(run *r, OGRLayerH l, GDALDatasetH ds, int is_source);
/* Reports progress (while the model is set up in the background, the
 * set-up's, whatever fraction says); 0 after a CPLError when the user
 * cancelled. */
int fl_run_progress(run *r, double fraction);
/* Reports progress done (0 to 1 of the whole run); the same. */
int fl_run_progress_at(run *r, double done);
/* Commits the open group of features (and starts the next when again);
 * 0 after a CPLError. */
int fl_run_commit_group(run *r, int again);
/* g made linear (consumed; curves approximated). */
OGRGeometryH fl_run_linear(OGRGeometryH g);
/* What the run does once its model is set up (the route's part of the
 * quality report); 0 after a CPLError. */
int fl_run_model_ready(run *r);

/* roundabout_scan.c */
/* Looks for the roundabouts the route runs along in the route's dataset
 * and the sources, adds the rest of their rings to r->foci as kept lines
 * and records their features in r->rings. 0 after a CPLError. */
int fl_run_find_roundabouts(run *r, int n_src, GDALDatasetH *src);
/* The kept roundabout that feature fid of job's layer belongs to, or -1. */
int fl_run_kept_ring_of(const run *r, const layer_job *job, long long fid);

/* run_prepare.c */
/* Starts fl_model_prepare of r->model on a thread of its own; nothing may
 * read the model until fl_run_await_model. With one thread (or none
 * that can start), sets it up here and awaits it. 0 after a CPLError. */
int fl_run_prepare_start(run *r);
/* Waits for the set-up started (if any, and not yet awaited), reporting
 * its progress meanwhile, then calls fl_run_model_ready; 0 after a
 * CPLError (the set-up's own message, or the progress callback's stop,
 * which cancels the set-up). */
int fl_run_await_model(run *r);
/* Cancels a set-up still running and waits for it (a failed run). */
void fl_run_prepare_stop(run *r);

/* feature_batch.c */
/* Reprojects, warps and reprojects back one geometry (consumed) on the
 * calling thread, measured for the report; NULL after a CPLError. */
OGRGeometryH fl_run_warp_geometry(run *r, const layer_job *job, OGRGeometryH g,
                                  long long fid);
/* Sets up the batch and one warper per thread (once per run). While the
 * model's set-up runs (fl_run_prepare_start), up to FL_READ_AHEAD batches
 * are read and held; then, or at the end of the source, the run awaits
 * the model and warps them. */
void fl_run_start_batch(run *r);
/* A feature_fn: queues f (its attributes copied, its geometries taken) in
 * the run's batch (r->batch, r->warpers set up), warping and writing the
 * batch when it is full. */
int fl_run_queue_feature(run *r, void *ctx, OGRLayerH layer, OGRFeatureH f);
/* Warps the queued features (and waits for those in flight), measures
 * and writes them in the order read. 0 after a CPLError. */
int fl_run_flush_batch(run *r);
/* Forgets what is queued, held or in flight (after a failure), once the
 * background warp has stopped. */
void fl_run_drop_batch(run *r);
/* Releases the batch and the threads' warpers. */
void fl_run_free_batch(run *r);

#endif /* FL_RUN_INTERNAL_H */
