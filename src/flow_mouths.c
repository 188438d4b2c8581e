/*
 * flow_mouths.c: the mouths of the route's acute turns, for the flow model.
 *
 * Where two arms of the route leave a vertex at less than a right angle,
 * everything between them near the vertex lies within W0 of the route: it
 * is route information, inside the widened symbol whatever the map does.
 * Pushed outwards, that pocket would have to squeeze out through its
 * mouth and fold the map there. A segment across the mouth, at the
 * farthest arc length from the vertex at which the two arms are still at
 * most W0 apart, closes the pocket: the flow keeps it like the route, so
 * the pocket stays as it is and the map is pushed away from the closed
 * shape. The arms are followed through vertices where only two segments
 * meet, whichever way the pieces of the route are drawn.
 */
#include "fl_flow.h"

#include <math.h>
#include <stdlib.h>

#define FL_PI 3.14159265358979323846

/* A segment end: 2 k is segment k's A, 2 k + 1 its B. */
typedef struct end_rec {
    double x, y;
    size_t end;
} end_rec;

typedef struct graph {
    const fl_focus *seg;
    size_t *vert_of; /* vertex of each end */
    size_t *first;   /* ends of vertex v: ends[first[v] .. first[v + 1]) */
    size_t *ends;
    size_t n_vert;
} graph;

typedef struct arm {
    size_t end;   /* the end the arm leaves its vertex by */
    double angle; /* its direction there */
} arm;

static int by_xy(const void *pa, const void *pb)
{
    const end_rec *a = pa, *b = pb;
    if (a->x != b->x)
        return a->x < b->x ? -1 : 1;
    if (a->y != b->y)
        return a->y < b->y ? -1 : 1;
    return a->end < b->end ? -1 : (a->end > b->end);
}

static int by_angle(const void *pa, const void *pb)
{
    const arm *a = pa, *b = pb;
    return a->angle < b->angle ? -1 : (a->angle > b->angle);
}

static void graph_free(graph *g)
{
    free(g->vert_of);
    free(g->first);
    free(g->ends);
}

/* Vertices are ends with exactly the same coordinates. */
static int graph_init(graph *g, const fl_focus *seg, size_t n)
{
    *g = (graph){seg, NULL, NULL, NULL, 0};
    end_rec *rec = malloc(2 * n * sizeof *rec);
    g->vert_of = malloc(2 * n * sizeof *g->vert_of);
    g->first = malloc((2 * n + 1) * sizeof *g->first);
    g->ends = malloc(2 * n * sizeof *g->ends);
    if (!rec || !g->vert_of || !g->first || !g->ends) {
        free(rec);
        graph_free(g);
        return 0;
    }
    for (size_t k = 0; k < n; k++) {
        rec[2 * k] = (end_rec){seg[k].ax, seg[k].ay, 2 * k};
        rec[2 * k + 1] = (end_rec){seg[k].bx, seg[k].by, 2 * k + 1};
    }
    qsort(rec, 2 * n, sizeof *rec, by_xy);
    for (size_t i = 0; i < 2 * n; i++) {
        if (i == 0 || rec[i].x != rec[i - 1].x || rec[i].y != rec[i - 1].y)
            g->first[g->n_vert++] = i;
        g->ends[i] = rec[i].end;
        g->vert_of[rec[i].end] = g->n_vert - 1;
    }
    g->first[g->n_vert] = 2 * n;
    free(rec);
    return 1;
}

static size_t degree(const graph *g, size_t v)
{
    return g->first[v + 1] - g->first[v];
}

/* The point at arc length d along the arm leaving by `end`, followed
 * through vertices of degree 2; at the arm's last vertex when it is
 * shorter. */
static void arm_point(const graph *g, size_t end, double d, double *x,
                      double *y)
{
    for (size_t guard = 0; guard < 4 * g->first[g->n_vert]; guard++) {
        const fl_focus *s = &g->seg[end / 2];
        const int from_b = end % 2;
        const double sx = from_b ? s->bx : s->ax, sy = from_b ? s->by : s->ay;
        const double ux = from_b ? -s->ux : s->ux, uy = from_b ? -s->uy : s->uy;
        const size_t far = end ^ 1, w = g->vert_of[far];
        if (d <= s->length || degree(g, w) != 2) {
            const double t = d < s->length ? d : s->length;
            *x = sx + t * ux;
            *y = sy + t * uy;
            return;
        }
        d -= s->length;
        const size_t *e = &g->ends[g->first[w]];
        end = e[0] == far ? e[1] : e[0];
    }
    /* a closed chain walked round more than once: stay where it is */
    const fl_focus *s = &g->seg[end / 2];
    *x = end % 2 ? s->bx : s->ax;
    *y = end % 2 ? s->by : s->ay;
}

/* Appends the mouth of the wedge between the arms leaving by ends a and b
 * (opening theta < pi / 2 between them), if the arms stay within 2 w0 of
 * each other for long enough. */
static int mouth_of(const graph *g, size_t a, size_t b, double w0,
                    fl_focus **out, size_t *n_out, size_t *cap)
{
    const double wmax = 2.0 * w0, step = 0.05 * w0, dmax = 4.0 * w0;
    double best = 0.0, m[4] = {0.0, 0.0, 0.0, 0.0};
    for (double d = step; d <= dmax; d += step) {
        double p[4];
        arm_point(g, a, d, &p[0], &p[1]);
        arm_point(g, b, d, &p[2], &p[3]);
        if (hypot(p[0] - p[2], p[1] - p[3]) > wmax)
            break;
        best = d;
        for (int i = 0; i < 4; i++)
            m[i] = p[i];
    }
    if (best < 2.0 * step || (m[0] == m[2] && m[1] == m[3]))
        return 1;
    if (*n_out == *cap) {
        const size_t want = *cap ? 2 * *cap : 16;
        fl_focus *grown = realloc(*out, want * sizeof *grown);
        if (!grown)
            return 0;
        *out = grown;
        *cap = want;
    }
    fl_focus f = g->seg[a / 2];
    fl_focus_set_ends(&f, m[0], m[1], m[2], m[3]);
    (*out)[(*n_out)++] = f;
    return 1;
}

fl_status fl_flow_mouths(const fl_focus *route, size_t n, double w0,
                         fl_focus **out, size_t *n_out, fl_error *err)
{
    *out = NULL;
    *n_out = 0;
    if (n < 2)
        return FL_OK;
    graph g;
    if (!graph_init(&g, route, n))
        return fl_set_error(err, FL_ERR_NO_MEMORY,
                            "out of memory for the route's turns");
    size_t cap = 0, max_degree = 0;
    for (size_t v = 0; v < g.n_vert; v++)
        if (degree(&g, v) > max_degree)
            max_degree = degree(&g, v);
    arm *arms = malloc(max_degree * sizeof *arms);
    int ok = arms != NULL;
    for (size_t v = 0; ok && v < g.n_vert; v++) {
        const size_t nd = degree(&g, v);
        if (nd < 2)
            continue;
        for (size_t i = 0; i < nd; i++) {
            const size_t e = g.ends[g.first[v] + i];
            const fl_focus *s = &route[e / 2];
            arms[i].end = e;
            arms[i].angle = e % 2 ? atan2(-s->uy, -s->ux) : atan2(s->uy, s->ux);
        }
        qsort(arms, nd, sizeof *arms, by_angle);
        /* each pair of neighbouring arms, the last with the first across
         * the cut at -pi */
        for (size_t i = 0; ok && i < nd; i++) {
            const arm *a = &arms[i], *b = &arms[(i + 1) % nd];
            double theta = b->angle - a->angle;
            if (theta <= 0.0)
                theta += 2.0 * FL_PI;
            if (theta > 1e-9 && theta < 0.5 * FL_PI)
                ok = mouth_of(&g, a->end, b->end, w0, out, n_out, &cap);
        }
    }
    free(arms);
    graph_free(&g);
    if (!ok) {
        free(*out);
        *out = NULL;
        *n_out = 0;
        return fl_set_error(err, FL_ERR_NO_MEMORY,
                            "out of memory for the route's turns");
    }
    return FL_OK;
}
