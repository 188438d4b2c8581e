/*
 * view.c: a warped map as read-only OGR layers, warped as they are read
 * (the core of the OGR driver; focusline_view.h).
 */
#include "focusline_view.h"

#include "fl_description.h"
#include "fl_display.h"
#include "fl_run.h"
#include "fl_srs.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>

#include <string.h>

struct fl_view_layer {
    fl_view *view;
    char *name;
    GDALDatasetH ds;      /* where the layer is read from */
    GDALDatasetH own_ds;  /* opened for this layer alone (dataset order) */
    OGRLayerH src;
    OGRFeatureDefnH defn;
    int warped;           /* 0 for display layers, read as they are */
    fl_run_layer how;
};

struct fl_view {
    fl_warp_options *options;
    fl_warp_options_for_binary bin;
    GDALDatasetH *src;
    int n_src;
    fl_run *run;
    GDALDatasetH display; /* in memory: focus_lines, focus_points, grid */
    fl_view_layer *layers;
    int n_layers;
    char **names;
};

int fl_view_identify(const char *name, const char *header, int header_len)
{
    return fl_description_identify(name, header, header_len);
}

static void clear_layer(fl_view_layer *l)
{
    CPLFree(l->name);
    if (l->defn)
        OGR_FD_Release(l->defn);
    if (l->own_ds)
        GDALClose(l->own_ds);
    fl_run_layer_clear(&l->how);
}

void fl_view_close(fl_view *v)
{
    if (!v)
        return;
    for (int i = 0; i < v->n_layers; i++)
        clear_layer(&v->layers[i]);
    CPLFree(v->layers);
    if (v->display)
        GDALClose(v->display);
    fl_run_close(v->run);
    for (int i = 0; i < v->n_src; i++)
        if (v->src[i])
            GDALClose(v->src[i]);
    CPLFree(v->src);
    fl_warp_options_free(v->options);
    fl_warp_options_for_binary_clear(&v->bin);
    CSLDestroy(v->names);
    CPLFree(v);
}

/* The definition of a warped layer: the source's fields, linear geometry
 * types in the output CRS. */
static OGRFeatureDefnH warped_defn(const char *name, OGRLayerH src, OGRSpatialReferenceH srs)
{
    OGRFeatureDefnH in = OGR_L_GetLayerDefn(src);
    OGRFeatureDefnH out = OGR_FD_Create(name);
    OGR_FD_Reference(out);
    for (int i = 0; i < OGR_FD_GetFieldCount(in); i++)
        OGR_FD_AddFieldDefn(out, OGR_FD_GetFieldDefn(in, i));
    OGR_FD_DeleteGeomFieldDefn(out, 0);
    for (int i = 0; i < OGR_FD_GetGeomFieldCount(in); i++) {
        OGRGeomFieldDefnH g = OGR_FD_GetGeomFieldDefn(in, i);
        OGRGeomFieldDefnH c = OGR_GFld_Create(OGR_GFld_GetNameRef(g),
                                              OGR_GT_GetLinear(OGR_GFld_GetType(g)));
        OGR_GFld_SetSpatialRef(c, srs);
        OGR_FD_AddGeomFieldDefn(out, c);
        OGR_GFld_Destroy(c);
    }
    return out;
}

static int add_layer(fl_view *v, GDALDatasetH ds, OGRLayerH src, int warped)
{
    v->layers = CPLRealloc(v->layers, (size_t)(v->n_layers + 1) * sizeof *v->layers);
    fl_view_layer *l = &v->layers[v->n_layers];
    memset(l, 0, sizeof *l);
    l->view = v;
    l->ds = ds;
    l->src = src;
    l->warped = warped;
    l->name = CPLStrdup(fl_unique_name(&v->names, OGR_L_GetName(src)));
    if (warped && !fl_run_layer_prepare(v->run, ds, src, 1, &l->how)) {
        clear_layer(l);
        return 0;
    }
    if (warped) {
        l->defn = warped_defn(l->name, src, l->how.srs);
    } else {
        l->defn = OGR_L_GetLayerDefn(src);
        OGR_FD_Reference(l->defn);
    }
    /* formats read in dataset order (OSM) get a dataset of their own per
     * layer, read from the start, skipping the other layers' features */
    if (warped && GDALDatasetTestCapability(ds, ODsCRandomLayerRead)) {
        l->own_ds = GDALOpenEx(GDALGetDescription(ds), GDAL_OF_VECTOR | GDAL_OF_VERBOSE_ERROR,
                               NULL, (const char *const *)v->bin.open_options, NULL);
        l->src = l->own_ds ? GDALDatasetGetLayerByName(l->own_ds, OGR_L_GetName(src)) : NULL;
        if (!l->src) {
            CPLError(CE_Failure, CPLE_OpenFailed, "cannot reopen '%s' for layer '%s'",
                     GDALGetDescription(ds), OGR_L_GetName(src));
            clear_layer(l);
            return 0;
        }
        l->ds = l->own_ds;
    }
    v->n_layers++;
    return 1;
}

/* The display layers, computed once into a dataset in memory. */
static int add_display_layers(fl_view *v)
{
    v->display = GDALCreate(GDALGetDriverByName("Memory"), "focusline-display", 0, 0, 0,
                            GDT_Unknown, NULL);
    if (!v->display) {
        CPLError(CE_Failure, CPLE_AppDefined, "cannot create the display layers in memory");
        return 0;
    }
    OGRCoordinateTransformationH ct = NULL;
    OGRSpatialReferenceH srs = fl_run_display_srs(v->run, &ct);
    fl_output out;
    memset(&out, 0, sizeof out);
    out.ds = v->display;
    out.names = CSLDuplicate(v->names);
    const int first = CSLCount(out.names);
    int ok = srs && fl_display_write_foci(&out, fl_run_model(v->run), srs, ct, NULL) >= 0;
    if (ok && v->options->has_grid) {
        const fl_warp_stats *s = fl_run_stats(v->run);
        const double spacing = fl_length_resolve(&v->options->grid, v->options->scale,
                                                 fl_run_metres_per_unit(v->run));
        ok = fl_display_write_grid(&out, fl_run_model(v->run), spacing,
                                   s->densify > 0.0 ? s->densify : spacing / 100.0, srs, ct,
                                   NULL, NULL, NULL) > 0;
    }
    OCTDestroyCoordinateTransformation(ct);
    fl_srs_release(srs);
    for (int i = first; ok && out.names[i]; i++) {
        OGRLayerH l = GDALDatasetGetLayerByName(v->display, out.names[i]);
        ok = l && add_layer(v, v->display, l, 0);
    }
    CSLDestroy(out.names);
    return ok;
}

/* Opens the view; after a CPLError NULL. Errors are held (fl_captured)
 * by fl_view_open, which gives the last one with the description's name. */
static fl_view *open_view(char **args)
{
    /* the program's parser takes a destination before the sources: a
     * placeholder, never written */
    char **with_dest = CSLInsertString(args, 0, "/vsimem/focusline-view-unused");
    fl_view *v = CPLCalloc(1, sizeof *v);
    v->options = fl_warp_options_new(with_dest, &v->bin);
    CSLDestroy(with_dest);
    if (!v->options) {
        fl_view_close(v);
        return NULL;
    }
    v->n_src = CSLCount(v->bin.sources);
    v->src = CPLCalloc((size_t)v->n_src, sizeof *v->src);
    for (int i = 0; i < v->n_src; i++) {
        v->src[i] = GDALOpenEx(v->bin.sources[i], GDAL_OF_VECTOR | GDAL_OF_VERBOSE_ERROR, NULL,
                               (const char *const *)v->bin.open_options, NULL);
        if (!v->src[i]) {
            CPLError(CE_Failure, CPLE_OpenFailed, "cannot open source '%s': %s",
                     v->bin.sources[i], CPLSPrintf("%s", CPLGetLastErrorMsg()));
            fl_view_close(v);
            return NULL;
        }
    }
    v->run = fl_run_open(v->options, v->n_src, v->src);
    int ok = v->run != NULL;
    for (int i = 0; ok && i < v->n_src; i++)
        for (int k = 0; ok && k < GDALDatasetGetLayerCount(v->src[i]); k++)
            ok = add_layer(v, v->src[i], GDALDatasetGetLayer(v->src[i], k), 1);
    ok = ok && add_display_layers(v);
    if (!ok) {
        fl_view_close(v);
        return NULL;
    }
    return v;
}

fl_view *fl_view_open(const char *name)
{
    char **args = fl_description_to_argv(name);
    if (!args)
        return NULL;
    /* one message, naming the description: not GDAL's and then ours */
    fl_captured cap;
    fl_capture_push(&cap);
    fl_view *v = open_view(args);
    fl_capture_pop(&cap);
    if (!v)
        CPLError(CE_Failure, cap.failure ? cap.failure_no : CPLE_AppDefined, "%s: %s", name,
                 cap.failure ? cap.failure : "cannot open it");
    fl_capture_clear(&cap);
    return v;
}

int fl_view_layer_count(const fl_view *v)
{
    return v ? v->n_layers : 0;
}

fl_view_layer *fl_view_layer_at(fl_view *v, int i)
{
    return v && i >= 0 && i < v->n_layers ? &v->layers[i] : NULL;
}

const char *fl_view_layer_name(const fl_view_layer *l)
{
    return l->name;
}

OGRFeatureDefnH fl_view_layer_defn(fl_view_layer *l)
{
    return l->defn;
}

void fl_view_layer_reset(fl_view_layer *l)
{
    if (l->own_ds)
        GDALDatasetResetReading(l->own_ds);
    else
        OGR_L_ResetReading(l->src);
}

/* The source feature f, warped into the view's definition (f consumed). */
static OGRFeatureH warp_feature(fl_view_layer *l, OGRFeatureH f)
{
    if (!l->warped)
        return f;
    OGRFeatureH out = OGR_F_Create(l->defn);
    const int n_geom = OGR_F_GetGeomFieldCount(f);
    OGRGeometryH geoms[16];
    const int n = n_geom < 16 ? n_geom : 16;
    for (int i = 0; i < n; i++)
        geoms[i] = OGR_F_StealGeometryEx(f, i);
    OGR_F_SetFrom(out, f, TRUE); /* the attributes (geometries stolen above) */
    OGR_F_SetFID(out, OGR_F_GetFID(f));
    OGR_F_Destroy(f);
    int ok = 1;
    for (int i = 0; i < n; i++) {
        OGRGeometryH g = geoms[i] && ok ? fl_run_warp(l->view->run, &l->how, geoms[i]) : NULL;
        if (geoms[i] && !g && ok) {
            ok = 0;
            continue;
        }
        if (!ok)
            OGR_G_DestroyGeometry(geoms[i]);
        else
            OGR_F_SetGeomFieldDirectly(out, i, g);
    }
    if (!ok) {
        OGR_F_Destroy(out);
        return NULL;
    }
    return out;
}

OGRFeatureH fl_view_layer_next(fl_view_layer *l)
{
    OGRFeatureH f = NULL;
    if (l->own_ds) {
        OGRLayerH from = NULL;
        while ((f = GDALDatasetGetNextFeature(l->own_ds, &from, NULL, NULL, NULL)) &&
               from != l->src)
            OGR_F_Destroy(f);
    } else {
        f = OGR_L_GetNextFeature(l->src);
    }
    return f ? warp_feature(l, f) : NULL;
}

OGRFeatureH fl_view_layer_get(fl_view_layer *l, GIntBig fid)
{
    OGRFeatureH f = OGR_L_GetFeature(l->src, fid);
    return f ? warp_feature(l, f) : NULL;
}

GIntBig fl_view_layer_feature_count(fl_view_layer *l, int force)
{
    return OGR_L_GetFeatureCount(l->src, force);
}

OGRErr fl_view_layer_set_attribute_filter(fl_view_layer *l, const char *where)
{
    return OGR_L_SetAttributeFilter(l->src, where);
}

int fl_view_layer_random_read(const fl_view_layer *l)
{
    return !l->own_ds && OGR_L_TestCapability(l->src, OLCRandomRead);
}
