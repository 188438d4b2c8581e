"""What is written: attributes, FIDs, geometry types, Z and M, empty and
curved geometries, invalid input, coordinates against the model, and the
output CRS."""
import math

import pytest
from osgeo import ogr

from conftest import (PAPER, SEGMENT, SEGMENT_FRAME, SEGMENT_WIDTH, TOWN, TOWN_COUNTS, Model,
                      all_vertices, epsg_of, extract_layers, layer_srs, max_diff,
                      open_vector, read_features, run_ok, srs_of, summary, town_model,
                      town_route, transformer, vertices, write_layers, write_line, xy)

ROUTE_ARGS = ("-route_layer", "route")


def segment_model(damping=None):
    return Model(0, 0, 100, 64).add_line(SEGMENT, 32, 48, damping)


def layer_defn(path, name):
    ds = open_vector(path)
    lyr = ds.GetLayerByName(name)
    d = lyr.GetLayerDefn()
    fields = [(d.GetFieldDefn(i).GetName(), d.GetFieldDefn(i).GetType(),
               d.GetFieldDefn(i).GetSubType()) for i in range(d.GetFieldCount())]
    return lyr.GetGeomType(), fields, lyr.GetFIDColumn()


# ---------------------------------------------------------------------------
# Attributes, FIDs and types
# ---------------------------------------------------------------------------

def test_every_town_feature_keeps_its_fid_fields_and_values(tmp_path, town):
    out = tmp_path / "out.gpkg"
    run_ok(*ROUTE_ARGS, out, town)
    for name, count in TOWN_COUNTS.items():
        assert layer_defn(out, name) == layer_defn(town, name), name
        src = {fid: attrs for fid, attrs, _ in read_features(town, name)}
        dst = {fid: attrs for fid, attrs, _ in read_features(out, name)}
        assert len(dst) == count
        assert dst == src, name
    pois = {a["osm_id"] for _, a, _ in read_features(out, "pois")}
    assert pois == set(range(9000000001, 9000000041))  # 64-bit values intact
    nulls = [a["name"] for _, a, _ in read_features(out, "buildings")].count(None)
    assert nulls == 29


def test_fids_that_are_not_consecutive_are_kept(tmp_path):
    src = write_layers(tmp_path / "src.gpkg", [{
        "name": "pts", "geom": ogr.wkbPoint, "fields": [("tag", ogr.OFTString)],
        "features": [{"fid": fid, "wkt": f"POINT ({x} 40)", "attrs": {"tag": f"t{fid}"}}
                     for fid, x in ((17, 30), (5, 40), (99, 50), (1000000, 60))]}])
    out = tmp_path / "out.gpkg"
    run_ok("-focus_line", "20", "32", "80", "32", "32", "48", *SEGMENT_FRAME, out, src)
    got = read_features(out, "pts")
    assert sorted((fid, a["tag"]) for fid, a, _ in got) == \
        [(5, "t5"), (17, "t17"), (99, "t99"), (1000000, "t1000000")]
    assert {fid: vertices(g)[0] for fid, _, g in got} == \
        {17: (30.0, 46.0), 5: (40.0, 46.0), 99: (50.0, 46.0), 1000000: (60.0, 46.0)}


TYPED = [
    ("point", ogr.wkbPoint, "POINT (50 40)"),
    ("mpoint", ogr.wkbMultiPoint, "MULTIPOINT ((50 40), (30 10))"),
    ("line", ogr.wkbLineString, "LINESTRING (30 40, 60 50)"),
    ("mline", ogr.wkbMultiLineString, "MULTILINESTRING ((30 40, 60 50), (30 10, 70 20))"),
    ("poly", ogr.wkbPolygon, "POLYGON ((30 36, 70 36, 70 50, 30 50, 30 36), "
                             "(40 40, 40 45, 50 45, 40 40))"),
    ("mpoly", ogr.wkbMultiPolygon, "MULTIPOLYGON (((30 36, 70 36, 70 50, 30 36)), "
                                   "((30 10, 40 10, 40 20, 30 10)))"),
    ("gc", ogr.wkbGeometryCollection,
     "GEOMETRYCOLLECTION (POINT (50 40), LINESTRING (30 10, 70 20))"),
    ("pointz", ogr.wkbPoint25D, "POINT Z (50 40 7)"),
    ("linem", ogr.wkbLineStringM, "LINESTRING M (30 40 1, 60 50 2)"),
    ("polyzm", ogr.wkbPolygonZM, "POLYGON ZM ((30 36 1 2, 70 36 3 4, 70 50 5 6, 30 36 1 2))"),
    ("mixed", ogr.wkbUnknown, "POINT (50 54)"),
]


def test_geometry_types_are_kept_and_coordinates_follow_the_model(tmp_path):
    layers = [{"name": "route", "geom": ogr.wkbLineString,
               "features": [{"wkt": "LINESTRING (20 32, 80 32)"}]}]
    layers += [{"name": n, "geom": t, "features": [{"wkt": w}]} for n, t, w in TYPED]
    layers[-1]["features"].append({"wkt": "LINESTRING (30 40, 60 50)"})
    src = write_layers(tmp_path / "src.gpkg", layers)
    out = tmp_path / "out.gpkg"
    run_ok(*ROUTE_ARGS, *SEGMENT_FRAME, *SEGMENT_WIDTH, "-densify", "NONE", *PAPER, out, src)
    model = segment_model()
    ds_in, ds_out = open_vector(src), open_vector(out)
    for name, gtype, _ in TYPED:
        lin, lout = ds_in.GetLayerByName(name), ds_out.GetLayerByName(name)
        assert lout.GetGeomType() == gtype, name
        for fin, fout in zip(lin, lout):
            gin, gout = fin.GetGeometryRef(), fout.GetGeometryRef()
            assert gout.GetGeometryType() == gin.GetGeometryType(), name
            want = [model.warp(*p) for p in vertices(gin)]
            assert max_diff(vertices(gout), want) < 1e-9, name
            if gin.Is3D() or gin.IsMeasured():
                assert [p[2:] for p in vertices(gout, zm=True)] == \
                    [p[2:] for p in vertices(gin, zm=True)], name
        assert lout.GetFeatureCount() == lin.GetFeatureCount()
    assert max_diff(xy(out, "point"), [(50.0, 46.0)]) < 1e-9


def test_z_and_m_are_kept_and_interpolated_on_inserted_vertices(tmp_path):
    src = write_layers(tmp_path / "src.gpkg", [
        {"name": "route", "geom": ogr.wkbLineString,
         "features": [{"wkt": "LINESTRING (20 32, 80 32)"}]},
        {"name": "zm", "geom": ogr.wkbLineStringZM,
         "features": [{"wkt": "LINESTRING ZM (30 36 100 1000, 70 60 200 2000)"}]},
        {"name": "pzm", "geom": ogr.wkbPointZM,
         "features": [{"wkt": "POINT ZM (50 40 -3.5 12.25)"}]}])
    out = tmp_path / "out.gpkg"
    run_ok(*ROUTE_ARGS, *SEGMENT_FRAME, *SEGMENT_WIDTH, *PAPER, out, src)
    pts = vertices(read_features(out, "zm")[0][2], zm=True)
    assert len(pts) > 4  # densified: the line became a curve
    model = segment_model()
    assert pts[0] == pytest.approx((30.0, 39.5, 100.0, 1000.0), abs=1e-9)
    assert pts[-1] == pytest.approx((*model.warp(70, 60), 200.0, 2000.0), abs=1e-9)
    for x, y, z, m in pts:
        # in the core of a horizontal segment points move straight up, so
        # x tells where on the input edge a vertex comes from
        t = (x - 30.0) / 40.0
        assert 0.0 <= t <= 1.0
        assert y == pytest.approx(model.warp(x, 36 + 24 * t)[1], abs=1e-9)
        assert z == pytest.approx(100 + 100 * t, abs=1e-9)
        assert m == pytest.approx(1000 + 1000 * t, abs=1e-9)
    assert vertices(read_features(out, "pzm")[0][2], zm=True) == \
        [(50.0, pytest.approx(46.0, abs=1e-9), -3.5, 12.25)]


def test_empty_and_null_geometries_are_kept(tmp_path):
    src = write_layers(tmp_path / "src.gpkg", [
        {"name": "route", "geom": ogr.wkbLineString,
         "features": [{"wkt": "LINESTRING (20 32, 80 32)"}]},
        {"name": "things", "geom": ogr.wkbUnknown, "fields": [("tag", ogr.OFTString)],
         "features": [{"fid": 3, "wkt": "LINESTRING EMPTY", "attrs": {"tag": "line"}},
                      {"fid": 4, "wkt": "POLYGON EMPTY", "attrs": {"tag": "poly"}},
                      {"fid": 5, "wkt": "MULTIPOINT EMPTY", "attrs": {"tag": "mpoint"}},
                      {"fid": 6, "attrs": {"tag": "null"}},
                      {"fid": 7, "wkt": "POINT (50 40)", "attrs": {"tag": "point"}}]}])
    out = tmp_path / "out.gpkg"
    _, err = run_ok(*ROUTE_ARGS, *SEGMENT_FRAME, *SEGMENT_WIDTH, *PAPER, out, src)
    got = {fid: (a["tag"], g) for fid, a, g in read_features(out, "things")}
    assert sorted(got) == [3, 4, 5, 6, 7]
    for fid, wkt in ((3, "LINESTRING EMPTY"), (4, "POLYGON EMPTY"), (5, "MULTIPOINT EMPTY")):
        assert got[fid][1] is not None and got[fid][1].IsEmpty()
        assert got[fid][1].ExportToIsoWkt() == wkt
    assert got[6] == ("null", None)
    assert vertices(got[7][1]) == [(50.0, 46.0)]
    assert summary(err)["features"] == 6


@pytest.mark.parametrize("wkt,linear", [
    ("CIRCULARSTRING (30 40, 50 50, 70 40)", ogr.wkbLineString),
    ("COMPOUNDCURVE (CIRCULARSTRING (30 40, 50 50, 70 40), (70 40, 75 45))",
     ogr.wkbLineString),
    ("CURVEPOLYGON (CIRCULARSTRING (40 40, 60 40, 40 40))", ogr.wkbPolygon),
    ("MULTICURVE (CIRCULARSTRING (30 40, 50 50, 70 40), (30 10, 40 20))",
     ogr.wkbMultiLineString),
], ids=["circularstring", "compoundcurve", "curvepolygon", "multicurve"])
def test_curves_are_linearised_then_warped(tmp_path, wkt, linear):
    curve = ogr.CreateGeometryFromWkt(wkt)
    src = write_layers(tmp_path / "src.gpkg", [
        {"name": "route", "geom": ogr.wkbLineString,
         "features": [{"wkt": "LINESTRING (20 32, 80 32)"}]},
        {"name": "curve", "geom": curve.GetGeometryType(), "features": [{"wkt": wkt}]}])
    out = tmp_path / "out.gpkg"
    run_ok(*ROUTE_ARGS, *SEGMENT_FRAME, *SEGMENT_WIDTH, "-densify", "NONE", *PAPER, out, src)
    ds = open_vector(out)
    assert ds.GetLayerByName("curve").GetGeomType() == linear
    g = read_features(out, "curve")[0][2]
    assert g.GetGeometryType() == linear
    assert not g.HasCurveGeometry()
    flat = curve.GetLinearGeometry()
    assert len(vertices(flat)) > 10
    model = segment_model()
    assert max_diff(vertices(g), [model.warp(*p) for p in vertices(flat)]) < 1e-9


def test_layers_without_geometry_are_copied(tmp_path):
    src = write_layers(tmp_path / "src.gpkg", [
        {"name": "route", "geom": ogr.wkbLineString,
         "features": [{"wkt": "LINESTRING (20 32, 80 32)"}]},
        {"name": "table", "geom": ogr.wkbNone, "srs": None,
         "fields": [("v", ogr.OFTInteger), ("label", ogr.OFTString)],
         "features": [{"fid": 10 + i, "attrs": {"v": i * 10, "label": f"row {i}"}}
                      for i in range(3)]}])
    out = tmp_path / "out.gpkg"
    run_ok(*ROUTE_ARGS, *SEGMENT_FRAME, *SEGMENT_WIDTH, out, src)
    assert layer_defn(out, "table")[0] == ogr.wkbNone
    assert [(fid, a) for fid, a, _ in read_features(out, "table")] == [
        (10, {"v": 0, "label": "row 0"}), (11, {"v": 10, "label": "row 1"}),
        (12, {"v": 20, "label": "row 2"})]


# ---------------------------------------------------------------------------
# Coordinates
# ---------------------------------------------------------------------------

def test_densified_streets_follow_the_warped_curve_within_the_tolerance(tmp_path, town):
    out = tmp_path / "out.gpkg"
    run_ok(*ROUTE_ARGS, *PAPER, out, town)
    model = town_model()
    src, dst = all_vertices(town, ["streets"])["streets"], \
        all_vertices(out, ["streets"])["streets"]
    worst = 0.0
    inserted = 0
    for a, b in zip(src, dst):
        warped = [model.warp(*p) for p in a]
        # every input vertex is kept, warped, in order
        k = 0
        for w in warped:
            while k < len(b) and max_diff([b[k]], [w]) > 1e-6:
                k += 1
            assert k < len(b), "an input vertex is missing from the output"
        inserted += len(b) - len(a)
        line = ogr.Geometry(ogr.wkbLineString)
        for x, y in b:
            line.AddPoint_2D(x, y)
        pt = ogr.Geometry(ogr.wkbPoint)
        for (x0, y0), (x1, y1) in zip(a, a[1:]):
            for i in range(1, 32):
                t = i / 32.0
                pt.SetPoint_2D(0, *model.warp(x0 + t * (x1 - x0), y0 + t * (y1 - y0)))
                worst = max(worst, pt.Distance(line))
    assert inserted > 200
    assert worst <= 0.1 + 1e-9, f"the warped curve is {worst} m from the output"


def test_route_itself_does_not_move(tmp_path, town):
    out = tmp_path / "out.gpkg"
    run_ok(*ROUTE_ARGS, out, town)
    assert vertices(read_features(out, "route")[0][2]) == town_route()


def test_pois_on_the_route_stay_and_pois_beside_it_move_away(tmp_path, town):
    out = tmp_path / "out.gpkg"
    run_ok(*ROUTE_ARGS, out, town)
    route = ogr.CreateGeometryFromWkt(read_features(town, "route")[0][2].ExportToWkt())
    before = {a["osm_id"]: (a["kind"], vertices(g)[0]) for _, a, g in read_features(town, "pois")}
    after = {a["osm_id"]: vertices(g)[0] for _, a, g in read_features(out, "pois")}

    def dist(p):
        pt = ogr.Geometry(ogr.wkbPoint)
        pt.AddPoint_2D(*p)
        return pt.Distance(route)

    on = [k for k, (_, p) in before.items() if dist(p) < 1e-9]
    beside = [k for k, (_, p) in before.items() if 1.0 < dist(p) < 3.5]
    assert len(on) >= 10 and len(beside) >= 3
    # every POI on the route stays on it; those within reach of the zoom of
    # the 45-degree turn at (500700, 5800690) slide along it, the rest stay
    slid = 0
    for k in on:
        assert dist(after[k]) < 1e-6
        if max_diff([after[k]], [before[k][1]]) >= 1e-6:
            x, y = before[k][1]
            assert math.hypot(x - 500700.0, y - 5800690.0) < 170.0, k
            slid += 1
    assert 1 <= slid < len(on)
    for k in beside:
        d0, d1 = dist(before[k][1]), dist(after[k])
        assert d1 > 2.5 * d0, (k, d0, d1)  # the 4 m half-corridor became 20 m


def test_a_point_at_the_end_of_a_slanted_route_does_not_move(tmp_path):
    # (22, 17) is the end B of A-B; rounding puts its foot a hair beyond B,
    # into the damping section, where |sin tau| = r / |P - B| is 0/0
    src = write_layers(tmp_path / "src.gpkg", [
        {"name": "route", "geom": ogr.wkbLineString,
         "features": [{"wkt": "LINESTRING (10 10, 22 17)"}]},
        {"name": "pts", "geom": ogr.wkbPoint,
         "features": [{"wkt": "POINT (22 17)"}, {"wkt": "POINT (10 10)"},
                      {"wkt": "POINT (16 13.5)"}]}])
    out = tmp_path / "out.gpkg"
    run_ok(*ROUTE_ARGS, "-frame", 0, 0, 100, 100, "-width", 2, 4, "-densify", "NONE", out,
           src)
    got = [vertices(g) if g is not None else None for _, _, g in read_features(out, "pts")]
    assert got == [[(22.0, 17.0)], [(10.0, 10.0)], [(16.0, 13.5)]]
    assert vertices(read_features(out, "route")[0][2]) == [(10.0, 10.0), (22.0, 17.0)]


def test_a_one_segment_route_copied_with_default_options_keeps_its_end(tmp_path):
    # the same end vertex, in the route layer itself, with every default
    src = write_line(tmp_path / "route.gpkg", [(10, 10), (22, 17)])
    out = tmp_path / "out.gpkg"
    _, err = run_ok(*ROUTE_ARGS, out, src)
    assert vertices(read_features(out, "route")[0][2]) == [(10.0, 10.0), (22.0, 17.0)]
    assert summary(err)["route"] == 1


def test_invalid_polygon_and_non_finite_coordinates_do_not_stop_the_run(tmp_path):
    nan = float("nan")
    bad_line = ogr.Geometry(ogr.wkbLineString)
    for x, y in ((30, 40), (nan, nan), (60, 40)):
        bad_line.AddPoint_2D(x, y)
    nan_point = ogr.Geometry(ogr.wkbPoint)
    nan_point.AddPoint_2D(nan, nan)
    src = write_layers(tmp_path / "src.gpkg", [
        {"name": "route", "geom": ogr.wkbLineString,
         "features": [{"wkt": "LINESTRING (20 32, 80 32)"}]},
        {"name": "bad", "geom": ogr.wkbUnknown, "fields": [("tag", ogr.OFTString)],
         "features": [{"wkt": "POLYGON ((40 36, 60 50, 60 36, 40 50, 40 36))",
                       "attrs": {"tag": "bowtie"}},
                      {"geometry": bad_line, "attrs": {"tag": "nan line"}},
                      {"geometry": nan_point, "attrs": {"tag": "nan point"}},
                      {"wkt": "POINT (50 40)", "attrs": {"tag": "fine"}}]}])
    out = tmp_path / "out.gpkg"
    _, err = run_ok(*ROUTE_ARGS, *SEGMENT_FRAME, *SEGMENT_WIDTH, "-densify", "NONE", *PAPER,
                    out, src)
    assert "Warning 1: 1 source polygons were invalid (written warped all the same)" in err
    assert "Warning 1: 1 vertices with NaN or infinite coordinates were left as they are" \
        in err
    assert "1 invalid source polygons, 1 non-finite vertices" in err
    s = summary(err)
    assert s["features"] == 5
    got = {a["tag"]: g for _, a, g in read_features(out, "bad")}
    assert sorted(got) == ["bowtie", "fine", "nan line", "nan point"]
    model = segment_model()
    bowtie = [(40, 36), (60, 50), (60, 36), (40, 50), (40, 36)]
    assert max_diff(vertices(got["bowtie"]), [model.warp(*p) for p in bowtie]) < 1e-9
    line = vertices(got["nan line"])
    assert len(line) == 3
    assert line[0] == pytest.approx((30.0, 46.0), abs=1e-9)
    assert math.isnan(line[1][0]) and math.isnan(line[1][1])
    assert line[2] == pytest.approx((60.0, 46.0), abs=1e-9)
    # GeoPackage stores a point of NaN as an empty point: it is written as one
    assert got["nan point"] is not None and got["nan point"].IsEmpty()
    assert vertices(got["fine"]) == [(50.0, 46.0)]


# ---------------------------------------------------------------------------
# Output CRS
# ---------------------------------------------------------------------------

def test_each_output_layer_is_in_its_source_crs(tmp_path, town):
    pois_ll = extract_layers(town, tmp_path / "pois_ll.gpkg", ["pois"], srs="EPSG:4326")
    out = tmp_path / "out.gpkg"
    _, err = run_ok(*ROUTE_ARGS, out, town, pois_ll)
    assert summary(err)["work"] == "EPSG:25833"
    for name in TOWN_COUNTS:
        assert epsg_of(layer_srs(out, name)) == 25833, name
    assert epsg_of(layer_srs(out, "pois_2")) == 4326
    assert epsg_of(layer_srs(out, "focus_lines")) == 25833
    # the same warp, seen in the other CRS
    to_ll = transformer(25833, 4326)
    want = [to_ll.TransformPoint(*p)[:2] for p in xy(out, "pois")]
    assert max_diff(xy(out, "pois_2"), want) < 1e-9


def test_t_srs_reprojects_every_output_layer(tmp_path, town):
    plain, moved = tmp_path / "plain.gpkg", tmp_path / "t_srs.gpkg"
    run_ok(*ROUTE_ARGS, plain, town)
    run_ok(*ROUTE_ARGS, "-t_srs", "EPSG:3857", moved, town)
    ct = transformer(25833, 3857)
    a, b = all_vertices(plain), all_vertices(moved)
    for name in list(TOWN_COUNTS) + ["focus_lines"]:
        assert epsg_of(layer_srs(moved, name)) == 3857, name
        for p, q in zip(a[name], b[name]):
            assert max_diff(q, [ct.TransformPoint(*v)[:2] for v in p]) < 1e-6, name


def test_geographic_source_warps_in_a_local_tm_and_comes_back_in_lonlat(tmp_path, town):
    geo = extract_layers(town, tmp_path / "geo.gpkg", ["route", "pois"], srs="EPSG:4326")
    far = (15.1, 52.42)  # about 8 km from the town
    write_layers(tmp_path / "far.gpkg", [{"name": "far", "geom": ogr.wkbPoint, "srs": 4326,
                                          "features": [{"wkt": f"POINT ({far[0]} {far[1]})"}]}])
    out = tmp_path / "out.gpkg"
    _, err = run_ok(*ROUTE_ARGS, out, geo, tmp_path / "far.gpkg")
    s = summary(err)
    assert s["work"].startswith("+proj=tmerc") and "+units=m" in s["work"]
    assert s["frame"][0] < 0 < s["frame"][2] and s["frame"][1] < 0 < s["frame"][3]
    assert epsg_of(layer_srs(out, "pois")) == 4326
    assert epsg_of(layer_srs(out, "far")) == 4326
    assert max_diff(xy(out, "far"), [far]) < 1e-9
    before, after = xy(geo, "pois"), xy(out, "pois")
    assert all(14.99 < x < 15.03 and 52.34 < y < 52.37 for x, y in after)  # lon, lat
    # distances from the route, measured in UTM
    to_utm = transformer(4326, 25833)
    route = ogr.Geometry(ogr.wkbLineString)
    for p in vertices(read_features(geo, "route")[0][2]):
        route.AddPoint_2D(*to_utm.TransformPoint(*p)[:2])

    def dist(p):
        pt = ogr.Geometry(ogr.wkbPoint)
        pt.AddPoint_2D(*to_utm.TransformPoint(*p)[:2])
        return pt.Distance(route)

    beside = [i for i, p in enumerate(before) if 1.0 < dist(p) < 3.5]
    assert len(beside) >= 3
    for i in beside:
        assert dist(after[i]) > 2.5 * dist(before[i])


def test_route_in_another_crs_than_the_sources(tmp_path, town):
    route_ll = extract_layers(town, tmp_path / "route_ll.gpkg", ["route"], srs="EPSG:4326")
    out = tmp_path / "out.gpkg"
    _, err = run_ok("-route", route_ll, "-frame", -500, -500, 500, 500, out, TOWN)
    assert summary(err)["work"].startswith("+proj=tmerc")
    assert epsg_of(layer_srs(out, "streets")) == 25833
    assert epsg_of(layer_srs(out, "route_2")) == 4326  # the -route layer, as it came
    # the corners of the sheet (the frame layer) are far from the route: they stay
    src_frame = vertices(read_features(town, "frame")[0][2])
    assert max_diff(vertices(read_features(out, "frame")[0][2]), src_frame) < 1e-6
    # and the route's own vertices, in the sources, stay where they are
    assert max_diff(vertices(read_features(out, "route")[0][2]), town_route()) < 1e-6


def test_field_types_subtypes_and_widths_are_kept(tmp_path):
    path = tmp_path / "src.gpkg"
    ds = ogr.GetDriverByName("GPKG").CreateDataSource(str(path))
    lyr = ds.CreateLayer("t", srs_of(3857), ogr.wkbPoint)
    for name, ftype, sub, width in (("b", ogr.OFTInteger, ogr.OFSTBoolean, 0),
                                    ("i16", ogr.OFTInteger, ogr.OFSTInt16, 0),
                                    ("f32", ogr.OFTReal, ogr.OFSTFloat32, 0),
                                    ("i64", ogr.OFTInteger64, ogr.OFSTNone, 0),
                                    ("d", ogr.OFTDate, ogr.OFSTNone, 0),
                                    ("dt", ogr.OFTDateTime, ogr.OFSTNone, 0),
                                    ("bin", ogr.OFTBinary, ogr.OFSTNone, 0),
                                    ("js", ogr.OFTString, ogr.OFSTJSON, 0),
                                    ("s5", ogr.OFTString, ogr.OFSTNone, 5)):
        fd = ogr.FieldDefn(name, ftype)
        fd.SetSubType(sub)
        fd.SetWidth(width)
        lyr.CreateField(fd)
    f = ogr.Feature(lyr.GetLayerDefn())
    f["b"], f["i16"], f["f32"], f["i64"], f["js"], f["s5"] = 1, -7, 1.5, 2 ** 40, '{"a": 1}', "abc"
    f.SetField("d", 2024, 2, 29, 0, 0, 0, 0)
    f.SetField("dt", 2024, 2, 29, 13, 45, 30.5, 100)
    f.SetFieldBinaryFromHexString("bin", "DEADBEEF")
    f.SetGeometry(ogr.CreateGeometryFromWkt("POINT (50 40)"))
    lyr.CreateFeature(f)
    ds = None
    out = tmp_path / "out.gpkg"
    run_ok("-focus_line", 20, 32, 80, 32, 32, 48, *SEGMENT_FRAME, out, path)

    def fields(p):
        dsp = open_vector(p)
        d = dsp.GetLayerByName("t").GetLayerDefn()
        return [(d.GetFieldDefn(i).GetName(), d.GetFieldDefn(i).GetType(),
                 d.GetFieldDefn(i).GetSubType(), d.GetFieldDefn(i).GetWidth())
                for i in range(d.GetFieldCount())]

    assert fields(out) == fields(path)
    assert read_features(out, "t")[0][1] == read_features(path, "t")[0][1]
    ds = open_vector(out)
    assert ds.GetLayerByName("t").GetNextFeature().GetFieldAsBinary("bin") == \
        b"\xde\xad\xbe\xef"
    assert xy(out, "t") == [(50.0, 46.0)]


def test_a_source_field_named_fid_does_not_stop_a_gpkg_output(tmp_path):
    # a shapefile exported from a GeoPackage often has a field "fid"; ogr2ogr
    # copies such a file into a GeoPackage (the field becomes the FID)
    shp = write_layers(tmp_path / "src.shp", [{
        "name": "src", "geom": ogr.wkbPoint,
        "fields": [("fid", ogr.OFTInteger), ("name", ogr.OFTString)],
        "features": [{"wkt": "POINT (50 40)", "attrs": {"fid": 100, "name": "x"}},
                     {"wkt": "POINT (50 54)", "attrs": {"fid": 200, "name": "y"}}]}])
    out = tmp_path / "out.gpkg"
    run_ok("-focus_line", 20, 32, 80, 32, 32, 48, *SEGMENT_FRAME, out, shp)
    got = sorted((a["name"], a.get("fid", fid), vertices(g)[0])
                 for fid, a, g in read_features(out, "src"))
    assert got == [("x", 100, (50.0, 46.0)), ("y", 200, (50.0, 60.0))]


def test_a_curved_route_is_linearised_into_route_segments(tmp_path):
    arc = "CIRCULARSTRING (20 32, 50 40, 80 32)"
    src = write_layers(tmp_path / "src.gpkg", [
        {"name": "route", "geom": ogr.wkbCircularString, "features": [{"wkt": arc}]},
        {"name": "pts", "geom": ogr.wkbPoint,
         "features": [{"wkt": "POINT (50 50)"}, {"wkt": "POINT (30 20)"}]}])
    out = tmp_path / "out.gpkg"
    _, err = run_ok(*ROUTE_ARGS, *SEGMENT_FRAME, "-width", 4, 8, *PAPER, out, src)
    flat = vertices(ogr.CreateGeometryFromWkt(arc).GetLinearGeometry())
    assert summary(err)["route"] == len(flat) - 1 == 15
    lines = [vertices(g) for _, _, g in read_features(out, "focus_lines")]
    assert max_diff([p for ln in lines for p in ln],
                    [p for a, b in zip(flat, flat[1:]) for p in (a, b)]) < 1e-9
    model = Model(0, 0, 100, 64).add_line(flat, 4, 8)
    assert max_diff(xy(out, "pts"), [model.warp(50, 50), model.warp(30, 20)]) < 1e-9
    assert xy(out, "pts")[0][1] > 50.5
