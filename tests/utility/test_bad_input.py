"""Runs that must fail: exit code 1, a clear "ERROR n: ..." on stderr, and
nothing left behind (no output, no temporary file). Also -overwrite."""
import os
import re
import signal
import subprocess

import pytest
from osgeo import ogr

from conftest import (BINARY, MUNICH, TOWN_X0, TOWN_Y0, TRAUMPFAD, layer_names, listing, need,
                      read_features, run, run_ok, temporaries, write_layers, write_points, xy)

ROUTE_ARGS = ("-route_layer", "route")


def fails(tmp_path, *args, words=(), usage=None, dest="out.gpkg"):
    """Runs ogrfocusline in tmp_path, which must fail and change nothing."""
    before = listing(tmp_path)
    rc, out, err = run(*args, cwd=tmp_path)
    assert rc == 1, f"exit code {rc}, stderr:\n{err}"
    assert re.search(r"^ERROR \d+: ", err, re.M), err
    for w in words:
        assert w in err, f"{w!r} not in stderr:\n{err}"
    if usage is not None:
        assert ("Use ogrfocusline --help for the usage." in err) == usage, err
    assert "wrote" not in err
    assert listing(tmp_path) == before
    assert temporaries(tmp_path) == []
    assert not (tmp_path / dest).exists()
    return err


def test_missing_source(tmp_path, town):
    fails(tmp_path, *ROUTE_ARGS, "out.gpkg", "missing.gpkg",
          words=("missing.gpkg", "No such file or directory", "cannot open source"))


def test_one_missing_source_among_several(tmp_path, town):
    fails(tmp_path, *ROUTE_ARGS, "out.gpkg", town, "missing.gpkg",
          words=("cannot open source 'missing.gpkg'",))


def test_unreadable_source_with_garbage_content(tmp_path, town):
    (tmp_path / "junk.gpkg").write_bytes(b"this is not a dataset\n" * 20)
    fails(tmp_path, *ROUTE_ARGS, "out.gpkg", "junk.gpkg",
          words=("junk.gpkg", "not recognized as a supported file format"))


def test_unknown_option(tmp_path, town):
    fails(tmp_path, "-bogus", *ROUTE_ARGS, "out.gpkg", town,
          words=("Unknown option name '-bogus'",), usage=True)


def test_unknown_format(tmp_path, town):
    fails(tmp_path, "-f", "NOPE", *ROUTE_ARGS, "out.gpkg", town,
          words=("-f NOPE", "unknown output format"), usage=True)


def test_format_that_cannot_write_vectors(tmp_path, town):
    fails(tmp_path, "-f", "GTiff", *ROUTE_ARGS, "out.gpkg", town,
          words=("-f GTiff", "cannot create vector datasets"), usage=True)


def test_extension_that_cannot_be_guessed(tmp_path, town):
    fails(tmp_path, *ROUTE_ARGS, "out.xyz", town, dest="out.xyz",
          words=("cannot guess the output format of 'out.xyz'", "-f <format>"), usage=True)


def test_destination_without_extension_and_without_format(tmp_path, town):
    fails(tmp_path, *ROUTE_ARGS, "out", town, dest="out",
          words=("cannot guess the output format of 'out'",), usage=True)


def test_route_datasource_with_points_only(tmp_path, town):
    write_points(tmp_path / "pts.gpkg", [(1, 2), (3, 4)], srs=25833)
    fails(tmp_path, "-route", "pts.gpkg", "out.gpkg", town,
          words=("-route 'pts.gpkg' has no layer with line geometries",))


def test_route_layer_that_no_source_has(tmp_path, town):
    fails(tmp_path, "-route_layer", "nowhere", "out.gpkg", town,
          words=("-route_layer 'nowhere'", "no source has a layer of that name"))


def test_route_datasource_without_the_named_layer(tmp_path, town):
    fails(tmp_path, "-route", town, "-route_layer", "nowhere", "out.gpkg", town,
          words=("has no layer 'nowhere'",))


def test_route_layer_of_points(tmp_path, town):
    fails(tmp_path, "-route_layer", "pois", "out.gpkg", town,
          words=("route layer 'pois'", "has no line geometries"))


def test_route_whose_lines_have_no_segment(tmp_path, town):
    # a line of one point repeated (a track recorded standing still) gave
    # no focus line, and the map was written unwarped without a word
    write_layers(tmp_path / "still.gpkg", [
        {"name": "track", "geom": ogr.wkbLineString, "srs": 25833, "features": [
            {"wkt": "LINESTRING (500400 5800300, 500400 5800300, 500400 5800300)"},
            {"wkt": "LINESTRING (500500 5800300, 500500 5800300)"}]}])
    fails(tmp_path, "-route", "still.gpkg", "out.gpkg", town,
          words=("the route layer 'track' of 'still.gpkg' has no segment: its lines have no "
                 "two distinct vertices",))


def test_route_where_matching_nothing(tmp_path, town):
    fails(tmp_path, *ROUTE_ARGS, "-route_where", "name = 'no such route'", "out.gpkg", town,
          words=("has no line geometries matching -route_where",))


def test_route_outside_the_frame(tmp_path, town):
    fails(tmp_path, *ROUTE_ARGS, "-frame", "0", "0", "100", "100", "out.gpkg", town,
          words=("the route", "lies outside the frame", "0.000 0.000 100.000 100.000"))


@pytest.mark.parametrize("widths", [("40", "8"), ("0", "8"), ("-8", "40")],
                         ids=["inverted", "zero", "negative"])
def test_impossible_widths(tmp_path, town, widths):
    fails(tmp_path, *ROUTE_ARGS, "-width", *widths, "out.gpkg", town,
          words=(f"-width {widths[0]} {widths[1]}", "need 0 < old width <= new width"),
          usage=True)


def test_new_width_too_wide_for_an_explicit_frame(tmp_path, town):
    fails(tmp_path, *ROUTE_ARGS, "-width", "8", "2000", "-frame", TOWN_X0, TOWN_Y0,
          TOWN_X0 + 1200, TOWN_Y0 + 1000, "out.gpkg", town,
          words=("-width", "new width 2000 is too wide for the frame", "1200 x 1000"))


@pytest.mark.parametrize("args,option", [
    (("-width", "3mm", "15mm"), "-width"),
    (("-damping", "2cm"), "-damping"),
    (("-focus_point", "500500", "5800500", "1mm", "2mm"), "-focus_point"),
], ids=["width", "damping", "focus_point"])
def test_paper_units_without_scale(tmp_path, town, args, option):
    fails(tmp_path, *ROUTE_ARGS, *args, "out.gpkg", town,
          words=(f"{option}: paper units (cm, mm) need -scale",), usage=True)


def test_shapefile_without_prj_and_without_s_srs(tmp_path):
    write_points(tmp_path / "nocrs.shp", [(50, 40)], srs=None)
    assert not (tmp_path / "nocrs.prj").exists()
    fails(tmp_path, "-focus_point", "50", "50", "10", "20", "out.gpkg", "nocrs.shp",
          words=("layer 'nocrs' of 'nocrs.shp' has no CRS", "-s_srs"))


def test_csv_with_wkt_and_no_crs(tmp_path):
    (tmp_path / "pts.csv").write_text('WKT,name\n"POINT (50 40)",a\n')
    fails(tmp_path, "-focus_point", "50", "50", "10", "20", "out.gpkg", "pts.csv",
          words=("has no CRS",))


def test_no_route_and_no_foci_is_a_usage_error(tmp_path, town):
    fails(tmp_path, "out.gpkg", town, words=("nothing to distort",), usage=True)


def test_no_datasets_at_all(tmp_path):
    fails(tmp_path, *ROUTE_ARGS, words=("No destination and no source datasource given",),
          usage=True)


def test_destination_without_source(tmp_path):
    fails(tmp_path, *ROUTE_ARGS, "out.gpkg", words=("No source datasource given",),
          usage=True)


@pytest.mark.parametrize("args,words", [
    (("-width", "8x", "40"), ("unknown unit 'x'",)),
    (("-width", "wide", "40"), ("'wide' is not a length",)),
    (("-scale", "0"), ("-scale", "must be > 0")),
    (("-densify", "0"), ("-densify", "must be > 0 (or NONE)")),
    (("-grid", "-5"), ("-grid", "must be > 0")),
    (("-grid", "0.01"), ("-grid: a line every 0.01 working units across the frame (1300 x 1180)",
                         "makes 248002 lines, more than 20000",
                         "give a spacing of at least 0.124")),
    (("-blend", "smooth"), ("-blend: unknown blend 'smooth' (known: flow, paper)",)),
    (("-route_where",), ("-route_where needs 1 argument",)),
    (("-frame", "10", "0", "5", "100"), ("-frame 10 0 5 100", "empty or inverted")),
    (("-focus_line", "1", "2", "1", "2", "3", "4"), ("-focus_line", "zero length")),
    (("-damping", "-3"), ("-damping", ">= 0")),
    (("-work_srs", "EPSG:4326"), ("-work_srs EPSG:4326", "not a projected CRS")),
    (("-t_srs", "NOT_A_CRS"), ("-t_srs", "NOT_A_CRS")),
], ids=["unit", "not_a_length", "scale", "densify", "grid", "grid_too_fine", "blend",
        "route_where_arity",
        "frame", "focus_line_length", "damping", "work_srs", "t_srs"])
def test_bad_option_values(tmp_path, town, args, words):
    # options after the datasets are allowed; a truncated one is last
    fails(tmp_path, *ROUTE_ARGS, "out.gpkg", town, *args, words=words)


@pytest.mark.parametrize("args,n", [(("-width", "8"), "2 arguments"),
                                    (("-focus_point", "1", "2", "3"), "4 arguments"),
                                    (("-frame", "0", "0", "1"), "4 arguments")])
def test_option_missing_its_arguments(tmp_path, town, args, n):
    fails(tmp_path, *ROUTE_ARGS, "out.gpkg", town, *args,
          words=(f"{args[0]} needs {n}",), usage=True)


def test_existing_output_is_not_touched_without_overwrite(tmp_path, town):
    out = tmp_path / "out.gpkg"
    run_ok(*ROUTE_ARGS, out, town)
    data = out.read_bytes()
    os.utime(out, ns=(1_000_000_000_000_000_000, 1_000_000_000_000_000_000))
    mtime = out.stat().st_mtime_ns
    err = fails(tmp_path, *ROUTE_ARGS, "-width", "4", "20", "out.gpkg", town,
                words=("output 'out.gpkg' already exists", "-overwrite"), dest="missing")
    assert out.read_bytes() == data
    assert out.stat().st_mtime_ns == mtime
    assert "wrote" not in err


def test_existing_shapefile_output_is_not_touched_without_overwrite(tmp_path):
    pts = write_points(tmp_path / "pts.gpkg", [(50, 40)])
    run_ok("-focus_line", "20", "32", "80", "32", "32", "48", "-frame", 0, 0, 100, 64,
           tmp_path / "out.shp", pts)
    before = {p.name: p.read_bytes() for p in tmp_path.glob("out.*")}
    assert set(before) == {"out.shp", "out.shx", "out.dbf", "out.prj"}
    fails(tmp_path, "-focus_line", "20", "32", "80", "32", "32", "64", "-frame", 0, 0, 100,
          64, "out.shp", "pts.gpkg", words=("already exists",), dest="missing")
    assert {p.name: p.read_bytes() for p in tmp_path.glob("out.*")} == before


def test_overwrite_replaces_an_existing_output(tmp_path, town):
    out = tmp_path / "out.gpkg"
    write_points(out, [(1, 2)], name="old_layer")
    run_ok("-overwrite", *ROUTE_ARGS, out, town)
    assert "old_layer" not in layer_names(out)
    assert len(read_features(out, "streets")) == 77
    assert listing(tmp_path) == ["out.gpkg"]


def test_overwrite_replaces_an_existing_shapefile_and_its_sidecars(tmp_path):
    pts = write_points(tmp_path / "pts.gpkg", [(50, 40), (50, 54)])
    shp = tmp_path / "out.shp"
    write_points(shp, [(1, 1), (2, 2), (3, 3)], srs=4326)
    (tmp_path / "out.cpg").write_text("UTF-8")
    run_ok("-overwrite", "-focus_line", "20", "32", "80", "32", "32", "48", "-frame", 0, 0,
           100, 64, shp, pts)
    assert xy(shp) == [(50.0, 46.0), (50.0, 60.0)]
    # the old dataset's files are all gone, its stale .cpg too
    assert sorted(p.name for p in tmp_path.glob("out.*")) == \
        ["out.dbf", "out.prj", "out.shp", "out.shx"]
    assert temporaries(tmp_path) == []


def test_overwrite_of_a_shapefile_directory(tmp_path, town):
    out = tmp_path / "outdir"
    run_ok("-f", "ESRI Shapefile", *ROUTE_ARGS, "-width", "4", "20", out, town)
    run_ok("-f", "ESRI Shapefile", "-overwrite", *ROUTE_ARGS, "-route_where",
           "name = 'route with turns'", out, town)
    assert sorted(p.name for p in out.glob("*.shp")) == sorted(
        ["streets.shp", "pois.shp", "buildings.shp", "route.shp", "route_parallel.shp",
         "frame.shp", "focus_lines.shp"])
    assert temporaries(tmp_path) == []


def test_output_in_a_directory_that_does_not_exist(tmp_path, town):
    fails(tmp_path, *ROUTE_ARGS, "nodir/out.gpkg", town, dest="nodir",
          words=("cannot create output 'nodir/out.gpkg'",))


def test_multi_layer_source_into_a_single_layer_file_fails_cleanly(tmp_path, town):
    fails(tmp_path, *ROUTE_ARGS, "out.fgb", town, dest="out.fgb",
          words=("output", "out.fgb", "holds one layer, but the sources have 6"))


@pytest.mark.parametrize("case", ["route", "foci", "output"])
def test_error_messages_say_it_once_and_keep_the_reason(tmp_path, town, case):
    """The message of a failed GDAL call is the run's message plus GDAL's own
    reason, e.g. "-route 'x.gpkg': cannot open it: x.gpkg: No such file or
    directory", not the start of the message twice."""
    if case == "route":
        args, lead = ("-route", "nothere.gpkg", "out.gpkg", town), "-route 'nothere.gpkg'"
    elif case == "foci":
        args, lead = (*ROUTE_ARGS, "-foci", "nothere.gpkg", "out.gpkg", town), \
            "-foci 'nothere.gpkg'"
    else:
        args, lead = (*ROUTE_ARGS, "nodir/out.gpkg", town), "cannot create output"
    err = fails(tmp_path, *args, dest="nodir")
    errors = re.findall(r"^ERROR \d+: (.*)$", err, re.M)
    assert len(errors) == 1, errors
    msg = errors[0]
    assert msg.startswith(lead)
    assert msg.count(lead) == 1, f"message repeats itself: {msg!r}"
    reason = msg.rsplit(": ", 1)[-1] if ": " in msg else ""
    assert reason.strip(), f"no reason given: {msg!r}"
    if case in ("route", "foci"):
        assert "No such file or directory" in msg, msg


def test_failed_run_into_a_shp_directory_leaves_no_files_of_other_layers(tmp_path):
    # layer b cannot be written to a shapefile (a geometry collection): the
    # run fails after layer a was written, and must leave nothing at all
    write_layers(tmp_path / "src.gpkg", [
        {"name": "a", "geom": ogr.wkbPoint, "features": [{"wkt": "POINT (50 40)"}]},
        {"name": "b", "geom": ogr.wkbGeometryCollection,
         "features": [{"wkt": "GEOMETRYCOLLECTION (POINT (50 45))"}]}])
    fails(tmp_path, "-f", "ESRI Shapefile", "-focus_point", 50, 50, 10, 20, "-frame", 0, 0,
          100, 100, "outdir", "src.gpkg", dest="outdir",
          words=("cannot create layer 'b'", "not supported in shapefiles"))


def test_two_layers_into_a_shp_name_are_refused_before_anything_is_written(tmp_path):
    write_layers(tmp_path / "src.gpkg", [
        {"name": "a", "geom": ogr.wkbPoint, "features": [{"wkt": "POINT (50 40)"}]},
        {"name": "b", "geom": ogr.wkbPoint, "features": [{"wkt": "POINT (50 45)"}]}])
    fails(tmp_path, "-focus_point", 50, 50, 10, 20, "-frame", 0, 0, 100, 100, "out.shp",
          "src.gpkg", dest="out.shp",
          words=("output 'out.shp' (ESRI Shapefile) holds one layer, but the sources have 2",))


def test_vrt_layer_whose_source_layer_is_missing(tmp_path, town):
    """A VRT layer whose source layer does not exist says so only the first
    time it is looked at: with the flow model, the search for roundabouts
    looked first and the layer was written empty without a word. Every
    source layer is now looked at before anything reads it."""
    (tmp_path / "src.vrt").write_text(
        "<OGRVRTDataSource><OGRVRTLayer name='streets'><SrcDataSource>%s</SrcDataSource>"
        "<SrcLayer>streets</SrcLayer></OGRVRTLayer><OGRVRTLayer name='ghost'>"
        "<SrcDataSource>%s</SrcDataSource><SrcLayer>nothere</SrcLayer></OGRVRTLayer>"
        "</OGRVRTDataSource>" % (town, town))
    fails(tmp_path, "-route", town, *ROUTE_ARGS, "out.gpkg", "src.vrt",
          words=("cannot read layer 'ghost' of 'src.vrt': ",
                 "Failed to find layer 'nothere'"))


def test_source_that_breaks_off_while_the_model_is_set_up(tmp_path):
    """The flow model is set up in the background while the first features
    are read: a source that breaks off then (the Munich extract cut at
    500,000 bytes; -roundabouts none, so that nothing reads it before) fails
    the run with the reading's message, once the set-up has stopped, and
    leaves nothing behind."""
    pbf = need(MUNICH)
    cut = tmp_path / "cut.osm.pbf"
    cut.write_bytes(pbf.read_bytes()[:500000])
    err = fails(tmp_path, "-roundabouts", "none", "-route", pbf, "-route_layer",
                "multilinestrings", "-route_where", TRAUMPFAD, "out.gpkg", "cut.osm.pbf",
                words=("reading 'cut.osm.pbf' failed: ", "parsing"))
    assert len(re.findall(r"^ERROR \d+: ", err, re.M)) == 1, err


def test_failed_overwrite_keeps_the_old_output(tmp_path, town):
    out = tmp_path / "out.gpkg"
    run_ok(*ROUTE_ARGS, out, town)
    data = out.read_bytes()
    err = fails(tmp_path, "-overwrite", *ROUTE_ARGS, "-route_where", "name = 'none'",
                "out.gpkg", town, dest="missing", words=("matching -route_where",))
    assert out.read_bytes() == data
    assert "wrote" not in err


# A GeoPackage that cannot grow (SQLite's max_page_count) stands for a full
# disk: the message names the cause SQLite gives, not what fails after it
# (a full database rolls its transaction back, so the COMMIT, the ROLLBACK
# and the triggers after it fail too), and nothing is left behind.
def test_full_output_while_features_are_written(tmp_path):
    pbf = need(MUNICH)
    err = fails(tmp_path, "--config", "OGR_SQLITE_PRAGMA", "max_page_count=500",
                "-route", pbf, "-route_layer", "multilinestrings", "-route_where", TRAUMPFAD,
                "out.gpkg", pbf,
                words=("cannot write feature ", "database or disk is full"))
    assert "no transaction is active" not in err


def test_full_output_when_it_is_closed(tmp_path, town):
    err = fails(tmp_path, "--config", "OGR_SQLITE_PRAGMA", "max_page_count=60",
                *ROUTE_ARGS, "out.gpkg", town,
                words=("writing 'out.gpkg' failed: ", "database or disk is full"))
    assert "no transaction is active" not in err
    assert len(err) < 1000


# Ctrl-C (SIGINT), SIGTERM and SIGHUP stop a run as a cancelled progress
# does: nothing is left of the output being written, an existing output
# stays as it was, and the program then ends by the signal (a shell sees
# 128 + its number), so that a shell's loop of runs stops too.

@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP])
def test_a_signal_stops_the_run_and_leaves_the_old_output(tmp_path, sig):
    pbf = need(MUNICH)
    args = ["-overwrite", "-route", pbf, "-route_layer", "multilinestrings", "-route_where",
            TRAUMPFAD, "out.gpkg", pbf]
    (tmp_path / "out.gpkg").write_bytes(b"an older output")
    env = dict(os.environ, PROJ_NETWORK="OFF")
    proc = subprocess.Popen([str(BINARY), "-progress", *map(str, args)], cwd=tmp_path,
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    # the first progress ("0") comes once the model's set-up has started,
    # long before the run's end (about 2 s, more under the sanitizers)
    assert proc.stdout.read(1) == b"0"
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=120)
    err = err.decode()
    assert proc.returncode == -sig, err  # ended by the signal
    name = signal.Signals(sig).name
    assert f"ogrfocusline: stopped by signal {int(sig)} ({name}); the output was not written" \
        in err, err
    assert "progress callback" not in err and "wrote" not in err, err
    assert listing(tmp_path) == ["out.gpkg"]
    assert (tmp_path / "out.gpkg").read_bytes() == b"an older output"


def test_a_report_that_cannot_be_written_fails_before_the_warp(tmp_path, town):
    # it was found out after the whole warp, and the message named the
    # report's temporary file
    err = fails(tmp_path, *ROUTE_ARGS, "-report", "nodir/report.json", "out.gpkg", town,
                words=("-report 'nodir/report.json': cannot write it: No such file or "
                       "directory",))
    assert "focusline-tmp" not in err
