"""The options of ogrfocusline: widths, units, damping, densify, free foci,
frames, -coord_srs, progress and cancellation."""
import ctypes
import ctypes.util
import math

import pytest
from osgeo import gdal, ogr

from conftest import (LIBRARY, PAPER, SANITIZED, epsg_of, layer_srs, SEGMENT, SEGMENT_CASES,
                      SEGMENT_FRAME, SEGMENT_WIDTH, TOWN_COUNTS, TOWN_X0, TOWN_Y0, Model,
                      all_vertices, listing, max_diff, read_features, run, run_ok, summary,
                      temporaries, town_model, transformer, vertices, write_layers,
                      write_line, write_points, xy)


def test_segment_points_move_to_the_hand_computed_positions(tmp_path, segment):
    route, pts = segment
    out = tmp_path / "out.geojson"
    _, err = run_ok("-route", route, *SEGMENT_FRAME, *SEGMENT_WIDTH, *PAPER, out, pts)
    got = xy(out)
    assert max_diff(got, list(SEGMENT_CASES.values())) < 1e-9
    s = summary(err)
    assert s["frame"] == (0.0, 0.0, 100.0, 64.0)
    assert (s["route"], s["w0"], s["w1"], s["damping"]) == (1, 32.0, 48.0, 48.0)


def test_segment_hand_values_through_gpkg_output(tmp_path, segment):
    route, pts = segment
    out = tmp_path / "out.gpkg"
    run_ok("-route", route, *SEGMENT_FRAME, *SEGMENT_WIDTH, *PAPER, out, pts)
    assert max_diff(xy(out, "pts"), list(SEGMENT_CASES.values())) < 1e-9


def test_damping_moves_points_beyond_the_end_by_the_damped_amount(tmp_path):
    route = write_line(tmp_path / "route.geojson", SEGMENT)
    # beyond B = (80, 32) by 8 (damped), by 16 = a (DMP 0) and by 17 (outside);
    # and beyond A = (20, 32) by 17
    pts = write_points(tmp_path / "pts.gpkg", [(88, 40), (96, 40), (97, 40), (3, 40)])
    out = tmp_path / "out.gpkg"
    run_ok("-route", route, *SEGMENT_FRAME, *SEGMENT_WIDTH, "-damping", "16", *PAPER, out, pts)
    got = xy(out, "pts")
    assert got[0] == pytest.approx((88.0, 40.0 + 3.0 / math.sqrt(2.0)), abs=1e-9)
    assert got[1:] == [(96.0, 40.0), (97.0, 40.0), (3.0, 40.0)]


def test_zero_damping_leaves_points_beyond_the_ends_alone(tmp_path):
    route = write_line(tmp_path / "route.geojson", SEGMENT)
    pts = write_points(tmp_path / "pts.gpkg", [(88, 40), (80.5, 40), (79.5, 40)])
    out = tmp_path / "out.gpkg"
    _, err = run_ok("-route", route, *SEGMENT_FRAME, *SEGMENT_WIDTH, "-damping", "0",
                    *PAPER, out, pts)
    got = xy(out, "pts")
    assert got[:2] == [(88.0, 40.0), (80.5, 40.0)]
    assert got[2] == pytest.approx((79.5, 46.0), abs=1e-9)  # still in the core
    assert summary(err)["damping"] == 0.0


def test_default_damping_is_the_new_width(tmp_path):
    route = write_line(tmp_path / "route.geojson", SEGMENT)
    pts = write_points(tmp_path / "pts.gpkg", [(88, 40), (12, 40)])
    out = tmp_path / "out.gpkg"
    _, err = run_ok("-route", route, *SEGMENT_FRAME, *SEGMENT_WIDTH, *PAPER, out, pts)
    assert summary(err)["damping"] == 48.0
    # a = 48: t = 8 gives DMP = 1 - (1/6)^2 (3 - 2/6) = 25/27, |sin tau| = 1/sqrt 2
    want = 6.0 * (25.0 / 27.0) / math.sqrt(2.0)
    got = xy(out, "pts")
    assert got[0] == pytest.approx((88.0, 40.0 + want), abs=1e-9)
    assert got[1] == pytest.approx((12.0, 40.0 + want), abs=1e-9)


def test_densify_none_writes_one_output_vertex_per_input_vertex(tmp_path, town):
    out = tmp_path / "out.gpkg"
    _, err = run_ok("-route_layer", "route", "-densify", "NONE", out, town)
    s = summary(err)
    assert s["vin"] == s["vout"] == 467
    assert s["densify"] == "NONE"
    src, dst = all_vertices(town), all_vertices(out)
    for name in TOWN_COUNTS:
        assert [len(v) for v in dst[name]] == [len(v) for v in src[name]], name


def test_default_densify_inserts_vertices_and_coarser_tolerance_fewer(tmp_path, town):
    _, err = run_ok("-route_layer", "route", tmp_path / "a.gpkg", town)
    fine = summary(err)
    _, err = run_ok("-route_layer", "route", "-densify", "5m", tmp_path / "b.gpkg", town)
    coarse = summary(err)
    assert fine["densify"] == "0.1"
    assert coarse["densify"] == "5"
    assert fine["vin"] == coarse["vin"] == 467
    assert fine["vout"] > coarse["vout"] > 467


def test_plain_numbers_and_metres_agree_in_a_metre_crs(tmp_path, segment):
    route, pts = segment
    a, b = tmp_path / "a.gpkg", tmp_path / "b.gpkg"
    run_ok("-route", route, *SEGMENT_FRAME, "-width", "32", "48", "-damping", "16", *PAPER,
           a, pts)
    run_ok("-route", route, *SEGMENT_FRAME, "-width", "32m", "48m", "-damping", "16m",
           *PAPER, b, pts)
    assert xy(a, "pts") == xy(b, "pts")
    assert max_diff(xy(a, "pts"), list(SEGMENT_CASES.values())) < 1e-9


US_FOOT = 1200.0 / 3937.0  # metres


def test_plain_numbers_are_working_crs_units_in_a_foot_crs(tmp_path):
    # EPSG:2263 is in US survey feet: plain numbers are feet, 'm' are metres
    x0, y0 = 1000000.0, 200000.0
    route = write_line(tmp_path / "route.gpkg", [(x0 + 20, y0 + 32), (x0 + 80, y0 + 32)],
                       srs=2263)
    pts = write_points(tmp_path / "pts.gpkg", [(x0 + p[0], y0 + p[1]) for p in SEGMENT_CASES],
                       srs=2263)
    frame = ("-frame", x0, y0, x0 + 100, y0 + 64)
    feet, metres = tmp_path / "feet.gpkg", tmp_path / "metres.gpkg"
    _, err = run_ok("-route", route, "-work_srs", "EPSG:2263", *frame, "-width", "32", "48",
                    *PAPER, feet, pts)
    assert summary(err)["w1"] == 48.0
    want = [(x0 + p[0], y0 + p[1]) for p in SEGMENT_CASES.values()]
    assert max_diff(xy(feet, "pts"), want) < 1e-6
    run_ok("-route", route, "-work_srs", "EPSG:2263", *frame, "-width",
           f"{32 * US_FOOT!r}m", f"{48 * US_FOOT!r}m", *PAPER, metres, pts)
    assert max_diff(xy(metres, "pts"), want) < 1e-6
    # and 32 m are not 32 feet
    other = tmp_path / "other.gpkg"
    run_ok("-route", route, "-work_srs", "EPSG:2263", *frame, "-width", "4m", "6m",
           *PAPER, other, pts)
    assert max_diff(xy(other, "pts"), want) > 1.0


@pytest.mark.parametrize("widths", [("32mm", "48mm", "16mm"), ("3.2cm", "4.8cm", "1.6cm")])
def test_paper_units_with_scale_equal_the_same_ground_metres(tmp_path, segment, widths):
    route, pts = segment
    a, b = tmp_path / "a.gpkg", tmp_path / "b.gpkg"
    run_ok("-route", route, *SEGMENT_FRAME, "-width", "32", "48", "-damping", "16", a, pts)
    _, err = run_ok("-route", route, *SEGMENT_FRAME, "-scale", "1000", "-width", widths[0],
                    widths[1], "-damping", widths[2], b, pts)
    s = summary(err)
    assert (s["w0"], s["w1"], s["damping"]) == (32.0, 48.0, 16.0)
    assert max_diff(xy(a, "pts"), xy(b, "pts")) < 1e-9


def test_focus_point_moves_points_radially_to_the_hand_values(tmp_path):
    pts = write_points(tmp_path / "pts.gpkg",
                       [(62.5, 50), (84.375, 50), (50, 37.5), (50, 50), (100, 50)])
    out = tmp_path / "out.gpkg"
    _, err = run_ok("-focus_point", "50", "50", "25", "37.5", "-frame", "0", "0", "100",
                    "100", out, pts)
    assert max_diff(xy(out, "pts"), [(71.875, 50), (93.75, 50), (50, 28.125), (50, 50),
                                     (100, 50)]) < 1e-9
    s = summary(err)
    assert (s["route"], s["lines"], s["points"]) == (0, 0, 1)


def test_focus_line_on_the_command_line_equals_a_route_of_the_same_segment(tmp_path,
                                                                           segment):
    route, pts = segment
    a, b = tmp_path / "a.gpkg", tmp_path / "b.gpkg"
    run_ok("-route", route, *SEGMENT_FRAME, *SEGMENT_WIDTH, "-damping", "16", *PAPER, a, pts)
    _, err = run_ok("-focus_line", "20", "32", "80", "32", "32", "48", "-damping", "16",
                    *SEGMENT_FRAME, b, pts)
    s = summary(err)
    assert (s["route"], s["lines"], s["points"]) == (0, 1, 0)
    assert xy(b, "pts") == xy(a, "pts")
    feats = read_features(b, "focus_lines")
    assert [f[1] for f in feats] == [{"kind": "line", "w_old": 32.0, "w_new": 48.0,
                                      "damping": 16.0}]


def grid_points(n=19, step=5.0):
    return [(i * step, j * step) for i in range(1, n + 1) for j in range(1, n + 1)]


def write_foci(path, with_damping):
    fields = [("w_old", ogr.OFTReal), ("w_new", ogr.OFTReal)]
    attrs = {"w_old": 4.0, "w_new": 8.0}
    if with_damping:
        fields.append(("damping", ogr.OFTReal))
        attrs["damping"] = 6.0
    return write_layers(path, [
        {"name": "points", "geom": ogr.wkbPoint,
         "fields": [("r_old", ogr.OFTReal), ("r_new", ogr.OFTReal)],
         "features": [{"wkt": "POINT (30 50)", "attrs": {"r_old": 5.0, "r_new": 9.0}},
                      {"wkt": "POINT (70 75)", "attrs": {"r_old": 3.0, "r_new": 4.0}}]},
        {"name": "lines", "geom": ogr.wkbLineString, "fields": fields,
         "features": [{"wkt": "LINESTRING (20 20, 60 20, 60 40)", "attrs": attrs}]}])


@pytest.mark.parametrize("with_damping", [True, False], ids=["damping", "no_damping"])
def test_foci_datasource_equals_the_same_foci_on_the_command_line(tmp_path, with_damping):
    pts = write_points(tmp_path / "pts.gpkg", grid_points())
    foci = write_foci(tmp_path / "foci.gpkg", with_damping)
    frame = ("-frame", "0", "0", "100", "100")
    a, b = tmp_path / "a.gpkg", tmp_path / "b.gpkg"
    _, err = run_ok("-foci", foci, *frame, *PAPER, a, pts)
    s = summary(err)
    assert (s["route"], s["lines"], s["points"]) == (0, 2, 2)
    cli = ["-focus_point", "30", "50", "5", "9", "-focus_point", "70", "75", "3", "4",
           "-focus_line", "20", "20", "60", "20", "4", "8",
           "-focus_line", "60", "20", "60", "40", "4", "8"]
    if with_damping:
        cli += ["-damping", "6"]
    run_ok(*cli, *frame, *PAPER, b, pts)
    got_a, got_b = xy(a, "pts"), xy(b, "pts")
    assert max_diff(got_a, got_b) < 1e-9
    moved = sum(p != q for p, q in zip(got_a, grid_points()))
    assert moved > 100  # the foci did act
    model = Model(0, 0, 100, 100).add_point(30, 50, 5, 9).add_point(70, 75, 3, 4)
    model.add_line([(20, 20), (60, 20), (60, 40)], 4, 8, 6 if with_damping else 8)
    assert max_diff(got_a, [model.warp(*p) for p in grid_points()]) < 1e-6
    lines = read_features(a, "focus_lines")
    assert [f[1]["damping"] for f in lines] == [6.0 if with_damping else 8.0] * 2
    assert [f[1]["kind"] for f in lines] == ["line", "line"]
    points = read_features(a, "focus_points")
    assert [(f[1]["r_old"], f[1]["r_new"]) for f in points] == [(5.0, 9.0), (3.0, 4.0)]


def test_foci_datasource_without_radius_values_is_an_error(tmp_path):
    pts = write_points(tmp_path / "pts.gpkg", grid_points(3))
    foci = write_points(tmp_path / "foci.gpkg", [(30, 50)])  # no r_old / r_new
    before = listing(tmp_path)
    rc, _, err = run("-foci", foci, "-frame", "0", "0", "100", "100",
                     tmp_path / "out.gpkg", pts)
    assert rc == 1
    assert "r_old" in err and "-foci" in err
    assert listing(tmp_path) == before


def test_foci_datasource_in_another_crs_is_reprojected(tmp_path, town):
    to_ll = transformer(25833, 4326)
    centre = (TOWN_X0 + 600, TOWN_Y0 + 600)
    centre_ll = to_ll.TransformPoint(*centre)[:2]
    foci_ll = write_layers(tmp_path / "foci.gpkg", [{
        "name": "points", "geom": ogr.wkbPoint, "srs": 4326,
        "fields": [("r_old", ogr.OFTReal), ("r_new", ogr.OFTReal)],
        "features": [{"wkt": f"POINT ({centre_ll[0]!r} {centre_ll[1]!r})",
                      "attrs": {"r_old": 30.0, "r_new": 50.0}}]}])
    back = transformer(4326, 25833).TransformPoint(*centre_ll)[:2]
    a, b = tmp_path / "a.gpkg", tmp_path / "b.gpkg"
    run_ok("-route_layer", "route", "-foci", foci_ll, a, town)
    run_ok("-route_layer", "route", "-focus_point", repr(back[0]), repr(back[1]), "30", "50",
           b, town)
    va, vb = all_vertices(a), all_vertices(b)
    for name in TOWN_COUNTS:
        for p, q in zip(va[name], vb[name]):
            assert max_diff(p, q) < 1e-6, name
    assert vertices(read_features(a, "focus_points")[0][2])[0] == \
        pytest.approx(centre, abs=1e-6)


def test_foci_that_are_neither_points_nor_lines_are_ignored_with_a_warning(tmp_path):
    pts = write_points(tmp_path / "pts.gpkg", [(50, 40)])
    foci = write_layers(tmp_path / "foci.gpkg", [{
        "name": "foci", "geom": ogr.wkbUnknown,
        "fields": [("w_old", ogr.OFTReal), ("w_new", ogr.OFTReal)],
        "features": [{"wkt": "LINESTRING (20 32, 80 32)", "attrs": {"w_old": 32, "w_new": 48}},
                     {"wkt": "POLYGON ((1 1, 2 1, 2 2, 1 1))"}]}])
    out = tmp_path / "out.gpkg"
    _, err = run_ok("-foci", foci, *SEGMENT_FRAME, out, pts)
    assert "1 features that are neither points nor lines were ignored" in err
    assert summary(err)["lines"] == 1
    assert xy(out, "pts") == [(50.0, 46.0)]


def test_coord_srs_gives_frame_and_foci_in_another_crs(tmp_path, town):
    to_ll = transformer(25833, 4326)
    frame_utm = (TOWN_X0 + 100, TOWN_Y0 + 100, TOWN_X0 + 1100, TOWN_Y0 + 900)
    frame_ll = to_ll.TransformBounds(*frame_utm, 21)
    centre_ll = to_ll.TransformPoint(TOWN_X0 + 600, TOWN_Y0 + 600)[:2]
    line_ll = [to_ll.TransformPoint(TOWN_X0 + 200, TOWN_Y0 + 200)[:2],
               to_ll.TransformPoint(TOWN_X0 + 400, TOWN_Y0 + 260)[:2]]
    # the same, in the working CRS, as GDAL transforms them
    back = transformer(4326, 25833)
    frame_work = back.TransformBounds(*frame_ll, 21)
    centre = back.TransformPoint(*centre_ll)[:2]
    line = [back.TransformPoint(*p)[:2] for p in line_ll]

    def args(frame, c, ln):
        return ["-route_layer", "route", "-frame", *map(repr, frame),
                "-focus_point", repr(c[0]), repr(c[1]), "30", "50",
                "-focus_line", repr(ln[0][0]), repr(ln[0][1]), repr(ln[1][0]),
                repr(ln[1][1]), "6", "12"]

    a, b = tmp_path / "ll.gpkg", tmp_path / "work.gpkg"
    _, err_a = run_ok(*args(frame_ll, centre_ll, line_ll), "-coord_srs", "EPSG:4326", a, town)
    _, err_b = run_ok(*args(frame_work, centre, line), b, town)
    fa, fb = summary(err_a)["frame"], summary(err_b)["frame"]
    assert fa == pytest.approx(fb, abs=1e-3)
    assert fa == pytest.approx(frame_utm, abs=1.0)
    va, vb = all_vertices(a), all_vertices(b)
    for name in list(TOWN_COUNTS) + ["focus_lines", "focus_points"]:
        assert len(va[name]) == len(vb[name]), name
        for p, q in zip(va[name], vb[name]):
            assert max_diff(p, q) < 1e-6, name
    fp = read_features(a, "focus_points")
    assert vertices(fp[0][2])[0] == pytest.approx((TOWN_X0 + 600, TOWN_Y0 + 600), abs=1e-6)


def test_default_frame_is_the_route_box_grown_by_ten_new_widths_or_half_its_side(
        tmp_path, town):
    # route box 300..800 x 310..690: half the larger side (250) < 10 W1 (400)
    _, err = run_ok("-route_layer", "route", tmp_path / "a.gpkg", town)
    assert summary(err)["frame"] == (TOWN_X0 - 100, TOWN_Y0 - 90, TOWN_X0 + 1200,
                                     TOWN_Y0 + 1090)
    # W1 = 10 m: 10 W1 = 100 < 250
    _, err = run_ok("-route_layer", "route", "-width", "4", "10", tmp_path / "b.gpkg", town)
    assert summary(err)["frame"] == (TOWN_X0 + 50, TOWN_Y0 + 60, TOWN_X0 + 1050,
                                     TOWN_Y0 + 940)


def test_default_frame_of_a_lone_focus_point(tmp_path):
    # a point has an empty box: the margin is 10 x the default W1 of 40 m
    pts = write_points(tmp_path / "pts.gpkg", [(1000 + 399, 2000), (1000 + 401, 2000),
                                               (1000 + 100, 2000)])
    out = tmp_path / "out.gpkg"
    _, err = run_ok("-focus_point", "1000", "2000", "50", "80", out, pts)
    assert summary(err)["frame"] == (600.0, 1600.0, 1400.0, 2400.0)
    got = xy(out, "pts")
    model = Model(600, 1600, 1400, 2400).add_point(1000, 2000, 50, 80)
    assert got[0][0] > 1399.0 and got[0] == pytest.approx(model.warp(1399, 2000), abs=1e-9)
    assert got[1] == (1401.0, 2000.0)  # outside the frame
    assert got[2] == pytest.approx(model.warp(1100, 2000), abs=1e-9)
    assert got[2][0] > 1100.5


def test_points_outside_the_frame_or_on_its_border_do_not_move(tmp_path):
    route = write_line(tmp_path / "route.geojson", SEGMENT)
    border = [(50, 64), (50, 0), (0, 40), (100, 40), (0, 0), (100, 64)]
    outside = [(50, 64.001), (50, 70), (-1, 40), (101, 33)]
    inside = [(50, 63.9), (99.9, 33)]
    pts = write_points(tmp_path / "pts.gpkg", border + outside + inside)
    out = tmp_path / "out.gpkg"
    run_ok("-route", route, *SEGMENT_FRAME, *SEGMENT_WIDTH, out, pts)
    got = xy(out, "pts")
    assert got[:len(border) + len(outside)] == [tuple(map(float, p)) for p in border + outside]
    assert got[-2][1] > 63.9 and got[-1][1] > 33.0


def test_route_running_out_of_the_frame_warns_and_still_runs(tmp_path):
    route = write_line(tmp_path / "route.geojson", [(20, 32), (150, 32)])
    pts = write_points(tmp_path / "pts.gpkg", [(50, 40)])
    out = tmp_path / "out.gpkg"
    _, err = run_ok("-route", route, *SEGMENT_FRAME, *SEGMENT_WIDTH, *PAPER, out, pts)
    assert "runs out of the frame" in err
    assert xy(out, "pts")[0] == pytest.approx((50.0, 46.0), abs=1e-9)


def test_route_where_selects_the_route_and_every_feature_is_still_copied(tmp_path):
    src = write_layers(tmp_path / "src.gpkg", [
        {"name": "lines", "geom": ogr.wkbLineString, "fields": [("name", ogr.OFTString)],
         "features": [{"wkt": "LINESTRING (20 32, 80 32)", "attrs": {"name": "a"}},
                      {"wkt": "LINESTRING (50 20, 50 60)", "attrs": {"name": "b"}}]},
        {"name": "pts", "geom": ogr.wkbPoint, "features": [{"wkt": "POINT (60 40)"}]}])
    out = tmp_path / "out.gpkg"
    _, err = run_ok("-route_layer", "lines", "-route_where", "name = 'a'", *SEGMENT_FRAME,
                    *SEGMENT_WIDTH, *PAPER, out, src)
    assert summary(err)["route"] == 1
    assert [f[1]["name"] for f in read_features(out, "lines")] == ["a", "b"]
    assert xy(out, "pts")[0] == pytest.approx((60.0, 46.0), abs=1e-9)


def test_open_options_reach_the_sources(tmp_path):
    csv = tmp_path / "pts.csv"
    csv.write_text("x,y,name\n50,40,a\n50,54,b\n")
    out = tmp_path / "out.gpkg"
    run_ok("-oo", "X_POSSIBLE_NAMES=x", "-oo", "Y_POSSIBLE_NAMES=y", "-s_srs", "EPSG:3857",
           "-focus_line", "20", "32", "80", "32", "32", "48", *SEGMENT_FRAME, out, csv)
    feats = read_features(out, "pts")
    assert [f[1]["name"] for f in feats] == ["a", "b"]
    assert [vertices(f[2])[0] for f in feats] == [(50.0, 46.0), (50.0, 60.0)]


def test_s_srs_gives_a_crs_to_a_shapefile_without_prj(tmp_path):
    shp = write_points(tmp_path / "pts.shp", [(50, 40), (50, 54)], srs=None)
    assert not (tmp_path / "pts.prj").exists()
    out = tmp_path / "out.gpkg"
    _, err = run_ok("-s_srs", "EPSG:3857", "-focus_line", "20", "32", "80", "32", "32", "48",
                    *SEGMENT_FRAME, out, shp)
    assert summary(err)["work"] == "EPSG:3857"
    assert epsg_of(layer_srs(out, "pts")) == 3857
    assert xy(out, "pts") == [(50.0, 46.0), (50.0, 60.0)]


def test_summary_counts_layers_features_vertices_and_foci(tmp_path, town):
    _, err = run_ok("-route_layer", "route", tmp_path / "out.gpkg", town)
    s = summary(err)
    assert s["layers"] == 7  # six source layers and focus_lines
    assert s["features"] == sum(TOWN_COUNTS.values()) == 155
    assert s["vin"] == 467
    assert (s["route"], s["lines"], s["points"]) == (16, 0, 0)
    assert (s["w0"], s["w1"], s["damping"]) == (8.0, 40.0, 40.0)
    assert s["work"] == "EPSG:25833"


def test_progress_prints_the_tens_on_stdout(tmp_path, town):
    out, err = run_ok("-progress", "-route_layer", "route", tmp_path / "out.gpkg", town)
    assert out.startswith("0...10...20...30...40...50...60...70...80...90...100 - done.")
    assert "wrote" in err


def test_quiet_prints_no_summary(tmp_path, town):
    out, err = run_ok("-q", "-route_layer", "route", tmp_path / "out.gpkg", town)
    assert out == ""
    assert "wrote" not in err and "foci:" not in err
    assert (tmp_path / "out.gpkg").is_file()


def test_quiet_also_silences_progress(tmp_path, town):
    out, _ = run_ok("-q", "-progress", "-route_layer", "route", tmp_path / "out.gpkg", town)
    assert out == ""


def test_version_and_help(tmp_path):
    rc, out, _ = run("--version")
    assert rc == 0 and out.startswith("ogrfocusline ") and "GDAL 3." in out
    rc, out, _ = run("--help")
    assert rc == 0 and out.startswith("Usage: ogrfocusline")
    for opt in ("-route_where", "-focus_line", "-coord_srs", "-densify", "-grid"):
        assert opt in out
    rc, out, _ = run("--help-general")
    assert rc == 0 and "Generic GDAL utility command options" in out


def test_help_shows_the_synopsis_of_the_manual():
    """--help and docs/ogrfocusline.rst list the same options and values."""
    import re
    from conftest import SOURCE_DIR
    rc, out, _ = run("--help")
    assert rc == 0
    usage = out.split("\n\n")[0].replace("Usage: ", "", 1)
    rst = (SOURCE_DIR / "docs" / "ogrfocusline.rst").read_text()
    block = rst.split(".. code-block::", 1)[1].split("\n\n")[1]
    assert block.strip().startswith("ogrfocusline")
    words = [re.sub(r"\s+", " ", w).strip() for w in (usage, block)]
    assert words[0] == words[1]
    assert "[-roundabouts enlarge|keep|none]" in words[0]


def test_config_option_is_accepted(tmp_path, segment):
    route, pts = segment
    out = tmp_path / "out.gpkg"
    run_ok("--config", "OGR_SQLITE_SYNCHRONOUS", "OFF", "-route", route, *SEGMENT_FRAME,
           *SEGMENT_WIDTH, *PAPER, out, pts)
    assert max_diff(xy(out, "pts"), list(SEGMENT_CASES.values())) < 1e-9


def test_town_warp_agrees_with_the_reference_model(tmp_path, town):
    out = tmp_path / "out.gpkg"
    run_ok("-route_layer", "route", "-densify", "NONE", *PAPER, out, town)
    model = town_model()
    src, dst = all_vertices(town), all_vertices(out)
    moved = 0
    for name in TOWN_COUNTS:
        for a, b in zip(src[name], dst[name]):
            want = [model.warp(*p) for p in a]
            assert max_diff(b, want) < 1e-6, name
            moved += sum(p != q for p, q in zip(a, b))
    assert moved > 150


# ---------------------------------------------------------------------------
# The library's progress callback, through ctypes
# ---------------------------------------------------------------------------

PROGRESS = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_double, ctypes.c_char_p, ctypes.c_void_p)


@pytest.fixture(name="lib")
def lib_fixture():
    if SANITIZED:
        pytest.skip("the library is built with the sanitizers: not loaded into Python")
    if not LIBRARY.is_file():
        pytest.fail(f"libfocusline not built at {LIBRARY} (set FOCUSLINE_LIBRARY)")
    lib = ctypes.CDLL(str(LIBRARY))
    lib.fl_warp_options_new.argtypes = [ctypes.POINTER(ctypes.c_char_p), ctypes.c_void_p]
    lib.fl_warp_options_new.restype = ctypes.c_void_p
    lib.fl_warp_options_free.argtypes = [ctypes.c_void_p]
    lib.fl_warp_options_free.restype = None
    lib.fl_warp_options_set_progress.argtypes = [ctypes.c_void_p, PROGRESS, ctypes.c_void_p]
    lib.fl_warp_options_set_progress.restype = None
    lib.fl_warp_dataset.argtypes = [ctypes.c_char_p, ctypes.c_void_p, ctypes.c_int,
                                    ctypes.POINTER(ctypes.c_void_p), ctypes.c_void_p,
                                    ctypes.POINTER(ctypes.c_int)]
    lib.fl_warp_dataset.restype = ctypes.c_void_p
    gdal_lib = ctypes.CDLL(ctypes.util.find_library("gdal") or "libgdal.so")
    gdal_lib.GDALClose.argtypes = [ctypes.c_void_p]
    gdal_lib.GDALClose.restype = None
    lib.gdal = gdal_lib
    return lib


def options(lib, args):
    argv = (ctypes.c_char_p * (len(args) + 1))(*[a.encode() for a in args], None)
    opts = lib.fl_warp_options_new(argv, None)
    assert opts, gdal.GetLastErrorMsg()
    return opts


def warp_with_progress(lib, args, dest, sources, answer):
    """Runs fl_warp_dataset with a callback; answer(calls) says go on (1) or
    stop (0). Returns (result handle, calls, last error number, message,
    usage error)."""
    opts = options(lib, args)
    calls = []

    def cb(pct, msg, data):
        calls.append(pct)
        return answer(calls)

    callback = PROGRESS(cb)  # kept alive until the run is over
    lib.fl_warp_options_set_progress(opts, callback, None)
    datasets = [gdal.OpenEx(str(s), gdal.OF_VECTOR) for s in sources]
    handles = (ctypes.c_void_p * len(datasets))(*[int(d.this) for d in datasets])
    usage = ctypes.c_int(-1)
    gdal.ErrorReset()
    gdal.PushErrorHandler("CPLQuietErrorHandler")
    try:
        res = lib.fl_warp_dataset(str(dest).encode(), None, len(datasets), handles, opts,
                                  ctypes.byref(usage))
        err_no, err_msg = gdal.GetLastErrorNo(), gdal.GetLastErrorMsg()
    finally:
        gdal.PopErrorHandler()
    if res:
        lib.gdal.GDALClose(res)
    lib.fl_warp_options_free(opts)
    del datasets
    return res, calls, err_no, err_msg, usage.value


def many_points(path, n=2000):
    return write_points(path, [(5 + (i % 90), 1 + (i // 90) * 2.5) for i in range(n)])


def test_cancelling_through_the_progress_callback_writes_nothing(tmp_path, lib):
    src = many_points(tmp_path / "src.gpkg")
    route = write_line(tmp_path / "route.gpkg", SEGMENT)
    before = listing(tmp_path)
    dest = tmp_path / "out.gpkg"
    args = ["-route", str(route), *SEGMENT_FRAME, *SEGMENT_WIDTH]
    res, calls, err_no, msg, usage = warp_with_progress(
        lib, args, dest, [src], lambda c: 0 if len(c) >= 3 else 1)
    assert not res
    assert len(calls) == 3 and 0.0 < calls[2] < 1.0  # stopped in the middle
    assert err_no == 9  # CPLE_UserInterrupt
    assert "interrupted by the progress callback" in msg
    assert usage == 0
    assert not dest.exists()
    assert temporaries(tmp_path) == []
    assert listing(tmp_path) == before


@pytest.mark.parametrize("args,start", [(["-grid", "5"], 0.95),
                                        (["-report", "REPORT"], 0.7)],
                         ids=["grid", "report"])
def test_a_stop_after_the_features_writes_nothing(tmp_path, lib, town, args, start):
    # the grid's lines and the report's folds and crossings come after every
    # feature; a stop there is seen within a few lines, not at the end
    report = tmp_path / "report.json"
    args = [str(report) if a == "REPORT" else a for a in args]
    before = listing(tmp_path)
    dest = tmp_path / "out.gpkg"
    res, calls, err_no, msg, _ = warp_with_progress(
        lib, ["-route_layer", "route", *args], dest, [town],
        lambda c: 0 if c[-1] > start + 0.01 else 1)
    assert not res
    assert start < calls[-1] < 1.0
    assert any(abs(c - start) < 1e-9 for c in calls)  # the features were all done
    assert err_no == 9 and "interrupted by the progress callback" in msg
    assert not dest.exists() and not report.exists()
    assert temporaries(tmp_path) == []
    assert listing(tmp_path) == before


def test_cancelling_at_the_very_start_writes_nothing(tmp_path, lib, town):
    before = listing(tmp_path)
    dest = tmp_path / "out.gpkg"
    res, calls, _, msg, _ = warp_with_progress(lib, ["-route_layer", "route"], dest, [town],
                                               lambda c: 0)
    assert not res and calls == [0.0]
    assert "interrupted" in msg
    assert listing(tmp_path) == before


def test_library_run_with_a_progress_callback_that_goes_on(tmp_path, lib):
    src = many_points(tmp_path / "src.gpkg")
    route = write_line(tmp_path / "route.gpkg", SEGMENT)
    dest = tmp_path / "out.gpkg"
    res, calls, _, _, _ = warp_with_progress(
        lib, ["-route", str(route), *SEGMENT_FRAME, *SEGMENT_WIDTH], dest, [src], lambda c: 1)
    assert res
    assert calls[0] == 0.0 and calls[-1] == 1.0 and len(calls) >= 9
    assert all(0.0 <= c <= 1.0 for c in calls)
    assert len(read_features(dest, "pts")) == 2000


def test_progress_never_goes_backwards_with_a_separate_route_datasource(tmp_path, lib):
    # two sources, then the route layer of -route (600 features) copied last
    s1 = many_points(tmp_path / "s1.gpkg", 300)
    s2 = many_points(tmp_path / "s2.gpkg", 300)
    route = write_layers(tmp_path / "route.gpkg", [{
        "name": "route", "geom": ogr.wkbLineString,
        "features": [{"wkt": f"LINESTRING ({20 + i * 0.1!r} 32, {20.05 + i * 0.1!r} 32)"}
                     for i in range(600)]}])
    dest = tmp_path / "out.gpkg"
    res, calls, _, _, _ = warp_with_progress(
        lib, ["-route", str(route), *SEGMENT_FRAME, *SEGMENT_WIDTH, "-densify", "NONE"],
        dest, [s1, s2], lambda c: 1)
    assert res
    assert calls[-1] == 1.0
    assert calls == sorted(calls), f"progress went backwards: {calls}"


def _long_route(tmp_path):
    """An L-shaped route of 1.2 km (EPSG:3857 metres, default widths) and
    2,000 points beside it: a flow model's set-up of some tenths of a
    second."""
    route = write_line(tmp_path / "route.gpkg", [(-600.0, 0.0), (0.0, 0.0), (0.0, 600.0)])
    src = write_points(tmp_path / "src.gpkg",
                       [(-590.0 + 0.3 * i, 5.0 + (i % 7)) for i in range(2000)])
    return ["-route", str(route), "-legs", "keep"], src


def test_the_flow_models_set_up_is_the_first_half_of_the_progress(tmp_path, lib):
    """The set-up runs on threads of its own; the thread that called reports
    its progress meanwhile: first the set-up's, up to 0.5, then the
    features', up to 1, never going back."""
    args, src = _long_route(tmp_path)
    res, calls, _, _, _ = warp_with_progress(lib, args, tmp_path / "out.gpkg", [src],
                                             lambda c: 1)
    assert res
    assert calls[0] == 0.0 and calls[-1] == 1.0
    assert calls == sorted(calls), f"progress went backwards: {calls}"
    in_set_up = sorted(set(c for c in calls if 0.0 < c <= 0.5))
    assert len(in_set_up) >= 5, calls
    assert 0.5 in calls  # the set-up done, before any feature is written


def test_a_stop_during_the_set_up_cancels_it_and_writes_nothing(tmp_path, lib):
    args, src = _long_route(tmp_path)
    before = listing(tmp_path)
    dest = tmp_path / "out.gpkg"
    res, calls, err_no, msg, usage = warp_with_progress(
        lib, args, dest, [src], lambda c: 0 if c[-1] > 0.1 else 1)
    assert not res
    assert 0.1 < calls[-1] < 0.5  # stopped in the set-up, which then ended
    assert err_no == 9  # CPLE_UserInterrupt
    assert "interrupted by the progress callback" in msg
    assert usage == 0
    assert not dest.exists() and temporaries(tmp_path) == []
    assert listing(tmp_path) == before


def _two_layer_source(tmp_path):
    return write_layers(tmp_path / "src.gpkg", [
        {"name": name, "geom": ogr.wkbPoint,
         "features": [{"wkt": f"POINT ({5 + i % 90} {1 + (i // 90) * 2.5})"}
                      for i in range(600)]} for name in ("first", "second")])


@pytest.mark.parametrize("dest", ["out.csv", "out.shp"])
def test_two_layers_into_a_one_layer_file_are_refused_before_any_progress(tmp_path, lib,
                                                                          dest):
    src = _two_layer_source(tmp_path)
    route = write_line(tmp_path / "route.gpkg", SEGMENT)
    before = listing(tmp_path)
    res, calls, _, msg, _ = warp_with_progress(
        lib, ["-route", str(route), *SEGMENT_FRAME, *SEGMENT_WIDTH], tmp_path / dest,
        [src], lambda c: 0 if len(c) >= 3 else 1)
    assert not res and len(calls) == 0
    assert "holds one layer, but the sources have 2" in msg
    assert listing(tmp_path) == before


def test_cancelled_run_of_a_multi_layer_source_leaves_no_files(tmp_path, lib):
    src = _two_layer_source(tmp_path)
    route = write_line(tmp_path / "route.gpkg", SEGMENT)
    before = listing(tmp_path)
    res, calls, _, msg, _ = warp_with_progress(
        lib, ["-route", str(route), *SEGMENT_FRAME, *SEGMENT_WIDTH], tmp_path / "out.gpkg",
        [src], lambda c: 0 if len(c) >= 3 else 1)
    assert not res and len(calls) == 3
    assert "interrupted" in msg and "no output written" in msg
    assert listing(tmp_path) == before


def test_library_options_refuse_positional_datasets(lib):
    argv = (ctypes.c_char_p * 4)(b"-route_layer", b"route", b"out.gpkg", None)
    gdal.ErrorReset()
    gdal.PushErrorHandler("CPLQuietErrorHandler")
    try:
        opts = lib.fl_warp_options_new(argv, None)
        msg = gdal.GetLastErrorMsg()
    finally:
        gdal.PopErrorHandler()
    assert not opts
    assert "out.gpkg" in msg and "Unexpected argument" in msg


def test_blend_flow_is_the_default_and_paper_changes_nothing(tmp_path, segment):
    # the default is the flow model; -blend paper is the paper's model as before
    route, pts = segment
    a, b = tmp_path / "default.geojson", tmp_path / "paper.geojson"
    c = tmp_path / "flow.geojson"
    run_ok("-route", route, *SEGMENT_FRAME, *SEGMENT_WIDTH, a, pts)
    run_ok("-route", route, *SEGMENT_FRAME, *SEGMENT_WIDTH, "-blend", "PAPER", b, pts)
    run_ok("-route", route, *SEGMENT_FRAME, *SEGMENT_WIDTH, "-blend", "FLOW", c, pts)
    assert xy(a) == xy(c)
    assert xy(a) != xy(b)
    assert max_diff(xy(b), list(SEGMENT_CASES.values())) < 1e-9
