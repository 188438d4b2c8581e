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

/* Appends the mouth of the wedge between the arms leaving by ends a and b
 * (opening theta < pi / 2 between them), if the arms stay within 2 w0 of
 * each other for long enough. */
static int mouth_of(const fl_route_graph *g, size_t a, size_t b, double w0,
                    fl_focus **out, size_t *n_out, size_t *cap)
{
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

typedef struct mouths_ctx {
    double w0;
    fl_focus *out;
    size_t n, cap;
} mouths_ctx;

static int mouth_at_turn(const fl_route_graph *g, size_t a, size_t b,
                         double theta, size_t degree, void *arg)
{
    (void)degree;
    mouths_ctx *c = arg;
    return theta >= 0.5 * FL_PI ||
           mouth_of(g, a, b, c->w0, &c->out, &c->n, &c->cap);
}

fl_status fl_flow_mouths(const fl_focus *route, size_t n, double w0,
                         fl_focus **out, size_t *n_out, fl_error *err)
{
    *out = NULL;
    *n_out = 0;
    if (n < 2)
        return FL_OK;
    mouths_ctx c = {w0, NULL, 0, 0};
    const fl_status st = fl_route_visit_turns(route, n, mouth_at_turn, &c, err);
    if (st != FL_OK) {
        free(c.out);
        return st;
    }
    *out = c.out;
    *n_out = c.n;
    return FL_OK;
}
