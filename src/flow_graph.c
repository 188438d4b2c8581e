/*
 * flow_graph.c: the route as a graph of segment ends, for the flow
 * model's look at its turns (flow_mouths.c, flow_turns.c). Vertices are
 * ends with exactly the same coordinates; an arm leaves a vertex by one
 * segment end and is followed through vertices where only two segments
 * meet, whichever way the pieces of the route are drawn.
 */
#include "fl_flow.h"

#include <math.h>
#include <stdlib.h>

/* A segment end: 2 k is segment k's A, 2 k + 1 its B. */
typedef struct end_rec {
    double x, y;
    size_t end;
} end_rec;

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

static void route_graph_free(fl_route_graph *g)
{
    free(g->vert_of);
    free(g->first);
    free(g->ends);
    g->vert_of = g->first = g->ends = NULL;
}

/* 1 on success, 0 out of memory (nothing to free then). */
static int route_graph_init(fl_route_graph *g, const fl_focus *seg, size_t n)
{
    *g = (fl_route_graph){seg, NULL, NULL, NULL, 0};
    end_rec *rec = malloc((2 * n + 1) * sizeof *rec);
    g->vert_of = malloc((2 * n + 1) * sizeof *g->vert_of);
    g->first = malloc((2 * n + 1) * sizeof *g->first);
    g->ends = malloc((2 * n + 1) * sizeof *g->ends);
    if (!rec || !g->vert_of || !g->first || !g->ends) {
        free(rec);
        route_graph_free(g);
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

static size_t degree(const fl_route_graph *g, size_t v)
{
    return g->first[v + 1] - g->first[v];
}

void fl_route_graph_end_xy(const fl_route_graph *g, size_t end, double *x,
                           double *y)
{
    const fl_focus *s = &g->seg[end / 2];
    *x = end % 2 ? s->bx : s->ax;
    *y = end % 2 ? s->by : s->ay;
}

void fl_route_graph_arm_point(const fl_route_graph *g, size_t end, double d,
                              double *x, double *y)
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
    fl_route_graph_end_xy(g, end, x, y);
}

/* Calls fn for each pair of neighbouring arms at every vertex of degree
 * >= 2; 0 when fn returned 0 or out of memory. */
static int route_graph_turns(const fl_route_graph *g, fl_route_turn_fn fn,
                             void *arg)
{
    size_t max_degree = 0;
    for (size_t v = 0; v < g->n_vert; v++)
        if (degree(g, v) > max_degree)
            max_degree = degree(g, v);
    arm *arms = malloc((max_degree ? max_degree : 1) * sizeof *arms);
    if (!arms)
        return 0;
    int ok = 1;
    for (size_t v = 0; ok && v < g->n_vert; v++) {
        const size_t nd = degree(g, v);
        if (nd < 2)
            continue;
        for (size_t i = 0; i < nd; i++) {
            const size_t e = g->ends[g->first[v] + i];
            const fl_focus *s = &g->seg[e / 2];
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
            if (theta > 1e-9)
                ok = fn(g, a->end, b->end, theta, nd, arg);
        }
    }
    free(arms);
    return ok;
}

fl_status fl_route_visit_turns(const fl_focus *route, size_t n,
                               fl_route_turn_fn fn, void *arg, fl_error *err)
{
    fl_route_graph g;
    int ok = route_graph_init(&g, route, n);
    if (ok) {
        ok = route_graph_turns(&g, fn, arg);
        route_graph_free(&g);
    }
    return ok ? FL_OK
              : fl_set_error(err, FL_ERR_NO_MEMORY,
                             "out of memory for the route's turns");
}
