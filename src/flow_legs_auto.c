/*
 * flow_legs_auto.c: which close legs the flow model moves apart.
 *
 * Moving close legs apart (flow_legs.c) clears what lies between them,
 * but where paired legs end at a turn the route's flow, pushing the map
 * away from the moved route, can compress it into a crease that folds
 * (docs/quality.md). With FL_LEGS_AUTO the model is built with every run
 * of paired legs moved, and the cells of the quality report's fold grid
 * (every W0/2 over the frame, the same cells) within the reach of the
 * legs' flow are warped. Where cells fold, the flow's repair
 * (flow_repair.c) takes up to four more rounds around them (the creases
 * where moved legs meet a turn are narrow: smoothing the displacement
 * there usually unfolds them). When cells still fold, the pieces of the
 * runs nearest to them (a run's ridge is cut into straight pieces,
 * flow_legs.c) are left where they are and the model is built again with
 * the others, until nothing folds near the moved legs or no piece is left
 * to move (at most one build more than there are pieces): where a run
 * folds at one end, the rest of it can still move apart. Only the folds
 * that the move adds count: when the first build folds, the model is
 * built once more with every leg in place, and the cells that fold in it
 * too (a designer's focus points that fold by themselves, a crease of the
 * route's flow next to legs that stay) keep no piece in place and are
 * left out of the repair rounds here. The pieces left in place are then
 * tried with a shear across them instead of the legs' flow
 * (flow_shear.c: each point keeps its coordinate along the piece, so the
 * legs' ends are not pushed out round a cap, and where the flow's move
 * folded the turn at a run's end, the shear often folds nothing), built
 * and checked the same way on the report's grid within the shears'
 * reach, against the model without them: the pieces nearest to the cells
 * it folds stay in place, until none folds or none is left.
 * The pieces of wide pairs (legs at least W1 apart) are left out of all
 * that and tried last, on a finer grid (check_wide).
 * FL_LEGS_SEPARATE moves every run by the legs' flow and takes the same
 * repair rounds, but keeps what they leave (wide pairs too).
 */
#include "fl_flow.h"

#include "fl_parallel.h"
#include "fl_roundabout.h"

#include <math.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* The report's coarsest grid: it coarsens beyond this many points. */
#define FL_FOLD_GRID_POINTS 4000000.0

/* Rows of cells per job. */
#define FL_FOLD_ROWS 16

typedef struct fold_job {
    const fl_flow *flow;
    double x0, y0, gx, gy; /* the grid's origin and cell */
    size_t i0, i1, j0, j1; /* cells [i0, i1) x [j0, j1) */
    atomic_long folds;
    double *at;            /* centres of the first max_at folded cells */
    size_t max_at;
    const uint64_t *skip;  /* cells not counted (sorted keys, cell_key) */
    size_t n_skip;
    uint64_t *keys;        /* keys of the first max_keys folded cells */
    size_t max_keys;
} fold_job;

/* A cell's key: its column and row in the report's fold grid. */
static uint64_t cell_key(size_t i, size_t j)
{
    return ((uint64_t)j << 32) | (uint64_t)i;
}

static int compare_keys(const void *a, const void *b)
{
    const uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

/* Twice the signed area of triangle a, b, c. */
static double orientation(const double *a, const double *b, const double *c)
{
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

static void warp_row(const fold_job *job, size_t j, double *row)
{
    for (size_t i = job->i0; i <= job->i1; i++) {
        double *p = row + 2 * (i - job->i0);
        p[0] = job->x0 + job->gx * (double)i;
        p[1] = job->y0 + job->gy * (double)j;
        fl_flow_warp_point(job->flow, &p[0], &p[1]);
    }
}

/* The rows of cells [j, j + FL_FOLD_ROWS) of the job's band k. */
static void fold_rows(void *ctx, size_t k)
{
    fold_job *job = ctx;
    const size_t n = job->i1 - job->i0 + 1;
    double *rows[2] = {malloc(2 * n * sizeof(double)), malloc(2 * n * sizeof(double))};
    if (!rows[0] || !rows[1]) {
        /* counted as folded: the legs stay where they are */
        atomic_fetch_add(&job->folds, 1);
        free(rows[0]);
        free(rows[1]);
        return;
    }
    const size_t j0 = job->j0 + k * FL_FOLD_ROWS;
    const size_t j1 = j0 + FL_FOLD_ROWS < job->j1 ? j0 + FL_FOLD_ROWS : job->j1;
    warp_row(job, j0, rows[0]);
    for (size_t j = j0; j < j1; j++) {
        const double *lo = rows[(j - j0) & 1];
        double *up = rows[(j - j0 + 1) & 1];
        warp_row(job, j + 1, up);
        for (size_t i = 0; i + 1 < n; i++) {
            const double *p00 = lo + 2 * i, *p10 = lo + 2 * i + 2;
            const double *p01 = up + 2 * i, *p11 = up + 2 * i + 2;
            if (orientation(p00, p10, p11) > 0.0 && orientation(p00, p11, p01) > 0.0)
                continue;
            const uint64_t key = cell_key(job->i0 + i, j);
            if (job->n_skip &&
                bsearch(&key, job->skip, job->n_skip, sizeof key, compare_keys))
                continue;
            const long k_at = atomic_fetch_add(&job->folds, 1);
            if (job->keys && (size_t)k_at < job->max_keys)
                job->keys[k_at] = key;
            if (job->at && (size_t)k_at < job->max_at) {
                job->at[2 * k_at] = job->x0 + job->gx * ((double)(job->i0 + i) + 0.5);
                job->at[2 * k_at + 1] = job->y0 + job->gy * ((double)j + 0.5);
            }
        }
    }
    free(rows[0]);
    free(rows[1]);
}

/* [*lo, *hi): the cells of n of size g from origin o that meet [a, b]. */
static void cell_range(double o, double g, size_t n, double a, double b, size_t *lo,
                       size_t *hi)
{
    const double u = floor((a - o) / g), v = ceil((b - o) / g);
    *lo = u <= 0.0 ? 0 : (u >= (double)n ? n : (size_t)u);
    *hi = v <= 0.0 ? 0 : (v >= (double)n ? n : (size_t)v);
}

/* Cells of the report's fold grid, by key (cell_key), sorted. */
typedef struct fold_cells {
    uint64_t *keys;
    size_t n;
} fold_cells;

/* The step of the quality report's fold grid: W0/2, coarser where the
 * frame would hold more than FL_FOLD_GRID_POINTS points. */
static double report_step(const fl_flow *warp)
{
    const fl_frame *fr = &warp->frame;
    const double w = fr->xmax - fr->xmin, h = fr->ymax - fr->ymin;
    double step = warp->p.w0;
    while ((w / step + 1.0) * (h / step + 1.0) > FL_FOLD_GRID_POINTS)
        step *= 2.0;
    return step;
}

/* The cells of the grid of cells of about step over the frame that fold
 * under warp within box, those of skip left out (keys and centres as the
 * job asks). */
static long box_folds_on(const fl_flow *warp, double step, int exact, const double *box,
                         int n_threads, const fold_cells *skip, fold_job *job)
{
    const fl_frame *fr = &warp->frame;
    const double w = fr->xmax - fr->xmin, h = fr->ymax - fr->ymin;
    const size_t nx = (size_t)ceil(w / step), ny = (size_t)ceil(h / step);
    job->flow = warp;
    job->x0 = fr->xmin;
    job->y0 = fr->ymin;
    job->gx = exact ? step : w / (double)nx;
    job->gy = exact ? step : h / (double)ny;
    job->skip = skip ? skip->keys : NULL;
    job->n_skip = skip ? skip->n : 0;
    atomic_init(&job->folds, 0);
    cell_range(job->x0, job->gx, nx, box[0], box[2], &job->i0, &job->i1);
    cell_range(job->y0, job->gy, ny, box[1], box[3], &job->j0, &job->j1);
    if (job->i1 <= job->i0 || job->j1 <= job->j0)
        return 0;
    const size_t bands = (job->j1 - job->j0 + FL_FOLD_ROWS - 1) / FL_FOLD_ROWS;
    fl_parallel_for(bands, n_threads, fold_rows, job);
    return atomic_load(&job->folds);
}

/* box_folds_on on a grid of cells of about step that spans the frame. */
static long box_folds(const fl_flow *warp, double step, const double *box,
                      int n_threads, const fold_cells *skip, fold_job *job)
{
    return box_folds_on(warp, step, 0, box, n_threads, skip, job);
}

/* Into *cells (sorted keys): the cells of box_folds. 0, or -1 when out of
 * memory. */
static int box_fold_cells(const fl_flow *warp, double step, int exact, const double *box,
                          int n_threads, fold_cells *cells)
{
    size_t cap = 1024;
    for (;;) {
        uint64_t *keys = malloc(cap * sizeof *keys);
        if (!keys)
            return -1;
        fold_job job = {.keys = keys, .max_keys = cap};
        const long n = box_folds_on(warp, step, exact, box, n_threads, NULL, &job);
        if ((size_t)n <= cap) {
            qsort(keys, (size_t)n, sizeof *keys, compare_keys);
            cells->keys = keys;
            cells->n = (size_t)n;
            return 0;
        }
        free(keys);
        cap = (size_t)n;
    }
}

/* The box of legs_of's legs' flow's grid (nothing moves apart beyond
 * it), within box when not NULL, into b; 0 without a legs' flow. */
static int legs_box(const fl_flow *legs_of, const double *box, double *b)
{
    const fl_flow *legs = legs_of->legs_flow;
    if (!legs || !legs->tiles)
        return 0;
    b[0] = legs->x0;
    b[1] = legs->y0;
    b[2] = legs->x0 + (double)(legs->ni - 1) * legs->p.h;
    b[3] = legs->y0 + (double)(legs->nj - 1) * legs->p.h;
    if (box) {
        b[0] = fmax(b[0], box[0]);
        b[1] = fmax(b[1], box[1]);
        b[2] = fmin(b[2], box[2]);
        b[3] = fmin(b[3], box[3]);
    }
    return 1;
}

/* The cells of the quality report's fold grid (W0/2 over the frame) that
 * fold under warp's map within the reach of legs' legs flow (and within
 * box, xmin ymin xmax ymax, when not NULL), the cells of skip left out; 0
 * without a legs' flow. The job's at, max_at, keys and max_keys say where
 * the first folded cells go (centres as x, y pairs; keys). */
static long count_folds(const fl_flow *warp, const fl_flow *legs_of, int n_threads,
                        const double *box, const fold_cells *skip, fold_job *job)
{
    double b[4];
    if (!legs_box(legs_of, box, b))
        return 0;
    return box_folds(warp, report_step(warp), b, n_threads, skip, job);
}

/* The cells that fold near f's moved legs, those of skip left out; the
 * centres of the first max_at go to at. */
static long folds_near_legs(const fl_flow *f, int n_threads, const double *box,
                            const fold_cells *skip, double *at, size_t max_at)
{
    fold_job job = {.at = at, .max_at = max_at};
    return count_folds(f, f, n_threads, box, skip, &job);
}

/* Into *cells: the cells that fold under the map of kept (every leg where
 * it is) within the reach of moved's legs' flow. Those folds are not the
 * legs': no piece is left in place for them. 0 or -1 when out of memory. */
static int folds_kept(const fl_flow *kept, const fl_flow *moved, int n_threads,
                      fold_cells *cells)
{
    double b[4];
    if (!legs_box(moved, NULL, b)) {
        cells->keys = NULL;
        cells->n = 0;
        return 0;
    }
    return box_fold_cells(kept, report_step(kept), 0, b, n_threads, cells);
}

/* Repair rounds (fl_flow_repair_around) around what folds near the moved
 * legs before pieces of their runs are left where they were. */
#define FL_LEGS_REPAIR_ROUNDS 4

/* Folded cells whose nearest ridge is looked up: enough to find the
 * pieces that fold. */
#define FL_FOLDS_LOOKED_AT 256

/* Leaves in place (use[p] = 0) the piece of ridges[0..n_ridges) (their
 * pieces in piece_of) nearest to each of the n folded cells at, where
 * use[p] is moving; returns how many pieces it left. */
static size_t drop_nearest_pieces(const fl_focus *ridges, const size_t *piece_of,
                                  size_t n_ridges, unsigned char moving,
                                  const double *at, size_t n, unsigned char *use)
{
    size_t dropped = 0;
    for (size_t k = 0; k < n; k++) {
        double best = INFINITY;
        size_t piece = 0;
        for (size_t i = 0; i < n_ridges; i++) {
            const fl_focus *g = &ridges[i];
            const double d = fl_segment_distance(at[2 * k], at[2 * k + 1], g->ax, g->ay,
                                                 g->bx, g->by);
            if (d < best) {
                best = d;
                piece = piece_of[i];
            }
        }
        if (isfinite(best) && use[piece] == moving) {
            use[piece] = 0;
            dropped++;
        }
    }
    return dropped;
}

/* Repair rounds around the folded cells at (max_at of them listed) until
 * none folds near the legs or the rounds run out; the folds left. A round
 * changes the map only near the cells it repairs, so the cells are
 * checked again there (the listed cells' box, grown by the radius and
 * twice how far the maps before the route's moved them), and everywhere
 * once none is left there. */
static long repair_near_legs(fl_flow *f, const fold_cells *skip, double *at,
                             size_t max_at, long folds, int rounds, int n_threads,
                             fl_status *st, fl_error *err)
{
    double r = f->p.r_win;
    for (int k = 0; k < rounds && folds > 0; k++) {
        const size_t n = folds < (long)max_at ? (size_t)folds : max_at;
        double box[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY}, moved = 0.0;
        for (size_t m = 0; m < n; m++) {
            const double x = at[2 * m], y = at[2 * m + 1];
            box[0] = fmin(box[0], x);
            box[1] = fmin(box[1], y);
            box[2] = fmax(box[2], x);
            box[3] = fmax(box[3], y);
            fl_flow_pre_map(f, &at[2 * m], &at[2 * m + 1]);
            moved = fmax(moved, hypot(at[2 * m] - x, at[2 * m + 1] - y));
        }
        *st = fl_flow_repair_around(f, at, n, r, n_threads, err);
        if (*st != FL_OK)
            return folds;
        const double grow = r + 2.0 * moved + 4.0 * f->p.w0;
        box[0] -= grow;
        box[1] -= grow;
        box[2] += grow;
        box[3] += grow;
        r *= 1.5;
        folds = folds_near_legs(f, n_threads, (size_t)folds <= max_at ? box : NULL, skip,
                                at, max_at);
        if (folds == 0)
            folds = folds_near_legs(f, n_threads, NULL, skip, at, max_at);
    }
    return folds;
}

/* The box that the sheared pieces of f reach. */
static void shear_box(const fl_flow *f, double *box)
{
    box[0] = box[1] = INFINITY;
    box[2] = box[3] = -INFINITY;
    for (size_t k = 0; k < f->n_shear; k++) {
        const fl_focus *r = &f->shear[k];
        const double grow = r->w0 + FL_SHEAR_FADE * (r->w1 - r->w0) + r->w1;
        box[0] = fmin(box[0], fmin(r->ax, r->bx) - grow);
        box[1] = fmin(box[1], fmin(r->ay, r->by) - grow);
        box[2] = fmax(box[2], fmax(r->ax, r->bx) + grow);
        box[3] = fmax(box[3], fmax(r->ay, r->by) + grow);
    }
}

/* The cells of the report's fold grid within the reach of f's shears
 * that fold under f, those of before (what folds without the shears)
 * left out; the centres of the first max_at go to at (*n_at of them). */
static long shear_folds(const fl_flow *f, const fold_cells *before, int n_threads,
                        double *at, size_t max_at, size_t *n_at)
{
    double box[4];
    shear_box(f, box);
    fold_job job = {.at = at, .max_at = max_at};
    const long n = box_folds(f, report_step(f), box, n_threads, before, &job);
    *n_at = (size_t)n < max_at ? (size_t)n : max_at;
    return n;
}

/* The pieces that the legs' flow leaves in place (use[p] = 0) sheared
 * apart instead (use[p] = 2) where that adds no folded cell of the
 * report's grid (W0/2) within the shears' reach to *out, the model
 * without them: built with all of them sheared, then again without those
 * nearest to the cells that fold, until none folds (that build replaces
 * *out) or none is left (*out stays). What folds in *out is found once,
 * within the first (the widest) try's reach. */
static fl_status shear_the_rest(const fl_model *model, int n_threads, unsigned char *use,
                                size_t pieces, fl_flow **out, fl_error *err)
{
    fl_status st = FL_OK;
    int any = 0;
    for (size_t k = 0; k < pieces; k++)
        if (!use[k]) {
            use[k] = 2;
            any = 1;
        }
    double at[2 * FL_FOLDS_LOOKED_AT];
    fold_cells before = {NULL, 0};
    int before_known = 0;
    while (any && st == FL_OK) {
        const fl_legs_choice choice = {1, use, pieces, -1, 0};
        fl_flow *f = NULL;
        st = fl_flow_build_with(model, &choice, n_threads, &f, err);
        if (st != FL_OK)
            break;
        if (f->n_shear && !before_known) {
            double box[4];
            shear_box(f, box);
            if (box_fold_cells(*out, report_step(*out), 0, box, n_threads, &before) != 0) {
                st = fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for the route's legs");
                fl_flow_free(f);
                break;
            }
            before_known = 1;
        }
        size_t n_at = 0;
        const long folds =
            f->n_shear ? shear_folds(f, &before, n_threads, at, FL_FOLDS_LOOKED_AT, &n_at) : 0;
        if (folds == 0) {
            fl_flow_free(*out);
            *out = f;
            break;
        }
        if (drop_nearest_pieces(f->shear, f->shear_piece, f->n_shear, 2, at, n_at, use) == 0)
            for (size_t k = 0; k < pieces; k++)
                use[k] = use[k] == 2 ? 0 : use[k];
        any = memchr(use, 2, pieces) != NULL;
        fl_flow_free(f);
    }
    free(before.keys);
    return st;
}

/* Builds that check_wide tries at most (on the 17 derived routes of
 * docs/quality.md 8 give the same maps, with wide pairs up to 2.75 w1
 * and up to 3 w1). */
#define FL_WIDE_ROUNDS 4

/* The box of wide piece r, grown by 3 w1 (w1 = c1). */
static void wide_box(const fl_focus *r, double c1, double *box)
{
    const double grow = 3.0 * c1;
    box[0] = fmin(r->ax, r->bx) - grow;
    box[1] = fmin(r->ay, r->by) - grow;
    box[2] = fmax(r->ax, r->bx) + grow;
    box[3] = fmax(r->ay, r->by) + grow;
}

/* Whether a cell folds under h and not under before within box, on the
 * report's grid of W0/2 or on its fine grid (W0/8 from the frame's
 * corner): 1 or 0, -1 out of memory. The coarse grid first, and the fine
 * grid under before only where it folds under h. */
static int new_folds_in(const fl_flow *h, const fl_flow *before, const double *box,
                        int n_threads)
{
    const double fine = 0.25 * h->p.w0, coarse = report_step(h);
    fold_cells was = {NULL, 0}, is = {NULL, 0};
    int found = -1;
    if (box_fold_cells(before, coarse, 0, box, n_threads, &was) == 0) {
        fold_job job = {.at = NULL};
        if (box_folds(h, coarse, box, n_threads, &was, &job) > 0)
            found = 1;
        else if (box_fold_cells(h, fine, 1, box, n_threads, &is) == 0) {
            free(was.keys);
            was.keys = NULL;
            found = 0;
            if (is.n && box_fold_cells(before, fine, 1, box, n_threads, &was) != 0)
                found = -1;
            for (size_t k = 0; found == 0 && k < is.n; k++)
                found = !was.n || !bsearch(&is.keys[k], was.keys, was.n, sizeof *was.keys,
                                           compare_keys);
        }
    }
    free(was.keys);
    free(is.keys);
    return found;
}

/* The pieces of wide pairs (legs at least W1 apart, flow_legs.c), tried
 * after the others are chosen (use, n pieces; *out the model chosen
 * without them): built with every wide piece moved by the legs' flow
 * and repaired near the legs as the others were, then checked within
 * 3 w1 of each moved wide piece on the report's fine grid (W0/8) and on
 * its grid (W0/2), against *out. A wide piece that adds a folded cell
 * there stays in place, and the model is built again, until none folds
 * (that build replaces *out) or none is left (*out stays; at most
 * FL_WIDE_ROUNDS builds). Wide pieces have room for both corridors
 * before they move, so the move is worth a fold of none: the report's
 * grid of W0/2 missed folds a few metres wide that a wide piece's move
 * made (docs/quality.md, "Wide pairs"). */
static fl_status check_wide(const fl_model *model, int n_threads, unsigned char *use,
                            size_t pieces, fl_flow **out, fl_error *err)
{
    fl_status st = FL_OK;
    if (!(*out)->leg_pieces_wide)
        return FL_OK;
    for (int round = 0; round < FL_WIDE_ROUNDS && st == FL_OK; round++) {
        const fl_legs_choice choice = {1, use, pieces, -1, 1};
        fl_flow *h = NULL;
        st = fl_flow_build_with(model, &choice, n_threads, &h, err);
        if (st != FL_OK)
            break;
        double at[2 * FL_FOLDS_LOOKED_AT];
        const long folds = folds_near_legs(h, n_threads, NULL, NULL, at, FL_FOLDS_LOOKED_AT);
        repair_near_legs(h, NULL, at, FL_FOLDS_LOOKED_AT, folds, FL_LEGS_REPAIR_ROUNDS,
                         n_threads, &st, err);
        size_t moved = 0, dropped = 0;
        for (size_t i = 0; i < h->n_ridges && st == FL_OK; i++) {
            const fl_focus *r = &h->ridges[i];
            if (!fl_flow_ridge_wide(r))
                continue;
            moved++;
            double box[4];
            wide_box(r, h->p.c1, box);
            const int n = new_folds_in(h, *out, box, n_threads);
            if (n < 0)
                st = fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for the route's legs");
            else if (n > 0) {
                use[h->ridge_piece[i]] = 0;
                dropped++;
            }
        }
        if (st == FL_OK && moved && !dropped) {
            fl_flow_free(*out);
            *out = h;
            break;
        }
        fl_flow_free(h);
        if (dropped == moved)
            break; /* none left to move */
    }
    return st;
}

/* The flow as the model asks (the legs chosen, repaired near them). */
static fl_status build_flow(const fl_model *model, int n_threads, fl_flow **out,
                            fl_error *err)
{
    *out = NULL;
    if (model->separate_legs != FL_LEGS_AUTO) {
        const fl_legs_choice choice = {model->separate_legs != FL_LEGS_KEEP, NULL, 0, -1, 1};
        fl_status st = fl_flow_build_with(model, &choice, n_threads, out, err);
        if (st == FL_OK && (*out)->legs_flow) {
            /* every run moves: what folds near them is repaired as far as
             * the rounds go */
            double at[2 * FL_FOLDS_LOOKED_AT];
            const long folds =
                folds_near_legs(*out, n_threads, NULL, NULL, at, FL_FOLDS_LOOKED_AT);
            repair_near_legs(*out, NULL, at, FL_FOLDS_LOOKED_AT, folds,
                             FL_LEGS_REPAIR_ROUNDS, n_threads, &st, err);
        }
        if (st != FL_OK) {
            fl_flow_free(*out);
            *out = NULL;
        }
        return st;
    }
    unsigned char *use = NULL; /* NULL: every piece of every run */
    size_t pieces = 0;
    double at[2 * FL_FOLDS_LOOKED_AT];
    fold_cells kept = {NULL, 0}; /* what folds with every leg in place */
    int kept_known = 0;
    fl_flow *in_place = NULL; /* the model with every leg in place, once built */
    fl_status st = FL_OK;
    for (int attempt = 0;; attempt++) {
        const fl_legs_choice choice = {1, use, pieces, attempt, 0};
        fl_flow *f = NULL;
        st = fl_flow_build_with(model, &choice, n_threads, &f, err);
        if (st != FL_OK)
            break;
        pieces = f->leg_pieces;
        long folds = f->legs_flow ? folds_near_legs(f, n_threads, NULL, &kept, at,
                                                    FL_FOLDS_LOOKED_AT)
                                  : 0;
        if (folds > 0 && !kept_known) {
            /* once: the cells that fold with every leg in place (where
             * they lay before the move, within the first try's reach,
             * which holds every later one's) are not the moved legs' */
            const fl_legs_choice none = {0, NULL, 0, -1, 0};
            st = fl_flow_build_with(model, &none, n_threads, &in_place, err);
            if (st == FL_OK && folds_kept(in_place, f, n_threads, &kept) != 0)
                st = fl_set_error(err, FL_ERR_NO_MEMORY,
                                  "out of memory for the route's legs");
            if (st != FL_OK) {
                fl_flow_free(f);
                break;
            }
            kept_known = 1;
            folds = folds_near_legs(f, n_threads, NULL, &kept, at, FL_FOLDS_LOOKED_AT);
        }
        if (folds > 0)
            folds = repair_near_legs(f, &kept, at, FL_FOLDS_LOOKED_AT, folds,
                                     FL_LEGS_REPAIR_ROUNDS, n_threads, &st, err);
        if (st != FL_OK) {
            fl_flow_free(f);
            break;
        }
        if (folds == 0) {
            *out = f;
            break;
        }
        if (!use) {
            use = malloc(pieces);
            if (!use) {
                fl_flow_free(f);
                st = fl_set_error(err, FL_ERR_NO_MEMORY,
                                  "out of memory for the route's legs");
                break;
            }
            memset(use, 1, pieces);
        }
        if (drop_nearest_pieces(f->ridges, f->ridge_piece, f->n_ridges, 1, at,
                                folds < FL_FOLDS_LOOKED_AT ? (size_t)folds : FL_FOLDS_LOOKED_AT,
                                use) == 0)
            memset(use, 0, pieces); /* cannot happen: every fold has a nearest piece */
        if (in_place && memchr(use, 1, pieces) == NULL) {
            /* no piece left to move: the model with every leg in place is
             * the one that try would build, but for the legs found */
            in_place->leg_runs = f->leg_runs;
            in_place->leg_pieces = f->leg_pieces;
            in_place->leg_pieces_wide = f->leg_pieces_wide;
            *out = in_place;
            in_place = NULL;
            fl_flow_free(f);
            break;
        }
        fl_flow_free(f);
    }
    if (st == FL_OK && *out && use)
        st = shear_the_rest(model, n_threads, use, pieces, out, err);
    if (st == FL_OK && *out && !use && pieces) {
        use = malloc(pieces);
        if (!use)
            st = fl_set_error(err, FL_ERR_NO_MEMORY, "out of memory for the route's legs");
        else
            memset(use, 1, pieces);
    }
    if (st == FL_OK && *out && use)
        st = check_wide(model, n_threads, use, pieces, out, err);
    fl_flow_free(in_place);
    free(use);
    free(kept.keys);
    return st;
}

fl_status fl_flow_build(const fl_model *model, int n_threads, fl_flow **out,
                        fl_error *err)
{
    /* the correction takes the last FL_CORRECT_SHARE of this build's part
     * of the set-up's progress, the route's flow the rest (the legs' flow,
     * with widths of its own, has no correction) */
    double lo, hi;
    fl_watch_get_frame(model->watch, &lo, &hi);
    const double split = model->own_widths ? hi : lo + (1.0 - FL_CORRECT_SHARE) * (hi - lo);
    fl_watch_frame(model->watch, lo, split, NULL, NULL);
    fl_status st = build_flow(model, n_threads, out, err);
    fl_watch_frame(model->watch, split, hi, NULL, NULL);
    if (st == FL_OK) {
        st = fl_flow_correct(*out, model, n_threads, err);
        fl_watch_stage(model->watch, 1.0, 1.0); /* done, whatever it did */
        if (st != FL_OK) {
            fl_flow_free(*out);
            *out = NULL;
        }
    }
    fl_watch_frame(model->watch, lo, hi, NULL, NULL);
    if (st == FL_OK)
        (*out)->watch = NULL; /* the caller's, and only while it builds */
    /* nothing changes the flow from here on: what its exact integrations
     * give may be kept (without the memo, only slower) */
    if (st == FL_OK && (*out)->tiles) {
        /* a slot for every second node of the grid: about a tenth of the
         * grid's memory */
        size_t tiles = 0;
        for (long k = 0; k < (*out)->ti * (*out)->tj; k++)
            tiles += (*out)->tiles[k] != NULL;
        (*out)->memo = fl_flow_memo_new(tiles * FL_TILE * FL_TILE / 2);
    }
    return st;
}
