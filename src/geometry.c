/*
 * geometry.c: warping one OGR geometry in place, part by part, with
 * densification of lines and rings and Z and M carried along.
 */
#include "fl_geometry.h"

#include <cpl_conv.h>

#include <string.h>

void fl_geom_warper_init(fl_geom_warper *w, const fl_model *model,
                         double tolerance)
{
    memset(w, 0, sizeof *w);
    w->model = model;
    w->tolerance = tolerance;
    fl_path_init(&w->path);
}

void fl_geom_warper_clear(fl_geom_warper *w)
{
    if (!w)
        return;
    fl_path_free(&w->path);
    CPLFree(w->x);
    CPLFree(w->y);
    CPLFree(w->z);
    CPLFree(w->m);
    w->x = w->y = w->z = w->m = NULL;
    w->capacity = 0;
}

/* Makes the scratch arrays hold n values each. */
static int reserve(fl_geom_warper *w, size_t n)
{
    if (n <= w->capacity)
        return 1;
    size_t want = w->capacity ? w->capacity : 256;
    while (want < n)
        want *= 2;
    double **arrays[4] = {&w->x, &w->y, &w->z, &w->m};
    for (int i = 0; i < 4; i++) {
        double *grown = VSIRealloc(*arrays[i], want * sizeof(double));
        if (!grown)
            return 0;
        *arrays[i] = grown;
    }
    w->capacity = want;
    return 1;
}

/* Linear interpolation of v at source position s (i + t on edge i). */
static double interpolate(const double *v, size_t n, double s)
{
    size_t i = (size_t)s;
    if (i + 1 >= n)
        return v[n - 1];
    const double t = s - (double)i;
    return t == 0.0 ? v[i] : v[i] + t * (v[i + 1] - v[i]);
}

/* A line string or a ring. */
static int warp_points(fl_geom_warper *w, OGRGeometryH g, int densify)
{
    const int n = OGR_G_GetPointCount(g);
    if (n <= 0)
        return 1;
    const int has_z = OGR_G_Is3D(g), has_m = OGR_G_IsMeasured(g);
    if (!reserve(w, (size_t)n))
        return 0;
    const int st = (int)sizeof(double);
    OGR_G_GetPointsZM(g, w->x, st, w->y, st, has_z ? w->z : NULL, st,
                      has_m ? w->m : NULL, st);
    w->n_vertices_in += (size_t)n;
    size_t bad = 0;
    if (!densify || !(w->tolerance > 0.0)) {
        fl_warp_xy(w->model, w->x, sizeof(double), w->y, sizeof(double),
                   (size_t)n, &bad, NULL);
        OGR_G_SetPointsZM(g, n, w->x, st, w->y, st, has_z ? w->z : NULL, st,
                          has_m ? w->m : NULL, st);
        w->n_vertices_out += (size_t)n;
        w->n_non_finite += bad;
        return 1;
    }
    if (fl_warp_densify(w->model, w->x, sizeof(double), w->y, sizeof(double),
                        (size_t)n, w->tolerance, 0, &w->path, &bad,
                        NULL) != FL_OK)
        return 0;
    w->n_non_finite += bad;
    const size_t out = w->path.n;
    /* Z and M of the new vertices, interpolated along their input edge;
     * the input values sit in the first n slots, the output goes after. */
    if ((has_z || has_m) && !reserve(w, (size_t)n + out))
        return 0;
    double *oz = has_z ? w->z + n : NULL, *om = has_m ? w->m + n : NULL;
    for (size_t k = 0; k < out; k++) {
        if (oz)
            oz[k] = interpolate(w->z, (size_t)n, w->path.source[k]);
        if (om)
            om[k] = interpolate(w->m, (size_t)n, w->path.source[k]);
    }
    OGR_G_SetPointsZM(g, (int)out, w->path.x, st, w->path.y, st, oz, st, om,
                      st);
    w->n_vertices_out += out;
    return 1;
}

static int warp_point(fl_geom_warper *w, OGRGeometryH g)
{
    if (OGR_G_IsEmpty(g))
        return 1;
    double x = OGR_G_GetX(g, 0), y = OGR_G_GetY(g, 0);
    size_t bad = 0;
    fl_warp_xy(w->model, &x, sizeof x, &y, sizeof y, 1, &bad, NULL);
    w->n_non_finite += bad;
    w->n_vertices_in++;
    w->n_vertices_out++;
    OGR_G_SetPoint_2D(g, 0, x, y); /* keeps Z and M */
    return 1;
}

int fl_geom_warp(fl_geom_warper *w, OGRGeometryH g)
{
    if (!g)
        return 1;
    switch (wkbFlatten(OGR_G_GetGeometryType(g))) {
    case wkbPoint:
        return warp_point(w, g);
    case wkbLineString:
    case wkbLinearRing:
        return warp_points(w, g, 1);
    case wkbTriangle: /* a triangle keeps its three corners */
        return warp_points(w, OGR_G_GetGeometryRef(g, 0), 0);
    case wkbPolygon:
    case wkbMultiPoint:
    case wkbMultiLineString:
    case wkbMultiPolygon:
    case wkbGeometryCollection:
    case wkbPolyhedralSurface:
    case wkbTIN: {
        const int parts = OGR_G_GetGeometryCount(g);
        for (int i = 0; i < parts; i++)
            if (!fl_geom_warp(w, OGR_G_GetGeometryRef(g, i)))
                return 0;
        return 1;
    }
    default: /* curves are linearised before they get here */
        return 1;
    }
}
