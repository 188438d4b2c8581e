/*
 * ogrfocusline: the command line over fl_warp_dataset, in the manner of
 * ogr2ogr: general options, open the sources, call, close.
 */
#include "focusline_ogr.h"
#include "stop_signals.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <gdal.h>

#include <signal.h>
#include <stdio.h>
#include <string.h>

static void usage(FILE *fp)
{
    fputs(
        "Usage: ogrfocusline [--help] [--help-general] [--version]\n"
        "    [-f <format>] [-dsco <NAME=VALUE>]... [-lco <NAME=VALUE>]... [-overwrite]\n"
        "    [-oo <NAME=VALUE>]... [-progress] [-q]\n"
        "    [-route <datasource>] [-route_layer <name>] [-route_where <expression>]\n"
        "    [-width <old> <new>] [-scale <denominator>] [-damping <length>]\n"
        "    [-focus_point <x> <y> <r_old> <r_new>]...\n"
        "    [-focus_line <x1> <y1> <x2> <y2> <w_old> <w_new>]...\n"
        "    [-foci <datasource>]\n"
        "    [-work_srs <srs_def>|AUTO] [-s_srs <srs_def>] [-t_srs <srs_def>]\n"
        "    [-frame <xmin> <ymin> <xmax> <ymax>] [-coord_srs <srs_def>]\n"
        "    [-densify <tolerance>|NONE] [-blend flow|paper] [-legs auto|separate|keep]\n"
        "    [-roundabouts enlarge|keep|none] [-turns zoom|none]\n"
        "    [-grid <spacing>]\n"
        "    [-report <file.json>] [-conflicts] [-corridor]\n"
        "    <dst_datasource> <src_datasource> [<src_datasource>]...\n"
        "\n"
        "Warps every layer of the sources along a route with the Focus Line\n"
        "distortion (widening the route from the old to the new width) and writes\n"
        "them to a new dataset. Lengths: plain numbers are working CRS units, 'm'\n"
        "ground metres, 'cm' and 'mm' paper units (with -scale).\n"
        "See the manual page ogrfocusline(1).\n",
        fp);
}

/* --config and --debug act before the drivers are registered. */
static void early_config(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        if (EQUAL(argv[i], "--config") && i + 2 < argc) {
            CPLSetConfigOption(argv[i + 1], argv[i + 2]);
            i += 2;
        } else if (EQUAL(argv[i], "--debug") && i + 1 < argc) {
            CPLSetConfigOption("CPL_DEBUG", argv[i + 1]);
            i++;
        }
    }
}

/* The plural ending of a count's noun: "" for 1. */
static const char *plural(long long n)
{
    return n == 1 ? "" : "s";
}

static void print_summary(const fl_warp_stats *s, const char *dest)
{
    fprintf(stderr,
            "ogrfocusline: wrote %s: %d layers, %lld features, %lld vertices in, %lld "
            "out\n"
            "  working CRS %s, frame %.3f %.3f %.3f %.3f\n"
            "  foci: %zu route segments (W0 %g, W1 %g, damping %g), %zu free focus "
            "lines, %zu focus points; densify %s\n",
            dest, s->n_layers, s->n_features, s->n_vertices_in, s->n_vertices_out,
            s->work_srs, s->frame[0], s->frame[1], s->frame[2], s->frame[3],
            s->n_route_segments, s->w_old, s->w_new, s->damping, s->n_free_lines,
            s->n_focus_points, s->densify > 0.0 ? CPLSPrintf("%g", s->densify) : "NONE");
    if (s->n_leg_runs)
        fprintf(stderr, "  close legs: %zu of %zu runs moved apart (%zu of %zu pieces%s)%s\n",
                s->n_leg_runs_moved, s->n_leg_runs, s->n_leg_pieces_moved, s->n_leg_pieces,
                s->n_leg_pieces_sheared
                    ? CPLSPrintf(", %zu of them sheared", s->n_leg_pieces_sheared)
                    : "",
                s->n_leg_pieces_moved < s->n_leg_pieces
                    ? "; moving the others folds the map, -legs separate moves them all"
                    : "");
    if (s->n_acute_turns)
        fprintf(stderr, "  acute turns: %zu of %zu zoomed (%zu of them by half)%s\n",
                s->n_turns_zoomed, s->n_acute_turns, s->n_turns_zoomed_half,
                s->n_turns_zoomed < s->n_acute_turns
                    ? "; the others are left to the flow (their zoom would bend the route, "
                      "pass an arm's end, reach the frame's border or meet another zoom)"
                    : "");
    if (s->n_rings_island && s->blend == FL_BLEND_FLOW)
        fprintf(stderr,
                "  roundabouts: %zu kept round, %zu with something on the island, %zu of "
                "them enlarged%s%s\n",
                s->n_rings, s->n_rings_island, s->n_rings_enlarged,
                s->n_rings_together
                    ? CPLSPrintf(" (%zu together, nested about one centre)", s->n_rings_together)
                    : "",
                s->n_rings_enlarged < s->n_rings_island
                    ? "; the others keep their size (their enlargement would push the route "
                      "sideways or reach the frame's border)"
                    : "");
    if (s->has_report) {
        fprintf(stderr,
                "  quality: %lld corridor intrusion%s (%.1f %% of the samples between "
                "W0/2 and W1/2 moved out), %lld folded grid cell%s (%lld of W0/8 near the "
                "route), %lld new crossing%s, %lld polygon%s made invalid\n",
                s->n_intrusions, plural(s->n_intrusions), 100.0 * s->moved_out_share,
                s->n_folds, plural(s->n_folds), s->n_fine_folds, s->n_new_crossings,
                plural(s->n_new_crossings), s->n_made_invalid, plural(s->n_made_invalid));
        if (s->n_intrusions)
            fprintf(stderr,
                    "  of the intrusions, %lld did not move (no room to push them, as between "
                    "route legs closer than W1) and %lld moved too little\n",
                    s->n_intrusions_not_moved, s->n_intrusions - s->n_intrusions_not_moved);
        if (s->n_new_crossings_close || s->n_made_invalid_close)
            fprintf(stderr,
                    "  of these, %lld crossings and %lld invalid polygons come from parts "
                    "closer than the densify tolerance (%g) before: a smaller -densify "
                    "keeps them apart\n",
                    s->n_new_crossings_close, s->n_made_invalid_close, s->densify);
        if (s->n_folds || s->n_fine_folds)
            fprintf(stderr,
                    "  folded cells that fold on their 4 x 4 sub-cells too: %lld of %lld "
                    "(W0/2), %lld of %lld (W0/8); the others lie where the map bends "
                    "strongly but stays one-to-one at a quarter of their size\n",
                    s->n_folds_confirmed, s->n_folds, s->n_fine_folds_confirmed,
                    s->n_fine_folds);
    }
    if (s->n_invalid || s->n_non_finite)
        fprintf(stderr, "  %lld invalid source polygons, %lld non-finite vertices\n",
                s->n_invalid, s->n_non_finite);
}

/* GDAL's messages as usual, but for the library's "interrupted by the
 * progress callback" after a signal stopped the run: main says why. */
static void CPL_STDCALL after_signal_quiet(CPLErr cls, CPLErrorNum no, const char *msg)
{
    if (!(no == CPLE_UserInterrupt && fl_stop_signals_received(CPLGetErrorHandlerUserData())))
        CPLDefaultErrorHandler(cls, no, msg);
}

int main(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        if (EQUAL(argv[i], "--version")) {
            printf("ogrfocusline %s, %s\n", fl_version(), GDALVersionInfo("--version"));
            return 0;
        }
        if (EQUAL(argv[i], "--help") || EQUAL(argv[i], "-h")) {
            usage(stdout);
            return 0;
        }
    }
    /* before any other thread starts: they all leave the signals to it */
    fl_stop_signals *stop = fl_stop_signals_new();
    early_config(argc, argv);
    GDALAllRegister();
    argc = GDALGeneralCmdLineProcessor(argc, &argv, GDAL_OF_VECTOR);
    if (argc < 1) {
        GDALDestroyDriverManager();
        fl_stop_signals_free(stop);
        return argc == 0 ? 0 : 1;
    }

    fl_warp_options_for_binary bin;
    memset(&bin, 0, sizeof bin);
    fl_warp_options *opts = fl_warp_options_new(argv + 1, &bin);
    if (!opts) {
        fprintf(stderr, "Use ogrfocusline --help for the usage.\n");
        fl_warp_options_for_binary_clear(&bin);
        CSLDestroy(argv);
        GDALDestroyDriverManager();
        fl_stop_signals_free(stop);
        return 1;
    }
    fl_warp_stats stats;
    memset(&stats, 0, sizeof stats);
    fl_warp_options_set_stats(opts, &stats);
    /* progress goes to stdout: not when the dataset goes there too; a
     * signal stops the run through the progress callback */
    const int show = bin.progress && !bin.quiet && !STARTS_WITH_CI(bin.dest, "/vsistdout");
    if (stop) {
        fl_stop_signals_set_progress(stop, show ? GDALTermProgress : NULL, NULL);
        fl_warp_options_set_progress(opts, fl_stop_signals_progress, stop);
    } else if (show) {
        fl_warp_options_set_progress(opts, GDALTermProgress, NULL);
    }

    const int n_src = CSLCount(bin.sources);
    GDALDatasetH *src = CPLCalloc((size_t)n_src, sizeof *src);
    int status = 0;
    for (int i = 0; i < n_src && status == 0; i++) {
        src[i] = GDALOpenEx(bin.sources[i], GDAL_OF_VECTOR | GDAL_OF_VERBOSE_ERROR, NULL,
                            (const char *const *)bin.open_options, NULL);
        if (!src[i]) {
            fprintf(stderr, "ogrfocusline: cannot open source '%s'\n", bin.sources[i]);
            status = 1;
        }
    }
    int written = 0; /* the output complete: a signal came too late to stop it */
    if (status == 0 && fl_stop_signals_received(stop))
        status = 1; /* before the run: nothing to stop */
    if (status == 0) {
        int usage_error = 0;
        if (stop)
            CPLPushErrorHandlerEx(after_signal_quiet, stop);
        GDALDatasetH out = fl_warp_dataset(bin.dest, NULL, n_src, src, opts, &usage_error);
        if (stop)
            CPLPopErrorHandler();
        if (!out) {
            status = 1;
            if (usage_error)
                fprintf(stderr, "Use ogrfocusline --help for the usage.\n");
        } else {
            CPLErrorReset();
            GDALClose(out);
            if (CPLGetLastErrorType() == CE_Failure)
                status = 1;
            else if (!bin.quiet)
                print_summary(&stats, bin.dest);
            written = status == 0;
        }
    }
    for (int i = 0; i < n_src; i++)
        if (src[i])
            GDALClose(src[i]);
    CPLFree(src);
    fl_warp_options_free(opts);
    fl_warp_options_for_binary_clear(&bin);
    CSLDestroy(argv);
    GDALDestroyDriverManager();
    const int sig = fl_stop_signals_received(stop);
    fl_stop_signals_free(stop);
    if (sig) {
        fprintf(stderr, "ogrfocusline: stopped by signal %d (%s)%s\n", sig,
                sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP",
                written ? " after the output was written" : "; the output was not written");
        /* ended by the signal, cleaned up: a shell running a loop of
         * ogrfocusline sees that and stops too */
        signal(sig, SIG_DFL);
        raise(sig);
        return 128 + sig;
    }
    return status;
}
