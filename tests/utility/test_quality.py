"""The quality report (-report, -conflicts, -corridor; docs/quality.md):
each measure on a case counted by hand, and the paper model's numbers on
the demo town and on Munich."""
import json
import math
import os

import pytest
from osgeo import ogr

from conftest import (MUNICH, PAPER, TOWN, TRAUMPFAD, listing, read_features, run, run_ok,
                      temporaries,
                      write_layers)

# frame 0..200 x 0..200, one route segment (50,100)-(150,100), W0 8, W1 40
# (w0 = 4, w1 = 20), damping 40; the sample step is W0/4 = 2
FRAME = ["-frame", 0, 0, 200, 200]
WIDTH = ["-width", 8, 40, "-damping", 40]


def straight(tmp_path, streets):
    """A source with the route and the given street lines (WKT)."""
    return write_layers(tmp_path / "src.gpkg", [
        {"name": "route", "geom": ogr.wkbLineString,
         "features": [{"wkt": "LINESTRING (50 100, 150 100)"}]},
        {"name": "streets", "geom": ogr.wkbLineString,
         "features": [{"wkt": w} for w in streets]}])


def report(tmp_path, src, *extra):
    out, rep = tmp_path / "out.gpkg", tmp_path / "report.json"
    _, err = run_ok("-route_layer", "route", *FRAME, *WIDTH, "-report", rep, *extra, out, src)
    with open(rep, encoding="utf-8") as fh:
        return json.load(fh), err, out


def test_a_parallel_street_inside_the_new_corridor_moves_out(tmp_path):
    # 10 m off the route, inside the core: every sample goes beyond w1
    r, err, _ = report(tmp_path, straight(tmp_path, ["LINESTRING (60 110, 140 110)"]))
    c = r["corridor_intrusions"]
    assert c["count"] == 0
    assert c["samples_between_w_old_and_w_new"] == 41  # 60..140 every 2 m
    assert c["moved_out"] == 41 and c["moved_out_share"] == 1.0
    assert c["not_moved"] == 0
    assert "quality: 0 corridor intrusions (100.0 %" in err
    assert "of the intrusions" not in err  # none to tell apart
    assert "0 folded grid cells (0 of W0/8 near the route)" in err
    assert "sub-cells" not in err  # nothing folds: no line on the folds


def test_a_street_continuing_the_route_is_an_intrusion_on_the_axis(tmp_path):
    # beyond the route's end, on its axis, nothing moves: the samples at
    # 6, 8, ..., 18 m from the end are farther than w0 = 4 and nearer than w1 = 20
    r, err, _ = report(tmp_path, straight(tmp_path, ["LINESTRING (150 100, 190 100)"]), *PAPER)
    c = r["corridor_intrusions"]
    assert c["count"] == 7
    assert sorted(round(p["d_after"], 6) for p in c["first"]) == [6, 8, 10, 12, 14, 16, 18]
    assert all(p["layer"] == "streets" for p in c["first"])
    assert "quality: 7 corridor intrusions" in err
    # none of them moves: on the axis the paper's blend cancels out
    assert c["not_moved"] == 7 and all(p["moved"] == 0.0 for p in c["first"])
    assert "of the intrusions, 7 did not move (no room to push them" in err
    assert "and 0 moved too little" in err


def test_the_summary_counts_one_in_the_singular(tmp_path):
    # one point on the route's axis, 6 m beyond its end: the one intrusion
    src = write_layers(tmp_path / "src.gpkg", [
        {"name": "route", "geom": ogr.wkbLineString,
         "features": [{"wkt": "LINESTRING (50 100, 150 100)"}]},
        {"name": "pois", "geom": ogr.wkbPoint, "features": [{"wkt": "POINT (156 100)"}]}])
    r, err, _ = report(tmp_path, src, *PAPER)
    assert r["corridor_intrusions"]["count"] == 1
    assert "quality: 1 corridor intrusion (" in err
    assert "0 folded grid cells (0 of W0/8 near the route), 0 new crossings, " \
           "0 polygons made invalid" in err


def test_a_line_of_two_equal_points_on_a_street_is_no_new_crossing(tmp_path):
    # a way of two equal points (OSM has them: a ferry way in the Helsinki
    # extract) at a vertex of another street touches it before the warp as
    # after; GEOS's unprepared test of the lines before said they did not
    # meet, and the pair counted as a new crossing
    r, _, _ = report(tmp_path, straight(tmp_path, ["LINESTRING (60 130, 100 140, 140 130)",
                                                   "LINESTRING (100 140, 100 140)"]))
    assert r["new_crossings"]["count"] == 0


def test_route_features_are_not_samples(tmp_path):
    r, _, _ = report(tmp_path, straight(tmp_path, []))
    assert r["corridor_intrusions"]["samples"] == 0


def test_a_single_focus_line_folds_nothing(tmp_path):
    r, _, _ = report(tmp_path, straight(tmp_path, ["LINESTRING (60 110, 140 110)"]))
    f = r["folds"]
    assert f["count"] == 0
    # no cell turns over, but the map compresses (beyond the corridor and
    # towards the frame's border, 50 m past the route's ends)
    assert 0.0 < f["least_area_ratio"] < 1.0 and 0.0 < f["fine"]["least_area_ratio"] < 1.0
    x, y = f["fine"]["least_at"]
    assert 0.0 <= x <= 200.0 and 0.0 <= y <= 200.0
    assert f["grid_step"] == 4.0 and f["cells"] == 50 * 50
    # the fine grid: tiles of 64 m of 1 m cells over the frame (200 m: four
    # tiles a row, the last cut at the frame) within 120 m of the route
    assert f["fine"]["grid_step"] == 1.0 and f["fine"]["cells"] == 200 * 200
    assert f["fine"]["count"] == 0


def test_conflicts_and_corridor_layers(tmp_path):
    r, _, out = report(tmp_path, straight(tmp_path, ["LINESTRING (150 100, 190 100)"]),
                       "-conflicts", "-corridor", *PAPER)
    conflicts = read_features(out, "conflicts")
    assert len(conflicts) == r["corridor_intrusions"]["count"] == 7
    _, attrs, geom = conflicts[0]
    assert attrs["source_layer"] == "streets" and 4 < attrs["d_before"] < 20
    assert all(a["moved"] == 0.0 for _, a, _ in conflicts)  # on the axis nothing moves
    assert read_features(out, "folds") == []
    corridor = read_features(out, "corridor")
    assert len(corridor) == 1
    area = corridor[0][2].GetArea()
    # a 100 m route buffered by w1 = 20: 2 * 20 * 100 + pi * 20^2
    assert abs(area - (4000 + math.pi * 400)) / area < 0.005


def test_the_conflicts_layer_tells_how_far_each_intrusion_moved(tmp_path):
    # the flow model, in a frame only 22 m either side of the route: the
    # fade is short, and a street 8 m off the route moves 10.1 to 10.7 m
    # out, not the 12 m it needs (y = 120): the 2 m left before the
    # frame's border give the corridor's correction no room (25 m before
    # it pushed up to h/2 before the lines' blockage: the next test). Its
    # samples at x = 60, 62, ..., 140 keep their order; each lies at its
    # warped point, `moved` from where it was
    src = straight(tmp_path, ["LINESTRING (60 108, 140 108)"])
    out, rep = tmp_path / "out.gpkg", tmp_path / "report.json"
    _, err = run_ok("-route_layer", "route", "-frame", 0, 78, 200, 122, *WIDTH, "-report", rep,
                    "-conflicts", out, src)
    with open(rep, encoding="utf-8") as fh:
        c = json.load(fh)["corridor_intrusions"]
    conflicts = sorted(read_features(out, "conflicts"), key=lambda f: f[2].GetX())
    assert len(conflicts) == c["count"] == 41
    for k, (_, attrs, geom) in enumerate(conflicts):
        x0 = 60.0 + 2.0 * k
        assert attrs["d_before"] == pytest.approx(8.0, abs=1e-9)
        assert attrs["moved"] == pytest.approx(math.hypot(geom.GetX() - x0, geom.GetY() - 108.0),
                                               abs=1e-9)
        assert 10.0 < attrs["moved"] < 10.8  # it moved, but too little
    # the middle sample moves straight out, by symmetry
    _, mid, geom = conflicts[20]
    assert geom.GetX() == pytest.approx(100.0, abs=1e-6)
    assert mid["moved"] == pytest.approx(mid["d_after"] - 8.0, abs=1e-6)
    assert c["not_moved"] == 0
    assert "of the intrusions, 0 did not move (no room to push them" in err
    assert "and 41 moved too little" in err


def test_the_correction_squeezes_a_street_into_the_strip_before_a_near_frame(tmp_path):
    # the same street in a frame 25 m either side of the route: with less
    # room (session 30) the corridor's correction left all 41 samples
    # inside w1 (moved 11.5 to 11.8 m, not 12); it now pushes them on
    # into the 5 m between w1 and the frame's border, compressing that
    # strip, and folds nothing: 9 are left, all within 0.4 m of w1 (the
    # pushes of the samples, joined on the grid's nodes, leave the street
    # wavy by some decimetres)
    src = straight(tmp_path, ["LINESTRING (60 108, 140 108)"])
    out, rep = tmp_path / "out.gpkg", tmp_path / "report.json"
    run_ok("-route_layer", "route", "-frame", 0, 75, 200, 125, *WIDTH, "-report", rep,
           "-conflicts", out, src)
    with open(rep, encoding="utf-8") as fh:
        r = json.load(fh)
    c = r["corridor_intrusions"]
    assert c["count"] == 9 and c["not_moved"] == 0
    assert r["folds"]["count"] == 0
    # the warped street stays inside the frame and keeps its order
    streets = [g for _, _, g in read_features(out, "streets")]
    assert len(streets) == 1
    pts = streets[0].GetPoints()
    assert all(p[1] < 125.0 for p in pts)
    assert all(b[0] > a[0] for a, b in zip(pts, pts[1:]))
    assert min(p[1] for p in pts) > 119.6 and max(p[1] for p in pts) < 121.0
    assert all(attrs["d_after"] > 19.6 for _, attrs, _ in read_features(out, "conflicts"))


def test_no_report_is_left_by_a_failed_run(tmp_path):
    src = straight(tmp_path, ["LINESTRING (60 110, 140 110)"])
    rep = tmp_path / "report.json"
    before = listing(tmp_path)
    rc, _, err = run("-route_layer", "route", "-frame", 0, 0, 20, 20, *WIDTH, "-report", rep,
                     tmp_path / "out.gpkg", src)
    assert rc == 1 and "outside the frame" in err
    assert listing(tmp_path) == before and temporaries(tmp_path) == []


def test_the_demo_town_with_the_paper_model(tmp_path):
    out, rep = tmp_path / "town.gpkg", tmp_path / "town.json"
    _, err = run_ok("-route_layer", "route", "-report", rep, *PAPER, out, TOWN)
    with open(rep, encoding="utf-8") as fh:
        r = json.load(fh)
    assert r["blend"] == "paper" and r["route_segments"] == 16
    # the summary tells how many folded cells fold on their sub-cells too
    assert ("folded cells that fold on their 4 x 4 sub-cells too: 95 of 95 (W0/2), %d of %d"
            % (r["folds"]["fine"]["confirmed"], r["folds"]["fine"]["count"])) in err
    c = r["corridor_intrusions"]
    # Station Circle, the roundabout on the route, is route information:
    # its samples are not counted (-roundabouts none: 14114, 81, 783, 864)
    assert c["samples"] == 14017 and c["count"] == 69
    assert c["moved_out"] == 775 and c["samples_between_w_old_and_w_new"] == 844
    # the paper's model warps the roundabout out of round (the flow keeps it)
    rb = r["roundabouts"]
    assert rb["count"] == 1
    assert rb["kept"][0]["features"] == [{"layer": "streets", "fid": 68}]
    assert rb["kept"][0]["spread_before"] < 1e-4
    assert abs(rb["kept"][0]["spread_after"] - 0.0994) < 0.0005
    # the paper's model folds the plane at the sharp turns of the route
    assert r["folds"]["count"] == 95
    # every one of them folds on its sub-cells of W0/8 too: real folds
    assert r["folds"]["confirmed"] == 95
    # where it folds most a triangle turns over to 3.5 times its area
    assert r["folds"]["least_area_ratio"] < -3.0
    xs = [p[0] for p in r["folds"]["first"]]
    assert 500300 <= min(xs) and max(xs) <= 500800
    assert r["new_crossings"]["count"] == 0
    assert r["polygons_made_invalid"] == {"polygons": 36, "valid_before": 36, "count": 0,
                                          "closer_than_tolerance": 0, "first": []}
    bands = r["shape"]["displacement_by_distance"]
    assert [b["from"] for b in bands] == [0, 40, 80, 200, 400]
    # the distortion fades with the distance from the route
    means = [b["mean"] for b in bands if b["samples"]]
    assert means == sorted(means, reverse=True)


def test_roundabouts_none_counts_the_roundabout_as_any_street(tmp_path):
    out, rep = tmp_path / "town.gpkg", tmp_path / "town.json"
    run_ok("-route_layer", "route", "-report", rep, "-roundabouts", "none", *PAPER, out, TOWN)
    with open(rep, encoding="utf-8") as fh:
        r = json.load(fh)
    c = r["corridor_intrusions"]
    assert c["samples"] == 14114 and c["count"] == 81
    assert c["moved_out"] == 783 and c["samples_between_w_old_and_w_new"] == 864
    assert r["roundabouts"] == {"count": 0, "with_island": 0, "enlarged": 0,
                                "enlarged_together": 0, "max_spread_before": 0.0,
                                "max_spread_after": 0.0, "kept": []}


def test_munich_with_the_paper_model_has_the_known_weaknesses(tmp_path):
    pbf = MUNICH
    if not pbf.exists():
        pytest.skip("no shared Munich data")
    out, rep = tmp_path / "munich.gpkg", tmp_path / "munich.json"
    run_ok("-route", pbf, "-route_layer", "multilinestrings", "-route_where", TRAUMPFAD,
           "-report", rep, "-conflicts", *PAPER, out, pbf, timeout=180)
    with open(rep, encoding="utf-8") as fh:
        r = json.load(fh)
    c = r["corridor_intrusions"]
    # MODEL.md: the paper's model moves 42-69 % out of the corridor, and folds
    assert 0.42 <= c["moved_out_share"] <= 0.69
    assert c["count"] == 5820
    assert r["folds"]["count"] == 42
    # one of the 10 is a real crossing of lines 2.9 m apart; 9 nearly
    # touched already
    assert r["new_crossings"]["count"] == 10
    assert r["new_crossings"]["closer_than_tolerance"] == 9
    assert r["polygons_made_invalid"]["count"] == 2
    assert r["polygons_made_invalid"]["closer_than_tolerance"] == 0
    # each listed with where GEOS finds it invalid (working CRS) and why:
    # two multipolygons whose rings the fold turns over, 6 m apart
    made_invalid = r["polygons_made_invalid"]["first"]
    assert [p[:2] for p in made_invalid] == [["multipolygons", 3881758],
                                             ["multipolygons", 4777187]]
    assert [p[4] for p in made_invalid] == ["Self-intersection"] * 2
    (x1, y1), (x2, y2) = (p[2:4] for p in made_invalid)
    assert math.hypot(x1 - x2, y1 - y2) < 10.0
    # the same places as layers (-conflicts), in the output's CRS
    ds = ogr.Open(str(out))
    invalid = [(f["source_layer"], f["source_fid"], f["reason"])
               for f in ds.GetLayerByName("invalid_polygons")]
    assert invalid == [(p[0], p[1], p[4]) for p in made_invalid]
    crossings = ds.GetLayerByName("crossings")
    assert crossings.GetFeatureCount() == 10
    assert all(f.GetGeometryRef() is not None for f in crossings)
    ja = r["shape"]["junction_angles"]
    assert ja["junctions"] == 236 and ja["max_change_deg"] < 5


def test_helsinki_with_the_paper_model_and_geometries_geos_rejects(tmp_path):
    from conftest import HELSINKI
    if not HELSINKI.exists():
        pytest.skip("no shared Helsinki data")
    out, rep = tmp_path / "helsinki.gpkg", tmp_path / "helsinki.json"
    # a walking route derived from the streets: Unioninkatu's carriageway
    _, err = run_ok("-route", HELSINKI, "-route_layer", "lines", "-route_where",
                    "name = 'Unioninkatu' AND highway NOT IN "
                    "('footway', 'cycleway', 'steps', 'path')",
                    "-report", rep, *PAPER, out, HELSINKI, timeout=180)
    with open(rep, encoding="utf-8") as fh:
        r = json.load(fh)
    assert r["route_segments"] == 124
    c = r["corridor_intrusions"]
    assert 0.42 <= c["moved_out_share"] <= 0.69
    assert c["count"] == 8432
    assert r["folds"]["count"] == 83
    # 848 (10) while the lines before were tested unprepared: GEOS then
    # found that a ferry way of two equal points (170463494) did not meet
    # the coastline through its point, and the pair counted as new
    assert r["new_crossings"]["count"] == 847
    assert r["new_crossings"]["closer_than_tolerance"] == 9
    assert r["polygons_made_invalid"]["count"] == 7
    assert r["polygons_made_invalid"]["closer_than_tolerance"] == 0
    # degenerate rings of the extract are left out of the GEOS measures, and
    # do not stop the run
    assert r["features_geos_cannot_read"] == 11
