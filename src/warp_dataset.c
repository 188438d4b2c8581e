/*
 * warp_dataset.c: fl_warp_dataset, the library entry point that warps
 * whole OGR datasets: find the route and the free foci, choose the working
 * CRS and the frame, build the model, and copy every layer through it.
 */
/* stat64 (VSIStatBufL) is LFS, not C11 */
#define _GNU_SOURCE
#include "fl_display.h"
#include "fl_run_internal.h"
#include "fl_srs.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_multiproc.h>
#include <cpl_string.h>
#include <cpl_vsi.h>

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------ */
/* Helpers                                                              */
/* ------------------------------------------------------------------ */

static int is_line_type(OGRwkbGeometryType t)
{
    t = wkbFlatten(t);
    return t == wkbLineString || t == wkbMultiLineString || t == wkbCircularString ||
           t == wkbCompoundCurve || t == wkbMultiCurve;
}

/* The geometry itself, or its linear approximation (g is consumed). */
OGRGeometryH fl_run_linear(OGRGeometryH g)
{
    if (!g || !OGR_G_HasCurveGeometry(g, TRUE))
        return g;
    OGRGeometryH l = OGR_G_GetLinearGeometry(g, 0.0, NULL);
    OGR_G_DestroyGeometry(g);
    return l;
}

/* The CRS of a layer (a copy for the caller): -s_srs overrides the
 * sources' own CRS and fills in for any input that has none. */
OGRSpatialReferenceH fl_run_layer_srs(run *r, OGRLayerH l, GDALDatasetH ds,
                                      int is_source)
{
    if (is_source && r->s_srs)
        return fl_srs_clone(r->s_srs);
    OGRSpatialReferenceH s = OGR_L_GetSpatialRef(l);
    if (s)
        return fl_srs_clone(s);
    if (r->s_srs)
        return fl_srs_clone(r->s_srs);
    CPLError(CE_Failure, CPLE_AppDefined,
             "layer '%s' of '%s' has no CRS: give it one with -s_srs", OGR_L_GetName(l),
             GDALGetDescription(ds));
    return NULL;
}


/* Calls fn on every feature of layer (every layer when NULL) of ds, in
 * dataset order for formats that need it (OSM .pbf), keeping r->fraction
 * (the share of ds read so far) up to date. fn may return 0 to stop, and
 * the function then returns 0. */
static int read_features(run *r, GDALDatasetH ds, OGRLayerH layer, feature_fn fn,
                         void *ctx);

/* A read that GDAL reported as failed fails the run: a source that cannot
 * be read must not pass for an empty one. */
int fl_run_for_each_feature(run *r, GDALDatasetH ds, OGRLayerH layer, feature_fn fn,
                            void *ctx)
{
    CPLErrorReset();
    if (!read_features(r, ds, layer, fn, ctx))
        return 0;
    if (CPLGetLastErrorType() == CE_Failure) {
        CPLError(CE_Failure, CPLE_AppDefined, "reading '%s'%s%s%s failed: %s",
                 GDALGetDescription(ds), layer ? " (layer '" : "",
                 layer ? OGR_L_GetName(layer) : "", layer ? "')" : "", fl_last_error());
        return 0;
    }
    return 1;
}

static int read_features(run *r, GDALDatasetH ds, OGRLayerH layer, feature_fn fn,
                         void *ctx)
{
    r->fraction = 0.0;
    if (GDALDatasetTestCapability(ds, ODsCRandomLayerRead)) {
        GDALDatasetResetReading(ds);
        OGRLayerH from = NULL;
        OGRFeatureH f;
        double pct = 0.0;
        while ((f = GDALDatasetGetNextFeature(ds, &from, &pct, NULL, NULL))) {
            r->fraction = pct;
            const int ok = (!layer || from == layer) ? fn(r, ctx, from, f) : 1;
            OGR_F_Destroy(f);
            if (!ok)
                return 0;
        }
        return 1;
    }
    const int n = layer ? 1 : GDALDatasetGetLayerCount(ds);
    GIntBig total = 0, done = 0;
    for (int i = 0; i < n && total >= 0; i++) {
        const GIntBig c = OGR_L_GetFeatureCount(layer ? layer : GDALDatasetGetLayer(ds, i), FALSE);
        total = c < 0 ? -1 : total + c;
    }
    for (int i = 0; i < n; i++) {
        OGRLayerH l = layer ? layer : GDALDatasetGetLayer(ds, i);
        OGR_L_ResetReading(l);
        OGRFeatureH f;
        while ((f = OGR_L_GetNextFeature(l))) {
            done++;
            r->fraction = total > 0 ? (double)done / (double)total : (double)i / n;
            const int ok = fn(r, ctx, l, f);
            OGR_F_Destroy(f);
            if (!ok)
                return 0;
        }
    }
    r->fraction = 1.0;
    return 1;
}

int fl_run_progress(run *r, double fraction)
{
    if (!r->o->progress)
        return 1;
    if (!r->prepare_pending)
        return fl_run_progress_at(r, r->progress_base + r->progress_span * fraction);
    /* while the model is set up, its progress: only what moved (or, when
     * asked, a sign of life) */
    const double done = r->setup_share * fl_watch_fraction(r->watch);
    if (done <= r->reported && !r->report_again)
        return 1;
    return fl_run_progress_at(r, done);
}

int fl_run_progress_at(run *r, double done)
{
    if (!r->o->progress)
        return 1;
    r->reported = done;
    r->report_again = 0;
    if (!r->o->progress(done > 1.0 ? 1.0 : done, "", r->o->progress_data)) {
        CPLError(CE_Failure, CPLE_UserInterrupt,
                 "interrupted by the progress callback: no output written");
        return 0;
    }
    return 1;
}

/* ------------------------------------------------------------------ */
/* The route and the reference CRS                                      */
/* ------------------------------------------------------------------ */

static OGRLayerH find_route_layer(GDALDatasetH ds, const char *name)
{
    if (name)
        return GDALDatasetGetLayerByName(ds, name);
    OGRLayerH unknown = NULL;
    for (int i = 0; i < GDALDatasetGetLayerCount(ds); i++) {
        OGRLayerH l = GDALDatasetGetLayer(ds, i);
        const OGRwkbGeometryType t = OGR_L_GetGeomType(l);
        if (is_line_type(t))
            return l;
        if (!unknown && (wkbFlatten(t) == wkbUnknown || wkbFlatten(t) == wkbGeometryCollection))
            unknown = l;
    }
    return unknown;
}

static int locate_route(run *r, int n_src, GDALDatasetH *src)
{
    const fl_warp_options *o = r->o;
    if (o->route) {
        r->route_ds = GDALOpenEx(o->route, GDAL_OF_VECTOR | GDAL_OF_VERBOSE_ERROR, NULL,
                                 NULL, NULL);
        if (!r->route_ds) {
            CPLError(CE_Failure, CPLE_OpenFailed, "-route '%s': cannot open it: %s",
                     o->route, fl_last_error());
            return 0;
        }
        r->route_src_ds = r->route_ds;
        r->route_layer = find_route_layer(r->route_ds, o->route_layer);
        if (!r->route_layer) {
            if (o->route_layer)
                CPLError(CE_Failure, CPLE_AppDefined,
                         "-route '%s' has no layer '%s'", o->route, o->route_layer);
            else
                CPLError(CE_Failure, CPLE_AppDefined,
                         "-route '%s' has no layer with line geometries", o->route);
            return 0;
        }
    } else if (o->route_layer) {
        for (int i = 0; i < n_src && !r->route_layer; i++) {
            r->route_layer = GDALDatasetGetLayerByName(src[i], o->route_layer);
            r->route_src_ds = src[i];
        }
        if (!r->route_layer) {
            CPLError(CE_Failure, CPLE_AppDefined,
                     "-route_layer '%s': no source has a layer of that name",
                     o->route_layer);
            return 0;
        }
    }
    if (r->route_layer && o->route_where &&
        OGR_L_SetAttributeFilter(r->route_layer, o->route_where) != OGRERR_NONE) {
        CPLError(CE_Failure, CPLE_AppDefined, "-route_where \"%s\": %s", o->route_where,
                 fl_last_error());
        return 0;
    }
    return 1;
}

/* Formats read in dataset order (OSM) parse every layer of the file to
 * read one: limit them to `layer` (NULL: all layers again). */
static void interest_only(GDALDatasetH ds, OGRLayerH layer)
{
    GDALDriverH drv = GDALGetDatasetDriver(ds);
    if (!drv || !EQUAL(GDALGetDriverShortName(drv), "OSM"))
        return;
    char *sql = CPLStrdup("SET interest_layers = ");
    for (int i = 0; i < GDALDatasetGetLayerCount(ds); i++) {
        OGRLayerH l = GDALDatasetGetLayer(ds, i);
        if (layer && l != layer)
            continue;
        const char *name = OGR_L_GetName(l);
        const size_t len = strlen(sql);
        sql = CPLRealloc(sql, len + strlen(name) + 2);
        snprintf(sql + len, strlen(name) + 2, "%s%s", sql[len - 1] == ' ' ? "" : ",", name);
    }
    OGRLayerH result = GDALDatasetExecuteSQL(ds, sql, NULL, NULL);
    if (result)
        GDALDatasetReleaseResultSet(ds, result);
    CPLFree(sql);
}

typedef struct route_read {
    OGRGeometryH collection; /* route lines in the route layer's CRS */
    int n_lines;
} route_read;

static int collect_route(run *r, void *ctx, OGRLayerH layer, OGRFeatureH f)
{
    (void)r;
    (void)layer;
    route_read *rr = ctx;
    OGRGeometryH g = fl_run_linear(OGR_F_StealGeometry(f));
    if (g && is_line_type(OGR_G_GetGeometryType(g)) && !OGR_G_IsEmpty(g)) {
        OGR_G_AddGeometryDirectly(rr->collection, g);
        rr->n_lines++;
    } else if (g) {
        OGR_G_DestroyGeometry(g);
    }
    return 1;
}

/* The first source layer with geometries, and its dataset in *in. */
static OGRLayerH first_geometry_layer(int n_src, GDALDatasetH *src, GDALDatasetH *in)
{
    for (int i = 0; i < n_src; i++)
        for (int k = 0; k < GDALDatasetGetLayerCount(src[i]); k++) {
            OGRLayerH l = GDALDatasetGetLayer(src[i], k);
            if (OGR_L_GetGeomType(l) != wkbNone) {
                *in = src[i];
                return l;
            }
        }
    return NULL;
}

/* Longitude and latitude of (x, y) given in srs. */
static int to_lonlat(OGRSpatialReferenceH srs, double *x, double *y)
{
    OGRSpatialReferenceH geog = OSRCloneGeogCS(srs);
    OSRSetAxisMappingStrategy(geog, OAMS_TRADITIONAL_GIS_ORDER);
    OGRCoordinateTransformationH ct = NULL;
    int ok = fl_srs_transform(srs, geog, &ct);
    if (ok && ct)
        ok = OCTTransform(ct, 1, x, y, NULL);
    OCTDestroyCoordinateTransformation(ct);
    fl_srs_release(geog);
    return ok;
}

/* Chooses the working CRS: -work_srs, or the reference CRS when it is
 * projected in metres, or a local transverse Mercator at the centre of
 * the route (or of the first source layer). */
static int choose_work_srs(run *r, const OGREnvelope *route_env, int n_src,
                           GDALDatasetH *src)
{
    const fl_warp_options *o = r->o;
    if (o->work_srs) {
        r->work = fl_srs_from_user("-work_srs", o->work_srs);
        if (!r->work)
            return 0;
        if (!OSRIsProjected(r->work)) {
            CPLError(CE_Failure, CPLE_IllegalArg,
                     "-work_srs %s: not a projected CRS (the distortion needs a plane "
                     "in metres, not degrees)",
                     o->work_srs);
            return 0;
        }
        return 1;
    }
    if (!r->ref) {
        CPLError(CE_Failure, CPLE_AppDefined,
                 "no input layer has a CRS to work in: use -s_srs or -work_srs");
        return 0;
    }
    if (fl_srs_is_metric_projected(r->ref)) {
        r->work = fl_srs_clone(r->ref);
        return 1;
    }
    double cx, cy;
    if (route_env) {
        cx = 0.5 * (route_env->MinX + route_env->MaxX);
        cy = 0.5 * (route_env->MinY + route_env->MaxY);
    } else {
        GDALDatasetH ds = NULL;
        OGRLayerH l = first_geometry_layer(n_src, src, &ds);
        OGREnvelope env;
        if (!l || OGR_L_GetExtent(l, &env, TRUE) != OGRERR_NONE) {
            CPLError(CE_Failure, CPLE_AppDefined,
                     "cannot find the centre of the data to choose a working CRS: "
                     "use -work_srs");
            return 0;
        }
        cx = 0.5 * (env.MinX + env.MaxX);
        cy = 0.5 * (env.MinY + env.MaxY);
    }
    if (!to_lonlat(r->ref, &cx, &cy)) {
        CPLError(CE_Failure, CPLE_AppDefined,
                 "cannot find the longitude and latitude of the data's centre in "
                 "%s: use -work_srs",
                 fl_srs_label(r->ref));
        return 0;
    }
    r->work = fl_srs_local_tm(r->ref, cx, cy);
    return 1;
}

/* ------------------------------------------------------------------ */
/* Free foci                                                            */
/* ------------------------------------------------------------------ */

/* A point from -coord_srs into the working CRS. */
static int cli_to_work(OGRCoordinateTransformationH ct, double *x, double *y,
                       const char *option)
{
    if (!ct || OCTTransform(ct, 1, x, y, NULL))
        return 1;
    CPLError(CE_Failure, CPLE_AppDefined, "%s: cannot transform %g %g into the working CRS",
             option, *x, *y);
    return 0;
}

static int add_cli_foci(run *r, OGRCoordinateTransformationH from_coord, double mpu)
{
    const fl_warp_options *o = r->o;
    for (size_t i = 0; i < o->n_points; i++) {
        const fl_cli_point *p = &o->points[i];
        double x = p->x, y = p->y;
        if (!cli_to_work(from_coord, &x, &y, "-focus_point"))
            return 0;
        fl_foci_add_point(&r->foci, x, y, fl_length_resolve(&p->r_old, o->scale, mpu),
                          fl_length_resolve(&p->r_new, o->scale, mpu));
    }
    for (size_t i = 0; i < o->n_lines; i++) {
        const fl_cli_line *l = &o->lines[i];
        double x1 = l->x1, y1 = l->y1, x2 = l->x2, y2 = l->y2;
        if (!cli_to_work(from_coord, &x1, &y1, "-focus_line") ||
            !cli_to_work(from_coord, &x2, &y2, "-focus_line"))
            return 0;
        if (x1 == x2 && y1 == y2) {
            CPLError(CE_Failure, CPLE_IllegalArg,
                     "-focus_line %g %g %g %g: zero length", l->x1, l->y1, l->x2, l->y2);
            return 0;
        }
        const double w_new = fl_length_resolve(&l->w_new, o->scale, mpu);
        fl_foci_add_segment(&r->foci, x1, y1, x2, y2,
                            fl_length_resolve(&l->w_old, o->scale, mpu), w_new,
                            o->has_damping ? r->damping : w_new);
    }
    return 1;
}

typedef struct foci_read {
    const char *path;
    OGRCoordinateTransformationH ct;
    int i_r_old, i_r_new, i_w_old, i_w_new, i_damping;
    long long n_ignored;
} foci_read;

/* A numeric field of a -foci feature; 0 after a CPLError. */
static int foci_field(const foci_read *fr, OGRFeatureH f, int i, const char *name,
                      double *out)
{
    if (i < 0 || !OGR_F_IsFieldSetAndNotNull(f, i)) {
        CPLError(CE_Failure, CPLE_AppDefined,
                 "-foci '%s': feature %lld has no value in field '%s'", fr->path,
                 (long long)OGR_F_GetFID(f), name);
        return 0;
    }
    *out = OGR_F_GetFieldAsDouble(f, i);
    return 1;
}

static int collect_foci(run *r, void *ctx, OGRLayerH layer, OGRFeatureH f)
{
    (void)layer;
    foci_read *fr = ctx;
    OGRGeometryH g = fl_run_linear(OGR_F_StealGeometry(f));
    if (!g || OGR_G_IsEmpty(g)) {
        OGR_G_DestroyGeometry(g);
        return 1;
    }
    int ok = !fr->ct || OGR_G_Transform(g, fr->ct) == OGRERR_NONE;
    const OGRwkbGeometryType t = wkbFlatten(OGR_G_GetGeometryType(g));
    double a, b, damping;
    if (!ok) {
        CPLError(CE_Failure, CPLE_AppDefined,
                 "-foci '%s': feature %lld cannot be transformed into the working CRS",
                 fr->path, (long long)OGR_F_GetFID(f));
    } else if (t == wkbPoint || t == wkbMultiPoint) {
        ok = foci_field(fr, f, fr->i_r_old, "r_old", &a) &&
             foci_field(fr, f, fr->i_r_new, "r_new", &b);
        for (int k = 0; ok && k < (t == wkbPoint ? 1 : OGR_G_GetGeometryCount(g)); k++) {
            OGRGeometryH p = t == wkbPoint ? g : OGR_G_GetGeometryRef(g, k);
            fl_foci_add_point(&r->foci, OGR_G_GetX(p, 0), OGR_G_GetY(p, 0), a, b);
        }
    } else if (t == wkbLineString || t == wkbMultiLineString) {
        ok = foci_field(fr, f, fr->i_w_old, "w_old", &a) &&
             foci_field(fr, f, fr->i_w_new, "w_new", &b);
        damping = r->o->has_damping ? r->damping : b;
        if (ok && fr->i_damping >= 0 && OGR_F_IsFieldSetAndNotNull(f, fr->i_damping))
            damping = OGR_F_GetFieldAsDouble(f, fr->i_damping);
        if (ok)
            fl_foci_add_lines(&r->foci, g, FL_FOCUS_LINE, a, b, damping);
    } else {
        fr->n_ignored++;
    }
    OGR_G_DestroyGeometry(g);
    return ok;
}

static int read_foci_datasource(run *r)
{
    const char *path = r->o->foci;
    GDALDatasetH ds = GDALOpenEx(path, GDAL_OF_VECTOR | GDAL_OF_VERBOSE_ERROR, NULL, NULL,
                                 NULL);
    if (!ds) {
        CPLError(CE_Failure, CPLE_OpenFailed, "-foci '%s': cannot open it: %s", path,
                 fl_last_error());
        return 0;
    }
    int ok = 1;
    for (int i = 0; ok && i < GDALDatasetGetLayerCount(ds); i++) {
        OGRLayerH l = GDALDatasetGetLayer(ds, i);
        if (OGR_L_GetGeomType(l) == wkbNone)
            continue;
        OGRSpatialReferenceH srs = fl_run_layer_srs(r, l, ds, 0);
        foci_read fr = {path, NULL, -1, -1, -1, -1, -1, 0};
        ok = srs && fl_srs_transform(srs, r->work, &fr.ct);
        fl_srs_release(srs);
        OGRFeatureDefnH defn = OGR_L_GetLayerDefn(l);
        fr.i_r_old = OGR_FD_GetFieldIndex(defn, "r_old");
        fr.i_r_new = OGR_FD_GetFieldIndex(defn, "r_new");
        fr.i_w_old = OGR_FD_GetFieldIndex(defn, "w_old");
        fr.i_w_new = OGR_FD_GetFieldIndex(defn, "w_new");
        fr.i_damping = OGR_FD_GetFieldIndex(defn, "damping");
        if (ok)
            ok = fl_run_for_each_feature(r, ds, l, collect_foci, &fr);
        if (fr.n_ignored)
            CPLError(CE_Warning, CPLE_AppDefined,
                     "-foci '%s': %lld features that are neither points nor lines "
                     "were ignored",
                     path, fr.n_ignored);
        OCTDestroyCoordinateTransformation(fr.ct);
    }
    GDALClose(ds);
    return ok;
}

/* ------------------------------------------------------------------ */
/* The frame and the model                                              */
/* ------------------------------------------------------------------ */

static int choose_frame(run *r, OGRCoordinateTransformationH from_coord, double frame[4])
{
    const fl_warp_options *o = r->o;
    OGREnvelope env;
    const int any = fl_foci_extent(&r->foci, 0, &env);
    if (o->has_frame) {
        memcpy(frame, o->frame, 4 * sizeof(double));
        if (from_coord && !OCTTransformBounds(from_coord, o->frame[0], o->frame[1],
                                              o->frame[2], o->frame[3], &frame[0],
                                              &frame[1], &frame[2], &frame[3], 21)) {
            CPLError(CE_Failure, CPLE_AppDefined,
                     "-frame: cannot transform it into the working CRS");
            return 0;
        }
    } else {
        /* The foci's box, grown by half its larger side, and by at least ten
         * new widths. */
        const double side = fmax(env.MaxX - env.MinX, env.MaxY - env.MinY);
        const double margin = fmax(0.5 * side, 10.0 * r->w_new);
        frame[0] = env.MinX - margin;
        frame[1] = env.MinY - margin;
        frame[2] = env.MaxX + margin;
        frame[3] = env.MaxY + margin;
    }
    OGREnvelope route;
    if (any && fl_foci_extent(&r->foci, 1, &route)) {
        if (route.MaxX <= frame[0] || route.MinX >= frame[2] || route.MaxY <= frame[1] ||
            route.MinY >= frame[3]) {
            CPLError(CE_Failure, CPLE_IllegalArg,
                     "the route (%.3f %.3f %.3f %.3f) lies outside the frame "
                     "(%.3f %.3f %.3f %.3f, working CRS)",
                     route.MinX, route.MinY, route.MaxX, route.MaxY, frame[0], frame[1],
                     frame[2], frame[3]);
            return 0;
        }
        if (route.MinX < frame[0] || route.MaxX > frame[2] || route.MinY < frame[1] ||
            route.MaxY > frame[3])
            CPLError(CE_Warning, CPLE_AppDefined,
                     "the route runs out of the frame: outside it nothing moves");
        const double smaller = fmin(frame[2] - frame[0], frame[3] - frame[1]);
        if (r->w_new >= smaller) {
            CPLError(CE_Failure, CPLE_IllegalArg,
                     "-width: the new width %g is too wide for the frame (%g x %g "
                     "working units)",
                     r->w_new, frame[2] - frame[0], frame[3] - frame[1]);
            return 0;
        }
    }
    return 1;
}

/* Lines of the -grid layer at most: beyond, a spacing is a slip (a
 * millimetre grid over a town is millions of warped lines). */
#define FL_GRID_MAX_LINES 20000.0

/* The grid's spacing in working units (-grid). */
static double grid_spacing(const run *r)
{
    return fl_length_resolve(&r->o->grid, r->o->scale, OSRGetLinearUnits(r->work, NULL));
}

/* Whether the -grid layer has a reasonable number of lines in the frame;
 * checked before anything is written. */
static int grid_fits(const run *r, const double frame[4])
{
    if (!r->o->has_grid)
        return 1;
    const double spacing = grid_spacing(r);
    const double w = frame[2] - frame[0], h = frame[3] - frame[1];
    const double lines = fl_display_grid_lines(frame, spacing);
    if (lines <= FL_GRID_MAX_LINES)
        return 1;
    CPLError(CE_Failure, CPLE_IllegalArg,
             "-grid: a line every %g working units across the frame (%.0f x %.0f) "
             "makes %.0f lines, more than %.0f; give a spacing of at least %.3g",
             spacing, w, h, lines, FL_GRID_MAX_LINES,
             (w + h) / (FL_GRID_MAX_LINES - 2.0));
    return 0;
}

/* ------------------------------------------------------------------ */
/* Copying layers                                                       */
/* ------------------------------------------------------------------ */

static void free_jobs(run *r)
{
    for (size_t i = 0; i < r->n_jobs; i++) {
        CPLFree(r->jobs[i].field_map);
        OCTDestroyCoordinateTransformation(r->jobs[i].to_work);
        OCTDestroyCoordinateTransformation(r->jobs[i].to_out);
    }
    CPLFree(r->jobs);
    r->jobs = NULL;
    r->n_jobs = 0;
}

/* Whether layer l of ds can be read: its definition and geometry type
 * come without a failure (a VRT layer whose source layer is missing says
 * so the first time it is looked at, and never again). 0 after a
 * CPLError naming the layer. */
static int layer_readable(GDALDatasetH ds, OGRLayerH l)
{
    CPLErrorReset();
    (void)OGR_L_GetLayerDefn(l);
    (void)OGR_L_GetGeomType(l);
    if (CPLGetLastErrorType() == CE_Failure) {
        CPLError(CE_Failure, CPLE_AppDefined, "cannot read layer '%s' of '%s': %s",
                 OGR_L_GetName(l), GDALGetDescription(ds), fl_last_error());
        return 0;
    }
    return 1;
}

/* Creates the output layer for src. */
static int add_job(run *r, GDALDatasetH ds, OGRLayerH src, int is_source)
{
    const fl_warp_options *o = r->o;
    if (!layer_readable(ds, src))
        return 0;
    OGRFeatureDefnH sdefn = OGR_L_GetLayerDefn(src);
    const OGRwkbGeometryType type = OGR_GT_GetLinear(OGR_L_GetGeomType(src));
    layer_job job;
    memset(&job, 0, sizeof job);
    job.src = src;
    job.ds = GDALGetDescription(ds);
    OGRSpatialReferenceH in_srs = NULL, out_srs = NULL;
    int ok = 1;
    if (type != wkbNone) {
        in_srs = fl_run_layer_srs(r, src, ds, is_source);
        ok = in_srs != NULL;
        out_srs = ok ? (o->t_srs ? fl_srs_from_user("-t_srs", o->t_srs) : fl_srs_clone(in_srs))
                     : NULL;
        ok = ok && out_srs && fl_srs_transform(in_srs, r->work, &job.to_work) &&
             fl_srs_transform(r->work, out_srs, &job.to_out);
    }
    const char *name = ok ? fl_output_layer_name(&r->out, OGR_L_GetName(src)) : NULL;
    if (ok) {
        job.dst = GDALDatasetCreateLayer(r->out.ds, name, out_srs, type, o->lco);
        if (!job.dst) {
            CPLError(CE_Failure, CPLE_AppDefined, "cannot create layer '%s' in '%s': %s",
                     name, r->out.dest, fl_last_error());
            ok = 0;
        }
    }
    const int n_fields = OGR_FD_GetFieldCount(sdefn);
    job.field_map = CPLMalloc((size_t)(n_fields + 1) * sizeof(int));
    for (int i = 0; ok && i < n_fields; i++)
        job.field_map[i] =
            fl_output_create_field(r->out.driver, job.dst, OGR_L_GetName(src),
                                   OGR_FD_GetFieldDefn(sdefn, i));
    /* a source field named like the output's FID column gives the FID */
    job.fid_field = -1;
    if (ok && OGR_L_GetFIDColumn(job.dst)[0])
        job.fid_field = OGR_FD_GetFieldIndex(sdefn, OGR_L_GetFIDColumn(job.dst));
    if (ok && type != wkbNone) {
        const int n_geom = OGR_FD_GetGeomFieldCount(sdefn);
        for (int i = 1; i < n_geom && OGR_L_TestCapability(job.dst, OLCCreateGeomField); i++)
            OGR_L_CreateGeomField(job.dst, OGR_FD_GetGeomFieldDefn(sdefn, i), TRUE);
        job.n_geom = OGR_FD_GetGeomFieldCount(OGR_L_GetLayerDefn(job.dst));
    }
    fl_srs_release(in_srs);
    fl_srs_release(out_srs);
    if (!ok) {
        CPLFree(job.field_map);
        OCTDestroyCoordinateTransformation(job.to_work);
        OCTDestroyCoordinateTransformation(job.to_out);
        return 0;
    }
    r->jobs = CPLRealloc(r->jobs, (r->n_jobs + 1) * sizeof *r->jobs);
    r->jobs[r->n_jobs++] = job;
    r->stats.n_layers++;
    return 1;
}

/* Commits the features written so far when the output has transactions
 * (SQLite-based formats write a feature a transaction otherwise), and
 * starts the next group when `again`. */
int fl_run_commit_group(run *r, int again)
{
    if (!r->in_transaction)
        return 1;
    r->in_transaction = 0;
    fl_first_failure first;
    fl_first_failure_push(&first);
    const OGRErr e = GDALDatasetCommitTransaction(r->out.ds);
    const char *why = fl_first_failure_pop(&first);
    if (e != OGRERR_NONE) {
        CPLError(CE_Failure, CPLE_FileIO, "writing '%s' failed: %s", r->dest,
                 first.failed ? why : fl_last_error());
        return 0;
    }
    r->in_transaction = again && GDALDatasetStartTransaction(r->out.ds, FALSE) == OGRERR_NONE;
    return 1;
}

/* Copies every layer of ds (or only `only`) through the model. */
static int copy_dataset(run *r, GDALDatasetH ds, OGRLayerH only, int is_source)
{
    const size_t first = r->n_jobs;
    const int n = only ? 1 : GDALDatasetGetLayerCount(ds);
    for (int i = 0; i < n; i++)
        if (!add_job(r, ds, only ? only : GDALDatasetGetLayer(ds, i), is_source))
            return 0;
    /* features in groups of FL_TRANSACTION_SIZE, as ogr2ogr does */
    r->in_transaction = GDALDatasetTestCapability(r->out.ds, ODsCTransactions) &&
                        GDALDatasetStartTransaction(r->out.ds, FALSE) == OGRERR_NONE;
    fl_run_start_batch(r);
    int ok = fl_run_for_each_feature(r, ds, only, fl_run_queue_feature, NULL) && fl_run_flush_batch(r);
    fl_run_drop_batch(r); /* what a failure left */
    if (ok) {
        ok = fl_run_commit_group(r, 0);
    } else if (r->in_transaction) {
        /* the output is discarded: what the rollback says would only hide
         * the failure's own message */
        r->in_transaction = 0;
        CPLPushErrorHandler(CPLQuietErrorHandler);
        GDALDatasetRollbackTransaction(r->out.ds);
        CPLPopErrorHandler();
    }
    /* these layers are done: forget them, so a later dataset with the same
     * layer handles cannot be confused with them */
    for (size_t i = first; i < r->n_jobs; i++)
        r->jobs[i].src = NULL;
    return ok;
}

/* ------------------------------------------------------------------ */
/* The run                                                              */
/* ------------------------------------------------------------------ */

static void fill_stats(run *r);

static int resolve_lengths(run *r)
{
    const fl_warp_options *o = r->o;
    const double mpu = OSRGetLinearUnits(r->work, NULL);
    r->w_old = fl_length_resolve(&o->w_old, o->scale, mpu);
    r->w_new = fl_length_resolve(&o->w_new, o->scale, mpu);
    r->damping = o->has_damping ? fl_length_resolve(&o->damping, o->scale, mpu) : r->w_new;
    r->tolerance = o->densify_none ? 0.0 : fl_length_resolve(&o->densify, o->scale, mpu);
    if (!(r->w_old > 0.0) || !(r->w_new >= r->w_old)) {
        CPLError(CE_Failure, CPLE_IllegalArg,
                 "-width %g %g: need 0 < old width <= new width", r->w_old, r->w_new);
        r->usage = 1;
        return 0;
    }
    if (!(r->damping >= 0.0)) {
        CPLError(CE_Failure, CPLE_IllegalArg, "-damping: must be >= 0, got %g", r->damping);
        r->usage = 1;
        return 0;
    }
    return 1;
}

/* GDAL_NUM_THREADS, as GDAL's drivers read it: ALL_CPUS (the default
 * here) or a count; 0 for every core. */
static int threads_from_config(void)
{
    const char *v = CPLGetConfigOption("GDAL_NUM_THREADS", "ALL_CPUS");
    if (EQUAL(v, "ALL_CPUS"))
        return 0;
    const int n = atoi(v);
    return n > 0 ? n : 0;
}

static int build(run *r, int n_src, GDALDatasetH *src)
{
    const fl_warp_options *o = r->o;
    r->n_threads = threads_from_config();
    if (o->s_srs && !(r->s_srs = fl_srs_from_user("-s_srs", o->s_srs)))
        return 0;
    /* every source layer looked at once before anything reads it: the
     * first look is the one that tells a broken layer */
    for (int i = 0; i < n_src; i++)
        for (int k = 0; k < GDALDatasetGetLayerCount(src[i]); k++)
            if (!layer_readable(src[i], GDALDatasetGetLayer(src[i], k)))
                return 0;
    if (!locate_route(r, n_src, src))
        return 0;

    /* The route, in its own CRS for now: its centre may choose the working CRS. */
    route_read rr = {OGR_G_CreateGeometry(wkbGeometryCollection), 0};
    OGREnvelope route_env;
    int ok = 1;
    if (r->route_layer) {
        r->ref = fl_run_layer_srs(r, r->route_layer, r->route_src_ds, r->route_src_ds != r->route_ds);
        interest_only(r->route_src_ds, r->route_layer);
        ok = r->ref && fl_run_for_each_feature(r, r->route_src_ds, r->route_layer, collect_route, &rr);
        interest_only(r->route_src_ds, NULL);
        if (ok && rr.n_lines == 0) {
            CPLError(CE_Failure, CPLE_AppDefined,
                     "the route layer '%s' of '%s' has no line geometries%s",
                     OGR_L_GetName(r->route_layer), GDALGetDescription(r->route_src_ds),
                     o->route_where ? " matching -route_where" : "");
            ok = 0;
        }
        if (ok)
            OGR_G_GetEnvelope(rr.collection, &route_env);
        /* the route layer may be a source: copy all of it, not just the route */
        if (o->route_where)
            OGR_L_SetAttributeFilter(r->route_layer, NULL);
    } else {
        GDALDatasetH ds = NULL;
        OGRLayerH l = first_geometry_layer(n_src, src, &ds);
        if (l)
            ok = (r->ref = fl_run_layer_srs(r, l, ds, 1)) != NULL;
    }
    ok = ok && choose_work_srs(r, r->route_layer ? &route_env : NULL, n_src, src) &&
         resolve_lengths(r);
    if (ok && !r->ref)
        r->ref = fl_srs_clone(r->work);

    if (ok && rr.n_lines) {
        OGRCoordinateTransformationH ct = NULL;
        ok = fl_srs_transform(r->ref, r->work, &ct) &&
             (!ct || OGR_G_Transform(rr.collection, ct) == OGRERR_NONE);
        OCTDestroyCoordinateTransformation(ct);
        if (ok && !fl_foci_add_lines(&r->foci, rr.collection, FL_FOCUS_ROUTE, r->w_old,
                                     r->w_new, r->damping)) {
            CPLError(CE_Failure, CPLE_AppDefined,
                     "the route layer '%s' of '%s' has no segment: its lines%s have no two "
                     "distinct vertices",
                     OGR_L_GetName(r->route_layer), GDALGetDescription(r->route_src_ds),
                     o->route_where ? " matching -route_where" : "");
            ok = 0;
        } else if (!ok)
            CPLError(CE_Failure, CPLE_AppDefined,
                     "the route cannot be transformed into the working CRS");
    }
    OGR_G_DestroyGeometry(rr.collection);

    OGRSpatialReferenceH coord = NULL;
    OGRCoordinateTransformationH from_coord = NULL;
    if (ok && o->coord_srs) {
        coord = fl_srs_from_user("-coord_srs", o->coord_srs);
        ok = coord && fl_srs_transform(coord, r->work, &from_coord);
    }
    ok = ok && add_cli_foci(r, from_coord, OSRGetLinearUnits(r->work, NULL)) &&
         (!o->foci || read_foci_datasource(r));
    if (ok && r->foci.n_lines == 0 && r->foci.n_points == 0) {
        CPLError(CE_Failure, CPLE_AppDefined,
                 "no foci: the route and the free foci given hold no usable line or "
                 "point");
        ok = 0;
    }
    /* the roundabouts matter to the flow (kept round) and to the quality
     * report (route information); the paper's blend alone never reads them */
    if (ok && o->roundabouts && r->foci.n_lines &&
        (o->blend == FL_BLEND_FLOW || o->report || o->conflicts || o->corridor))
        ok = fl_run_find_roundabouts(r, n_src, src);
    double frame[4];
    ok = ok && choose_frame(r, from_coord, frame) && grid_fits(r, frame);
    OCTDestroyCoordinateTransformation(from_coord);
    fl_srs_release(coord);
    if (!ok)
        return 0;
    r->model = fl_foci_build_model(&r->foci, frame);
    if (!r->model)
        return 0;
    fl_error err;
    if (fl_model_set_blend(r->model, (fl_blend)r->o->blend, &err) != FL_OK ||
        fl_model_set_separate_legs(r->model, r->o->separate_legs, &err) != FL_OK ||
        fl_model_set_zoom_turns(r->model, r->o->zoom_turns, &err) != FL_OK) {
        CPLError(CE_Failure, CPLE_AppDefined, "%s", err.message);
        return 0;
    }
    memcpy(r->stats.frame, frame, sizeof frame);
    return 1;
}

static void fill_stats(run *r)
{
    fl_warp_stats *s = &r->stats;
    fl_focus_info info;
    s->n_route_segments = s->n_free_lines = s->n_focus_points = 0;
    for (size_t i = 0; i < fl_model_focus_count(r->model); i++) {
        fl_model_focus(r->model, i, &info, NULL);
        if (info.kind == FL_FOCUS_ROUTE)
            s->n_route_segments++;
        else if (info.kind == FL_FOCUS_LINE)
            s->n_free_lines++;
        else
            s->n_focus_points++;
    }
    s->w_old = r->w_old;
    s->w_new = r->w_new;
    s->blend = (int)fl_model_get_blend(r->model);
    fl_model_legs_stats(r->model, &s->n_leg_runs, &s->n_leg_runs_moved);
    fl_model_legs_pieces(r->model, &s->n_leg_pieces, &s->n_leg_pieces_moved);
    fl_model_legs_sheared(r->model, &s->n_leg_pieces_sheared);
    fl_model_turns_stats(r->model, &s->n_acute_turns, &s->n_turns_zoomed,
                         &s->n_turns_zoomed_half);
    s->n_rings = fl_model_round_ring_count(r->model);
    s->n_rings_island = fl_model_roundabout_count(r->model);
    fl_model_roundabouts_stats(r->model, &s->n_rings_enlarged, &s->n_rings_together);
    s->damping = r->damping;
    s->densify = r->tolerance;
    s->n_vertices_in = (long long)r->warper.n_vertices_in;
    s->n_vertices_out = (long long)r->warper.n_vertices_out;
    s->n_non_finite = (long long)r->warper.n_non_finite;
    for (int i = 0; i < r->n_warpers; i++) {
        s->n_vertices_in += (long long)r->warpers[i].n_vertices_in;
        s->n_vertices_out += (long long)r->warpers[i].n_vertices_out;
        s->n_non_finite += (long long)r->warpers[i].n_non_finite;
    }
    const char *label = fl_srs_label(r->work);
    if (label[0] == '\'') {
        char *proj = NULL;
        OSRExportToProj4(r->work, &proj);
        label = CPLSPrintf("%s", proj ? proj : label);
        CPLFree(proj);
    }
    snprintf(s->work_srs, sizeof s->work_srs, "%s", label);
}

/* The quality report, before the features are read (it keeps a copy of
 * each as it was); its route comes once the model is set up. */
static int start_quality(run *r)
{
    const fl_warp_options *o = r->o;
    if (o->report) {
        /* written under this name at the end, renamed when the output is:
         * whether it can be is known now, before the warp */
        r->report_tmp = CPLStrdup(CPLSPrintf("%s.focusline-tmp-%ld", o->report,
                                             (long)CPLGetPID()));
        VSILFILE *fp = VSIFOpenL(r->report_tmp, "wb");
        if (!fp) {
            CPLError(CE_Failure, CPLE_FileIO, "-report '%s': cannot write it: %s", o->report,
                     VSIStrerror(errno));
            return 0;
        }
        VSIFCloseL(fp);
    }
    r->quality = fl_quality_new(r->model, r->w_old / 2.0, r->w_new / 2.0, r->tolerance,
                                r->n_threads);
    return 1;
}

int fl_run_model_ready(run *r)
{
    for (size_t i = 0; r->quality && i < r->foci.n_lines; i++) {
        const fl_foci_line *l = &r->foci.lines[i];
        if (l->kind != FL_FOCUS_ROUTE)
            continue;
        OGRGeometryH g = OGR_G_CreateGeometry(wkbLineString);
        OGR_G_SetPoints(g, (int)l->n, l->x, sizeof(double), l->y, sizeof(double), NULL, 0);
        const int ok = fl_quality_add_route(r->quality, g);
        OGR_G_DestroyGeometry(g);
        if (!ok)
            return 0;
    }
    return 1;
}

/* The quality layers of points (-conflicts). */
typedef enum { POINTS_CONFLICTS, POINTS_FOLDS, POINTS_CROSSINGS, POINTS_INVALID } points_kind;

/* The kind's fields (at most 5), their number. */
static int points_fields(points_kind kind, const char **names, OGRFieldType *types)
{
    static const char *const conflicts[] = {"source_layer", "source_fid", "d_before",
                                            "d_after", "moved"};
    static const OGRFieldType conflict_types[] = {OFTString, OFTInteger64, OFTReal, OFTReal,
                                                  OFTReal};
    static const char *const crossings[] = {"layer_a", "fid_a", "layer_b", "fid_b",
                                            "d_before"};
    static const OGRFieldType crossing_types[] = {OFTString, OFTInteger64, OFTString,
                                                  OFTInteger64, OFTReal};
    static const char *const invalid[] = {"source_layer", "source_fid", "reason"};
    static const OGRFieldType invalid_types[] = {OFTString, OFTInteger64, OFTString};
    static const struct {
        const char *const *names;
        const OGRFieldType *types;
        int count;
    } fields[] = {[POINTS_CONFLICTS] = {conflicts, conflict_types, 5},
                  [POINTS_FOLDS] = {NULL, NULL, 0},
                  [POINTS_CROSSINGS] = {crossings, crossing_types, 5},
                  [POINTS_INVALID] = {invalid, invalid_types, 3}};
    for (int i = 0; i < fields[kind].count; i++) {
        names[i] = fields[kind].names[i];
        types[i] = fields[kind].types[i];
    }
    return fields[kind].count;
}

/* A source feature's layer and fid into fields at and at + 1. */
static void set_source(OGRFeatureH f, int at, const char *layer, long long fid)
{
    OGR_F_SetFieldString(f, at, layer);
    OGR_F_SetFieldInteger64(f, at + 1, fid);
}

/* Feature i of the kind: its point (working CRS; NaN: none) and fields. */
static void points_feature(const fl_quality *q, points_kind kind, size_t i, OGRFeatureH f,
                           double *x, double *y)
{
    const char *la = NULL, *lb = NULL, *reason = NULL;
    long long fa = 0, fb = 0;
    double db = 0.0, da = 0.0, moved = 0.0;
    if (kind == POINTS_FOLDS) {
        fl_quality_fold(q, i, x, y);
    } else if (kind == POINTS_CONFLICTS) {
        fl_quality_intrusion(q, i, x, y, &db, &da, &moved, &la, &fa);
        set_source(f, 0, la, fa);
        OGR_F_SetFieldDouble(f, 2, db);
        OGR_F_SetFieldDouble(f, 3, da);
        OGR_F_SetFieldDouble(f, 4, moved);
    } else if (kind == POINTS_CROSSINGS) {
        fl_quality_crossing(q, i, x, y, &la, &fa, &lb, &fb, &db);
        set_source(f, 0, la, fa);
        set_source(f, 2, lb, fb);
        if (db >= 0.0)
            OGR_F_SetFieldDouble(f, 4, db);
    } else {
        fl_quality_invalid(q, i, x, y, &la, &fa, &reason);
        set_source(f, 0, la, fa);
        OGR_F_SetFieldString(f, 2, reason);
    }
}

/* The quality report's places of one kind as a layer of points. */
static int write_points_layer(run *r, const char *want, OGRSpatialReferenceH srs,
                              OGRCoordinateTransformationH ct, points_kind kind)
{
    const char *name = fl_output_layer_name(&r->out, want);
    OGRLayerH l = GDALDatasetCreateLayer(r->out.ds, name, srs, wkbPoint, r->o->lco);
    if (!l) {
        CPLError(CE_Failure, CPLE_AppDefined, "cannot create layer '%s': %s", name,
                 fl_last_error());
        return 0;
    }
    const char *names[5];
    OGRFieldType types[5];
    const int n_fields = points_fields(kind, names, types);
    for (int i = 0; i < n_fields; i++) {
        OGRFieldDefnH fd = OGR_Fld_Create(names[i], types[i]);
        OGR_L_CreateField(l, fd, TRUE);
        OGR_Fld_Destroy(fd);
    }
    const size_t n = kind == POINTS_CONFLICTS   ? fl_quality_intrusion_count(r->quality)
                     : kind == POINTS_FOLDS     ? fl_quality_fold_count(r->quality)
                     : kind == POINTS_CROSSINGS ? fl_quality_crossing_count(r->quality)
                                                : fl_quality_invalid_count(r->quality);
    int ok = 1;
    for (size_t i = 0; ok && i < n; i++) {
        OGRFeatureH f = OGR_F_Create(OGR_L_GetLayerDefn(l));
        double x, y;
        points_feature(r->quality, kind, i, f, &x, &y);
        if (isfinite(x) && isfinite(y)) {
            OGRGeometryH g = OGR_G_CreateGeometry(wkbPoint);
            OGR_G_SetPoint_2D(g, 0, x, y);
            if (ct)
                OGR_G_Transform(g, ct);
            OGR_F_SetGeometryDirectly(f, g);
        }
        ok = OGR_L_CreateFeature(l, f) == OGRERR_NONE;
        OGR_F_Destroy(f);
    }
    r->stats.n_layers++;
    return ok;
}

static int write_corridor_layer(run *r, OGRSpatialReferenceH srs,
                                OGRCoordinateTransformationH ct)
{
    OGRGeometryH g = fl_quality_corridor(r->quality);
    if (!g)
        return 1;
    const char *name = fl_output_layer_name(&r->out, "corridor");
    OGRLayerH l = GDALDatasetCreateLayer(r->out.ds, name, srs, wkbMultiPolygon, r->o->lco);
    if (!l) {
        OGR_G_DestroyGeometry(g);
        CPLError(CE_Failure, CPLE_AppDefined, "cannot create layer '%s': %s", name,
                 fl_last_error());
        return 0;
    }
    if (ct)
        OGR_G_Transform(g, ct);
    OGRFeatureH f = OGR_F_Create(OGR_L_GetLayerDefn(l));
    OGR_F_SetGeometryDirectly(f, OGR_G_ForceToMultiPolygon(g));
    const int ok = OGR_L_CreateFeature(l, f) == OGRERR_NONE;
    OGR_F_Destroy(f);
    r->stats.n_layers++;
    return ok;
}

/* The progress of what comes after the features, as GDALProgressFunc:
 * [0, 1] of the run's current span. */
static int CPL_STDCALL finish_progress(double done, const char *message, void *data)
{
    (void)message;
    return fl_run_progress(data, done);
}

/* Measures what needs every feature, writes the quality layers and the
 * report (under a temporary name, renamed with the output). */
static int finish_quality(run *r)
{
    const fl_warp_options *o = r->o;
    fill_stats(r);
    if (!fl_quality_finish(r->quality, &r->stats, finish_progress, r))
        return 0;
    if ((o->conflicts || o->corridor) && r->out.multi_layer) {
        OGRSpatialReferenceH srs =
            o->t_srs ? fl_srs_from_user("-t_srs", o->t_srs) : fl_srs_clone(r->ref);
        OGRCoordinateTransformationH ct = NULL;
        int ok = srs && fl_srs_transform(r->work, srs, &ct);
        if (ok && o->conflicts)
            ok = write_points_layer(r, "conflicts", srs, ct, POINTS_CONFLICTS) &&
                 write_points_layer(r, "folds", srs, ct, POINTS_FOLDS) &&
                 write_points_layer(r, "crossings", srs, ct, POINTS_CROSSINGS) &&
                 write_points_layer(r, "invalid_polygons", srs, ct, POINTS_INVALID);
        if (ok && o->corridor)
            ok = write_corridor_layer(r, srs, ct);
        OCTDestroyCoordinateTransformation(ct);
        fl_srs_release(srs);
        if (!ok)
            return 0;
    } else if (o->conflicts || o->corridor) {
        CPLError(CE_Warning, CPLE_AppDefined,
                 "the output format holds one layer: the conflicts, folds and corridor "
                 "layers are not written");
    }
    if (o->report && !fl_quality_write_json(r->quality, r->report_tmp, o->report, &r->stats))
        return 0;
    return 1;
}

/* Non-zero when path names the same file as one of the sources. */
static int is_a_source(const char *path, int n_src, GDALDatasetH *src)
{
    VSIStatBufL a, b;
    const int known = VSIStatL(path, &a) == 0;
    for (int i = 0; i < n_src; i++) {
        const char *name = GDALGetDescription(src[i]);
        if (EQUAL(name, path) ||
            (known && VSIStatL(name, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino))
            return 1;
    }
    return 0;
}

static int write_all(run *r, int n_src, GDALDatasetH *src, int *usage)
{
    const fl_warp_options *o = r->o;
    if (!fl_output_open(&r->out, r->dest, o->format, o->dsco, o->overwrite, usage))
        return 0;
    int n_layers = 0;
    for (int i = 0; i < n_src; i++)
        n_layers += GDALDatasetGetLayerCount(src[i]);
    if (!r->out.multi_layer && n_layers > 1) {
        CPLError(CE_Failure, CPLE_NotSupported,
                 "output '%s' (%s) holds one layer, but the sources have %d: write "
                 "to a format that holds several (GPKG), to a directory, or give "
                 "single-layer sources",
                 r->dest, GDALGetDriverShortName(r->out.driver), n_layers);
        *usage = 1;
        return 0;
    }
    /* the model is set up in the background while the output's layers are
     * made and the first features read (feature_batch.c waits for it); the
     * flow model's set-up is the first part of the progress */
    if (!fl_run_progress(r, 0.0))
        return 0; /* nothing started yet */
    r->setup_share = fl_model_get_blend(r->model) == FL_BLEND_FLOW ? FL_SETUP_SHARE : 0.0;
    if (!fl_run_prepare_start(r))
        return 0;
    fl_geom_warper_init(&r->warper, r->model, r->tolerance);
    /* the route layer is written too, when it is not one of the sources */
    const int route_too =
        r->route_ds && r->out.multi_layer && !is_a_source(r->o->route, n_src, src);
    const int parts = n_src + route_too;
    /* what needs every feature (the grid, the report's folds and
     * crossings) comes last; with a report it takes about a third of
     * Munich's run */
    const double finish = r->quality ? 0.3 : 0.05;
    /* of it, the grid's lines take a quarter when a report follows */
    const double grid_share = o->has_grid && r->out.multi_layer
                                  ? (r->quality ? finish / 4.0 : finish)
                                  : 0.0;
    int ok = 1;
    for (int i = 0; ok && i < parts; i++) {
        r->progress_span = (1.0 - finish - r->setup_share) / parts;
        r->progress_base = r->setup_share + r->progress_span * i;
        ok = fl_run_progress(r, 0.0) && (i < n_src ? copy_dataset(r, src[i], NULL, 1)
                                            : copy_dataset(r, r->route_ds, r->route_layer, 0));
    }
    ok = ok && fl_run_await_model(r); /* awaited already, unless no feature came */
    if (ok && r->out.multi_layer) {
        OGRSpatialReferenceH srs =
            o->t_srs ? fl_srs_from_user("-t_srs", o->t_srs) : fl_srs_clone(r->ref);
        OGRCoordinateTransformationH ct = NULL;
        ok = srs && fl_srs_transform(r->work, srs, &ct);
        int n = ok ? fl_display_write_foci(&r->out, r->model, srs, ct, o->lco) : -1;
        ok = n >= 0;
        r->stats.n_layers += ok ? n : 0;
        if (ok && o->has_grid) {
            r->progress_base = 1.0 - finish;
            r->progress_span = grid_share;
            const double spacing = grid_spacing(r);
            ok = fl_display_write_grid(&r->out, r->model, spacing,
                                       r->tolerance > 0.0 ? r->tolerance : spacing / 100.0,
                                       srs, ct, o->lco, finish_progress, r) > 0;
            r->stats.n_layers += ok;
        }
        OCTDestroyCoordinateTransformation(ct);
        fl_srs_release(srs);
    } else if (ok && (o->has_grid || r->route_ds)) {
        CPLError(CE_Warning, CPLE_AppDefined,
                 "the output format holds one layer: the route, foci and grid "
                 "layers are not written");
    }
    if (ok && r->quality) {
        r->progress_base = 1.0 - finish + grid_share;
        r->progress_span = finish - grid_share;
        ok = finish_quality(r);
    }
    r->progress_base = 0.0;
    r->progress_span = 1.0;
    return ok && fl_run_progress(r, 1.0);
}

/* A run needs a route or a free focus; a usage error otherwise. */
static int has_foci(const fl_warp_options *o)
{
    if (o->route || o->route_layer || o->foci || o->n_points || o->n_lines)
        return 1;
    CPLError(CE_Failure, CPLE_IllegalArg,
             "nothing to distort: give a route (-route or -route_layer) or free foci "
             "(-focus_point, -focus_line, -foci)");
    return 0;
}

/* Releases what a run holds (not the run itself). */
static void release(run *r)
{
    fl_run_prepare_stop(r); /* before the model goes */
    free_jobs(r);
    fl_geom_warper_clear(&r->warper);
    fl_run_free_batch(r);
    fl_model_free(r->model);
    fl_foci_clear(&r->foci);
    for (size_t i = 0; i < r->n_rings; i++)
        CPLFree(r->rings[i].layer);
    CPLFree(r->rings);
    fl_srs_release(r->s_srs);
    fl_srs_release(r->ref);
    fl_srs_release(r->work);
    if (r->route_ds)
        GDALClose(r->route_ds);
}

GDALDatasetH fl_warp_dataset(const char *dest, GDALDatasetH dst_ds, int n_src,
                             GDALDatasetH *src, const fl_warp_options *o, int *usage_error)
{
    if (usage_error)
        *usage_error = 0;
    if (!o || !dest || dst_ds || n_src < 1 || !src) {
        if (usage_error)
            *usage_error = 1;
        CPLError(CE_Failure, CPLE_IllegalArg, "%s",
                 dst_ds ? "fl_warp_dataset: writing into an existing dataset is not "
                          "supported"
                        : "fl_warp_dataset: need options, a destination and sources");
        return NULL;
    }
    if (!has_foci(o)) {
        if (usage_error)
            *usage_error = 1;
        return NULL;
    }

    run r;
    memset(&r, 0, sizeof r);
    r.o = o;
    r.dest = dest;
    /* GDAL's errors held while the run goes on: the last failure becomes
     * the run's message, warnings are passed on after */
    fl_captured cap;
    fl_capture_push(&cap);

    GDALDatasetH result = NULL;
    int usage = 0;
    if (build(&r, n_src, src) && (!(o->report || o->conflicts || o->corridor) ||
                                  start_quality(&r)) &&
        write_all(&r, n_src, src, &usage)) {
        fill_stats(&r);
        if (r.stats.n_invalid)
            CPLError(CE_Warning, CPLE_AppDefined,
                     "%lld source polygons were invalid (written warped all the same)",
                     r.stats.n_invalid);
        if (r.stats.n_non_finite)
            CPLError(CE_Warning, CPLE_AppDefined,
                     "%lld vertices with NaN or infinite coordinates were left as they are",
                     r.stats.n_non_finite);
        if (r.n_unprojected)
            CPLError(CE_Warning, CPLE_AppDefined,
                     "%lld geometries could not be reprojected and were written unwarped",
                     r.n_unprojected);
        result = fl_output_commit(&r.out);
        if (result && r.report_tmp && VSIRename(r.report_tmp, o->report) != 0) {
            CPLError(CE_Failure, CPLE_FileIO, "-report '%s': cannot write it", o->report);
            GDALClose(result);
            result = NULL;
        }
    }
    if (r.report_tmp) {
        VSIUnlink(r.report_tmp); /* fails once renamed, as it should */
        CPLFree(r.report_tmp);
    }
    fl_run_prepare_stop(&r); /* a failed run may leave it running */
    fl_quality_free(r.quality);
    fl_output_abandon(&r.out); /* after a commit, only frees what is left */
    usage = usage || r.usage;

    release(&r);
    if (o->stats && result)
        *o->stats = r.stats;

    fl_capture_pop(&cap);
    if (!result)
        CPLError(CE_Failure, cap.failure ? cap.failure_no : CPLE_AppDefined, "%s",
                 cap.failure ? cap.failure : "the run failed");
    fl_capture_clear(&cap);
    if (usage_error)
        *usage_error = usage;
    return result;
}

/* ------------------------------------------------------------------ */
/* Runs that others drive (the OGR driver's warped views)               */
/* ------------------------------------------------------------------ */

fl_run *fl_run_open(const fl_warp_options *o, int n_src, GDALDatasetH *src)
{
    if (!has_foci(o))
        return NULL;
    run *r = CPLCalloc(1, sizeof *r);
    r->o = o;
    if (!build(r, n_src, src)) {
        fl_run_close(r);
        return NULL;
    }
    if (!fl_run_prepare_start(r) || !fl_run_await_model(r)) {
        fl_run_close(r);
        return NULL;
    }
    fl_geom_warper_init(&r->warper, r->model, r->tolerance);
    fill_stats(r);
    return r;
}

void fl_run_close(fl_run *r)
{
    if (!r)
        return;
    release(r);
    CPLFree(r);
}

const fl_model *fl_run_model(const fl_run *r)
{
    return r->model;
}

const fl_warp_stats *fl_run_stats(const fl_run *r)
{
    return &r->stats;
}

double fl_run_metres_per_unit(const fl_run *r)
{
    return OSRGetLinearUnits(r->work, NULL);
}

int fl_run_layer_prepare(fl_run *r, GDALDatasetH ds, OGRLayerH layer, int is_source,
                         fl_run_layer *out)
{
    memset(out, 0, sizeof *out);
    if (OGR_L_GetGeomType(layer) == wkbNone)
        return 1;
    OGRSpatialReferenceH in = fl_run_layer_srs(r, layer, ds, is_source);
    if (!in)
        return 0;
    out->srs = r->o->t_srs ? fl_srs_from_user("-t_srs", r->o->t_srs) : fl_srs_clone(in);
    const int ok = out->srs && fl_srs_transform(in, r->work, &out->to_work) &&
                   fl_srs_transform(r->work, out->srs, &out->to_out);
    fl_srs_release(in);
    if (!ok)
        fl_run_layer_clear(out);
    return ok;
}

void fl_run_layer_clear(fl_run_layer *l)
{
    OCTDestroyCoordinateTransformation(l->to_work);
    OCTDestroyCoordinateTransformation(l->to_out);
    fl_srs_release(l->srs);
    memset(l, 0, sizeof *l);
}

OGRGeometryH fl_run_warp(fl_run *r, const fl_run_layer *l, OGRGeometryH g)
{
    layer_job job;
    memset(&job, 0, sizeof job);
    job.to_work = l->to_work;
    job.to_out = l->to_out;
    return fl_run_warp_geometry(r, &job, g, -1);
}

OGRSpatialReferenceH fl_run_display_srs(const fl_run *r, OGRCoordinateTransformationH *ct)
{
    OGRSpatialReferenceH srs =
        r->o->t_srs ? fl_srs_from_user("-t_srs", r->o->t_srs) : fl_srs_clone(r->ref);
    if (srs && !fl_srs_transform(r->work, srs, ct)) {
        fl_srs_release(srs);
        return NULL;
    }
    return srs;
}
