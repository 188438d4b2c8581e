/*
 * focusline_ogr.h: warping whole OGR datasets, in the manner of GDAL's
 * gdal_utils.h. This is the library entry point behind the ogrfocusline
 * utility, the QGIS plugin and the OGR driver: one argv parser, one meaning.
 *
 * Errors are reported the GDAL way: functions return NULL (or a non-zero
 * status) and emit a CPLError, so CPLGetLastErrorMsg() tells the message.
 * While it runs, fl_warp_dataset captures the errors of the GDAL calls it
 * makes with a thread-local handler (CPLPushErrorHandlerEx) and re-emits
 * one clear message; it never installs a global handler and changes no
 * configuration option.
 */
#ifndef FOCUSLINE_OGR_H
#define FOCUSLINE_OGR_H

#include "focusline.h"

#include <gdal.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Options of a run, built from an argv list (opaque). */
typedef struct fl_warp_options fl_warp_options;

/**
 * What only a program needs besides the options: filled by
 * fl_warp_options_new when the caller passes it (as ogrfocusline does), so
 * that positional arguments and -q, -progress, -oo are accepted. Release
 * its content with fl_warp_options_for_binary_clear.
 */
typedef struct fl_warp_options_for_binary {
    char *dest;          /* destination datasource name */
    char **sources;      /* source datasource names (CSL list) */
    char **open_options; /* -oo NAME=VALUE for the sources (CSL list) */
    int quiet;           /* -q: no summary on stderr */
    int progress;        /* -progress: GDALTermProgress on stdout */
} fl_warp_options_for_binary;

/** Frees the strings of *for_binary and zeroes it. Accepts NULL. */
FL_API void fl_warp_options_for_binary_clear(
    fl_warp_options_for_binary *for_binary);

/**
 * Parses argv (a NULL-terminated list, without the program name; the
 * caller keeps ownership) into options. Options are single-dash and
 * case-insensitive, as in ogr2ogr; see docs/ogrfocusline.rst. With
 * for_binary NULL, positional arguments are an error (the caller passes
 * opened datasets to fl_warp_dataset). Returns NULL after a CPLError naming
 * the bad option. Release the result with fl_warp_options_free.
 */
FL_API fl_warp_options *
fl_warp_options_new(char **argv, fl_warp_options_for_binary *for_binary);

/** Releases options. Accepts NULL. */
FL_API void fl_warp_options_free(fl_warp_options *options);

/**
 * Sets the progress callback (GDALProgressFunc returns FALSE to cancel).
 * progress_data stays the caller's.
 */
FL_API void fl_warp_options_set_progress(fl_warp_options *options,
                                         GDALProgressFunc progress,
                                         void *progress_data);

/** What a run did, for a summary. Filled by fl_warp_dataset. */
typedef struct fl_warp_stats {
    int n_layers;               /* output layers written (all kinds) */
    long long n_features;       /* features written from the sources */
    long long n_vertices_in;    /* vertices read */
    long long n_vertices_out;   /* vertices written (densified) */
    long long n_invalid;        /* source polygons that were invalid */
    long long n_non_finite;     /* vertices left alone for NaN or inf */
    size_t n_route_segments;    /* route focus lines */
    size_t n_free_lines;        /* free focus lines */
    size_t n_focus_points;      /* focus points */
    double frame[4];            /* the frame used, working CRS */
    double w_old, w_new, damping; /* route widths and damping, working units */
    double densify;             /* densify tolerance, working units; 0: none */
    char work_srs[512];         /* the working CRS, as a label or PROJ string */
    /* the quality report (-report, -conflicts, -corridor); docs/quality.md */
    int has_report;             /* the measures below were made */
    long long n_intrusions;     /* corridor intrusions */
    double moved_out_share;     /* of samples between w0 and w1, share moved out */
    long long n_folds;          /* folded grid cells */
    long long n_new_crossings;  /* pairs of lines crossing only after */
    long long n_new_crossings_close; /* of them, pairs that were closer
                                 * than the densify tolerance before */
    long long n_made_invalid;   /* polygons valid before, invalid after */
    long long n_made_invalid_close; /* of them, polygons whose minimum
                                 * clearance was below the tolerance */
    int blend;                  /* the fl_blend of the model (-blend) */
    long long n_fine_folds;     /* folded cells of the fine grid (W0/8,
                                 * near the route) */
    size_t n_leg_runs;          /* runs of close route legs found (flow) */
    size_t n_leg_runs_moved;    /* of them, moved apart in whole or in
                                 * part (-legs) */
    long long n_folds_confirmed; /* of the folded grid cells, those whose
                                 * 4 x 4 sub-cells fold too */
    long long n_fine_folds_confirmed; /* the same for the fine grid's */
    size_t n_leg_pieces;        /* the runs' pieces (fl_model_legs_pieces) */
    size_t n_leg_pieces_moved;  /* of them, moved apart */
    long long n_intrusions_not_moved; /* of the corridor intrusions, those
                                 * that moved by less than 1 % of
                                 * (W1 - W0) / 2: no room to push them */
    size_t n_acute_turns;       /* acute turns of the route found
                                 * (fl_model_turns_stats) */
    size_t n_turns_zoomed;      /* of them, zoomed about their apex */
    size_t n_turns_zoomed_half; /* of those, by the half zoom */
    size_t n_leg_pieces_sheared; /* of the pieces moved apart, those
                                 * sheared (fl_model_legs_sheared) */
    size_t n_rings;             /* roundabouts on the route kept round
                                 * (fl_model_round_ring_count) */
    size_t n_rings_island;      /* of them, with something on the island
                                 * (fl_model_roundabout_count) */
    size_t n_rings_enlarged;    /* of those, enlarged about their centre
                                 * (fl_model_roundabouts_stats) */
    size_t n_rings_together;    /* of those, enlarged together with others
                                 * nested about one centre */
} fl_warp_stats;

/**
 * Asks fl_warp_dataset to fill *stats (the caller's; NULL for none).
 */
FL_API void fl_warp_options_set_stats(fl_warp_options *options,
                                      fl_warp_stats *stats);

/**
 * Warps every layer of the n_src opened source datasets into a new dataset
 * dest. dst_ds must be NULL (appending to an existing dataset is not
 * supported). The output is written under a temporary name next to dest
 * and renamed to dest only when complete, so a failed or cancelled run
 * leaves no dataset behind, and an existing dest is replaced only with
 * -overwrite. Returns the new dataset, opened read-only, which the caller
 * closes with GDALClose (for /vsistdout/ the dataset written to, still
 * open); NULL on failure, after a CPLError. *usage_error (if not NULL) is
 * set to TRUE when the failure is a usage error (bad options). The
 * sources stay the caller's.
 */
FL_API GDALDatasetH fl_warp_dataset(const char *dest, GDALDatasetH dst_ds,
                                    int n_src, GDALDatasetH *src,
                                    const fl_warp_options *options,
                                    int *usage_error);

#ifdef __cplusplus
}
#endif

#endif /* FOCUSLINE_OGR_H */
