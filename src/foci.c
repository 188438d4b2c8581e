/*
 * foci.c: the foci of a run (route lines, free focus lines, focus points)
 * in the working CRS, and the model built from them.
 */
#include "fl_foci.h"

#include <cpl_conv.h>
#include <cpl_error.h>

#include <string.h>

/* Releases lines[0..n) and the array. */
static void free_lines(fl_foci_line *lines, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        CPLFree(lines[i].x);
        CPLFree(lines[i].y);
    }
    CPLFree(lines);
}

void fl_foci_clear(fl_foci *foci)
{
    free_lines(foci->lines, foci->n_lines);
    free_lines(foci->kept, foci->n_kept);
    free_lines(foci->rings, foci->n_rings);
    free_lines(foci->round, foci->n_round);
    CPLFree(foci->points);
    memset(foci, 0, sizeof *foci);
}

static fl_foci_line *new_line(fl_foci *foci, size_t n)
{
    foci->lines = CPLRealloc(foci->lines, (foci->n_lines + 1) * sizeof *foci->lines);
    fl_foci_line *l = &foci->lines[foci->n_lines++];
    memset(l, 0, sizeof *l);
    l->n = n;
    l->x = CPLMalloc(n * sizeof *l->x);
    l->y = CPLMalloc(n * sizeof *l->y);
    return l;
}

/* A copy of (x, y)[0..n) appended to *lines. */
static void append_copy(fl_foci_line **lines, size_t *n_lines, const double *x,
                        const double *y, size_t n)
{
    *lines = CPLRealloc(*lines, (*n_lines + 1) * sizeof **lines);
    fl_foci_line *l = &(*lines)[(*n_lines)++];
    memset(l, 0, sizeof *l);
    l->kind = FL_FOCUS_ROUTE;
    l->n = n;
    l->x = CPLMalloc(n * sizeof *l->x);
    l->y = CPLMalloc(n * sizeof *l->y);
    memcpy(l->x, x, n * sizeof *x);
    memcpy(l->y, y, n * sizeof *y);
}

void fl_foci_add_kept(fl_foci *foci, const double *x, const double *y, size_t n)
{
    append_copy(&foci->kept, &foci->n_kept, x, y, n);
}

void fl_foci_add_ring(fl_foci *foci, const double *x, const double *y, size_t n)
{
    append_copy(&foci->rings, &foci->n_rings, x, y, n);
}

void fl_foci_add_round(fl_foci *foci, const double *x, const double *y, size_t n)
{
    append_copy(&foci->round, &foci->n_round, x, y, n);
}

size_t fl_foci_add_lines(fl_foci *foci, OGRGeometryH g, fl_focus_kind kind,
                         double w_old, double w_new, double damping)
{
    if (!g || OGR_G_IsEmpty(g))
        return 0;
    const OGRwkbGeometryType t = wkbFlatten(OGR_G_GetGeometryType(g));
    if (t == wkbLineString) {
        const int n = OGR_G_GetPointCount(g);
        int distinct = 0; /* a segment needs two distinct vertices */
        for (int i = 1; i < n && !distinct; i++)
            distinct = OGR_G_GetX(g, i) != OGR_G_GetX(g, 0) || OGR_G_GetY(g, i) != OGR_G_GetY(g, 0);
        if (!distinct)
            return 0;
        fl_foci_line *l = new_line(foci, (size_t)n);
        OGR_G_GetPoints(g, l->x, sizeof(double), l->y, sizeof(double), NULL, 0);
        l->kind = kind;
        l->w_old = w_old;
        l->w_new = w_new;
        l->damping = damping;
        return 1;
    }
    if (t == wkbMultiLineString || t == wkbGeometryCollection) {
        size_t added = 0;
        for (int i = 0; i < OGR_G_GetGeometryCount(g); i++)
            added += fl_foci_add_lines(foci, OGR_G_GetGeometryRef(g, i), kind,
                                       w_old, w_new, damping);
        return added;
    }
    return 0;
}

void fl_foci_add_segment(fl_foci *foci, double x1, double y1, double x2,
                         double y2, double w_old, double w_new, double damping)
{
    fl_foci_line *l = new_line(foci, 2);
    l->kind = FL_FOCUS_LINE;
    l->x[0] = x1;
    l->y[0] = y1;
    l->x[1] = x2;
    l->y[1] = y2;
    l->w_old = w_old;
    l->w_new = w_new;
    l->damping = damping;
}

void fl_foci_add_point(fl_foci *foci, double x, double y, double r_old,
                       double r_new)
{
    foci->points = CPLRealloc(foci->points, (foci->n_points + 1) * sizeof *foci->points);
    const fl_foci_point p = {x, y, r_old, r_new};
    foci->points[foci->n_points++] = p;
}

static void grow(OGREnvelope *env, int *any, double x, double y)
{
    if (!*any) {
        env->MinX = env->MaxX = x;
        env->MinY = env->MaxY = y;
        *any = 1;
        return;
    }
    env->MinX = x < env->MinX ? x : env->MinX;
    env->MaxX = x > env->MaxX ? x : env->MaxX;
    env->MinY = y < env->MinY ? y : env->MinY;
    env->MaxY = y > env->MaxY ? y : env->MaxY;
}

int fl_foci_extent(const fl_foci *foci, int route_only, OGREnvelope *env)
{
    int any = 0;
    for (size_t i = 0; i < foci->n_lines; i++) {
        const fl_foci_line *l = &foci->lines[i];
        if (route_only && l->kind != FL_FOCUS_ROUTE)
            continue;
        for (size_t k = 0; k < l->n; k++)
            grow(env, &any, l->x[k], l->y[k]);
    }
    if (!route_only)
        for (size_t i = 0; i < foci->n_points; i++)
            grow(env, &any, foci->points[i].x, foci->points[i].y);
    return any;
}

/* The lines[0..n) added to m by add (kept lines, roundabouts); 0, with
 * a CPLError, when one fails. */
typedef fl_status (*add_line_fn)(fl_model *, const double *, size_t, const double *,
                                 size_t, size_t, fl_error *);
static int add_all(fl_model *m, const fl_foci_line *lines, size_t n, add_line_fn add)
{
    fl_error err;
    for (size_t i = 0; i < n; i++)
        if (add(m, lines[i].x, sizeof(double), lines[i].y, sizeof(double), lines[i].n,
                &err) != FL_OK) {
            CPLError(CE_Failure, CPLE_IllegalArg, "%s", err.message);
            return 0;
        }
    return 1;
}

fl_model *fl_foci_build_model(const fl_foci *foci, const double frame[4])
{
    fl_error err;
    fl_model *m = fl_model_new(frame[0], frame[1], frame[2], frame[3], &err);
    if (!m) {
        CPLError(CE_Failure, CPLE_IllegalArg, "-frame: %s", err.message);
        return NULL;
    }
    for (size_t i = 0; i < foci->n_lines; i++) {
        const fl_foci_line *l = &foci->lines[i];
        if (fl_model_add_polyline(m, l->kind, l->x, sizeof(double), l->y,
                                  sizeof(double), l->n, l->w_old, l->w_new,
                                  l->damping, NULL, &err) != FL_OK) {
            CPLError(CE_Failure, CPLE_IllegalArg, "%s",
                     err.message);
            fl_model_free(m);
            return NULL;
        }
    }
    for (size_t i = 0; i < foci->n_points; i++) {
        const fl_foci_point *p = &foci->points[i];
        if (fl_model_add_focus_point(m, p->x, p->y, p->r_old, p->r_new, &err) != FL_OK) {
            CPLError(CE_Failure, CPLE_IllegalArg, "%s", err.message);
            fl_model_free(m);
            return NULL;
        }
    }
    if (!add_all(m, foci->kept, foci->n_kept, fl_model_add_kept_line) ||
        !add_all(m, foci->rings, foci->n_rings, fl_model_add_roundabout) ||
        !add_all(m, foci->round, foci->n_round, fl_model_add_round_ring)) {
        fl_model_free(m);
        return NULL;
    }
    return m;
}
