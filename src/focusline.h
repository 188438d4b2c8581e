/*
 * focusline.h: the public C API of libfocusline.
 *
 * libfocusline implements the Focus Line distortion for maps: every focus
 * (a route segment, a free focus line drawn by a map designer, or a focus
 * point) pushes the surrounding map away from itself, smoothly, fading out
 * towards the border of the map sheet (the frame). The numbers are those of
 * the project's model reading (docs/model.md).
 *
 * All coordinates are in a projected working CRS whose unit is the metre.
 *
 * Conventions of this header
 * - Functions are prefixed fl_, types fl_ and constants FL_.
 * - Every function that can fail returns an fl_status and, when the caller
 *   passes a non-NULL fl_error, fills it with the status and a message. An
 *   fl_error belongs to the caller; the library never keeps a pointer to it.
 * - Ownership is stated on every function. Functions named _free accept NULL.
 * - Thread safety: building a model (fl_model_new, fl_model_add_*) is not
 *   thread-safe for one model. Once built, a model is read-only: any number
 *   of threads may call fl_warp_xy, fl_warp_densify and the fl_model_ getters
 *   on the same model at the same time. (A prepared flow model keeps the
 *   exact integrations its warps did near the route, to give them again for
 *   the same coordinates; that memo is locked, bounded in size and changes
 *   no result.) The library has no global mutable state.
 */
#ifndef FOCUSLINE_H
#define FOCUSLINE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(_WIN32)
#define FL_API
#else
#define FL_API __attribute__((visibility("default")))
#endif

#define FL_VERSION_MAJOR 0
#define FL_VERSION_MINOR 1
#define FL_VERSION_PATCH 0

/** The library's version as "MAJOR.MINOR.PATCH". Static storage; do not free. */
FL_API const char *fl_version(void);

/* ------------------------------------------------------------------ */
/* Errors                                                              */
/* ------------------------------------------------------------------ */

typedef enum fl_status {
    FL_OK = 0,
    FL_ERR_INVALID_ARGUMENT = 1, /* a parameter is out of range or NULL */
    FL_ERR_NON_FINITE = 2,       /* a NaN or infinite coordinate or parameter */
    FL_ERR_NO_MEMORY = 3,        /* an allocation failed */
    FL_ERR_CANCELLED = 4         /* stopped through fl_watch_cancel */
} fl_status;

#define FL_ERROR_MESSAGE_SIZE 512

/** What went wrong: the status and a message naming the input and the problem. */
typedef struct fl_error {
    fl_status status;
    char message[FL_ERROR_MESSAGE_SIZE];
} fl_error;

/** A short English name of a status ("invalid argument", ...). Static storage. */
FL_API const char *fl_status_string(fl_status status);

/* ------------------------------------------------------------------ */
/* The distortion function                                             */
/* ------------------------------------------------------------------ */

/**
 * The distortion function D(s; s0, s1) of the paper's eq. (6), for
 * 0 < s0 <= s1 < 1 and s in [0, 1]: D(0) = 0, D(1) = 1, D(s0) = s1,
 * D'(s0) = 1. Values of s outside [0, 1] are clamped. Returns NaN when
 * s0 or s1 is out of range.
 */
FL_API double fl_distortion(double s, double s0, double s1);

/**
 * D(s; s0, s1) - s, computed without cancellation, so that the displacement
 * stays exact when s0 and s1 are close. Same domain as fl_distortion.
 */
FL_API double fl_distortion_shift(double s, double s0, double s1);

/* ------------------------------------------------------------------ */
/* The model                                                           */
/* ------------------------------------------------------------------ */

/** An opaque Focus Line model: a frame and its foci. */
typedef struct fl_model fl_model;

/** What kind of focus an entry of a model is. */
typedef enum fl_focus_kind {
    FL_FOCUS_ROUTE = 0, /* a segment of a route (section 4.4 of the paper) */
    FL_FOCUS_LINE = 1,  /* a free focus line drawn by a designer (section 5) */
    FL_FOCUS_POINT = 2  /* a focus point (section 5) */
} fl_focus_kind;

/**
 * Creates an empty model for the frame (the map sheet) xmin..xmax by
 * ymin..ymax. The frame border does not move; points outside it do not move.
 * Fails with FL_ERR_NON_FINITE or FL_ERR_INVALID_ARGUMENT (empty or inverted
 * frame). Returns NULL on failure. The caller owns the model and releases it
 * with fl_model_free.
 */
FL_API fl_model *fl_model_new(double xmin, double ymin, double xmax,
                              double ymax, fl_error *err);

/** Releases a model and everything it holds. Accepts NULL. */
FL_API void fl_model_free(fl_model *model);

/**
 * Adds a polyline of n vertices as focus lines of the given kind
 * (FL_FOCUS_ROUTE or FL_FOCUS_LINE): each segment between consecutive
 * distinct vertices becomes one focus line; zero-length segments are
 * skipped. w_old and w_new are the full symbol widths W0 and W1 (the
 * corridor w_old/2 on each side becomes w_new/2), damping is the length a of
 * the damping section at each end. Vertex i is at
 * (*(double *)((char *)x + i * x_stride), same for y): strides in bytes, as
 * in proj_trans_generic. The caller keeps ownership of x and y; the model
 * copies what it needs.
 * Fails (adding nothing) on: NULL model or arrays, kind FL_FOCUS_POINT,
 * n < 2, w_old <= 0, w_new < w_old, damping < 0, any non-finite value.
 * If n_added is not NULL it receives the number of focus lines added.
 */
FL_API fl_status fl_model_add_polyline(fl_model *model, fl_focus_kind kind,
                                       const double *x, size_t x_stride,
                                       const double *y, size_t y_stride,
                                       size_t n, double w_old, double w_new,
                                       double damping, size_t *n_added,
                                       fl_error *err);

/**
 * Adds one free focus line from (x1, y1) to (x2, y2), kind FL_FOCUS_LINE.
 * Same parameters and errors as fl_model_add_polyline; a zero-length line is
 * an error here (FL_ERR_INVALID_ARGUMENT), since nothing would be added.
 */
FL_API fl_status fl_model_add_focus_line(fl_model *model, double x1,
                                         double y1, double x2, double y2,
                                         double w_old, double w_new,
                                         double damping, fl_error *err);

/**
 * Adds a focus point with centre (cx, cy), inner radius r_old (the part of
 * the map to enlarge) and outer radius r_new (its new size). Fails on
 * r_old <= 0, r_new < r_old or non-finite values.
 */
FL_API fl_status fl_model_add_focus_point(fl_model *model, double cx,
                                          double cy, double r_old,
                                          double r_new, fl_error *err);

/** The number of foci in the model (0 for NULL). */
FL_API size_t fl_model_focus_count(const fl_model *model);

/** The frame of a model. Any output pointer may be NULL. */
FL_API void fl_model_frame(const fl_model *model, double *xmin, double *ymin,
                           double *xmax, double *ymax);

/** A description of one focus, as added (for reports and display layers). */
typedef struct fl_focus_info {
    fl_focus_kind kind;
    double x1, y1; /* start of a focus line, or the centre of a focus point */
    double x2, y2; /* end of a focus line; equal to x1, y1 for a point */
    double w_old;  /* W0, or R0 for a focus point */
    double w_new;  /* W1, or R1 for a focus point */
    double damping; /* damping length a; 0 for a focus point */
} fl_focus_info;

/**
 * Describes focus number index (0-based, in the order added) into *info.
 * Fails with FL_ERR_INVALID_ARGUMENT when index is out of range.
 */
FL_API fl_status fl_model_focus(const fl_model *model, size_t index,
                                fl_focus_info *info, fl_error *err);

/* ------------------------------------------------------------------ */
/* Blends                                                              */
/* ------------------------------------------------------------------ */

/** How the foci combine into one map. */
typedef enum fl_blend {
    /* The paper's polyfocal blend of all foci (eqs. 7-8), exactly. The
     * default of a new model. */
    FL_BLEND_PAPER = 0,
    /* The flow model (docs/quality.md): the route's segments together push
     * the map along the gradient lines of a smooth route distance, so that
     * what was farther than W0/2 from the route ends farther than W1/2
     * where there is room, without folding. Focus points apply before it
     * (paper blend among them; the route goes along), free focus lines
     * after it (paper blend, their geometry moved along with the map).
     * All route segments use the widths of the first one. Needs
     * fl_model_prepare before warping. */
    FL_BLEND_FLOW = 1
} fl_blend;

/**
 * Chooses the model's blend. Changing it drops what fl_model_prepare
 * built. Fails with FL_ERR_INVALID_ARGUMENT on a NULL model or an unknown
 * blend.
 */
FL_API fl_status fl_model_set_blend(fl_model *model, fl_blend blend,
                                    fl_error *err);

/** What fl_model_set_separate_legs does with close route legs. */
typedef enum fl_legs {
    FL_LEGS_KEEP = 0,     /**< every leg stays where it is */
    FL_LEGS_SEPARATE = 1, /**< all close legs are moved apart */
    FL_LEGS_AUTO = 2      /**< the default: those whose moving folds nothing */
} fl_legs;

/**
 * For FL_BLEND_FLOW: route legs that run side by side closer than the new
 * width W1 (U-turns, out-and-back stretches, hairpins) can first be moved
 * apart to at least 1.8 W1 (each 0.9 W1 from the ridge between them) by a
 * flow of their own about that ridge, so that both corridors fit; the route moves with them. Legs pair
 * when they run within 40 degrees of parallel (the arms of an acute turn
 * at one vertex within 20 degrees) and lie farther apart along the route
 * than 1.5 times their distance. Only legs of one piece of the route pair
 * up (consecutive route segments that share their ends): separate pieces
 * side by side, such as the two carriageways of one street, keep their
 * places.
 *
 * FL_LEGS_KEEP leaves every leg; FL_LEGS_SEPARATE moves all of them
 * (where paired legs end at turns the moved route can fold the map,
 * docs/quality.md; the cells of the quality report's grid that fold near
 * them get up to four more rounds of the flow's repair); FL_LEGS_AUTO,
 * the default, moves each piece of a run of paired legs (a straight
 * segment of the ridge between them, fl_model_legs_pieces) only when the
 * map then folds no cell of the quality report's grid (W0/2 over the
 * frame) within the reach of the legs' move after those repair rounds:
 * all pieces when nothing folds, else it leaves the pieces nearest to the
 * folded cells and tries the others, until nothing folds or no piece is
 * left; the pieces left are then sheared apart instead (each point keeps
 * its place along the ridge and moves across it, fl_model_legs_sheared)
 * where that folds no cell of the same grid within the shears' reach, in
 * the same way. Each try
 * builds the model once more (fl_model_prepare takes that much longer on
 * routes with close legs). Any other non-zero value is FL_LEGS_SEPARATE.
 * Drops what fl_model_prepare built. Fails with FL_ERR_INVALID_ARGUMENT
 * on a NULL model.
 */
FL_API fl_status fl_model_set_separate_legs(fl_model *model, int mode,
                                            fl_error *err);

/**
 * For FL_BLEND_FLOW: when on, every turn of the route sharper than 80
 * degrees (two route segments meeting at a vertex of their own) is zoomed
 * about its apex before the flow, by W1 / W0 near the apex and fading out
 * within a few new widths, so that what lies between its arms moves out
 * of the overlap of their corridors. Straight arms stay on their lines
 * (their points slide along them), the turn keeps its angle, and the
 * corner near the apex keeps its shape, magnified. A corner drawn with
 * a chamfer or a few short segments is zoomed once, about the point where
 * its arms' lines meet, and of turns within each other's reach only one
 * is zoomed. Where that zoom would move route points lying off the arms'
 * lines (an arm that bends within its reach, the route coming back), turn
 * an arm's wiggles into a zigzag or reach the frame's border, the turn is
 * zoomed by half as much, (1 + W1 / W0) / 2, whose reach is shorter, if
 * that passes the same tests; else, and where an arm ends within the
 * zoomed corner, it is left to the flow (fl_model_turns_stats). On by
 * default (a new model); 0 leaves every turn to the flow. Drops what
 * fl_model_prepare built.
 * Fails with FL_ERR_INVALID_ARGUMENT on a NULL model.
 */
FL_API fl_status fl_model_set_zoom_turns(fl_model *model, int on,
                                         fl_error *err);

/**
 * For FL_BLEND_FLOW: adds a polyline of n >= 2 vertices (strided as in
 * fl_model_add_polyline) that the flow treats as part of the route: it
 * stays where it is, and the map is pushed away from it to the route's new
 * width. Meant for the rest of a roundabout's ring that the route runs
 * along, so that the ring stays round; ogrfocusline finds those itself
 * (-roundabouts). It takes the route's widths, is no focus
 * (fl_model_focus_count does not count it), and the paper blend ignores
 * it. Copies the coordinates; drops what fl_model_prepare built. Fails,
 * adding nothing, on a NULL model or array, n < 2 or a non-finite vertex.
 */
FL_API fl_status fl_model_add_kept_line(fl_model *model, const double *x,
                                        size_t x_stride, const double *y,
                                        size_t y_stride, size_t n,
                                        fl_error *err);

/**
 * For FL_BLEND_FLOW: a roundabout that the route runs along, to be
 * enlarged: given its ring as n >= 3 vertices (strided as in
 * fl_model_add_polyline; closed or not), the flow fits a circle to it and
 * moves the ring out by W1/2 - W0/2 about its centre, keeping what lies
 * farther than W0/2 inside it as it is, so that the ring, drawn W1 wide,
 * leaves its inside free (docs/quality.md, "Roundabouts"). Add the part of
 * the ring off the route with fl_model_add_kept_line too, so that it stays
 * round. A ring whose radius is at most W0/2, whose enlargement would
 * reach the frame's border, or whose enlargement would push the route
 * sideways where it runs off the ring (a point moved by more than W0/8
 * on a segment more than 45 degrees off the ray from the centre), is left
 * as it is. Rings added that lie one inside the other about one centre
 * (their circles' centres within W0/4, each ring at least W0 from the
 * next) are enlarged together about the outermost's centre: each band of
 * W0/2 facing what lies inside or between them widens to W1/2, so the
 * innermost moves out by W1/2 - W0/2 and each next one by twice that more
 * (docs/quality.md, "Nested roundabouts"); of other rings whose
 * enlargements would meet, only the largest is enlarged
 * (fl_model_roundabouts_stats tells which). ogrfocusline finds the
 * roundabouts itself (-roundabouts). The paper blend ignores it. Copies
 * nothing but the fitted circle; drops what fl_model_prepare built. Fails,
 * adding nothing, on a NULL model or array, fewer than 3 vertices,
 * collinear ones or a non-finite vertex.
 */
FL_API fl_status fl_model_add_roundabout(fl_model *model, const double *x,
                                         size_t x_stride, const double *y,
                                         size_t y_stride, size_t n,
                                         fl_error *err);

/** Roundabouts added by fl_model_add_roundabout (0 for NULL). */
FL_API size_t fl_model_roundabout_count(const fl_model *model);

/**
 * For FL_BLEND_FLOW: a roundabout that the route runs along, to stay
 * round, whether or not it is enlarged (fl_model_add_roundabout): given its
 * ring as n >= 3 vertices (strided as in fl_model_add_polyline; closed or
 * not), the flow fits a circle to it, and route legs that run within
 * W0/8 of that circle are never paired as close legs to move apart
 * (fl_model_set_separate_legs): moved apart, the legs along two rings of one
 * roundabout (a path inside its road and one outside) would bend both
 * rings (docs/quality.md, "Roundabouts"). ogrfocusline adds every
 * roundabout it finds (-roundabouts). The paper blend ignores it. Copies
 * nothing but the fitted circle; drops what fl_model_prepare built.
 * Fails, adding nothing, on a NULL model or array, fewer than 3 vertices,
 * collinear ones or a non-finite vertex.
 */
FL_API fl_status fl_model_add_round_ring(fl_model *model, const double *x,
                                         size_t x_stride, const double *y,
                                         size_t y_stride, size_t n,
                                         fl_error *err);

/** Rings added by fl_model_add_round_ring (0 for NULL). */
FL_API size_t fl_model_round_ring_count(const fl_model *model);

/** Segments added by fl_model_add_kept_line (0 for NULL). */
FL_API size_t fl_model_kept_count(const fl_model *model);

/** The model's blend (FL_BLEND_PAPER for NULL). */
FL_API fl_blend fl_model_get_blend(const fl_model *model);

/**
 * Builds what the blend needs before warping (for FL_BLEND_FLOW: the
 * smooth route distance, the fade lengths and the flow's displacement on a
 * grid around the route, and its fold repair); a no-op for FL_BLEND_PAPER.
 * Call it after the last fl_model_add_* (which drops the result) and before
 * warping, from one thread; n_threads threads do the work (0: one per
 * core). fl_warp_xy and fl_warp_densify fail on a flow model that is not
 * prepared. The model owns what is built; fl_model_free releases it. Fails
 * with FL_ERR_INVALID_ARGUMENT on NULL, FL_ERR_NO_MEMORY when out of
 * memory (the model is then unprepared but otherwise unchanged).
 */
FL_API fl_status fl_model_prepare(fl_model *model, int n_threads,
                                  fl_error *err);

/** How far a set-up has come, and a way to stop it, for another thread. */
typedef struct fl_watch fl_watch;

/**
 * A new watch, at 0 and not cancelled; NULL when out of memory. The caller
 * owns it and frees it (fl_watch_free) once the set-up it watches has
 * returned. One watch serves one set-up.
 */
FL_API fl_watch *fl_watch_new(void);

/** Releases a watch; accepts NULL. */
FL_API void fl_watch_free(fl_watch *watch);

/**
 * How far the set-up watched has come, from 0 to 1 (an estimate by its
 * stages, never decreasing); 0 for NULL. Safe from any thread while the
 * set-up runs.
 */
FL_API double fl_watch_fraction(const fl_watch *watch);

/**
 * Asks the set-up watched to stop as soon as it can (within a tile of its
 * grid's work); it then fails with FL_ERR_CANCELLED. Safe from any thread;
 * accepts NULL.
 */
FL_API void fl_watch_cancel(fl_watch *watch);

/**
 * fl_model_prepare that reports how far it has come to watch (NULL: as
 * fl_model_prepare) and stops when another thread cancels it: it then
 * fails with FL_ERR_CANCELLED, the model unprepared but otherwise
 * unchanged. The watch stays the caller's.
 */
FL_API fl_status fl_model_prepare_watched(fl_model *model, int n_threads,
                                          fl_watch *watch, fl_error *err);

/**
 * Numbers of the prepared flow model, for reports: *folds_left the cells
 * of its grid (step h = W0/4) that its repair could not unfold (0 is the
 * aim; cells of 2 h are repaired too but not counted, as one can stay
 * flipped where the map is one-to-one), *repair_rounds the
 * repair's rounds. Any pointer may be NULL; both are 0 for a paper model.
 */
FL_API void fl_model_flow_stats(const fl_model *model, long *folds_left,
                                int *repair_rounds);

/**
 * Close legs of the prepared flow model (fl_model_set_separate_legs):
 * *runs the runs of legs closer than W1 that it found, *moved how many of
 * them it moved apart, in whole or in part. Any pointer may be NULL; both
 * are 0 for a paper model, and *runs is 0 with FL_LEGS_KEEP (nothing is
 * looked for).
 */
FL_API void fl_model_legs_stats(const fl_model *model, size_t *runs,
                                size_t *moved);

/**
 * The same in pieces: a run's ridge (the line midway between its legs) is
 * cut into straight pieces, and FL_LEGS_AUTO moves or keeps each piece of
 * the legs on its own. *pieces the pieces found, *moved those moved apart.
 * Any pointer may be NULL; both are 0 where fl_model_legs_stats gives 0
 * runs.
 */
FL_API void fl_model_legs_pieces(const fl_model *model, size_t *pieces,
                                 size_t *moved);

/**
 * Of the pieces that fl_model_legs_pieces counts as moved, those that
 * FL_LEGS_AUTO sheared apart across their ridge (where moving them by the
 * legs' flow folds the map), into *sheared (the caller's); 0 before
 * fl_model_prepare, with the paper's blend and with FL_LEGS_SEPARATE or
 * FL_LEGS_KEEP. A NULL model gives 0.
 */
FL_API void fl_model_legs_sheared(const fl_model *model, size_t *sheared);

/**
 * The acute turns of the prepared model's route (sharper than 80 degrees,
 * fl_model_set_zoom_turns): *acute those found (a corner drawn with
 * several vertices once), *zoomed those zoomed about their apex, *by_half
 * of them those zoomed by half as much (where the full zoom would bend
 * the route or reach the frame's border; docs/quality.md, "Acute turns").
 * The others are left to the flow. Any pointer may be NULL; all are 0
 * with the paper's blend, with zoom turned off and before
 * fl_model_prepare.
 */
FL_API void fl_model_turns_stats(const fl_model *model, size_t *acute,
                                 size_t *zoomed, size_t *by_half);

/**
 * The roundabouts (fl_model_add_roundabout) that the prepared flow model
 * enlarged about their centre into *enlarged, and of them, into
 * *together, those enlarged together with others nested about one centre
 * (a path round a fountain inside the ring of the road; docs/quality.md,
 * "Nested roundabouts"). The others stay at their size: their
 * enlargement would push the route sideways or reach the frame's border.
 * Any pointer may be NULL; both are 0 with the paper's blend and before
 * fl_model_prepare.
 */
FL_API void fl_model_roundabouts_stats(const fl_model *model, size_t *enlarged,
                                       size_t *together);

/* ------------------------------------------------------------------ */
/* Warping                                                             */
/* ------------------------------------------------------------------ */

/**
 * Warps n points in place through the model's blend (FL_BLEND_PAPER: the
 * polyfocal blend of all foci, eqs. 7-8). Strides are in bytes, as in proj_trans_generic, so x and y
 * may live in one interleaved array (x_stride = y_stride = 2 * sizeof
 * (double) for xy pairs, 3 * sizeof(double) for xyz, ...); Z and M values
 * are never touched. Points with a NaN or infinite coordinate are left as
 * they are and counted in *n_non_finite (when not NULL); they are not an
 * error. Does not allocate. Fails only on a NULL model or arrays, or a flow
 * model that is not prepared. The caller keeps ownership of the arrays.
 */
FL_API fl_status fl_warp_xy(const fl_model *model, double *x, size_t x_stride,
                            double *y, size_t y_stride, size_t n,
                            size_t *n_non_finite, fl_error *err);

/**
 * The output of fl_warp_densify: a warped, densified vertex sequence. The
 * library allocates and grows the arrays; reuse one fl_path for many calls
 * to avoid allocations. Release with fl_path_free.
 */
typedef struct fl_path {
    size_t n;         /* number of vertices */
    size_t capacity;  /* allocated length of x, y and source */
    double *x;        /* warped x of each vertex */
    double *y;        /* warped y of each vertex */
    double *source;   /* where each vertex came from on the input: integer
                         part i = index of the input edge start, fraction t
                         = position along edge i..i+1; an input vertex i has
                         source exactly i. Callers interpolate Z and M with
                         it. */
} fl_path;

/** Initialises an empty path (no allocation). */
FL_API void fl_path_init(fl_path *path);

/** Releases the arrays of a path and empties it. Accepts NULL. */
FL_API void fl_path_free(fl_path *path);

/** The default bound on the number of halvings of one input edge. */
#define FL_DENSIFY_MAX_DEPTH 12

/**
 * Warps a vertex sequence of n points (a line string, or a ring whose last
 * vertex repeats the first) and densifies it adaptively, so that a straight
 * edge crossing the distortion comes out as the curve the mapping makes of
 * it, within tolerance (working-CRS units). A piece of an edge is halved
 * (at most max_depth times; 0 means FL_DENSIFY_MAX_DEPTH) while the warped
 * points at any eighth of it lie farther than 0.9 tolerance from the chord
 * between its warped ends; where the map does not move, nothing is added. Every input vertex is kept, in order; since the warp is
 * deterministic, a closed ring stays closed. tolerance <= 0 or infinite
 * means no densification (one output vertex per input vertex). Edges with a
 * non-finite end are copied, not densified; their non-finite vertices are
 * counted in *n_non_finite (when not NULL).
 * The result replaces the content of *out (previous content discarded, its
 * arrays reused). Fails on NULL arguments, NaN tolerance or
 * FL_ERR_NO_MEMORY (out is then left empty). The caller keeps ownership of
 * x, y and out.
 */
FL_API fl_status fl_warp_densify(const fl_model *model, const double *x,
                                 size_t x_stride, const double *y,
                                 size_t y_stride, size_t n, double tolerance,
                                 int max_depth, fl_path *out,
                                 size_t *n_non_finite, fl_error *err);

#ifdef __cplusplus
}
#endif

#endif /* FOCUSLINE_H */
