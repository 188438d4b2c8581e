/*
 * test_flow.c: the flow blend (FL_BLEND_FLOW, docs/quality.md). Along a
 * long straight route the flow is the level map of the paper's D across
 * the fade length F = fmax - T ln 2 (fmax = 5 w1, T = w1 / 2: the soft
 * minimum of fmax with an unblocked cap, which is fmax too), computed here
 * with the public fl_distortion. Sharp turns and close parallel legs must
 * not fold; the model must be prepared before it warps.
 */
#include "fl_test.h"
#include "fl_helsinki_b_piece.h"

#include <stdlib.h>

/* W0 8, W1 40: half-widths w0 4, w1 20; c0 = 0.84 w0, c1 = w1. */
#define W_OLD 8.0
#define W_NEW 40.0
#define C0 (0.84 * 4.0)
#define C1 20.0
#define FADE (100.0 - 10.0 * log(2.0))

static double level_map(double c)
{
    return c >= FADE ? c : FADE * fl_distortion(c / FADE, C0 / FADE, C1 / FADE);
}

static fl_model *flow_model(const double *x, const double *y, size_t n,
                            double half_frame, int prepare)
{
    fl_error err;
    fl_model *m = fl_model_new(-half_frame, -half_frame, half_frame, half_frame, &err);
    assert_non_null(m);
    assert_int_equal(fl_model_add_polyline(m, FL_FOCUS_ROUTE, x, sizeof x[0], y,
                                           sizeof y[0], n, W_OLD, W_NEW, 40.0, NULL,
                                           &err),
                     FL_OK);
    assert_int_equal(fl_model_set_blend(m, FL_BLEND_FLOW, &err), FL_OK);
    /* the flow alone: legs stay where they are */
    assert_int_equal(fl_model_set_separate_legs(m, FL_LEGS_KEEP, &err), FL_OK);
    if (prepare)
        assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    return m;
}

/* A route of 2400 m, long enough that its ends change d_s in the middle
 * by less than a millimetre up to the fade length; built once for
 * the whole group. */
static int straight_setup(void **state)
{
    const double x[2] = {-1200.0, 1200.0}, y[2] = {0.0, 0.0};
    *state = flow_model(x, y, 2, 2000.0, 1);
    return 0;
}

static int straight_teardown(void **state)
{
    fl_model_free(*state);
    return 0;
}

/* Near the route (levels below 3 h = 6 m) every point is integrated: the
 * flow meets the level map to 1e-5 m (16 RK4 steps) and moves straight
 * out. */
static void test_straight_route_near_levels_are_the_level_map(void **state)
{
    const fl_model *m = *state;
    const double levels[] = {0.5, 1.0, 2.0, C0, 5.0, 5.9};
    for (size_t k = 0; k < sizeof levels / sizeof levels[0]; k++) {
        const double c = levels[k];
        FL_ASSERT_WARP(m, 0.0, c, 0.0, level_map(c), 1e-5);
        FL_ASSERT_WARP(m, 123.0, -c, 123.0, -level_map(c), 1e-5);
    }
    /* W0/2 (old half-width, times 0.84) goes to W1/2 */
    FL_ASSERT_WARP(m, 0.0, C0, 0.0, C1, 1e-5);
}

/* Farther out the nodes' displacements are interpolated (cubic
 * convolution on the 2 m grid): within 2 mm of the level map. */
static void test_straight_route_far_levels_are_interpolated(void **state)
{
    const fl_model *m = *state;
    const double levels[] = {7.0, 10.0, 15.3, 20.0, 40.0, 61.7, 80.0, 90.0};
    for (size_t k = 0; k < sizeof levels / sizeof levels[0]; k++) {
        const double c = levels[k];
        FL_ASSERT_WARP(m, 0.7, c, 0.7, level_map(c), 2e-3);
        FL_ASSERT_WARP(m, -91.1, -c, -91.1, -level_map(c), 2e-3);
    }
}

/* The route itself, and everything beyond the fade length or outside the
 * frame, stays where it is. */
static void test_what_does_not_move(void **state)
{
    const fl_model *m = *state;
    FL_ASSERT_WARP(m, 0.0, 0.0, 0.0, 0.0, 1e-9);
    FL_ASSERT_WARP(m, 517.3, 0.0, 517.3, 0.0, 1e-9);
    /* the fade end: the interpolation's stencil reaches 2 nodes (4 m) */
    FL_ASSERT_WARP(m, 0.0, 95.0, 0.0, 95.0, 0.03);
    FL_ASSERT_WARP(m, 0.0, 100.0, 0.0, 100.0, 0.0);
    FL_ASSERT_WARP(m, 0.0, -140.0, 0.0, -140.0, 0.0);
    FL_ASSERT_WARP(m, 0.0, 900.0, 0.0, 900.0, 0.0);
    FL_ASSERT_WARP(m, 1500.0, 10.0, 1500.0, 10.0, 0.0);
}

/* A small frame close to the route, with widths that need all its room:
 * the border and what lies outside stay exactly, and nothing inside
 * crosses the border. */
static void test_the_frame_stays_and_nothing_crosses_it(void **state)
{
    (void)state;
    fl_error err;
    fl_model *m = fl_model_new(0.0, 0.0, 100.0, 64.0, &err);
    const double x[2] = {20.0, 80.0}, y[2] = {32.0, 32.0};
    assert_int_equal(fl_model_add_polyline(m, FL_FOCUS_ROUTE, x, sizeof x[0], y,
                                           sizeof y[0], 2, 32.0, 48.0, 16.0, NULL, &err),
                     FL_OK);
    assert_int_equal(fl_model_set_blend(m, FL_BLEND_FLOW, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    for (double t = 0.0; t <= 1.0; t += 1.0 / 64.0) {
        FL_ASSERT_WARP(m, 100.0 * t, 0.0, 100.0 * t, 0.0, 0.0);
        FL_ASSERT_WARP(m, 100.0 * t, 64.0, 100.0 * t, 64.0, 0.0);
        FL_ASSERT_WARP(m, 0.0, 64.0 * t, 0.0, 64.0 * t, 0.0);
        FL_ASSERT_WARP(m, 100.0, 64.0 * t, 100.0, 64.0 * t, 0.0);
        FL_ASSERT_WARP(m, 101.0, 64.0 * t, 101.0, 64.0 * t, 0.0);
        FL_ASSERT_WARP(m, 100.0 * t, 64.5, 100.0 * t, 64.5, 0.0);
    }
    for (double px = 0.05; px < 100.0; px += 0.5)
        for (double py = 0.05; py < 64.0; py += 0.5) {
            double wx = px, wy = py;
            fl_warp_xy(m, &wx, sizeof wx, &wy, sizeof wy, 1, NULL, NULL);
            assert_true(wx > 0.0 && wx < 100.0 && wy > 0.0 && wy < 64.0);
        }
    fl_model_free(m);
}

/* Counts the triangles of a grid (step `step` over [x0, x1] x [y0, y1])
 * that are flat or flipped after the warp. */
static long folded_triangles(const fl_model *m, double x0, double y0, double x1,
                             double y1, double step)
{
    const long nx = (long)((x1 - x0) / step) + 1, ny = (long)((y1 - y0) / step) + 1;
    double *px = malloc((size_t)(nx * ny) * sizeof *px);
    double *py = malloc((size_t)(nx * ny) * sizeof *py);
    assert_non_null(px);
    assert_non_null(py);
    for (long j = 0; j < ny; j++)
        for (long i = 0; i < nx; i++) {
            px[j * nx + i] = x0 + (double)i * step;
            py[j * nx + i] = y0 + (double)j * step;
        }
    assert_int_equal(fl_warp_xy(m, px, sizeof *px, py, sizeof *py, (size_t)(nx * ny),
                                NULL, NULL),
                     FL_OK);
    long folded = 0;
    for (long j = 0; j + 1 < ny; j++)
        for (long i = 0; i + 1 < nx; i++) {
            const long a = j * nx + i, b = a + 1, c = a + nx + 1, d = a + nx;
            const double t1 = (px[b] - px[a]) * (py[c] - py[a]) -
                              (py[b] - py[a]) * (px[c] - px[a]);
            const double t2 = (px[c] - px[a]) * (py[d] - py[a]) -
                              (py[c] - py[a]) * (px[d] - px[a]);
            folded += (t1 <= 0.0) + (t2 <= 0.0);
        }
    free(px);
    free(py);
    return folded;
}

/* The flow model of the route, prepared, with no fold left after at most
 * max_rounds rounds of its repair. */
static fl_model *repaired_model(const double *x, const double *y, size_t n,
                                int max_rounds)
{
    fl_model *m = flow_model(x, y, n, 1000.0, 1);
    long left = -1;
    int rounds = -1;
    fl_model_flow_stats(m, &left, &rounds);
    assert_int_equal(left, 0);
    assert_true(rounds >= 0 && rounds <= max_rounds);
    return m;
}

/* A hairpin of about 6 degrees: the paper's blend folds here; the flow
 * with its repair does not, on a grid finer than its own. */
static void test_hairpin_does_not_fold(void **state)
{
    (void)state;
    const double x[3] = {0.0, 300.0, 0.0}, y[3] = {0.0, 0.0, 30.0};
    fl_model *m = repaired_model(x, y, 3, 12);
    assert_int_equal(folded_triangles(m, -150.0, -150.0, 450.5, 180.5, 1.5), 0);

    fl_error err;
    fl_model *paper = flow_model(x, y, 3, 1000.0, 0);
    assert_int_equal(fl_model_set_blend(paper, FL_BLEND_PAPER, &err), FL_OK);
    assert_true(folded_triangles(paper, -150.0, -150.0, 450.5, 180.5, 1.5) > 0);
    fl_model_free(paper);
    fl_model_free(m);
}

/* A piece of a route derived from the Helsinki data (helsinki_b, shifted
 * to the origin): it comes down a street, jogs east round a corner and
 * south round another, out along a block and back (a loop 13 m wide),
 * and on south. The lines of d_s that pass through the blocked core
 * inside the concave corner at (8, 9) are capped there and carried that
 * cap north-east as a ray a few metres wide, 100 m and more, beside
 * lines that run free and move 11 m: a crease folded along it (290 of
 * the 0.5 m triangles below) until the caps were smoothed across the
 * lines away from the route; 4 are left, two cells at (113, 122), 150 m
 * from the corner. */
static void test_a_corner_casts_no_crease(void **state)
{
    (void)state;
    fl_model *m = repaired_model(helsinki_b_x, helsinki_b_y, HELSINKI_B_N, 12);
    assert_true(folded_triangles(m, 40.0, 40.0, 130.0, 150.0, 0.5) <= 4);
    fl_model_free(m);
}

static double segment_distance(double px, double py, double ax, double ay,
                               double bx, double by)
{
    const double vx = bx - ax, vy = by - ay;
    double t = ((px - ax) * vx + (py - ay) * vy) / (vx * vx + vy * vy);
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    return hypot(px - ax - t * vx, py - ay - t * vy);
}

static double polyline_distance(const double *x, const double *y, size_t n,
                                double px, double py)
{
    double d = INFINITY;
    for (size_t k = 0; k + 1 < n; k++)
        d = fmin(d, segment_distance(px, py, x[k], y[k], x[k + 1], y[k + 1]));
    return d;
}

/* A zig-zag of the Munich route (Traumpfad, near Marienplatz): a turn of
 * 83 degrees and, 7 m on, one of 46 degrees back, legs of 2 to 9 m. The
 * pocket between the short legs lies within W0/2 of the route; closed by
 * a mouth it stays, so the map around it opens without folding, and the
 * repair has next to nothing to do (without the mouth: 8 rounds, and
 * 1,882 of these samples left inside W1/2). */
static void test_zigzag_pocket_is_closed(void **state)
{
    (void)state;
    const double x[10] = {40.0, 48.9, 51.1, 56.4, 51.6, 49.4, 50.9, 57.3, 71.2, 160.0};
    const double y[10] = {230.0, 170.5, 161.8, 149.7, 148.3, 147.7, 146.9, 143.2, 133.9, 80.0};
    fl_model *m = repaired_model(x, y, 10, 2);
    assert_int_equal(folded_triangles(m, 20.0, 110.0, 100.0, 190.0, 0.25), 0);
    /* every sample between W0/2 and W1/2 of the route, every 0.25 m */
    long band = 0, inside = 0;
    for (double py = 110.0; py <= 190.0; py += 0.25)
        for (double px = 20.0; px <= 100.0; px += 0.25) {
            const double d = polyline_distance(x, y, 10, px, py);
            if (!(d > 4.0 && d < 20.0))
                continue;
            double wx = px, wy = py;
            fl_warp_xy(m, &wx, sizeof wx, &wy, sizeof wy, 1, NULL, NULL);
            band++;
            inside += polyline_distance(x, y, 10, wx, wy) < 20.0 - 1e-6;
        }
    assert_true(band > 40000);
    assert_true(inside < 150);
    fl_model_free(m);
}

/* The largest distance between the warps of a and b over a grid of step
 * `step` in [x0, x1] x [y0, y1]; *moved: the largest displacement by a. */
static double largest_difference(const fl_model *a, const fl_model *b, double x0,
                                 double y0, double x1, double y1, double step,
                                 double *moved)
{
    double worst = 0.0;
    *moved = 0.0;
    for (double py = y0; py <= y1; py += step)
        for (double px = x0; px <= x1; px += step) {
            double ax = px, ay = py, bx = px, by = py;
            fl_warp_xy(a, &ax, sizeof ax, &ay, sizeof ay, 1, NULL, NULL);
            fl_warp_xy(b, &bx, sizeof bx, &by, sizeof by, 1, NULL, NULL);
            worst = fmax(worst, hypot(ax - bx, ay - by));
            *moved = fmax(*moved, hypot(ax - px, ay - py));
        }
    return worst;
}

/* The smooth route distance does not depend on how a straight part of
 * the route is cut: a route whose legs are cut into 37 collinear pieces
 * each (as OpenStreetMap cuts a straight street at every crossing) maps
 * every point as the uncut route does, within 1e-9 m (the pieces' own
 * windows gave up to 0.45 m of difference before they were joined). */
static void test_collinear_pieces_are_one_segment(void **state)
{
    (void)state;
    const double x[3] = {0.0, 300.0, 300.0}, y[3] = {0.0, 0.0, 300.0};
    enum { K = 37 };
    double cx[2 * K + 1], cy[2 * K + 1];
    size_t n = 0;
    cx[n] = x[0], cy[n++] = y[0];
    for (int leg = 0; leg < 2; leg++)
        for (int k = 1; k <= K; k++) {
            cx[n] = x[leg] + (x[leg + 1] - x[leg]) * k / K;
            cy[n++] = y[leg] + (y[leg + 1] - y[leg]) * k / K;
        }
    fl_model *uncut = flow_model(x, y, 3, 1000.0, 1);
    fl_model *cut = flow_model(cx, cy, n, 1000.0, 1);
    assert_int_equal(fl_model_focus_count(cut), 2 * K);
    double moved;
    const double worst = largest_difference(uncut, cut, -150.0, -150.0, 450.0, 450.0, 7.3,
                                            &moved);
    assert_true(moved > 10.0);
    assert_true(worst < 1e-9);
    fl_model_free(cut);
    fl_model_free(uncut);
}

/* A straight route of 40 m cut into 80 distinct pieces of 0.5 m (the cut
 * points 1e-7 m to alternate sides: not collinear, too straight for
 * vertex terms). Every piece lies within the windows' full weight of the
 * points near the middle as they move (less than 40 m from them), so d_s
 * is the straight segment's there: the pieces' integrals add up to its
 * integral. d_s sums the 80 terms at every point a chunk of 32 at a time
 * (src/smooth_distance.c): the map is the straight route's near the route
 * (integrated on the exact d_s) and farther out (the grid's nodes). */
static void test_a_route_of_many_short_pieces_maps_as_the_straight_one(void **state)
{
    (void)state;
    enum { K = 80 };
    const double x[2] = {-20.0, 20.0}, y[2] = {0.0, 0.0};
    double cx[K + 1], cy[K + 1];
    for (int k = 0; k <= K; k++) {
        cx[k] = -20.0 + 0.5 * k;
        cy[k] = k == 0 || k == K ? 0.0 : (k % 2 ? 1e-7 : -1e-7);
    }
    fl_model *straight = flow_model(x, y, 2, 1000.0, 1);
    fl_model *cut = flow_model(cx, cy, K + 1, 1000.0, 1);
    assert_int_equal(fl_model_focus_count(cut), K);
    double moved;
    /* near: 5e-10 m */
    double worst = largest_difference(straight, cut, -5.3, 2.1, 5.0, 5.9, 0.3, &moved);
    assert_true(moved > 8.0);
    assert_true(worst < 1e-8);
    worst = largest_difference(straight, cut, -5.3, -5.9, 5.0, -2.1, 0.3, &moved);
    assert_true(moved > 8.0);
    assert_true(worst < 1e-8);
    /* farther out: 2e-5 m (the nodes' fade lengths are traced on d_s
     * with steps that amplify the last bits) */
    worst = largest_difference(straight, cut, -5.3, 7.0, 5.0, 40.0, 0.9, &moved);
    assert_true(moved > 10.0);
    assert_true(worst < 1e-4);
    fl_model_free(cut);
    fl_model_free(straight);
}

/* A staircase route of 60 steps of 4 m: a vertex term at each of its 59
 * turns, some 40 of them within reach of a point near it, summed a chunk
 * of 32 at a time (src/smooth_distance.c). Drawn from its other end, the
 * route lists its segments and vertices the other way round, so that
 * other ones fall in each chunk: the map is the same (to the rounding of
 * the sums). */
static void test_a_route_drawn_the_other_way_maps_the_same(void **state)
{
    (void)state;
    enum { K = 60 };
    double x[K + 1], y[K + 1], rx[K + 1], ry[K + 1];
    x[0] = y[0] = 0.0;
    for (int k = 1; k <= K; k++) {
        x[k] = x[k - 1] + (k % 2 ? 4.0 : 0.0);
        y[k] = y[k - 1] + (k % 2 ? 0.0 : 4.0);
    }
    for (int k = 0; k <= K; k++) {
        rx[k] = x[K - k];
        ry[k] = y[K - k];
    }
    fl_model *forward = flow_model(x, y, K + 1, 1000.0, 1);
    fl_model *back = flow_model(rx, ry, K + 1, 1000.0, 1);
    double moved;
    /* beside the staircase, near it and farther out */
    const double worst = largest_difference(forward, back, 40.3, 80.7, 160.0, 200.0, 3.7,
                                            &moved);
    assert_true(moved > 10.0);
    assert_true(worst < 1e-9);
    fl_model_free(back);
    fl_model_free(forward);
}

/* flow_model's route (frame of half-size 1000 m) and a second piece of
 * route, prepared. */
static fl_model *with_second_piece(const double *x, const double *y, size_t n,
                                   const double *x2, const double *y2, size_t n2)
{
    fl_error err;
    fl_model *m = flow_model(x, y, n, 1000.0, 0);
    assert_int_equal(fl_model_add_polyline(m, FL_FOCUS_ROUTE, x2, sizeof x2[0], y2,
                                           sizeof y2[0], n2, W_OLD, W_NEW, 40.0, NULL,
                                           &err),
                     FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    return m;
}

/* d_s has finite reach (every term windowed by its distance, 0 beyond
 * 4 fmax = 400 m): a second route piece 1 km away leaves the map around the
 * first exactly as it was. The grid's origin is the frame's corner in both
 * models, so their nodes coincide. */
static void test_far_route_pieces_change_nothing(void **state)
{
    (void)state;
    const double x[3] = {-900.0, -600.0, -450.0}, y[3] = {-900.0, -900.0, -750.0};
    const double fx[2] = {300.0, 700.0}, fy[2] = {300.0, 350.0};
    fl_model *alone = flow_model(x, y, 3, 1000.0, 1);
    fl_model *both = with_second_piece(x, y, 3, fx, fy, 2);
    double moved;
    const double worst = largest_difference(alone, both, -995.0, -995.0, -300.0, -600.0,
                                            3.7, &moved);
    assert_true(moved > 10.0);
    FL_ASSERT_NEAR(worst, 0.0, 0.0);
    /* and the far piece moves its own surroundings */
    FL_ASSERT_WARP(alone, 500.0, 345.0, 500.0, 345.0, 0.0);
    double wx = 500.0, wy = 345.0;
    fl_warp_xy(both, &wx, sizeof wx, &wy, sizeof wy, 1, NULL, NULL);
    assert_true(wy > 350.0);
    fl_model_free(both);
    fl_model_free(alone);
}

/* Two legs 15 m apart: by default what lies between them stays between
 * them (the route does not move), the ridge line in the middle stays put,
 * and nothing folds. */
static void test_parallel_legs_keep_their_order(void **state)
{
    (void)state;
    const double x[4] = {0.0, 400.0, 400.0, 0.0}, y[4] = {0.0, 0.0, 15.0, 15.0};
    fl_model *m = flow_model(x, y, 4, 1000.0, 1);
    for (double px = 40.0; px <= 360.0; px += 7.3)
        for (double py = 0.5; py < 15.0; py += 0.5) {
            double wx = px, wy = py;
            fl_warp_xy(m, &wx, sizeof wx, &wy, sizeof wy, 1, NULL, NULL);
            assert_true(wy > 0.0 && wy < 15.0);
        }
    FL_ASSERT_WARP(m, 200.0, 7.5, 200.0, 7.5, 1e-6);
    FL_ASSERT_WARP(m, 200.0, 15.0, 200.0, 15.0, 1e-9);
    assert_int_equal(folded_triangles(m, -150.0, -150.0, 550.5, 170.5, 1.5), 0);
    fl_model_free(m);
}

/* A right-angled turn (arms of 200 m along +x and +y) and a second route
 * piece 35 m outside its first arm: between them the flow has no room
 * and moves nothing, while inside the turn it pushes the map away from
 * the arm. The repair runs round the turn (past its gentle rounds), and
 * its reference, smoothed side by side of the route, leaves the blocked
 * side as it is: before, smoothed across the arm, it carried the inside's
 * push over the line and pulled points 2 m outside it 0.9 m towards it. */
static void test_a_blocked_side_stays_in_the_repair_too(void **state)
{
    (void)state;
    const double x[3] = {200.0, 0.0, 0.0}, y[3] = {0.0, 0.0, 200.0};
    const double px[2] = {-20.0, 180.0}, py[2] = {-35.0, -35.0};
    fl_model *m = with_second_piece(x, y, 3, px, py, 2);
    int rounds = 0;
    fl_model_flow_stats(m, NULL, &rounds);
    assert_true(rounds > 4);
    for (double qx = 8.0; qx <= 120.0; qx += 2.0)
        for (double qy = -0.5; qy >= -8.0; qy -= 0.5)
            FL_ASSERT_WARP(m, qx, qy, qx, qy, 1e-9);
    double wx = 10.0, wy = 5.0; /* inside the turn: pushed away from the arm */
    fl_warp_xy(m, &wx, sizeof wx, &wy, sizeof wy, 1, NULL, NULL);
    assert_true(wy > 10.0);
    fl_model_free(m);
}

/* The two carriageways of a street, 9 m apart, as separate pieces: what
 * lies between them has no room to move and stays; next to either line
 * the blockage cap is its own side's (not the outer side's, across the
 * line, where the map is pushed out): nothing between them moves, and a
 * grid of 0.25 m over the street does not fold. */
static void test_close_carriageways_leave_the_street_between(void **state)
{
    (void)state;
    const double x[2] = {0.0, 400.0}, y0[2] = {0.0, 0.0}, y1[2] = {9.0, 9.0};
    fl_model *m = with_second_piece(x, y0, 2, x, y1, 2);
    for (double py = 0.25; py < 9.0; py += 0.25)
        FL_ASSERT_WARP(m, 200.0, py, 200.0, py, 1e-9);
    assert_int_equal(folded_triangles(m, 150.0, -3.0, 250.0, 12.0, 0.25), 0);
    fl_model_free(m);
}

/* With fl_model_set_separate_legs the ridge between the legs is the route
 * of a flow of its own (old width the gap, 15 m, new width 3.6 w1 = 72 m):
 * the legs, 7.5 m from the ridge, go to its level map's 7.5 + shift, the
 * paper's D across the fade 5 x 36 - 18 ln 2 (soft minimum of fmax with an
 * unblocked cap), with c0 = 0.84 x 7.5 and c1 = 36: 37.198 m from the
 * ridge, 74.40 m apart (room for both corridors and the fade between
 * them), within 5 cm: the route flow keeps the moved legs as chords
 * within w0 / 800 of their image, and a point of the image up to that far
 * off a chord moves by the level map's slope there (about 6) times as
 * much. What lay between them stays between them in its order, the
 * ridge stays near the middle (the route flow between the moved legs is
 * sampled on a grid that is not symmetric about it), and the report's
 * grid (W0/2) sees no fold. */
static double legs_level(double c)
{
    const double fade = 180.0 - 18.0 * log(2.0);
    return fade * fl_distortion(c / fade, 0.84 * 7.5 / fade, 36.0 / fade);
}

/* The legs y = 0 and y = 15 of a prepared model at x = px went to the
 * legs' level map, runs runs of close legs found and all of them moved. */
static void assert_legs_apart(const fl_model *m, double px, size_t n_runs)
{
    size_t runs = 0, moved = 0, pieces = 0, pieces_moved = 0;
    fl_model_legs_stats(m, &runs, &moved);
    assert_true(runs == n_runs && moved == n_runs);
    /* straight legs: one piece a run */
    fl_model_legs_pieces(m, &pieces, &pieces_moved);
    assert_true(pieces == n_runs && pieces_moved == n_runs);
    FL_ASSERT_WARP(m, px, 0.0, px, 7.5 - legs_level(7.5), 0.05);
    FL_ASSERT_WARP(m, px, 15.0, px, 7.5 + legs_level(7.5), 0.05);
}

static void test_separate_legs_move_apart(void **state)
{
    (void)state;
    fl_error err;
    const double x[4] = {0.0, 400.0, 400.0, 0.0}, y[4] = {0.0, 0.0, 15.0, 15.0};
    fl_model *m = flow_model(x, y, 4, 1000.0, 0);
    assert_int_equal(fl_model_set_separate_legs(m, FL_LEGS_SEPARATE, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    const double lo = 7.5 - legs_level(7.5), hi = 7.5 + legs_level(7.5);
    assert_true(fabs(lo + 29.698) < 1e-3 && fabs(hi - 44.698) < 1e-3);
    for (double px = 0.0; px <= 350.0; px += 25.0) {
        double ax = px, ay = 0.0, bx = px, by = 15.0;
        fl_warp_xy(m, &ax, sizeof ax, &ay, sizeof ay, 1, NULL, NULL);
        fl_warp_xy(m, &bx, sizeof bx, &by, sizeof by, 1, NULL, NULL);
        if (px >= 100.0 && px <= 275.0) {
            /* along the legs' middle: the level map (the legs' flow fades
             * over 5 x 36 m, from the ends and the connecting leg) */
            assert_true(fabs(ay - lo) < 0.05 && fabs(by - hi) < 0.05);
            assert_true(fabs(ax - px) < 0.01 && fabs(bx - px) < 0.01);
        }
        assert_true(by - ay > 2.0 * 28.0);
        if (px == 0.0)
            continue; /* the legs' ends: checked on a fine grid below */
        double last = ay;
        for (double py = 0.5; py < 15.0; py += 0.5) {
            double wx = px, wy = py;
            fl_warp_xy(m, &wx, sizeof wx, &wy, sizeof wy, 1, NULL, NULL);
            assert_true(wy > last && wy < by);
            last = wy;
        }
    }
    double rx = 200.0, ry = 7.5;
    fl_warp_xy(m, &rx, sizeof rx, &ry, sizeof ry, 1, NULL, NULL);
    assert_true(fabs(rx - 200.0) < 0.01 && fabs(ry - 7.5) < 0.3);
    /* the connecting leg is short: the legs fade back towards 15 m there */
    double ax = 400.0, ay = 0.0, bx = 400.0, by = 15.0;
    fl_warp_xy(m, &ax, sizeof ax, &ay, sizeof ay, 1, NULL, NULL);
    fl_warp_xy(m, &bx, sizeof bx, &by, sizeof by, 1, NULL, NULL);
    assert_true(by - ay > 15.0 && by - ay < 56.0);
    long left = -1;
    fl_model_flow_stats(m, &left, NULL);
    assert_int_equal(left, 0);
    assert_int_equal(folded_triangles(m, -150.0, -150.0, 550.0, 170.0, 4.0), 0);
    /* at the legs' ends the round caps of d_s push what lies between them
     * sideways too (its order across them changes, at x = 0 from y = 11.5
     * on), but nothing folds, even on cells of 25 cm */
    assert_int_equal(folded_triangles(m, -20.0, -5.0, 20.0, 20.0, 0.25), 0);
    fl_model_free(m);
}

/* Two U-turns of one route, 15 m and 30 m wide, 1000 m apart: each
 * ridge's level map starts at 0.84 of its own half gap (6.3 and 12.6 m)
 * and sends it to 36 m, so each pair of legs goes to its own level map,
 * within 5 cm as above: 74.40 m and 76.78 m apart. With the narrowest
 * gap's start for both, as before, the wide U-turn's legs went 89.15 m
 * apart, and the legs' flow sent what lay half way between its ridge
 * and a leg to 37.20 m from the ridge instead of 27.07 m (the route's
 * flow then pushes it away from the moved leg). */
static double legs_level_from(double c, double c0)
{
    const double fade = 180.0 - 18.0 * log(2.0);
    return fade * fl_distortion(c / fade, c0 / fade, 36.0 / fade);
}

static void test_each_pair_of_legs_moves_by_its_own_gap(void **state)
{
    (void)state;
    fl_error err;
    const double x[8] = {0.0, 400.0, 400.0, 0.0, 0.0, 400.0, 400.0, 0.0};
    const double y[8] = {15.0, 15.0, 0.0, 0.0, -1000.0, -1000.0, -1030.0, -1030.0};
    fl_model *m = flow_model(x, y, 8, 1400.0, 0);
    assert_int_equal(fl_model_set_separate_legs(m, FL_LEGS_SEPARATE, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    size_t pieces = 0, moved = 0;
    fl_model_legs_pieces(m, &pieces, &moved);
    assert_true(pieces == 2 && moved == 2);
    const double narrow = legs_level_from(7.5, 0.84 * 7.5);
    const double wide = legs_level_from(15.0, 0.84 * 15.0);
    FL_ASSERT_NEAR(2.0 * narrow, 74.395, 1e-3);
    FL_ASSERT_NEAR(2.0 * wide, 76.785, 1e-3);
    FL_ASSERT_NEAR(2.0 * legs_level_from(15.0, 0.84 * 7.5), 89.148, 1e-3);
    FL_ASSERT_NEAR(legs_level_from(7.5, 0.84 * 15.0), 27.066, 1e-3);
    FL_ASSERT_NEAR(legs_level_from(7.5, 0.84 * 7.5), 37.198, 1e-3);
    /* the middle of the legs (the legs' flow fades over 5 x 36 m from the
     * ridges' ends, and farther from the wider one's) */
    for (double px = 175.0; px <= 225.0; px += 25.0) {
        FL_ASSERT_WARP(m, px, 0.0, px, 7.5 - narrow, 0.05);
        FL_ASSERT_WARP(m, px, 15.0, px, 7.5 + narrow, 0.05);
        /* within 15 cm: the legs' flow has the narrow gap's grid (h =
         * 3.75 m), so the wide legs, 15 m = 4 h from their ridge, take
         * the nodes' interpolated displacement where the level map
         * magnifies the most (9 cm farther out than the level map); alone,
         * with h = 7.2 m, they are integrated exactly (within 5 mm) */
        FL_ASSERT_WARP(m, px, -1030.0, px, -1015.0 - wide, 0.15);
        FL_ASSERT_WARP(m, px, -1000.0, px, -1015.0 + wide, 0.15);
    }
    fl_model_free(m);
}

/* A new model moves the legs of one piece apart where that folds nothing
 * (FL_LEGS_AUTO, as this U-turn); FL_LEGS_KEEP keeps them, FL_LEGS_SEPARATE
 * moves them; separate pieces of the route side by side (two
 * carriageways) stay where they are. */
static void test_legs_of_one_piece_move_apart_when_asked(void **state)
{
    (void)state;
    fl_error err;
    const double x[4] = {0.0, 400.0, 400.0, 0.0}, y[4] = {0.0, 0.0, 15.0, 15.0};
    fl_model *m = fl_model_new(-1000.0, -1000.0, 1000.0, 1000.0, &err);
    assert_non_null(m);
    assert_int_equal(fl_model_add_polyline(m, FL_FOCUS_ROUTE, x, sizeof x[0], y,
                                           sizeof y[0], 4, W_OLD, W_NEW, 40.0, NULL,
                                           &err),
                     FL_OK);
    assert_int_equal(fl_model_set_blend(m, FL_BLEND_FLOW, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    assert_legs_apart(m, 200.0, 1);
    assert_int_equal(fl_model_set_separate_legs(m, FL_LEGS_KEEP, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    size_t runs = 9, moved = 9;
    fl_model_legs_stats(m, &runs, &moved);
    assert_true(runs == 0 && moved == 0);
    fl_model_legs_pieces(m, &runs, &moved);
    assert_true(runs == 0 && moved == 0);
    FL_ASSERT_WARP(m, 200.0, 0.0, 200.0, 0.0, 1e-9);
    FL_ASSERT_WARP(m, 200.0, 15.0, 200.0, 15.0, 1e-9);
    assert_int_equal(fl_model_set_separate_legs(m, FL_LEGS_SEPARATE, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    assert_legs_apart(m, 200.0, 1);
    fl_model_free(m);

    /* the same legs as two pieces, the second drawn back from x = 400 */
    m = fl_model_new(-1000.0, -1000.0, 1000.0, 1000.0, &err);
    assert_non_null(m);
    for (int piece = 0; piece < 2; piece++)
        assert_int_equal(fl_model_add_polyline(m, FL_FOCUS_ROUTE, x + 2 * piece,
                                               sizeof x[0], y + 2 * piece,
                                               sizeof y[0], 2, W_OLD, W_NEW, 40.0,
                                               NULL, &err),
                         FL_OK);
    assert_int_equal(fl_model_set_blend(m, FL_BLEND_FLOW, &err), FL_OK);
    assert_int_equal(fl_model_set_separate_legs(m, FL_LEGS_SEPARATE, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    FL_ASSERT_WARP(m, 200.0, 0.0, 200.0, 0.0, 1e-9);
    FL_ASSERT_WARP(m, 200.0, 15.0, 200.0, 15.0, 1e-9);
    fl_model_free(m);
}

/* Where moving the legs apart by the legs' flow folds the map, FL_LEGS_AUTO
 * shears them apart instead: a U-turn whose second leg turns north at its
 * end folds 6 cells of the report's grid where the moved leg meets the
 * turn; sheared, each point keeps its place along the ridge (y = 7.5) and
 * the legs go to 1.8 w1 = 36 m from it, and no cell of 4 m or 1 m folds
 * (before the shear, auto kept the legs: the map of FL_LEGS_KEEP). */
static void test_auto_shears_legs_whose_moving_folds(void **state)
{
    (void)state;
    fl_error err;
    const double x[5] = {0.0, 300.0, 300.0, 0.0, 0.0};
    const double y[5] = {0.0, 0.0, 15.0, 15.0, 200.0};
    fl_model *m = flow_model(x, y, 5, 1000.0, 0);
    assert_int_equal(fl_model_set_separate_legs(m, FL_LEGS_SEPARATE, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    assert_true(folded_triangles(m, -200.0, -200.0, 500.0, 400.0, 4.0) > 0);
    double sx = 150.0, sy = 15.0;
    fl_warp_xy(m, &sx, sizeof sx, &sy, sizeof sy, 1, NULL, NULL);
    assert_true(sy > 30.0); /* moved apart */
    assert_int_equal(fl_model_set_separate_legs(m, FL_LEGS_AUTO, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    size_t runs = 0, moved = 9;
    fl_model_legs_stats(m, &runs, &moved);
    assert_true(runs == 1 && moved == 1);
    size_t sheared = 9;
    fl_model_legs_sheared(m, &sheared);
    assert_int_equal(sheared, 1);
    assert_int_equal(folded_triangles(m, -200.0, -200.0, 500.0, 400.0, 4.0), 0);
    assert_int_equal(folded_triangles(m, -100.0, -100.0, 400.0, 300.0, 1.0), 0);
    FL_ASSERT_WARP(m, 150.0, 15.0, 150.0, 7.5 + 1.8 * 0.5 * W_NEW, 1e-9);
    FL_ASSERT_WARP(m, 150.0, 0.0, 150.0, 7.5 - 1.8 * 0.5 * W_NEW, 1e-9);
    fl_model_free(m);
}

/* The same U-turn turning south at its end: moved apart, its legs fold a
 * cell of the report's grid where the first leg meets the turn, and the
 * repair rounds around it unfold it, so FL_LEGS_AUTO moves them (the
 * legs at the level map of test_separate_legs_move_apart). */
static void test_auto_moves_legs_whose_fold_the_repair_undoes(void **state)
{
    (void)state;
    fl_error err;
    const double x[5] = {0.0, 300.0, 300.0, 0.0, 0.0};
    const double y[5] = {0.0, 0.0, 15.0, 15.0, -200.0};
    fl_model *m = flow_model(x, y, 5, 1000.0, 0);
    assert_int_equal(fl_model_set_separate_legs(m, FL_LEGS_AUTO, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    assert_legs_apart(m, 150.0, 1);
    assert_int_equal(folded_triangles(m, -200.0, -400.0, 500.0, 200.0, 4.0), 0);
    fl_model_free(m);
}

/* A model (frame +-1000 m) of the route (x, y)[0..n) and the kept line
 * (kx, ky)[0..nk). */
static fl_model *route_and_kept_model(const double *x, const double *y, size_t n,
                                      const double *kx, const double *ky, size_t nk)
{
    fl_error err;
    fl_model *m = fl_model_new(-1000.0, -1000.0, 1000.0, 1000.0, &err);
    assert_non_null(m);
    assert_int_equal(fl_model_add_polyline(m, FL_FOCUS_ROUTE, x, sizeof x[0], y,
                                           sizeof y[0], n, W_OLD, W_NEW, 40.0, NULL,
                                           &err),
                     FL_OK);
    assert_int_equal(fl_model_add_kept_line(m, kx, sizeof kx[0], ky, sizeof ky[0], nk,
                                            &err),
                     FL_OK);
    return m;
}

/* Asserts what fl_model_roundabouts_stats says of model m (the sentinels
 * show that it wrote both). */
static void assert_rings_enlarged(const fl_model *m, size_t enlarged, size_t together)
{
    size_t e = 99, t = 99;
    fl_model_roundabouts_stats(m, &e, &t);
    assert_int_equal(e, enlarged);
    assert_int_equal(t, together);
}

/* A 24-gon ring of radius 25 m about the origin, (rx, ry)[0..25) from
 * its bottom point counter-clockwise, and a model whose route comes up a
 * south arm, runs along the ring to its east point and leaves east
 * (route[0..9) receives it), the rest of the ring a kept line. */
/* The route of ring_model (n of x, y: 9, or 10 when it leaves the ring
 * tangentially) and the ring's 25 vertices rx, ry. */
static fl_model *ring_route_model(double *rx, double *ry, double *x, double *y,
                                  int tangential)
{
    const double r = 25.0, step = 8.0 * atan(1.0) / 24.0; /* 2 pi / 24 */
    for (int k = 0; k <= 24; k++) {
        rx[k] = r * cos(-2.0 * atan(1.0) + k * step); /* from the bottom */
        ry[k] = r * sin(-2.0 * atan(1.0) + k * step);
    }
    size_t n = 0;
    x[n] = 0.0, y[n++] = -300.0;
    for (int k = 0; k <= 6; k++)
        x[n] = rx[k], y[n++] = ry[k];
    if (tangential) {
        x[n] = 27.0, y[n++] = 40.0;
        x[n] = 27.0, y[n++] = 300.0;
    } else {
        x[n] = 300.0, y[n++] = 0.0;
    }
    /* the rest of the ring, from the east point round to the bottom */
    return route_and_kept_model(x, y, n, rx + 6, ry + 6, 19);
}

static fl_model *ring_model(double *rx, double *ry, double *x, double *y)
{
    return ring_route_model(rx, ry, x, y, 0);
}

/* A route that runs along a quarter of a roundabout (radius 25 m) between
 * two arms, the rest of the ring given as a kept line: every vertex of
 * the ring, on the route's arc or not, stays where it is, a point beside
 * the far side of the ring is pushed away from it, and the paper blend
 * ignores the kept line. */
static void test_kept_line_stays_like_the_route(void **state)
{
    (void)state;
    fl_error err;
    double rx[25], ry[25], x[9], y[9];
    const size_t n = 9;
    fl_model *m = ring_model(rx, ry, x, y);
    assert_int_equal(fl_model_kept_count(m), 18);
    assert_int_equal(fl_model_focus_count(m), n - 1);
    assert_int_equal(fl_model_set_blend(m, FL_BLEND_FLOW, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    for (int k = 0; k <= 24; k++)
        FL_ASSERT_WARP(m, rx[k], ry[k], rx[k], ry[k], 1e-6);
    /* 2 m outside the ring's west point: pushed out beyond 10 m */
    double px = -27.0, py = 0.0;
    fl_warp_xy(m, &px, sizeof px, &py, sizeof py, 1, NULL, NULL);
    assert_true(px < -35.0 && fabs(py) < 1.0);
    long left = -1;
    fl_model_flow_stats(m, &left, NULL);
    assert_int_equal(left, 0);

    /* the paper blend: the same as without the kept line */
    fl_model *plain = fl_model_new(-1000.0, -1000.0, 1000.0, 1000.0, &err);
    assert_int_equal(fl_model_add_polyline(plain, FL_FOCUS_ROUTE, x, sizeof x[0], y,
                                           sizeof y[0], n, W_OLD, W_NEW, 40.0, NULL,
                                           &err),
                     FL_OK);
    assert_int_equal(fl_model_set_blend(m, FL_BLEND_PAPER, &err), FL_OK);
    double ax = -27.0, ay = 0.0, bx = -27.0, by = 0.0;
    fl_warp_xy(m, &ax, sizeof ax, &ay, sizeof ay, 1, NULL, NULL);
    fl_warp_xy(plain, &bx, sizeof bx, &by, sizeof by, 1, NULL, NULL);
    assert_true(ax == bx && ay == by);

    /* bad input: nothing added */
    FL_ASSERT_ERROR(fl_model_add_kept_line(NULL, rx, sizeof rx[0], ry, sizeof ry[0], 3,
                                           &err),
                    err, FL_ERR_INVALID_ARGUMENT, "NULL model");
    FL_ASSERT_ERROR(fl_model_add_kept_line(m, rx, sizeof rx[0], ry, sizeof ry[0], 1, &err),
                    err, FL_ERR_INVALID_ARGUMENT, "at least 2 vertices");
    const double bad[2] = {0.0, NAN};
    FL_ASSERT_ERROR(fl_model_add_kept_line(m, rx, sizeof rx[0], bad, sizeof bad[0], 2, &err),
                    err, FL_ERR_NON_FINITE, "vertex 1 is not finite");
    assert_int_equal(fl_model_kept_count(m), 18);
    fl_model_free(plain);
    fl_model_free(m);
}

/* The same roundabout, enlarged (fl_model_add_roundabout): the ring moves
 * out by w1 - w0 = 16 m about its centre, what lies farther than w0
 * inside it stays exactly, the band of w0 along its inner side widens by
 * psi(r) = r + 16 ((r - a) / 4)^2 (a = the ring's least radius, 25 cos
 * 7.5 degrees for its chords, minus 4), nothing folds. */
static void test_roundabout_is_enlarged(void **state)
{
    (void)state;
    fl_error err;
    const double r = 25.0, step = 8.0 * atan(1.0) / 24.0;
    double rx[25], ry[25], x[9], y[9];
    fl_model *m = ring_model(rx, ry, x, y);
    assert_int_equal(fl_model_add_roundabout(m, rx, sizeof rx[0], ry, sizeof ry[0],
                                             25, &err),
                     FL_OK);
    assert_int_equal(fl_model_roundabout_count(m), 1);
    assert_int_equal(fl_model_set_blend(m, FL_BLEND_FLOW, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    const double delta = 0.5 * (W_NEW - W_OLD), w0 = 0.5 * W_OLD;
    for (int k = 7; k <= 24; k++) /* the kept part, its vertices */
        FL_ASSERT_WARP(m, rx[k], ry[k], rx[k] * (r + delta) / r,
                       ry[k] * (r + delta) / r, 1e-6);
    const double a = r * cos(0.5 * step) - w0;
    FL_ASSERT_WARP(m, -10.0, 0.0, -10.0, 0.0, 0.0);
    FL_ASSERT_WARP(m, 0.0, a - 0.5, 0.0, a - 0.5, 0.0);
    FL_ASSERT_WARP(m, -(a + 2.0), 0.0, -(a + 2.0 + delta * 0.25), 0.0, 1e-6);
    /* 2 m outside the ring's west point, within w0 of it: pushed out
     * beyond 15 m of the new ring, within its new half width (18.7 m: the
     * level map's target is where the gradient lines are 1.25 w1 long,
     * which the ring's bend brings nearer than w1 in d_s) */
    double px = -27.0, py = 0.0;
    fl_warp_xy(m, &px, sizeof px, &py, sizeof py, 1, NULL, NULL);
    assert_true(px < -(r + delta) - 15.0 && px > -(r + delta) - 0.5 * W_NEW &&
                fabs(py) < 1.0);
    long left = -1;
    fl_model_flow_stats(m, &left, NULL);
    assert_int_equal(left, 0);
    assert_rings_enlarged(m, 1, 0);

    /* bad input: nothing added */
    FL_ASSERT_ERROR(fl_model_add_roundabout(NULL, rx, sizeof rx[0], ry, sizeof ry[0], 3,
                                            &err),
                    err, FL_ERR_INVALID_ARGUMENT, "NULL model");
    FL_ASSERT_ERROR(fl_model_add_roundabout(m, rx, sizeof rx[0], ry, sizeof ry[0], 2, &err),
                    err, FL_ERR_INVALID_ARGUMENT, "at least 3 vertices");
    const double line_x[3] = {0.0, 1.0, 2.0}, line_y[3] = {0.0, 1.0, 2.0};
    FL_ASSERT_ERROR(fl_model_add_roundabout(m, line_x, sizeof line_x[0], line_y,
                                            sizeof line_y[0], 3, &err),
                    err, FL_ERR_INVALID_ARGUMENT, "not on one line");
    const double bad[3] = {0.0, NAN, 1.0};
    FL_ASSERT_ERROR(fl_model_add_roundabout(m, rx, sizeof rx[0], bad, sizeof bad[0], 3, &err),
                    err, FL_ERR_NON_FINITE, "vertex 1 is not finite");
    assert_int_equal(fl_model_roundabout_count(m), 1);
    fl_model_free(m);
}

/* Two 24-gon rings about the origin, of radius r_in (its centre at
 * (off, 0)) and 28 m, both roundabouts, and a route that comes up a south
 * arm onto the outer ring, runs along it to its east point, in along the
 * x axis to the inner ring, along that to its top and out north; the rest
 * of both rings kept lines. (ix, iy) and (ox, oy) receive the rings'
 * vertices. */
static fl_model *nest_model(double r_in, double off, double *ix, double *iy,
                            double *ox, double *oy)
{
    fl_error err;
    const double step = 8.0 * atan(1.0) / 24.0, start = -2.0 * atan(1.0);
    for (int k = 0; k <= 24; k++) {
        ix[k] = off + r_in * cos(start + k * step);
        iy[k] = r_in * sin(start + k * step);
        ox[k] = 28.0 * cos(start + k * step);
        oy[k] = 28.0 * sin(start + k * step);
    }
    double x[16], y[16];
    size_t n = 0;
    x[n] = 0.0, y[n++] = -300.0;
    for (int k = 0; k <= 6; k++) /* the outer ring, bottom to east */
        x[n] = ox[k], y[n++] = oy[k];
    for (int k = 6; k <= 12; k++) /* the inner ring, east to top */
        x[n] = ix[k], y[n++] = iy[k];
    x[n] = off, y[n++] = 300.0;
    fl_model *m = route_and_kept_model(x, y, n, ox + 6, oy + 6, 19);
    double kx[19], ky[19]; /* the inner ring from its top round to its east point */
    for (int k = 0; k < 19; k++)
        kx[k] = ix[(12 + k) % 24], ky[k] = iy[(12 + k) % 24];
    assert_int_equal(fl_model_add_kept_line(m, kx, sizeof kx[0], ky, sizeof ky[0], 19,
                                            &err),
                     FL_OK);
    assert_int_equal(fl_model_add_roundabout(m, ix, sizeof ix[0], iy, sizeof iy[0], 25,
                                             &err),
                     FL_OK);
    assert_int_equal(fl_model_add_roundabout(m, ox, sizeof ox[0], oy, sizeof oy[0], 25,
                                             &err),
                     FL_OK);
    assert_int_equal(fl_model_set_blend(m, FL_BLEND_FLOW, &err), FL_OK);
    assert_int_equal(fl_model_set_separate_legs(m, FL_LEGS_KEEP, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    return m;
}

/* Three 24-gon rings about the origin (radii 10, 24 and 38 m; (x, y)[k]
 * receives ring k's vertices, the innermost first), all roundabouts, and a
 * route up a south arm onto the outer ring, along it to its east point,
 * in along the x axis to the middle ring, along that to its top, in to
 * the inner ring, along that to its west point and out west; the rest of
 * each ring kept lines. */
static fl_model *nest3_model(double x[3][25], double y[3][25])
{
    fl_error err;
    const double radius[3] = {10.0, 24.0, 38.0};
    const double step = 8.0 * atan(1.0) / 24.0, start = -2.0 * atan(1.0);
    for (int r = 0; r < 3; r++)
        for (int k = 0; k <= 24; k++) {
            x[r][k] = radius[r] * cos(start + k * step);
            y[r][k] = radius[r] * sin(start + k * step);
        }
    double rx[24], ry[24];
    size_t n = 0;
    rx[n] = 0.0, ry[n++] = -300.0;
    for (int k = 0; k <= 6; k++) /* outer, bottom to east */
        rx[n] = x[2][k], ry[n++] = y[2][k];
    for (int k = 6; k <= 12; k++) /* middle, east to top */
        rx[n] = x[1][k], ry[n++] = y[1][k];
    for (int k = 12; k <= 18; k++) /* inner, top to west */
        rx[n] = x[0][k], ry[n++] = y[0][k];
    rx[n] = -300.0, ry[n++] = 0.0;
    /* the rest of each ring, from where the route leaves it */
    fl_model *m = route_and_kept_model(rx, ry, n, x[2] + 6, y[2] + 6, 19);
    const int from[2] = {18, 12};
    for (int r = 0; r < 2; r++) {
        double kx[19], ky[19];
        for (int k = 0; k < 19; k++)
            kx[k] = x[r][(from[r] + k) % 24], ky[k] = y[r][(from[r] + k) % 24];
        assert_int_equal(fl_model_add_kept_line(m, kx, sizeof kx[0], ky, sizeof ky[0], 19,
                                                &err),
                         FL_OK);
    }
    for (int r = 0; r < 3; r++)
        assert_int_equal(fl_model_add_roundabout(m, x[r], sizeof x[r][0], y[r],
                                                 sizeof y[r][0], 25, &err),
                         FL_OK);
    assert_int_equal(fl_model_set_blend(m, FL_BLEND_FLOW, &err), FL_OK);
    assert_int_equal(fl_model_set_separate_legs(m, FL_LEGS_KEEP, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    return m;
}

/* Three nested rings: ring k moves out by (2 k + 1) delta, what lies
 * between rings k and k + 1 by (2 k + 2) delta, the inside of the
 * innermost stays, and nothing folds. */
static void test_three_nested_roundabouts(void **state)
{
    (void)state;
    const double delta = 0.5 * (W_NEW - W_OLD), radius[3] = {10.0, 24.0, 38.0};
    const double c45 = sqrt(0.5);
    double x[3][25], y[3][25];
    fl_model *m = nest3_model(x, y);
    assert_rings_enlarged(m, 3, 3);
    for (int r = 0; r < 3; r++)
        for (int k = 0; k < 24; k += 3) {
            const double to = (radius[r] + (2 * r + 1) * delta) / radius[r];
            FL_ASSERT_WARP(m, x[r][k], y[r][k], x[r][k] * to, y[r][k] * to, 1e-6);
        }
    FL_ASSERT_WARP(m, 3.0, -2.0, 3.0, -2.0, 0.0);
    /* south-west, between the rings */
    FL_ASSERT_WARP(m, -17.0 * c45, -17.0 * c45, -(17.0 + 2.0 * delta) * c45,
                   -(17.0 + 2.0 * delta) * c45, 1e-6);
    FL_ASSERT_WARP(m, -31.0 * c45, -31.0 * c45, -(31.0 + 4.0 * delta) * c45,
                   -(31.0 + 4.0 * delta) * c45, 1e-6);
    assert_int_equal(folded_triangles(m, -200.0, -200.0, 200.5, 200.5, 1.5), 0);
    fl_model_free(m);
}

/* A path round a fountain (radius 14 m) inside the ring of the road
 * (28 m), the route along both: the two enlarged together about the
 * outer one's centre. The inner ring's inner band, its outer band and the
 * outer ring's inner band each widen from w0 to w1, so the inner ring
 * moves out by delta = w1 - w0 = 16 m, what lies between the rings by
 * 2 delta and the outer ring by 3 delta, all along the rays from the
 * centre: the fountain stays exactly, what lies between the rings ends
 * w1 from both, both rings stay round, and nothing folds. Alone (before)
 * the outer ring moved by delta and the inner one not at all. */
static void test_nested_roundabouts_enlarged_together(void **state)
{
    (void)state;
    const double delta = 0.5 * (W_NEW - W_OLD);
    double ix[25], iy[25], ox[25], oy[25];
    fl_model *m = nest_model(14.0, 0.0, ix, iy, ox, oy);
    for (int k = 0; k < 24; k++) {
        FL_ASSERT_WARP(m, ix[k], iy[k], ix[k] * (14.0 + delta) / 14.0,
                       iy[k] * (14.0 + delta) / 14.0, 1e-6);
        FL_ASSERT_WARP(m, ox[k], oy[k], ox[k] * (28.0 + 3.0 * delta) / 28.0,
                       oy[k] * (28.0 + 3.0 * delta) / 28.0, 1e-6);
    }
    /* the fountain: farther than w0 inside the inner ring's chords */
    FL_ASSERT_WARP(m, -5.0, 0.0, -5.0, 0.0, 0.0);
    FL_ASSERT_WARP(m, 3.0, -9.0, 3.0, -9.0, 0.0);
    /* between the rings, farther than w0 from both: out by 2 delta */
    FL_ASSERT_WARP(m, -21.0, 0.0, -21.0 - 2.0 * delta, 0.0, 1e-6);
    FL_ASSERT_WARP(m, 0.0, -20.0, 0.0, -20.0 - 2.0 * delta, 1e-6);
    /* 2 m outside the inner ring: half of the outer band's widening,
     * 16 (1 - 0.25) = 12 m on top of delta */
    FL_ASSERT_WARP(m, -16.0, 0.0, -16.0 - delta - 0.75 * delta, 0.0, 1e-6);
    assert_int_equal(folded_triangles(m, -150.0, -150.0, 150.5, 150.5, 1.5), 0);
    long left = -1;
    fl_model_flow_stats(m, &left, NULL);
    assert_int_equal(left, 0);
    assert_rings_enlarged(m, 2, 2);
    fl_model_free(m);

    /* the inner ring 1 m off the outer one's centre: still one nest, the
     * rays from the outer one's centre */
    m = nest_model(14.0, 1.0, ix, iy, ox, oy);
    FL_ASSERT_WARP(m, ox[18], oy[18], ox[18] * (28.0 + 3.0 * delta) / 28.0,
                   oy[18] * (28.0 + 3.0 * delta) / 28.0, 1e-6);
    FL_ASSERT_WARP(m, -21.0, 0.0, -21.0 - 2.0 * delta, 0.0, 1e-6);
    fl_model_free(m);

    /* rings closer than 2 w0 (22 and 28 m): no nest, the outer ring alone
     * moves out by delta */
    m = nest_model(22.0, 0.0, ix, iy, ox, oy);
    FL_ASSERT_WARP(m, ox[18], oy[18], ox[18] * (28.0 + delta) / 28.0,
                   oy[18] * (28.0 + delta) / 28.0, 1e-6);
    assert_rings_enlarged(m, 1, 0);
    fl_model_free(m);
    assert_rings_enlarged(NULL, 0, 0);
}

/* A route along half of a roundabout's outer path (radius 33 m), across
 * its road and back along the inner path (19 m): the two arcs, 14 m
 * apart, are close legs, and -legs separate moves them apart, bending
 * both rings. The outer ring added as one that stays round
 * (fl_model_add_round_ring): no legs pair along it, and every vertex of
 * both arcs stays where it is. */
static void test_legs_along_a_round_ring_stay(void **state)
{
    (void)state;
    fl_error err;
    enum { ARC = 16, N = 2 * (ARC + 1) };
    const double pi = 4.0 * atan(1.0);
    double x[N], y[N], rx[2 * ARC], ry[2 * ARC];
    for (int k = 0; k <= ARC; k++) {
        x[k] = 33.0 * cos(pi * k / ARC);
        y[k] = 33.0 * sin(pi * k / ARC);
        x[N - 1 - k] = 19.0 * cos(pi * k / ARC);
        y[N - 1 - k] = 19.0 * sin(pi * k / ARC);
    }
    for (int k = 0; k < 2 * ARC; k++) {
        rx[k] = 33.0 * cos(pi * k / ARC);
        ry[k] = 33.0 * sin(pi * k / ARC);
    }
    size_t runs = 0, moved = 0;
    for (int round = 0; round <= 1; round++) {
        fl_model *m = flow_model(x, y, N, 1000.0, 0);
        assert_int_equal(fl_model_set_separate_legs(m, FL_LEGS_SEPARATE, &err), FL_OK);
        if (round) {
            assert_int_equal(fl_model_add_round_ring(m, rx, sizeof rx[0], ry,
                                                     sizeof ry[0], 2 * ARC, &err),
                             FL_OK);
            assert_int_equal(fl_model_round_ring_count(m), 1);
            assert_int_equal(fl_model_roundabout_count(m), 0);
        }
        assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
        fl_model_legs_stats(m, &runs, &moved);
        if (!round) {
            assert_true(runs >= 1 && moved == runs);
            double px = 0.0, py = 33.0; /* the outer arc's top, pushed out */
            fl_warp_xy(m, &px, sizeof px, &py, sizeof py, 1, NULL, NULL);
            assert_true(py > 40.0);
        } else {
            assert_int_equal(runs, 0);
            for (int k = 0; k < N; k++)
                FL_ASSERT_WARP(m, x[k], y[k], x[k], y[k], 1e-6);
        }
        fl_model_free(m);
    }

    /* bad input: nothing added */
    fl_model *m = flow_model(x, y, N, 1000.0, 0);
    FL_ASSERT_ERROR(fl_model_add_round_ring(NULL, rx, sizeof rx[0], ry, sizeof ry[0], 3,
                                            &err),
                    err, FL_ERR_INVALID_ARGUMENT, "fl_model_add_round_ring: NULL model");
    FL_ASSERT_ERROR(fl_model_add_round_ring(m, rx, sizeof rx[0], ry, sizeof ry[0], 2, &err),
                    err, FL_ERR_INVALID_ARGUMENT, "at least 3 vertices");
    const double line_x[3] = {0.0, 1.0, 2.0}, line_y[3] = {0.0, 1.0, 2.0};
    FL_ASSERT_ERROR(fl_model_add_round_ring(m, line_x, sizeof line_x[0], line_y,
                                            sizeof line_y[0], 3, &err),
                    err, FL_ERR_INVALID_ARGUMENT, "not on one line");
    const double bad[3] = {0.0, NAN, 1.0};
    FL_ASSERT_ERROR(fl_model_add_round_ring(m, rx, sizeof rx[0], bad, sizeof bad[0], 3,
                                            &err),
                    err, FL_ERR_NON_FINITE, "vertex 1 is not finite");
    assert_int_equal(fl_model_round_ring_count(m), 0);
    assert_int_equal(fl_model_round_ring_count(NULL), 0);
    fl_model_free(m);
}

/* A route that reaches the same ring radially, runs along a quarter of
 * it and then leaves it tangentially, northwards 2 m outside the ring
 * (a path past a round lawn, the route brushing its edge): enlarging the
 * ring would push that part of the route sideways by up to w1 - w0 = 16 m,
 * so the ring is not enlarged (fl_flow_ring_keeps_route) and stays where
 * it is, like the route. */
static void test_roundabout_passed_alongside_is_not_enlarged(void **state)
{
    (void)state;
    fl_error err;
    double rx[25], ry[25], x[10], y[10];
    fl_model *m = ring_route_model(rx, ry, x, y, 1);
    assert_int_equal(fl_model_add_roundabout(m, rx, sizeof rx[0], ry, sizeof ry[0],
                                             25, &err),
                     FL_OK);
    assert_int_equal(fl_model_set_blend(m, FL_BLEND_FLOW, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    for (int k = 0; k <= 24; k++) /* the ring, on the route's arc or not */
        FL_ASSERT_WARP(m, rx[k], ry[k], rx[k], ry[k], 1e-6);
    FL_ASSERT_WARP(m, 27.0, 40.0, 27.0, 40.0, 1e-6); /* the route past it */
    FL_ASSERT_WARP(m, 0.0, 5.0, 0.0, 5.0, 0.05);     /* the island: 3 cm */
    fl_model_free(m);
}

/* A route along a quarter of a 15 m roundabout between two straight arms:
 * the route's own points, vertices and between them, stay exactly where
 * they are (d_s is evaluated exactly near the route, and the repair fades
 * out towards it), and nothing folds. */
static void test_curved_route_stays_put(void **state)
{
    (void)state;
    double x[12], y[12];
    size_t n = 0;
    const double quarter = 2.0 * atan(1.0); /* pi / 2 */
    x[n] = 0.0;
    y[n++] = -200.0;
    for (int k = 0; k <= 8; k++) { /* (0, -15) to (15, 0) around (0, 0) */
        const double a = -quarter + quarter * k / 8.0;
        x[n] = 15.0 * cos(a);
        y[n++] = 15.0 * sin(a);
    }
    x[n] = 200.0;
    y[n++] = 0.0;
    fl_model *m = flow_model(x, y, n, 1000.0, 1);
    for (size_t k = 0; k + 1 < n; k++)
        for (int q = 0; q <= 4; q++) {
            const double t = q / 4.0;
            const double px = x[k] + t * (x[k + 1] - x[k]);
            const double py = y[k] + t * (y[k + 1] - y[k]);
            FL_ASSERT_WARP(m, px, py, px, py, 1e-9);
        }
    long left = -1;
    fl_model_flow_stats(m, &left, NULL);
    assert_int_equal(left, 0);
    assert_int_equal(folded_triangles(m, -80.0, -120.0, 120.5, 80.5, 1.5), 0);
    fl_model_free(m);
}

/* The demo town's route in a local transverse Mercator, coordinates as
 * PROJ gives them: at a vertex the direction of the segment ending there
 * can have a length of 1 - 1e-16, so the vertex is "inside" that segment
 * with a zero distance to its end (d_s once gave inf - inf there and the
 * vertex moved 3.3 m). Every vertex and every point of the route stays. */
static void test_route_vertices_in_awkward_coordinates_stay(void **state)
{
    (void)state;
    const double x[17] = {-250.1154634466898, -250.09425108024945, -250.07582941891016, -250.07303822618604, -49.993007799113414, 150.08702208721891, -50.014220653222985, -50.035433019554482, 150.04459686687841, 150.06301810449952, 156.53570218380111, 162.56839385356449, 167.74890938498535, 171.72407727072419, 174.22274966002192, 175.07581293083288, 250.1058239736561};
    const double y[17] = {-190.0493601536605, 0.026669009574629921, 165.09269433600787, 190.10269817422599, 190.08036859671299, 190.05803902061621, 0.004339947569674818, -190.07168870369799, -190.0940172544436, -25.027992819527721, -24.176374237422365, -21.67904828608247, -17.705036596397694, -12.525408196272279, -6.493274082750589, -0.020780249221731606, -0.029153648624277384};
    fl_error err;
    fl_model *m = fl_model_new(-500.0, -500.0, 500.0, 500.0, &err);
    assert_int_equal(fl_model_add_polyline(m, FL_FOCUS_ROUTE, x, sizeof x[0], y,
                                           sizeof y[0], 17, 8.0, 40.0, 40.0, NULL, &err),
                     FL_OK);
    assert_int_equal(fl_model_set_blend(m, FL_BLEND_FLOW, &err), FL_OK);
    /* its acute turn would move legs apart and be zoomed (which slides the
     * route along itself): the flow alone here */
    assert_int_equal(fl_model_set_separate_legs(m, 0, &err), FL_OK);
    assert_int_equal(fl_model_set_zoom_turns(m, 0, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    for (int k = 0; k + 1 < 17; k++)
        for (int q = 0; q <= 100; q++) {
            const double t = q / 100.0;
            const double px = x[k] + t * (x[k + 1] - x[k]);
            const double py = y[k] + t * (y[k + 1] - y[k]);
            FL_ASSERT_WARP(m, px, py, px, py, 1e-6);
        }
    fl_model_free(m);
}

#define FL_TEST_PI 3.14159265358979323846

/* The largest distance from the route x, y (n vertices) of the warps of
 * per_segment + 1 points along each of its segments. */
static double route_points_off_route(const fl_model *m, const double *x,
                                     const double *y, size_t n, int per_segment)
{
    double worst = 0.0;
    for (size_t k = 0; k + 1 < n; k++)
        for (int q = 0; q <= per_segment; q++) {
            double px = x[k] + (x[k + 1] - x[k]) * q / (double)per_segment;
            double py = y[k] + (y[k + 1] - y[k]) * q / (double)per_segment;
            fl_warp_xy(m, &px, sizeof px, &py, sizeof py, 1, NULL, NULL);
            worst = fmax(worst, polyline_distance(x, y, n, px, py));
        }
    return worst;
}

/* Samples inside a turn at (0, 0) of opening 2 h (bisector along x), in
 * the overlap of its arms' new corridors and farther than w0 from both
 * arms' lines, counted, and those of them that end within w1 of the
 * polyline rx, ry (n vertices) after the warp. */
static void overlap_left(const fl_model *m, double h, const double *rx,
                         const double *ry, size_t n, long *samples, long *inside)
{
    *samples = *inside = 0;
    for (double py = -25.0; py <= 25.0; py += 0.5)
        for (double px = 5.0; px <= 60.0; px += 0.5) {
            const double da = px * sin(h) - py * cos(h);
            const double db = px * sin(h) + py * cos(h);
            if (!(da > 4.0 && db > 4.0 && da < 20.0 && db < 20.0))
                continue;
            double wx = px, wy = py;
            fl_warp_xy(m, &wx, sizeof wx, &wy, sizeof wy, 1, NULL, NULL);
            (*samples)++;
            *inside += polyline_distance(rx, ry, n, wx, wy) < 20.0 - 1e-6;
        }
}

/* A turn of the given opening (degrees) at (0, 0), arms of the given
 * length symmetric about the x axis (the bisector); zoom as given. */
static fl_model *turn_model(double opening, double arm, int zoom)
{
    const double h = 0.5 * opening * FL_TEST_PI / 180.0;
    const double x[3] = {arm * cos(h), 0.0, arm * cos(h)};
    const double y[3] = {arm * sin(h), 0.0, -arm * sin(h)};
    fl_error err;
    fl_model *m = flow_model(x, y, 3, 1000.0, 0);
    assert_int_equal(fl_model_set_zoom_turns(m, zoom, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    return m;
}

/* A turn of 45 degrees, arms of 200 m; zoom as given. */
static fl_model *acute_turn(int zoom)
{
    return turn_model(45.0, 200.0, zoom);
}

/* Inside the turn the arms' new corridors overlap out to w1 / sin(22.5)
 * = 52.3 m from the apex, and what lies farther than w0 from both arms
 * starts at w0 / sin(22.5) = 10.5 m. The zoom about the apex moves all of
 * it out of both corridors (the flow alone leaves most of it there, its
 * gradient lines meeting head on at the bisector), keeps the route on
 * its lines and the apex where it is, and folds nothing on a grid of
 * 1 m. */
static void test_acute_turn_is_zoomed_clear(void **state)
{
    (void)state;
    const double h = 22.5 * FL_TEST_PI / 180.0;
    const double x[3] = {200.0 * cos(h), 0.0, 200.0 * cos(h)};
    const double y[3] = {200.0 * sin(h), 0.0, -200.0 * sin(h)};
    fl_model *zoomed = acute_turn(1), *flow = acute_turn(0);
    long samples, inside_zoomed, inside_flow;
    overlap_left(flow, h, x, y, 3, &samples, &inside_flow);
    overlap_left(zoomed, h, x, y, 3, &samples, &inside_zoomed);
    assert_true(samples > 1000);
    assert_int_equal(inside_zoomed, 0);
    assert_true(inside_flow > samples / 2);
    /* the route stays on its lines, the apex in place */
    FL_ASSERT_WARP(zoomed, 0.0, 0.0, 0.0, 0.0, 1e-12);
    assert_true(route_points_off_route(zoomed, x, y, 3, 400) < 1e-9);
    /* a route point 5 m from the apex slides out along its arm by the
     * zoom's w1 / w0 = 5 */
    double px = 5.0 * cos(h), py = 5.0 * sin(h);
    fl_warp_xy(zoomed, &px, sizeof px, &py, sizeof py, 1, NULL, NULL);
    assert_true(fabs(hypot(px, py) - 25.0) < 1e-9);
    assert_int_equal(folded_triangles(zoomed, -100.0, -150.0, 250.5, 150.5, 1.0), 0);
    size_t acute, n_zoomed, by_half;
    fl_model_turns_stats(zoomed, &acute, &n_zoomed, &by_half);
    assert_int_equal(acute, 1);
    assert_int_equal(n_zoomed, 1);
    assert_int_equal(by_half, 0);
    fl_model_free(zoomed);
    fl_model_free(flow);
}

/* The pocket of an acute turn, closed by its mouth, lies within w0 of the
 * route: route information. With the flow alone it stays exactly as it
 * is, and with the zoom it is magnified with the corner; either way no
 * triangle folds on a grid of centimetres about the apex. (Before, the
 * blockage cap near the route was read from nodes across the mouth or an
 * arm, and parts of the pocket moved: 6,562 and 90 triangles folded.) */
static void test_an_acute_turns_pocket_stays_as_it_is(void **state)
{
    (void)state;
    /* 60 degrees: the arms are W0 apart 8 m out, where the mouth closes
     * the pocket between them */
    fl_model *flow = turn_model(60.0, 300.0, 0), *zoomed = turn_model(60.0, 300.0, 1);
    for (double r = 0.5; r < 7.0; r += 0.5)
        for (double a = -25.0; a <= 25.0; a += 5.0) {
            const double px = r * cos(a * FL_TEST_PI / 180.0);
            const double py = r * sin(a * FL_TEST_PI / 180.0);
            FL_ASSERT_WARP(flow, px, py, px, py, 0.0);
        }
    assert_int_equal(folded_triangles(flow, -3.0, -3.0, 3.0, 3.0, 0.02), 0);
    assert_int_equal(folded_triangles(zoomed, -8.0, -8.0, 8.0, 8.0, 0.04), 0);
    fl_model_free(flow);
    fl_model_free(zoomed);
}

/* Where the mouth of an acute turn left to the flow meets its arms, the
 * route has concave corners (of 120 degrees at a 60-degree turn), and
 * the points just outside the mouth move by about 11 times their
 * distance from it. With one arm along a row of the grid's nodes, the
 * nodes on that arm (whose cap means nothing) were taken as on the
 * points' side, and 2,313 triangles of a 5 cm grid folded there. A node
 * on the route, or on the line of a route segment within it, is now on
 * no point's side. */
static void test_an_acute_turns_mouth_meets_its_arms_without_folds(void **state)
{
    (void)state;
    const double a = 60.0 * FL_TEST_PI / 180.0;
    const double x[3] = {300.0, 0.0, 300.0 * cos(a)}, y[3] = {0.0, 0.0, 300.0 * sin(a)};
    fl_model *m = flow_model(x, y, 3, 1000.0, 0);
    fl_error err;
    assert_int_equal(fl_model_set_zoom_turns(m, 0, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    assert_int_equal(folded_triangles(m, -12.0, -12.0, 12.0, 12.0, 0.05), 0);
    fl_model_free(m);
    /* a 45-degree turn whose apex lies 0.37 m off the nodes' columns: a
     * node 2 cm from its other arm, its cap traced from a poor spline of
     * d_s, counted fully, and 2,577 triangles folded where the mouth
     * meets that arm; within h/4 of the route a node now counts less */
    const double b = 45.0 * FL_TEST_PI / 180.0;
    const double bx[3] = {300.37, 0.37, 0.37 + 300.0 * cos(b)};
    const double by[3] = {0.0, 0.0, 300.0 * sin(b)};
    m = flow_model(bx, by, 3, 1000.0, 0);
    assert_int_equal(fl_model_set_zoom_turns(m, 0, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    assert_int_equal(folded_triangles(m, -12.0, -12.0, 12.0, 12.0, 0.05), 0);
    fl_model_free(m);
}

/* A sawtooth of five 60-degree turns 150 m apart, arms of 300 m: the
 * zooms of neighbouring turns overlap (each reaches 111 m) and apply one
 * after the other. Inside every tooth the overlap of the arms' corridors
 * is cleared, the route stays on its lines, and nothing folds. */
static void test_neighbouring_turns_are_zoomed_in_turn(void **state)
{
    (void)state;
    const double a = 30.0 * FL_TEST_PI / 180.0, arm = 300.0;
    double x[6], y[6];
    for (int k = 0; k < 6; k++) {
        x[k] = k * arm * sin(a);
        y[k] = k % 2 ? arm * cos(a) : 0.0;
    }
    fl_model *m = flow_model(x, y, 6, 2000.0, 1);
    long samples = 0, inside = 0;
    /* the teeth pointing down (apexes at y = 0, x = 300 and 600) */
    for (int t = 1; t <= 2; t++) {
        const double ax = 2.0 * t * arm * sin(a);
        for (double py = 5.0; py <= 50.0; py += 0.5)
            for (double px = ax - 30.0; px <= ax + 30.0; px += 0.5) {
                /* distances to the two arms' lines, 30 degrees either
                 * side of the vertical through the apex */
                const double d1 = fabs(-(px - ax) * cos(a) + py * sin(a));
                const double d2 = fabs((px - ax) * cos(a) + py * sin(a));
                if (!(d1 > 4.0 && d2 > 4.0 && d1 < 20.0 && d2 < 20.0) ||
                    fabs(px - ax) >= py * tan(a))
                    continue;
                double wx = px, wy = py;
                fl_warp_xy(m, &wx, sizeof wx, &wy, sizeof wy, 1, NULL, NULL);
                samples++;
                inside += polyline_distance(x, y, 6, wx, wy) < 20.0 - 1e-6;
            }
    }
    assert_true(samples > 500);
    assert_int_equal(inside, 0);
    assert_true(route_points_off_route(m, x, y, 6, 300) < 1e-9);
    assert_int_equal(folded_triangles(m, 150.0, -150.0, 750.5, 400.5, 1.0), 0);
    fl_model_free(m);
}

/* The distance of (px, py) from the line through (0, 0) at angle a. */
static double off_line(double px, double py, double a)
{
    return fabs(py * cos(a) - px * sin(a));
}

/* The 45-degree turn drawn with a chamfer: the corner cut by a segment
 * between the arms' points 2 m from (0, 0), as corners often are in the
 * data. Each of its two vertices turns by 67.5 degrees, the arms' chords
 * by 135: the turn is zoomed once, about the point where the arms' lines
 * meet, so the arms stay on their lines, the chamfer is magnified with
 * its shape (by w1 / w0 = 5), the overlap is cleared and nothing folds.
 * (Zoomed about each of its vertices in turn, as before, the map folded
 * along the chamfer.) */
static void test_a_chamfered_turn_is_zoomed_about_its_corner(void **state)
{
    (void)state;
    const double h = 22.5 * FL_TEST_PI / 180.0, cut = 2.0;
    const double x[4] = {200.0 * cos(h), cut * cos(h), cut * cos(h), 200.0 * cos(h)};
    const double y[4] = {200.0 * sin(h), cut * sin(h), -cut * sin(h), -200.0 * sin(h)};
    fl_model *m = flow_model(x, y, 4, 1000.0, 1);
    /* the chamfer's ends and middle, zoomed about (0, 0) */
    FL_ASSERT_WARP(m, x[1], y[1], 5.0 * x[1], 5.0 * y[1], 1e-9);
    FL_ASSERT_WARP(m, x[2], y[2], 5.0 * x[2], 5.0 * y[2], 1e-9);
    FL_ASSERT_WARP(m, cut * cos(h), 0.0, 5.0 * cut * cos(h), 0.0, 1e-9);
    /* the arms' points stay on the arms' lines */
    for (double r = 12.0; r <= 200.0; r += 0.5) {
        double ax = r * cos(h), ay = r * sin(h), bx = ax, by = -ay;
        fl_warp_xy(m, &ax, sizeof ax, &ay, sizeof ay, 1, NULL, NULL);
        fl_warp_xy(m, &bx, sizeof bx, &by, sizeof by, 1, NULL, NULL);
        assert_true(off_line(ax, ay, h) < 1e-9);
        assert_true(off_line(bx, by, -h) < 1e-9);
    }
    /* its two vertices are one acute turn, zoomed once */
    size_t acute, zoomed, by_half;
    fl_model_turns_stats(m, &acute, &zoomed, &by_half);
    assert_int_equal(acute, 1);
    assert_int_equal(zoomed, 1);
    assert_int_equal(by_half, 0);
    const double rx[4] = {x[0], 5.0 * x[1], 5.0 * x[2], x[3]};
    const double ry[4] = {y[0], 5.0 * y[1], 5.0 * y[2], y[3]};
    long samples, inside;
    overlap_left(m, h, rx, ry, 4, &samples, &inside);
    assert_true(samples > 1000);
    assert_int_equal(inside, 0);
    assert_int_equal(folded_triangles(m, -100.0, -150.0, 250.5, 150.5, 1.0), 0);
    fl_model_free(m);
}

/* A turn of 60 degrees whose corner is rounded (an arc of radius R = 4 m
 * tangent to both arms, in 6 segments): zoomed about the point where the
 * arms' lines meet, R / sin 30 - R = 4 m beyond the arc's middle, which
 * the zoom moves out to 20 m from it; the arms stay on their lines and
 * nothing folds. */
static void test_a_rounded_turn_is_zoomed_about_its_corner(void **state)
{
    (void)state;
    const double h = 30.0 * FL_TEST_PI / 180.0, rad = 4.0;
    const double cx = rad / sin(h), tan_len = rad / tan(h);
    double x[9], y[9];
    x[0] = 200.0 * cos(h);
    y[0] = 200.0 * sin(h);
    /* the arc from the tangent point on the first arm to the one on the
     * second, round the centre (cx, 0) on the bisector */
    const double a0 = atan2(tan_len * sin(h), tan_len * cos(h) - cx);
    for (int k = 0; k <= 6; k++) {
        const double a = a0 + (2.0 * (FL_TEST_PI - a0)) * k / 6.0;
        x[1 + k] = cx + rad * cos(a);
        y[1 + k] = rad * sin(a);
    }
    x[8] = 200.0 * cos(h);
    y[8] = -200.0 * sin(h);
    fl_model *m = flow_model(x, y, 9, 1000.0, 1);
    /* the arc's middle (cx - rad, 0), 4 m from the corner, goes to 20 m */
    assert_true(fabs(y[4]) < 1e-12 && fabs(x[4] - (cx - rad)) < 1e-12);
    FL_ASSERT_WARP(m, x[4], 0.0, 5.0 * (cx - rad), 0.0, 1e-9);
    for (double r = 12.0; r <= 200.0; r += 0.5) {
        double ax = r * cos(h), ay = r * sin(h);
        fl_warp_xy(m, &ax, sizeof ax, &ay, sizeof ay, 1, NULL, NULL);
        assert_true(off_line(ax, ay, h) < 1e-9);
    }
    assert_int_equal(folded_triangles(m, -100.0, -150.0, 250.5, 150.5, 1.0), 0);
    fl_model_free(m);
}

/* The route x, y (n vertices, a turn at (0, 0)) gives the same map with
 * the zoom of acute turns as without it (the turn is left to the flow),
 * and that map moves. */
static void assert_left_to_the_flow(const double *x, const double *y, size_t n)
{
    fl_error err;
    fl_model *a = flow_model(x, y, n, 1000.0, 1);
    fl_model *b = flow_model(x, y, n, 1000.0, 0);
    assert_int_equal(fl_model_set_zoom_turns(b, 0, &err), FL_OK);
    assert_int_equal(fl_model_prepare(b, 0, &err), FL_OK);
    double moved;
    assert_true(largest_difference(a, b, -50.0, -100.0, 150.0, 150.0, 2.5, &moved) == 0.0);
    assert_true(moved > 10.0);
    fl_model_free(a);
    fl_model_free(b);
}

/* An arm that bends within the zoom's reach (by 30 degrees, 40 m from the
 * apex) would be moved across itself: that turn is left to the flow, and
 * the map is the flow's alone. */
static void test_a_turn_with_a_bent_arm_is_left_to_the_flow(void **state)
{
    (void)state;
    const double h = 22.5 * FL_TEST_PI / 180.0, bend = h + 30.0 * FL_TEST_PI / 180.0;
    const double x[4] = {40.0 * cos(h) + 160.0 * cos(bend), 40.0 * cos(h), 0.0,
                         200.0 * cos(h)};
    const double y[4] = {40.0 * sin(h) + 160.0 * sin(bend), 40.0 * sin(h), 0.0,
                         -200.0 * sin(h)};
    assert_left_to_the_flow(x, y, 4);
}

/* A 60-degree turn whose second arm bends away (by 70 degrees, outward)
 * 90 m from the apex: the full zoom reaches 132 m and would move the bent
 * part across its rays, the half zoom (scale 3) reaches 72 m and keeps
 * the route on its lines. So the turn is zoomed by half: a route point 5 m
 * from the apex slides out to 15 m (the flow alone keeps it where it is),
 * the route stays on its lines, half of the arms' overlap is left inside
 * the new corridors where the flow alone leaves all of it, and nothing
 * folds on a grid of 1 m. */
static void test_a_turn_whose_arm_bends_beyond_the_half_zoom_is_zoomed_by_half(void **state)
{
    (void)state;
    const double h = 30.0 * FL_TEST_PI / 180.0, bend = -h - 70.0 * FL_TEST_PI / 180.0;
    const double x[4] = {300.0 * cos(h), 0.0, 90.0 * cos(h),
                         90.0 * cos(h) + 200.0 * cos(bend)};
    const double y[4] = {300.0 * sin(h), 0.0, -90.0 * sin(h),
                         -90.0 * sin(h) + 200.0 * sin(bend)};
    fl_model *m = flow_model(x, y, 4, 1000.0, 1);
    fl_model *flow = flow_model(x, y, 4, 1000.0, 0);
    fl_error err;
    assert_int_equal(fl_model_set_zoom_turns(flow, 0, &err), FL_OK);
    assert_int_equal(fl_model_prepare(flow, 0, &err), FL_OK);
    double px = 5.0 * cos(h), py = 5.0 * sin(h);
    fl_warp_xy(m, &px, sizeof px, &py, sizeof py, 1, NULL, NULL);
    assert_true(fabs(hypot(px, py) - 15.0) < 1e-9);
    assert_true(off_line(px, py, h) < 1e-9);
    size_t acute, zoomed, by_half;
    fl_model_turns_stats(m, &acute, &zoomed, &by_half);
    assert_int_equal(acute, 1);
    assert_int_equal(zoomed, 1);
    assert_int_equal(by_half, 1);
    fl_model_turns_stats(flow, &acute, &zoomed, &by_half);
    assert_int_equal(acute + zoomed + by_half, 0);
    FL_ASSERT_WARP(flow, 5.0 * cos(h), 5.0 * sin(h), 5.0 * cos(h), 5.0 * sin(h), 1e-9);
    assert_true(route_points_off_route(m, x, y, 4, 400) < 1e-9);
    long samples, inside_zoomed, inside_flow;
    overlap_left(flow, h, x, y, 4, &samples, &inside_flow);
    overlap_left(m, h, x, y, 4, &samples, &inside_zoomed);
    /* measured: 590 of 1,184 (half zoom), all 1,184 (flow alone) */
    assert_true(samples > 1000);
    assert_true(inside_flow > 0.95 * (double)samples);
    assert_true(inside_zoomed < 0.55 * (double)samples);
    assert_int_equal(folded_triangles(m, -100.0, -150.0, 250.5, 200.5, 1.0), 0);
    fl_model_free(m);
    fl_model_free(flow);
}

/* A 60-degree turn whose second arm ends 15 m from the apex (the route's
 * end), within the image of the zoom's uniform part (24 m for the half
 * zoom, 40 m for the full one): the turn is left to the flow, and the map
 * is the flow's alone. */
static void test_a_turn_whose_arm_ends_within_the_zoom_is_left_to_the_flow(void **state)
{
    (void)state;
    const double h = 30.0 * FL_TEST_PI / 180.0;
    const double x[3] = {300.0 * cos(h), 0.0, 15.0 * cos(h)};
    const double y[3] = {300.0 * sin(h), 0.0, -15.0 * sin(h)};
    assert_left_to_the_flow(x, y, 3);
    /* found, and not zoomed */
    fl_model *m = flow_model(x, y, 3, 1000.0, 1);
    size_t acute, zoomed, by_half;
    fl_model_turns_stats(m, &acute, &zoomed, &by_half);
    assert_int_equal(acute, 1);
    assert_int_equal(zoomed, 0);
    assert_int_equal(by_half, 0);
    fl_model_free(m);
}

/* An arm that wiggles across its line within the zoom's reach (0.5 m to
 * either side every 2 m, from 10 to 60 m from the apex, as a recorded
 * track does; its segments run 27 degrees off the rays from the apex):
 * the zoom's fade stretches the map across its rays more than along
 * them and would turn the wiggles into a zigzag (66 degrees off the
 * rays), so the turn is left to the flow, and the map is the flow's
 * alone. */
static void test_a_turn_with_a_wiggling_arm_is_left_to_the_flow(void **state)
{
    (void)state;
    const double h = 22.5 * FL_TEST_PI / 180.0;
    double x[32], y[32];
    size_t n = 0;
    x[n] = 200.0 * cos(h);
    y[n++] = -200.0 * sin(h);
    x[n] = 0.0;
    y[n++] = 0.0;
    for (int k = 0; k <= 25; k++) {
        const double r = 10.0 + 2.0 * k, side = k % 2 ? 0.5 : -0.5;
        x[n] = r * cos(h) - side * sin(h);
        y[n++] = r * sin(h) + side * cos(h);
    }
    x[n] = 200.0 * cos(h);
    y[n++] = 200.0 * sin(h);
    assert_left_to_the_flow(x, y, n);
}

/* The model is prepared after the last change and before warping. */
static void test_prepare_is_required(void **state)
{
    (void)state;
    fl_error err;
    const double x[2] = {-100.0, 100.0}, y[2] = {0.0, 0.0};
    fl_model *m = flow_model(x, y, 2, 500.0, 0);
    double px = 0.0, py = 10.0;
    FL_ASSERT_ERROR(fl_warp_xy(m, &px, sizeof px, &py, sizeof py, 1, NULL, &err), err,
                    FL_ERR_INVALID_ARGUMENT, "call fl_model_prepare");
    assert_int_equal(fl_model_prepare(m, 2, &err), FL_OK);
    assert_int_equal(fl_warp_xy(m, &px, sizeof px, &py, sizeof py, 1, NULL, &err), FL_OK);
    assert_true(py > 10.0);
    /* a new focus drops the preparation */
    assert_int_equal(fl_model_add_focus_point(m, 300.0, 300.0, 5.0, 10.0, &err), FL_OK);
    fl_path path = {0};
    FL_ASSERT_ERROR(fl_warp_densify(m, &px, sizeof px, &py, sizeof py, 1, 0.1, 0, &path,
                                    NULL, &err),
                    err, FL_ERR_INVALID_ARGUMENT, "not prepared");
    fl_path_free(&path);
    /* a paper model needs nothing */
    assert_int_equal(fl_model_set_blend(m, FL_BLEND_PAPER, &err), FL_OK);
    assert_int_equal(fl_warp_xy(m, &px, sizeof px, &py, sizeof py, 1, NULL, &err), FL_OK);
    FL_ASSERT_ERROR(fl_model_set_blend(m, (fl_blend)7, &err), err,
                    FL_ERR_INVALID_ARGUMENT, "unknown blend 7");
    assert_int_equal(fl_model_get_blend(m), FL_BLEND_PAPER);
    assert_int_equal(fl_model_get_blend(NULL), FL_BLEND_PAPER);
    FL_ASSERT_ERROR(fl_model_prepare(NULL, 0, &err), err, FL_ERR_INVALID_ARGUMENT,
                    "NULL model");
    fl_model_free(m);
}

/* Free foci keep the paper's blend: far from the route (where the flow
 * moves nothing) a focus point acts exactly as in a paper model of its
 * own; without a route, the flow blend of a free focus line is its paper
 * blend. */
static void test_free_foci_after_the_route(void **state)
{
    (void)state;
    fl_error err;
    const double x[2] = {-100.0, 100.0}, y[2] = {0.0, 0.0};
    fl_model *m = flow_model(x, y, 2, 1000.0, 0);
    fl_model *alone = fl_model_new(-1000.0, -1000.0, 1000.0, 1000.0, &err);
    fl_model *free_flow = fl_model_new(-1000.0, -1000.0, 1000.0, 1000.0, &err);
    assert_int_equal(fl_model_add_focus_point(m, 0.0, 500.0, 20.0, 40.0, &err), FL_OK);
    assert_int_equal(fl_model_add_focus_point(alone, 0.0, 500.0, 20.0, 40.0, &err), FL_OK);
    assert_int_equal(fl_model_add_focus_line(free_flow, -50.0, 0.0, 50.0, 0.0, 8.0, 40.0,
                                             40.0, &err),
                     FL_OK);
    assert_int_equal(fl_model_set_blend(free_flow, FL_BLEND_FLOW, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    assert_int_equal(fl_model_prepare(free_flow, 0, &err), FL_OK);
    fl_model *paper_line = fl_model_new(-1000.0, -1000.0, 1000.0, 1000.0, &err);
    assert_int_equal(fl_model_add_focus_line(paper_line, -50.0, 0.0, 50.0, 0.0, 8.0, 40.0,
                                             40.0, &err),
                     FL_OK);
    for (double px = -60.0; px <= 60.0; px += 9.7)
        for (double py = 440.0; py <= 560.0; py += 9.7) {
            double ax = px, ay = py, bx = px, by = py;
            fl_warp_xy(m, &ax, sizeof ax, &ay, sizeof ay, 1, NULL, NULL);
            fl_warp_xy(alone, &bx, sizeof bx, &by, sizeof by, 1, NULL, NULL);
            FL_ASSERT_NEAR(ax, bx, 0.0);
            FL_ASSERT_NEAR(ay, by, 0.0);
            double cx = px, cy = py - 500.0, dx = px, dy = py - 500.0;
            fl_warp_xy(free_flow, &cx, sizeof cx, &cy, sizeof cy, 1, NULL, NULL);
            fl_warp_xy(paper_line, &dx, sizeof dx, &dy, sizeof dy, 1, NULL, NULL);
            FL_ASSERT_NEAR(cx, dx, 0.0);
            FL_ASSERT_NEAR(cy, dy, 0.0);
        }
    fl_model_free(m);
    fl_model_free(alone);
    fl_model_free(free_flow);
    fl_model_free(paper_line);
}

/* Focus points apply before the route's map, and the route goes along: its
 * points end where the focus point alone takes them (vertices exactly, the
 * rest within 5 cm: the moved route is densified to 5 mm), and the
 * corridor opens around the route so moved. */
static void test_focus_points_before_the_route(void **state)
{
    (void)state;
    fl_error err;
    const double x[2] = {-300.0, 300.0}, y[2] = {0.0, 0.0};
    fl_model *m = flow_model(x, y, 2, 1000.0, 0);
    assert_int_equal(fl_model_add_focus_point(m, 0.0, 10.0, 20.0, 40.0, &err), FL_OK);
    assert_int_equal(fl_model_prepare(m, 0, &err), FL_OK);
    fl_model *point = fl_model_new(-1000.0, -1000.0, 1000.0, 1000.0, &err);
    assert_int_equal(fl_model_add_focus_point(point, 0.0, 10.0, 20.0, 40.0, &err), FL_OK);
    double route_x[601], route_y[601];
    for (int k = 0; k <= 600; k++) {
        route_x[k] = -300.0 + k;
        route_y[k] = 0.0;
    }
    assert_int_equal(fl_warp_xy(point, route_x, sizeof route_x[0], route_y,
                                sizeof route_y[0], 601, NULL, &err),
                     FL_OK);
    assert_true(route_y[300] < -1.0); /* the point moves the route */
    for (int k = 0; k <= 600; k++) {
        const double ex = route_x[k], ey = route_y[k];
        FL_ASSERT_WARP(m, -300.0 + k, 0.0, ex, ey, k == 0 || k == 600 ? 1e-9 : 0.05);
    }
    /* what was more than w0 = 4 m away ends at least w1 = 20 m from it */
    for (double px = -25.0; px <= 25.0; px += 5.0)
        for (double py = -30.0; py <= 30.0; py += 60.0) {
            double wx = px, wy = py * 0.25;
            fl_warp_xy(m, &wx, sizeof wx, &wy, sizeof wy, 1, NULL, NULL);
            double best = INFINITY;
            for (int k = 0; k < 600; k++) {
                const double d = hypot(wx - route_x[k], wy - route_y[k]);
                best = d < best ? d : best;
            }
            assert_true(best > 19.0);
        }
    fl_model_free(m);
    fl_model_free(point);
}

/* One thread or two build the same model, bit for bit. */
static void test_threads_build_the_same_model(void **state)
{
    (void)state;
    fl_error err;
    const double x[4] = {0.0, 200.0, 150.0, 400.0}, y[4] = {0.0, 10.0, 120.0, 90.0};
    fl_model *a = flow_model(x, y, 4, 800.0, 0);
    fl_model *b = flow_model(x, y, 4, 800.0, 0);
    assert_int_equal(fl_model_prepare(a, 1, &err), FL_OK);
    assert_int_equal(fl_model_prepare(b, 2, &err), FL_OK);
    for (double px = -100.0; px <= 500.0; px += 3.7)
        for (double py = -100.0; py <= 250.0; py += 3.7) {
            double ax = px, ay = py, bx = px, by = py;
            fl_warp_xy(a, &ax, sizeof ax, &ay, sizeof ay, 1, NULL, NULL);
            fl_warp_xy(b, &bx, sizeof bx, &by, sizeof by, 1, NULL, NULL);
            FL_ASSERT_NEAR(ax, bx, 0.0);
            FL_ASSERT_NEAR(ay, by, 0.0);
        }
    fl_model_free(a);
    fl_model_free(b);
}

/* Near the route a point's integration is kept (src/flow_memo.c): a point
 * warped again, as OSM relations warp their member ways again, comes out
 * as on a model that never saw it, bit for bit. */
static void test_a_point_warped_again_comes_out_the_same(void **state)
{
    (void)state;
    const double x[4] = {0.0, 200.0, 150.0, 400.0}, y[4] = {0.0, 10.0, 120.0, 90.0};
    fl_model *a = flow_model(x, y, 4, 800.0, 1);
    fl_model *b = flow_model(x, y, 4, 800.0, 1);
    size_t moved = 0;
    for (int pass = 0; pass < 2; pass++)
        for (double px = 20.0; px <= 180.0; px += 2.3)
            for (double py = -8.0; py <= 8.0; py += 0.7) {
                const double ry = py + px * 0.05; /* across the first segment */
                double ax = px, ay = ry;
                fl_warp_xy(a, &ax, sizeof ax, &ay, sizeof ay, 1, NULL, NULL);
                if (pass == 1) {
                    double bx = px, by = ry;
                    fl_warp_xy(b, &bx, sizeof bx, &by, sizeof by, 1, NULL, NULL);
                    FL_ASSERT_NEAR(ax, bx, 0.0);
                    FL_ASSERT_NEAR(ay, by, 0.0);
                    moved += hypot(ax - px, ay - ry) > 0.5;
                }
            }
    assert_true(moved > 1000); /* the points near the route do move */
    fl_model_free(a);
    fl_model_free(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_straight_route_near_levels_are_the_level_map),
        cmocka_unit_test(test_straight_route_far_levels_are_interpolated),
        cmocka_unit_test(test_what_does_not_move),
        cmocka_unit_test(test_the_frame_stays_and_nothing_crosses_it),
        cmocka_unit_test(test_hairpin_does_not_fold),
        cmocka_unit_test(test_a_corner_casts_no_crease),
        cmocka_unit_test(test_zigzag_pocket_is_closed),
        cmocka_unit_test(test_collinear_pieces_are_one_segment),
        cmocka_unit_test(test_a_route_of_many_short_pieces_maps_as_the_straight_one),
        cmocka_unit_test(test_a_route_drawn_the_other_way_maps_the_same),
        cmocka_unit_test(test_far_route_pieces_change_nothing),
        cmocka_unit_test(test_parallel_legs_keep_their_order),
        cmocka_unit_test(test_close_carriageways_leave_the_street_between),
        cmocka_unit_test(test_a_blocked_side_stays_in_the_repair_too),
        cmocka_unit_test(test_separate_legs_move_apart),
        cmocka_unit_test(test_each_pair_of_legs_moves_by_its_own_gap),
        cmocka_unit_test(test_legs_of_one_piece_move_apart_when_asked),
        cmocka_unit_test(test_auto_shears_legs_whose_moving_folds),
        cmocka_unit_test(test_auto_moves_legs_whose_fold_the_repair_undoes),
        cmocka_unit_test(test_kept_line_stays_like_the_route),
        cmocka_unit_test(test_roundabout_is_enlarged),
        cmocka_unit_test(test_nested_roundabouts_enlarged_together),
        cmocka_unit_test(test_three_nested_roundabouts),
        cmocka_unit_test(test_legs_along_a_round_ring_stay),
        cmocka_unit_test(test_roundabout_passed_alongside_is_not_enlarged),
        cmocka_unit_test(test_curved_route_stays_put),
        cmocka_unit_test(test_route_vertices_in_awkward_coordinates_stay),
        cmocka_unit_test(test_acute_turn_is_zoomed_clear),
        cmocka_unit_test(test_neighbouring_turns_are_zoomed_in_turn),
        cmocka_unit_test(test_an_acute_turns_pocket_stays_as_it_is),
        cmocka_unit_test(test_an_acute_turns_mouth_meets_its_arms_without_folds),
        cmocka_unit_test(test_a_chamfered_turn_is_zoomed_about_its_corner),
        cmocka_unit_test(test_a_rounded_turn_is_zoomed_about_its_corner),
        cmocka_unit_test(test_a_turn_with_a_bent_arm_is_left_to_the_flow),
        cmocka_unit_test(test_a_turn_with_a_wiggling_arm_is_left_to_the_flow),
        cmocka_unit_test(test_a_turn_whose_arm_bends_beyond_the_half_zoom_is_zoomed_by_half),
        cmocka_unit_test(test_a_turn_whose_arm_ends_within_the_zoom_is_left_to_the_flow),
        cmocka_unit_test(test_prepare_is_required),
        cmocka_unit_test(test_free_foci_after_the_route),
        cmocka_unit_test(test_focus_points_before_the_route),
        cmocka_unit_test(test_threads_build_the_same_model),
        cmocka_unit_test(test_a_point_warped_again_comes_out_the_same),
    };
    /* the group's state, the straight route, is every test's initial state */
    return cmocka_run_group_tests(tests, straight_setup, straight_teardown);
}
