"""The QGIS Processing plugin, run in real QGIS 3.22 (headless): each
algorithm equals ogrfocusline with the same parameters, cancelling leaves no
output, bad parameters give the library's message."""
import os
import re
import subprocess

import pytest

from conftest import MUNICH, ROOT, TOWN, TRAUMPFAD, assert_same_layer, features, ogrfocusline
import ogr_features  # noqa: E402 (tests/, on the path from conftest)

PLUGIN = os.path.join(ROOT, "plugin", "focusline")


def run(alg, params, feedback=None):
    import processing
    from qgis.core import QgsProcessingContext, QgsProject
    context = QgsProcessingContext()
    context.setProject(QgsProject.instance())
    return processing.run(alg, params, context=context, feedback=feedback)


def test_provider_lists_three_algorithms_with_help(qgis_app):
    from qgis.core import QgsApplication
    provider = QgsApplication.processingRegistry().providerById("focusline")
    assert provider.name() == "Focus Line"
    algs = {a.id(): a for a in provider.algorithms()}
    assert set(algs) == {"focusline:warpmap", "focusline:warplayer",
                         "focusline:distortiongrid"}
    for alg in algs.values():
        assert "Route" in alg.shortHelpString() and len(alg.shortHelpString()) > 300


def test_warp_map_equals_ogrfocusline(qgis_app, town_layer, tmp_path):
    out = str(tmp_path / "plugin.gpkg")
    names = ["streets", "pois", "buildings", "route_parallel"]
    result = run("focusline:warpmap", {
        "INPUTS": [town_layer(n) for n in names], "ROUTE": town_layer("route"),
        "WIDTH_OLD": 3, "WIDTH_NEW": 15, "UNITS": 2, "SCALE": 2500, "DAMPING": 12,
        "GRID": 100, "BLEND": "paper", "OUTPUT": out})
    assert result["OUTPUT"] == out
    assert len(result["OUTPUT_LAYERS"]) == len(names) + 3  # route, focus_lines, grid
    ref = str(tmp_path / "cli.gpkg")
    code, err = ogrfocusline("-width", "3.0mm", "15.0mm", "-scale", "2500.0", "-damping",
                             "12.0mm", "-route", TOWN, "-route_layer", "route",
                             "-densify", "0.1m", "-grid", "100.0m", "-blend", "paper", ref,
                             TOWN)
    assert code == 0, err
    counts = {n: assert_same_layer(out, n, ref, n) for n in names + ["focus_lines", "grid"]}
    assert counts["streets"] == 77 and counts["pois"] == 40 and counts["buildings"] == 35
    assert counts["focus_lines"] == 16
    # the warp really moved the map
    before = features(TOWN, "pois")
    after = features(out, "pois")
    moved = sum(1 for fid in before if before[fid][1] != after[fid][1])
    assert moved > 20


def test_warp_layer_writes_a_memory_sink_like_ogrfocusline(qgis_app, town_layer, tmp_path):
    result = run("focusline:warplayer", {
        "INPUT": town_layer("buildings"), "ROUTE": town_layer("route"),
        "WIDTH_OLD": 8, "WIDTH_NEW": 40, "UNITS": 1, "OUTPUT": "memory:"})
    layer = result["OUTPUT"]
    assert layer.featureCount() == 35
    assert layer.crs().authid() == "EPSG:25833"
    ref = str(tmp_path / "cli.gpkg")
    code, err = ogrfocusline("-width", "8.0m", "40.0m", "-route", TOWN, "-route_layer",
                             "route", "-densify", "0.1m", ref, TOWN)
    assert code == 0, err
    expected = features(ref, "buildings")
    worst = 0.0
    for f in layer.getFeatures():
        attrs, pts = expected[f["fid"]]
        assert f["name"] == attrs["name"] and f["levels"] == attrs["levels"]
        got = [(v.x(), v.y()) for v in f.geometry().vertices()]
        assert len(got) == len(pts)
        worst = max([worst] + [max(abs(a[0] - b[0]), abs(a[1] - b[1])) for a, b in zip(got, pts)])
    assert worst <= 1e-9


def test_warp_layer_honours_a_selection(qgis_app, town_layer):
    from qgis.core import QgsProcessingFeatureSourceDefinition
    streets = town_layer("streets")
    streets.selectByExpression("\"highway\" = 'primary'")
    n = streets.selectedFeatureCount()
    assert 0 < n < 77
    result = run("focusline:warplayer", {
        "INPUT": QgsProcessingFeatureSourceDefinition(streets.id(), True),
        "ROUTE": town_layer("route"), "OUTPUT": "memory:"})
    assert result["OUTPUT"].featureCount() == n


def test_distortion_grid_equals_the_grid_of_ogrfocusline(qgis_app, town_layer, tmp_path):
    result = run("focusline:distortiongrid", {
        "ROUTE": town_layer("route"), "GRID": 100, "OUTPUT": "memory:"})
    layer = result["OUTPUT"]
    ref = str(tmp_path / "cli.gpkg")
    code, err = ogrfocusline("-width", "8.0m", "40.0m", "-route", TOWN, "-route_layer",
                             "route", "-densify", "0.1m", "-grid", "100.0m", ref, TOWN)
    assert code == 0, err
    expected = features(ref, "grid")
    # frame 499900..501200 x 5799910..5801090: 14 lines of constant x, 12 of y
    assert layer.featureCount() == len(expected) == 26
    got = sorted((f["axis"], f["value"], len(list(f.geometry().vertices())))
                 for f in layer.getFeatures())
    want = sorted((a["axis"], a["value"], len(p)) for a, p in expected.values())
    assert got == want


def test_warp_map_of_layers_of_an_osm_pbf(qgis_app, tmp_path):
    """Layers of an OSM .pbf, as QGIS opens them: QGIS exports each to a
    GeoPackage of one layer named after the file, and QGIS 3.22 still gives
    the .pbf's layer name for it, which that file does not hold. The
    plugin reads the layer the file holds: every feature is warped, as
    ogrfocusline warps the same layers (0 features before)."""
    if not os.path.exists(MUNICH):
        pytest.skip("no shared Munich data")
    from qgis.core import QgsProject, QgsVectorLayer
    layers = []
    for uri, name in (("%s|layername=lines" % MUNICH, "lines"),
                      ("%s|layername=multipolygons" % MUNICH, "multipolygons"),
                      ("%s|layername=multilinestrings|subset=%s" % (MUNICH, TRAUMPFAD),
                       "route")):
        layer = QgsVectorLayer(uri, name, "ogr")
        assert layer.isValid(), uri
        QgsProject.instance().addMapLayer(layer, False)
        layers.append(layer)
    try:
        out = str(tmp_path / "plugin.gpkg")
        run("focusline:warpmap", {"INPUTS": layers[:2], "ROUTE": layers[2],
                                  "WIDTH_OLD": 8, "WIDTH_NEW": 40, "UNITS": 1,
                                  "OUTPUT": out})
    finally:
        QgsProject.instance().removeAllMapLayers()
    vrt = tmp_path / "in.vrt"
    vrt.write_text("<OGRVRTDataSource>" + "".join(
        "<OGRVRTLayer name='%s'><SrcDataSource shared='0'>%s</SrcDataSource>"
        "<SrcLayer>%s</SrcLayer></OGRVRTLayer>" % (n, MUNICH, n)
        for n in ("lines", "multipolygons")) + "</OGRVRTDataSource>")
    ref = str(tmp_path / "ref.gpkg")
    code, err = ogrfocusline("-q", "-route", MUNICH, "-route_layer", "multilinestrings",
                             "-route_where", TRAUMPFAD, ref, vrt)
    assert code == 0, err
    for name, count in (("lines", 3785), ("multipolygons", 3052)):
        got, want = features(out, name), features(ref, name)
        assert len(got) == len(want) == count, name
        # QGIS's export numbers the features anew: compared as sets of shapes
        assert sorted(p for _, p in got.values()) == sorted(p for _, p in want.values())


def test_cancelling_stops_the_run_and_leaves_no_output(qgis_app, town_layer, tmp_path):
    from qgis.core import QgsProcessingException, QgsProcessingFeedback

    class CancelAtOnce(QgsProcessingFeedback):
        def setProgress(self, progress):  # noqa: N802
            super().setProgress(progress)
            self.cancel()

    out = tmp_path / "cancelled.gpkg"
    with pytest.raises(QgsProcessingException, match="Cancelled: no output was written"):
        run("focusline:warpmap", {"INPUTS": [town_layer("streets")],
                                  "ROUTE": town_layer("route"), "OUTPUT": str(out)},
            feedback=CancelAtOnce())
    assert not out.exists()
    assert not [p for p in os.listdir(tmp_path) if "focusline-tmp" in p]


def test_cancelling_during_the_set_up_stops_it(qgis_app, town_layer, tmp_path):
    """The flow model's set-up is the first half of the progress bar: a
    Cancel while it runs stops it there, and nothing is written."""
    from qgis.core import QgsProcessingException, QgsProcessingFeedback

    class CancelInTheSetUp(QgsProcessingFeedback):
        seen = []

        def setProgress(self, progress):  # noqa: N802
            super().setProgress(progress)
            self.seen.append(progress)
            if progress > 5.0:
                self.cancel()

    feedback = CancelInTheSetUp()
    out = tmp_path / "cancelled.gpkg"
    with pytest.raises(QgsProcessingException, match="Cancelled: no output was written"):
        run("focusline:warpmap", {"INPUTS": [town_layer("streets")],
                                  "ROUTE": town_layer("route"), "OUTPUT": str(out)},
            feedback=feedback)
    assert any(0.0 < p < 50.0 for p in feedback.seen)
    assert 5.0 < max(feedback.seen) < 50.0, feedback.seen
    assert not out.exists()
    assert not [p for p in os.listdir(tmp_path) if "focusline-tmp" in p]


@pytest.mark.parametrize("params, message", [
    ({"WIDTH_OLD": 40, "WIDTH_NEW": 8}, "need 0 < old width <= new width"),
    ({"UNITS": 2}, "paper units (cm, mm) need -scale"),
    ({"ROUTE": None}, "Nothing to distort"),
])
def test_bad_parameters_give_the_library_message(qgis_app, town_layer, tmp_path, params,
                                                 message):
    from qgis.core import QgsProcessingException
    base = {"INPUTS": [town_layer("streets")], "ROUTE": town_layer("route"),
            "OUTPUT": str(tmp_path / "bad.gpkg")}
    base.update(params)
    with pytest.raises(QgsProcessingException, match=re.escape(message)):
        run("focusline:warpmap", base)
    assert not (tmp_path / "bad.gpkg").exists()


def test_a_layer_that_cannot_be_read_is_named_not_the_plugins_vrt(qgis_app, tmp_path):
    """The plugin reads its inputs through a VRT of its own; the library's
    message named that VRT ('/tmp/focusline-.../input.vrt'). A GeoJSONSeq
    file is in WGS 84 by definition: metre coordinates in it fail in PROJ
    when the warp reprojects them."""
    from qgis.core import QgsProcessingException, QgsProject, QgsVectorLayer
    src = tmp_path / "metres.geojsonl"
    src.write_text("".join(
        '{"type": "Feature", "properties": {"n": %d}, "geometry": {"type": "Point", '
        '"coordinates": [690000.0, %r]}}\n' % (i, 110.0 + i) for i in range(3)))
    route = tmp_path / "route.geojson"
    route.write_text('{"type": "FeatureCollection", "features": [{"type": "Feature", '
                     '"properties": {}, "geometry": {"type": "LineString", "coordinates": '
                     '[[11.574, 48.1369], [11.578, 48.1371]]}}]}')
    layers = [QgsVectorLayer(str(p), p.stem, "ogr") for p in (src, route)]
    assert all(layer.isValid() for layer in layers)
    QgsProject.instance().addMapLayers(layers)
    with pytest.raises(QgsProcessingException) as caught:
        run("focusline:warplayer", {"INPUT": layers[0], "ROUTE": layers[1],
                                    "OUTPUT": str(tmp_path / "out.gpkg")})
    message = str(caught.value)
    assert message.startswith("reading layer 'metres' failed: "), message
    assert ".vrt" not in message, message
    assert not (tmp_path / "out.gpkg").exists()


def test_a_focus_layer_without_its_fields_is_named_not_the_plugins_vrt(qgis_app, town_layer,
                                                                       tmp_path):
    from osgeo import ogr, osr
    from qgis.core import QgsProcessingException, QgsProject, QgsVectorLayer
    path = str(tmp_path / "centres.gpkg")
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(25833)
    ds = ogr.GetDriverByName("GPKG").CreateDataSource(path)
    lyr = ds.CreateLayer("centres", srs, ogr.wkbPoint)
    lyr.CreateField(ogr.FieldDefn("r_old", ogr.OFTReal))
    f = ogr.Feature(lyr.GetLayerDefn())
    f.SetField("r_old", 10.0)
    f.SetGeometry(ogr.CreateGeometryFromWkt("POINT (500400 5800300)"))
    lyr.CreateFeature(f)
    ds = None
    layer = QgsVectorLayer(path, "centres", "ogr")
    assert layer.isValid()
    QgsProject.instance().addMapLayer(layer)
    with pytest.raises(QgsProcessingException) as caught:
        run("focusline:warplayer", {"INPUT": town_layer("pois"), "FOCUS_POINTS": layer,
                                    "OUTPUT": str(tmp_path / "out.gpkg")})
    assert str(caught.value) == \
        "-foci layer 'centres': feature 1 has no value in field 'r_new'", str(caught.value)


def test_plugin_changes_nothing_process_wide():
    """No GDAL error handler, config option or exception mode is set by the
    plugin's code (QGIS owns them)."""
    forbidden = re.compile(r"SetConfigOption|PushErrorHandler|SetErrorHandler|UseExceptions|"
                           r"GDALDestroy|CPLSetErrorHandler")
    for dirpath, _, files in os.walk(PLUGIN):
        for name in files:
            if name.endswith(".py"):
                with open(os.path.join(dirpath, name), encoding="utf-8") as fh:
                    text = fh.read()
                assert not forbidden.search(text), name


def qgis_process(plugin_path, profile, alg, params, env=None):
    """Enables the plugin and runs alg with params through Debian's
    qgis_process.bin (its qgis_process wrapper is broken), as a script would."""
    env = dict(env or os.environ, QGIS_PLUGINPATH=str(plugin_path),
               QGIS_CUSTOM_CONFIG_PATH=str(profile), QT_QPA_PLATFORM="offscreen")
    qp = "/usr/bin/qgis_process.bin"
    p = subprocess.run([qp, "plugins", "enable", "focusline"], env=env, capture_output=True,
                       text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    p = subprocess.run([qp, "run", alg, "--"] + ["%s=%s" % kv for kv in params.items()],
                       env=env, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr


def test_qgis_process_runs_the_plugin_as_a_script_would(tmp_path):
    out = str(tmp_path / "qp.gpkg")
    qgis_process(os.path.join(ROOT, "plugin"), tmp_path / "profile", "focusline:warpmap", {
        "INPUTS": "%s|layername=streets" % TOWN, "ROUTE": "%s|layername=route" % TOWN,
        "WIDTH_OLD": 8, "WIDTH_NEW": 40, "UNITS": 1, "OUTPUT": out})
    ref = str(tmp_path / "cli.gpkg")
    code, err = ogrfocusline("-width", "8.0m", "40.0m", "-route", TOWN, "-route_layer",
                             "route", "-densify", "0.1m", ref, TOWN)
    assert code == 0, err
    assert assert_same_layer(out, "streets", ref, "streets") == 77


def test_progress_goes_to_the_feedback(qgis_app, town_layer, tmp_path):
    from qgis.core import QgsProcessingFeedback

    class Recorder(QgsProcessingFeedback):
        def __init__(self):
            super().__init__()
            self.seen = []

        def setProgress(self, progress):  # noqa: N802
            self.seen.append(progress)
            super().setProgress(progress)

    feedback = Recorder()
    run("focusline:warpmap", {"INPUTS": [town_layer("streets"), town_layer("pois")],
                              "ROUTE": town_layer("route"),
                              "OUTPUT": str(tmp_path / "p.gpkg")}, feedback=feedback)
    assert feedback.seen[0] == 0.0 and feedback.seen[-1] == 100.0
    assert len(feedback.seen) >= 3
    assert feedback.seen == sorted(feedback.seen)


def test_installed_plugin_finds_the_installed_library(tmp_path):
    """cmake --install puts the plugin where QGIS finds it (under the prefix's
    share/qgis/python/plugins) and it loads the installed library without
    FOCUSLINE_LIBRARY."""
    build = os.environ.get("FOCUSLINE_BUILD_DIR", os.path.join(ROOT, "build"))
    prefix = tmp_path / "prefix"
    p = subprocess.run(["cmake", "--install", build, "--prefix", str(prefix)],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    plugins = prefix / "share" / "qgis" / "python" / "plugins"
    assert (plugins / "focusline" / "metadata.txt").exists()
    env = {k: v for k, v in os.environ.items() if k != "FOCUSLINE_LIBRARY"}
    out = str(tmp_path / "installed.gpkg")
    qgis_process(plugins, tmp_path / "profile", "focusline:warplayer", {
        "INPUT": "%s|layername=pois" % TOWN, "ROUTE": "%s|layername=route" % TOWN,
        "OUTPUT": out}, env=env)
    assert len(features(out, "installed")) == 40


def info_log():
    """A processing feedback that keeps the lines pushed to its log."""
    from qgis.core import QgsProcessingFeedback

    class Log(QgsProcessingFeedback):
        def __init__(self):
            super().__init__()
            self.lines = []

        def pushInfo(self, info):  # noqa: N802
            self.lines.append(info)
            super().pushInfo(info)

    return Log()


def test_warp_map_writes_the_quality_report_and_layers(qgis_app, town_layer, tmp_path):
    import json
    out, rep = str(tmp_path / "q.gpkg"), str(tmp_path / "q.json")
    log = info_log()
    result = run("focusline:warpmap", {
        "INPUTS": [town_layer(n) for n in ("streets", "pois", "buildings", "route_parallel",
                                           "frame")],
        "ROUTE": town_layer("route"), "REPORT": rep, "CONFLICTS": True, "CORRIDOR": True,
        "BLEND": "paper", "OUTPUT": out}, feedback=log)
    assert result["REPORT"] == rep
    with open(rep, encoding="utf-8") as fh:
        r = json.load(fh)
    # the same numbers as ogrfocusline -blend paper -report on the demo town
    assert r["blend"] == "paper"
    assert r["corridor_intrusions"]["count"] == 69 and r["folds"]["count"] == 95
    assert any("Quality: 69 corridor intrusions" in line for line in log.lines)
    # of them, the paper's blend leaves 9 where they were
    assert r["corridor_intrusions"]["not_moved"] == 9
    assert any("Of the intrusions, 9 did not move (no room to push them" in line
               and "and 60 moved too little" in line for line in log.lines)
    fine = "95 folded grid cells (%d of W0/8 near the route)" % r["folds"]["fine"]["count"]
    assert r["folds"]["fine"]["count"] > 95
    assert any(fine in line for line in log.lines)
    confirmed = ("Folded cells that fold on their 4 x 4 sub-cells too: 95 of 95 (W0/2), %d of %d"
                 % (r["folds"]["fine"]["confirmed"], r["folds"]["fine"]["count"]))
    assert any(confirmed in line for line in log.lines)
    assert len(features(out, "conflicts")) == 69
    # nothing crosses anew or turns invalid on the demo town: the layers
    # are there, empty
    assert features(out, "crossings") == {} and features(out, "invalid_polygons") == {}
    assert len(features(out, "corridor")) == 1
    assert not any("Close legs" in line for line in log.lines)


def flow_run_log(town_layer, tmp_path, route):
    """The log lines of a run with the default (flow) blend, the demo town's
    streets and POIs warped for its layer `route`, with a quality report."""
    log = info_log()
    run("focusline:warpmap", {
        "INPUTS": [town_layer(n) for n in ("streets", "pois")],
        "ROUTE": town_layer(route), "REPORT": str(tmp_path / "q.json"),
        "OUTPUT": str(tmp_path / "q.gpkg")}, feedback=log)
    return log.lines


def test_warp_map_says_which_close_legs_moved(qgis_app, town_layer, tmp_path):
    lines = flow_run_log(town_layer, tmp_path, "route_parallel")
    # the flow model (the default) moves the demo's parallel legs apart
    assert "Close legs: 1 of 1 runs moved apart (1 of 1 pieces)" in lines
    # route_parallel has no acute turn: nothing said of them
    assert not any("Acute turns" in line for line in lines)


def test_warp_map_says_which_close_legs_were_sheared(qgis_app, town_layer, tmp_path):
    """A U-turn in the demo town whose legs, 15 m apart, the legs' flow
    would fold the map for: the default shears them apart, and says so."""
    from osgeo import ogr, osr
    from qgis.core import QgsProject, QgsVectorLayer
    path = str(tmp_path / "u_turn.gpkg")
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(25833)
    ds = ogr.GetDriverByName("GPKG").CreateDataSource(path)
    layer = ds.CreateLayer("u_turn", srs, ogr.wkbLineString)
    f = ogr.Feature(layer.GetLayerDefn())
    f.SetGeometry(ogr.CreateGeometryFromWkt(
        "LINESTRING (500400 5800400, 500700 5800400, 500700 5800415, "
        "500400 5800415, 500400 5800600)"))
    layer.CreateFeature(f)
    ds = None
    route = QgsVectorLayer(path + "|layername=u_turn", "u_turn", "ogr")
    assert route.isValid()
    QgsProject.instance().addMapLayer(route, False)
    log = info_log()
    run("focusline:warpmap", {
        "INPUTS": [town_layer(n) for n in ("streets", "pois")], "ROUTE": route,
        "REPORT": str(tmp_path / "q.json"), "OUTPUT": str(tmp_path / "q.gpkg")},
        feedback=log)
    assert "Close legs: 1 of 1 runs moved apart (1 of 1 pieces, 1 of them sheared)" in log.lines


def test_warp_map_says_which_acute_turns_were_zoomed(qgis_app, town_layer, tmp_path):
    lines = flow_run_log(town_layer, tmp_path, "route")
    # the demo route's 45-degree turn, zoomed in full (its arms are straight)
    assert "Acute turns: 1 of 1 zoomed (0 of them by half)" in lines
    assert not any("Close legs" in line for line in lines)
    # Station Circle's island is empty: nothing said of roundabouts
    assert not any("Roundabouts" in line for line in lines)


def test_warp_map_says_which_roundabouts_were_enlarged(qgis_app, tmp_path):
    """The demo town with a fountain on Station Circle's island: the flow
    enlarges the ring, and the log says so (nothing is said of roundabouts
    on the plain demo town, whose island is empty)."""
    from qgis.core import QgsProject, QgsVectorLayer
    town = str(tmp_path / "island.gpkg")
    ogr_features.town_with_island(TOWN, town)
    layers = {}
    for name in ("streets", "pois", "route"):
        layers[name] = QgsVectorLayer(town + "|layername=" + name, name, "ogr")
        assert layers[name].isValid()
        QgsProject.instance().addMapLayer(layers[name], False)
    log = info_log()
    run("focusline:warpmap", {
        "INPUTS": [layers["streets"], layers["pois"]], "ROUTE": layers["route"],
        "REPORT": str(tmp_path / "q.json"), "OUTPUT": str(tmp_path / "q.gpkg")},
        feedback=log)
    assert ("Roundabouts: 1 kept round, 1 with something on the island, 1 of them "
            "enlarged") in log.lines


# ---------------------------------------------------------------------------
# The blend (BLEND, ogrfocusline's -blend): flow by default, or the paper's
# ---------------------------------------------------------------------------

TOWN_CLI = ["-width", "8.0m", "40.0m", "-route", TOWN, "-route_layer", "route",
            "-densify", "0.1m"]


def cli_reference(tmp_path, name, *args):
    """ogrfocusline with the plugin's default parameters (plus args) on the
    demo town."""
    ref = str(tmp_path / name)
    code, err = ogrfocusline(*TOWN_CLI, *args, ref, TOWN)
    assert code == 0, err
    return ref


def worst_difference(got, want):
    """got, want: {key: list of (x, y)}, the same keys and vertex counts."""
    assert set(got) == set(want) and len(got) > 0
    worst = 0.0
    for key, pts in want.items():
        assert len(got[key]) == len(pts), key
        worst = max([worst] + [max(abs(a[0] - b[0]), abs(a[1] - b[1]))
                               for a, b in zip(got[key], pts)])
    return worst


def test_every_algorithm_has_the_blend_parameter_and_its_help(qgis_app):
    from qgis.core import QgsApplication
    provider = QgsApplication.processingRegistry().providerById("focusline")
    algs = provider.algorithms()
    assert len(algs) == 3
    for alg in algs:
        param = alg.parameterDefinition("BLEND")
        assert param is not None, alg.id()
        assert param.options() == ["flow", "paper"], alg.id()
        assert param.defaultValue() == "flow", alg.id()
        assert param.usesStaticStrings(), alg.id()
        text = alg.shortHelpString()
        assert "<b>Blend</b>" in text and "-blend" in text, alg.id()
        assert "<i>flow</i> (the default)" in text and "<i>paper</i>" in text, alg.id()


def test_a_blend_that_is_not_known_is_refused(qgis_app, town_layer, tmp_path):
    from qgis.core import QgsProcessingException
    with pytest.raises(QgsProcessingException, match="BLEND"):
        run("focusline:warpmap", {"INPUTS": [town_layer("pois")], "ROUTE": town_layer("route"),
                                  "BLEND": "smooth", "OUTPUT": str(tmp_path / "bad.gpkg")})
    assert not (tmp_path / "bad.gpkg").exists()


WARP_MAP_LAYERS = ["streets", "pois", "buildings", "route_parallel"]


def test_warp_map_default_blend_is_the_flow_model_of_ogrfocusline(qgis_app, town_layer,
                                                                  tmp_path):
    out = str(tmp_path / "plugin.gpkg")
    run("focusline:warpmap", {
        "INPUTS": [town_layer(n) for n in WARP_MAP_LAYERS], "ROUTE": town_layer("route"),
        "GRID": 100, "OUTPUT": out})
    default = cli_reference(tmp_path, "default.gpkg", "-grid", "100.0m")
    flow = cli_reference(tmp_path, "flow.gpkg", "-grid", "100.0m", "-blend", "flow")
    for ref in (default, flow):
        for n in WARP_MAP_LAYERS + ["route", "focus_lines", "grid"]:
            assert assert_same_layer(out, n, ref, n) > 0, n


def test_warp_map_blend_paper_equals_ogrfocusline_blend_paper(qgis_app, town_layer, tmp_path):
    out = str(tmp_path / "plugin.gpkg")
    run("focusline:warpmap", {
        "INPUTS": [town_layer(n) for n in WARP_MAP_LAYERS], "ROUTE": town_layer("route"),
        "GRID": 100, "BLEND": "paper", "OUTPUT": out})
    paper = cli_reference(tmp_path, "paper.gpkg", "-grid", "100.0m", "-blend", "paper")
    counts = {n: assert_same_layer(out, n, paper, n)
              for n in WARP_MAP_LAYERS + ["route", "focus_lines", "grid"]}
    assert counts["pois"] == 40 and counts["focus_lines"] == 16
    # and the paper's model is not the default's map
    flow = cli_reference(tmp_path, "flow.gpkg", "-grid", "100.0m")
    got, other = features(out, "pois"), features(flow, "pois")
    assert worst_difference({k: v[1] for k, v in got.items()},
                            {k: v[1] for k, v in other.items()}) > 1e-3


def test_warp_map_legs_equal_ogrfocusline_legs(qgis_app, town_layer, tmp_path):
    from qgis.core import QgsApplication
    for alg in QgsApplication.processingRegistry().providerById("focusline").algorithms():
        param = alg.parameterDefinition("LEGS")
        assert param is not None and param.defaultValue() == "auto", alg.id()
        assert param.options() == ["auto", "separate", "keep"], alg.id()
        for option in ("-legs", "-separate_legs", "-keep_legs"):
            assert option in alg.shortHelpString(), (alg.id(), option)
    layers = ["streets", "pois", "buildings"]
    parallel = TOWN_CLI[:TOWN_CLI.index("route")] + ["route_parallel", "-densify", "0.1m",
                                                      "-grid", "100.0m"]
    for legs in ("keep", "separate", "auto", None):
        name = legs or "default"
        out = str(tmp_path / ("plugin-%s.gpkg" % name))
        params = {"INPUTS": [town_layer(n) for n in layers],
                  "ROUTE": town_layer("route_parallel"), "GRID": 100, "OUTPUT": out}
        if legs:
            params["LEGS"] = legs
        run("focusline:warpmap", params)
        ref = str(tmp_path / ("cli-%s.gpkg" % name))
        code, err = ogrfocusline(*parallel, *(["-legs", legs] if legs else []), ref, TOWN)
        assert code == 0, err
        for n in layers + ["route_parallel", "grid"]:
            assert assert_same_layer(out, n, ref, n) > 0, (name, n)
    # the legs of route_parallel are 35 m apart: moving them apart changes
    # the map, and the default moves them (nothing folds there)
    pois = {name: features(str(tmp_path / ("plugin-%s.gpkg" % name)), "pois")
            for name in ("keep", "separate", "default")}
    assert worst_difference({k: v[1] for k, v in pois["keep"].items()},
                            {k: v[1] for k, v in pois["separate"].items()}) > 1e-3
    assert worst_difference({k: v[1] for k, v in pois["default"].items()},
                            {k: v[1] for k, v in pois["separate"].items()}) == 0.0


def test_warp_map_summary_counts_one_in_the_singular(qgis_app, town_layer, tmp_path):
    """One sign half way between route_parallel's legs, kept in place: the
    flow has no room to push it there, and the log counts it in the
    singular ("1 corridor intrusion"), the rest in the plural."""
    from osgeo import ogr, osr
    from qgis.core import QgsProject, QgsVectorLayer
    path = str(tmp_path / "sign.gpkg")
    ds = ogr.GetDriverByName("GPKG").CreateDataSource(path)
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(25833)
    layer = ds.CreateLayer("sign", srs, ogr.wkbPoint)
    feature = ogr.Feature(layer.GetLayerDefn())
    feature.SetGeometry(ogr.CreateGeometryFromWkt("POINT (500917.5 5800500)"))
    layer.CreateFeature(feature)
    feature = layer = ds = None
    sign = QgsVectorLayer("%s|layername=sign" % path, "sign", "ogr")
    assert sign.isValid()
    QgsProject.instance().addMapLayer(sign, False)
    log = info_log()
    run("focusline:warpmap", {
        "INPUTS": [sign], "ROUTE": town_layer("route_parallel"), "LEGS": "keep",
        "REPORT": str(tmp_path / "sign.json"), "OUTPUT": str(tmp_path / "out.gpkg")},
        feedback=log)
    quality = [line for line in log.lines if line.startswith("Quality: ")]
    assert len(quality) == 1, log.lines
    assert quality[0].startswith("Quality: 1 corridor intrusion (0.0 % of the samples")
    assert "moved out), 0 folded grid cells (" in quality[0]
    assert quality[0].endswith(", 0 new crossings, 0 polygons made invalid")
    assert any("Of the intrusions, 1 did not move" in line and "and 0 moved too little" in line
               for line in log.lines)


def test_warp_map_roundabouts_off_equals_ogrfocusline_roundabouts_none(qgis_app, town_layer,
                                                                       tmp_path):
    from qgis.core import QgsApplication
    for alg in QgsApplication.processingRegistry().providerById("focusline").algorithms():
        param = alg.parameterDefinition("ROUNDABOUTS")
        assert param is not None and param.defaultValue() is True, alg.id()
        assert "-roundabouts none" in alg.shortHelpString(), alg.id()
    out = str(tmp_path / "plugin.gpkg")
    run("focusline:warpmap", {
        "INPUTS": [town_layer(n) for n in WARP_MAP_LAYERS], "ROUTE": town_layer("route"),
        "GRID": 100, "ROUNDABOUTS": False, "OUTPUT": out})
    ref = cli_reference(tmp_path, "none.gpkg", "-grid", "100.0m", "-roundabouts", "none")
    for n in WARP_MAP_LAYERS + ["route", "grid"]:
        assert assert_same_layer(out, n, ref, n) > 0, n
    # with them found (the default) Station Circle stays where it is (within
    # the 3 cm that the far end of the 45-degree turn's zoom moves it); here
    # the flow pushes its ring off the route's arc
    default = cli_reference(tmp_path, "default.gpkg", "-grid", "100.0m")

    def radii(path):
        ring = features(path, "streets")[68][1]
        return [((x - 500700.0) ** 2 + (y - 5800500.0) ** 2) ** 0.5 for x, y in ring]
    assert max(abs(r - 25.0) for r in radii(default)) < 0.05
    assert max(radii(out)) > 28.0


def test_warp_map_turns_off_equals_ogrfocusline_turns_none(qgis_app, town_layer, tmp_path):
    from qgis.core import QgsApplication
    for alg in QgsApplication.processingRegistry().providerById("focusline").algorithms():
        param = alg.parameterDefinition("TURNS")
        assert param is not None and param.defaultValue() is True, alg.id()
        assert "-turns none" in alg.shortHelpString(), alg.id()
    out = str(tmp_path / "plugin.gpkg")
    run("focusline:warpmap", {
        "INPUTS": [town_layer(n) for n in WARP_MAP_LAYERS], "ROUTE": town_layer("route"),
        "GRID": 100, "TURNS": False, "OUTPUT": out})
    ref = cli_reference(tmp_path, "none.gpkg", "-grid", "100.0m", "-turns", "none")
    for n in WARP_MAP_LAYERS + ["route", "grid"]:
        assert assert_same_layer(out, n, ref, n) > 0, n
    # the default zooms the 45-degree turn: a POI on its arm slides along it
    default = cli_reference(tmp_path, "default.gpkg", "-grid", "100.0m")
    a, b = features(out, "pois"), features(default, "pois")
    assert max(max(abs(p[0] - q[0]), abs(p[1] - q[1]))
               for fid in a for p, q in zip(a[fid][1], b[fid][1])) > 5.0


def warped_buildings(layer):
    return {f["fid"]: [(v.x(), v.y()) for v in f.geometry().vertices()]
            for f in layer.getFeatures()}


@pytest.mark.parametrize("blend", [None, "flow", "paper"])
def test_warp_layer_blend_equals_ogrfocusline(qgis_app, town_layer, tmp_path, blend):
    params = {"INPUT": town_layer("buildings"), "ROUTE": town_layer("route"),
              "OUTPUT": "memory:"}
    cli = []
    if blend:
        params["BLEND"] = blend
        cli = ["-blend", blend]
    layer = run("focusline:warplayer", params)["OUTPUT"]
    assert layer.featureCount() == 35 and layer.crs().authid() == "EPSG:25833"
    ref = cli_reference(tmp_path, "cli.gpkg", *cli)
    want = {fid: pts for fid, (_, pts) in features(ref, "buildings").items()}
    assert worst_difference(warped_buildings(layer), want) <= 1e-9


def grid_lines(layer):
    return {(f["axis"], f["value"]): [(v.x(), v.y()) for v in f.geometry().vertices()]
            for f in layer.getFeatures()}


@pytest.mark.parametrize("blend", [None, "flow", "paper"])
def test_distortion_grid_blend_equals_the_grid_of_ogrfocusline(qgis_app, town_layer, tmp_path,
                                                               blend):
    params = {"ROUTE": town_layer("route"), "GRID": 100, "OUTPUT": "memory:"}
    cli = ["-grid", "100.0m"]
    if blend:
        params["BLEND"] = blend
        cli += ["-blend", blend]
    layer = run("focusline:distortiongrid", params)["OUTPUT"]
    ref = cli_reference(tmp_path, "cli.gpkg", *cli)
    want = {(a["axis"], a["value"]): pts for a, pts in features(ref, "grid").values()}
    assert len(want) == 26
    assert worst_difference(grid_lines(layer), want) <= 1e-9


def test_qgis_process_takes_the_blend_by_its_name(tmp_path):
    out = str(tmp_path / "qp.gpkg")
    qgis_process(os.path.join(ROOT, "plugin"), tmp_path / "profile", "focusline:warpmap", {
        "INPUTS": "%s|layername=pois" % TOWN, "ROUTE": "%s|layername=route" % TOWN,
        "BLEND": "paper", "OUTPUT": out})
    ref = cli_reference(tmp_path, "cli.gpkg", "-blend", "paper")
    assert assert_same_layer(out, "pois", ref, "pois") == 40
