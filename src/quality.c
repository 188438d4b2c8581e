/*
 * quality.c: what a warp did to a map, measured with GEOS (docs/quality.md):
 * corridor intrusions, folds, new crossings, polygons made invalid, and the
 * shape (displacement by distance from the route, junction angles).
 */
#include "fl_quality.h"

#include "fl_geometry.h"
#include "fl_ogr_internal.h"
#include "fl_parallel.h"
#include "fl_roundabout.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <cpl_vsi.h>
#include <geos_c.h>

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define N_BANDS 5
#define MAX_LISTED 100          /* locations listed in the JSON report */
#define MAX_RECORDED 1000000    /* locations kept for the conflicts layer */
#define MAX_GRID_POINTS 4000000 /* the fold grid coarsens beyond this */
#define JUNCTION_ARM 10.0       /* metres along each street from a junction */
#define EPS 1e-6                /* distances within this of w1 are at w1 */
#define FL_PI 3.14159265358979323846

/* An intrusion that moved by less than this share of (w1 - w0) did not
 * move: the map had no room to push it (docs/quality.md). */
#define NOT_MOVED_SHARE 0.01

typedef struct located {
    double x, y, d_before, d_after, moved;
    int layer;
    long long fid;
} located;

/* A new crossing: the two lines (indices into lines), their distance
 * before the warp, and a point where they meet after it. */
typedef struct crossing_rec {
    size_t a, b;
    double gap;
    double x, y;
} crossing_rec;

/* A polygon made invalid: which, where and why (GEOS's reason). */
typedef struct invalid_rec {
    int layer;
    long long fid;
    double x, y;
    char reason[64];
} invalid_rec;

typedef struct line_rec {
    GEOSGeometry *before, *after;
    int layer;
    long long fid;
} line_rec;

typedef struct street_end {
    double x, y;     /* the end, before */
    double before;   /* direction of the first metres, before (radians) */
    double after;    /* the same, after */
} street_end;

typedef struct band {
    long long n;
    double sum, max;
} band;

/* What a fold grid found. */
typedef struct fold_totals {
    long long cells, folds;
    long long confirmed;            /* of the folds, those whose sub-cells
                                     * fold too */
    long long under;                /* of the folds, those within W0/2 of
                                     * the route (when counted) */
    double least, least_x, least_y; /* the smallest ratio of a triangle's
                                     * area after to before, and where */
} fold_totals;

struct fl_quality {
    GEOSContextHandle_t ctx;
    char geos_error[512];
    const fl_model *model;
    int n_threads; /* for the fold grids' warps (0: one per core) */
    double w0, w1, step;
    double frame[4];
    fl_geom_warper warper;     /* warps the route for R' */
    GEOSGeometry **route, **route_after;
    size_t n_route;
    GEOSGeometry *route_all, *route_after_all;
    const GEOSPreparedGeometry *near_before, *near_after;
    char **layers;             /* layer names, indexed by located.layer */
    double *sx, *sy, *wx, *wy; /* sample scratch */
    size_t sample_cap, n_scratch;
    /* corridor */
    long long n_samples, n_band, n_moved_out, n_intrusions, n_intrusions_not_moved;
    located *intrusions;
    size_t n_intrusions_kept, intrusions_cap;
    band bands[N_BANDS];
    /* crossings and polygons */
    line_rec *lines;
    size_t n_lines, lines_cap;
    double tolerance;          /* densify tolerance (0: none) */
    long long n_new_crossings, n_crossings_close;
    crossing_rec *crossings;   /* the first MAX_RECORDED new crossings */
    size_t n_crossings_kept, crossings_cap;
    long long n_polygons, n_valid_before, n_made_invalid, n_invalid_close;
    invalid_rec *invalid;      /* the first MAX_RECORDED polygons made invalid */
    size_t n_invalid_kept, invalid_cap;
    long long n_not_measured;  /* features GEOS could not read */
    /* junctions */
    street_end *ends;
    size_t n_ends, ends_cap;
    long long n_junctions, n_angles;
    double angle_sum, angle_max;
    /* roundabouts kept with the route */
    struct ring_rec {
        double *bx, *by, *ax, *ay; /* its vertices before and after */
        size_t nb, na, capb, capa;
        int *layer;                /* its features */
        long long *fid;
        size_t n_features;
    } *rings;
    size_t n_rings;
    /* folds */
    double grid_step;
    fold_totals coarse;
    located *folds;
    size_t n_folds_kept, folds_cap;
    /* folds on a fine grid near the route */
    double fine_step, fine_reach;
    fold_totals fine;
    located *fine_folds;
    size_t n_fine_kept, fine_cap;
    /* while fl_quality_finish measures: its progress, reported as
     * [lo, hi] of the caller's, and whether the caller said stop */
    GDALProgressFunc progress;
    void *progress_data;
    double progress_lo, progress_hi;
    int stopped;
};

/* ------------------------------------------------------------------ */

static void geos_error(const char *message, void *user)
{
    fl_quality *q = user;
    snprintf(q->geos_error, sizeof q->geos_error, "%s", message);
}

static void *grow(void *array, size_t *cap, size_t need, size_t size)
{
    if (need <= *cap)
        return array;
    size_t want = *cap ? *cap : 64;
    while (want < need)
        want *= 2;
    void *p = CPLRealloc(array, want * size);
    *cap = want;
    return p;
}

static int layer_index(fl_quality *q, const char *name)
{
    const int i = CSLFindString(q->layers, name ? name : "");
    if (i >= 0)
        return i;
    q->layers = CSLAddString(q->layers, name ? name : "");
    return CSLCount(q->layers) - 1;
}

static GEOSGeometry *to_geos(fl_quality *q, OGRGeometryH g)
{
    const size_t size = (size_t)OGR_G_WkbSize(g);
    unsigned char *wkb = CPLMalloc(size);
    OGR_G_ExportToIsoWkb(g, wkbNDR, wkb);
    GEOSWKBReader *reader = GEOSWKBReader_create_r(q->ctx);
    GEOSGeometry *out = GEOSWKBReader_read_r(q->ctx, reader, wkb, size);
    GEOSWKBReader_destroy_r(q->ctx, reader);
    CPLFree(wkb);
    return out; /* NULL for a geometry GEOS rejects (a ring of 2 points) */
}

static OGRGeometryH to_ogr(fl_quality *q, const GEOSGeometry *g)
{
    size_t size = 0;
    GEOSWKBWriter *writer = GEOSWKBWriter_create_r(q->ctx);
    unsigned char *wkb = GEOSWKBWriter_write_r(q->ctx, writer, g, &size);
    GEOSWKBWriter_destroy_r(q->ctx, writer);
    OGRGeometryH out = NULL;
    if (wkb)
        OGR_G_CreateFromWkbEx(wkb, NULL, &out, size);
    GEOSFree_r(q->ctx, wkb);
    return out;
}

fl_quality *fl_quality_new(const fl_model *model, double w0, double w1,
                           double tolerance, int n_threads)
{
    fl_quality *q = CPLCalloc(1, sizeof *q);
    q->ctx = GEOS_init_r();
    GEOSContext_setErrorMessageHandler_r(q->ctx, geos_error, q);
    q->model = model;
    q->n_threads = n_threads;
    q->w0 = w0;
    q->w1 = w1;
    q->tolerance = tolerance > 0.0 ? tolerance : 0.0;
    q->step = w0 / 2.0; /* W0 / 4 */
    fl_model_frame(model, &q->frame[0], &q->frame[1], &q->frame[2], &q->frame[3]);
    fl_geom_warper_init(&q->warper, model, w0 / 100.0);
    return q;
}

void fl_quality_free(fl_quality *q)
{
    if (!q)
        return;
    if (q->near_before)
        GEOSPreparedGeom_destroy_r(q->ctx, q->near_before);
    if (q->near_after)
        GEOSPreparedGeom_destroy_r(q->ctx, q->near_after);
    if (q->route_all)
        GEOSGeom_destroy_r(q->ctx, q->route_all); /* owns the parts */
    else
        for (size_t i = 0; i < q->n_route; i++)
            GEOSGeom_destroy_r(q->ctx, q->route[i]);
    if (q->route_after_all)
        GEOSGeom_destroy_r(q->ctx, q->route_after_all);
    else
        for (size_t i = 0; i < q->n_route; i++)
            GEOSGeom_destroy_r(q->ctx, q->route_after[i]);
    CPLFree(q->route);
    CPLFree(q->route_after);
    for (size_t i = 0; i < q->n_lines; i++) {
        GEOSGeom_destroy_r(q->ctx, q->lines[i].before);
        GEOSGeom_destroy_r(q->ctx, q->lines[i].after);
    }
    CPLFree(q->lines);
    CPLFree(q->intrusions);
    CPLFree(q->folds);
    CPLFree(q->fine_folds);
    CPLFree(q->crossings);
    CPLFree(q->invalid);
    for (size_t i = 0; i < q->n_rings; i++) {
        struct ring_rec *rr = &q->rings[i];
        CPLFree(rr->bx);
        CPLFree(rr->by);
        CPLFree(rr->ax);
        CPLFree(rr->ay);
        CPLFree(rr->layer);
        CPLFree(rr->fid);
    }
    CPLFree(q->rings);
    CPLFree(q->ends);
    CPLFree(q->sx);
    CPLFree(q->sy);
    CPLFree(q->wx);
    CPLFree(q->wy);
    CSLDestroy(q->layers);
    fl_geom_warper_clear(&q->warper);
    GEOS_finish_r(q->ctx);
    CPLFree(q);
}

int fl_quality_add_route(fl_quality *q, OGRGeometryH route)
{
    if (q->route_all) {
        CPLError(CE_Failure, CPLE_AppDefined, "quality report: route added too late");
        return 0;
    }
    OGRGeometryH after = OGR_G_Clone(route);
    fl_geom_warp(&q->warper, after);
    GEOSGeometry *b = to_geos(q, route), *a = to_geos(q, after);
    OGR_G_DestroyGeometry(after);
    if (!b || !a) {
        if (b)
            GEOSGeom_destroy_r(q->ctx, b);
        if (a)
            GEOSGeom_destroy_r(q->ctx, a);
        CPLError(CE_Failure, CPLE_AppDefined, "quality report: GEOS cannot read the route: %s",
                 q->geos_error);
        return 0;
    }
    q->route = CPLRealloc(q->route, (q->n_route + 1) * sizeof *q->route);
    q->route_after = CPLRealloc(q->route_after, (q->n_route + 1) * sizeof *q->route_after);
    q->route[q->n_route] = b;
    q->route_after[q->n_route] = a;
    q->n_route++;
    return 1;
}

/* Prepares the distance queries on first use. */
static int ready(fl_quality *q)
{
    if (q->near_before)
        return 1;
    if (q->n_route == 0)
        return 1;
    q->route_all = GEOSGeom_createCollection_r(q->ctx, GEOS_GEOMETRYCOLLECTION, q->route,
                                               (unsigned)q->n_route);
    q->route_after_all = GEOSGeom_createCollection_r(
        q->ctx, GEOS_GEOMETRYCOLLECTION, q->route_after, (unsigned)q->n_route);
    if (!q->route_all || !q->route_after_all) {
        CPLError(CE_Failure, CPLE_AppDefined, "quality report: %s", q->geos_error);
        return 0;
    }
    q->near_before = GEOSPrepare_r(q->ctx, q->route_all);
    q->near_after = GEOSPrepare_r(q->ctx, q->route_after_all);
    return q->near_before && q->near_after;
}

static double distance_to(fl_quality *q, const GEOSPreparedGeometry *route, double x,
                          double y)
{
    GEOSGeometry *p = GEOSGeom_createPointFromXY_r(q->ctx, x, y);
    double d = INFINITY;
    if (p) {
        GEOSPreparedDistance_r(q->ctx, route, p, &d);
        GEOSGeom_destroy_r(q->ctx, p);
    }
    return d;
}

static int inside_frame(const fl_quality *q, double x, double y)
{
    return x > q->frame[0] && x < q->frame[2] && y > q->frame[1] && y < q->frame[3];
}

static void add_sample(fl_quality *q, double x, double y)
{
    if (q->n_scratch == q->sample_cap) {
        size_t cap = q->sample_cap;
        q->sx = grow(q->sx, &cap, q->n_scratch + 1, sizeof(double));
        cap = q->sample_cap;
        q->sy = grow(q->sy, &cap, q->n_scratch + 1, sizeof(double));
        cap = q->sample_cap;
        q->wx = grow(q->wx, &cap, q->n_scratch + 1, sizeof(double));
        cap = q->sample_cap;
        q->wy = grow(q->wy, &cap, q->n_scratch + 1, sizeof(double));
        q->sample_cap = cap;
    }
    q->sx[q->n_scratch] = x;
    q->sy[q->n_scratch] = y;
    q->n_scratch++;
}

/* Samples of g every step along its lines and rings, and its vertices. */
static void sample(fl_quality *q, OGRGeometryH g)
{
    const OGRwkbGeometryType t = wkbFlatten(OGR_G_GetGeometryType(g));
    if (t == wkbPoint) {
        if (!OGR_G_IsEmpty(g))
            add_sample(q, OGR_G_GetX(g, 0), OGR_G_GetY(g, 0));
        return;
    }
    if (t == wkbLineString || t == wkbLinearRing) {
        const int n = OGR_G_GetPointCount(g);
        for (int i = 0; i < n; i++) {
            const double x0 = OGR_G_GetX(g, i), y0 = OGR_G_GetY(g, i);
            add_sample(q, x0, y0);
            if (i + 1 == n)
                break;
            const double x1 = OGR_G_GetX(g, i + 1), y1 = OGR_G_GetY(g, i + 1);
            const double len = hypot(x1 - x0, y1 - y0);
            const int k = (int)fmin(ceil(len / q->step), 1e6);
            for (int j = 1; j < k; j++)
                add_sample(q, x0 + (x1 - x0) * j / k, y0 + (y1 - y0) * j / k);
        }
        return;
    }
    for (int i = 0; i < OGR_G_GetGeometryCount(g); i++)
        sample(q, OGR_G_GetGeometryRef(g, i));
}

static int band_of(const fl_quality *q, double d)
{
    const double W1 = 2.0 * q->w1;
    const double edges[N_BANDS - 1] = {W1, 2.0 * W1, 5.0 * W1, 10.0 * W1};
    int b = 0;
    while (b < N_BANDS - 1 && d >= edges[b])
        b++;
    return b;
}

/* A distance to the route measured at an anchor point bounds it at
 * every point near it: the distance to a set changes by at most how far
 * the point moves. A sample whose measures the bounds already decide is
 * not measured again (most of them, a sample every W0/4 along a
 * feature); the report is the same as with every sample measured. */
typedef struct anchor {
    double x, y, d;
    int known;
} anchor;

/* The range of the distance at (x, y) by the anchor, widened by a micron
 * and a relative 1e-9 for the rounding of the distances measured. */
static void distance_range(const anchor *a, double x, double y, double *lo, double *hi)
{
    if (!a->known) {
        *lo = 0.0;
        *hi = INFINITY;
        return;
    }
    const double s = hypot(x - a->x, y - a->y);
    const double margin = 1e-6 + 1e-9 * (a->d + s);
    *lo = a->d - s - margin;
    *hi = a->d + s + margin;
}

/* The distance at (x, y), measured; (x, y) becomes the anchor. */
static double measure_at(fl_quality *q, const GEOSPreparedGeometry *route, anchor *a,
                         double x, double y)
{
    const double d = distance_to(q, route, x, y);
    *a = (anchor){x, y, d, isfinite(d)};
    return d;
}

/* Whether a range [lo, hi] decides d > t, or d < t: 1 or 0 when it does,
 * -1 when not. */
static int above(double lo, double hi, double t)
{
    return lo > t ? 1 : (hi <= t ? 0 : -1);
}

static int below(double lo, double hi, double t)
{
    return hi < t ? 1 : (lo >= t ? 0 : -1);
}

static void measure_corridor(fl_quality *q, OGRGeometryH before, int layer, long long fid)
{
    q->n_scratch = 0;
    sample(q, before);
    if (q->n_scratch == 0 || q->n_route == 0)
        return;
    memcpy(q->wx, q->sx, q->n_scratch * sizeof(double));
    memcpy(q->wy, q->sy, q->n_scratch * sizeof(double));
    fl_warp_xy(q->model, q->wx, sizeof(double), q->wy, sizeof(double), q->n_scratch, NULL,
               NULL);
    anchor ab = {0}, aa = {0}; /* before and after the warp */
    for (size_t i = 0; i < q->n_scratch; i++) {
        if (!inside_frame(q, q->sx[i], q->sy[i]))
            continue;
        /* before: its band, beyond w0, within w1 */
        double lo, hi, db = NAN, da = NAN;
        distance_range(&ab, q->sx[i], q->sy[i], &lo, &hi);
        int beyond = above(lo, hi, q->w0), within = below(lo, hi, q->w1);
        if (band_of(q, lo) != band_of(q, hi) || beyond < 0 || (beyond && within < 0)) {
            db = measure_at(q, q->near_before, &ab, q->sx[i], q->sy[i]);
            lo = db;
            beyond = db > q->w0;
            within = db < q->w1;
        }
        q->n_samples++;
        band *b = &q->bands[band_of(q, lo)];
        const double moved = hypot(q->wx[i] - q->sx[i], q->wy[i] - q->sy[i]);
        b->n++;
        b->sum += moved;
        b->max = fmax(b->max, moved);
        if (!beyond)
            continue;
        /* after: within w1 (less EPS) */
        double alo, ahi;
        distance_range(&aa, q->wx[i], q->wy[i], &alo, &ahi);
        int inside = below(alo, ahi, q->w1 - EPS);
        if (inside < 0) {
            da = measure_at(q, q->near_after, &aa, q->wx[i], q->wy[i]);
            inside = da < q->w1 - EPS;
        }
        if (within) {
            q->n_band++;
            q->n_moved_out += !inside;
        }
        if (!inside)
            continue;
        q->n_intrusions++;
        q->n_intrusions_not_moved += moved < NOT_MOVED_SHARE * (q->w1 - q->w0);
        if (q->n_intrusions_kept < MAX_RECORDED) {
            if (isnan(db))
                db = measure_at(q, q->near_before, &ab, q->sx[i], q->sy[i]);
            if (isnan(da))
                da = measure_at(q, q->near_after, &aa, q->wx[i], q->wy[i]);
            q->intrusions = grow(q->intrusions, &q->intrusions_cap, q->n_intrusions_kept + 1,
                                 sizeof *q->intrusions);
            const located l = {q->wx[i], q->wy[i], db, da, moved, layer, fid};
            q->intrusions[q->n_intrusions_kept++] = l;
        }
    }
}

/* The point at distance `arm` along the line from vertex `from` (0 or the
 * last) towards the other end, or the other end. */
static void along(OGRGeometryH line, int from_start, double arm, double *x, double *y)
{
    const int n = OGR_G_GetPointCount(line);
    double left = arm;
    for (int k = 0; k + 1 < n; k++) {
        const int i = from_start ? k : n - 1 - k, j = from_start ? k + 1 : n - 2 - k;
        const double x0 = OGR_G_GetX(line, i), y0 = OGR_G_GetY(line, i);
        const double x1 = OGR_G_GetX(line, j), y1 = OGR_G_GetY(line, j);
        const double len = hypot(x1 - x0, y1 - y0);
        if (len >= left && len > 0.0) {
            *x = x0 + (x1 - x0) * left / len;
            *y = y0 + (y1 - y0) * left / len;
            return;
        }
        left -= len;
    }
    *x = OGR_G_GetX(line, from_start ? n - 1 : 0);
    *y = OGR_G_GetY(line, from_start ? n - 1 : 0);
}

static void record_ends(fl_quality *q, OGRGeometryH g)
{
    const OGRwkbGeometryType t = wkbFlatten(OGR_G_GetGeometryType(g));
    if (t == wkbMultiLineString || t == wkbGeometryCollection) {
        for (int i = 0; i < OGR_G_GetGeometryCount(g); i++)
            record_ends(q, OGR_G_GetGeometryRef(g, i));
        return;
    }
    if (t != wkbLineString || OGR_G_GetPointCount(g) < 2)
        return;
    for (int start = 0; start < 2; start++) {
        const int v = start ? 0 : OGR_G_GetPointCount(g) - 1;
        double p[2][2] = {{OGR_G_GetX(g, v), OGR_G_GetY(g, v)}, {0.0, 0.0}};
        along(g, start, JUNCTION_ARM, &p[1][0], &p[1][1]);
        double w[2][2];
        memcpy(w, p, sizeof w);
        fl_warp_xy(q->model, &w[0][0], 2 * sizeof(double), &w[0][1], 2 * sizeof(double), 2,
                   NULL, NULL);
        q->ends = grow(q->ends, &q->ends_cap, q->n_ends + 1, sizeof *q->ends);
        const street_end e = {p[0][0], p[0][1], atan2(p[1][1] - p[0][1], p[1][0] - p[0][0]),
                              atan2(w[1][1] - w[0][1], w[1][0] - w[0][0])};
        q->ends[q->n_ends++] = e;
    }
}

/* A geometry GEOS cannot take (degenerate rings) is left out of the GEOS
 * measures and counted; it does not stop the run. */
static int skip(fl_quality *q, GEOSGeometry *b, GEOSGeometry *a)
{
    if (b)
        GEOSGeom_destroy_r(q->ctx, b);
    if (a)
        GEOSGeom_destroy_r(q->ctx, a);
    q->n_not_measured++;
    return 1;
}

/* Records where and why GEOS finds the warped polygon a invalid. */
static void list_invalid(fl_quality *q, const GEOSGeometry *a, int layer, long long fid,
                         invalid_rec *rec)
{
    rec->layer = layer;
    rec->fid = fid;
    rec->x = rec->y = NAN;
    snprintf(rec->reason, sizeof rec->reason, "%s", "invalid");
    char *reason = NULL;
    GEOSGeometry *where = NULL;
    if (GEOSisValidDetail_r(q->ctx, a, 0, &reason, &where) == 0) {
        if (reason)
            snprintf(rec->reason, sizeof rec->reason, "%s", reason);
        if (where) {
            double x, y;
            if (GEOSGeomGetX_r(q->ctx, where, &x) == 1 && GEOSGeomGetY_r(q->ctx, where, &y) == 1) {
                rec->x = x;
                rec->y = y;
            }
        }
    }
    if (reason)
        GEOSFree_r(q->ctx, reason);
    if (where)
        GEOSGeom_destroy_r(q->ctx, where);
}

/* Appends the vertices of line string g to (*x, *y)[0..*n). */
static void add_vertices(OGRGeometryH g, double **x, double **y, size_t *n, size_t *cap)
{
    const int m = OGR_G_GetPointCount(g);
    if (*n + (size_t)m > *cap) {
        while (*n + (size_t)m > *cap)
            *cap = *cap ? 2 * *cap : 64;
        *x = CPLRealloc(*x, *cap * sizeof **x);
        *y = CPLRealloc(*y, *cap * sizeof **y);
    }
    for (int i = 0; i < m; i++) {
        (*x)[*n] = OGR_G_GetX(g, i);
        (*y)[*n] = OGR_G_GetY(g, i);
        (*n)++;
    }
}

int fl_quality_add(fl_quality *q, OGRGeometryH before, OGRGeometryH after, int role,
                   int ring, const char *layer, long long fid)
{
    if (!before || OGR_G_IsEmpty(before) || !ready(q))
        return q->near_before || q->n_route == 0;
    const int li = layer_index(q, layer);
    const OGRwkbGeometryType t = wkbFlatten(OGR_G_GetGeometryType(before));
    const int is_route = role == FL_QUALITY_ROUTE;
    if (role == FL_QUALITY_FEATURE)
        measure_corridor(q, before, li, fid);
    if (role == FL_QUALITY_KEPT && ring >= 0 && t == wkbLineString) {
        if ((size_t)ring >= q->n_rings) {
            q->rings = CPLRealloc(q->rings, (size_t)(ring + 1) * sizeof *q->rings);
            memset(q->rings + q->n_rings, 0,
                   ((size_t)ring + 1 - q->n_rings) * sizeof *q->rings);
            q->n_rings = (size_t)ring + 1;
        }
        struct ring_rec *rr = &q->rings[ring];
        add_vertices(before, &rr->bx, &rr->by, &rr->nb, &rr->capb);
        add_vertices(after, &rr->ax, &rr->ay, &rr->na, &rr->capa);
        rr->layer = CPLRealloc(rr->layer, (rr->n_features + 1) * sizeof *rr->layer);
        rr->fid = CPLRealloc(rr->fid, (rr->n_features + 1) * sizeof *rr->fid);
        rr->layer[rr->n_features] = li;
        rr->fid[rr->n_features++] = fid;
    }
    if (t == wkbLineString || t == wkbMultiLineString) {
        GEOSGeometry *b = to_geos(q, before), *a = to_geos(q, after);
        if (!b || !a)
            return skip(q, b, a);
        q->lines = grow(q->lines, &q->lines_cap, q->n_lines + 1, sizeof *q->lines);
        const line_rec rec = {b, a, li, fid};
        q->lines[q->n_lines++] = rec;
        if (!is_route)
            record_ends(q, before);
    } else if (t == wkbPolygon || t == wkbMultiPolygon) {
        GEOSGeometry *b = to_geos(q, before), *a = to_geos(q, after);
        if (!b || !a)
            return skip(q, b, a);
        q->n_polygons++;
        if (GEOSisValid_r(q->ctx, b) == 1) {
            q->n_valid_before++;
            if (GEOSisValid_r(q->ctx, a) != 1) {
                if (q->n_invalid_kept < MAX_RECORDED) {
                    q->invalid = grow(q->invalid, &q->invalid_cap, q->n_invalid_kept + 1,
                                      sizeof *q->invalid);
                    list_invalid(q, a, li, fid, &q->invalid[q->n_invalid_kept++]);
                }
                q->n_made_invalid++;
                /* a ring that came closer to itself (or to another ring)
                 * than the densify tolerance: the output's accuracy */
                double clearance;
                if (q->tolerance > 0.0 &&
                    GEOSMinimumClearance_r(q->ctx, b, &clearance) == 0 &&
                    clearance < q->tolerance)
                    q->n_invalid_close++;
            }
        }
        GEOSGeom_destroy_r(q->ctx, b);
        GEOSGeom_destroy_r(q->ctx, a);
    }
    return 1;
}

/* ------------------------------------------------------------------ */

static double orientation(const double *a, const double *b, const double *c)
{
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/* The folded cells of a grid: where each list of them goes. */
typedef struct fold_count {
    fold_totals t;
    int near_route;           /* count the folds within W0/2 of the route */
    located **at;
    size_t *n_at, *cap;
    size_t max_at;
} fold_count;

/* Whether a cell of size gx x gy from (x0, y0), whose straight-edged
 * image turned over, also turns over on its 4 x 4 sub-cells: if not, the
 * map bends strongly within the cell but stays one-to-one at a quarter of
 * its size (a fold narrower than that can still hide there). */
static int sub_cells_fold(fl_quality *q, double x0, double y0, double gx, double gy)
{
    enum { R = 4 };
    double p[R + 1][R + 1][2];
    for (int j = 0; j <= R; j++)
        for (int i = 0; i <= R; i++) {
            p[j][i][0] = x0 + gx * i / R;
            p[j][i][1] = y0 + gy * j / R;
        }
    fl_warp_xy(q->model, &p[0][0][0], 2 * sizeof(double), &p[0][0][1], 2 * sizeof(double),
               (R + 1) * (R + 1), NULL, NULL);
    for (int j = 0; j < R; j++)
        for (int i = 0; i < R; i++)
            if (!(orientation(p[j][i], p[j][i + 1], p[j + 1][i + 1]) > 0.0 &&
                  orientation(p[j][i], p[j + 1][i + 1], p[j + 1][i]) > 0.0))
                return 1;
    return 0;
}

/* Counts the folded cells of the grid of nx x ny cells of size gx x gy
 * from (x0, y0) whose warped nodes are rows lo (row j - 1) and row (row j,
 * x and y pairs): a cell folds when either of its two triangles turns
 * over (or collapses). */
static void count_row(fl_quality *q, double x0, double y0, double gx, double gy,
                      size_t nx, size_t j, const double *lo, const double *row,
                      fold_count *c)
{
    for (size_t i = 0; i < nx; i++) {
        const double *p00 = &lo[2 * i], *p10 = &lo[2 * i + 2];
        const double *p01 = &row[2 * i], *p11 = &row[2 * i + 2];
        c->t.cells++;
        const double a1 = orientation(p00, p10, p11), a2 = orientation(p00, p11, p01);
        const double ratio = fmin(a1, a2) / (gx * gy);
        if (ratio < c->t.least) {
            c->t.least = ratio;
            c->t.least_x = x0 + gx * ((double)i + 0.5);
            c->t.least_y = y0 + gy * ((double)j - 0.5);
        }
        if (a1 > 0.0 && a2 > 0.0)
            continue;
        c->t.folds++;
        if (sub_cells_fold(q, x0 + gx * (double)i, y0 + gy * (double)(j - 1), gx, gy))
            c->t.confirmed++;
        if (c->near_route &&
            distance_to(q, q->near_before, x0 + gx * ((double)i + 0.5),
                        y0 + gy * ((double)j - 0.5)) <= q->w0)
            c->t.under++;
        if (*c->n_at < c->max_at) {
            *c->at = grow(*c->at, c->cap, *c->n_at + 1, sizeof **c->at);
            const located l = {.x = x0 + gx * ((double)i + 0.5),
                               .y = y0 + gy * ((double)j - 0.5)};
            (*c->at)[(*c->n_at)++] = l;
        }
    }
}

/* The nodes of row j of a grid from (x0, y0), warped, into row. */
static void warp_row(const fl_quality *q, double x0, double y0, double gx, double gy,
                     size_t nx, size_t j, double *row)
{
    for (size_t i = 0; i <= nx; i++) {
        row[2 * i] = x0 + gx * (double)i;
        row[2 * i + 1] = y0 + gy * (double)j;
    }
    fl_warp_xy(q->model, &row[0], 2 * sizeof(double), &row[1], 2 * sizeof(double), nx + 1,
               NULL, NULL);
}

/* Reports that the share done of the current measure is done (in
 * [0, 1]); 0 once the caller said stop (and from then on). */
static int go_on(fl_quality *q, double done)
{
    if (!q->stopped && q->progress &&
        !q->progress(q->progress_lo + (q->progress_hi - q->progress_lo) * done, "",
                     q->progress_data))
        q->stopped = 1;
    return !q->stopped;
}

/* Warps the grid of nx x ny cells of size gx x gy from (x0, y0) row by row
 * and counts its folded cells (count_row). */
static void count_folds(fl_quality *q, double x0, double y0, double gx, double gy,
                        size_t nx, size_t ny, fold_count *c)
{
    double *rows[2] = {CPLMalloc(2 * (nx + 1) * sizeof(double)),
                       CPLMalloc(2 * (nx + 1) * sizeof(double))};
    for (size_t j = 0; j <= ny; j++) {
        if (j % 16 == 0 && !go_on(q, (double)j / (double)(ny + 1)))
            break;
        warp_row(q, x0, y0, gx, gy, nx, j, rows[j & 1]);
        if (j > 0)
            count_row(q, x0, y0, gx, gy, nx, j, rows[(j - 1) & 1], rows[j & 1], c);
    }
    CPLFree(rows[0]);
    CPLFree(rows[1]);
}

/* A grid every W0/2 over the frame (coarser beyond MAX_GRID_POINTS). */
static void measure_folds(fl_quality *q)
{
    const double w = q->frame[2] - q->frame[0], h = q->frame[3] - q->frame[1];
    double step = q->w0; /* W0 / 2 */
    while ((w / step + 1.0) * (h / step + 1.0) > MAX_GRID_POINTS)
        step *= 2.0;
    const size_t nx = (size_t)ceil(w / step), ny = (size_t)ceil(h / step);
    const double gx = w / (double)nx, gy = h / (double)ny;
    q->grid_step = fmax(gx, gy);
    fold_count c = {.at = &q->folds, .n_at = &q->n_folds_kept, .cap = &q->folds_cap,
                    .max_at = MAX_RECORDED, .t.least = INFINITY};
    count_folds(q, q->frame[0], q->frame[1], gx, gy, nx, ny, &c);
    q->coarse = c.t;
}

/* The fine grid's tiles of 64 x 64 cells: a tile's corner and cells. */
#define FINE_TILE 64
typedef struct fine_tile {
    double x, y;
    size_t nx, ny;
} fine_tile;

/* Tiles warped at a time: their nodes side by side (4.3 MB). */
#define FINE_TILES_AT_ONCE 64

typedef struct fine_job {
    const fl_quality *q;
    const fine_tile *tiles;
    double *nodes; /* FINE_TILES_AT_ONCE x (FINE_TILE + 1)^2 x and y pairs */
    double step;
} fine_job;

static void warp_fine_tile(void *ctx, size_t k)
{
    const fine_job *job = ctx;
    const fine_tile *t = &job->tiles[k];
    double *nodes = job->nodes + k * 2 * (FINE_TILE + 1) * (FINE_TILE + 1);
    for (size_t j = 0; j <= t->ny; j++)
        warp_row(job->q, t->x, t->y, job->step, job->step, t->nx, j,
                 nodes + j * 2 * (t->nx + 1));
}

/* Warps the n tiles of the batch on every core, then counts their cells
 * in order. */
static void count_fine_tiles(fl_quality *q, fine_job *job, size_t n, fold_count *c)
{
    fl_parallel_for(n, q->n_threads, warp_fine_tile, job);
    for (size_t k = 0; k < n; k++) {
        const fine_tile *t = &job->tiles[k];
        const double *nodes = job->nodes + k * 2 * (FINE_TILE + 1) * (FINE_TILE + 1);
        for (size_t j = 1; j <= t->ny; j++)
            count_row(q, t->x, t->y, job->step, job->step, t->nx, j,
                      nodes + (j - 1) * 2 * (t->nx + 1), nodes + j * 2 * (t->nx + 1), c);
    }
}

/* A grid every W0/8 in tiles of 64 cells, over the tiles of the frame
 * that come within 6 W1/2 of the route (beyond it nothing moves much):
 * folds a few metres wide, narrower than the frame's grid. The tiles'
 * nodes are warped on every core, a batch of tiles at a time, and their
 * cells counted in the tiles' order, as one thread would. */
static void measure_fine_folds(fl_quality *q)
{
    const double step = 0.25 * q->w0, tile = FINE_TILE * step;
    q->fine_step = step;
    q->fine_reach = 6.0 * q->w1;
    fold_count c = {.near_route = 1, .at = &q->fine_folds, .n_at = &q->n_fine_kept,
                    .cap = &q->fine_cap, .max_at = MAX_LISTED, .t.least = INFINITY};
    const double near = q->fine_reach + tile * 0.7072;
    fine_tile batch[FINE_TILES_AT_ONCE];
    size_t n = 0;
    fine_job job = {q, batch,
                    CPLMalloc(FINE_TILES_AT_ONCE * 2 * (FINE_TILE + 1) * (FINE_TILE + 1) *
                              sizeof(double)),
                    step};
    for (double y = q->frame[1]; y < q->frame[3]; y += tile) {
        if (!go_on(q, (y - q->frame[1]) / (q->frame[3] - q->frame[1])))
            break;
        for (double x = q->frame[0]; x < q->frame[2]; x += tile) {
            if (!(distance_to(q, q->near_before, x + 0.5 * tile, y + 0.5 * tile) < near))
                continue;
            const size_t nx = (size_t)fmin(FINE_TILE, ceil((q->frame[2] - x) / step));
            const size_t ny = (size_t)fmin(FINE_TILE, ceil((q->frame[3] - y) / step));
            batch[n++] = (fine_tile){x, y, nx, ny};
            if (n == FINE_TILES_AT_ONCE) {
                count_fine_tiles(q, &job, n, &c);
                n = 0;
            }
        }
    }
    if (n)
        count_fine_tiles(q, &job, n, &c);
    CPLFree(job.nodes);
    q->fine = c.t;
}

typedef struct query_ctx {
    fl_quality *q;
    size_t self;
    size_t *hits;
    size_t n_hits, cap;
} query_ctx;

static void collect_hit(void *item, void *user)
{
    query_ctx *c = user;
    const size_t j = (size_t)(uintptr_t)item;
    if (j <= c->self)
        return;
    c->hits = grow(c->hits, &c->cap, c->n_hits + 1, sizeof *c->hits);
    c->hits[c->n_hits++] = j;
}

/* A point where lines a and b meet (NaN when GEOS finds none). */
static void meeting_point(fl_quality *q, const GEOSGeometry *a, const GEOSGeometry *b,
                          double *x, double *y)
{
    *x = *y = NAN;
    GEOSGeometry *meet = GEOSIntersection_r(q->ctx, a, b);
    if (!meet)
        return;
    if (GEOSisEmpty_r(q->ctx, meet) == 0) {
        const GEOSGeometry *part =
            GEOSGetNumGeometries_r(q->ctx, meet) > 1 ? GEOSGetGeometryN_r(q->ctx, meet, 0) : meet;
        GEOSGeometry *pt = GEOSPointOnSurface_r(q->ctx, part);
        if (pt) {
            double px, py;
            if (GEOSGeomGetX_r(q->ctx, pt, &px) == 1 && GEOSGeomGetY_r(q->ctx, pt, &py) == 1) {
                *x = px;
                *y = py;
            }
            GEOSGeom_destroy_r(q->ctx, pt);
        }
    }
    GEOSGeom_destroy_r(q->ctx, meet);
}

/* Pairs of lines that intersect after the warp and did not before. */
static void measure_crossings(fl_quality *q)
{
    if (q->n_lines < 2)
        return;
    GEOSSTRtree *tree = GEOSSTRtree_create_r(q->ctx, 10);
    for (size_t i = 0; i < q->n_lines; i++)
        GEOSSTRtree_insert_r(q->ctx, tree, q->lines[i].after, (void *)(uintptr_t)i);
    query_ctx c = {q, 0, NULL, 0, 0};
    for (size_t i = 0; i < q->n_lines; i++) {
        if (i % 256 == 0 && !go_on(q, (double)i / (double)q->n_lines))
            break;
        c.self = i;
        c.n_hits = 0;
        GEOSSTRtree_query_r(q->ctx, tree, q->lines[i].after, collect_hit, &c);
        if (c.n_hits == 0)
            continue;
        const GEOSPreparedGeometry *prep = GEOSPrepare_r(q->ctx, q->lines[i].after);
        /* the line before, prepared once it is needed (most lines that
         * meet after the warp met before it) */
        const GEOSPreparedGeometry *prep_before = NULL;
        for (size_t k = 0; k < c.n_hits; k++) {
            const line_rec *o = &q->lines[c.hits[k]];
            if (GEOSPreparedIntersects_r(q->ctx, prep, o->after) != 1)
                continue;
            if (!prep_before)
                prep_before = GEOSPrepare_r(q->ctx, q->lines[i].before);
            if (GEOSPreparedIntersects_r(q->ctx, prep_before, o->before) == 0) {
                double gap = -1.0;
                if (GEOSDistance_r(q->ctx, q->lines[i].before, o->before, &gap) != 1)
                    gap = -1.0;
                if (q->n_crossings_kept < MAX_RECORDED) {
                    q->crossings = grow(q->crossings, &q->crossings_cap,
                                        q->n_crossings_kept + 1, sizeof *q->crossings);
                    crossing_rec *rec = &q->crossings[q->n_crossings_kept++];
                    rec->a = i;
                    rec->b = c.hits[k];
                    rec->gap = gap;
                    meeting_point(q, q->lines[i].after, o->after, &rec->x, &rec->y);
                }
                q->n_new_crossings++;
                if (gap >= 0.0 && gap < q->tolerance)
                    q->n_crossings_close++;
            }
        }
        GEOSPreparedGeom_destroy_r(q->ctx, prep);
        if (prep_before)
            GEOSPreparedGeom_destroy_r(q->ctx, prep_before);
    }
    CPLFree(c.hits);
    GEOSSTRtree_destroy_r(q->ctx, tree);
}

static int by_position(const void *a, const void *b)
{
    const street_end *p = a, *r = b;
    if (p->x != r->x)
        return p->x < r->x ? -1 : 1;
    if (p->y != r->y)
        return p->y < r->y ? -1 : 1;
    return p->before < r->before ? -1 : (p->before > r->before);
}

/* An angle in (-pi, pi]. */
static double wrap(double a)
{
    while (a > FL_PI)
        a -= 2.0 * FL_PI;
    while (a <= -FL_PI)
        a += 2.0 * FL_PI;
    return a;
}

/* At junctions (>= 3 street ends at one point) away from the route, the
 * change of the angles between neighbouring streets. */
static void measure_junctions(fl_quality *q)
{
    if (q->n_ends == 0)
        return;
    qsort(q->ends, q->n_ends, sizeof *q->ends, by_position);
    for (size_t i = 0; i < q->n_ends;) {
        size_t j = i + 1;
        while (j < q->n_ends && q->ends[j].x == q->ends[i].x && q->ends[j].y == q->ends[i].y)
            j++;
        const size_t n = j - i;
        if (n >= 3 && inside_frame(q, q->ends[i].x, q->ends[i].y) &&
            distance_to(q, q->near_before, q->ends[i].x, q->ends[i].y) > 4.0 * q->w1) {
            q->n_junctions++;
            for (size_t k = 0; k < n; k++) {
                const street_end *a = &q->ends[i + k], *b = &q->ends[i + (k + 1) % n];
                const double change = fabs(wrap((b->after - a->after) - (b->before - a->before)));
                const double deg = change * 180.0 / FL_PI;
                q->n_angles++;
                q->angle_sum += deg;
                q->angle_max = fmax(q->angle_max, deg);
            }
        }
        i = j;
    }
}

int fl_quality_finish(fl_quality *q, fl_warp_stats *stats, GDALProgressFunc progress,
                      void *progress_data)
{
    if (!ready(q))
        return 0;
    q->progress = progress;
    q->progress_data = progress_data;
    /* the shares of the three measures that take time, about as Munich's
     * report spends it */
    q->progress_lo = 0.0;
    q->progress_hi = 0.1;
    measure_folds(q);
    q->progress_lo = 0.1;
    q->progress_hi = 0.55;
    if (q->n_route && !q->stopped)
        measure_fine_folds(q);
    q->progress_lo = 0.55;
    q->progress_hi = 1.0;
    if (!q->stopped)
        measure_crossings(q);
    if (q->n_route && !q->stopped)
        measure_junctions(q);
    q->progress = NULL;
    if (q->stopped)
        return 0; /* the caller's progress said why */
    stats->has_report = 1;
    stats->n_intrusions = q->n_intrusions;
    stats->n_intrusions_not_moved = q->n_intrusions_not_moved;
    stats->n_folds = q->coarse.folds;
    stats->n_fine_folds = q->fine.folds;
    stats->n_folds_confirmed = q->coarse.confirmed;
    stats->n_fine_folds_confirmed = q->fine.confirmed;
    stats->n_new_crossings = q->n_new_crossings;
    stats->n_new_crossings_close = q->n_crossings_close;
    stats->n_made_invalid = q->n_made_invalid;
    stats->n_made_invalid_close = q->n_invalid_close;
    stats->moved_out_share = q->n_band ? (double)q->n_moved_out / (double)q->n_band : 1.0;
    return 1;
}

size_t fl_quality_intrusion_count(const fl_quality *q)
{
    return q->n_intrusions_kept;
}

void fl_quality_intrusion(const fl_quality *q, size_t i, double *x, double *y,
                          double *d_before, double *d_after, double *moved,
                          const char **layer, long long *fid)
{
    const located *l = &q->intrusions[i];
    *x = l->x;
    *y = l->y;
    *d_before = l->d_before;
    *d_after = l->d_after;
    *moved = l->moved;
    *layer = q->layers[l->layer];
    *fid = l->fid;
}

size_t fl_quality_fold_count(const fl_quality *q)
{
    return q->n_folds_kept;
}

void fl_quality_fold(const fl_quality *q, size_t i, double *x, double *y)
{
    *x = q->folds[i].x;
    *y = q->folds[i].y;
}

size_t fl_quality_crossing_count(const fl_quality *q)
{
    return q->n_crossings_kept;
}

void fl_quality_crossing(const fl_quality *q, size_t i, double *x, double *y,
                         const char **layer_a, long long *fid_a, const char **layer_b,
                         long long *fid_b, double *d_before)
{
    const crossing_rec *c = &q->crossings[i];
    const line_rec *a = &q->lines[c->a], *b = &q->lines[c->b];
    *x = c->x;
    *y = c->y;
    *layer_a = q->layers[a->layer];
    *fid_a = a->fid;
    *layer_b = q->layers[b->layer];
    *fid_b = b->fid;
    *d_before = c->gap;
}

size_t fl_quality_invalid_count(const fl_quality *q)
{
    return q->n_invalid_kept;
}

void fl_quality_invalid(const fl_quality *q, size_t i, double *x, double *y,
                        const char **layer, long long *fid, const char **reason)
{
    const invalid_rec *r = &q->invalid[i];
    *x = r->x;
    *y = r->y;
    *layer = q->layers[r->layer];
    *fid = r->fid;
    *reason = r->reason;
}

OGRGeometryH fl_quality_corridor(const fl_quality *q)
{
    if (!q->route_after_all)
        return NULL;
    fl_quality *mq = (fl_quality *)q; /* GEOS calls take a non-const context */
    GEOSGeometry *buf = GEOSBuffer_r(mq->ctx, q->route_after_all, q->w1, 16);
    if (!buf)
        return NULL;
    GEOSGeometry *merged = GEOSUnaryUnion_r(mq->ctx, buf);
    GEOSGeom_destroy_r(mq->ctx, buf);
    OGRGeometryH out = merged ? to_ogr(mq, merged) : NULL;
    if (merged)
        GEOSGeom_destroy_r(mq->ctx, merged);
    return out;
}

/* ------------------------------------------------------------------ */

static void json_string(VSILFILE *fp, const char *s)
{
    VSIFPrintfL(fp, "\"");
    for (; *s; s++) {
        if (*s == '"' || *s == '\\')
            VSIFPrintfL(fp, "\\%c", *s);
        else if ((unsigned char)*s < 0x20)
            VSIFPrintfL(fp, "\\u%04x", (unsigned char)*s);
        else
            VSIFPrintfL(fp, "%c", *s);
    }
    VSIFPrintfL(fp, "\"");
}

/* "least_area_ratio" (the smallest ratio of a grid triangle's warped
 * area to its area before: 1 where nothing moves, below 0 where it
 * flips) and where; null without cells. */
static void json_least(VSILFILE *fp, const char *indent, const fold_totals *t)
{
    if (t->cells == 0 || !isfinite(t->least)) {
        VSIFPrintfL(fp, "%s\"least_area_ratio\": null,\n%s\"least_at\": null,\n", indent,
                    indent);
        return;
    }
    VSIFPrintfL(fp, "%s\"least_area_ratio\": %.6g,\n%s\"least_at\": [%.3f, %.3f],\n", indent,
                t->least, indent, t->least_x, t->least_y);
}

int fl_quality_write_json(const fl_quality *q, const char *path, const char *shown,
                          const fl_warp_stats *s)
{
    VSILFILE *fp = VSIFOpenL(path, "wb");
    if (!fp) {
        CPLError(CE_Failure, CPLE_FileIO, "-report '%s': cannot write it: %s", shown,
                 VSIStrerror(errno));
        return 0;
    }
    VSIFPrintfL(fp, "{\n  \"focusline_version\": \"%s\",\n  \"blend\": \"%s\",\n",
                fl_version(), s->blend == FL_BLEND_FLOW ? "flow" : "paper");
    VSIFPrintfL(fp, "  \"working_crs\": ");
    json_string(fp, s->work_srs);
    VSIFPrintfL(fp, ",\n  \"frame\": [%.17g, %.17g, %.17g, %.17g],\n", s->frame[0],
                s->frame[1], s->frame[2], s->frame[3]);
    VSIFPrintfL(fp, "  \"w_old\": %.17g,\n  \"w_new\": %.17g,\n  \"damping\": %.17g,\n",
                s->w_old, s->w_new, s->damping);
    VSIFPrintfL(fp, "  \"route_segments\": %zu,\n  \"free_focus_lines\": %zu,\n"
                    "  \"focus_points\": %zu,\n",
                s->n_route_segments, s->n_free_lines, s->n_focus_points);
    VSIFPrintfL(fp,
                "  \"close_legs\": {\"runs\": %zu, \"moved_apart\": %zu, \"pieces\": %zu, "
                "\"pieces_moved_apart\": %zu, \"pieces_sheared\": %zu},\n",
                s->n_leg_runs, s->n_leg_runs_moved, s->n_leg_pieces, s->n_leg_pieces_moved,
                s->n_leg_pieces_sheared);
    VSIFPrintfL(fp,
                "  \"acute_turns\": {\"found\": %zu, \"zoomed\": %zu, "
                "\"zoomed_by_half\": %zu},\n",
                s->n_acute_turns, s->n_turns_zoomed, s->n_turns_zoomed_half);
    VSIFPrintfL(fp,
                "  \"corridor_intrusions\": {\n    \"sample_step\": %.17g,\n"
                "    \"samples\": %lld,\n    \"samples_between_w_old_and_w_new\": %lld,\n"
                "    \"moved_out\": %lld,\n    \"moved_out_share\": %.6f,\n"
                "    \"count\": %lld,\n    \"not_moved\": %lld,\n    \"first\": [",
                q->step, q->n_samples, q->n_band, q->n_moved_out,
                q->n_band ? (double)q->n_moved_out / (double)q->n_band : 1.0, q->n_intrusions,
                q->n_intrusions_not_moved);
    for (size_t i = 0; i < q->n_intrusions_kept && i < MAX_LISTED; i++) {
        const located *l = &q->intrusions[i];
        VSIFPrintfL(fp, "%s\n      {\"x\": %.3f, \"y\": %.3f, \"d_before\": %.3f, "
                        "\"d_after\": %.3f, \"moved\": %.3f, \"layer\": ",
                    i ? "," : "", l->x, l->y, l->d_before, l->d_after, l->moved);
        json_string(fp, q->layers[l->layer]);
        VSIFPrintfL(fp, ", \"fid\": %lld}", l->fid);
    }
    VSIFPrintfL(fp, "]\n  },\n");
    VSIFPrintfL(fp, "  \"folds\": {\n    \"grid_step\": %.17g,\n    \"cells\": %lld,\n"
                    "    \"count\": %lld,\n    \"confirmed\": %lld,\n",
                q->grid_step, q->coarse.cells, q->coarse.folds, q->coarse.confirmed);
    json_least(fp, "    ", &q->coarse);
    VSIFPrintfL(fp, "    \"first\": [");
    for (size_t i = 0; i < q->n_folds_kept && i < MAX_LISTED; i++)
        VSIFPrintfL(fp, "%s\n      [%.3f, %.3f]", i ? "," : "", q->folds[i].x, q->folds[i].y);
    VSIFPrintfL(fp, "],\n    \"fine\": {\n      \"grid_step\": %.17g,\n"
                    "      \"within\": %.17g,\n      \"cells\": %lld,\n"
                    "      \"count\": %lld,\n      \"confirmed\": %lld,\n"
                    "      \"within_w_old\": %lld,\n",
                q->fine_step, q->fine_reach, q->fine.cells, q->fine.folds,
                q->fine.confirmed, q->fine.under);
    json_least(fp, "      ", &q->fine);
    VSIFPrintfL(fp, "      \"first\": [");
    for (size_t i = 0; i < q->n_fine_kept; i++)
        VSIFPrintfL(fp, "%s\n        [%.3f, %.3f]", i ? "," : "", q->fine_folds[i].x,
                    q->fine_folds[i].y);
    VSIFPrintfL(fp, "]\n    }\n  },\n");
    VSIFPrintfL(fp, "  \"new_crossings\": {\n    \"line_features\": %zu,\n"
                    "    \"count\": %lld,\n    \"tolerance\": %.17g,\n"
                    "    \"closer_than_tolerance\": %lld,\n    \"first\": [",
                q->n_lines, q->n_new_crossings, q->tolerance, q->n_crossings_close);
    for (size_t i = 0; i < q->n_crossings_kept && i < MAX_LISTED; i++) {
        const line_rec *a = &q->lines[q->crossings[i].a];
        const line_rec *b = &q->lines[q->crossings[i].b];
        VSIFPrintfL(fp, "%s\n      [", i ? "," : "");
        json_string(fp, q->layers[a->layer]);
        VSIFPrintfL(fp, ", %lld, ", a->fid);
        json_string(fp, q->layers[b->layer]);
        VSIFPrintfL(fp, ", %lld, %.6g]", b->fid, q->crossings[i].gap);
    }
    VSIFPrintfL(fp, "]\n  },\n");
    VSIFPrintfL(fp, "  \"polygons_made_invalid\": {\n    \"polygons\": %lld,\n"
                    "    \"valid_before\": %lld,\n    \"count\": %lld,\n"
                    "    \"closer_than_tolerance\": %lld,\n    \"first\": [",
                q->n_polygons, q->n_valid_before, q->n_made_invalid, q->n_invalid_close);
    for (size_t i = 0; i < q->n_invalid_kept && i < MAX_LISTED; i++) {
        const invalid_rec *r = &q->invalid[i];
        VSIFPrintfL(fp, "%s\n      [", i ? "," : "");
        json_string(fp, q->layers[r->layer]);
        if (isfinite(r->x))
            VSIFPrintfL(fp, ", %lld, %.3f, %.3f, ", r->fid, r->x, r->y);
        else
            VSIFPrintfL(fp, ", %lld, null, null, ", r->fid);
        json_string(fp, r->reason);
        VSIFPrintfL(fp, "]");
    }
    VSIFPrintfL(fp, "]\n  },\n");
    /* a roundabout's roundness from all its features' vertices (a ring may
     * be drawn as several ways); rings none of whose features were
     * written are left out */
    double worst_before = 0.0, worst_after = 0.0;
    size_t n_measured = 0;
    for (size_t i = 0; i < q->n_rings; i++) {
        const struct ring_rec *rr = &q->rings[i];
        if (!rr->n_features)
            continue;
        n_measured++;
        worst_before = fmax(worst_before, fl_ring_spread(rr->bx, rr->by, rr->nb));
        worst_after = fmax(worst_after, fl_ring_spread(rr->ax, rr->ay, rr->na));
    }
    VSIFPrintfL(fp, "  \"roundabouts\": {\n    \"count\": %zu,\n"
                    "    \"with_island\": %zu,\n    \"enlarged\": %zu,\n"
                    "    \"enlarged_together\": %zu,\n"
                    "    \"max_spread_before\": %.6f,\n    \"max_spread_after\": %.6f,\n"
                    "    \"kept\": [",
                n_measured, s->n_rings_island, s->n_rings_enlarged, s->n_rings_together,
                worst_before, worst_after);
    for (size_t i = 0, k = 0; i < q->n_rings; i++) {
        const struct ring_rec *rr = &q->rings[i];
        if (!rr->n_features)
            continue;
        VSIFPrintfL(fp, "%s\n      {\"features\": [", k++ ? "," : "");
        for (size_t m = 0; m < rr->n_features; m++) {
            VSIFPrintfL(fp, "%s{\"layer\": ", m ? ", " : "");
            json_string(fp, q->layers[rr->layer[m]]);
            VSIFPrintfL(fp, ", \"fid\": %lld}", rr->fid[m]);
        }
        VSIFPrintfL(fp, "], \"spread_before\": %.6f, \"spread_after\": %.6f}",
                    fl_ring_spread(rr->bx, rr->by, rr->nb),
                    fl_ring_spread(rr->ax, rr->ay, rr->na));
    }
    VSIFPrintfL(fp, "]\n  },\n");
    VSIFPrintfL(fp, "  \"features_geos_cannot_read\": %lld,\n", q->n_not_measured);
    VSIFPrintfL(fp, "  \"shape\": {\n    \"displacement_by_distance\": [");
    const double W1 = 2.0 * q->w1;
    const double edges[N_BANDS + 1] = {0.0, W1, 2.0 * W1, 5.0 * W1, 10.0 * W1, -1.0};
    for (int b = 0; b < N_BANDS; b++) {
        const band *x = &q->bands[b];
        VSIFPrintfL(fp, "%s\n      {\"from\": %.17g, \"to\": ", b ? "," : "", edges[b]);
        if (edges[b + 1] < 0.0)
            VSIFPrintfL(fp, "null");
        else
            VSIFPrintfL(fp, "%.17g", edges[b + 1]);
        VSIFPrintfL(fp, ", \"samples\": %lld, \"mean\": %.6f, \"max\": %.6f}", x->n,
                    x->n ? x->sum / (double)x->n : 0.0, x->max);
    }
    VSIFPrintfL(fp, "],\n    \"junction_angles\": {\"junctions\": %lld, \"angles\": %lld, "
                    "\"mean_change_deg\": %.6f, \"max_change_deg\": %.6f}\n  }\n}\n",
                q->n_junctions, q->n_angles, q->n_angles ? q->angle_sum / (double)q->n_angles : 0.0,
                q->angle_max);
    const int ok = VSIFCloseL(fp) == 0;
    if (!ok)
        CPLError(CE_Failure, CPLE_FileIO, "-report '%s': writing failed", path);
    return ok;
}
