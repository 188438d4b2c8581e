/*
 * test_view.c: the C core of the OGR driver (focusline_view.h), run under
 * the sanitizers too: descriptions parsed, layers read warped, broken
 * descriptions rejected with a message.
 *
 * Usage: test_view <testdata/town.gpkg> <scratch dir>
 */
#include "fl_test.h"

#include "focusline_view.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <cpl_vsi.h>

#include <stdio.h>

typedef struct paths {
    const char *town;
    const char *scratch;
} paths;

static const char *write_description(const paths *p, const char *name, const char *body)
{
    const char *path = CPLFormFilename(p->scratch, name, "flmap");
    VSILFILE *fp = VSIFOpenL(path, "wb");
    assert_non_null(fp);
    VSIFPrintfL(fp, "<?xml version=\"1.0\"?>\n<!-- test -->\n<FocusLineDataSource>%s"
                    "</FocusLineDataSource>\n",
                body);
    VSIFCloseL(fp);
    return path;
}

static void test_identify_is_strict(void **state)
{
    (void)state;
    const char good[] = "<?xml version=\"1.0\"?>\n<!-- x -->\n<FocusLineDataSource>";
    const char other[] = "<OGRVRTDataSource><FocusLineDataSource>";
    const char prefix[] = "<FocusLineDataSourceX>";
    assert_true(fl_view_identify("a.flmap", good, (int)strlen(good)));
    assert_false(fl_view_identify("a.vrt", other, (int)strlen(other)));
    assert_false(fl_view_identify("a.xml", prefix, (int)strlen(prefix)));
    assert_false(fl_view_identify("a.xml", NULL, 0));
    assert_true(fl_view_identify("FOCUSLINE:-route_layer r x.gpkg", NULL, 0));
    /* a comment that never closes within the header */
    const char open_comment[] = "<!-- <FocusLineDataSource>";
    assert_false(fl_view_identify("a.xml", open_comment, (int)strlen(open_comment)));
}

static void test_a_description_reads_warped_layers(void **state)
{
    const paths *p = *state;
    char *body = CPLStrdup(CPLSPrintf("<Source>%s</Source><Route layer=\"route\"/>"
                                      "<Width old=\"8m\" new=\"40m\"/><Grid>100</Grid>",
                                      p->town));
    char *path = CPLStrdup(write_description(p, "town", body));
    fl_view *v = fl_view_open(path);
    assert_non_null(v);
    /* 6 source layers, focus_lines, grid */
    assert_int_equal(fl_view_layer_count(v), 8);
    fl_view_layer *pois = fl_view_layer_at(v, 1);
    assert_string_equal(fl_view_layer_name(pois), "pois");
    assert_int_equal(fl_view_layer_feature_count(pois, TRUE), 40);
    int n = 0, with_geometry = 0;
    OGRFeatureH f;
    while ((f = fl_view_layer_next(pois))) {
        n++;
        with_geometry += OGR_F_GetGeometryRef(f) != NULL;
        OGR_F_Destroy(f);
    }
    assert_int_equal(n, 40);
    assert_int_equal(with_geometry, 40);
    /* reset, filter by attribute (pushed to the source), fetch by FID */
    assert_int_equal(fl_view_layer_set_attribute_filter(pois, "kind = 'bus_stop'"), OGRERR_NONE);
    fl_view_layer_reset(pois);
    n = 0;
    while ((f = fl_view_layer_next(pois))) {
        assert_string_equal(OGR_F_GetFieldAsString(f, OGR_F_GetFieldIndex(f, "kind")),
                            "bus_stop");
        n++;
        OGR_F_Destroy(f);
    }
    assert_int_equal(n, 9);
    fl_view_layer_set_attribute_filter(pois, NULL);
    assert_true(fl_view_layer_random_read(pois));
    f = fl_view_layer_get(pois, 7);
    assert_non_null(f);
    assert_int_equal(OGR_F_GetFID(f), 7);
    OGR_F_Destroy(f);
    /* the display layers */
    assert_string_equal(fl_view_layer_name(fl_view_layer_at(v, 6)), "focus_lines");
    assert_int_equal(fl_view_layer_feature_count(fl_view_layer_at(v, 6), TRUE), 16);
    assert_string_equal(fl_view_layer_name(fl_view_layer_at(v, 7)), "grid");
    assert_null(fl_view_layer_at(v, 8));
    fl_view_close(v);
    fl_view_close(NULL);
    CPLFree(body);
    CPLFree(path);
}

static void test_broken_descriptions_are_rejected(void **state)
{
    const paths *p = *state;
    const struct {
        const char *body;
        const char *message;
    } cases[] = {
        {"<Route layer=\"route\"/>", "no <Source>"},
        {"<Source>SRC</Source><Route layer=\"route\"/><Colour/>", "unknown element <Colour>"},
        {"<Source>SRC</Source><Route layer=\"route\"/><Width old=\"8\"/>",
         "needs the attribute 'new'"},
        {"<Source>SRC</Source><Route layer=\"route\"/><Width old=\"8\" new=\"x\"/>",
         "-width: 'x' is not a length"},
        {"<Source>SRC</Source><Route/>", "<Route> needs a datasource, a layer attribute"},
        {"<Source>SRC</Source><Route layer=\"route\"/><Grid>1<Deep/></Grid>",
         "<Grid> holds no element <Deep>"},
        {"<Source>/nonexistent.gpkg</Source><Route layer=\"route\"/>", "cannot open source"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char *body = CPLStrdup(cases[i].body);
        char *src = strstr(body, "SRC");
        char *full = src ? CPLStrdup(CPLSPrintf("%.*s%s%s", (int)(src - body), body, p->town,
                                                src + 3))
                         : CPLStrdup(body);
        char *path = CPLStrdup(write_description(p, "broken", full));
        CPLPushErrorHandler(CPLQuietErrorHandler);
        fl_view *v = fl_view_open(path);
        CPLPopErrorHandler();
        if (v || !strstr(CPLGetLastErrorMsg(), cases[i].message)) {
            print_error("%s: %s, message \"%s\", want \"%s\"\n", full,
                        v ? "opened" : "refused", CPLGetLastErrorMsg(), cases[i].message);
            fl_view_close(v);
            fail();
        }
        CPLFree(body);
        CPLFree(full);
        CPLFree(path);
    }
    CPLPushErrorHandler(CPLQuietErrorHandler);
    assert_null(fl_view_open("FOCUSLINE:"));
    assert_null(fl_view_open("/nonexistent/x.flmap"));
    CPLPopErrorHandler();
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: %s town.gpkg scratch-dir\n", argv[0]);
        return 1;
    }
    GDALAllRegister();
    paths p = {argv[1], argv[2]};
    VSIMkdir(p.scratch, 0755);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_identify_is_strict),
        cmocka_unit_test_prestate(test_a_description_reads_warped_layers, &p),
        cmocka_unit_test_prestate(test_broken_descriptions_are_rejected, &p),
    };
    const int failed = cmocka_run_group_tests(tests, NULL, NULL);
    GDALDestroyDriverManager();
    return failed;
}
