/*
 * fl_flow.h: the flow model (blend FL_BLEND_FLOW, docs/quality.md), shared
 * by its source files. Not installed.
 *
 * The route's map is the time-1 flow of one vector field along the
 * gradient lines of a smooth route distance d_s, so that every point at
 * level c = d_s(P) ends on the level Psi_F(c) = F D(c/F; c0/F, c1/F) (the
 * paper's D), with a fade length F that is one value per gradient line
 * ("blockage cap") and a local repair of the cells the flow still folds.
 * Everything the warp needs is sampled once on a grid of nodes around the
 * route (tiles allocated only there), so warping a point costs the same
 * however many segments the route has.
 */
#ifndef FL_FLOW_H
#define FL_FLOW_H

#include "fl_internal.h"
#include "fl_parallel.h"
#include "fl_watch.h"

/* Nodes per tile side. */
#define FL_TILE 32

/* The smooth route distance d_s = (3/4 Phi)^(-1/4), Phi = sum over
 * segments of the integral of |P - x|^-5 along the segment plus vertex
 * terms c_v |P - V|^-4 (smooth_distance.c). */
/* Doubles per segment of fl_sdist: ax, ay, bx, by, ux, uy, length, then
 * its box: xmin, ymin, xmax, ymax. */
#define FL_SEG 11

typedef struct fl_sdist {
    double *seg;    /* FL_SEG per segment */
    size_t n_seg;
    double *vert;   /* 3 per vertex term: x, y, c_v */
    size_t n_vert;
    double r1, r2;  /* the terms' window: weight 1 up to r1, 0 beyond r2 */
} fl_sdist;

/* Builds the field from the route foci among foci[0..n) (consecutive
 * segments that share an end form one polyline); w0, w1 are the route's
 * half-widths, (r1, r2) the terms' window. Owns its arrays: release with
 * fl_sdist_free. */
fl_status fl_sdist_init(fl_sdist *field, const fl_focus *foci, size_t n,
                        double w0, double w1, double r1, double r2,
                        fl_error *err);
void fl_sdist_free(fl_sdist *field);
/* The true distance from (x, y) to the nearest segment (+inf without). */
double fl_sdist_route_distance(const fl_sdist *field, double x, double y);

/* The segments and vertex terms within reach of one tile, for evaluating
 * d_s exactly near the route: each term is weighted by a smooth window of
 * its distance (1 below r1, 0 beyond r2), r1 well beyond the levels an
 * integrated point passes (up to about w1). */
typedef struct fl_sdist_near {
    size_t *seg, n_seg;
    size_t *vert, n_vert;
    double r1, r2;
} fl_sdist_near;

/* Lists the terms within reach + r2 of (cx, cy). Release with
 * fl_sdist_near_free. */
fl_status fl_sdist_near_init(fl_sdist_near *near, const fl_sdist *field,
                             double cx, double cy, double reach, double r1,
                             double r2, fl_error *err);
void fl_sdist_near_free(fl_sdist_near *near);
/* d_s at (x, y) from the listed terms, each weighted by near's window: 0
 * on the route, +inf where no term reaches. With near listing the terms
 * within reach of a tile and the field's own window, this is d_s. */
double fl_sdist_eval_near(const fl_sdist *field, const fl_sdist_near *near,
                          double x, double y);
/* d_s from the listed terms, windowed, in *c, and its gradient, from the terms' own gradients (the
 * window's included): *c = 0 and no gradient on the route; returns 0
 * (nothing set but the gradient, 0) where no term reaches (x, y). */
int fl_sdist_eval_near_grad(const fl_sdist *field, const fl_sdist_near *near,
                            double x, double y, double *c, double *gx,
                            double *gy);

/* The model's constants, all lengths in metres (flow.c chooses them from
 * the route's widths). */
typedef struct fl_flow_params {
    double w0;           /* the route's half width before */
    double c0, c1;       /* the level map sends c0 to c1 */
    double fmax;         /* longest fade length */
    double temper;       /* T of the soft minimum of fmax and the cap */
    double band;         /* nothing at level >= band moves */
    double gmin;         /* |g| clamp of the velocity */
    double g_lo, g_hi;   /* blockage: beta = 1 below g_lo, 0 above g_hi */
    double b_star;       /* blockage length that stops a gradient line */
    double room0, room1; /* room fade: no motion for F <= room0 c1 */
    double kappa;        /* least slope of the level map at the fade end */
    double cap_sigma;    /* the caps' smoothing across lines (flow_cap.c) */
    double cap_lo, cap_hi; /* levels over which it takes over */
    double cap_top, cap_fade; /* and over which it fades out again */
    int steps;           /* RK4 steps of the flow */
    double h;            /* node spacing */
    double sigma;        /* Gaussian of the repair's reference map in
                          * its first (gentle) rounds */
    double sigma_strong; /* and in the rounds after them */
    int gentle_rounds;
    int sided_rounds;    /* up to this round the reference is smoothed
                          * side by side of the route, then across it
                          * too */
    double r_win, r_in;  /* repair window radius (grows) and full core */
    int repair_sub;      /* where the flow bends within a cell beyond
                          * 4 h (repair_bend), the repair's rounds also
                          * check the map applied on sub-cells of
                          * h / repair_sub (at most 8; 0: not) */
    int repair_scan_all; /* the repair looks at every tile in every round,
                          * not only those its windows reached (the
                          * reference the tests check that against) */
    double repair_bend;  /* a cell's flow bends when its centre's
                          * displacement is farther than repair_bend h
                          * from the mean of its nodes' */
    int repair_iterations;
    double exact_level;  /* below it d_s is evaluated exactly (not gridded) */
    double near_r1, near_r2; /* window of the exact d_s's terms */
    double field_r1, field_r2; /* window of d_s's terms (the grid's) */
    double keep_level;   /* the repair's reference reaches full weight here */
    int true_reach;      /* 1: the level map starts and ends at the levels
                          * where the gradient line is c0 and
                          * reach_margin c1 long (flow_cap.c), at most
                          * c0 and c1; 0: at c0 and c1 */
    double reach_margin; /* the target's length, in c1 */
    double reach_sigma;  /* those levels' smoothing across the lines */
} fl_flow_params;

/* What the build stores at each node (x0 + i h, y0 + j h). */
typedef struct fl_flow_node {
    double q;      /* min(d_s, 4 fmax)^2 */
    double ell;    /* blockage cap of the gradient line through the node */
    double reach0, reach;  /* levels where that line is c0 and c1 long
                            * from the route */
    double dx, dy; /* the flow's displacement of the node */
    double cx, cy; /* fl_flow_base at the cell centre (+h/2, +h/2) */
    double tx, ty; /* scratch of the separable smoothing (the caps' too) */
    double rx, ry; /* the displacement smoothed at this round's sigma;
                    * before the flow, rx marks a cap set by the frame */
    double sx, sy; /* the repair's reference displacement */
    double k;      /* repair window weight in [0, 1] */
    double keep;   /* fl_flow_keep at the node */
    double border; /* fl_flow_border at the node */
    double ckeep;  /* fl_flow_keep at the cell centre */
} fl_flow_node;

/* A zoom about the apex of an acute turn of the route (flow_turns.c). */
typedef struct fl_flow_turn {
    double vx, vy;       /* apex */
    double bisector;     /* direction of the bisector (radians) */
    double half;         /* half the opening */
    double r0, r1;       /* the zoom sends radius r0 to r1 */
    double ease;         /* length over which its slope eases to 1 */
    double rf;           /* nothing moves from rf on */
    double fade_angle;   /* angle over which it fades beyond each arm */
    double own_opening;  /* between the segments that meet at the vertex */
    int by_half;         /* the half zoom (the full one would bend the route) */
} fl_flow_turn;

/* A roundabout enlarged about its centre (flow_rings.c), or nested
 * roundabouts about one centre (a path round a fountain inside the ring
 * of the road), enlarged together. */
#define FL_FLOW_RING_NEST 4 /* rings in one nest, at most */
typedef struct fl_flow_ring {
    double cx, cy;   /* centre of the fitted circle (the outermost's) */
    double a;        /* nothing moves up to this radius */
    double r_lo;     /* the outermost ring's vertices lie between r_lo and */
    double r_hi;     /* r_hi */
    double delta;    /* each band widened moves what lies beyond by delta */
    double shift;    /* the outermost ring moves out by shift */
    double w0;       /* width of each band widened */
    double fade;     /* the shift fades from r_hi to r_hi + fade */
    int n_ramps;     /* bands widened, from the centre out */
    double ramp_at[2 * FL_FLOW_RING_NEST - 1]; /* band k spans [at, at + w0] */
    int ramp_in[2 * FL_FLOW_RING_NEST - 1];    /* 1: a ring's inner side (the
                                                 slope rises towards the
                                                 ring), 0: its outer side */
    int n_nest;      /* rings, the outermost last */
    double nest_lo[FL_FLOW_RING_NEST], nest_hi[FL_FLOW_RING_NEST];
} fl_flow_ring;

/* Items with a box by bucket of a uniform grid (flow_index.c): each
 * bucket lists, in increasing order, the items whose box meets it. */
typedef struct fl_flow_box_index {
    double x0, y0, cell;
    long nx, ny;
    size_t *first; /* bucket b: items[first[b] .. first[b + 1]) */
    size_t *items;
} fl_flow_box_index;

/* The pocket of an acute turn closed by its mouth (flow_mouths.c): the
 * polygon pocket_xy[2 first .. 2 (first + n)) of the flow, its box. */
typedef struct fl_flow_pocket {
    double xmin, ymin, xmax, ymax;
    size_t first, n;
} fl_flow_pocket;

/* flow_correct.c: the corridor's correction's push at one tile's nodes. */
typedef struct fl_flow_push fl_flow_push;

typedef struct fl_flow {
    fl_flow_params p;
    fl_frame frame;
    fl_sdist field;
    double x0, y0;         /* node (0, 0) */
    long ni, nj;           /* nodes per row and column */
    long ti, tj;           /* tiles per row and column */
    fl_flow_node **tiles;  /* ti * tj, NULL where no node matters */
    fl_sdist_near *near;   /* ti * tj: the terms near each allocated tile */
    fl_focus *points;      /* focus points, applied before the route's map */
    size_t n_points;
    struct fl_flow *legs_flow; /* close legs moved apart by a flow about
                                * the ridges between them (flow_legs.c),
                                * applied after the points and before the
                                * route's map; NULL: none */
    fl_flow_ring *rings;   /* roundabouts enlarged, applied after the
                            * turns' zooms and before the route's map */
    size_t n_rings;
    fl_flow_turn *turns;   /* zooms of acute turns, applied after the legs'
                            * lines and before the route's map */
    size_t n_turns;
    size_t n_acute_turns;  /* acute turns found, zoomed or not */
    fl_flow_box_index turn_index; /* the turns by their reach */
    fl_flow_pocket *pockets; /* the acute turns' closed pockets: nothing
                              * in them moves */
    size_t n_pockets;
    double *pocket_xy;
    fl_flow_box_index pocket_index; /* the pockets by their box */
    fl_focus *free_foci;   /* free focus lines, applied after it, their
                            * geometry moved by the maps before them */
    size_t n_free;
    fl_focus *own;         /* the legs' flow: its route (the ridges) with
                            * each piece's own half gap as w0, from which
                            * the level map's start is blended (flow.c);
                            * NULL: p.c0 everywhere */
    size_t n_own;
    fl_focus *ridges;      /* the ridges of the legs' flow, NULL: none */
    size_t *ridge_piece;   /* the piece of each of them (the unit that
                            * -legs auto moves or keeps) */
    size_t n_ridges;
    fl_focus *shear;       /* pieces moved apart by a shear across them
                            * (flow_shear.c), after the legs' flow */
    size_t *shear_piece;   /* the piece of each of them */
    size_t n_shear;
    size_t leg_runs;       /* runs of close legs found (flow_legs.c) */
    size_t leg_runs_moved; /* of them, moved apart in whole or in part */
    size_t leg_pieces;     /* the runs' pieces (one ridge segment each) */
    size_t leg_pieces_moved; /* of them, moved apart */
    size_t leg_pieces_wide;  /* of them, wide pairs' (legs at least W1 apart) */
    long folds_left;       /* grid cells still folded after the repair */
    int repair_rounds;     /* repair iterations used */
    fl_focus *moved;       /* the route as the route's map keeps it (moved
                            * by the legs, turns and roundabouts; without
                            * the mouths and kept lines) */
    size_t n_moved;
    fl_flow_push **push;   /* ti * tj: the corridor's correction
                            * (flow_correct.c), NULL where it pushes
                            * nothing; NULL: none */
    struct fl_flow_memo *memo; /* the exact integrations done while
                                * warping (flow_memo.c), made once the
                                * flow is built; NULL: none */
    fl_watch *watch;       /* while it is built: the set-up's watch
                            * (fl_watch.h), or NULL */
} fl_flow;

/* flow_memo.c: a bounded memo of displacements by the point's coordinates
 * (bit for bit), safe to use from any number of threads at once. */
typedef struct fl_flow_memo fl_flow_memo;
/* A new, empty memo of about n_slots slots of 32 bytes (a power of two,
 * 4,096 to 4 Mi of them), a size it keeps; NULL when out of memory. The
 * caller owns it (fl_flow_memo_free). */
fl_flow_memo *fl_flow_memo_new(size_t n_slots);
/* Releases a memo; accepts NULL. */
void fl_flow_memo_free(fl_flow_memo *memo);
/* 1 and the displacement put for exactly (x, y), if the memo still holds
 * it; 0 otherwise. */
int fl_flow_memo_get(fl_flow_memo *memo, double x, double y, double *dx,
                     double *dy);
/* Keeps (dx, dy) as the displacement of (x, y), in place of whatever held
 * its slot. */
void fl_flow_memo_put(fl_flow_memo *memo, double x, double y, double dx,
                      double dy);

/* flow_grid.c: tiles and interpolation. */
/* The node (i, j), or NULL when outside the grid or its tile is inactive. */
fl_flow_node *fl_flow_node_at(const fl_flow *flow, long i, long j);
/* Node position. */
void fl_flow_node_xy(const fl_flow *flow, long i, long j, double *x,
                     double *y);
/* c = sqrt(q) and g = grad c at (x, y) from a cubic convolution (Keys,
 * a = -1/2: C1, exact for quadratics, so exact along straight route
 * parts); 0 where a node of the 4x4 stencil is missing. */
int fl_flow_sample(const fl_flow *flow, double x, double y, double *c,
                   double *gx, double *gy);
/* The flow's node displacements (dx, dy) interpolated at (x, y) by the
 * same cubic convolution; 0 where a node of the stencil is missing. */
int fl_flow_interp_disp(const fl_flow *f, double x, double y, double *dx,
                        double *dy);
/* c and g = grad c at (x, y) from d_s itself (the terms near its tile,
 * with their exact gradients), for points near the route: exact on
 * curves and at sharp vertices, 0 on the route. 0 outside the allocated
 * tiles. */
int fl_flow_sample_exact(const fl_flow *f, double x, double y, double *c,
                         double *gx, double *gy);
/* Bilinear interpolation of the node field at byte offset `field`
 * (offsetof(fl_flow_node, ...)); `missing` where a node is missing. */
double fl_flow_bilinear(const fl_flow *flow, double x, double y,
                        size_t field, double missing);
/* The same near the route, from the nodes on the point's own side only:
 * those whose straight line to (x, y) crosses or touches no segment of
 * the route (as d_s sees it: with the mouths of acute turns and the kept
 * lines; a node on the route has no side), each weighted less within
 * h/4 of the route, where its cap was traced from a poor spline. The
 * blockage cap changes across the route, and a point next to it takes its
 * own side's; where no node of its cell is on its side (a sliver between
 * route lines closer than the node spacing, the corner of a closed
 * pocket), 0: nothing there has room to move. */
double fl_flow_bilinear_side(const fl_flow *f, double x, double y, size_t field,
                             double missing);
/* Two fields of the nodes at (x, y) into *a and *b: as
 * fl_flow_bilinear_side in the cells that have a node within 2 h of the
 * route (those the route meets among them), as fl_flow_bilinear
 * elsewhere, where the two are the same. */
void fl_flow_bilinear_near_pair(const fl_flow *f, double x, double y,
                                size_t field_a, size_t field_b, double missing,
                                double *a, double *b);
/* fields[0..k) (k at most 3) of the nodes at (x, y) into out[0..k), as
 * fl_flow_bilinear_side (side != 0) or fl_flow_bilinear, each missing[m]
 * where there is no cell: one look-up of the cell for all of them. */
void fl_flow_bilinear_fields(const fl_flow *f, double x, double y, const size_t *fields,
                             int k, const double *missing, int side, double *out);
/* At most this many segments of d_s near one place are looked at (more
 * meet only where a route of very short pieces winds there). */
#define FL_CELL_SEGMENTS 64
/* The segments of d_s near node (i, j)'s tile whose boxes meet the box
 * (x0, y0)-(x1, y1), at most max of them, into seg (indices into the
 * field's); their number. */
size_t fl_flow_segments_in_box(const fl_flow *f, long i, long j, double x0,
                               double y0, double x1, double y1, size_t *seg,
                               size_t max);
/* Whether the segment from P to Q crosses one of the segments of d_s
 * seg[0..n). Touching counts as crossing; so does overlapping, for a PQ
 * on a segment's line. */
int fl_flow_crosses(const fl_flow *f, const size_t *seg, size_t n, double px,
                    double py, double qx, double qy);
/* Calls fn for every node of the listed tiles (NULL: of every allocated
 * tile), the tiles shared out over n_threads threads; fn may write only
 * the node it is given. */
typedef void (*fl_flow_node_fn)(fl_flow *flow, fl_flow_node *node, long i,
                                long j, double x, double y, void *arg);
fl_status fl_flow_for_nodes(fl_flow *flow, const size_t *tiles, size_t n,
                            int n_threads, fl_flow_node_fn fn, void *arg,
                            fl_error *err);
/* Allocates the tiles within reach of the route and fills q, growing the
 * region until its border lies beyond the band. */
fl_status fl_flow_grid_build(fl_flow *flow, int n_threads, fl_error *err);

/* flow_cap.c: the blockage cap of the gradient line through (x, y);
 * *by_frame set when the line leaves the frame or the grid below fmax,
 * unblocked. reach (the caller's 2 doubles) receives the levels at which
 * the line is c0 and reach_margin c1 long from the route (a line that
 * ends before: extrapolated at its mean slope, then at most c0 and c1;
 * the level map takes each at most c0 and c1, flow.c). */
double fl_flow_trace_cap(const fl_flow *flow, double x, double y, int *by_frame,
                         double *reach);
/* Smooths the nodes' caps (ell) across the gradient lines away from the
 * route: a Gaussian of cap_sigma, taking over from level cap_lo to
 * cap_hi and fading out from cap_top - cap_fade to cap_top, that never
 * raises the cap of a line that leaves the frame or the grid (marked by
 * rx != 0, as cap_node leaves it). Uses the nodes' tx, ty as scratch. */
fl_status fl_flow_smooth_caps(fl_flow *flow, int n_threads, fl_error *err);
/* Smooths the nodes' reach0 and reach across the lines, at every level
 * (a Gaussian of reach_sigma, leaving out the nodes below a quarter of
 * the node's q). Uses the nodes' tx, ty, sx, sy as scratch. */
fl_status fl_flow_smooth_reach(fl_flow *flow, int n_threads, fl_error *err);

/* flow_legs.c: the segments of the ridges between route legs closer than
 * 3 w1 (kind FL_FOCUS_ROUTE, w0 half the narrowest gap along the segment,
 * w1 the half width 1.8 w1 to move the legs to), but for legs along the
 * rings[0..n_rings) (roundabouts that stay round; borrowed, may be NULL
 * for none). *out is the caller's (free); NULL, 0 when there are none. */
fl_status fl_flow_leg_foci(const fl_focus *route, size_t n, double w0,
                           double w1, const fl_ring *rings, size_t n_rings,
                           fl_focus **out, size_t *n_out, fl_error *err);

/* flow_graph.c: the route's segment ends as a graph. An end e is segment
 * e / 2's A (e even) or B (e odd); vertices are ends with exactly the same
 * coordinates. Borrows seg. */
#define FL_PI 3.14159265358979323846
typedef struct fl_route_graph {
    const fl_focus *seg;
    size_t *vert_of; /* vertex of each end */
    size_t *first;   /* ends of vertex v: ends[first[v] .. first[v + 1]) */
    size_t *ends;
    size_t n_vert;
} fl_route_graph;
/* The position of end `end`. */
void fl_route_graph_end_xy(const fl_route_graph *g, size_t end, double *x,
                           double *y);
/* The point at arc length d along the arm leaving by `end`, followed
 * through vertices of degree 2; the arm's last vertex when it is shorter. */
void fl_route_graph_arm_point(const fl_route_graph *g, size_t end, double d,
                              double *x, double *y);
/* Builds the graph of route[0..n) and calls fn for each pair of
 * neighbouring arms (ends a, then b counter-clockwise) at every vertex of
 * degree >= 2, with the opening theta in (0, 2 pi) from a to b at the
 * vertex and the vertex's degree, until fn returns 0 (fn does so only out
 * of memory); releases the graph. FL_ERR_NO_MEMORY when out of memory. */
typedef int (*fl_route_turn_fn)(const fl_route_graph *g, size_t a, size_t b,
                                double theta, size_t degree, void *arg);
fl_status fl_route_visit_turns(const fl_focus *route, size_t n,
                               fl_route_turn_fn fn, void *arg, fl_error *err);

/* flow_mouths.c: segments across the mouths of the route's turns opening
 * by less than `opening` (radians; a right angle for the route), where
 * the arms are W0 (2 w0) apart, at most 4 w0
 * from the vertex: the flow keeps them like the route; and the pockets
 * they close (the arms from the vertex to the mouth, sampled every w0/20,
 * and the mouth; their points in *xy), one per mouth. *out, *pockets and
 * *xy are the caller's (free); NULL, 0 when there are none. */
fl_status fl_flow_pockets(const fl_focus *route, size_t n, double w0,
                          double opening, fl_focus **out, size_t *n_out,
                          fl_flow_pocket **pockets, double **xy,
                          fl_error *err);
/* An fl_flow_box_of for an array of pockets. */
void fl_flow_pocket_box(const void *pockets, size_t k, double box[4],
                        double *half);
/* Whether (x, y) lies inside one of the flow's pockets (looked up in its
 * pocket_index). */
int fl_flow_in_pocket(const fl_flow *flow, double x, double y);

/* flow_rings.c: roundabouts enlarged about their centre. */
/* The enlargement of the ring whose vertices lie between r_lo and r_hi
 * from (cx, cy), for half-widths w0 < w1: 0 (out untouched) when the ring
 * has no inside beyond w0 or the map would reach the frame's border. */
int fl_flow_ring_make(const fl_frame *frame, double cx, double cy, double r_lo,
                      double r_hi, double w0, double w1, fl_flow_ring *out);
/* The enlargement of n (1 to FL_FLOW_RING_NEST) rings about one centre
 * (cx, cy), ring k's vertices between lo[k] and hi[k] from it, in
 * increasing order: each ring's inner band and, but for the outermost's,
 * its outer band widened from w0 to w1. 0 (out untouched) when the
 * innermost has no inside beyond w0, two rings lie closer than 2 w0
 * apart, or the map would reach the frame's border. */
int fl_flow_ring_make_nest(const fl_frame *frame, double cx, double cy,
                           const double *lo, const double *hi, int n, double w0,
                           double w1, fl_flow_ring *out);
/* Applies the enlargement to (x, y). */
void fl_flow_ring_map(const fl_flow_ring *g, double *x, double *y);
/* Whether the enlargement keeps the shape of the route route[0..n) (not
 * owned): no point of it off the ring that the map moves by more than
 * w0/4 lies on a segment running more than 45 degrees off the ray from
 * the centre through it (such a point is pushed across the route). */
int fl_flow_ring_keeps_route(const fl_flow_ring *g, const fl_focus *route,
                             size_t n);
/* Whether (x, y), after the map, lies inside the moved ring. */
int fl_flow_ring_inside(const fl_flow_ring *g, double x, double y);

/* flow_turns.c: a zoom about the apex of each acute turn of the route
 * (both arms leave a vertex of two segments at less than 80 degrees),
 * applied after the legs' flow and before the route's map. */
/* The turns of route[0..n) (half-widths w0 < w1) whose zoom keeps the
 * route's shape and stays inside the frame. *out is the caller's (free);
 * NULL, 0 when none. *n_acute receives the number of acute turns found,
 * zoomed or not (a corner drawn with several vertices once). */
fl_status fl_flow_turns(const fl_frame *frame, const fl_focus *route, size_t n,
                        double w0, double w1, fl_flow_turn **out,
                        size_t *n_out, size_t *n_acute, fl_error *err);
/* Applies the zoom of one turn to (x, y). */
void fl_flow_turn_map(const fl_flow_turn *t, double *x, double *y);
/* The zoom's radial scale r' / r at the zoomed point (x, y): how much it
 * widened the neighbourhood of (x, y); 1 beyond its reach. */
double fl_flow_turn_scale(const fl_flow_turn *t, double x, double y);
/* An fl_flow_box_of for an array of turns: the box of turn k's reach. */
void fl_flow_turn_box(const void *turns, size_t k, double box[4], double *half);

/* flow_index.c: items by bucket of a uniform grid. */
/* The box (xmin, ymin, xmax, ymax) of item k of items, and half its
 * larger side (or more). */
typedef void (*fl_flow_box_of)(const void *items, size_t k, double box[4],
                               double *half);
/* Builds the index of n items (borrowed: only their boxes are read, here)
 * into *ix; release with fl_flow_box_index_free. `what` names the items
 * in the out-of-memory message. */
fl_status fl_flow_box_index_build(fl_flow_box_index *ix, size_t n,
                                  fl_flow_box_of box_of, const void *items,
                                  const char *what, fl_error *err);
void fl_flow_box_index_free(fl_flow_box_index *ix);
/* The items (indices, increasing) whose box may contain (x, y); NULL and
 * *count = 0 when none. */
const size_t *fl_flow_box_index_query(const fl_flow_box_index *ix, double x,
                                      double y, size_t *count);

/* flow.c: the flow's displacement of (x, y), integrated (no repair), with
 * d_s from the grid or (exact) from fl_flow_sample_exact. */
void fl_flow_displace(const fl_flow *flow, double x, double y, int exact,
                      double *dx, double *dy);
/* The map's displacement before the repair: integrated near the route
 * (level below 3 h), the nodes' displacements interpolated beyond 4 h,
 * blended smoothly in between, times fl_flow_border. Equal to the node
 * value times the node's border factor at every node. */
void fl_flow_base(const fl_flow *flow, double x, double y, double *dx,
                  double *dy);

/* The route's map's displacement at (x, y), after fl_flow_pre_map: the
 * base map blended with the repair's reference by the repair's weight k
 * (flow_repair.c), as the warp applies it. */
void fl_flow_route_disp(const fl_flow *flow, double x, double y, double *dx,
                        double *dy);

/* 0 on and outside the frame's border, rising smoothly to 1 at keep_level
 * inside it: the base map's displacement is multiplied by it, so that the
 * frame stays where it is and nothing crosses it. */
double fl_flow_border(const fl_flow *flow, double x, double y);
/* The share of the repair's reference displacement used at (x, y): 0 on
 * the route, inside the closed pockets of acute turns and on the frame's
 * border (and outside it), 1 from keep_level away from the route and the
 * border (exact d_s near the route), so that the repair never moves the
 * route, the pockets or the frame. */
double fl_flow_keep(const fl_flow *flow, double x, double y);

/* flow_repair.c: smooths the node displacements and grows the repair
 * window around folded cells until none is left (or the rounds run out). */
fl_status fl_flow_repair(fl_flow *flow, int n_threads, fl_error *err);
/* One more round of the repair around the n points xy (x, y pairs, where
 * the route's map is applied: after fl_flow_pre_map), out to radius. */
fl_status fl_flow_repair_around(fl_flow *flow, const double *xy, size_t n,
                                double radius, int n_threads, fl_error *err);
/* flow_shear.c: (x, y) moved by the shears of flow's sheared pieces of
 * close legs (flow->shear). */
void fl_flow_shear_point(const fl_flow *flow, double *x, double *y);

/* What comes before the route's map: the focus points, the legs' flow
 * and shears, the turns' zooms and the roundabouts' enlargements. */
void fl_flow_pre_map(const fl_flow *flow, double *x, double *y);

/* The share of a route's flow's set-up progress that its correction
 * takes (it took 3-8 % on the derived routes). */
#define FL_CORRECT_SHARE 0.07
/* flow_correct.c: measures where the old symbol's edge (about model's
 * route before the warp; model borrowed) ends closer than w1 to the moved
 * route after the route's map, and sets flow->push to push it out; on
 * the legs' flow (no moved route kept) it does nothing. */
fl_status fl_flow_correct(fl_flow *flow, const fl_model *model, int n_threads,
                          fl_error *err);
/* (x, y), after the route's map, moved by the corridor's correction. */
void fl_flow_correct_point(const fl_flow *flow, double *x, double *y);
/* Releases flow->push (and sets it NULL). */
void fl_flow_push_free(fl_flow *flow);

/* 3 t^2 - 2 t^3 of t clamped to [0, 1]: the smooth step of the flow's
 * fades. */
static inline double fl_smoothstep(double t)
{
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    return t * t * (3.0 - 2.0 * t);
}

/* How far the shear of close legs (flow_shear.c) fades out, in its push D:
 * along a piece beyond its ends and across it beyond the legs. */
#define FL_SHEAR_FADE 6.0

/* Which close legs the flow moves apart: none (separate 0), or the runs
 * of ridge segments (fl_flow_leg_foci; a run: segments that share their
 * ends) that use marks, all of them when use is NULL. */
typedef struct fl_legs_choice {
    int separate;
    const unsigned char *use; /* n_use values, one per piece of a run (a
                               * ridge segment): 0 in place, 1 moved by the
                               * legs' flow, 2 sheared apart
                               * (flow_shear.c); NULL: all by the flow */
    size_t n_use;
    int attempt;              /* FL_LEGS_AUTO's try, from 0 (with close
                               * legs, try k takes [1 - 2^-k, 1 - 2^-k-1]
                               * of the set-up's progress); -1: none */
    int with_wide;            /* 0: the pieces of wide pairs (legs
                               * farther apart than W1) stay in place
                               * whatever use says */
} fl_legs_choice;

/* flow_legs.c: whether a ridge segment of fl_flow_leg_foci is the piece
 * of a wide pair (legs at least W1 apart). */
int fl_flow_ridge_wide(const fl_focus *ridge);

/* flow.c: builds the flow model of a model's route with the close legs
 * that legs chooses moved apart; *out is the caller's (fl_flow_free). */
fl_status fl_flow_build_with(const fl_model *model, const fl_legs_choice *legs,
                             int n_threads, fl_flow **out, fl_error *err);
/* flow_legs_auto.c: builds it as the model asks; with FL_LEGS_AUTO, moves
 * apart the close legs whose moving folds no cell of the quality report's
 * grid near them, after repairing there. The flow built keeps its exact
 * integrations in a memo (flow_memo.c) from then on. *out is the caller's
 * (fl_flow_free). */
fl_status fl_flow_build(const fl_model *model, int n_threads, fl_flow **out,
                        fl_error *err);
void fl_flow_free(fl_flow *flow);
/* The whole map of the flow blend at one finite point. */
void fl_flow_warp_point(const fl_flow *flow, double *x, double *y);

#endif /* FL_FLOW_H */
