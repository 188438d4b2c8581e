"""The FocusLine OGR driver: GDAL programs open a description of a warped
map (or a FOCUSLINE: string) and read the same map ogrfocusline writes."""
import os
import re

import pytest

import ogr_features
from conftest import (BINARY, MUNICH, SANITIZED, TOWN, features, gdal_program, ogrfocusline,
                      write_description)

LAYERS = ["streets", "pois", "buildings", "route", "route_parallel", "frame", "focus_lines",
          "grid"]


def test_ogrinfo_lists_the_driver_through_gdal_driver_path():
    code, out, _ = gdal_program("ogrinfo", "--formats")
    assert code == 0
    assert "FocusLine -vector- (rov): Focus Line warped map (focusline)" in out


TOWN_ARGS = ("-route_layer", "route", "-width", "8m", "40m", "-grid", "50")


def assert_same_map(a, b, tol=1e-9):
    """Every layer of LAYERS: the same FIDs, attributes and vertex counts,
    coordinates within tol."""
    for layer in LAYERS:
        fa, fb = features(a, layer), features(b, layer)
        assert len(fa) == len(fb) > 0, layer
        for fid, (attrs, pts) in fb.items():
            got_attrs, got_pts = fa[fid]
            assert got_attrs == attrs, (layer, fid)
            assert len(got_pts) == len(pts), (layer, fid)
            assert max([0.0] + [max(abs(p[0] - q[0]), abs(p[1] - q[1]))
                                for p, q in zip(got_pts, pts)]) <= tol, (layer, fid)


def test_ogr2ogr_of_a_description_equals_ogrfocusline(tmp_path, town_map):
    out = tmp_path / "via_driver.gpkg"
    code, _, err = gdal_program("ogr2ogr", out, town_map)
    assert code == 0, err
    ref = tmp_path / "cli.gpkg"
    ogrfocusline(*TOWN_ARGS, ref, TOWN)
    assert_same_map(out, ref)


def test_connection_string_opens_the_same_map(tmp_path, town_map):
    code, out, err = gdal_program("ogrinfo", "-ro", "-so", "FOCUSLINE:-route_layer route "
                                  "-width 8m 40m -grid 50 %s" % TOWN)
    assert code == 0, err
    for i, layer in enumerate(LAYERS, start=1):
        assert "%d: %s" % (i, layer) in out


def test_counts_fids_filters_and_reset_reading(tmp_path, town_map):
    ref = tmp_path / "cli.gpkg"
    ogrfocusline("-route_layer", "route", "-width", "8m", "40m", "-grid", "50", ref, TOWN)
    code, out, err = gdal_program("ogrinfo", "-ro", "-so", town_map, "pois")
    assert code == 0 and "Feature Count: 40" in out, err
    # GetFeature by FID
    code, out, _ = gdal_program("ogrinfo", "-ro", "-q", "-fid", "7", town_map, "pois")
    want = features(ref, "pois")[7]
    assert code == 0 and "OGRFeature(pois):7" in out and want[0]["name"] in out
    # attribute filter, pushed to the source
    code, out, _ = gdal_program("ogrinfo", "-ro", "-q", "-where", "kind = 'bus_stop'",
                                town_map, "pois")
    assert out.count("OGRFeature(pois)") == sum(
        1 for a, _ in features(ref, "pois").values() if a["kind"] == "bus_stop") == 9
    # spatial filter, on the warped geometries
    spat = (500500, 5800400, 500800, 5800700)
    code, out, _ = gdal_program("ogrinfo", "-ro", "-q", "-spat", *spat, town_map, "pois")
    inside = [fid for fid, (_, pts) in features(ref, "pois").items()
              if spat[0] <= pts[0][0] <= spat[2] and spat[1] <= pts[0][1] <= spat[3]]
    assert 0 < len(inside) < 40
    assert sorted(int(line.split(":")[1]) for line in out.splitlines()
                  if line.startswith("OGRFeature(pois)")) == sorted(inside)
    # ResetReading: a second pass reads the same features
    code, out, _ = gdal_program("ogrinfo", "-ro", "-q", town_map, "pois", "pois")
    assert out.count("OGRFeature(pois)") == 80


@pytest.mark.parametrize("body, message", [
    ("<Source>town.gpkg</Source><Width old='8' new='40'", "not a valid XML file"),
    ("<Route layer='route'/>", "no <Source>"),
    ("<Source>nothere.gpkg</Source><Route layer='route'/>", "cannot open source"),
    ("<Source>SRC</Source><Route layer='route'/><Colour>red</Colour>",
     "unknown element <Colour>"),
    ("<Source>SRC</Source><Route layer='route'/><Width old='8' new='forty'/>",
     "-width: 'forty' is not a length"),
    ("<Source>SRC</Source><Route layer='route'/><Width old='8' wide='40'/>",
     "<Width> has no attribute 'wide'"),
    ("<Source>SRC</Source><Route layer='route'/><Width old='8'/>",
     "<Width> needs the attribute 'new'"),
    ("<Source>SRC</Source><Route layer='route'/><Frame xmin='1' ymin='0' xmax='0' ymax='1'/>",
     "empty or inverted"),
    ("<Source>SRC</Source><Route layer='nope'/>", "no source has a layer of that name"),
    ("<Source>SRC</Source>", "nothing to distort"),
])
def test_broken_descriptions_fail_to_open_with_a_clear_error(tmp_path, body, message):
    desc = write_description(tmp_path / "broken.flmap", body.replace("SRC", str(TOWN)))
    code, out, err = gdal_program("ogrinfo", "-ro", "-so", desc)
    assert code != 0
    assert message in err, err
    assert "Segmentation" not in err and code > 0
    # one message, naming the description (not GDAL's, then the same again)
    errors = re.findall(r"^ERROR \d+: (.*)$", err, re.M)
    assert len(errors) == 1, err
    assert str(desc) in errors[0], err


def test_identify_claims_nothing_else(tmp_path):
    vrt = tmp_path / "other.vrt"
    vrt.write_text("<OGRVRTDataSource><OGRVRTLayer name='pois'><SrcDataSource>%s"
                   "</SrcDataSource><SrcLayer>pois</SrcLayer></OGRVRTLayer>"
                   "</OGRVRTDataSource>" % TOWN, encoding="utf-8")
    code, out, _ = gdal_program("ogrinfo", "-ro", "-so", vrt)
    assert code == 0 and "using driver `OGR_VRT'" in out
    code, out, _ = gdal_program("ogrinfo", "-ro", "-so", TOWN)
    assert code == 0 and "using driver `GPKG'" in out
    near = tmp_path / "near.xml"
    near.write_text("<FocusLineDataSourceX/>", encoding="utf-8")
    code, out, err = gdal_program("ogrinfo", "-ro", "-so", near)
    assert code != 0 and "using driver `FocusLine'" not in out and "FocusLine" not in err


def test_update_access_is_refused(tmp_path, town_map):
    from osgeo import gdal
    gdal.SetConfigOption("GDAL_DRIVER_PATH", os.environ.get("GDAL_DRIVER_PATH", ""))
    code, out, err = gdal_program("/usr/bin/python3", "-c", (
        "from osgeo import gdal; gdal.UseExceptions()\n"
        "try:\n gdal.OpenEx(%r, gdal.OF_VECTOR | gdal.OF_UPDATE, ['FocusLine'])\n"
        "except RuntimeError as e:\n print('refused:', e)") % str(town_map))
    assert "refused: FocusLine: a warped map is read-only" in out, out + err


def test_osm_pbf_through_the_driver_keeps_every_feature(tmp_path):
    if not MUNICH.exists():
        pytest.skip("no shared Munich data")
    desc = write_description(tmp_path / "munich.flmap", """
  <Source>%s</Source>
  <Route layer="multilinestrings" where="name = 'Traumpfad München-Venedig'">%s</Route>""" % (
        MUNICH, MUNICH))
    out = tmp_path / "munich.gpkg"
    code, _, err = gdal_program("ogr2ogr", out, desc, timeout=300)
    assert code == 0, err
    from osgeo import ogr
    ds = ogr.Open(str(out))
    counts = {ds.GetLayer(i).GetName(): ds.GetLayer(i).GetFeatureCount()
              for i in range(ds.GetLayerCount())}
    assert counts["points"] == 7321 and counts["lines"] == 3785
    assert counts["multilinestrings"] == 126 and counts["multipolygons"] == 3052
    assert counts["other_relations"] == 415 and counts["focus_lines"] == 86


def test_qgis_opens_a_description_as_a_vector_layer(tmp_path, town_map):
    if SANITIZED:
        pytest.skip("the sanitized library cannot be loaded into QGIS")
    script = tmp_path / "open.py"
    script.write_text("""
import os, sys
from qgis.testing import start_app
app = start_app()
from qgis.core import QgsVectorLayer
layer = QgsVectorLayer(sys.argv[1] + "|layername=pois", "pois", "ogr")
assert layer.isValid(), "not valid"
n = sum(1 for _ in layer.getFeatures())
print("features", n, layer.crs().authid())
del layer  # before QGIS goes, at exit
""", encoding="utf-8")
    import subprocess
    from conftest import DRIVER_DIR
    env = dict(os.environ, GDAL_DRIVER_PATH=str(DRIVER_DIR), QT_QPA_PLATFORM="offscreen")
    p = subprocess.run(["/usr/bin/python3", str(script), str(town_map)], env=env,
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "features 40 EPSG:25833" in p.stdout


def test_the_documented_example_validates_and_opens():
    from conftest import ROOT
    example, schema = ROOT / "docs" / "examples" / "town.flmap", ROOT / "docs" / "driver.xsd"
    code, _, err = gdal_program("xmllint", "--noout", "--schema", schema, example)
    assert code == 0, err
    code, out, err = gdal_program("ogrinfo", "-ro", "-so", example)
    assert code == 0, err
    assert "8: focus_points (Point)" in out and "9: grid (Line String)" in out


def test_comments_before_the_root_are_fine_and_other_xml_is_not_claimed(tmp_path):
    desc = tmp_path / "commented.flmap"
    desc.write_text('<?xml version="1.0"?>\n<!-- a <FocusLineDataSource> in a comment -->\n'
                    "<FocusLineDataSource><Source>%s</Source><Route layer='route'/>"
                    "</FocusLineDataSource>" % TOWN, encoding="utf-8")
    code, out, err = gdal_program("ogrinfo", "-ro", "-so", desc)
    assert code == 0 and "using driver `FocusLine'" in out, err
    other = tmp_path / "other.xml"
    other.write_text("<!-- <FocusLineDataSource> -->\n<Other/>", encoding="utf-8")
    code, out, err = gdal_program("ogrinfo", "-ro", "-so", other)
    assert code != 0 and "using driver `FocusLine'" not in out and "FocusLine" not in err


def test_cmake_install_puts_the_plugin_where_gdal_driver_path_finds_it(tmp_path):
    import subprocess
    from conftest import BUILD
    prefix = tmp_path / "prefix"
    p = subprocess.run(["cmake", "--install", str(BUILD), "--prefix", str(prefix)],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    plugins = sorted(prefix.rglob("gdalplugins/ogr_FocusLine.so"))
    assert len(plugins) == 1
    env = dict(os.environ, GDAL_DRIVER_PATH=str(plugins[0].parent),
               LD_LIBRARY_PATH=str(plugins[0].parent.parent))
    p = subprocess.run(["ogrinfo", "--formats"], env=env, capture_output=True, text=True,
                       timeout=120)
    assert "FocusLine -vector- (rov)" in p.stdout


# ---------------------------------------------------------------------------
# <Blend> (-blend): the flow model by default, or the paper's
# ---------------------------------------------------------------------------

def largest_move(a, b, layer="pois"):
    fa, fb = features(a, layer), features(b, layer)
    return max(max(abs(p[0] - q[0]), abs(p[1] - q[1]))
               for fid in fb for p, q in zip(fa[fid][1], fb[fid][1]))


def blend_map(tmp_path, blend):
    rel = os.path.relpath(TOWN, tmp_path)
    return write_description(tmp_path / ("town_%s.flmap" % blend), """
  <Source>%s</Source>
  <Route layer="route"/>
  <Width old="8m" new="40m"/>
  <Grid>50</Grid>
  <Blend>%s</Blend>""" % (rel, blend))


@pytest.mark.parametrize("blend", ["flow", "paper"])
def test_blend_equals_ogrfocusline_blend(tmp_path, blend):
    desc = blend_map(tmp_path, blend)
    out = tmp_path / "via_driver.gpkg"
    code, _, err = gdal_program("ogr2ogr", out, desc)
    assert code == 0, err
    ref = tmp_path / "cli.gpkg"
    ogrfocusline(*TOWN_ARGS, "-blend", blend, ref, TOWN)
    assert_same_map(out, ref)


def test_without_blend_the_driver_uses_the_flow_model(tmp_path, town_map):
    out = tmp_path / "via_driver.gpkg"
    code, _, err = gdal_program("ogr2ogr", out, town_map)
    assert code == 0, err
    flow, paper = tmp_path / "flow.gpkg", tmp_path / "paper.gpkg"
    ogrfocusline(*TOWN_ARGS, "-blend", "flow", flow, TOWN)
    ogrfocusline(*TOWN_ARGS, "-blend", "paper", paper, TOWN)
    assert_same_map(out, flow)
    assert largest_move(out, paper) > 1e-3  # and not the paper's model


@pytest.mark.parametrize("blend", ["flow", "paper"])
def test_connection_string_takes_the_blend(tmp_path, blend):
    out = tmp_path / "via_driver.gpkg"
    code, _, err = gdal_program("ogr2ogr", out, "FOCUSLINE:%s -blend %s %s"
                                % (" ".join(TOWN_ARGS), blend, TOWN))
    assert code == 0, err
    ref = tmp_path / "cli.gpkg"
    ogrfocusline(*TOWN_ARGS, "-blend", blend, ref, TOWN)
    assert_same_map(out, ref)


def test_a_description_with_blend_flow_validates_against_the_schema(tmp_path):
    from conftest import ROOT
    schema = ROOT / "docs" / "driver.xsd"
    for blend in ("flow", "paper"):
        code, _, err = gdal_program("xmllint", "--noout", "--schema", schema,
                                    blend_map(tmp_path, blend))
        assert code == 0, err


def valid_map_through_ogr2ogr(tmp_path, body, town=TOWN):
    """Writes a description of the demo town (or town) with body, checks it
    against the schema and converts it with ogr2ogr; returns the output."""
    from conftest import ROOT
    rel = os.path.relpath(town, tmp_path)
    desc = write_description(tmp_path / "town.flmap", """
  <Source>%s</Source>
  %s""" % (rel, body))
    code, _, err = gdal_program("xmllint", "--noout", "--schema",
                                ROOT / "docs" / "driver.xsd", desc)
    assert code == 0, err
    out = tmp_path / "via_driver.gpkg"
    code, _, err = gdal_program("ogr2ogr", out, desc)
    assert code == 0, err
    return out


@pytest.mark.parametrize("element, option, other", [
    ("<SeparateLegs/>", ["-separate_legs"], ["-keep_legs"]),
    ("<KeepLegs/>", ["-keep_legs"], ["-separate_legs"]),
    ("<Legs>keep</Legs>", ["-legs", "keep"], ["-legs", "separate"]),
    # the default: route_parallel's legs move apart (nothing folds)
    ("<Legs>auto</Legs>", [], ["-keep_legs"]),
])
def test_legs_elements_equal_ogrfocusline(tmp_path, element, option, other):
    out = valid_map_through_ogr2ogr(tmp_path, """<Route layer="route_parallel"/>
  <Width old="8m" new="40m"/>
  <Grid>50</Grid>
  %s""" % element)
    ref, differs = tmp_path / "cli.gpkg", tmp_path / "other.gpkg"
    args = ("-route_layer", "route_parallel", "-width", "8m", "40m", "-grid", "50")
    ogrfocusline(*args, *option, ref, TOWN)
    ogrfocusline(*args, *other, differs, TOWN)
    assert_same_map(out, ref)
    # one moves the legs, the other does not: the routes differ by metres
    assert largest_move(out, differs, "route_parallel") > 5.0


def station_circle_radii(path):
    """The distances of Station Circle's vertices (streets/68) from its centre."""
    return [((x - 500700.0) ** 2 + (y - 5800500.0) ** 2) ** 0.5
            for x, y in features(path, "streets")[68][1]]


def test_roundabouts_none_equals_ogrfocusline_roundabouts_none(tmp_path):
    out = valid_map_through_ogr2ogr(tmp_path, """<Route layer="route"/>
  <Width old="8m" new="40m"/>
  <Grid>50</Grid>
  <Roundabouts>none</Roundabouts>""")
    ref, kept = tmp_path / "cli.gpkg", tmp_path / "kept.gpkg"
    args = ("-route_layer", "route", "-width", "8m", "40m", "-grid", "50")
    ogrfocusline(*args, "-roundabouts", "none", ref, TOWN)
    ogrfocusline(*args, kept, TOWN)
    assert_same_map(out, ref)
    # the default keeps Station Circle (radius 25 m) in place (within the
    # 3 cm that the far end of the 45-degree turn's zoom moves it); without
    # it the flow pushes the ring off the route's arc
    assert max(abs(r - 25.0) for r in station_circle_radii(kept)) < 0.05
    assert max(station_circle_radii(out)) > 28.0


@pytest.mark.parametrize("value", ["enlarge", "keep"])
def test_roundabouts_value_equals_ogrfocusline(tmp_path, value):
    town = tmp_path / "island.gpkg"
    ogr_features.town_with_island(TOWN, town)
    out = valid_map_through_ogr2ogr(tmp_path, """<Route layer="route"/>
  <Width old="8m" new="40m"/>
  <Grid>50</Grid>
  <Roundabouts>%s</Roundabouts>""" % value, town)
    ref = tmp_path / "cli.gpkg"
    ogrfocusline("-route_layer", "route", "-width", "8m", "40m", "-grid", "50",
                 "-roundabouts", value, ref, town)
    assert_same_map(out, ref)
    # with a fountain on its island Station Circle moves out from 25 m to
    # 25 + (40 - 8) / 2 = 41 m (enlarge, the default), or stays (keep)
    radii = station_circle_radii(out)
    if value == "enlarge":
        assert 40.5 < min(radii) and max(radii) < 41.7
    else:
        assert max(abs(r - 25.0) for r in radii) < 0.05


def test_turns_none_equals_ogrfocusline_turns_none(tmp_path):
    out = valid_map_through_ogr2ogr(tmp_path, """<Route layer="route"/>
  <Width old="8m" new="40m"/>
  <Grid>50</Grid>
  <Turns>none</Turns>""")
    ref, zoomed = tmp_path / "cli.gpkg", tmp_path / "zoomed.gpkg"
    args = ("-route_layer", "route", "-width", "8m", "40m", "-grid", "50")
    ogrfocusline(*args, "-turns", "none", ref, TOWN)
    ogrfocusline(*args, zoomed, TOWN)
    assert_same_map(out, ref)
    # the zoom of the 45-degree turn moves the footway inside it by metres
    assert largest_move(out, zoomed, "streets") > 5.0


def test_an_unknown_blend_fails_to_open_with_the_message(tmp_path):
    desc = blend_map(tmp_path, "smooth")
    code, _, err = gdal_program("ogrinfo", "-ro", "-so", desc)
    assert code != 0
    assert "-blend: unknown blend 'smooth' (known: flow, paper)" in err, err
