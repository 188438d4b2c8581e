"""Output and input formats, virtual file systems, several sources, OSM, and
the extra layers (route, focus_lines, focus_points, grid)."""
import gzip
import json
import zipfile

import pytest
from osgeo import gdal, ogr

from conftest import (KREMS, MUNICH, TOWN_COUNTS, TRAUMPFAD, TOWN_X0, TOWN_Y0, extract_layers,
                      layer_names, listing, max_diff, need, open_vector, read_features, run,
                      run_ok, summary, temporaries, town_route, vertices, write_line)

ROUTE_ARGS = ("-route_layer", "route")


@pytest.fixture(name="streets")
def streets_fixture(tmp_path, town):
    """streets.gpkg (the streets layer alone) and its warped reference."""
    src = extract_layers(town, tmp_path / "streets.gpkg", ["streets"])
    ref = tmp_path / "reference.gpkg"
    run_ok("-route", town, *ROUTE_ARGS, ref, src)
    return src, ref


def streets_match(out, ref, layer=None, tol=1e-6):
    got = read_features(out, layer)
    want = read_features(ref, "streets")
    assert len(got) == len(want) == 77
    for (_, ga, gg), (_, wa, wg) in zip(got, want):
        assert str(ga["name"]) == wa["name"]
        assert max_diff(vertices(gg), vertices(wg)) < tol
    return got


FORMATS = [("gpkg", "GPKG", ()), ("shp", "ESRI Shapefile", ()),
           ("geojson", "GeoJSON", ()), ("fgb", "FlatGeobuf", ("-lco", "SPATIAL_INDEX=NO")),
           ("csv", "CSV", ("-lco", "GEOMETRY=AS_WKT")), ("sqlite", "SQLite", ())]


@pytest.mark.parametrize("ext,driver,extra", FORMATS, ids=[f[0] for f in FORMATS])
def test_driver_is_guessed_from_the_extension(tmp_path, town, streets, ext, driver, extra):
    src, ref = streets
    out = tmp_path / f"out.{ext}"
    _, err = run_ok("-route", town, *ROUTE_ARGS, *extra, out, src)
    ds = open_vector(out)
    assert ds.GetDriver().ShortName == driver
    streets_match(out, ref, layer=None if ds.GetLayerCount() == 1 else "streets")
    multi = ds.GetDriver().GetMetadataItem(gdal.DCAP_MULTIPLE_VECTOR_LAYERS) == "YES"
    if multi:
        assert set(layer_names(out)) == {"streets", "route", "focus_lines"}
        assert summary(err)["layers"] == 3
    else:
        assert "the output format holds one layer" in err
        assert summary(err)["layers"] == 1
    assert temporaries(tmp_path) == []


def test_format_option_overrides_the_extension(tmp_path, town, streets):
    src, ref = streets
    out = tmp_path / "out.txt"
    run_ok("-f", "GeoJSON", "-route", town, *ROUTE_ARGS, out, src)
    assert json.loads(out.read_text())["type"] == "FeatureCollection"
    assert open_vector(out).GetDriver().ShortName == "GeoJSON"
    streets_match(out, ref)


def test_of_is_a_synonym_of_f(tmp_path, town, streets):
    src, ref = streets
    out = tmp_path / "out.data"
    run_ok("-of", "FlatGeobuf", "-lco", "SPATIAL_INDEX=NO", "-route", town, *ROUTE_ARGS, out,
           src)
    assert open_vector(out).GetDriver().ShortName == "FlatGeobuf"
    # a name without .fgb is a directory to GDAL's driver, of a file per layer
    assert sorted(p.name for p in out.iterdir()) == ["focus_lines.fgb", "route.fgb",
                                                     "streets.fgb"]
    streets_match(out, ref, "streets")


def test_gpx_waypoints_keep_their_names_and_positions(tmp_path, town):
    pois = extract_layers(town, tmp_path / "pois.gpkg", ["pois"])
    ref = tmp_path / "reference.gpkg"
    run_ok("-route", town, *ROUTE_ARGS, "-t_srs", "EPSG:4326", ref, pois)
    out = tmp_path / "out.gpx"
    run_ok("-route", town, *ROUTE_ARGS, "-t_srs", "EPSG:4326", "-dsco",
           "GPX_USE_EXTENSIONS=YES", out, pois)
    got = read_features(out, "waypoints")
    want = read_features(ref, "pois")
    assert len(got) == len(want) == 40
    assert max_diff([vertices(g)[0] for _, _, g in got],
                    [vertices(g)[0] for _, _, g in want]) < 1e-9
    # the GPX <name> of every waypoint is the poi's name
    assert [a["name"] for _, a, _ in got] == [a["name"] for _, a, _ in want]
    assert [a["ogr_kind"] for _, a, _ in got] == [a["kind"] for _, a, _ in want]


def test_csv_output_with_wkt_geometry_holds_the_warped_points(tmp_path, town):
    pois = extract_layers(town, tmp_path / "pois.gpkg", ["pois"])
    ref = tmp_path / "reference.gpkg"
    run_ok("-route", town, *ROUTE_ARGS, ref, pois)
    out = tmp_path / "out.csv"
    run_ok("-route", town, *ROUTE_ARGS, "-lco", "GEOMETRY=AS_WKT", out, pois)
    header = out.read_text().splitlines()[0]
    assert header.split(",")[:4] == ["WKT", "name", "kind", "osm_id"]
    got, want = read_features(out), read_features(ref, "pois")
    assert [int(a["osm_id"]) for _, a, _ in got] == list(range(9000000001, 9000000041))
    assert max_diff([vertices(g)[0] for _, _, g in got],
                    [vertices(g)[0] for _, _, g in want]) < 1e-6


def test_vsistdout_streams_geojson_to_stdout(tmp_path, town, streets):
    src, ref = streets
    out, err = run_ok("-f", "GeoJSON", "-route", town, *ROUTE_ARGS, "/vsistdout/", src)
    doc = json.loads(out)
    assert len(doc["features"]) == 77
    want = read_features(ref, "streets")
    for feat, (_, attrs, geom) in zip(doc["features"], want):
        assert feat["properties"]["name"] == attrs["name"]
        assert max_diff([tuple(c) for c in feat["geometry"]["coordinates"]],
                        vertices(geom)) < 1e-6
    assert "wrote /vsistdout/" in err
    assert listing(tmp_path) == ["reference.gpkg", "streets.gpkg"]


def test_vsizip_shapefile_input(tmp_path, town, streets):
    _, ref = streets
    extract_layers(town, tmp_path / "streets.shp", ["streets"], fmt="ESRI Shapefile")
    with zipfile.ZipFile(tmp_path / "streets.zip", "w") as z:
        for ext in ("shp", "shx", "dbf", "prj"):
            z.write(tmp_path / f"streets.{ext}", f"streets.{ext}")
    for name in ("streets.shp", "streets.shx", "streets.dbf", "streets.prj"):
        (tmp_path / name).unlink()
    out = tmp_path / "out.gpkg"
    run_ok("-route", town, *ROUTE_ARGS, out, f"/vsizip/{tmp_path / 'streets.zip'}")
    streets_match(out, ref, "streets")


def test_vsigzip_geojson_input(tmp_path, town, streets):
    _, ref = streets
    gj = extract_layers(town, tmp_path / "streets.geojson", ["streets"], fmt="GeoJSON")
    (tmp_path / "streets.geojson.gz").write_bytes(gzip.compress(gj.read_bytes()))
    gj.unlink()
    out = tmp_path / "out.gpkg"
    run_ok("-route", town, *ROUTE_ARGS, out, f"/vsigzip/{tmp_path / 'streets.geojson.gz'}")
    streets_match(out, ref, "streets")


def test_two_sources_with_the_same_layer_name_get_unique_names(tmp_path, town, streets):
    src, ref = streets
    out = tmp_path / "out.gpkg"
    _, err = run_ok(*ROUTE_ARGS, out, src, town)
    assert layer_names(out) == ["streets", "streets_2", "pois", "buildings", "route",
                                "route_parallel", "frame", "focus_lines"]
    streets_match(out, ref, "streets")
    streets_match(out, ref, "streets_2")
    assert summary(err)["features"] == 77 + 155


def test_route_datasource_that_is_also_a_source_is_not_copied_twice(tmp_path, town):
    out = tmp_path / "out.gpkg"
    run_ok("-route", town, *ROUTE_ARGS, out, town)
    assert layer_names(out) == list(TOWN_COUNTS) + ["focus_lines"]


def test_separate_route_datasource_is_written_as_its_own_layer(tmp_path, town, streets):
    src, _ = streets
    out = tmp_path / "out.gpkg"
    run_ok("-route", town, *ROUTE_ARGS, out, src)
    feats = read_features(out, "route")
    assert len(feats) == 1 and feats[0][1] == {"name": "route with turns"}
    assert max_diff(vertices(feats[0][2]), town_route()) < 1e-9


def test_shapefile_directory_output_holds_every_layer(tmp_path, town):
    out = tmp_path / "outdir"
    run_ok("-f", "ESRI Shapefile", *ROUTE_ARGS, out, town)
    assert out.is_dir()
    ds = open_vector(out)
    counts = {ds.GetLayer(i).GetName(): ds.GetLayer(i).GetFeatureCount()
              for i in range(ds.GetLayerCount())}
    # a directory holds several layers: the foci used are written too
    assert counts == dict(TOWN_COUNTS, focus_lines=16)
    assert sorted(p.name for p in out.glob("*.shp")) == sorted(
        f"{n}.shp" for n in list(TOWN_COUNTS) + ["focus_lines"])
    assert listing(tmp_path) == ["outdir"] + sorted(f"outdir/{p.name}" for p in out.iterdir())


def test_zipped_shapefiles_are_guessed_from_their_double_extension(tmp_path, town, streets):
    # as ogr2ogr: out.shp.zip holds a shapefile per layer, out.shz one
    out = tmp_path / "out.shp.zip"
    run_ok(*ROUTE_ARGS, out, town)
    assert [p for p in listing(tmp_path) if p.startswith("out")] == ["out.shp.zip"]
    with zipfile.ZipFile(out) as z:
        assert sorted(n for n in z.namelist() if n.endswith(".shp")) == sorted(
            f"{n}.shp" for n in list(TOWN_COUNTS) + ["focus_lines"])
    ds = open_vector(out)
    assert ds.GetDriver().ShortName == "ESRI Shapefile"
    counts = {ds.GetLayer(i).GetName(): ds.GetLayer(i).GetFeatureCount()
              for i in range(ds.GetLayerCount())}
    assert counts == dict(TOWN_COUNTS, focus_lines=16)
    one = tmp_path / "streets.shz"
    src, ref = streets
    run_ok("-route", town, *ROUTE_ARGS, one, src)
    streets_match(one, ref)
    rc, _, err = run(*ROUTE_ARGS, tmp_path / "all.shz", town)
    assert rc == 1 and "output" in err and "holds one layer, but the sources have 6" in err


def test_flatgeobuf_directory_output_holds_every_layer(tmp_path, town, streets):
    # a FlatGeobuf directory holds a layer per file, as a Shapefile one does
    out = tmp_path / "fgbdir"
    run_ok("-f", "FlatGeobuf", "-lco", "SPATIAL_INDEX=NO", *ROUTE_ARGS, out, town)
    assert sorted(p.name for p in out.iterdir()) == sorted(
        f"{n}.fgb" for n in list(TOWN_COUNTS) + ["focus_lines"])
    ds = open_vector(out)
    counts = {ds.GetLayer(i).GetName(): ds.GetLayer(i).GetFeatureCount()
              for i in range(ds.GetLayerCount())}
    assert counts == dict(TOWN_COUNTS, focus_lines=16)
    streets_match(out / "streets.fgb", streets[1])


# Fields and feature ids that the output format cannot take as they are.
# A GeoJSON layer in EPSG:25832 with list and Integer64 properties and the
# ids 0 and 1: two lines 6 and 12 m beside the middle of a route along
# y = 100, which the warp (W0 8 m, W1 40 m) pushes beyond 20 m from it.

def _route_and_lists(tmp_path):
    route = write_line(tmp_path / "route.geojson", [(689900.0, 100.0), (690100.0, 100.0)],
                       srs=25832)
    src = tmp_path / "arr.geojson"
    feats = [{"type": "Feature", "id": i,
              "properties": {"tags": ["a", "b"], "ints": [1, 2], "big": 12345678901234 + i,
                             "name": f"street {i}"},
              "geometry": {"type": "LineString", "coordinates": [[689990.0, 106.0 + 6 * i],
                                                                 [690010.0, 106.0 + 6 * i]]}}
             for i in range(2)]
    src.write_text(json.dumps({"type": "FeatureCollection", "crs": {
        "type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::25832"}},
        "features": feats}))
    return route, src


@pytest.mark.parametrize("fmt,name,big_type", [
    ("ESRI Shapefile", "outdir", "Integer64"), ("FlatGeobuf", "out.fgb", "Integer64"),
    ("MapInfo File", "out.tab", "Real")])
def test_list_fields_are_written_as_text_where_the_format_has_none(tmp_path, fmt, name,
                                                                   big_type):
    # ogr2ogr drops such fields with an error (Shapefile, MapInfo) or stops
    # at the first feature (FlatGeobuf); the values go as OGR writes them
    # as text, as the GeoPackage driver does by itself
    route, src = _route_and_lists(tmp_path)
    out = tmp_path / name
    _, err = run_ok("-route", route, "-f", fmt, out, src)
    for field, kind in (("tags", "StringList"), ("ints", "IntegerList")):
        assert (f"field '{field}' of layer 'arr' is written as String: {fmt} has no "
                f"{kind} fields") in err, err
    assert ("field 'big' of layer 'arr' is written as Real" in err) == (big_type == "Real")
    # (FlatGeobuf's spatial index orders them along a curve)
    got = sorted(read_features(out / "arr.shp" if fmt == "ESRI Shapefile" else out),
                 key=lambda f: f[1]["name"])
    assert [a["tags"] for _, a, _ in got] == ["(2:a,b)"] * 2
    assert [a["ints"] for _, a, _ in got] == ["(2:1,2)"] * 2
    assert [a["big"] for _, a, _ in got] == [12345678901234, 12345678901235]
    assert [a["name"] for _, a, _ in got] == ["street 0", "street 1"]
    ds = open_vector(out / "arr.shp" if fmt == "ESRI Shapefile" else out)
    defn = ds.GetLayer(0).GetLayerDefn()
    assert defn.GetFieldDefn(defn.GetFieldIndex("tags")).GetTypeName() == "String"
    assert defn.GetFieldDefn(defn.GetFieldIndex("big")).GetTypeName() == big_type
    assert all(min(p[1] for p in g.GetPoints()) > 120.0 for _, _, g in got)


def test_fields_a_fixed_schema_cannot_create_are_left_out_with_a_warning(tmp_path):
    # DXF has fixed fields: the geometries are written, the fields named
    route, src = _route_and_lists(tmp_path)
    out = tmp_path / "out.dxf"
    _, err = run_ok("-route", route, out, src)
    for field in ("tags", "ints", "big", "name"):
        assert f"field '{field}' of layer 'arr' is left out: DXF layer does not support" \
            in err, err
    got = read_features(out)
    assert len(got) == 2
    assert all(min(p[1] for p in g.GetPoints()) > 120.0 for _, _, g in got)


def test_feature_ids_the_output_refuses_are_renumbered(tmp_path):
    # an OpenFileGDB table numbers its features from 1; a GeoJSON (or
    # Shapefile) source from 0
    route, src = _route_and_lists(tmp_path)
    out = tmp_path / "out.gdb"
    _, err = run_ok("-route", route, out, src)
    assert ("layer 'arr': the output did not take feature 0's id (Only 32 bit positive "
            "integers FID supported by FileGDB); its features get new ids from there on") \
        in err, err
    assert err.count("the output did not take feature") == 2  # arr and the route
    got = read_features(out, "arr")
    assert [(fid, a["name"], a["big"]) for fid, a, _ in got] == [
        (1, "street 0", 12345678901234), (2, "street 1", 12345678901235)]
    assert all(min(p[1] for p in g.GetGeometryRef(0).GetPoints()) > 120.0
               for _, _, g in got)
    assert len(read_features(out, "route")) == 1


def test_files_a_driver_writes_beside_the_dataset_are_renamed_with_it(tmp_path):
    # GML writes its schema as out.xsd beside out.gml, which GDAL's list of
    # the dataset's files leaves out: it was left under the temporary name
    route, src = _route_and_lists(tmp_path)
    run_ok("-route", route, tmp_path / "out.gml", src)
    assert [p for p in listing(tmp_path) if p.startswith("out.")] == ["out.gml", "out.xsd"]
    assert 'schemaLocation="http://ogr.maptools.org/ out.xsd"' in (
        tmp_path / "out.gml").read_text()
    assert [a["name"] for _, a, _ in read_features(tmp_path / "out.gml")] == [
        "street 0", "street 1"]


def test_a_mapinfo_table_that_fails_half_way_leaves_none_of_its_files(tmp_path):
    # a table is four files (.tab, .dat, .id, .map); the source breaks off
    # after 2,500 features
    route = write_line(tmp_path / "route.geojson", [(689900.0, 100.0), (690100.0, 100.0)],
                       srs=25832)
    lines = [json.dumps({"type": "Feature", "properties": {"n": i}, "geometry": {
        "type": "Point", "coordinates": [690000.0 + 0.1 * i, 110.0]}}) for i in range(3000)]
    lines.insert(2500, '{"type": "Feature", "properties": {"n":')
    (tmp_path / "broken.geojsonl").write_text("\n".join(lines) + "\n")
    rc, _, err = run("-route", route, "-s_srs", "EPSG:25832", "out.tab", "broken.geojsonl",
                     cwd=tmp_path)
    assert rc == 1, err
    assert "reading 'broken.geojsonl' failed: JSON parsing error" in err
    assert listing(tmp_path) == ["broken.geojsonl", "route.geojson"]


def test_multi_layer_source_to_a_shp_name_keeps_every_layer_inside_the_output(tmp_path, town):
    # as ogr2ogr does (it makes out.shp a folder), or by refusing: never by
    # writing the other layers as loose files beside the output
    out = tmp_path / "out.shp"
    rc, _, err = run(*ROUTE_ARGS, out, town)
    stray = [p for p in listing(tmp_path) if not p.startswith("out.")]
    assert stray == [], f"files written outside the output: {stray}"
    if rc == 0:
        ds = open_vector(out)
        names = [ds.GetLayer(i).GetName() for i in range(ds.GetLayerCount())]
        assert sorted(names) == sorted(TOWN_COUNTS)
    else:
        assert listing(tmp_path) == []
        assert "ERROR" in err


def test_osm_pbf_is_read_in_dataset_order_with_every_feature(tmp_path):
    pbf = need(MUNICH)
    copy = tmp_path / "ogr2ogr.gpkg"
    gdal.VectorTranslate(str(copy), str(pbf), format="GPKG")
    ds = open_vector(copy)
    want = {ds.GetLayer(i).GetName(): ds.GetLayer(i).GetFeatureCount()
            for i in range(ds.GetLayerCount())}
    ds = None
    assert want == {"points": 7321, "lines": 3785, "multilinestrings": 126,
                    "multipolygons": 3052, "other_relations": 415}
    out = tmp_path / "out.gpkg"
    _, err = run_ok("-coord_srs", "EPSG:4326", "-focus_point", "11.5755", "48.1374", "20",
                    "40", "-densify", "NONE", out, pbf)
    ds = open_vector(out)
    got = {ds.GetLayer(i).GetName(): ds.GetLayer(i).GetFeatureCount()
           for i in range(ds.GetLayerCount())}
    assert got == dict(want, focus_points=1)
    assert summary(err)["features"] == sum(want.values())


def test_osm_xml_through_vsigzip(tmp_path):
    gz = need(KREMS)
    src = f"/vsigzip/{gz}"
    copy = tmp_path / "ogr2ogr.gpkg"
    gdal.VectorTranslate(str(copy), src, format="GPKG")
    ds = open_vector(copy)
    want = {ds.GetLayer(i).GetName(): ds.GetLayer(i).GetFeatureCount()
            for i in range(ds.GetLayerCount())}
    ds = None
    out = tmp_path / "out.gpkg"
    _, err = run_ok("-coord_srs", "EPSG:4326", "-focus_point", "15.6095", "48.4107", "30",
                    "60", out, src)
    ds = open_vector(out)
    got = {ds.GetLayer(i).GetName(): ds.GetLayer(i).GetFeatureCount()
           for i in range(ds.GetLayerCount())}
    assert got == dict(want, focus_points=1)
    assert sum(want.values()) > 2000
    assert summary(err)["points"] == 1


# ---------------------------------------------------------------------------
# Extra layers
# ---------------------------------------------------------------------------

def test_focus_lines_layer_has_one_feature_per_route_segment(tmp_path, town):
    out = tmp_path / "out.gpkg"
    run_ok(*ROUTE_ARGS, out, town)
    feats = read_features(out, "focus_lines")
    assert len(feats) == 16
    assert all(a == {"kind": "route", "w_old": 8.0, "w_new": 40.0, "damping": 40.0}
               for _, a, _ in feats)
    route = town_route()
    assert [vertices(g) for _, _, g in feats] == [[p, q] for p, q in zip(route, route[1:])]
    ds = open_vector(out)
    lyr = ds.GetLayerByName("focus_lines")
    assert lyr.GetGeomType() == ogr.wkbLineString
    assert [lyr.GetLayerDefn().GetFieldDefn(i).GetName() for i in range(4)] == \
        ["kind", "w_old", "w_new", "damping"]


def test_focus_lines_carry_widths_in_working_units_with_paper_units(tmp_path, town):
    out = tmp_path / "out.gpkg"
    run_ok(*ROUTE_ARGS, "-scale", "2500", "-width", "3mm", "15mm", "-damping", "1cm", out,
           town)
    feats = read_features(out, "focus_lines")
    assert len(feats) == 16
    for _, a, _ in feats:
        assert (a["w_old"], a["w_new"], a["damping"]) == pytest.approx((7.5, 37.5, 25.0))


def test_focus_points_layer_lists_the_points_with_their_radii(tmp_path, town):
    out = tmp_path / "out.gpkg"
    run_ok(*ROUTE_ARGS, "-focus_point", TOWN_X0 + 700, TOWN_Y0 + 500, 30, 60,
           "-focus_point", TOWN_X0 + 300, TOWN_Y0 + 310, 10, 15, out, town)
    feats = read_features(out, "focus_points")
    assert [a for _, a, _ in feats] == [{"r_old": 30.0, "r_new": 60.0},
                                        {"r_old": 10.0, "r_new": 15.0}]
    assert [vertices(g)[0] for _, _, g in feats] == [(TOWN_X0 + 700, TOWN_Y0 + 500),
                                                     (TOWN_X0 + 300, TOWN_Y0 + 310)]
    assert len(read_features(out, "focus_lines")) == 16


def test_grid_layer_has_a_line_every_spacing_across_the_frame(tmp_path, town):
    out = tmp_path / "out.gpkg"
    frame = (TOWN_X0, TOWN_Y0, TOWN_X0 + 1200, TOWN_Y0 + 1000)
    _, err = run_ok(*ROUTE_ARGS, "-frame", *frame, "-grid", "100", out, town)
    assert summary(err)["layers"] == 8
    feats = read_features(out, "grid")
    xs = [a["value"] for _, a, _ in feats if a["axis"] == "x"]
    ys = [a["value"] for _, a, _ in feats if a["axis"] == "y"]
    assert xs == [TOWN_X0 + 100 * k for k in range(13)]
    assert ys == [TOWN_Y0 + 100 * k for k in range(11)]
    assert len(feats) == 24
    by_value = {(a["axis"], a["value"]): vertices(g) for _, a, g in feats}
    # the frame's border does not move
    assert by_value[("x", TOWN_X0)] == [(TOWN_X0, TOWN_Y0), (TOWN_X0, TOWN_Y0 + 1000)]
    assert by_value[("y", TOWN_Y0 + 1000)] == [(TOWN_X0, TOWN_Y0 + 1000),
                                               (TOWN_X0 + 1200, TOWN_Y0 + 1000)]
    # a line that crosses the route is bent and densified
    bent = by_value[("x", TOWN_X0 + 600)]
    assert len(bent) > 20
    assert max(abs(x - (TOWN_X0 + 600)) for x, _ in bent) > 8.0
    assert bent[0] == (TOWN_X0 + 600, TOWN_Y0) and bent[-1] == (TOWN_X0 + 600, TOWN_Y0 + 1000)


def test_single_layer_format_skips_extra_layers_with_a_warning(tmp_path, town, streets):
    src, _ = streets
    out = tmp_path / "out.geojson"
    _, err = run_ok("-route", town, *ROUTE_ARGS, "-grid", "100", out, src)
    assert "Warning" in err and "route, foci and grid layers are not written" in err
    doc = json.loads(out.read_text())
    assert doc["name"] == "streets" and len(doc["features"]) == 77
    assert summary(err)["layers"] == 1


def test_progress_does_not_corrupt_a_dataset_written_to_stdout(tmp_path, town, streets):
    # as ogr2ogr does: with /vsistdout/ the progress has no place on stdout
    src, _ = streets
    out, _ = run_ok("-progress", "-f", "GeoJSON", "-route", town, *ROUTE_ARGS, "/vsistdout/",
                    src)
    assert out.lstrip().startswith("{"), out[:80]
    assert len(json.loads(out)["features"]) == 77


def test_a_route_layer_inside_the_osm_source_leaves_every_layer_whole(tmp_path):
    # the route pre-pass reads only the route's layer of the .pbf; the copy
    # afterwards must read every layer again
    pbf = need(MUNICH)
    out = tmp_path / "out.gpkg"
    _, err = run_ok("-route_layer", "multilinestrings", "-route_where", TRAUMPFAD,
                    "-densify", "NONE", out, pbf, timeout=180)
    ds = open_vector(out)
    got = {ds.GetLayer(i).GetName(): ds.GetLayer(i).GetFeatureCount()
           for i in range(ds.GetLayerCount())}
    assert got == {"points": 7321, "lines": 3785, "multilinestrings": 126,
                   "multipolygons": 3052, "other_relations": 415, "focus_lines": 86}
