/*
 * flow_legs.c: route legs closer than the new width, moved apart before
 * the flow.
 *
 * The flow keeps the route where it is, so two legs of the route that run
 * side by side closer than W1 (a U-turn, an out-and-back stretch) would
 * leave no room for two corridors. Here the route is sampled every w1/4; a
 * sample whose nearest route point farther along the same piece of the
 * route (by more than 1.5 d + w0 in arc length, d the distance: another
 * leg, not the same one round a bend; a hairpin's legs count beyond its
 * half circle, pi d / 2) lies within FL_LEGS_PAIR w1 but not within 2 w0, on a leg
 * running within 40 degrees of the same or the opposite way (the two
 * sides of a narrow V-shaped U-turn), pairs with it, unless the sample
 * lies beyond an end of the route on that leg (its nearest point is the
 * end, not its foot): nothing lies between the two there, and the
 * midpoints would bend the ridge towards the sample's own leg. Separate pieces side
 * by side (the two carriageways of one street, drawn as two ways) and the
 * arms of an acute turn at one vertex keep their places, unless they run
 * within 20 degrees of each other (the zoom opens such a turn instead,
 * flow_turns.c). A sample on a roundabout that must stay round (its ring
 * within w0/4 of the circle fitted to it), or whose partner lies on one,
 * pairs with nothing: moved apart, the legs along two rings of one
 * roundabout (the paths inside and outside its road) would bend both
 * rings. The midpoints of a run of pairs form the ridge between
 * the two legs, simplified (Douglas-Peucker, w0/2) so that straight legs
 * give one line:
 * the ridge's segments are the pieces of the run that -legs auto moves or
 * keeps one by one (flow_legs_auto.c). Each ridge segment carries the
 * narrowest gap along it; flow.c makes the ridges the route of a flow
 * model of their own that moves what lies at 0.84 of that gap's half
 * from them to FL_LEGS_APART = 1.8 w1 (room for both corridors and for
 * the route flow's fade between them), and so the legs apart.
 * Legs up to FL_LEGS_PAIR w1 apart pair; runs of pairs wider than W1
 * (wide pairs) and of narrower ones are separate runs, so that the
 * narrower runs and their pieces are the same as without wide pairs.
 */
#include "fl_flow.h"

#include <math.h>
#include <stdlib.h>

/* Another leg lies farther along the route than this many times the
 * distance to it (plus w0), and runs alongside: its direction within
 * acos(FL_LEGS_ALONGSIDE) = 40 degrees of the same or the opposite way,
 * or within 20 degrees for the two arms of one vertex. */
#define FL_LEGS_ARC 1.5
#define FL_LEGS_ALONGSIDE 0.766
#define FL_LEGS_ARMS_ALONGSIDE 0.94

/* How far from the ridge the legs' flow moves them, in w1: room for both
 * corridors and for the route flow's fade between them (1.3 w1 where
 * nothing blocks it; more, because the gradient lines of d_s meet the
 * ridge's blockage before the ridge itself). Measured on the 17 derived
 * routes of docs/quality.md: 1.4, 1.7, 1.8 and 1.9 w1 left 9,218, 8,580,
 * 7,694 and 8,708 corridor intrusions. */
#define FL_LEGS_APART 1.8

/* Legs pair up to this many w1 apart. Pairs wider than W1 = 2 w1 have
 * room for both corridors, but hardly any for what lies between them:
 * the route's flow, its level map's slope at the fade end bounded,
 * leaves samples there 17-20 m from the route (docs/quality.md, "Wide
 * pairs"). Their runs are apart from those of the narrower pairs, and
 * -legs auto tries their pieces last (flow_legs_auto.c). Measured on the
 * 17 derived routes: pairing up to 2.5, 2.75, 3 and 3.25 w1 left 4,367,
 * 3,873, 3,700 and 4,043 corridor intrusions, and 56, 47, 39 and 48
 * folded cells of the report's fine grid. */
#define FL_LEGS_PAIR 3.0

int fl_flow_ridge_wide(const fl_focus *ridge)
{
    /* w0 is half the piece's narrowest gap, w1 FL_LEGS_APART w1 */
    return ridge->w0 * FL_LEGS_APART >= ridge->w1 * (1.0 - 1e-9);
}

typedef struct sample {
    double x, y;   /* on the route */
    double s;      /* arc length (polylines 1e12 apart) */
    double gap;    /* distance to the partner on the other leg, 0: none */
    double mx, my; /* midpoint between the sample and its partner */
    size_t seg;    /* route segment of the sample */
} sample;

/* Whether (x, y) lies beyond an end of the route on segment j (the start
 * of a polyline's first segment or the end of its last): its projection
 * on the segment's line falls outside the segment there, by more than a
 * micrometre. */
static int beyond_route_end(const fl_focus *route, size_t n, size_t j, double x,
                            double y)
{
    const fl_focus *g = &route[j];
    const double u = (x - g->ax) * g->ux + (y - g->ay) * g->uy;
    if (u < -1e-6)
        return j == 0 || route[j - 1].bx != g->ax || route[j - 1].by != g->ay;
    if (u > g->length + 1e-6)
        return j + 1 == n || route[j + 1].ax != g->bx || route[j + 1].ay != g->by;
    return 0;
}

/* Whether (x, y) lies on one of the rings, within tol of the ring
 * (between its chords and its vertices). */
static int on_ring(const fl_ring *rings, size_t n_rings, double x, double y,
                   double tol)
{
    for (size_t k = 0; k < n_rings; k++) {
        const double r = hypot(x - rings[k].cx, y - rings[k].cy);
        if (r >= rings[k].r_lo - tol && r <= rings[k].r_hi + tol)
            return 1;
    }
    return 0;
}

/* Pairs sample a with the nearest route point of another leg. */
static void pair(sample *a, const fl_focus *route, const double *start,
                 size_t n, double w0, double w1, const fl_ring *rings,
                 size_t n_rings)
{
    a->gap = 0.0;
    if (on_ring(rings, n_rings, a->x, a->y, 0.25 * w0))
        return;
    double best = INFINITY, bx = 0.0, by = 0.0;
    const fl_focus *own = &route[a->seg];
    for (size_t j = 0; j < n; j++) {
        double t;
        const double d = sqrt(fl_focus_nearest2(&route[j], a->x, a->y, &t));
        if (!(d < best) || !(d < FL_LEGS_PAIR * w1))
            continue;
        if (start[j] + t < a->s)
            continue; /* the pair is found from the earlier leg only */
        if (start[j] + t - a->s > 1e11)
            continue; /* another piece of the route: separate ways side by
                       * side (the carriageways of one street) are kept */
        if (start[j] + t - a->s <= FL_LEGS_ARC * d + w0)
            continue; /* the same leg, round a bend */
        const double cosine = own->ux * route[j].ux + own->uy * route[j].uy;
        /* the arms of one vertex's turn: an acute turn, which the zoom
         * opens (flow_turns.c), unless they nearly fold back */
        const int arms = j == a->seg + 1 && own->bx == route[j].ax && own->by == route[j].ay;
        if (fabs(cosine) < (arms ? FL_LEGS_ARMS_ALONGSIDE : FL_LEGS_ALONGSIDE))
            continue; /* crossing or an acute turn, not running alongside */
        if (beyond_route_end(route, n, j, a->x, a->y))
            continue; /* beyond the end of the other leg: nothing lies
                       * between the two there */
        best = d;
        bx = route[j].ax + t * route[j].ux;
        by = route[j].ay + t * route[j].uy;
    }
    if (best < FL_LEGS_PAIR * w1 && best >= 2.0 * w0 &&
        !on_ring(rings, n_rings, bx, by, 0.25 * w0)) {
        a->gap = best;
        a->mx = 0.5 * (a->x + bx);
        a->my = 0.5 * (a->y + by);
    }
}

static fl_status push_line(fl_focus **out, size_t *n, size_t *cap,
                           double ax, double ay, double bx, double by,
                           double gap, double w1, fl_error *err)
{
    const double len = hypot(bx - ax, by - ay);
    if (!(len > 0.0))
        return FL_OK;
    if (*n == *cap) {
        const size_t want = *cap ? 2 * *cap : 16;
        fl_focus *g = realloc(*out, want * sizeof *g);
        if (!g)
            return fl_set_error(err, FL_ERR_NO_MEMORY,
                                "out of memory for the legs' ridges");
        *out = g;
        *cap = want;
    }
    fl_focus *f = &(*out)[(*n)++];
    *f = (fl_focus){.kind = FL_FOCUS_ROUTE, .w0 = 0.5 * gap, .w1 = FL_LEGS_APART * w1};
    fl_focus_set_ends(f, ax, ay, bx, by);
    return FL_OK;
}

/* Douglas-Peucker over the midpoints sm[a..b]: marks the kept ones. */
static void simplify(const sample *sm, size_t a, size_t b, double tol,
                     unsigned char *keep)
{
    keep[a] = keep[b] = 1;
    if (b <= a + 1)
        return;
    const double cx = sm[b].mx - sm[a].mx, cy = sm[b].my - sm[a].my;
    const double len = hypot(cx, cy);
    double worst = -1.0;
    size_t at = a;
    for (size_t q = a + 1; q < b; q++) {
        const double dx = sm[q].mx - sm[a].mx, dy = sm[q].my - sm[a].my;
        const double d = len > 0.0 ? fabs(dx * cy - dy * cx) / len : hypot(dx, dy);
        if (d > worst) {
            worst = d;
            at = q;
        }
    }
    if (worst > tol) {
        simplify(sm, a, at, tol, keep);
        simplify(sm, at, b, tol, keep);
    }
}

static fl_status ridge_lines(const sample *sm, size_t i, size_t end, double w0,
                             double w1, fl_focus **out, size_t *n_out,
                             size_t *cap, fl_error *err)
{
    if (end == i)
        return FL_OK; /* one pair makes no line */
    unsigned char *keep = calloc(end - i + 1, 1);
    if (!keep)
        return fl_set_error(err, FL_ERR_NO_MEMORY,
                            "out of memory for the legs' ridges");
    simplify(sm + i, 0, end - i, 0.5 * w0, keep);
    fl_status st = FL_OK;
    size_t a = i;
    for (size_t b = i + 1; b <= end && st == FL_OK; b++) {
        if (!keep[b - i])
            continue;
        double gap = INFINITY;
        for (size_t q = a; q <= b; q++)
            gap = sm[q].gap < gap ? sm[q].gap : gap;
        st = push_line(out, n_out, cap, sm[a].mx, sm[a].my, sm[b].mx, sm[b].my,
                       gap, w1, err);
        a = b;
    }
    free(keep);
    return st;
}

fl_status fl_flow_leg_foci(const fl_focus *route, size_t n, double w0,
                           double w1, const fl_ring *rings, size_t n_rings,
                           fl_focus **out, size_t *n_out, fl_error *err)
{
    *out = NULL;
    *n_out = 0;
    if (n < 2)
        return FL_OK;
    double *start = malloc(n * sizeof *start);
    const double step = 0.25 * w1;
    size_t n_samples = 0;
    for (size_t k = 0; k < n; k++)
        n_samples += (size_t)(route[k].length / step) + 1;
    sample *sm = malloc(n_samples * sizeof *sm);
    if (!start || !sm) {
        free(start);
        free(sm);
        return fl_set_error(err, FL_ERR_NO_MEMORY,
                            "out of memory for the route's legs");
    }
    /* arc lengths; a new polyline starts far along */
    double s = 0.0;
    size_t m = 0;
    for (size_t k = 0; k < n; k++) {
        if (k > 0 && (route[k - 1].bx != route[k].ax ||
                      route[k - 1].by != route[k].ay))
            s += 1e12;
        start[k] = s;
        const size_t pieces = (size_t)(route[k].length / step) + 1;
        for (size_t q = 0; q < pieces; q++) {
            const double t = route[k].length * (double)q / (double)pieces;
            sm[m++] = (sample){.x = route[k].ax + t * route[k].ux,
                               .y = route[k].ay + t * route[k].uy,
                               .s = s + t, .seg = k};
        }
        s += route[k].length;
    }
    for (size_t i = 0; i < m; i++)
        pair(&sm[i], route, start, n, w0, w1, rings, n_rings);

    /* runs of paired samples give ridge lines */
    size_t cap = 0;
    fl_status st = FL_OK;
    for (size_t i = 0; i < m && st == FL_OK;) {
        if (sm[i].gap == 0.0) {
            i++;
            continue;
        }
        size_t end = i;
        /* a run's pairs are all wide, or all narrower than W1 */
        while (end + 1 < m && sm[end + 1].gap > 0.0 &&
               (sm[end + 1].gap >= 2.0 * w1) == (sm[i].gap >= 2.0 * w1) &&
               sm[end + 1].s - sm[end].s < 2.0 * step &&
               hypot(sm[end + 1].mx - sm[end].mx, sm[end + 1].my - sm[end].my) <
                   2.0 * step)
            end++;
        st = ridge_lines(sm, i, end, w0, w1, out, n_out, &cap, err);
        i = end + 1;
    }
    free(start);
    free(sm);
    if (st != FL_OK) {
        free(*out);
        *out = NULL;
        *n_out = 0;
    }
    return st;
}
