"""The warp on every core (GDAL_NUM_THREADS, as GDAL's own drivers read
it): the model's set-up and the warping of the features are shared out
over the threads, and the output is the same whatever their number."""
import sys
from pathlib import Path

import pytest

from conftest import MUNICH, TOWN, TRAUMPFAD, run_ok

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from ogr_features import features  # noqa: E402


def layers(path):
    from osgeo import ogr
    ds = ogr.Open(str(path))
    return [ds.GetLayer(i).GetName() for i in range(ds.GetLayerCount())]


def same_output(a, b):
    """Every layer of a and b holds the same features, attributes and
    coordinates bit for bit; returns the number of features."""
    assert layers(a) == layers(b)
    total = 0
    for name in layers(a):
        fa, fb = features(a, name), features(b, name)
        assert fa == fb, name
        total += len(fa)
    return total


def warp(tmp_path, threads, *args):
    out = tmp_path / ("out_%s.gpkg" % threads)
    config = ["--config", "GDAL_NUM_THREADS", threads] if threads else []
    _, err = run_ok(*config, "-report", tmp_path / ("r_%s.json" % threads), *args[:-1],
                    out, args[-1], timeout=300)
    return out, (tmp_path / ("r_%s.json" % threads)).read_text()


@pytest.mark.parametrize("blend", ["flow", "paper"])
def test_one_thread_two_threads_and_all_cores_write_the_same(tmp_path, blend):
    args = ("-route_layer", "route", "-blend", blend, "-grid", "20", TOWN)
    one, report_one = warp(tmp_path, "1", *args)
    two, report_two = warp(tmp_path, "2", *args)
    every, report_every = warp(tmp_path, None, *args)
    # streets, pois, buildings, route, route_parallel, frame, focus lines, grid
    assert same_output(one, two) == same_output(one, every) > 77 + 40 + 35
    assert report_one == report_two == report_every


def test_munich_with_one_and_two_threads(tmp_path):
    if not MUNICH.exists():
        pytest.skip("no shared Munich data")
    args = ("-route", MUNICH, "-route_layer", "multilinestrings", "-route_where", TRAUMPFAD,
            MUNICH)
    one, report_one = warp(tmp_path, "1", *args)
    two, report_two = warp(tmp_path, "2", *args)
    assert same_output(one, two) > 14000
    assert report_one == report_two


def test_paper_blend_skips_the_roundabouts_unless_a_report_asks(tmp_path):
    """With the paper's blend the sources are not read again for
    roundabouts (they change nothing in its map) unless the quality report
    needs them: the output is the same bit for bit either way, and the
    report still finds Station Circle."""
    a, b = tmp_path / "a.gpkg", tmp_path / "b.gpkg"
    args = ["-route_layer", "route", "-blend", "paper"]
    run_ok(*args, a, TOWN)
    run_ok(*args, "-report", tmp_path / "r.json", b, TOWN)
    assert same_output(a, b) > 0
    import json
    report = json.loads((tmp_path / "r.json").read_text())
    assert report["roundabouts"]["count"] == 1


def many_lines(path, n):
    """n short lines (field idx = 0 .. n-1, in FID order) on a grid 600 m x
    420 m round a straight route of 500 m in layer `route` (EPSG:25832)."""
    from osgeo import ogr, osr
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(25832)
    ds = ogr.GetDriverByName("GPKG").CreateDataSource(str(path))
    route = ds.CreateLayer("route", srs, ogr.wkbLineString)
    f = ogr.Feature(route.GetLayerDefn())
    f.SetGeometry(ogr.CreateGeometryFromWkt(
        "LINESTRING (499750 5800000, 500250 5800000)"))
    route.CreateFeature(f)
    lines = ds.CreateLayer("lines", srs, ogr.wkbLineString)
    lines.CreateField(ogr.FieldDefn("idx", ogr.OFTInteger))
    lines.StartTransaction()
    columns = 150
    for i in range(n):
        x, y = 499700.0 + 4.0 * (i % columns), 5799790.0 + 3.0 * (i // columns)
        f = ogr.Feature(lines.GetLayerDefn())
        f.SetField("idx", i)
        f.SetGeometry(ogr.CreateGeometryFromWkt(
            "LINESTRING (%r %r, %r %r)" % (x, y, x + 1.0, y + 0.5)))
        lines.CreateFeature(f)
    lines.CommitTransaction()
    ds = None


def test_more_batches_than_are_held_while_the_model_is_set_up(tmp_path):
    """While the flow model is set up on threads of its own, the reading
    thread reads on into at most 4 batches of 4,096 features; a fifth full
    one waits for the model, then all of them are warped and written in
    the order read, and the rest goes through as usual. With one thread the
    model is set up first and nothing is held. 21,000 features (more than
    5 batches): the same output either way, every feature once and in
    order, the lines near the route pushed away from it and those beyond
    the fade where they were."""
    src = tmp_path / "many.gpkg"
    n = 21000
    many_lines(src, n)
    args = ("-route_layer", "route", src)
    one, report_one = warp(tmp_path, "1", *args)
    two, report_two = warp(tmp_path, "2", *args)
    assert same_output(one, two) > n
    assert report_one == report_two
    before, after = features(src, "lines"), features(two, "lines")
    assert sorted(after) == sorted(before) and len(after) == n
    assert [after[fid][0]["idx"] for fid in sorted(after)] == list(range(n))
    for fid, (attrs, pts) in before.items():
        x, y = pts[0]
        moved = after[fid][1][0]
        dy = y - 5800000.0
        if 499900.0 <= x <= 500100.0 and 5.0 <= abs(dy) <= 15.0:
            # beside the middle of the route, outside its old half-width
            # (4 m): pushed out beyond the new one (20 m), on its side
            assert abs(moved[1] - 5800000.0) > 20.0 and (moved[1] - 5800000.0) * dy > 0
            assert abs(moved[0] - x) < 0.5
        if abs(dy) > 200.0:
            assert moved == (x, y)
