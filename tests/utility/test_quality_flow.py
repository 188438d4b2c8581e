"""The flow blend (-blend flow, the default) measured by the quality report
against the paper's model on the demo town and on real routes of Munich
and Helsinki (docs/quality.md gives the same numbers). The paper model's
numbers are asserted in test_quality.py."""
import json
import math
import os
import sys

import pytest
from osgeo import ogr

from conftest import HELSINKI, MUNICH, TOWN, TRAUMPFAD, distortion, run, run_ok, write_layers

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from ogr_features import town_with_island  # noqa: E402

UNIONINKATU = ("name = 'Unioninkatu' AND highway NOT IN "
               "('footway', 'cycleway', 'steps', 'path')")


def report(tmp_path, *args, timeout=60):
    out, rep = tmp_path / "out.gpkg", tmp_path / "report.json"
    # options first, then the output, then the source (the last argument)
    run_ok(*args[:-1], "-report", rep, out, args[-1], timeout=timeout)
    with open(rep, encoding="utf-8") as fh:
        return json.load(fh)


def ring_shift(tmp_path, fid=68):
    """The largest move of a vertex of streets/fid (Station Circle's ring)
    and the vertex counts before and after."""
    ds = ogr.Open(str(tmp_path / "out.gpkg"))
    layer = ds.GetLayerByName("streets")
    before_ds = ogr.Open(str(TOWN))
    before_layer = before_ds.GetLayerByName("streets")
    # (the features stay referenced while their geometries are read)
    f_before, f_after = before_layer.GetFeature(fid), layer.GetFeature(fid)
    ring_before = f_before.GetGeometryRef().GetPoints()
    ring_after = f_after.GetGeometryRef().GetPoints()
    shift = max(math.hypot(a[0] - b[0], a[1] - b[1])
                for a, b in zip(ring_before, ring_after))
    return shift, len(ring_before), len(ring_after)


def test_flow_is_the_default_and_clears_the_demo_town(tmp_path):
    r = report(tmp_path, "-route_layer", "route", TOWN)
    assert r["blend"] == "flow" and r["route_segments"] == 16
    # its one acute turn, of 45 degrees, zoomed in full
    assert r["acute_turns"] == {"found": 1, "zoomed": 1, "zoomed_by_half": 0}
    c = r["corridor_intrusions"]
    # the paper's model: 69 intrusions, 775 of 844 moved out, 95 folds (the
    # roundabout's samples are route information in both); the flow without
    # the zoom of the 45-degree turn (-turns none): 19, all inside that turn
    assert c["samples"] == 14017 and c["count"] == 0
    assert c["moved_out"] == 844 and c["samples_between_w_old_and_w_new"] == 844
    # Station Circle stays round: the flow keeps the part of its ring that
    # the route does not run along (the paper's model: spread 0.099); the
    # far end of the turn's zoom, 165 m away, moves it by 3 cm
    rb = r["roundabouts"]
    assert rb["count"] == 1
    assert rb["kept"][0]["features"] == [{"layer": "streets", "fid": 68}]
    assert rb["max_spread_after"] < 2e-3
    assert r["folds"]["count"] == 0
    # on the fine grid (1 m within 120 m of the route) no cell folds either
    # (5 before the caps were smoothed across the gradient lines: 3 on the
    # bisector of the zoomed 45-degree turn, where the two arms' pushes
    # meet inside the zoom's fade, 2 beside its eastern arm), but the map
    # comes close to it (0.0062 of a cell's area, beside the right-angled
    # turn below, since the corridor is measured along the gradient lines;
    # below 0.001 before)
    fine = r["folds"]["fine"]
    assert fine["grid_step"] == 1.0 and fine["within"] == 120.0
    assert fine["cells"] == 507904 and fine["count"] == 0 and fine["within_w_old"] == 0
    assert fine["confirmed"] == 0
    assert 0.0 < fine["least_area_ratio"] < 0.01
    # on the coarse grid nothing turns over, but the map comes close to it
    # on the bisector of the right-angled turn at (500700, 5800310), where
    # the gradient lines from the two arms converge (a crease)
    least = r["folds"]["least_area_ratio"]
    assert 0.0 < least < 0.01
    x, y = r["folds"]["least_at"]
    assert math.hypot(x - 500700.0, y - 5800310.0) < 20.0
    assert all(500600 < x < 500660 and 5800640 < y < 5800690 for x, y in fine["first"])
    assert r["new_crossings"]["count"] == 0
    assert r["polygons_made_invalid"]["count"] == 0
    # junctions away from the route keep their angles
    assert r["shape"]["junction_angles"]["max_change_deg"] < 1.0
    # the ring's vertices where they were, within the zoom's 3 cm (the warp
    # densifies, nothing to add on a ring of 25 m kept in place)
    shift, n_before, n_after = ring_shift(tmp_path)
    assert n_after == n_before and shift < 0.05
    bands = r["shape"]["displacement_by_distance"]
    # nothing beyond the fade length (5 W1/2 = 100 m plus its soft end) moves
    assert [b["max"] for b in bands if b["from"] >= 200] == [0.0, 0.0]


def test_turns_none_leaves_the_acute_turn_to_the_flow(tmp_path):
    r = report(tmp_path, "-route_layer", "route", "-turns", "none", TOWN)
    c = r["corridor_intrusions"]
    # the footway inside the 45-degree turn at Station Road stays in both
    # arms' corridors: the flow's gradient lines meet head on there (19
    # before the corridor was measured along the gradient lines)
    assert c["samples"] == 14017 and c["count"] == 14 and c["moved_out"] == 830
    assert all(p["layer"] == "streets" for p in c["first"])
    assert {p["fid"] for p in c["first"]} == {71}
    assert all(math.hypot(p["x"] - 500700.0, p["y"] - 5800690.0) < 65.0 for p in c["first"])
    assert r["roundabouts"]["max_spread_after"] < 1e-4
    assert r["folds"]["count"] == 0
    assert r["shape"]["junction_angles"]["max_change_deg"] < 0.5
    # every vertex of the ring exactly where it was
    shift, n_before, n_after = ring_shift(tmp_path)
    assert n_after == n_before and shift < 1e-6


def test_an_unknown_turns_value_fails(tmp_path):
    rc, _, err = run("-route_layer", "route", "-turns", "round", tmp_path / "out.gpkg", TOWN)
    assert rc == 1
    assert "-turns: unknown value 'round' (known: zoom, none)" in err
    assert not (tmp_path / "out.gpkg").exists()


def test_turns_zoom_needs_the_flow_blend(tmp_path):
    rc, _, err = run("-route_layer", "route", "-turns", "zoom", "-blend", "paper",
                     tmp_path / "out.gpkg", TOWN)
    assert rc == 1
    assert "-turns zoom: only the flow blend zooms acute turns" in err
    assert not (tmp_path / "out.gpkg").exists()
    # none with the paper blend is the paper model
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    a = report(tmp_path / "a", "-route_layer", "route", "-blend", "paper", TOWN)
    b = report(tmp_path / "b", "-route_layer", "route", "-blend", "paper", "-turns", "none",
               TOWN)
    assert a["corridor_intrusions"] == b["corridor_intrusions"]
    assert a["corridor_intrusions"]["count"] == 69


@pytest.mark.parametrize("option", [["-keep_legs"], ["-legs", "keep"]])
def test_parallel_legs_with_the_flow_model_kept_in_place(tmp_path, option):
    r = report(tmp_path, "-route_layer", "route_parallel", *option, TOWN)
    c = r["corridor_intrusions"]
    # paper: 37 intrusions, 386 folds; legs moved apart (the default): 2
    assert c["count"] == 13 and c["moved_out"] == 229
    # all 13 lie between the legs, where the flow has little room to push:
    # 11 move by less than 7 cm, the 2 others by 0.2 m and 1.0 m, not out
    # of the corridors (all 13 by less than 15 mm before the room was
    # measured against the corridor's half width)
    assert c["not_moved"] == 11
    moved = sorted(p["moved"] for p in c["first"])
    assert moved[10] < 0.07 and 0.2 < moved[11] < 0.22 and 1.0 < moved[12] < 1.01
    assert sum(p["moved"] == 0.0 for p in c["first"]) == 9
    assert r["folds"]["count"] == 0
    assert r["new_crossings"]["count"] == 0
    assert r["close_legs"] == {"runs": 0, "moved_apart": 0, "pieces": 0,
                               "pieces_moved_apart": 0, "pieces_sheared": 0}


def test_an_acute_turn_is_not_a_pair_of_legs(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    # the route's 45-degree turn at Station Road: its legs are closer than
    # W1 for 50 m but not parallel, and stay where they are
    a = report(tmp_path / "a", "-route_layer", "route", "-keep_legs", TOWN)
    b = report(tmp_path / "b", "-route_layer", "route", "-separate_legs", TOWN)
    assert a["corridor_intrusions"] == b["corridor_intrusions"]
    assert a["shape"] == b["shape"]


def test_explicit_flow_equals_the_default(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    a = report(tmp_path / "a", "-route_layer", "route", TOWN)
    b = report(tmp_path / "b", "-route_layer", "route", "-blend", "flow", TOWN)
    for key in ("corridor_intrusions", "folds", "new_crossings", "shape"):
        assert a[key] == b[key]


def test_munich_with_the_flow_model(tmp_path):
    if not MUNICH.exists():
        pytest.skip("no shared Munich data")
    r = report(tmp_path, "-route", MUNICH, "-route_layer", "multilinestrings",
               "-route_where", TRAUMPFAD, MUNICH, timeout=300)
    assert r["route_segments"] == 86
    # its 77-degree turn, zoomed in full (the 89-degree one is not acute)
    assert r["acute_turns"] == {"found": 1, "zoomed": 1, "zoomed_by_half": 0}
    c = r["corridor_intrusions"]
    # paper: 5820 intrusions, 59.8 % moved out, 42 folds, 10 new crossings,
    # 2 polygons made invalid; without the zoom of its 77-degree turn
    # (-turns none): 35 and 14440 (its 89-degree turn has an arm that bends
    # within the zoom's reach: left to the flow)
    assert c["count"] == 6 and c["moved_out"] == 14469
    # every one moved, but not far enough (docs/quality.md): the 6 inside
    # a right-angled turn by 9.8 to 14.1 m (7 before the corridor's
    # correction, and 19, by 0.7 to 2.3 m, before the corridor was
    # measured along the gradient lines); the 10 at a junction of five
    # short route pieces, moved 16.6 to 17.1 m and ending 0.7 and 1.1 m
    # short of w1, the correction pushed out
    assert c["not_moved"] == 0
    moved = sorted(p["moved"] for p in c["first"])
    assert moved[0] == pytest.approx(9.813, abs=0.002)
    assert moved[-1] == pytest.approx(14.102, abs=0.002)
    assert r["folds"]["count"] == 0
    # all 4 lie within W0/2 of the route, under its own symbol (3 before the
    # corridor was measured along the gradient lines; 4 and 3 before the
    # caps were smoothed across the gradient lines; 13 and 12 when the
    # blockage cap next to the route mixed in the nodes across it; 7 and 6
    # when it took the nodes within centimetres of the route at full weight)
    assert r["folds"]["fine"]["count"] == 4 and r["folds"]["fine"]["within_w_old"] == 4
    # the one at the route vertex (239, -388) does not on its sub-cells:
    # the map bends there so strongly that the 1 m cell's straight-edged
    # image flips while it stays one-to-one
    assert r["folds"]["fine"]["confirmed"] == 2
    assert [239.2, -387.8] in [[round(v, 1) for v in p] for p in r["folds"]["fine"]["first"]]
    # the 8 pairs were 0.5 to 24 mm apart before the warp (lines that nearly
    # touch in the data): within the densify tolerance of 0.1 m
    x = r["new_crossings"]
    assert x["count"] == 8 and x["closer_than_tolerance"] == 8
    assert x["tolerance"] == 0.1
    assert max(pair[4] for pair in x["first"]) == pytest.approx(0.0244442, abs=1e-6)
    assert r["polygons_made_invalid"]["count"] == 0


# A stretch of a walking route through Munich's old town, derived from the
# street graph (tools/quality_research/routes.py, route munich_23) and cut
# to its 19 vertices within 150 m of a 60-degree turn drawn with three
# short segments, rounded to 0.1 m (EPSG:25832).
MUNICH_TURN = (
    "LINESTRING (691733.9 5334559.6, 691734.2 5334554.6, 691715.5 5334548.9, "
    "691712.8 5334548.0, 691712.0 5334515.8, 691690.0 5334517.4, 691686.7 5334514.1, "
    "691649.4 5334521.5, 691645.0 5334519.3, 691639.3 5334512.0, 691624.1 5334483.3, "
    "691621.9 5334479.1, 691615.5 5334478.9, 691610.8 5334476.7, 691607.5 5334474.4, "
    "691576.7 5334443.7, 691565.4 5334432.3, 691552.0 5334418.3, 691533.5 5334398.8)")


def test_the_repair_leaves_no_fold_of_its_own_inside_a_turn(tmp_path):
    """The flow folds a few centimetres right at the vertex inside the
    60-degree turn; the repair blends the map with a smoothed copy around
    it, and with a window of 3 h that blend folded two cells of the fine
    grid (1 m) within W0/2 of the route itself, a fold 2 m across. With the
    window of 4 h, and the rounds checking sub-cells of h/4 where the
    blend reaches beyond 4 h, no cell of either grid folds there
    (docs/quality.md, "The repair's own folds")."""
    if not MUNICH.exists():
        pytest.skip("no shared Munich data")
    route = route_file(tmp_path / "turn.gpkg", MUNICH_TURN, epsg=25832)
    r = report(tmp_path, "-route", route, MUNICH, timeout=120)
    assert r["working_crs"] == "EPSG:25832" and r["route_segments"] == 18
    assert r["folds"]["count"] == 0
    # none in the turn; since the corridor is measured along the gradient
    # lines, one cell folds under the route's own symbol 85 m from it, at
    # the sharp turn where the stretch begins
    fine = r["folds"]["fine"]
    assert fine["count"] == 1 and fine["within_w_old"] == 1
    assert all(math.hypot(x - 691645.0, y - 5334519.3) > 50.0 for x, y in fine["first"])
    # (22 before the corridor was measured along the gradient lines)
    assert r["corridor_intrusions"]["count"] == 12
    # one pair of lines that were closer than the densify tolerance before
    assert r["new_crossings"]["count"] == 1 and r["new_crossings"]["closer_than_tolerance"] == 1
    assert r["polygons_made_invalid"]["count"] == 0


# The derived walking route munich_29 (tools/quality_research/routes.py),
# its 64 vertices rounded to 0.1 m (EPSG:25832).
MUNICH_WALK = (
    "LINESTRING (691590.8 5334675.9, 691625.1 5334659.8, 691662.9 5334649.1, "
    "691673.3 5334624.6, 691676.0 5334619.0, 691661.4 5334609.9, "
    "691663.5 5334606.7, 691680.9 5334580.6, 691649.4 5334521.5, "
    "691645.0 5334519.3, 691639.3 5334512.0, 691624.1 5334483.3, "
    "691621.9 5334479.1, 691615.5 5334478.9, 691610.8 5334476.7, "
    "691607.5 5334474.4, 691576.7 5334443.7, 691565.4 5334432.3, "
    "691552.0 5334418.3, 691533.5 5334398.8, 691552.2 5334380.3, "
    "691573.0 5334335.1, 691573.8 5334330.1, 691574.1 5334327.3, "
    "691574.1 5334325.8, 691569.3 5334325.1, 691564.6 5334322.7, "
    "691560.2 5334319.2, 691540.0 5334295.2, 691537.0 5334291.6, "
    "691535.6 5334292.9, 691532.6 5334295.8, 691531.2 5334296.0, "
    "691528.5 5334297.2, 691522.3 5334303.4, 691510.6 5334315.2, "
    "691507.5 5334318.3, 691497.5 5334328.3, 691487.3 5334338.7, "
    "691489.9 5334341.4, 691482.7 5334348.1, 691487.0 5334352.4, "
    "691509.0 5334374.9, 691499.8 5334383.6, 691480.2 5334402.6, "
    "691487.5 5334410.3, 691518.0 5334441.8, 691522.5 5334446.4, "
    "691538.2 5334462.7, 691556.7 5334488.1, 691565.0 5334504.2, "
    "691567.3 5334511.4, 691570.1 5334521.3, 691571.4 5334525.9, "
    "691571.9 5334529.0, 691572.0 5334530.7, 691573.4 5334545.0, "
    "691590.1 5334544.5, 691601.3 5334548.0, 691611.5 5334556.6, "
    "691618.6 5334567.0, 691620.7 5334570.1, 691623.4 5334574.0, "
    "691628.0 5334580.9)")


def test_the_repairs_rounds_look_between_the_nodes(tmp_path):
    """The whole munich_29 walk: its one run of close legs moves apart, and
    the ridge between them has a corner of 91 degrees at (691521.3,
    5334386.9), where two convex corners of the route face each other
    across a waist of the loop 34 m wide. The legs' flow folded 10 cells of
    the fine grid there (141 cells of 0.1 m turned over), off the route, in
    the exact zone of the legs' own flow; it now closes its ridges' corners
    up to 100 degrees with a mouth. Beyond 4 h of the route the repair's
    rounds warp the sub-cells of h/4 of the cells where the flow bends
    (docs/quality.md, "The repair's own folds", "Folds between the
    nodes"). What is left: 2 fine cells, within W0/2 of the route, at the
    vertex of the 60-degree turn (1 elsewhere, 1,012 intrusions, 962 and
    621 since the corridor is measured along the gradient lines, 609 since
    the corridor's correction, 600 since it pushes up to h/2 before the
    lines' blockage)."""
    if not MUNICH.exists():
        pytest.skip("no shared Munich data")
    route = route_file(tmp_path / "walk.gpkg", MUNICH_WALK, epsg=25832)
    r = report(tmp_path, "-route", route, MUNICH, timeout=120)
    assert r["route_segments"] == 63 and r["folds"]["count"] == 0
    # 3 more runs are wide pairs (legs 40-60 m apart), which stay: moving
    # them folds the map (1 run before wide pairs, the same map)
    assert r["close_legs"]["runs"] == 4 and r["close_legs"]["pieces_moved_apart"] == 2
    fine = r["folds"]["fine"]
    assert fine["count"] == 2 and fine["within_w_old"] == 2
    assert all(math.hypot(x - 691521.3, y - 5334386.9) > 50.0 for x, y in fine["first"])
    assert r["corridor_intrusions"]["count"] == 600
    assert r["new_crossings"]["count"] == r["new_crossings"]["closer_than_tolerance"] == 12


def test_helsinki_with_the_flow_model(tmp_path):
    if not HELSINKI.exists():
        pytest.skip("no shared Helsinki data")
    r = report(tmp_path, "-route", HELSINKI, "-route_layer", "lines", "-route_where",
               UNIONINKATU, HELSINKI, timeout=300)
    assert r["route_segments"] == 124
    assert r["acute_turns"] == {"found": 0, "zoomed": 0, "zoomed_by_half": 0}
    c = r["corridor_intrusions"]
    # paper: 8432 intrusions, 43.7 % moved out, 83 folds, 848 new crossings,
    # 7 polygons made invalid
    assert c["count"] == 1598 and c["moved_out"] == 13377
    # between and along the carriageways, separate pieces of the route
    # that the flow does not move apart: none of them moves (the 2 that
    # moved too little, the corridor's correction pushed out)
    assert c["not_moved"] == 1598
    assert r["folds"]["count"] == 0
    # nor on the fine grid since the corridor is measured along the
    # gradient lines (1 before, within W0/2 of the route, 9 cells of 0.1 m
    # turned over; 36 along the carriageways when the blockage cap next to
    # the route mixed in the nodes across it, 2 while it took the nodes
    # whose level continued along the gradient stays above 0)
    assert r["folds"]["fine"]["count"] == 0 and r["folds"]["fine"]["within_w_old"] == 0
    assert r["folds"]["fine"]["least_area_ratio"] > 0.05
    # all 4 pairs and the polygon (a 2 mm sliver of way 22466181) were
    # closer than the densify tolerance before (5 pairs while the lines
    # before were tested unprepared: GEOS then found that a ferry way of
    # two equal points, 170463494, did not meet the coastline through its
    # point)
    assert r["new_crossings"]["count"] == 4
    assert r["new_crossings"]["closer_than_tolerance"] == 4
    assert r["polygons_made_invalid"]["count"] == 1
    assert r["polygons_made_invalid"]["closer_than_tolerance"] == 1
    (layer, fid, x, y, why), = r["polygons_made_invalid"]["first"]
    assert (layer, fid, why) == ("multipolygons", 22466181, "Self-intersection")
    assert r["features_geos_cannot_read"] == 11


def nearly_touching_paths(path, gap):
    """A straight route, a path B running obliquely away from it (5 to 45 m,
    so that the warp bends it), and 38 short paths ending `gap` short of B's
    inside, on both sides, every twentieth of its length."""
    ax, ay, bx, by = 500305.0, 5800350.0, 500345.0, 5800450.0
    length = math.hypot(bx - ax, by - ay)
    ux, uy = (bx - ax) / length, (by - ay) / length
    paths = [{"wkt": f"LINESTRING ({ax!r} {ay!r}, {bx!r} {by!r})",
              "attrs": {"name": "B"}}]
    for k in range(1, 20):
        px, py = ax + k / 20 * length * ux, ay + k / 20 * length * uy
        for side in (1, -1):
            ex, ey = px - side * gap * uy, py + side * gap * ux
            fx, fy = ex - side * 3 * uy, ey + side * 3 * ux
            paths.append({"wkt": f"LINESTRING ({ex!r} {ey!r}, {fx!r} {fy!r})",
                          "attrs": {"name": f"A{k}{side:+d}"}})
    return write_layers(path, [
        {"name": "route", "geom": ogr.wkbLineString, "srs": 25833,
         "features": [{"wkt": "LINESTRING (500300 5800310, 500300 5800690)"}]},
        {"name": "paths", "geom": ogr.wkbLineString, "srs": 25833,
         "fields": [("name", ogr.OFTString)], "features": paths}])


def test_lines_closer_than_the_tolerance_are_told_apart(tmp_path):
    # 5 mm gaps: the chords of the densified B (0.1 m of tolerance) pass
    # beyond the ends of some of the short paths
    src = nearly_touching_paths(tmp_path / "near.gpkg", 0.005)
    r = report(tmp_path, "-route", src, "-route_layer", "route", src)
    x = r["new_crossings"]
    assert x["line_features"] == 40 and x["tolerance"] == 0.1
    assert x["count"] == 16 and x["closer_than_tolerance"] == 16
    assert all(pair[:3] == ["paths", 1, "paths"] and pair[4] == 0.005
               for pair in x["first"])
    _, err = run_ok("-route", src, "-route_layer", "route", "-report",
                    tmp_path / "r2.json", tmp_path / "out2.gpkg", src)
    assert ("of these, 16 crossings and 0 invalid polygons come from parts closer "
            "than the densify tolerance (0.1) before") in err
    # a tolerance below the gaps keeps them apart
    r = report(tmp_path, "-route", src, "-route_layer", "route", "-densify", "0.001",
               "-overwrite", src)
    assert r["new_crossings"]["count"] == 0
    assert r["new_crossings"]["closer_than_tolerance"] == 0


def test_lines_farther_apart_than_the_tolerance_do_not_cross(tmp_path):
    src = nearly_touching_paths(tmp_path / "near.gpkg", 0.12)
    r = report(tmp_path, "-route", src, "-route_layer", "route", src)
    assert r["new_crossings"]["line_features"] == 40
    assert r["new_crossings"]["count"] == 0


def warped_legs(out, layer, ridge_x):
    """The warped vertices of the U-turn route in layer of out left of the
    ridge x = ridge_x above its connecting leg, and the least distance
    between them and those right of it."""
    ds = ogr.Open(str(out))
    feature = ds.GetLayerByName(layer).GetNextFeature()
    pts = feature.GetGeometryRef().GetPoints()
    left = [p for p in pts if p[0] < ridge_x and p[1] > 5800340]
    right = [p for p in pts if p[0] > ridge_x and p[1] > 5800340]
    assert left and right
    return left, min(math.hypot(a[0] - b[0], a[1] - b[1]) for a in left for b in right)


@pytest.mark.parametrize("option", [[], ["-legs", "auto"], ["-legs", "separate"],
                                    ["-separate_legs"]])
def test_separate_legs_moves_close_legs_apart(tmp_path, option):
    r = report(tmp_path, "-route_layer", "route_parallel", *option, TOWN)
    c = r["corridor_intrusions"]
    # with -keep_legs: 13 intrusions, legs 35 m apart; moving them folds
    # nothing, so the default (auto) moves them too
    assert c["count"] == 0 and c["moved_out"] == 242
    assert r["folds"]["count"] == 0 and r["new_crossings"]["count"] == 0
    assert r["folds"]["fine"]["count"] == 0
    assert r["close_legs"] == {"runs": 1, "moved_apart": 1, "pieces": 1,
                               "pieces_moved_apart": 1, "pieces_sheared": 0}
    # the legs (x = 900 and 935 before) above the short connecting leg
    left, gap = warped_legs(tmp_path / "out.gpkg", "route_parallel", 500917.5)
    assert gap >= 40.0  # the new width W1
    # along the legs' middle, each 17.5 m from the ridge (x = 917.5) goes to
    # the level map of the legs' own flow: old width the gap, new width
    # 3.6 w1 = 72 m, the paper's D across the fade 5 x 36 - 18 ln 2, c0 =
    # 0.84 x 17.5, c1 = 36; 38.79 m
    fade = 180.0 - 18.0 * math.log(2.0)
    level = fade * distortion(17.5 / fade, 0.84 * 17.5 / fade, 36.0 / fade)
    assert abs(level - 38.790) < 1e-3
    middle = [p for p in left if 5800420 < p[1] < 5800520]
    assert middle
    for p in middle:
        assert abs(p[0] - (500917.5 - level)) < 0.05


def town_with_wide_legs(path, gap):
    """The demo town with a layer route_wide: route_parallel's U-turn with
    its legs gap metres apart (x = 500900 and 500900 + gap)."""
    import shutil
    shutil.copy(TOWN, path)
    ds = ogr.Open(str(path), 1)
    srs = ds.GetLayerByName("route_parallel").GetSpatialRef()
    lyr = ds.CreateLayer("route_wide", srs, ogr.wkbLineString)
    x = 500900 + gap
    f = ogr.Feature(lyr.GetLayerDefn())
    f.SetGeometry(ogr.CreateGeometryFromWkt(
        "LINESTRING (500900 5800620,500900 5800310,%r 5800310,%r 5800620)" % (x, x)))
    lyr.CreateFeature(f)
    del f, lyr, srs  # before the dataset they belong to
    ds = None
    return path


@pytest.mark.parametrize("option", [[], ["-legs", "auto"]])
def test_legs_a_little_farther_apart_than_w1_are_moved_apart(tmp_path, option):
    # legs 45 m apart, W1 = 40 m: room for both corridors, hardly any for
    # what lies between them; in place, the route's flow leaves 328 samples
    # inside the corridor and folds 2 cells of the fine grid (both
    # confirmed); moved apart (a wide pair, tried last and checked on the
    # fine grid too), nothing is left inside and nothing folds
    src = town_with_wide_legs(tmp_path / "wide.gpkg", 45.0)
    (tmp_path / "keep").mkdir()
    keep = report(tmp_path / "keep", "-route_layer", "route_wide", "-legs", "keep", src)
    assert keep["corridor_intrusions"]["count"] == 328
    assert keep["folds"]["fine"]["count"] == 2
    assert keep["close_legs"]["runs"] == 0
    r = report(tmp_path, "-route_layer", "route_wide", *option, src)
    assert r["corridor_intrusions"]["count"] == 0
    assert r["folds"]["count"] == 0 and r["folds"]["fine"]["count"] == 0
    assert r["new_crossings"]["count"] == 0
    assert r["close_legs"] == {"runs": 1, "moved_apart": 1, "pieces": 1,
                               "pieces_moved_apart": 1, "pieces_sheared": 0}
    _, gap = warped_legs(tmp_path / "out.gpkg", "route_wide", 500922.5)
    assert gap >= 72.0  # 1.8 W1: each leg 0.9 W1 from the ridge


def test_wide_legs_whose_move_folds_the_map_stay(tmp_path):
    # legs 50 m apart: moved apart, the map folds, so they stay, and the
    # map is the one with -legs keep
    src = town_with_wide_legs(tmp_path / "wide.gpkg", 50.0)
    (tmp_path / "keep").mkdir()
    keep = report(tmp_path / "keep", "-route_layer", "route_wide", "-legs", "keep", src)
    r = report(tmp_path, "-route_layer", "route_wide", src)
    assert r["close_legs"] == {"runs": 1, "moved_apart": 0, "pieces": 1,
                               "pieces_moved_apart": 0, "pieces_sheared": 0}
    assert r["corridor_intrusions"] == keep["corridor_intrusions"]
    assert r["corridor_intrusions"]["count"] == 29
    assert r["folds"] == keep["folds"]


@pytest.mark.parametrize("option, name", [
    (["-separate_legs"], "-separate_legs"), (["-legs", "separate"], "-separate_legs"),
    (["-legs", "auto"], "-legs auto")])
def test_separate_legs_needs_the_flow_blend(tmp_path, option, name):
    rc, _, err = run("-route_layer", "route_parallel", *option, "-blend", "paper",
                     tmp_path / "out.gpkg", TOWN)
    assert rc == 1
    assert name + ": only the flow blend moves route legs" in err
    assert not (tmp_path / "out.gpkg").exists()


def test_legs_takes_auto_separate_or_keep(tmp_path):
    rc, _, err = run("-route_layer", "route_parallel", "-legs", "apart",
                     tmp_path / "out.gpkg", TOWN)
    assert rc == 1
    assert "-legs: unknown value 'apart' (known: auto, separate, keep)" in err
    assert not (tmp_path / "out.gpkg").exists()


def route_file(path, wkt, epsg=25833):
    """A GeoPackage at path with one route line (by default in EPSG:25833,
    the demo town's CRS)."""
    from osgeo import ogr, osr
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(epsg)
    ds = ogr.GetDriverByName("GPKG").CreateDataSource(str(path))
    layer = ds.CreateLayer("route", srs, ogr.wkbLineString)
    f = ogr.Feature(layer.GetLayerDefn())
    f.SetGeometry(ogr.CreateGeometryFromWkt(wkt))
    layer.CreateFeature(f)
    ds = None
    return path


def u_turn_route(path):
    """A U-turn in the demo town whose legs run 15 m apart for 300 m, its
    second leg turning north at its end: moved apart, the legs fold the
    map where the first one meets the turn."""
    return route_file(path, "LINESTRING (500400 5800400, 500700 5800400, 500700 5800415, "
                            "500400 5800415, 500400 5800600)")


def test_a_chamfered_acute_turn_is_zoomed_like_a_sharp_one(tmp_path):
    """The demo route with its 45-degree turn at Station Road drawn with a
    chamfer (the corner cut 3 m along both arms, as corners often are in
    the data): the turn is zoomed once, about the point where the arms'
    lines meet, and the map is as clear as with the sharp corner. Zoomed
    about both of the chamfer's vertices, as before, it folded 16 cells."""
    route = route_file(tmp_path / "chamfer.gpkg", (
        "LINESTRING (500300 5800310, 500300 5800500, 500300 5800665, 500300 5800690, "
        "500500 5800690, 500697 5800690, 500697.825 5800687.934, 500500 5800500, "
        "500500 5800310, 500700 5800310, 500700 5800475, 500706.47 5800475.852, "
        "500712.5 5800478.349, 500717.678 5800482.322, 500721.651 5800487.5, "
        "500724.148 5800493.53, 500725 5800500, 500800 5800500)"))
    r = report(tmp_path, "-route", route, TOWN)
    assert r["route_segments"] == 17
    assert r["corridor_intrusions"]["count"] == 0
    assert r["folds"]["count"] == 0
    # on the fine grid no cell folds, as at the sharp corner (test above;
    # 7 cells on the turn's bisector, inside the zoom's fade, before the
    # caps were smoothed across the gradient lines)
    fine = r["folds"]["fine"]
    assert fine["count"] == 0 and fine["confirmed"] == 0 and fine["within_w_old"] == 0
    assert r["new_crossings"]["count"] == 0
    assert r["polygons_made_invalid"]["count"] == 0


def legs_reports(tmp_path, route, *legs):
    """The demo town's reports along route with each -legs value of legs
    ("" for the default), in directories of their own."""
    out = []
    for k, value in enumerate(legs):
        d = tmp_path / ("legs%d" % k)
        d.mkdir()
        out.append(report(d, "-route", route, *(["-legs", value] if value else []), TOWN))
    return out


def test_auto_shears_legs_apart_where_the_legs_flow_folds_the_map(tmp_path):
    """u_turn_route's legs, 15 m apart: the legs' flow folds the map where
    the first leg meets the turn, so auto leaves that piece to the shear,
    which keeps each point's place along the ridge and moves the legs
    across it to 1.8 w1 = 36 m from the ridge: nothing between them is
    left and nothing folds, on either grid (before the shear, auto kept
    the legs: 28 intrusions, as -legs keep)."""
    from osgeo import ogr
    route = u_turn_route(tmp_path / "u_turn.gpkg")
    a, b, c = legs_reports(tmp_path, route, "", "separate", "keep")
    assert a["close_legs"] == {"runs": 1, "moved_apart": 1, "pieces": 1,
                               "pieces_moved_apart": 1, "pieces_sheared": 1}
    assert a["corridor_intrusions"]["count"] == 0
    assert a["folds"]["count"] == 0 and a["folds"]["fine"]["count"] == 0
    assert a["new_crossings"]["count"] == 0
    # moved by the legs' flow: no intrusion either, but the map folds (2
    # cells and 1 intrusion before the corridor was measured along the
    # gradient lines)
    assert b["close_legs"] == {"runs": 1, "moved_apart": 1, "pieces": 1,
                               "pieces_moved_apart": 1, "pieces_sheared": 0}
    assert b["folds"]["count"] == 1 and b["corridor_intrusions"]["count"] == 0
    assert c["folds"]["count"] == 0 and c["corridor_intrusions"]["count"] == 28
    # half way along, the warped legs are 72 m apart, the ridge where it was
    out = tmp_path / "c.gpkg"
    rc, _, err = run("-route", route, out, TOWN)
    assert rc == 0, err
    assert "close legs: 1 of 1 runs moved apart (1 of 1 pieces, 1 of them sheared)\n" in err
    ds = ogr.Open(str(out))
    layer = ds.GetLayerByName("route_2")  # the demo town has a layer "route"
    feature = layer.GetNextFeature()
    across = ogr.CreateGeometryFromWkt("LINESTRING (500550 5800300, 500550 5800500)")
    meets = feature.GetGeometryRef().Intersection(across)
    ys = sorted(meets.GetGeometryRef(k).GetY() for k in range(meets.GetGeometryCount()))
    assert ys == pytest.approx([5800407.5 - 36.0, 5800407.5 + 36.0], abs=1e-6)


def test_auto_moves_the_pieces_of_a_run_that_fold_nothing(tmp_path):
    """A U-turn like u_turn_route's whose legs, 15 m apart, bend by 11
    degrees half way: the ridge between them has two pieces. Moved apart
    whole, they fold the map where the first leg meets the turn north, as
    u_turn_route's do; auto keeps that piece where it is and moves the
    other (before pieces, it kept the whole run: 41 intrusions)."""
    route = route_file(tmp_path / "bent_u.gpkg", (
        "LINESTRING (500400 5800400, 500550 5800400, 500700 5800430, 500700 5800445, "
        "500550 5800415, 500400 5800415, 500400 5800600)"))
    a, b, c = legs_reports(tmp_path, route, "", "separate", "keep")
    assert a["close_legs"] == {"runs": 1, "moved_apart": 1, "pieces": 2,
                               "pieces_moved_apart": 1, "pieces_sheared": 0}
    assert a["folds"]["count"] == 0 and a["corridor_intrusions"]["count"] == 18
    assert b["close_legs"]["pieces_moved_apart"] == 2
    # (2 folded cells before the corridor was measured along the lines)
    assert b["folds"]["count"] == 1 and b["corridor_intrusions"]["count"] == 0
    assert c["close_legs"]["runs"] == 0
    assert c["folds"]["count"] == 0 and c["corridor_intrusions"]["count"] == 41
    rc, _, err = run("-route", route, tmp_path / "d.gpkg", TOWN)
    assert rc == 0, err
    assert ("close legs: 1 of 1 runs moved apart (1 of 2 pieces); moving the others "
            "folds the map, -legs separate moves them all") in err


def test_auto_moves_legs_near_folds_that_are_not_theirs(tmp_path):
    """The narrow V-shaped U-turn below with two focus points 20 m apart
    next to its open end: the paper's blend between the two folds 16
    cells whether the legs move or not. Those folds are not the legs', so
    auto moves them apart, as -legs separate does (before, it kept both
    pieces for the points' folds: 19 intrusions, as -legs keep)."""
    route = route_file(tmp_path / "v_u.gpkg", (
        "LINESTRING (500400 5800320, 500700 5800392, 500700 5800408, 500400 5800480)"))
    points = ["-focus_point", "500450", "5800400", "5", "40",
              "-focus_point", "500470", "5800400", "5", "40"]
    reports = {}
    for value in ("auto", "keep", "separate"):
        (tmp_path / value).mkdir()
        reports[value] = report(tmp_path / value, "-route", route, "-legs", value,
                                *points, TOWN)
    a, k, s = reports["auto"], reports["keep"], reports["separate"]
    # (19 before the corridor was measured along the gradient lines, 14
    # before the corridor's correction, 13 before it had more room)
    assert k["folds"]["count"] == 16 and k["corridor_intrusions"]["count"] == 12
    assert k["close_legs"]["runs"] == 0
    # the V's wide end (legs more than W1 apart) is a wide pair of its own,
    # which stays: moved too, as -legs separate does, it folds 283 cells
    # of the fine grid instead of 276 (280 while wide pairs reached only
    # 2.75 w1; 1 run of 2 pieces before wide pairs)
    assert a["close_legs"] == {"runs": 2, "moved_apart": 1, "pieces": 3,
                               "pieces_moved_apart": 2, "pieces_sheared": 0}
    assert a["folds"]["fine"]["count"] == 276 and s["folds"]["fine"]["count"] == 283
    # (2 before the corridor was measured along the gradient lines)
    assert a["corridor_intrusions"]["count"] == 0
    # the same cells fold, the points' own
    assert a["folds"]["count"] == 16 and a["folds"]["first"] == k["folds"]["first"]
    assert (a["folds"]["first"], a["corridor_intrusions"]["count"]) == \
        (s["folds"]["first"], s["corridor_intrusions"]["count"])


def test_the_legs_of_a_narrow_v_shaped_u_turn_are_moved_apart(tmp_path):
    """A U-turn whose legs diverge by 30 degrees from a 16 m connecting leg
    (the sides of a narrow V): within 40 degrees of running the opposite
    way, its legs pair and move apart. With 20 degrees, as before, they did
    not: what lies between them stayed inside both corridors."""
    route = route_file(tmp_path / "v_u.gpkg", (
        "LINESTRING (500400 5800320, 500700 5800392, 500700 5800408, 500400 5800480)"))
    a, b = legs_reports(tmp_path, route, "", "keep")
    # the V's wide end is a wide pair of its own, which stays: moving it
    # folds the map (1 run of 1 piece before wide pairs, the same map)
    assert a["close_legs"] == {"runs": 2, "moved_apart": 1, "pieces": 2,
                               "pieces_moved_apart": 1, "pieces_sheared": 0}
    # (4 before the corridor was measured along the gradient lines)
    assert a["corridor_intrusions"]["count"] == 0 and a["folds"]["count"] == 0
    # (37 before the corridor was measured along the gradient lines, 28
    # before the corridor's correction had more room)
    assert b["corridor_intrusions"]["count"] == 27 and b["folds"]["count"] == 0
    # the same V closed at one vertex is an acute turn of 30 degrees: its
    # arms keep their places (the zoom opens it), 1 intrusion left
    turn = route_file(tmp_path / "v.gpkg", (
        "LINESTRING (500400 5800320, 500700 5800400, 500400 5800480)"))
    (tmp_path / "v").mkdir()
    c = report(tmp_path / "v", "-route", turn, TOWN)
    assert c["close_legs"]["runs"] == 0
    assert c["corridor_intrusions"]["count"] == 1 and c["folds"]["count"] == 0


def test_the_summary_says_which_legs_moved(tmp_path):
    rc, _, err = run("-route_layer", "route_parallel", tmp_path / "out.gpkg", TOWN)
    assert rc == 0, err
    assert "close legs: 1 of 1 runs moved apart (1 of 1 pieces)\n" in err
    rc, _, err = run("-route_layer", "route", tmp_path / "out2.gpkg", TOWN)
    assert rc == 0, err
    assert "close legs" not in err


def test_the_summary_says_which_acute_turns_were_zoomed(tmp_path):
    """A zigzag route of three 60-degree turns far apart: the first with
    straight arms of 400 m (zoomed in full), the second with an arm that
    bends away 90 m from it (within the full zoom's reach of 132 m, beyond
    the half zoom's 72 m: zoomed by half), the third 15 m before the route's
    end (left to the flow)."""
    x0, y0 = 500000.0, 5800000.0
    pts = [(0.0, 0.0), (400.0, 0.0)]
    c60, s60 = math.cos(math.radians(120)), math.sin(math.radians(120))
    pts.append((pts[-1][0] + 400.0 * c60, pts[-1][1] + 400.0 * s60))
    pts.append((pts[-1][0] + 90.0, pts[-1][1]))
    a = math.radians(70.0)
    pts.append((pts[-1][0] + 200.0 * math.cos(a), pts[-1][1] + 200.0 * math.sin(a)))
    b = math.radians(190.0)
    pts.append((pts[-1][0] + 15.0 * math.cos(b), pts[-1][1] + 15.0 * math.sin(b)))
    wkt = "LINESTRING (%s)" % ", ".join("%r %r" % (x0 + x, y0 + y) for x, y in pts)
    src = write_layers(tmp_path / "zigzag.gpkg", [
        {"name": "route", "geom": ogr.wkbLineString, "srs": 25833,
         "features": [{"wkt": wkt}]}])
    frame = [x0 - 500, y0 - 500, x0 + 1000, y0 + 1100]
    rc, _, err = run("-route_layer", "route", "-frame", *frame, "-report",
                     tmp_path / "r.json", tmp_path / "out.gpkg", src)
    assert rc == 0, err
    assert ("acute turns: 2 of 3 zoomed (1 of them by half); the others are left to the "
            "flow (their zoom would bend the route, pass an arm's end, reach the frame's "
            "border or meet another zoom)\n") in err
    with open(tmp_path / "r.json", encoding="utf-8") as fh:
        r = json.load(fh)
    assert r["acute_turns"] == {"found": 3, "zoomed": 2, "zoomed_by_half": 1}
    # -turns none: found none (nothing looked for)
    rc, _, err = run("-route_layer", "route", "-frame", *frame, "-turns", "none",
                     "-report", tmp_path / "r2.json", tmp_path / "out2.gpkg", src)
    assert rc == 0, err
    assert "acute turns" not in err
    with open(tmp_path / "r2.json", encoding="utf-8") as fh:
        assert json.load(fh)["acute_turns"] == {"found": 0, "zoomed": 0, "zoomed_by_half": 0}


def test_keep_legs_with_the_paper_blend_is_the_paper_model(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    a = report(tmp_path / "a", "-route_layer", "route_parallel", "-blend", "paper", TOWN)
    b = report(tmp_path / "b", "-route_layer", "route_parallel", "-blend", "paper",
               "-keep_legs", TOWN)
    assert a["blend"] == b["blend"] == "paper"
    assert a["corridor_intrusions"]["count"] == b["corridor_intrusions"]["count"] == 37


def test_roundabouts_none_lets_the_flow_push_the_ring_off_the_route(tmp_path):
    r = report(tmp_path, "-route_layer", "route", "-roundabouts", "none", TOWN)
    c = r["corridor_intrusions"]
    assert c["samples"] == 14114 and c["count"] == 0 and c["moved_out"] == 864
    assert r["roundabouts"]["count"] == 0
    ds = ogr.Open(str(tmp_path / "out.gpkg"))
    layer = ds.GetLayerByName("streets")
    feature = layer.GetFeature(68)
    pts = feature.GetGeometryRef().GetPoints()
    centre = (500700.0, 5800500.0)
    radii = [math.hypot(p[0] - centre[0], p[1] - centre[1]) for p in pts]
    # the arc on the route stays at 25 m, the rest is pushed away from it
    assert min(radii) < 25.01 and max(radii) > 28.0


def test_an_unknown_roundabouts_value_fails(tmp_path):
    rc, _, err = run("-route_layer", "route", "-roundabouts", "round", tmp_path / "out.gpkg",
                     TOWN)
    assert rc == 1
    assert "-roundabouts: unknown value 'round' (known: enlarge, keep, none)" in err
    assert not (tmp_path / "out.gpkg").exists()


GAERTNERPLATZ_HALF = "osm_id = '3810307'"


@pytest.mark.parametrize("blend", ["flow", "paper"])
def test_munich_gaertnerplatz_drawn_as_two_ways(tmp_path, blend):
    """Gärtnerplatz, a roundabout of radius ~35 m drawn as two ways of about
    half its ring each; the route runs along one of them. The two are
    joined into one ring: the flow keeps it round, the paper's model does
    not (-roundabouts none lets the flow push the other half off: spread
    0.72)."""
    if not MUNICH.exists():
        pytest.skip("no shared Munich data")
    r = report(tmp_path, "-route", MUNICH, "-route_layer", "lines", "-route_where",
               GAERTNERPLATZ_HALF, "-blend", blend, "-roundabouts", "keep", MUNICH,
               timeout=300)
    rb = r["roundabouts"]
    assert rb["count"] == 1
    assert sorted(f["fid"] for f in rb["kept"][0]["features"]) == [3810307, 160527471]
    assert abs(rb["kept"][0]["spread_before"] - 0.003324) < 1e-6
    if blend == "flow":
        assert abs(rb["kept"][0]["spread_after"] - rb["kept"][0]["spread_before"]) < 1e-6
        # what lies on the island stays on it, inside the corridor
        assert r["corridor_intrusions"]["count"] == 535
    else:
        assert abs(rb["kept"][0]["spread_after"] - 0.1749) < 0.0005
        assert r["corridor_intrusions"]["count"] == 367
    assert r["folds"]["count"] == 0
    assert r["new_crossings"]["count"] == 0


# A derived walk across Gärtnerplatz (EPSG:25832, rounded to 0.1 m): south
# along Klenzestraße, west round the outer path of the roundabout, across
# its road and east round the inner path, then north-east.
GAERTNERPLATZ_WALK = (
    "LINESTRING (691674.4 5334347.1, 691673.3 5334321.5, 691673.0 5334317.9, "
    "691673.0 5334316.2, 691672.8 5334314.4, 691672.8 5334312.7, 691672.6 5334308.4, "
    "691672.3 5334302.7, 691666.2 5334175.7, 691663.1 5334175.9, 691660.1 5334175.7, "
    "691657.1 5334175.3, 691654.2 5334174.5, 691651.3 5334173.4, 691648.6 5334171.9, "
    "691646.1 5334170.2, 691643.8 5334168.3, 691652.9 5334158.7, 691656.6 5334161.4, "
    "691661.0 5334162.7, 691665.5 5334162.7, 691669.8 5334161.2, 691673.5 5334158.4, "
    "691682.4 5334168.0, 691727.8 5334212.8, 691777.0 5334261.7)")


def test_close_legs_along_a_roundabout_keep_it_round(tmp_path):
    """The walk runs along two rings of Gärtnerplatz 14 m apart, the road
    and the path round the fountain inside it: close legs. Moved apart,
    they bent both rings (spread 1.146 and 0.136 after, 0.003 before).
    Legs along a roundabout's ring no longer pair: no run of close legs.
    The two rings have one centre (0.5 m apart), so they are enlarged
    together along the rays from it: the path's inner band, its outer
    band and the road's inner band each widen from w0 to w1, the path
    moves out by 16 m (14 m to 30 m) and the road by 48 m (28 m to 76 m),
    and the fountain and what lies between the rings leave the corridor:
    86 intrusions, where 502 stayed with the road enlarged alone (the
    path could not be: the radial shift would push the route's arc along
    the road sideways). Both rings stay round: the path's spread rises
    from 0.0034 to 0.010 only because the output's densified vertices
    show the sagitta (0.19 m) of its chords, which the radial shift keeps
    while the ring doubles."""
    if not MUNICH.exists():
        pytest.skip("no shared Munich data")
    route = route_file(tmp_path / "walk.gpkg", GAERTNERPLATZ_WALK, epsg=25832)
    _, err = run_ok("-route", route, "-t_srs", "EPSG:25832", "-report",
                    tmp_path / "report.json", tmp_path / "out.gpkg", MUNICH, timeout=300)
    assert ("  roundabouts: 2 kept round, 2 with something on the island, 2 of them "
            "enlarged (2 together, nested about one centre)\n") in err
    with open(tmp_path / "report.json", encoding="utf-8") as fh:
        r = json.load(fh)
    assert r["working_crs"] == "EPSG:25832" and r["route_segments"] == 25
    assert r["close_legs"]["runs"] == 0 and r["close_legs"]["moved_apart"] == 0
    rb = r["roundabouts"]
    assert rb["count"] == 2
    assert (rb["with_island"], rb["enlarged"], rb["enlarged_together"]) == (2, 2, 2)
    spreads = {tuple(sorted(f["fid"] for f in k["features"])): k for k in rb["kept"]}
    assert sorted(spreads) == [(3810307, 160527471), (31795604,)]
    assert abs(spreads[(31795604,)]["spread_before"] - 0.00343) < 1e-5
    assert spreads[(31795604,)]["spread_after"] < 0.011
    assert spreads[(3810307, 160527471)]["spread_after"] < 0.005
    centre = (691662.98, 5334148.01)  # the road's fitted circle
    road = ring_radii(tmp_path / "out.gpkg", "lines", [3810307, 160527471], centre)
    path = ring_radii(tmp_path / "out.gpkg", "lines", [31795604], centre)
    assert 75.7 < min(road) and max(road) < 76.2  # 27.87-27.97 before
    assert 29.6 < min(path) and max(path) < 31.0  # 13.86-14.86 before, vertices
    # (502 with the road alone enlarged; 534 before the corridor was
    # measured along the gradient lines)
    assert r["corridor_intrusions"]["count"] == 86
    # the flow's own folds beside the roundabout, none of the legs': there
    # was 1 cell of the coarse grid at the turn north-east of it
    # (unconfirmed); 2 fine
    # cells 29 m beside the diagonal north-east of it, where the flow
    # folds between the repair's nodes with no repair there, until the
    # repair looked at the sub-cells of the cells where the flow bends
    # (docs/quality.md, "Folds between the nodes"); since the corridor is
    # measured along the gradient lines, not that coarse cell either
    assert r["folds"]["count"] == 0
    assert r["folds"]["fine"]["count"] == 0
    assert r["new_crossings"]["count"] == 0
    assert r["polygons_made_invalid"]["count"] == 0


def ring_radii(path, layer_name, fids, centre):
    ds = ogr.Open(str(path))
    layer = ds.GetLayerByName(layer_name)
    radii = []
    for fid in fids:
        feature = layer.GetFeature(fid)
        for p in feature.GetGeometryRef().GetPoints():
            radii.append(math.hypot(p[0] - centre[0], p[1] - centre[1]))
    return radii


def test_an_empty_island_is_not_enlarged(tmp_path):
    """Station Circle has nothing on its island: the default (enlarge)
    leaves it as -roundabouts keep does, bit for bit."""
    run_ok("-route_layer", "route", tmp_path / "default.gpkg", TOWN)
    run_ok("-route_layer", "route", "-roundabouts", "keep", tmp_path / "keep.gpkg", TOWN)
    radii = ring_radii(tmp_path / "default.gpkg", "streets", [68], (500700.0, 5800500.0))
    assert max(abs(r - 25.0) for r in radii) < 0.05
    da, db = ogr.Open(str(tmp_path / "default.gpkg")), ogr.Open(str(tmp_path / "keep.gpkg"))
    for name in ("streets", "pois", "buildings"):
        a, b = da.GetLayerByName(name), db.GetLayerByName(name)
        assert [f.GetGeometryRef().ExportToWkt() for f in a] == \
            [f.GetGeometryRef().ExportToWkt() for f in b]


def test_a_roundabout_with_something_on_its_island_is_enlarged(tmp_path):
    """A fountain 6 m from Station Circle's centre: the ring moves out from
    25 m to 25 + (40 - 8) / 2 = 41 m and stays round, the fountain stays
    exactly where it is (the island is kept as it is) and out of the
    corridor, nothing folds; with -roundabouts keep the fountain stays
    inside the corridor (19 m from the route's arc, which the flow widened
    to 20 m). The moved ring changes the flow far from it: 2 grid cells
    folded in the wedge of the 45-degree turn 180 m away before the caps
    were smoothed across the gradient lines (docs/quality.md,
    "Roundabouts"); one cell of the fine grid still did, 70 m from the
    ring, until the repair looked at the sub-cells where the flow bends
    (docs/quality.md, "Folds between the nodes"), and since the repair's
    window grew from 3 h to 4 h ("The repair's own folds") one did, 27 m
    from the centre, between the kept island and the moved ring, until the
    corridor was measured along the gradient lines ("The corridor measured
    along the lines")."""
    town = tmp_path / "island.gpkg"
    fountain = town_with_island(TOWN, town)
    r = report(tmp_path, "-route_layer", "route", town)
    assert r["corridor_intrusions"]["count"] == 0
    assert r["folds"]["count"] == 0 and r["new_crossings"]["count"] == 0
    assert r["folds"]["fine"]["count"] == 0
    assert r["roundabouts"]["count"] == 1
    assert (r["roundabouts"]["with_island"], r["roundabouts"]["enlarged"]) == (1, 1)
    assert r["roundabouts"]["max_spread_after"] < 0.02  # 0.015: round within 1.5 %
    radii = ring_radii(tmp_path / "out.gpkg", "streets", [68], (500700.0, 5800500.0))
    assert min(radii) > 40.5 and max(radii) < 41.7
    ds = ogr.Open(str(tmp_path / "out.gpkg"))
    f = ds.GetLayerByName("pois").GetFeature(fountain)
    assert (f.GetGeometryRef().GetX(), f.GetGeometryRef().GetY()) == (500700.0, 5800494.0)
    (tmp_path / "keep").mkdir()
    keep = report(tmp_path / "keep", "-route_layer", "route", "-roundabouts", "keep", town)
    assert keep["corridor_intrusions"]["count"] == 1
    assert keep["folds"]["count"] == 0


def test_a_roundabout_the_route_passes_alongside_keeps_its_size(tmp_path):
    """The fountain on Station Circle's island, and a route that runs along
    the ring's south-east quarter and then leaves it north 2 m outside its
    east point, alongside the ring: the enlargement would push the route
    there sideways, so the ring keeps its size, and the summary says so."""
    town = tmp_path / "island.gpkg"
    town_with_island(TOWN, town)
    route = route_file(tmp_path / "route.gpkg", (
        "LINESTRING (500700 5800310, 500700 5800475, 500706.47 5800475.852, "
        "500712.5 5800478.349, 500717.678 5800482.322, 500721.651 5800487.5, "
        "500724.148 5800493.53, 500725 5800500, 500727 5800540, 500727 5800800)"))
    _, err = run_ok("-route", route, "-report", tmp_path / "report.json",
                    tmp_path / "out.gpkg", town)
    assert ("  roundabouts: 1 kept round, 1 with something on the island, 0 of them "
            "enlarged; the others keep their size (their enlargement would push the route "
            "sideways or reach the frame's border)\n") in err
    with open(tmp_path / "report.json", encoding="utf-8") as fh:
        rb = json.load(fh)["roundabouts"]
    assert (rb["count"], rb["with_island"], rb["enlarged"], rb["enlarged_together"]) == \
        (1, 1, 0, 0)
    radii = ring_radii(tmp_path / "out.gpkg", "streets", [68], (500700.0, 5800500.0))
    assert max(abs(r - 25.0) for r in radii) < 0.05


def test_munich_gaertnerplatz_enlarged(tmp_path):
    """The Gärtnerplatz ring enlarged (the default): its island's paths and
    lawns, inside the corridor when the ring keeps its radius (535 samples
    with -roundabouts keep), leave it but for 35; the ring moves out by
    16 m and is rounder than before."""
    if not MUNICH.exists():
        pytest.skip("no shared Munich data")
    r = report(tmp_path, "-route", MUNICH, "-route_layer", "lines", "-route_where",
               GAERTNERPLATZ_HALF, MUNICH, timeout=300)
    # (34 before the corridor was measured along the gradient lines)
    assert r["corridor_intrusions"]["count"] == 35
    assert r["folds"]["count"] == 0
    # none of the fine grid's cells flips either (4 before, round the
    # enlarged ring: straight-edged images of a map that bends strongly
    # there, none of their sub-cells of 0.25 m turned over); the least
    # area ratio, 0.21 before the corridor's correction, is 0.15 (0.096
    # before the correction had more room: its guard, which lets it shrink
    # a cell to 0.4 of its area, then took other pushes away)
    assert r["folds"]["fine"]["count"] == 0 and r["folds"]["fine"]["least_area_ratio"] > 0.14
    assert r["new_crossings"]["count"] == 0
    assert r["polygons_made_invalid"]["count"] == 0
    rb = r["roundabouts"]["kept"][0]
    assert rb["spread_after"] < rb["spread_before"]


def test_the_crossings_layer_locates_each_new_crossing(tmp_path):
    """-conflicts writes each new crossing as a point where the warped lines
    meet (layer crossings: both lines and their distance before), and each
    polygon made invalid where GEOS finds it so (layer invalid_polygons)."""
    src = nearly_touching_paths(tmp_path / "near.gpkg", 0.005)
    out, rep = tmp_path / "out.gpkg", tmp_path / "report.json"
    run_ok("-route", src, "-route_layer", "route", "-report", rep, "-conflicts", out, src)
    with open(rep, encoding="utf-8") as fh:
        x = json.load(fh)["new_crossings"]
    ds = ogr.Open(str(out))
    crossings = ds.GetLayerByName("crossings")
    assert crossings.GetFeatureCount() == x["count"] == 16
    paths = ds.GetLayerByName("paths")
    warped = {f.GetFID(): f.GetGeometryRef().Clone() for f in paths}
    listed = []
    for f in crossings:
        assert (f["layer_a"], f["fid_a"], f["layer_b"]) == ("paths", 1, "paths")
        assert f["d_before"] == pytest.approx(0.005)
        listed.append([f["layer_a"], f["fid_a"], f["layer_b"], f["fid_b"], f["d_before"]])
        point = f.GetGeometryRef()
        # on both warped lines, as written
        assert warped[f["fid_a"]].Distance(point) < 1e-6
        assert warped[f["fid_b"]].Distance(point) < 1e-6
    # the report lists the same pairs (its distances to 6 digits)
    assert [p[:4] for p in listed] == [p[:4] for p in x["first"]]
    assert [p[4] for p in listed] == pytest.approx([p[4] for p in x["first"]], rel=1e-5)
    # nothing was made invalid: the layer is there, empty
    assert ds.GetLayerByName("invalid_polygons").GetFeatureCount() == 0
