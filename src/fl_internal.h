/*
 * fl_internal.h: what the library's source files share and the public
 * header does not show. Not installed.
 */
#ifndef FL_INTERNAL_H
#define FL_INTERNAL_H

#include "focusline.h"

#include <stdarg.h>
#include <stddef.h>

/* The frame: an axis-aligned rectangle in the working CRS. */
typedef struct fl_frame {
    double xmin, ymin, xmax, ymax;
} fl_frame;

/* One focus with everything the warp loop needs precomputed. */
typedef struct fl_focus {
    fl_focus_kind kind;
    double ax, ay;   /* segment start A, or centre C of a focus point */
    double bx, by;   /* segment end B (= A for a point) */
    double ux, uy;   /* unit direction A->B (0 for a point) */
    double length;   /* L = |B - A| (0 for a point) */
    double w0, w1;   /* half-widths w0, w1, or radii R0, R1 of a point */
    double damping;  /* damping length a */
} fl_focus;

/* focus_line.c: sets f's ends A, B, its length and unit direction (A != B). */
void fl_focus_set_ends(fl_focus *f, double ax, double ay, double bx, double by);
/* focus_line.c: the squared distance from (x, y) to segment f (A != B),
 * and in *t the arc length from A of the segment's point nearest to it. */
double fl_focus_nearest2(const fl_focus *f, double x, double y, double *t);

struct fl_flow;

/* A roundabout's ring as fitted: centre and the least and greatest
 * distance of its vertices from it. */
typedef struct fl_ring {
    double cx, cy, r_lo, r_hi;
} fl_ring;

/* roundabout.c: the circle fitted to (x, y)[0..n) in least squares (Kasa):
 * its centre, and the least, greatest and mean distance of the points from
 * it. 0 for fewer than 3 points or collinear ones. */
int fl_ring_fit(const double *x, const double *y, size_t n, double *cx,
                double *cy, double *r_lo, double *r_hi, double *r_mean);
/* The same circle as a ring of the model: r_lo the least distance of the
 * ring's segments (chords) from the centre, r_hi that of its vertices. */
int fl_ring_circle(const double *x, const double *y, size_t n, fl_ring *ring);

struct fl_model {
    fl_frame frame;
    fl_focus *foci;
    size_t n_foci;
    size_t capacity;
    fl_blend blend;
    int separate_legs;    /* FL_BLEND_FLOW: fl_legs, which close legs to move
                           * apart first (FL_LEGS_AUTO) */
    int zoom_turns;       /* FL_BLEND_FLOW: zoom acute turns about their apex */
    int own_widths;       /* FL_BLEND_FLOW, the legs' flow (flow.c): the
                           * level map starts at a blend of the route
                           * segments' own w_old, the rest of the model
                           * takes the narrowest */
    fl_focus *kept;       /* FL_BLEND_FLOW: lines kept like the route
                           * (fl_model_add_kept_line), kind FL_FOCUS_ROUTE,
                           * widths taken from the route when built */
    size_t n_kept, kept_capacity;
    fl_ring *rings;       /* FL_BLEND_FLOW: roundabouts to enlarge
                           * (fl_model_add_roundabout) */
    size_t n_rings;
    fl_ring *round;       /* FL_BLEND_FLOW: roundabouts that stay round:
                           * no close legs along them are moved apart
                           * (fl_model_add_round_ring) */
    size_t n_round;
    struct fl_flow *flow; /* FL_BLEND_FLOW: built by fl_model_prepare,
                           * dropped by every change of the model */
    fl_watch *watch;      /* during fl_model_prepare_watched only: the
                           * caller's, else NULL */
};

/* A displacement vector. */
typedef struct fl_vec {
    double x, y;
} fl_vec;

/* error.c: fills err (when not NULL) and returns status. */
fl_status fl_set_error(fl_error *err, fl_status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* frame.c */
/* Non-zero when (x, y) is strictly inside the frame. */
int fl_frame_contains_strictly(const fl_frame *frame, double x, double y);
/* Whether the disc of radius r about (x, y) lies strictly inside. */
int fl_frame_holds_disc(const fl_frame *frame, double x, double y, double r);
/* Distance from (qx, qy), which must lie in the closed frame, along the unit
 * direction (mx, my) to the frame border; 0 when (qx, qy) is outside the
 * closed frame or already on the border facing outwards. */
double fl_frame_ray_length(const fl_frame *frame, double qx, double qy,
                           double mx, double my);

/* focus_line.c: the displacement of one focus line at P (eqs. 1-4); stores
 * in *dist2 the squared distance from P to its core segment A-B, the r_i^2
 * of the blend's weight (eq. 8). */
fl_vec fl_focus_line_eval(const fl_focus *focus, const fl_frame *frame,
                          double px, double py, double *dist2);

/* focus_point.c: the displacement of one focus point at P (eq. 1); stores in
 * *dist2 the squared distance from P to its centre. */
fl_vec fl_focus_point_eval(const fl_focus *focus, const fl_frame *frame,
                           double px, double py, double *dist2);

/* distortion.c: the displacement along the unit direction m of a point at
 * distance r from a focus whose ray to the border has length r_max, for
 * half-widths (or radii) w0, w1: D(r/r_max) r_max - r, or 0 where the focus
 * moves nothing (r = 0, r_max <= r, s1 >= 1). */
double fl_radial_shift(double r, double r_max, double w0, double w1);
/* D(s) - s and D'(s) for s in [0, 1], 0 < s0 <= s1 < 1 (not checked),
 * with one square root. */
void fl_distortion_shift_slope(double s, double s0, double s1, double *shift,
                               double *slope);

/* blend.c: the polyfocal blend of the given foci at one point, which must
 * be finite. */
void fl_blend_foci(const fl_frame *frame, const fl_focus *foci, size_t n,
                   double *x, double *y);
/* The model's map (its blend) at one finite point; the model must be
 * ready (fl_model_ready). */
void fl_model_warp_point(const fl_model *model, double *x, double *y);
/* FL_OK when the model can warp; else an error naming the missing
 * fl_model_prepare, from function `who`. */
fl_status fl_model_ready(const fl_model *model, const char *who,
                         fl_error *err);

#endif /* FL_INTERNAL_H */
