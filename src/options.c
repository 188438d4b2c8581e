/*
 * options.c: the argv parser shared by ogrfocusline, the QGIS plugin and
 * the driver: one set of options, one meaning (docs/ogrfocusline.rst).
 */
#include "fl_ogr_internal.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

void fl_warp_options_for_binary_clear(fl_warp_options_for_binary *b)
{
    if (!b)
        return;
    CPLFree(b->dest);
    CSLDestroy(b->sources);
    CSLDestroy(b->open_options);
    memset(b, 0, sizeof *b);
}

void fl_warp_options_free(fl_warp_options *o)
{
    if (!o)
        return;
    CPLFree(o->format);
    CSLDestroy(o->dsco);
    CSLDestroy(o->lco);
    CPLFree(o->route);
    CPLFree(o->route_layer);
    CPLFree(o->route_where);
    CPLFree(o->points);
    CPLFree(o->lines);
    CPLFree(o->foci);
    CPLFree(o->work_srs);
    CPLFree(o->s_srs);
    CPLFree(o->t_srs);
    CPLFree(o->coord_srs);
    CPLFree(o->report);
    CPLFree(o);
}

void fl_warp_options_set_progress(fl_warp_options *o, GDALProgressFunc progress,
                                  void *progress_data)
{
    if (!o)
        return;
    o->progress = progress;
    o->progress_data = progress_data;
}

void fl_warp_options_set_stats(fl_warp_options *o, fl_warp_stats *stats)
{
    if (o)
        o->stats = stats;
}

double fl_length_resolve(const fl_length *len, double scale,
                         double metres_per_unit)
{
    switch (len->unit) {
    case FL_UNIT_WORK:
        return len->value;
    case FL_UNIT_M:
        return len->value / metres_per_unit;
    case FL_UNIT_PAPER_CM:
        return len->value / 100.0 * scale / metres_per_unit;
    case FL_UNIT_PAPER_MM:
        return len->value / 1000.0 * scale / metres_per_unit;
    }
    return len->value;
}

/* A finite number, the whole text. */
static int parse_number(const char *option, const char *text, double *out)
{
    char *end = NULL;
    const double v = CPLStrtod(text, &end);
    if (end == text || *end != '\0' || !isfinite(v)) {
        CPLError(CE_Failure, CPLE_IllegalArg,
                 "%s: '%s' is not a number", option, text);
        return 0;
    }
    *out = v;
    return 1;
}

/* A number with an optional unit: none, m, cm or mm. */
static int parse_length(const char *option, const char *text, fl_length *out)
{
    char *end = NULL;
    const double v = CPLStrtod(text, &end);
    if (end == text || !isfinite(v)) {
        CPLError(CE_Failure, CPLE_IllegalArg,
                 "%s: '%s' is not a length (a number, optionally followed "
                 "by m, cm or mm)",
                 option, text);
        return 0;
    }
    out->value = v;
    if (*end == '\0')
        out->unit = FL_UNIT_WORK;
    else if (EQUAL(end, "m"))
        out->unit = FL_UNIT_M;
    else if (EQUAL(end, "cm"))
        out->unit = FL_UNIT_PAPER_CM;
    else if (EQUAL(end, "mm"))
        out->unit = FL_UNIT_PAPER_MM;
    else {
        CPLError(CE_Failure, CPLE_IllegalArg,
                 "%s: unknown unit '%s' in '%s' (use m for ground metres, cm "
                 "or mm on paper with -scale, or no unit for working CRS "
                 "units)",
                 option, end, text);
        return 0;
    }
    return 1;
}

static int is_paper(const fl_length *len)
{
    return len->unit == FL_UNIT_PAPER_CM || len->unit == FL_UNIT_PAPER_MM;
}

/* Replaces *slot with a copy of value. */
static void set_string(char **slot, const char *value)
{
    CPLFree(*slot);
    *slot = CPLStrdup(value);
}

/* Number of arguments each option takes (-1: not an option we know). */
static int option_arity(const char *arg)
{
    static const struct {
        const char *name;
        int n;
    } table[] = {
        {"-f", 1},          {"-of", 1},          {"-dsco", 1},
        {"-lco", 1},        {"-oo", 1},          {"-overwrite", 0},
        {"-progress", 0},   {"-q", 0},           {"-quiet", 0},
        {"-route", 1},      {"-route_layer", 1}, {"-route_where", 1},
        {"-width", 2},      {"-scale", 1},       {"-damping", 1},
        {"-focus_point", 4}, {"-focus_line", 6}, {"-foci", 1},
        {"-work_srs", 1},   {"-s_srs", 1},       {"-t_srs", 1},
        {"-frame", 4},      {"-coord_srs", 1},   {"-densify", 1},
        {"-blend", 1},      {"-grid", 1},        {"-report", 1},
        {"-conflicts", 0},  {"-corridor", 0},    {"-separate_legs", 0},
        {"-keep_legs", 0},  {"-roundabouts", 1}, {"-turns", 1},
        {"-legs", 1},
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (EQUAL(arg, table[i].name))
            return table[i].n;
    return -1;
}

/* Applies one option with its arguments a[0..]. Returns 0 after a CPLError. */
static int apply(fl_warp_options *o, fl_warp_options_for_binary *b,
                 const char *opt, char **a)
{
    if (EQUAL(opt, "-f") || EQUAL(opt, "-of"))
        set_string(&o->format, a[0]);
    else if (EQUAL(opt, "-dsco"))
        o->dsco = CSLAddString(o->dsco, a[0]);
    else if (EQUAL(opt, "-lco"))
        o->lco = CSLAddString(o->lco, a[0]);
    else if (EQUAL(opt, "-oo")) {
        if (!b) {
            CPLError(CE_Failure, CPLE_IllegalArg,
                     "-oo is only accepted by the program; open the sources "
                     "with their open options yourself");
            return 0;
        }
        b->open_options = CSLAddString(b->open_options, a[0]);
    } else if (EQUAL(opt, "-overwrite"))
        o->overwrite = 1;
    else if (EQUAL(opt, "-progress")) {
        if (b)
            b->progress = 1;
    } else if (EQUAL(opt, "-q") || EQUAL(opt, "-quiet")) {
        o->quiet = 1;
        if (b)
            b->quiet = 1;
    } else if (EQUAL(opt, "-route"))
        set_string(&o->route, a[0]);
    else if (EQUAL(opt, "-route_layer"))
        set_string(&o->route_layer, a[0]);
    else if (EQUAL(opt, "-route_where"))
        set_string(&o->route_where, a[0]);
    else if (EQUAL(opt, "-width"))
        return parse_length("-width", a[0], &o->w_old) &&
               parse_length("-width", a[1], &o->w_new);
    else if (EQUAL(opt, "-scale")) {
        if (!parse_number("-scale", a[0], &o->scale))
            return 0;
        if (!(o->scale > 0.0)) {
            CPLError(CE_Failure, CPLE_IllegalArg,
                     "-scale: the scale denominator must be > 0, got %s", a[0]);
            return 0;
        }
    } else if (EQUAL(opt, "-damping")) {
        o->has_damping = 1;
        return parse_length("-damping", a[0], &o->damping);
    } else if (EQUAL(opt, "-focus_point")) {
        fl_cli_point p;
        if (!parse_number("-focus_point x", a[0], &p.x) ||
            !parse_number("-focus_point y", a[1], &p.y) ||
            !parse_length("-focus_point r_old", a[2], &p.r_old) ||
            !parse_length("-focus_point r_new", a[3], &p.r_new))
            return 0;
        o->points = CPLRealloc(o->points, (o->n_points + 1) * sizeof *o->points);
        o->points[o->n_points++] = p;
    } else if (EQUAL(opt, "-focus_line")) {
        fl_cli_line l;
        if (!parse_number("-focus_line x1", a[0], &l.x1) ||
            !parse_number("-focus_line y1", a[1], &l.y1) ||
            !parse_number("-focus_line x2", a[2], &l.x2) ||
            !parse_number("-focus_line y2", a[3], &l.y2) ||
            !parse_length("-focus_line w_old", a[4], &l.w_old) ||
            !parse_length("-focus_line w_new", a[5], &l.w_new))
            return 0;
        o->lines = CPLRealloc(o->lines, (o->n_lines + 1) * sizeof *o->lines);
        o->lines[o->n_lines++] = l;
    } else if (EQUAL(opt, "-foci"))
        set_string(&o->foci, a[0]);
    else if (EQUAL(opt, "-work_srs")) {
        CPLFree(o->work_srs);
        o->work_srs = EQUAL(a[0], "AUTO") ? NULL : CPLStrdup(a[0]);
    } else if (EQUAL(opt, "-s_srs"))
        set_string(&o->s_srs, a[0]);
    else if (EQUAL(opt, "-t_srs"))
        set_string(&o->t_srs, a[0]);
    else if (EQUAL(opt, "-coord_srs"))
        set_string(&o->coord_srs, a[0]);
    else if (EQUAL(opt, "-frame")) {
        for (int i = 0; i < 4; i++)
            if (!parse_number("-frame", a[i], &o->frame[i]))
                return 0;
        if (!(o->frame[0] < o->frame[2]) || !(o->frame[1] < o->frame[3])) {
            CPLError(CE_Failure, CPLE_IllegalArg,
                     "-frame %s %s %s %s: empty or inverted, need xmin < xmax "
                     "and ymin < ymax",
                     a[0], a[1], a[2], a[3]);
            return 0;
        }
        o->has_frame = 1;
    } else if (EQUAL(opt, "-densify")) {
        o->densify_none = EQUAL(a[0], "NONE");
        o->has_densify = !o->densify_none;
        if (o->has_densify) {
            if (!parse_length("-densify", a[0], &o->densify))
                return 0;
            if (!(o->densify.value > 0.0)) {
                CPLError(CE_Failure, CPLE_IllegalArg,
                         "-densify: the tolerance must be > 0 (or NONE), got %s",
                         a[0]);
                return 0;
            }
        }
    } else if (EQUAL(opt, "-blend")) {
        if (EQUAL(a[0], "paper")) {
            o->blend = FL_BLEND_PAPER;
        } else if (EQUAL(a[0], "flow")) {
            o->blend = FL_BLEND_FLOW;
        } else {
            CPLError(CE_Failure, CPLE_IllegalArg,
                     "-blend: unknown blend '%s' (known: flow, paper)", a[0]);
            return 0;
        }
    } else if (EQUAL(opt, "-report")) {
        set_string(&o->report, a[0]);
    } else if (EQUAL(opt, "-separate_legs")) {
        o->separate_legs = FL_LEGS_SEPARATE;
    } else if (EQUAL(opt, "-keep_legs")) {
        o->separate_legs = FL_LEGS_KEEP;
    } else if (EQUAL(opt, "-legs")) {
        if (EQUAL(a[0], "auto")) {
            o->separate_legs = FL_LEGS_AUTO;
        } else if (EQUAL(a[0], "separate")) {
            o->separate_legs = FL_LEGS_SEPARATE;
        } else if (EQUAL(a[0], "keep")) {
            o->separate_legs = FL_LEGS_KEEP;
        } else {
            CPLError(CE_Failure, CPLE_IllegalArg,
                     "-legs: unknown value '%s' (known: auto, separate, keep)", a[0]);
            return 0;
        }
    } else if (EQUAL(opt, "-roundabouts")) {
        if (EQUAL(a[0], "enlarge") || EQUAL(a[0], "auto")) {
            o->roundabouts = 2;
        } else if (EQUAL(a[0], "keep")) {
            o->roundabouts = 1;
        } else if (EQUAL(a[0], "none")) {
            o->roundabouts = 0;
        } else {
            CPLError(CE_Failure, CPLE_IllegalArg,
                     "-roundabouts: unknown value '%s' (known: enlarge, keep, none)",
                     a[0]);
            return 0;
        }
    } else if (EQUAL(opt, "-turns")) {
        if (EQUAL(a[0], "zoom")) {
            o->zoom_turns = 1;
        } else if (EQUAL(a[0], "none")) {
            o->zoom_turns = 0;
        } else {
            CPLError(CE_Failure, CPLE_IllegalArg,
                     "-turns: unknown value '%s' (known: zoom, none)", a[0]);
            return 0;
        }
    } else if (EQUAL(opt, "-conflicts")) {
        o->conflicts = 1;
    } else if (EQUAL(opt, "-corridor")) {
        o->corridor = 1;
    } else if (EQUAL(opt, "-grid")) {
        o->has_grid = 1;
        if (!parse_length("-grid", a[0], &o->grid))
            return 0;
        if (!(o->grid.value > 0.0)) {
            CPLError(CE_Failure, CPLE_IllegalArg,
                     "-grid: the spacing must be > 0, got %s", a[0]);
            return 0;
        }
    }
    return 1;
}

/* Checks that need all options: paper units need -scale. */
static int check_units(const fl_warp_options *o)
{
    const struct {
        const char *name;
        const fl_length *len;
    } all[] = {{"-width", &o->w_old}, {"-width", &o->w_new},
               {"-damping", &o->damping}, {"-densify", &o->densify},
               {"-grid", &o->grid}};
    int paper = 0;
    const char *first = NULL;
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
        if (is_paper(all[i].len)) {
            paper = 1;
            first = first ? first : all[i].name;
        }
    for (size_t i = 0; i < o->n_points; i++)
        if (is_paper(&o->points[i].r_old) || is_paper(&o->points[i].r_new)) {
            paper = 1;
            first = first ? first : "-focus_point";
        }
    for (size_t i = 0; i < o->n_lines; i++)
        if (is_paper(&o->lines[i].w_old) || is_paper(&o->lines[i].w_new)) {
            paper = 1;
            first = first ? first : "-focus_line";
        }
    if (paper && !(o->scale > 0.0)) {
        CPLError(CE_Failure, CPLE_IllegalArg,
                 "%s: paper units (cm, mm) need -scale <denominator>, e.g. "
                 "-scale 2500 -width 3mm 15mm",
                 first);
        return 0;
    }
    return 1;
}

fl_warp_options *fl_warp_options_new(char **argv,
                                     fl_warp_options_for_binary *b)
{
    fl_warp_options *o = CPLCalloc(1, sizeof *o);
    o->w_old.value = FL_DEFAULT_W_OLD_M;
    o->w_old.unit = FL_UNIT_M;
    o->w_new.value = FL_DEFAULT_W_NEW_M;
    o->w_new.unit = FL_UNIT_M;
    o->densify.value = FL_DEFAULT_DENSIFY_M;
    o->densify.unit = FL_UNIT_M;
    o->blend = FL_BLEND_FLOW;
    o->separate_legs = -1;
    o->roundabouts = 2;
    o->zoom_turns = -1;

    const int argc = CSLCount(argv);
    for (int i = 0; i < argc; i++) {
        const char *arg = argv[i];
        if (arg[0] == '-' && arg[1] != '\0') {
            const int n = option_arity(arg);
            if (n < 0) {
                CPLError(CE_Failure, CPLE_IllegalArg,
                         "Unknown option name '%s'", arg);
                goto fail;
            }
            if (i + n >= argc) {
                CPLError(CE_Failure, CPLE_IllegalArg,
                         "%s needs %d argument%s", arg, n, n == 1 ? "" : "s");
                goto fail;
            }
            if (!apply(o, b, arg, argv + i + 1))
                goto fail;
            i += n;
        } else if (b) {
            if (!b->dest)
                b->dest = CPLStrdup(arg);
            else
                b->sources = CSLAddString(b->sources, arg);
        } else {
            CPLError(CE_Failure, CPLE_IllegalArg,
                     "Unexpected argument '%s' (datasets are passed to "
                     "fl_warp_dataset, not in the options)",
                     arg);
            goto fail;
        }
    }
    if (!check_units(o))
        goto fail;
    if ((o->separate_legs == FL_LEGS_SEPARATE || o->separate_legs == FL_LEGS_AUTO) &&
        o->blend != FL_BLEND_FLOW) {
        CPLError(CE_Failure, CPLE_IllegalArg,
                 "%s: only the flow blend moves route legs (not -blend paper)",
                 o->separate_legs == FL_LEGS_AUTO ? "-legs auto" : "-separate_legs");
        goto fail;
    }
    if (o->separate_legs < 0)
        o->separate_legs = o->blend == FL_BLEND_FLOW ? FL_LEGS_AUTO : FL_LEGS_KEEP;
    if (o->zoom_turns == 1 && o->blend != FL_BLEND_FLOW) {
        CPLError(CE_Failure, CPLE_IllegalArg,
                 "-turns zoom: only the flow blend zooms acute turns "
                 "(not -blend paper)");
        goto fail;
    }
    if (o->zoom_turns < 0)
        o->zoom_turns = o->blend == FL_BLEND_FLOW;
    if (b && (!b->dest || !b->sources)) {
        CPLError(CE_Failure, CPLE_IllegalArg,
                 "%s", !b->dest ? "No destination and no source datasource "
                                  "given"
                                : "No source datasource given");
        goto fail;
    }
    return o;

fail:
    fl_warp_options_free(o);
    return NULL;
}
