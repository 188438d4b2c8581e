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
 * meet, whichever way the pieces of the route are drawn. The pocket itself
 * (the arms out to the mouth, and the mouth) is kept as a polygon: the
 * flow and its repair move nothing inside it.
 */
#include "fl_flow.h"

#include <math.h>
#include <stdlib.h>

typedef struct mouths_ctx {
    double w0;
    double opening;          /* turns opening by less get a mouth */
    fl_focus *out;
    size_t n, cap;
    fl_flow_pocket *pockets; /* one per mouth */
    size_t pocket_cap;
    double *xy;              /* their points, 2 doubles each */
    size_t n_xy, xy_cap;
} mouths_ctx;

/* Array a (of *cap items of size bytes) with room for `need` items: a
 * itself, or moved, *cap updated; NULL (a untouched) out of memory. */
static void *with_room(void *a, size_t *cap, size_t need, size_t size)
{
    if (need <= *cap)
        return a;
    size_t want = *cap ? 2 * *cap : 16;
    while (want < need)
        want *= 2;
    void *grown = realloc(a, want * size);
    if (grown)
        *cap = want;
    return grown;
}

static void add_point(mouths_ctx *c, fl_flow_pocket *k, double x, double y)
{
    c->xy[2 * c->n_xy] = x;
    c->xy[2 * c->n_xy + 1] = y;
    c->n_xy++;
    k->n++;
    k->xmin = fmin(k->xmin, x);
    k->xmax = fmax(k->xmax, x);
    k->ymin = fmin(k->ymin, y);
    k->ymax = fmax(k->ymax, y);
}

/* The pocket closed by the mouth at arc length d of arms a and b: the
 * vertex, arm a out to d, arm b back. */
static int add_pocket(const fl_route_graph *g, size_t a, size_t b, double d,
                      double step, mouths_ctx *c)
{
    const size_t per_arm = (size_t)(d / step) + 1;
    fl_flow_pocket *pockets =
        with_room(c->pockets, &c->pocket_cap, c->n + 1, sizeof *pockets);
    if (!pockets)
        return 0;
    c->pockets = pockets;
    double *xy = with_room(c->xy, &c->xy_cap, c->n_xy + 2 * per_arm + 1,
                           2 * sizeof *xy);
    if (!xy)
        return 0;
    c->xy = xy;
    fl_flow_pocket *k = &c->pockets[c->n];
    *k = (fl_flow_pocket){INFINITY, INFINITY, -INFINITY, -INFINITY, c->n_xy, 0};
    double x, y;
    fl_route_graph_end_xy(g, a, &x, &y);
    add_point(c, k, x, y);
    for (size_t i = 1; i <= per_arm; i++) {
        fl_route_graph_arm_point(g, a, i < per_arm ? (double)i * step : d, &x,
                                 &y);
        add_point(c, k, x, y);
    }
    for (size_t i = per_arm; i >= 1; i--) {
        fl_route_graph_arm_point(g, b, i < per_arm ? (double)i * step : d, &x,
                                 &y);
        add_point(c, k, x, y);
    }
    return 1;
}

/* Appends the mouth of the wedge between the arms leaving by ends a and b
 * (opening theta < pi / 2 between them), if the arms stay within 2 w0 of
 * each other for long enough. */
static int mouth_of(const fl_route_graph *g, size_t a, size_t b, mouths_ctx *c)
{
    const double w0 = c->w0;
    const double wmax = 2.0 * w0, step = 0.05 * w0, dmax = 4.0 * w0;
    double best = 0.0, m[4] = {0.0, 0.0, 0.0, 0.0};
    for (double d = step; d <= dmax; d += step) {
        double p[4];
        fl_route_graph_arm_point(g, a, d, &p[0], &p[1]);
        fl_route_graph_arm_point(g, b, d, &p[2], &p[3]);
        if (hypot(p[0] - p[2], p[1] - p[3]) > wmax)
            break;
        best = d;
        for (int i = 0; i < 4; i++)
            m[i] = p[i];
    }
    if (best < 2.0 * step || (m[0] == m[2] && m[1] == m[3]))
        return 1;
    if (!add_pocket(g, a, b, best, step, c))
        return 0;
    fl_focus *out = with_room(c->out, &c->cap, c->n + 1, sizeof *out);
    if (!out)
        return 0;
    c->out = out;
    fl_focus f = g->seg[a / 2];
    fl_focus_set_ends(&f, m[0], m[1], m[2], m[3]);
    c->out[c->n++] = f;
    return 1;
}

static int mouth_at_turn(const fl_route_graph *g, size_t a, size_t b,
                         double theta, size_t degree, void *arg)
{
    (void)degree;
    const mouths_ctx *c = arg;
    return theta >= c->opening || mouth_of(g, a, b, arg);
}

fl_status fl_flow_pockets(const fl_focus *route, size_t n, double w0,
                          double opening, fl_focus **out, size_t *n_out,
                          fl_flow_pocket **pockets, double **xy,
                          fl_error *err)
{
    *out = NULL;
    *n_out = 0;
    *pockets = NULL;
    *xy = NULL;
    if (n < 2)
        return FL_OK;
    mouths_ctx c = {.w0 = w0, .opening = opening};
    const fl_status st = fl_route_visit_turns(route, n, mouth_at_turn, &c, err);
    if (st != FL_OK) {
        free(c.out);
        free(c.pockets);
        free(c.xy);
        return st;
    }
    *out = c.out;
    *n_out = c.n;
    *pockets = c.pockets;
    *xy = c.xy;
    return FL_OK;
}

void fl_flow_pocket_box(const void *pockets, size_t k, double box[4],
                        double *half)
{
    const fl_flow_pocket *p = (const fl_flow_pocket *)pockets + k;
    box[0] = p->xmin;
    box[1] = p->ymin;
    box[2] = p->xmax;
    box[3] = p->ymax;
    *half = 0.5 * fmax(p->xmax - p->xmin, p->ymax - p->ymin);
}

int fl_flow_in_pocket(const fl_flow *f, double x, double y)
{
    size_t n_near;
    const size_t *near = fl_flow_box_index_query(&f->pocket_index, x, y, &n_near);
    for (size_t m = 0; m < n_near; m++) {
        const fl_flow_pocket *p = &f->pockets[near[m]];
        if (x < p->xmin || x > p->xmax || y < p->ymin || y > p->ymax)
            continue;
        /* crossings of a ray to +x */
        const double *v = f->pocket_xy + 2 * p->first;
        int inside = 0;
        for (size_t i = 0, j = p->n - 1; i < p->n; j = i++) {
            const double yi = v[2 * i + 1], yj = v[2 * j + 1];
            if ((yi > y) != (yj > y) &&
                x < v[2 * j] + (y - yj) * (v[2 * i] - v[2 * j]) / (yi - yj))
                inside = !inside;
        }
        if (inside)
            return 1;
    }
    return 0;
}
