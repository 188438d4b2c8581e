/*
 * roundabout_scan.c: the roundabouts that the route runs along, found in
 * the route's dataset and in the sources before the warp (roundabout.c
 * decides what is one). The rest of each ring becomes a kept line of the
 * model; its features are route information for the report.
 */
#include "fl_internal.h"
#include "fl_roundabout.h"
#include "fl_run_internal.h"
#include "fl_srs.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>

#include <math.h>
#include <string.h>

/* A layer's vertices read into the working CRS: a reusable buffer and the
 * transformation of the layer last seen. */
typedef struct work_reader {
    GDALDatasetH ds;
    OGRLayerH layer;
    OGRCoordinateTransformationH to_work;
    double *x, *y;
    size_t cap;
} work_reader;

/* Follows a change of layer (its transformation to the working CRS); 0
 * after a CPLError. */
static int follow_layer(run *r, work_reader *w, OGRLayerH layer)
{
    if (layer == w->layer)
        return 1;
    OCTDestroyCoordinateTransformation(w->to_work);
    w->to_work = NULL;
    w->layer = layer;
    OGRSpatialReferenceH srs = fl_run_layer_srs(r, layer, w->ds, 1);
    const int ok = srs && fl_srs_transform(srs, r->work, &w->to_work);
    fl_srs_release(srs);
    return ok;
}

/* The n vertices of g (no parts) in w->x, w->y, working CRS; 0 when they
 * are out of its reach. */
static int read_work(work_reader *w, OGRGeometryH g, int n)
{
    if ((size_t)n > w->cap) {
        w->cap = (size_t)n;
        w->x = CPLRealloc(w->x, w->cap * sizeof *w->x);
        w->y = CPLRealloc(w->y, w->cap * sizeof *w->y);
    }
    for (int i = 0; i < n; i++) {
        w->x[i] = OGR_G_GetX(g, i);
        w->y[i] = OGR_G_GetY(g, i);
    }
    return !w->to_work || OCTTransform(w->to_work, n, w->x, w->y, NULL);
}

/* Roundabouts: closed line strings of the sources that the route runs
 * along (roundabout.c decides); the rest of each ring becomes a kept line
 * of the model, and the ring's feature is route information for the
 * report. */
typedef struct ring_piece_of {
    const char *ds;
    char *layer;
    long long fid;
} ring_piece_of;

typedef struct ring_scan {
    work_reader w;
    int failed;
    /* open line strings that may close a ring with others */
    fl_ring_piece *pieces;
    ring_piece_of *piece_of;
    size_t n_pieces, cap_pieces;
} ring_scan;

/* Whether a layer can hold a roundabout's closed line string. */
static int may_hold_rings(GDALDatasetH ds, OGRLayerH l)
{
    const OGRwkbGeometryType t = wkbFlatten(OGR_GT_GetLinear(OGR_L_GetGeomType(l)));
    if (t == wkbLineString || t == wkbUnknown)
        return 1;
    /* OSM's other_relations (collections) hold no roundabout ways */
    GDALDriverH drv = GDALGetDatasetDriver(ds);
    return t == wkbGeometryCollection &&
           !(drv && EQUAL(GDALGetDriverShortName(drv), "OSM"));
}

static void add_kept_run(void *ctx, const double *x, const double *y, size_t n)
{
    fl_foci_add_kept(ctx, x, y, n);
}

/* The ring (x, y)[0..n), closed, made of the features of[0..n_of): kept
 * when it is a roundabout the route runs along (its runs off the route
 * become kept lines), once however often it is read (the route's dataset
 * and a source, pieces read twice); every feature of it is recorded. */
static void consider_ring(run *r, const double *x, const double *y, size_t n,
                          const ring_piece_of *of, int n_of)
{
    double perimeter = 0.0;
    for (size_t i = 1; i < n; i++)
        perimeter += hypot(x[i] - x[i - 1], y[i] - y[i - 1]);
    const double key[4] = {(double)n, x[0], y[0], perimeter};
    int ring = -1;
    for (size_t i = 0; i < r->n_rings && ring < 0; i++)
        if (memcmp(r->rings[i].key, key, sizeof key) == 0)
            ring = r->rings[i].ring;
    if (ring < 0 && fl_roundabout_runs(x, y, n, &r->foci, r->w_old, r->w_new,
                                       add_kept_run, &r->foci)) {
        ring = r->n_ring_ids++;
        if (r->o->blend == FL_BLEND_FLOW) /* the paper's blend has no legs */
            fl_foci_add_round(&r->foci, x, y, n);
        if (r->o->roundabouts == 2 && r->o->blend == FL_BLEND_FLOW)
            fl_foci_add_ring(&r->foci, x, y, n); /* the paper's blend enlarges none */
    }
    if (ring < 0)
        return;
    for (int k = 0; k < n_of; k++) {
        r->rings = CPLRealloc(r->rings, (r->n_rings + 1) * sizeof *r->rings);
        struct kept_ring *kr = &r->rings[r->n_rings++];
        kr->ds = of[k].ds;
        kr->layer = CPLStrdup(of[k].layer);
        kr->fid = of[k].fid;
        kr->ring = ring;
        memcpy(kr->key, key, sizeof key);
    }
}

static void assembled_ring(void *ctx, const double *x, const double *y, size_t n,
                           const size_t *pieces, int n_pieces)
{
    void **args = ctx;
    run *r = args[0];
    const ring_scan *s = args[1];
    ring_piece_of of[3];
    for (int k = 0; k < n_pieces; k++)
        of[k] = s->piece_of[pieces[k]];
    consider_ring(r, x, y, n, of, n_pieces);
}

static int scan_ring(run *r, void *ctx, OGRLayerH layer, OGRFeatureH f)
{
    ring_scan *s = ctx;
    OGRGeometryH g = OGR_F_GetGeometryRef(f);
    if (!g || wkbFlatten(OGR_G_GetGeometryType(g)) != wkbLineString)
        return 1;
    const int n = OGR_G_GetPointCount(g);
    if (n < 2)
        return 1;
    const int closed = OGR_G_GetX(g, 0) == OGR_G_GetX(g, n - 1) &&
                       OGR_G_GetY(g, 0) == OGR_G_GetY(g, n - 1);
    if (closed && n < 4)
        return 1;
    if (!follow_layer(r, &s->w, layer)) {
        s->failed = 1;
        return 0;
    }
    if (!read_work(&s->w, g, n))
        return 1; /* not in the working CRS's reach: no roundabout of ours */
    const double *x = s->w.x, *y = s->w.y;
    const char *ds_name = GDALGetDescription(s->w.ds);
    const long long fid = (long long)OGR_F_GetFID(f);
    if (!closed) {
        /* a piece: kept for the assembly when both its ends are near the
         * route and it is short enough for a roundabout's ring */
        double len = 0.0;
        for (int i = 1; i < n; i++)
            len += hypot(x[i] - x[i - 1], y[i] - y[i - 1]);
        const double reach = 2.0 * r->w_new;
        if (len > FL_RING_MAX_TURN * r->w_new ||
            fl_foci_route_distance(&r->foci, x[0], y[0]) > reach ||
            fl_foci_route_distance(&r->foci, x[n - 1], y[n - 1]) > reach)
            return 1;
        if (s->n_pieces == s->cap_pieces) {
            s->cap_pieces = s->cap_pieces ? 2 * s->cap_pieces : 64;
            s->pieces = CPLRealloc(s->pieces, s->cap_pieces * sizeof *s->pieces);
            s->piece_of = CPLRealloc(s->piece_of, s->cap_pieces * sizeof *s->piece_of);
        }
        fl_ring_piece *p = &s->pieces[s->n_pieces];
        p->n = (size_t)n;
        p->x = CPLMalloc((size_t)n * sizeof *p->x);
        p->y = CPLMalloc((size_t)n * sizeof *p->y);
        memcpy(p->x, x, (size_t)n * sizeof *p->x);
        memcpy(p->y, y, (size_t)n * sizeof *p->y);
        s->piece_of[s->n_pieces++] =
            (ring_piece_of){ds_name, CPLStrdup(OGR_L_GetName(layer)), fid};
        return 1;
    }
    const ring_piece_of of = {ds_name, (char *)OGR_L_GetName(layer), fid};
    consider_ring(r, x, y, (size_t)n, &of, 1);
    return 1;
}

static int scan_layer_rings(run *r, void *ctx, OGRLayerH layer, OGRFeatureH f)
{
    ring_scan *s = ctx;
    return !may_hold_rings(s->w.ds, layer) || scan_ring(r, ctx, layer, f);
}

/* The islands of the roundabouts to enlarge: which of them hold anything
 * (a vertex or a segment of any feature farther than W0/2 inside the
 * ring). */
typedef struct island_scan {
    work_reader w;
    int failed;
    size_t n;
    fl_ring *ring;
    double *reach;          /* the island's radius */
    unsigned char *holds;
} island_scan;

/* Marks the islands that the points or line g (no parts) reaches. */
static void island_part(island_scan *s, OGRGeometryH g)
{
    const int n = OGR_G_GetPointCount(g);
    if (n < 1 || !read_work(&s->w, g, n))
        return;
    const double *x = s->w.x, *y = s->w.y;
    for (size_t k = 0; k < s->n; k++)
        for (int i = 0; i < n && !s->holds[k]; i++) {
            const int a = i > 0 ? i - 1 : 0; /* a point alone: its distance */
            s->holds[k] = fl_segment_distance(s->ring[k].cx, s->ring[k].cy, x[a], y[a],
                                              x[i], y[i]) < s->reach[k];
        }
}

static void island_geometry(island_scan *s, OGRGeometryH g)
{
    const int parts = OGR_G_GetGeometryCount(g);
    if (parts == 0) {
        island_part(s, g);
        return;
    }
    for (int i = 0; i < parts; i++)
        island_geometry(s, OGR_G_GetGeometryRef(g, i));
}

static int scan_island(run *r, void *ctx, OGRLayerH layer, OGRFeatureH f)
{
    island_scan *s = ctx;
    OGRGeometryH g = OGR_F_GetGeometryRef(f);
    if (!g)
        return 1;
    if (!follow_layer(r, &s->w, layer)) {
        s->failed = 1;
        return 0;
    }
    island_geometry(s, g);
    return 1;
}

/* Keeps in r->foci.rings only the roundabouts whose island holds
 * something: enlarging an empty one changes the map for nothing. Reads
 * the sources once more. */
static int keep_rings_with_islands(run *r, int n_src, GDALDatasetH *src)
{
    island_scan s = {0};
    s.n = r->foci.n_rings;
    s.ring = CPLCalloc(s.n, sizeof *s.ring);
    s.reach = CPLCalloc(s.n, sizeof *s.reach);
    s.holds = CPLCalloc(s.n, 1);
    for (size_t k = 0; k < s.n; k++) {
        const fl_foci_line *l = &r->foci.rings[k];
        if (!fl_ring_circle(l->x, l->y, l->n, &s.ring[k]))
            s.holds[k] = 1; /* no circle: the model says so */
        s.reach[k] = s.ring[k].r_lo - 0.5 * r->w_old;
    }
    int ok = 1;
    for (int i = 0; i < n_src && ok; i++) {
        s.w.ds = src[i];
        s.w.layer = NULL;
        ok = fl_run_for_each_feature(r, s.w.ds, NULL, scan_island, &s);
        OCTDestroyCoordinateTransformation(s.w.to_work);
        s.w.to_work = NULL;
        ok = ok && !s.failed;
        /* the warp reads the sources again from their start */
        GDALDatasetResetReading(s.w.ds);
        for (int k = 0; k < GDALDatasetGetLayerCount(s.w.ds); k++)
            OGR_L_ResetReading(GDALDatasetGetLayer(s.w.ds, k));
    }
    size_t kept = 0;
    for (size_t k = 0; k < s.n; k++) {
        if (s.holds[k]) {
            r->foci.rings[kept++] = r->foci.rings[k];
        } else {
            CPLFree(r->foci.rings[k].x);
            CPLFree(r->foci.rings[k].y);
        }
    }
    r->foci.n_rings = kept;
    CPLFree(s.ring);
    CPLFree(s.reach);
    CPLFree(s.holds);
    CPLFree(s.w.x);
    CPLFree(s.w.y);
    return ok;
}

/* Looks in the route's dataset first, so that warping a few layers of a
 * map finds the same roundabouts as warping all of it, then in the sources
 * (a route of its own, the streets in a source). */
int fl_run_find_roundabouts(run *r, int n_src, GDALDatasetH *src)
{
    ring_scan s = {0};
    int ok = 1;
    for (int i = -1; i < n_src && ok; i++) {
        s.w.ds = i < 0 ? r->route_ds : src[i];
        if (!s.w.ds || (i >= 0 && r->route_ds &&
                      strcmp(GDALGetDescription(s.w.ds), GDALGetDescription(r->route_ds)) == 0))
            continue; /* read once */
        s.w.layer = NULL;
        if (GDALDatasetTestCapability(s.w.ds, ODsCRandomLayerRead)) {
            /* read in dataset order (OSM), all layers of interest: one
             * limited to some layers would stop the driver from keeping
             * what the next, full read needs for its relations */
            ok = fl_run_for_each_feature(r, s.w.ds, NULL, scan_layer_rings, &s);
        } else {
            for (int k = 0; k < GDALDatasetGetLayerCount(s.w.ds) && ok; k++) {
                OGRLayerH l = GDALDatasetGetLayer(s.w.ds, k);
                if (may_hold_rings(s.w.ds, l))
                    ok = fl_run_for_each_feature(r, s.w.ds, l, scan_ring, &s);
            }
        }
        OCTDestroyCoordinateTransformation(s.w.to_work);
        s.w.to_work = NULL;
        ok = ok && !s.failed;
    }
    /* rings drawn as two or three ways */
    void *args[2] = {r, &s};
    if (ok && !fl_ring_assemble(s.pieces, s.n_pieces, FL_RING_MAX_TURN * r->w_new,
                                assembled_ring, args)) {
        CPLError(CE_Failure, CPLE_OutOfMemory, "out of memory while looking for roundabouts");
        ok = 0;
    }
    for (size_t i = 0; i < s.n_pieces; i++) {
        CPLFree(s.pieces[i].x);
        CPLFree(s.pieces[i].y);
        CPLFree(s.piece_of[i].layer);
    }
    CPLFree(s.pieces);
    CPLFree(s.piece_of);
    CPLFree(s.w.x);
    CPLFree(s.w.y);
    if (ok && r->foci.n_rings)
        ok = keep_rings_with_islands(r, n_src, src);
    return ok;
}

/* The kept roundabout that feature fid of a source layer belongs to (found
 * in it, or in the same layer of the same dataset opened as the route's),
 * or -1. */
int fl_run_kept_ring_of(const run *r, const layer_job *job, long long fid)
{
    for (size_t i = 0; i < r->n_rings; i++)
        if (r->rings[i].fid == fid && strcmp(r->rings[i].ds, job->ds) == 0 &&
            strcmp(r->rings[i].layer, OGR_L_GetName(job->src)) == 0)
            return r->rings[i].ring;
    return -1;
}

