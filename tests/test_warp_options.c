/*
 * test_warp_options.c: the argv parser behind ogrfocusline, the plugin and
 * the driver, and fl_warp_dataset's guarantees that a program cannot check
 * from outside: a cancelled run leaves nothing behind.
 *
 * Usage: test_warp_options <testdata/town.gpkg> <scratch dir>
 */
#include "fl_test.h"

#include "focusline_ogr.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <cpl_vsi.h>

#include <stdio.h>

typedef struct paths {
    const char *town;
    const char *scratch;
} paths;

static fl_warp_options *parse(const char *line)
{
    char **argv = CSLTokenizeString(line);
    CPLPushErrorHandler(CPLQuietErrorHandler);
    CPLErrorReset();
    fl_warp_options *o = fl_warp_options_new(argv, NULL);
    CPLPopErrorHandler();
    CSLDestroy(argv);
    return o;
}

#define ASSERT_REJECTED(line, text)                                                 \
    do {                                                                            \
        fl_warp_options *o_ = parse(line);                                          \
        if (o_ || !strstr(CPLGetLastErrorMsg(), (text))) {                          \
            print_error("options \"%s\": %s, message \"%s\", expected a rejection " \
                        "saying \"%s\"\n",                                          \
                        (line), o_ ? "accepted" : "rejected", CPLGetLastErrorMsg(), \
                        (text));                                                    \
            fl_warp_options_free(o_);                                               \
            fail();                                                                 \
        }                                                                           \
    } while (0)

static void test_options_accept_the_documented_synopsis(void **state)
{
    (void)state;
    fl_warp_options *o = parse(
        "-f GPKG -dsco A=B -lco C=D -overwrite -q -route r.gpkg -route_layer r "
        "-route_where \"name = 'x'\" -width 3mm 15mm -scale 2500 -damping 4cm "
        "-focus_point 1 2 3 4 -focus_point 5 6 7m 8m -focus_line 1 2 3 4 5 6 -foci f.gpkg "
        "-work_srs AUTO -s_srs EPSG:4326 -t_srs EPSG:3857 -frame -10 -20 30 40 "
        "-coord_srs EPSG:4326 -densify 0.5 -blend paper -grid 50");
    assert_non_null(o);
    fl_warp_options_free(o);
    /* case-insensitive, as in GDAL */
    o = parse("-ROUTE r.gpkg -Width 8 40 -DENSIFY none");
    assert_non_null(o);
    fl_warp_options_free(o);
}

static void test_options_reject_bad_values_with_a_message(void **state)
{
    (void)state;
    ASSERT_REJECTED("-bogus 1", "Unknown option name '-bogus'");
    ASSERT_REJECTED("-width 8", "-width needs 2 arguments");
    ASSERT_REJECTED("-width 8 abc", "-width: 'abc' is not a length");
    ASSERT_REJECTED("-width 8 40km", "-width: unknown unit 'km'");
    ASSERT_REJECTED("-width 3mm 15mm", "paper units (cm, mm) need -scale");
    ASSERT_REJECTED("-focus_point 1 2 3cm 4cm", "-focus_point: paper units");
    ASSERT_REJECTED("-scale 0", "-scale: the scale denominator must be > 0");
    ASSERT_REJECTED("-frame 10 0 0 10", "-frame 10 0 0 10: empty or inverted");
    ASSERT_REJECTED("-frame 0 0 10 nan", "-frame: 'nan' is not a number");
    ASSERT_REJECTED("-densify 0", "-densify: the tolerance must be > 0 (or NONE)");
    ASSERT_REJECTED("-blend smooth", "-blend: unknown blend 'smooth' (known: flow, paper)");
    ASSERT_REJECTED("-grid -5", "-grid: the spacing must be > 0");
    ASSERT_REJECTED("-oo A=B", "-oo is only accepted by the program");
    ASSERT_REJECTED("out.gpkg", "Unexpected argument 'out.gpkg'");
}

static void test_options_for_binary_take_positional_datasets(void **state)
{
    (void)state;
    char **argv = CSLTokenizeString("-q -progress -oo X=1 out.gpkg a.gpkg b.shp");
    fl_warp_options_for_binary bin;
    memset(&bin, 0, sizeof bin);
    fl_warp_options *o = fl_warp_options_new(argv, &bin);
    assert_non_null(o);
    assert_string_equal(bin.dest, "out.gpkg");
    assert_int_equal(CSLCount(bin.sources), 2);
    assert_string_equal(bin.sources[1], "b.shp");
    assert_string_equal(bin.open_options[0], "X=1");
    assert_true(bin.quiet && bin.progress);
    fl_warp_options_free(o);
    fl_warp_options_for_binary_clear(&bin);
    fl_warp_options_for_binary_clear(NULL);
    fl_warp_options_free(NULL);
    CSLDestroy(argv);
}

static int cancel_after = 0;

static int CPL_STDCALL cancelling_progress(double done, const char *msg, void *data)
{
    (void)done;
    (void)msg;
    int *calls = data;
    return ++*calls < cancel_after;
}

/* The scratch folder holds no entry whose name starts with prefix. */
static int folder_has(const char *dir, const char *prefix)
{
    char **names = VSIReadDir(dir);
    int found = 0;
    for (char **n = names; n && *n; n++)
        found |= strncmp(*n, prefix, strlen(prefix)) == 0;
    CSLDestroy(names);
    return found;
}

static void test_cancelled_run_leaves_no_output(void **state)
{
    const paths *p = *state;
    GDALAllRegister();
    VSIRmdirRecursive(p->scratch); /* an earlier run's */
    VSIMkdir(p->scratch, 0755);
    GDALDatasetH src = GDALOpenEx(p->town, GDAL_OF_VECTOR, NULL, NULL, NULL);
    assert_non_null(src);
    const char *dest = CPLFormFilename(p->scratch, "cancelled", "gpkg");
    char *dest_copy = CPLStrdup(dest);
    /* cancel at the first call (before any feature) and at the last (all
     * written, not yet committed) */
    for (int after = 1; after <= 2; after++) {
        fl_warp_options *o = parse("-route_layer route -width 8 40");
        assert_non_null(o);
        int calls = 0, usage = 0;
        cancel_after = after;
        fl_warp_options_set_progress(o, cancelling_progress, &calls);
        CPLPushErrorHandler(CPLQuietErrorHandler);
        GDALDatasetH out = fl_warp_dataset(dest_copy, NULL, 1, &src, o, &usage);
        CPLPopErrorHandler();
        assert_null(out);
        assert_int_equal(CPLGetLastErrorNo(), CPLE_UserInterrupt);
        assert_non_null(strstr(CPLGetLastErrorMsg(), "interrupted"));
        assert_false(usage);
        assert_int_equal(calls, after);
        assert_false(folder_has(p->scratch, "cancelled"));
        fl_warp_options_free(o);
    }
    /* and the same run, not cancelled, writes the output */
    fl_warp_options *o = parse("-route_layer route -width 8 40");
    fl_warp_stats stats;
    fl_warp_options_set_stats(o, &stats);
    GDALDatasetH out = fl_warp_dataset(dest_copy, NULL, 1, &src, o, NULL);
    assert_non_null(out);
    assert_int_equal(stats.n_features, 155);
    assert_int_equal(stats.n_route_segments, 16);
    GDALClose(out);
    assert_true(folder_has(p->scratch, "cancelled.gpkg"));
    assert_false(folder_has(p->scratch, "cancelled.focusline-tmp"));
    VSIUnlink(dest_copy);
    fl_warp_options_free(o);
    CPLFree(dest_copy);
    GDALClose(src);
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: %s town.gpkg scratch-dir\n", argv[0]);
        return 1;
    }
    paths p = {argv[1], argv[2]};
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_options_accept_the_documented_synopsis),
        cmocka_unit_test(test_options_reject_bad_values_with_a_message),
        cmocka_unit_test(test_options_for_binary_take_positional_datasets),
        cmocka_unit_test_prestate(test_cancelled_run_leaves_no_output, &p),
    };
    const int failed = cmocka_run_group_tests(tests, NULL, NULL);
    GDALDestroyDriverManager();
    return failed;
}
