/*
 * smooth_distance.c: a smooth distance to the route,
 * d_s = (3/4 Phi)^(-1/4), Phi = sum over segments of int |P - x|^-5 ds
 * plus vertex terms c_v |P - V|^-4. For one infinite straight line d_s is
 * the exact distance; the vertex terms, fitted at turns (on the convex
 * side) and at route ends, keep d_s from exceeding the true distance there.
 * Inside a wedge or between two legs, d_s is a soft minimum of the legs'
 * distances, smooth across the ridge between them.
 *
 * Every term is weighted by a smooth window of its distance from P (1 up
 * to r1, 0 beyond r2, r1 well beyond the levels that move): d_s has finite
 * reach, so the nodes of a tile sum only the terms within r2 of it, and a
 * long route's set-up grows with its length, not with its square. What
 * the window leaves out lies beyond r1: along a route of straight pieces,
 * at most about 3/8 (c/r1)^4 of Phi at level c, so d_s is at most about
 * 3/32 (c/r1)^4 c above the unwindowed sum (r1 = 300 m for W1 = 40 m:
 * 37 um at 20 m, 12 cm at the fade end, 100 m, where nothing moves much).
 */
#include "fl_flow.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

/* Whether P lies beyond r2 of a segment's box, so that the window drops
 * its term (0 beyond r2 of the segment). A segment nearer its box but
 * beyond r2 of itself is summed with weight 0, as if it were dropped: the
 * exact test, with its branches, cost more than the term computed with
 * the others of its chunk. */
static int beyond_reach(const double *s, double x, double y, double r2)
{
    return x < s[7] - r2 || x > s[9] + r2 || y < s[8] - r2 || y > s[10] + r2;
}

/* The segments' terms with their gradients, a chunk of them at a time:
 * the segments within reach are copied side by side, their terms computed
 * in one loop without branches (which the compiler vectorises: every
 * operation is the same as one segment at a time would do, so the sums
 * are the same bit for bit), then summed in order. */
#define FL_TERM_CHUNK 32

/* On x86-64 with GCC the loop is compiled for AVX-512, AVX2 and the
 * baseline, one chosen when the library loads (the same values on each);
 * elsewhere once, for the target. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define FL_TERM_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define FL_TERM_CLONES
#endif

/* The sums below are written once for d_s with and without its gradient,
 * over listed or all segments; each caller gets its own copy, with the
 * choice made at compile time (about 10 % on a route of dense segments). */
#if defined(__GNUC__)
#define FL_EACH_CALLER __attribute__((always_inline)) inline
#else
#define FL_EACH_CALLER inline
#endif

typedef struct term_chunk {
    int n;
    double ax[FL_TERM_CHUNK], ay[FL_TERM_CHUNK], bx[FL_TERM_CHUNK], by[FL_TERM_CHUNK];
    double ux[FL_TERM_CHUNK], uy[FL_TERM_CHUNK], len[FL_TERM_CHUNK];
    /* per segment: the window's weight w of its distance from P, its
     * windowed integral at P and that one's gradient (the window's
     * included), and whether they are defined (0: P on the segment, where
     * d_s is 0 and has no gradient) */
    double w[FL_TERM_CHUNK], phi[FL_TERM_CHUNK], gx[FL_TERM_CHUNK], gy[FL_TERM_CHUNK];
    double ok[FL_TERM_CHUNK]; /* 1 or 0 */
} term_chunk;

/* The window of a term at distance d, 1 below r1, 0 beyond r2, smooth in
 * between, and its slope (0 outside (r1, r2)); without branches. */
static inline void window_both(double d, double r1, double r2, double *w, double *dw)
{
    const double t = (r2 - d) / (r2 - r1);
    const double inner = d <= r1, outer = d >= r2;
    *w = inner ? 1.0 : (outer ? 0.0 : t * t * (3.0 - 2.0 * t));
    *dw = inner || outer ? 0.0 : -6.0 * t * (1.0 - t) / (r2 - r1);
}

/* Adds a segment, stored as ax, ay, bx, by, ux, uy (unit direction),
 * length and its box xmin, ymin, xmax, ymax (FL_SEG doubles). */
static void chunk_add(term_chunk *t, const double *s)
{
    const int k = t->n++;
    t->ax[k] = s[0];
    t->ay[k] = s[1];
    t->bx[k] = s[2];
    t->by[k] = s[3];
    t->ux[k] = s[4];
    t->uy[k] = s[5];
    t->len[k] = s[6];
}

/* Each segment's integral at P, from P's offsets from its ends A and B,
 * its offset lam along it from A (lb from B), its signed offset perp
 * across it and the distances rho_a, rho_b to its ends; and the
 * integral's gradient: along it rho_a^-5 - rho_b^-5, across it
 * -5 perp int (t^2 + r2)^-7/2 dt (r2 = perp^2). Both tails at an end
 * seen at distance rho > 0 come from one q = 1 / (rho (rho + |lam|)):
 * (3 q^2 - r2 q^3) / 3, a stable form of int_{|lam|}^inf (t^2 + r2)^-5/2
 * dt, and the gradient's int_{|lam|}^inf (t^2 + r2)^-7/2 dt in the same
 * form, q^3 (4/3 - r2 q + r2^2 q^2 / 5). */
FL_TERM_CLONES static void chunk_terms(term_chunk *t, double px, double py, double wr1,
                                       double wr2)
{
    const int n = t->n;
    for (int k = 0; k < n; k++) {
        const double ux = t->ux[k], uy = t->uy[k];
        const double dx = px - t->ax[k], dy = py - t->ay[k];
        const double ex = px - t->bx[k], ey = py - t->by[k];
        const double lam = dx * ux + dy * uy;
        const double perp = dy * ux - dx * uy;
        const double r2 = perp * perp;
        const double rho_a = sqrt(dx * dx + dy * dy);
        const double rho_b = sqrt(ex * ex + ey * ey);
        const double lb = lam - t->len[k];
        const double qa = 1.0 / (rho_a * (rho_a + fabs(lam)));
        const double qb = 1.0 / (rho_b * (rho_b + fabs(lb)));
        const double ta5 = (3.0 * qa * qa - r2 * qa * qa * qa) / 3.0;
        const double tb5 = (3.0 * qb * qb - r2 * qb * qb * qb) / 3.0;
        const double ta7 = qa * qa * qa * (4.0 / 3.0 - r2 * qa + 0.2 * r2 * r2 * qa * qa);
        const double tb7 = qb * qb * qb * (4.0 / 3.0 - r2 * qb + 0.2 * r2 * r2 * qb * qb);
        const int inside = (lam > 0.0) & (lb < 0.0), at_a = lam <= 0.0;
        /* beside the segment: the whole line less both tails, the distance
         * across it and the unit normal towards P; beyond an end: the
         * difference of the tails, the distance to that end and the unit
         * direction from it */
        const double v_in = 4.0 / (3.0 * r2 * r2) - ta5 - tb5;
        const double i7_in = 16.0 / (15.0 * r2 * r2 * r2) - ta7 - tb7;
        const double sg = perp > 0.0 ? 1.0 : -1.0;
        const double v_out = fabs(ta5 - tb5), i7_out = fabs(ta7 - tb7);
        const double v = inside ? v_in : v_out;
        const double i7 = inside ? i7_in : i7_out;
        const double rho = at_a ? rho_a : rho_b;
        const double ox = at_a ? dx : ex, oy = at_a ? dy : ey;
        const double dist_in = fabs(perp), nx_in = -uy * sg, ny_in = ux * sg;
        const double nx_out = ox / rho, ny_out = oy / rho;
        const double dist = inside ? dist_in : rho;
        const double nx = inside ? nx_in : nx_out, ny = inside ? ny_in : ny_out;
        /* undefined at an end, on the segment, or where the terms
         * overflow (v NaN, negative or infinite) */
        t->ok[k] = (rho_a != 0.0) & (rho_b != 0.0) & ((!inside) | (r2 != 0.0)) & (v >= 0.0) &
                           (v <= DBL_MAX)
                       ? 1.0
                       : 0.0;
        const double ra2 = rho_a * rho_a, rb2 = rho_b * rho_b;
        const double g_lam = 1.0 / (ra2 * ra2 * rho_a) - 1.0 / (rb2 * rb2 * rho_b);
        const double g_perp = -5.0 * perp * i7;
        const double tx = g_lam * ux - g_perp * uy, ty = g_lam * uy + g_perp * ux;
        double w, dw;
        window_both(dist, wr1, wr2, &w, &dw);
        t->w[k] = w;
        t->phi[k] = w * v;
        t->gx[k] = w * tx + dw * v * nx;
        t->gy[k] = w * ty + dw * v * ny;
    }
}

/* The vertex terms c_v |P - V|^-4 the same way: P - V of the vertices
 * within reach copied side by side, their windowed terms and gradients
 * computed in one loop, then summed in order. */
typedef struct vert_chunk {
    int n;
    double vx[FL_TERM_CHUNK], vy[FL_TERM_CHUNK], cv[FL_TERM_CHUNK], r2[FL_TERM_CHUNK];
    /* the window's weight, the windowed term and its gradient */
    double w[FL_TERM_CHUNK], phi[FL_TERM_CHUNK], gx[FL_TERM_CHUNK], gy[FL_TERM_CHUNK];
} vert_chunk;

FL_TERM_CLONES static void vert_terms(vert_chunk *t, double wr1, double wr2)
{
    const int n = t->n;
    for (int k = 0; k < n; k++) {
        const double r2 = t->r2[k], r = sqrt(r2);
        const double term = t->cv[k] / (r2 * r2);
        /* grad c_v r^-4 = -4 c_v r^-6 (P - V) */
        const double g = -4.0 * term / r2;
        double w, dw;
        window_both(r, wr1, wr2, &w, &dw);
        t->w[k] = w;
        t->phi[k] = w * term;
        t->gx[k] = w * g * t->vx[k] + dw * term * t->vx[k] / r;
        t->gy[k] = w * g * t->vy[k] + dw * term * t->vy[k] / r;
    }
}

/* Adds vertex v (x, y, c_v) to the chunk if P lies within r2w of it; 1
 * when it did. */
static int vert_add(vert_chunk *t, const double *v, double x, double y, double r2w)
{
    const double vx = x - v[0], vy = y - v[1];
    const double r2 = vx * vx + vy * vy;
    if (r2 >= r2w * r2w)
        return 0;
    const int k = t->n++;
    t->vx[k] = vx;
    t->vy[k] = vy;
    t->cv[k] = v[2];
    t->r2[k] = r2;
    return 1;
}

/* Adds the n terms of a chunk computed side by side (defined where
 * defined[k] > 0, weight w, integral phi_k, gradient g) to phi (and, when
 * px is not NULL, to (px, py)) in order, skipping those of weight 0; 0 when
 * one is not defined (P on its segment or vertex). */
FL_EACH_CALLER static int add_terms(int n, const double *defined, const double *w,
                                    const double *phi_k, const double *gx,
                                    const double *gy, double *phi, double *px,
                                    double *py)
{
    for (int k = 0; k < n; k++) {
        if (!(defined[k] > 0.0))
            return 0;
        if (!(w[k] > 0.0))
            continue;
        *phi += phi_k[k];
        if (px) {
            *px += gx[k];
            *py += gy[k];
        }
    }
    return 1;
}

/* Adds the vertex chunk's terms to phi (and, when px is not NULL, their
 * gradient to (px, py)), windowed, in order; 0 when P lies on a vertex. */
static int vert_sum(vert_chunk *t, double r1, double r2, double *phi, double *px,
                    double *py)
{
    vert_terms(t, r1, r2);
    const int n = t->n;
    t->n = 0;
    return add_terms(n, t->r2, t->w, t->phi, t->gx, t->gy, phi, px, py);
}

/* The listed vertices' part of phi (and its gradient when px is not
 * NULL); 0 when P lies on one of them. */
static int vertices_sum(const fl_sdist *f, const fl_sdist_near *near, double x, double y,
                        double *phi, double *px, double *py)
{
    vert_chunk t;
    t.n = 0;
    for (size_t k = 0; k < near->n_vert; k++)
        if (vert_add(&t, f->vert + 3 * near->vert[k], x, y, near->r2) &&
            t.n == FL_TERM_CHUNK && !vert_sum(&t, near->r1, near->r2, phi, px, py))
            return 0;
    return !t.n || vert_sum(&t, near->r1, near->r2, phi, px, py);
}

/* Adds the chunk's terms to phi (and, when px is not NULL, their gradient
 * to (px, py)), windowed, in order; 0 when P lies on one of its segments. */
FL_EACH_CALLER static int chunk_sum(term_chunk *t, double x, double y, double r1, double r2,
                     double *phi, double *px, double *py)
{
    chunk_terms(t, x, y, r1, r2);
    const int n = t->n;
    t->n = 0;
    return add_terms(n, t->ok, t->w, t->phi, t->gx, t->gy, phi, px, py);
}

/* The part of phi (and its gradient when px is not NULL) of the n
 * segments listed in seg, or of the first n when seg is NULL, windowed by
 * r1 and r2; 0 when P lies on one of them. */
FL_EACH_CALLER static int segments_sum(const fl_sdist *f, const size_t *seg, size_t n, double x, double y,
                        double r1, double r2, double *phi, double *px, double *py)
{
    term_chunk t;
    t.n = 0;
    for (size_t k = 0; k < n; k++) {
        const double *sg = f->seg + FL_SEG * (seg ? seg[k] : k);
        if (beyond_reach(sg, x, y, r2))
            continue;
        chunk_add(&t, sg);
        if (t.n == FL_TERM_CHUNK && !chunk_sum(&t, x, y, r1, r2, phi, px, py))
            return 0;
    }
    return !t.n || chunk_sum(&t, x, y, r1, r2, phi, px, py);
}

/* The segments' part of Phi at P, over all of them (the vertex fits);
 * +inf on the route. */
static double segments_phi(const fl_sdist *f, double px, double py)
{
    double phi = 0.0;
    return segments_sum(f, NULL, f->n_seg, px, py, f->r1, f->r2, &phi, NULL, NULL) ? phi
                                                                                 : INFINITY;
}

double fl_sdist_eval_near(const fl_sdist *f, const fl_sdist_near *near,
                          double x, double y)
{
    double phi = 0.0;
    if (!segments_sum(f, near->seg, near->n_seg, x, y, near->r1, near->r2, &phi, NULL, NULL) ||
        !vertices_sum(f, near, x, y, &phi, NULL, NULL))
        return 0.0; /* on the route */
    if (isinf(phi))
        return 0.0;
    if (!(phi > 0.0))
        return INFINITY;
    return 1.0 / sqrt(sqrt(0.75 * phi)); /* (3/4 phi)^-1/4 */
}

/* |P - segment| for a segment stored as in chunk_add. */
static double segment_distance(const double *s, double x, double y)
{
    double t = (x - s[0]) * s[4] + (y - s[1]) * s[5];
    t = t < 0.0 ? 0.0 : (t > s[6] ? s[6] : t);
    const double dx = x - s[0] - t * s[4], dy = y - s[1] - t * s[5];
    return sqrt(dx * dx + dy * dy);
}

double fl_sdist_route_distance(const fl_sdist *f, double x, double y)
{
    double best = INFINITY;
    for (size_t k = 0; k < f->n_seg; k++) {
        const double d = segment_distance(f->seg + FL_SEG * k, x, y);
        if (d < best)
            best = d;
    }
    return best;
}

/* Adds the chunk's terms to phi and its gradient (px, py), windowed, in
 * order; 0 when P lies on one of its segments. */
int fl_sdist_eval_near_grad(const fl_sdist *f, const fl_sdist_near *near,
                            double x, double y, double *c, double *gx,
                            double *gy)
{
    double phi = 0.0, px = 0.0, py = 0.0;
    *gx = *gy = 0.0;
    if (!segments_sum(f, near->seg, near->n_seg, x, y, near->r1, near->r2, &phi, &px, &py) ||
        !vertices_sum(f, near, x, y, &phi, &px, &py)) {
        *c = 0.0; /* on the route */
        return 1;
    }
    if (isinf(phi)) {
        *c = 0.0;
        return 1;
    }
    if (!(phi > 0.0))
        return 0;
    const double ds = 1.0 / sqrt(sqrt(0.75 * phi));
    /* d_s = (3/4 phi)^-1/4: grad d_s = -d_s / (4 phi) grad phi */
    *c = ds;
    *gx = -ds / (4.0 * phi) * px;
    *gy = -ds / (4.0 * phi) * py;
    return 1;
}

fl_status fl_sdist_near_init(fl_sdist_near *near, const fl_sdist *f,
                             double cx, double cy, double reach, double r1,
                             double r2, fl_error *err)
{
    *near = (fl_sdist_near){.r1 = r1, .r2 = r2};
    size_t ns = 0, nv = 0;
    for (size_t k = 0; k < f->n_seg; k++)
        ns += segment_distance(f->seg + FL_SEG * k, cx, cy) < reach + r2;
    for (size_t k = 0; k < f->n_vert; k++)
        nv += hypot(f->vert[3 * k] - cx, f->vert[3 * k + 1] - cy) < reach + r2;
    near->seg = malloc((ns ? ns : 1) * sizeof *near->seg);
    near->vert = malloc((nv ? nv : 1) * sizeof *near->vert);
    if (!near->seg || !near->vert) {
        fl_sdist_near_free(near);
        return fl_set_error(err, FL_ERR_NO_MEMORY,
                            "out of memory for the smooth route distance");
    }
    for (size_t k = 0; k < f->n_seg; k++)
        if (segment_distance(f->seg + FL_SEG * k, cx, cy) < reach + r2)
            near->seg[near->n_seg++] = k;
    for (size_t k = 0; k < f->n_vert; k++)
        if (hypot(f->vert[3 * k] - cx, f->vert[3 * k + 1] - cy) < reach + r2)
            near->vert[near->n_vert++] = k;
    return FL_OK;
}

void fl_sdist_near_free(fl_sdist_near *near)
{
    if (!near)
        return;
    free(near->seg);
    free(near->vert);
    near->seg = near->vert = NULL;
    near->n_seg = near->n_vert = 0;
}

void fl_sdist_free(fl_sdist *f)
{
    if (!f)
        return;
    free(f->seg);
    free(f->vert);
    f->seg = f->vert = NULL;
    f->n_seg = f->n_vert = 0;
}

/* The vertex term at V with outward unit direction (bx, by): the least
 * c_v >= 0 for which d_s(V + rho b) <= rho at rho = w0 and w1, counting
 * the segments only (the value of a straight line at that distance). */
static double vertex_weight(const fl_sdist *f, double vx, double vy,
                            double bx, double by, double w0, double w1)
{
    double cv = 0.0;
    const double rhos[2] = {w0, w1};
    for (int k = 0; k < 2; k++) {
        const double rho = rhos[k], rho4 = rho * rho * rho * rho;
        const double need =
            4.0 / (3.0 * rho4) - segments_phi(f, vx + rho * bx, vy + rho * by);
        if (need * rho4 > cv)
            cv = need * rho4;
    }
    return cv;
}

static void unit(double *x, double *y)
{
    const double n = hypot(*x, *y);
    *x /= n;
    *y /= n;
}

/* Stores a segment A-B in d (FL_SEG doubles). */
static void put_segment(double *d, double ax, double ay, double bx, double by)
{
    const double len = hypot(bx - ax, by - ay);
    d[0] = ax;
    d[1] = ay;
    d[2] = bx;
    d[3] = by;
    d[4] = (bx - ax) / len;
    d[5] = (by - ay) / len;
    d[6] = len;
    d[7] = fmin(ax, bx);
    d[8] = fmin(ay, by);
    d[9] = fmax(ax, bx);
    d[10] = fmax(ay, by);
}

/* Directions this close count as one: a segment cut into collinear
 * pieces (as a route of many short OpenStreetMap segments along a
 * straight street can be) is one segment of d_s, whose integral is the
 * sum of the pieces' (the cut points lie within 1e-12 of its length off
 * the line). */
#define FL_COLLINEAR 1e-12

fl_status fl_sdist_init(fl_sdist *f, const fl_focus *foci, size_t n_foci,
                        double w0, double w1, double r1, double r2,
                        fl_error *err)
{
    *f = (fl_sdist){.r1 = r1, .r2 = r2};
    size_t n = 0;
    for (size_t i = 0; i < n_foci; i++)
        n += foci[i].kind == FL_FOCUS_ROUTE;
    if (n == 0)
        return FL_OK;
    f->seg = malloc(FL_SEG * n * sizeof *f->seg);
    /* at most two vertex terms per segment (both ends of a lone segment) */
    f->vert = malloc(6 * n * sizeof *f->vert);
    /* per stored segment: joined to the one before it */
    unsigned char *joined = malloc(n);
    if (!f->seg || !f->vert || !joined) {
        free(joined);
        fl_sdist_free(f);
        return fl_set_error(err, FL_ERR_NO_MEMORY,
                            "out of memory for the smooth route distance");
    }
    /* The route's segments, runs of collinear pieces as one. */
    const fl_focus *last = NULL;
    for (size_t i = 0; i < n_foci; i++) {
        const fl_focus *s = &foci[i];
        if (s->kind != FL_FOCUS_ROUTE)
            continue;
        const int join = last && last->bx == s->ax && last->by == s->ay;
        double *prev = f->n_seg ? f->seg + FL_SEG * (f->n_seg - 1) : NULL;
        if (join && fabs(prev[4] - s->ux) < FL_COLLINEAR &&
            fabs(prev[5] - s->uy) < FL_COLLINEAR) {
            put_segment(prev, prev[0], prev[1], s->bx, s->by);
        } else {
            put_segment(f->seg + FL_SEG * f->n_seg, s->ax, s->ay, s->bx, s->by);
            joined[f->n_seg++] = (unsigned char)join;
        }
        last = s;
    }
    n = f->n_seg;

    /* Vertex terms: polylines are runs of segments that share an end. */
    for (size_t k = 0; k < n; k++) {
        const double *s = f->seg + FL_SEG * k;
        const int joined_after = k + 1 < n && joined[k + 1];
        double *v;
        if (!joined[k]) { /* the start of a polyline */
            v = f->vert + 3 * f->n_vert++;
            v[0] = s[0];
            v[1] = s[1];
            v[2] = vertex_weight(f, s[0], s[1], -s[4], -s[5], w0, w1);
        }
        if (!joined_after) { /* its end */
            v = f->vert + 3 * f->n_vert++;
            v[0] = s[2];
            v[1] = s[3];
            v[2] = vertex_weight(f, s[2], s[3], s[4], s[5], w0, w1);
        } else { /* a turn at B: outward on the convex side */
            const double *t = f->seg + FL_SEG * (k + 1);
            double sx = -s[4] + t[4], sy = -s[5] + t[5];
            if (hypot(sx, sy) < 1e-6)
                continue; /* straight on */
            unit(&sx, &sy);
            v = f->vert + 3 * f->n_vert++;
            v[0] = s[2];
            v[1] = s[3];
            v[2] = vertex_weight(f, s[2], s[3], -sx, -sy, w0, w1);
        }
    }
    free(joined);
    return FL_OK;
}
