/*
 * fl_ogr_internal.h: what the dataset-warping files share (not installed).
 */
#ifndef FL_OGR_INTERNAL_H
#define FL_OGR_INTERNAL_H

#include "focusline_ogr.h"

#include <cpl_error.h>
#include <cpl_string.h>
#include <ogr_api.h>
#include <ogr_srs_api.h>

/* A copy of CPLGetLastErrorMsg() that can be passed to CPLError, which
 * overwrites the original while it formats the new message. Rotating
 * static storage (CPLSPrintf). */
static inline const char *fl_last_error(void)
{
    return CPLSPrintf("%s", CPLGetLastErrorMsg());
}

/* GDAL's errors held while a call runs (captured_errors.c): the last
 * failure (its message and number, NULL and CPLE_None when there was
 * none) and the first 20 warnings. Push before the call; pop after it,
 * which passes the warnings on, in order, and keeps the failure for the
 * caller until fl_capture_clear. Pushes and pops nest as GDAL's handlers
 * do. */
typedef struct fl_captured {
    CPLErrorNum failure_no;
    char *failure;
    char **warnings;
} fl_captured;
void fl_capture_push(fl_captured *c);
void fl_capture_pop(fl_captured *c);
void fl_capture_clear(fl_captured *c);

/* How a length given by the user is to be read. */
typedef enum fl_length_unit {
    FL_UNIT_WORK = 0, /* plain number: working CRS units */
    FL_UNIT_M,        /* "m": metres on the ground */
    FL_UNIT_PAPER_CM, /* "cm": centimetres on paper, times -scale */
    FL_UNIT_PAPER_MM  /* "mm": millimetres on paper, times -scale */
} fl_length_unit;

typedef struct fl_length {
    double value;
    fl_length_unit unit;
} fl_length;

typedef struct fl_cli_point {
    double x, y;
    fl_length r_old, r_new;
} fl_cli_point;

typedef struct fl_cli_line {
    double x1, y1, x2, y2;
    fl_length w_old, w_new;
} fl_cli_line;

struct fl_warp_options {
    char *format;           /* -f/-of: output driver short name; NULL: guess */
    char **dsco;            /* -dsco NAME=VALUE (CSL) */
    char **lco;             /* -lco NAME=VALUE (CSL) */
    int overwrite;          /* -overwrite: replace an existing output */
    int quiet;              /* -q: no summary on stderr */
    GDALProgressFunc progress; /* progress callback, or NULL */
    void *progress_data;       /* its user data (the caller's) */
    fl_warp_stats *stats;      /* filled by a run when not NULL */
    char *route;            /* -route: the route datasource; NULL: none */
    char *route_layer;      /* -route_layer: its layer (or a source's layer) */
    char *route_where;      /* -route_where: attribute filter on the route */
    fl_length w_old, w_new; /* -width: full symbol widths W0, W1 */
    double scale;           /* -scale: map scale denominator; 0: none */
    int has_damping;        /* -damping given */
    fl_length damping;      /* -damping: damping length (default W1) */
    fl_cli_point *points;   /* -focus_point, in order given */
    size_t n_points;
    fl_cli_line *lines;     /* -focus_line, in order given */
    size_t n_lines;
    char *foci;             /* -foci: datasource of free foci; NULL: none */
    char *work_srs;         /* -work_srs; NULL: AUTO */
    char *s_srs;            /* -s_srs: CRS of sources that have none (or all) */
    char *t_srs;            /* -t_srs: output CRS; NULL: each source's own */
    char *coord_srs;        /* -coord_srs: CRS of -frame and foci coordinates */
    int has_frame;          /* -frame given */
    double frame[4];        /* -frame xmin ymin xmax ymax */
    int densify_none;       /* -densify NONE */
    int has_densify;        /* -densify <tolerance> given */
    fl_length densify;      /* densify tolerance */
    int has_grid;           /* -grid given */
    fl_length grid;         /* -grid spacing */
    int blend;              /* -blend: an fl_blend */
    int separate_legs;      /* -legs: an fl_legs (-separate_legs, -keep_legs);
                             * -1 unset: auto with the flow blend */
    int roundabouts;        /* -roundabouts enlarge or auto (2, the default) | keep (1) |
                             * none (0) */
    int zoom_turns;         /* -turns zoom 1 | none 0; -1 unset: on with
                             * the flow blend */
    char *report;           /* -report: the quality report's JSON file */
    int conflicts;          /* -conflicts: layers conflicts and folds */
    int corridor;           /* -corridor: layer corridor */
};

/* The default widths, damping and tolerance, in metres on the ground. */
#define FL_DEFAULT_W_OLD_M 8.0
#define FL_DEFAULT_W_NEW_M 40.0
#define FL_DEFAULT_DENSIFY_M 0.1

/* options.c: a length in working units, given the metres per working unit. */
double fl_length_resolve(const fl_length *len, double scale,
                         double metres_per_unit);

#endif /* FL_OGR_INTERNAL_H */
