/*
 * feature_batch.c: a run's features warped in batches on every thread.
 * Features are read into a batch, their geometries warped together on
 * GDAL_NUM_THREADS threads (the model is read-only, each thread has its
 * own scratch), then measured and written in the order read, so the
 * output is the same whatever the number of threads.
 */
#include "fl_parallel.h"
#include "fl_run_internal.h"

#include <cpl_conv.h>
#include <cpl_error.h>

#include <string.h>

/* Before the warp: made linear, counted when invalid, into the working
 * CRS. Returns the geometry (consumed g) and sets *warp when it is to be
 * warped (not empty, transformed), and *before to a copy for the report. */
static OGRGeometryH before_warp(run *r, const layer_job *job, OGRGeometryH g, int *warp,
                                OGRGeometryH *before)
{
    *warp = 0;
    *before = NULL;
    if (!g || OGR_G_IsEmpty(g))
        return g;
    g = fl_run_linear(g);
    const OGRwkbGeometryType t = wkbFlatten(OGR_G_GetGeometryType(g));
    if (t == wkbPolygon || t == wkbMultiPolygon) {
        CPLPushErrorHandler(CPLQuietErrorHandler); /* GEOS says where; we count */
        r->stats.n_invalid += !OGR_G_IsValid(g);
        CPLPopErrorHandler();
    }
    if (job->to_work && OGR_G_Transform(g, job->to_work) != OGRERR_NONE) {
        r->n_unprojected++; /* written as it is */
        return g;
    }
    *warp = 1;
    *before = r->quality ? OGR_G_Clone(g) : NULL;
    return g;
}

/* After the warp: measured for the report, back into the output CRS.
 * Returns g, or NULL (g destroyed) after a CPLError. */
static OGRGeometryH after_warp(run *r, const layer_job *job, OGRGeometryH g,
                               OGRGeometryH before, long long fid)
{
    if (before) {
        /* its role in the report: route, a kept roundabout, or a feature */
        const int ring = job->src == r->route_layer ? -1 : fl_run_kept_ring_of(r, job, fid);
        const int role = job->src == r->route_layer ? FL_QUALITY_ROUTE
                         : ring >= 0                ? FL_QUALITY_KEPT
                                                    : FL_QUALITY_FEATURE;
        const int ok = fl_quality_add(r->quality, before, g, role, ring,
                                      OGR_L_GetName(job->dst), fid);
        OGR_G_DestroyGeometry(before);
        if (!ok) {
            OGR_G_DestroyGeometry(g);
            return NULL;
        }
    }
    if (job->to_out && OGR_G_Transform(g, job->to_out) != OGRERR_NONE)
        r->n_unprojected++;
    return g;
}

/* Reprojects, warps and reprojects back one geometry (consumed), on the
 * calling thread. */
OGRGeometryH fl_run_warp_geometry(run *r, const layer_job *job, OGRGeometryH g,
                                  long long fid)
{
    int warp;
    OGRGeometryH before;
    g = before_warp(r, job, g, &warp, &before);
    if (!warp)
        return g;
    if (!fl_geom_warp(&r->warper, g)) {
        OGR_G_DestroyGeometry(g);
        OGR_G_DestroyGeometry(before);
        CPLError(CE_Failure, CPLE_OutOfMemory, "out of memory while warping");
        return NULL;
    }
    return after_warp(r, job, g, before, fid);
}

#define MAX_GEOM_FIELDS 16

/* Features are read into a batch, their geometries warped together on
 * every thread (the model is read-only, each thread has its own scratch),
 * then measured and written in the order read. A batch holds at most
 * FL_BATCH_FEATURES features or about FL_BATCH_VERTICES vertices, so
 * memory does not grow with the data. */
#define FL_BATCH_FEATURES 4096
#define FL_BATCH_VERTICES 262144
/* While the model is set up, the reading thread reads on into at most
 * this many batches (the set-up, not the reading, is what takes long:
 * Munich's extract is 4 batches). */
#define FL_READ_AHEAD 4

typedef struct pending_geom {
    OGRGeometryH g;      /* working CRS when warp, else as it is */
    OGRGeometryH before; /* for the report, or NULL */
    int warp;            /* 1: to be warped */
    int failed;          /* out of memory while warping */
} pending_geom;

typedef struct pending_feature {
    layer_job *job;
    OGRFeatureH out;     /* attributes and FID set, geometries to come */
    long long fid;       /* the source FID */
    double fraction;     /* how much of its dataset was read with it */
    size_t first;        /* its geometries: geoms[first .. first + n) */
    int n;
} pending_feature;

struct batch {
    pending_feature *features;
    size_t n_features, cap_features;
    pending_geom *geoms;
    size_t n_geoms, cap_geoms;
    size_t n_vertices;
    fl_geom_warper *warpers; /* the run's, one per thread */
};

static void drop_batch(struct batch *b)
{
    for (size_t i = 0; i < b->n_geoms; i++) {
        OGR_G_DestroyGeometry(b->geoms[i].g);
        OGR_G_DestroyGeometry(b->geoms[i].before);
    }
    for (size_t i = 0; i < b->n_features; i++)
        OGR_F_Destroy(b->features[i].out);
    b->n_geoms = b->n_features = b->n_vertices = 0;
}

/* Waits until the batch in flight is warped. */
static void land(run *r)
{
    if (r->task) {
        fl_parallel_finish(r->task);
        r->task = NULL;
    }
}

static void free_one(struct batch **b)
{
    if (*b) {
        drop_batch(*b);
        CPLFree((*b)->features);
        CPLFree((*b)->geoms);
        CPLFree(*b);
        *b = NULL;
    }
}

void fl_run_free_batch(run *r)
{
    land(r);
    free_one(&r->batch);
    free_one(&r->flight);
    for (size_t k = 0; k < r->n_ahead; k++)
        free_one(&r->ahead[k]);
    CPLFree(r->ahead);
    r->ahead = NULL;
    r->n_ahead = 0;
    for (int i = 0; i < r->n_warpers; i++)
        fl_geom_warper_clear(&r->warpers[i]);
    CPLFree(r->warpers);
    r->warpers = NULL;
    r->n_warpers = 0;
}

static size_t vertex_count(OGRGeometryH g)
{
    const int parts = OGR_G_GetGeometryCount(g);
    if (parts == 0)
        return (size_t)OGR_G_GetPointCount(g);
    size_t n = 0;
    for (int i = 0; i < parts; i++)
        n += vertex_count(OGR_G_GetGeometryRef(g, i));
    return n;
}

/* The warp of one batch reads its geometries and the threads' warpers
 * only, nothing the reading and writing thread touches meanwhile. */
static void warp_pending(void *ctx, size_t i, int thread)
{
    struct batch *b = ctx;
    pending_geom *pg = &b->geoms[i];
    if (pg->warp && !fl_geom_warp(&b->warpers[thread], pg->g))
        pg->failed = 1;
}

/* Writes a feature with its source's FID. Where the output refuses that
 * FID (an OpenFileGDB table numbers from 1, a Shapefile or GeoJSON source
 * from 0), the feature is written with a new one, and so are the rest of
 * its layer, with a warning once: as ogr2ogr without -preserve_fid. */
static int write_feature(layer_job *job, OGRFeatureH out, long long src_fid)
{
    if (job->new_fids)
        OGR_F_SetFID(out, OGRNullFID);
    if (OGR_L_CreateFeature(job->dst, out) == OGRERR_NONE)
        return 1;
    if (job->new_fids || OGR_F_GetFID(out) == OGRNullFID)
        return 0;
    char *why = CPLStrdup(CPLGetLastErrorMsg());
    OGR_F_SetFID(out, OGRNullFID);
    const int ok = OGR_L_CreateFeature(job->dst, out) == OGRERR_NONE;
    if (ok) {
        job->new_fids = 1;
        CPLError(CE_Warning, CPLE_AppDefined,
                 "layer '%s': the output did not take feature %lld's id (%s); "
                 "its features get new ids from there on",
                 OGR_L_GetName(job->src), src_fid, why);
    } else {
        CPLError(CE_Failure, CPLE_AppDefined, "%s", why); /* the first reason */
    }
    CPLFree(why);
    return ok;
}

/* Measures and writes a warped batch in the order read, and empties it. */
static int write_batch(run *r, struct batch *b)
{
    int ok = 1;
    size_t done = 0;
    for (; done < b->n_features && ok; done++) {
        pending_feature *pf = &b->features[done];
        for (int k = 0; k < pf->n; k++) {
            pending_geom *pg = &b->geoms[pf->first + (size_t)k];
            OGRGeometryH g = pg->g;
            pg->g = NULL;
            if (pg->failed) {
                OGR_G_DestroyGeometry(g);
                CPLError(CE_Failure, CPLE_OutOfMemory, "out of memory while warping");
                ok = 0;
                break;
            }
            if (pg->warp) {
                g = after_warp(r, pf->job, g, pg->before, pf->fid);
                pg->before = NULL;
                if (!g) {
                    ok = 0;
                    break;
                }
            }
            OGR_F_SetGeomFieldDirectly(pf->out, k, g);
        }
        if (ok && !write_feature(pf->job, pf->out, pf->fid)) {
            CPLError(CE_Failure, CPLE_AppDefined, "cannot write feature %lld of layer '%s': %s",
                     pf->fid, OGR_L_GetName(pf->job->dst), fl_last_error());
            ok = 0;
        }
        r->stats.n_features++;
        if (ok && r->in_transaction && r->stats.n_features % FL_TRANSACTION_SIZE == 0)
            ok = fl_run_commit_group(r, 1);
        if (ok && (r->stats.n_features & 255) == 0)
            ok = fl_run_progress(r, pf->fraction);
    }
    drop_batch(b);
    return ok;
}

/* The batch read is full (or the source at its end): it goes to the
 * warp, and the one warped before it is written meanwhile. With more than
 * one thread the warp runs on threads of its own while this thread writes
 * and reads on, as ogr2ogr would; with one, it runs here. */
static int pipeline_batch(run *r, int last)
{
    land(r);
    struct batch *full = r->batch;
    r->batch = r->flight; /* warped, or empty */
    r->flight = full;
    if (full->n_geoms > 0) {
        full->warpers = r->warpers;
        if (r->pipelined)
            r->task = fl_parallel_start(full->n_geoms, r->n_warpers - 1, warp_pending, full);
        if (!r->task) /* one thread, or no memory for a task: warper 0 */
            fl_parallel_for_each_thread(full->n_geoms, 1, warp_pending, full);
    }
    int ok = write_batch(r, r->batch);
    if (!r->task || last) {
        land(r);
        ok = ok && write_batch(r, r->flight);
    }
    return ok;
}

/* The batches held while the model was set up, then the one read last,
 * through the pipeline in the order read, once the model is ready. What a
 * failure leaves held, fl_run_drop_batch drops. */
static int send_held(run *r, int last)
{
    if (!fl_run_await_model(r))
        return 0;
    r->ahead[r->n_ahead++] = r->batch; /* room for it: FL_READ_AHEAD + 1 */
    r->batch = NULL;
    for (size_t k = 0; k < r->n_ahead; k++) {
        free_one(&r->batch); /* emptied by the pipeline: one too many now */
        r->batch = r->ahead[k];
        r->ahead[k] = NULL;
        if (!pipeline_batch(r, last && k + 1 == r->n_ahead))
            return 0;
    }
    r->n_ahead = 0;
    return 1;
}

/* The batch read is full (or the source at its end): it goes to the warp,
 * or is held while the model is still being set up. */
static int send_batch(run *r, int last)
{
    if (!r->prepare_pending)
        return pipeline_batch(r, last);
    if (!last && r->n_ahead < FL_READ_AHEAD) {
        r->ahead[r->n_ahead++] = r->batch;
        r->batch = CPLCalloc(1, sizeof *r->batch);
        return 1;
    }
    return send_held(r, last);
}

int fl_run_flush_batch(run *r)
{
    if (!r->batch)
        return 1;
    return send_batch(r, 1);
}

int fl_run_queue_feature(run *r, void *ctx, OGRLayerH layer, OGRFeatureH f)
{
    (void)ctx;
    layer_job *job = NULL;
    for (size_t i = 0; i < r->n_jobs && !job; i++)
        if (r->jobs[i].src == layer)
            job = &r->jobs[i];
    if (!job)
        return 1;
    struct batch *b = r->batch;
    int n_geom = OGR_F_GetGeomFieldCount(f);
    n_geom = n_geom > MAX_GEOM_FIELDS ? MAX_GEOM_FIELDS : n_geom;
    const int kept = n_geom < job->n_geom ? n_geom : job->n_geom;
    if (b->n_features == b->cap_features) {
        b->cap_features = b->cap_features ? 2 * b->cap_features : 256;
        b->features = CPLRealloc(b->features, b->cap_features * sizeof *b->features);
    }
    if (b->n_geoms + (size_t)kept > b->cap_geoms) {
        while (b->n_geoms + (size_t)kept > b->cap_geoms)
            b->cap_geoms = b->cap_geoms ? 2 * b->cap_geoms : 256;
        b->geoms = CPLRealloc(b->geoms, b->cap_geoms * sizeof *b->geoms);
    }
    /* the geometries out first: the attributes are copied without them */
    OGRGeometryH geoms[MAX_GEOM_FIELDS];
    for (int i = 0; i < n_geom; i++)
        geoms[i] = OGR_F_StealGeometryEx(f, i);
    for (int i = kept; i < n_geom; i++)
        OGR_G_DestroyGeometry(geoms[i]);
    pending_feature *pf = &b->features[b->n_features++];
    pf->job = job;
    pf->fid = (long long)OGR_F_GetFID(f);
    pf->fraction = r->fraction;
    pf->first = b->n_geoms;
    pf->n = kept;
    pf->out = OGR_F_Create(OGR_L_GetLayerDefn(job->dst));
    OGR_F_SetFromWithMap(pf->out, f, TRUE, job->field_map);
    if (job->fid_field < 0)
        OGR_F_SetFID(pf->out, OGR_F_GetFID(f));
    else if (OGR_F_IsFieldSetAndNotNull(f, job->fid_field))
        OGR_F_SetFID(pf->out, OGR_F_GetFieldAsInteger64(f, job->fid_field));
    else
        OGR_F_SetFID(pf->out, OGRNullFID);
    for (int i = 0; i < kept; i++) {
        pending_geom *pg = &b->geoms[b->n_geoms++];
        pg->failed = 0;
        pg->g = before_warp(r, job, geoms[i], &pg->warp, &pg->before);
        if (pg->warp)
            b->n_vertices += vertex_count(pg->g);
    }
    /* while the model is set up, its progress (and a stop) */
    if (r->prepare_pending && (b->n_features & 255) == 0 && !fl_run_progress(r, 0.0))
        return 0;
    if (b->n_features >= FL_BATCH_FEATURES || b->n_vertices >= FL_BATCH_VERTICES)
        return send_batch(r, 0);
    return 1;
}


void fl_run_drop_batch(run *r)
{
    land(r);
    if (r->batch)
        drop_batch(r->batch);
    if (r->flight)
        drop_batch(r->flight);
    for (size_t k = 0; k < r->n_ahead; k++)
        free_one(&r->ahead[k]);
    r->n_ahead = 0;
}

void fl_run_start_batch(run *r)
{
    if (r->batch)
        return;
    r->batch = CPLCalloc(1, sizeof *r->batch);
    r->flight = CPLCalloc(1, sizeof *r->flight);
    r->ahead = CPLCalloc(FL_READ_AHEAD + 1, sizeof *r->ahead);
    /* more than one thread: that many warp in the background, and this
     * one (warper 0) joins them once it has read the next batch */
    const int threads = fl_parallel_threads(r->n_threads);
    r->pipelined = threads > 1;
    r->n_warpers = r->pipelined ? threads + 1 : 1;
    r->warpers = CPLCalloc((size_t)r->n_warpers, sizeof *r->warpers);
    for (int i = 0; i < r->n_warpers; i++)
        fl_geom_warper_init(&r->warpers[i], r->model, r->tolerance);
}
