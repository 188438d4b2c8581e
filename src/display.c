/*
 * display.c: the extra layers for display: the foci used, with their
 * parameters, and the warped grid of the paper's Figure 7.
 */
#include "fl_display.h"
#include "fl_ogr_internal.h"

#include <cpl_conv.h>
#include <cpl_error.h>

#include <math.h>

static OGRLayerH create_layer(fl_output *out, const char *want,
                              OGRSpatialReferenceH srs, OGRwkbGeometryType type,
                              char **lco)
{
    const char *name = fl_output_layer_name(out, want);
    OGRLayerH l = GDALDatasetCreateLayer(out->ds, name, srs, type, lco);
    if (!l)
        CPLError(CE_Failure, CPLE_AppDefined, "cannot create layer '%s': %s", name,
                 fl_last_error());
    return l;
}

static int add_field(OGRLayerH l, const char *name, OGRFieldType type)
{
    OGRFieldDefnH fd = OGR_Fld_Create(name, type);
    const OGRErr e = OGR_L_CreateField(l, fd, TRUE);
    OGR_Fld_Destroy(fd);
    if (e != OGRERR_NONE)
        CPLError(CE_Failure, CPLE_AppDefined, "cannot create field '%s'", name);
    return e == OGRERR_NONE;
}

/* Reprojects g, and writes it with the feature f (which it destroys). */
static int write_display_feature(OGRLayerH l, OGRFeatureH f, OGRGeometryH g,
                 OGRCoordinateTransformationH ct)
{
    if (ct)
        OGR_G_Transform(g, ct);
    OGR_F_SetGeometryDirectly(f, g);
    const OGRErr e = OGR_L_CreateFeature(l, f);
    OGR_F_Destroy(f);
    if (e != OGRERR_NONE)
        CPLError(CE_Failure, CPLE_AppDefined, "cannot write a feature of layer '%s'",
                 OGR_L_GetName(l));
    return e == OGRERR_NONE;
}

int fl_display_write_foci(fl_output *out, const fl_model *model,
                          OGRSpatialReferenceH srs, OGRCoordinateTransformationH ct,
                          char **lco)
{
    const size_t n = fl_model_focus_count(model);
    size_t n_lines = 0, n_points = 0;
    fl_focus_info info;
    for (size_t i = 0; i < n; i++) {
        fl_model_focus(model, i, &info, NULL);
        if (info.kind == FL_FOCUS_POINT)
            n_points++;
        else
            n_lines++;
    }
    int written = 0;
    OGRLayerH lines = NULL, points = NULL;
    if (n_lines) {
        lines = create_layer(out, "focus_lines", srs, wkbLineString, lco);
        if (!lines || !add_field(lines, "kind", OFTString) ||
            !add_field(lines, "w_old", OFTReal) || !add_field(lines, "w_new", OFTReal) ||
            !add_field(lines, "damping", OFTReal))
            return -1;
        written++;
    }
    if (n_points) {
        points = create_layer(out, "focus_points", srs, wkbPoint, lco);
        if (!points || !add_field(points, "r_old", OFTReal) ||
            !add_field(points, "r_new", OFTReal))
            return -1;
        written++;
    }
    for (size_t i = 0; i < n; i++) {
        fl_model_focus(model, i, &info, NULL);
        OGRLayerH l = info.kind == FL_FOCUS_POINT ? points : lines;
        OGRFeatureH f = OGR_F_Create(OGR_L_GetLayerDefn(l));
        OGRGeometryH g;
        if (info.kind == FL_FOCUS_POINT) {
            g = OGR_G_CreateGeometry(wkbPoint);
            OGR_G_SetPoint_2D(g, 0, info.x1, info.y1);
            OGR_F_SetFieldDouble(f, 0, info.w_old);
            OGR_F_SetFieldDouble(f, 1, info.w_new);
        } else {
            g = OGR_G_CreateGeometry(wkbLineString);
            OGR_G_AddPoint_2D(g, info.x1, info.y1);
            OGR_G_AddPoint_2D(g, info.x2, info.y2);
            OGR_F_SetFieldString(f, 0, info.kind == FL_FOCUS_ROUTE ? "route" : "line");
            OGR_F_SetFieldDouble(f, 1, info.w_old);
            OGR_F_SetFieldDouble(f, 2, info.w_new);
            OGR_F_SetFieldDouble(f, 3, info.damping);
        }
        if (!write_display_feature(l, f, g, ct))
            return -1;
    }
    return written;
}

/* Lines of constant coordinate every spacing from lo to hi, less one. */
static long grid_steps(double lo, double hi, double spacing)
{
    return (long)floor((hi - lo) / spacing + 1e-9);
}

double fl_display_grid_lines(const double frame[4], double spacing)
{
    return (double)grid_steps(frame[0], frame[2], spacing) +
           (double)grid_steps(frame[1], frame[3], spacing) + 2.0;
}

int fl_display_write_grid(fl_output *out, const fl_model *model, double spacing,
                          double tolerance, OGRSpatialReferenceH srs,
                          OGRCoordinateTransformationH ct, char **lco,
                          GDALProgressFunc progress, void *progress_data)
{
    OGRLayerH l = create_layer(out, "grid", srs, wkbLineString, lco);
    if (!l || !add_field(l, "axis", OFTString) || !add_field(l, "value", OFTReal))
        return -1;
    double frame[4];
    fl_model_frame(model, &frame[0], &frame[1], &frame[2], &frame[3]);
    fl_path path;
    fl_path_init(&path);
    int ok = 1;
    const double lines = fl_display_grid_lines(frame, spacing);
    double done = 0.0;
    for (int axis = 0; axis < 2 && ok; axis++) {
        const double lo = frame[axis], hi = frame[axis + 2];
        const double from = frame[1 - axis], to = frame[3 - axis];
        const long steps = grid_steps(lo, hi, spacing);
        for (long k = 0; k <= steps && ok; k++, done++) {
            if (progress && !progress(done / lines, "", progress_data)) {
                ok = 0; /* the callback said why */
                break;
            }
            const double v = lo + (double)k * spacing;
            const double x[2] = {axis == 0 ? v : from, axis == 0 ? v : to};
            const double y[2] = {axis == 0 ? from : v, axis == 0 ? to : v};
            if (fl_warp_densify(model, x, sizeof x[0], y, sizeof y[0], 2, tolerance, 0,
                                &path, NULL, NULL) != FL_OK) {
                CPLError(CE_Failure, CPLE_OutOfMemory, "grid: out of memory");
                ok = 0;
                break;
            }
            OGRGeometryH g = OGR_G_CreateGeometry(wkbLineString);
            OGR_G_SetPoints(g, (int)path.n, path.x, sizeof(double), path.y,
                            sizeof(double), NULL, 0);
            OGRFeatureH f = OGR_F_Create(OGR_L_GetLayerDefn(l));
            OGR_F_SetFieldString(f, 0, axis == 0 ? "x" : "y");
            OGR_F_SetFieldDouble(f, 1, v);
            ok = write_display_feature(l, f, g, ct);
        }
    }
    fl_path_free(&path);
    return ok ? 1 : -1;
}
