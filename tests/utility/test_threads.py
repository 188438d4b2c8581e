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
