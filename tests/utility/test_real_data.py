"""Real OpenStreetMap extracts (read-only, /work/shared/data): Munich's old
town warped along the Traumpfad München-Venedig hiking route, and Helsinki.
Skipped when the files are absent."""
import re

import pytest
from osgeo import gdal, ogr

from conftest import (HELSINKI, MUNICH, TRAUMPFAD, max_diff, need, open_vector, run_ok,
                      srs_of, summary, transformer, vertices)

MUNICH_COUNTS = {"points": 7321, "lines": 3785, "multilinestrings": 126,
                 "multipolygons": 3052, "other_relations": 415}


def traumpfad_args(pbf):
    return ("-route", pbf, "-route_layer", "multilinestrings", "-route_where", TRAUMPFAD)


@pytest.fixture(name="munich_default", scope="module")
def munich_default_fixture(tmp_path_factory):
    """One run with every default: (output, stderr)."""
    pbf = need(MUNICH)
    out = tmp_path_factory.mktemp("munich") / "munich.gpkg"
    _, err = run_ok(*traumpfad_args(pbf), out, pbf)
    return out, err


@pytest.fixture(name="munich_plain", scope="module")
def munich_plain_fixture(tmp_path_factory):
    """The same run with -densify NONE, so that vertices match one to one."""
    pbf = need(MUNICH)
    out = tmp_path_factory.mktemp("munich") / "munich_plain.gpkg"
    _, err = run_ok(*traumpfad_args(pbf), "-densify", "NONE", out, pbf)
    return out, err


def counts(path):
    ds = open_vector(path)
    return {ds.GetLayer(i).GetName(): ds.GetLayer(i).GetFeatureCount()
            for i in range(ds.GetLayerCount())}


def osm_features(path, layer, key="osm_id", where=None):
    """{key: (attributes, geometry)} of a layer, read as the OSM driver wants
    (interleaved, dataset order) when the file is an OSM file."""
    ds = gdal.OpenEx(str(path), gdal.OF_VECTOR)
    out = {}
    lyr = ds.GetLayerByName(layer)
    if where:
        lyr.SetAttributeFilter(where)
    if ds.GetDriver().ShortName == "OSM":
        while True:
            f, from_layer = ds.GetNextFeature()
            if f is None:
                break
            if from_layer.GetName() != layer:
                continue
            if where and f.GetField("name") != TRAUMPFAD.split("'")[1]:
                continue
            g = f.GetGeometryRef()
            out[f.GetField(key)] = (f.items(), g.Clone() if g else None)
    else:
        for f in lyr:
            g = f.GetGeometryRef()
            out[f.GetField(key)] = (f.items(), g.Clone() if g else None)
    return out


def test_munich_every_layer_keeps_its_features(munich_default):
    out, err = munich_default
    assert counts(out) == dict(MUNICH_COUNTS, focus_lines=86)
    s = summary(err)
    assert s["features"] == sum(MUNICH_COUNTS.values())
    assert s["route"] == 86
    assert s["work"].startswith("+proj=tmerc")
    assert (s["w0"], s["w1"], s["damping"]) == (8.0, 40.0, 40.0)


def test_munich_output_is_in_lonlat_wgs84(munich_default):
    out, _ = munich_default
    ds = open_vector(out)
    for name in list(MUNICH_COUNTS) + ["focus_lines"]:
        srs = ds.GetLayerByName(name).GetSpatialRef()
        assert srs is not None and srs.IsGeographic(), name
        srs.AutoIdentifyEPSG()
        assert srs.GetAuthorityCode(None) == "4326", name
    ext = ds.GetLayerByName("lines").GetExtent()  # (minx, maxx, miny, maxy)
    assert 11.4 < ext[0] < ext[1] < 11.8 and 48.0 < ext[2] < ext[3] < 48.3


def test_munich_attributes_are_kept(munich_default):
    pbf = need(MUNICH)
    out, _ = munich_default
    for layer in ("points", "lines"):
        src = osm_features(pbf, layer)
        dst = osm_features(out, layer)
        assert len(dst) == len(src) == MUNICH_COUNTS[layer]
        named = [k for k, (a, _) in src.items() if a.get("name")][:200]
        assert len(named) == 200
        for k in named:
            assert dst[k][0]["name"] == src[k][0]["name"]
            assert dst[k][0]["other_tags"] == src[k][0]["other_tags"]
        assert {k: a for k, (a, _) in dst.items()} == {k: a for k, (a, _) in src.items()}


def route_in(path, srs_to):
    """The Traumpfad as one geometry, in srs_to."""
    feats = osm_features(path, "multilinestrings", where=TRAUMPFAD)
    assert len(feats) == 1
    (_, geom), = feats.values()
    geom.Transform(transformer(4326, srs_to))
    return geom


def test_munich_route_stays_but_for_its_zoomed_turn(munich_plain):
    pbf = need(MUNICH)
    out, _ = munich_plain
    before = osm_features(pbf, "multilinestrings", where=TRAUMPFAD)
    after = osm_features(out, "multilinestrings", where=TRAUMPFAD)
    assert list(after) == list(before)
    (_, g0), = before.values()
    (_, g1), = after.values()
    assert g0.GetGeometryCount() == g1.GetGeometryCount() == 27
    v0, v1 = vertices(g0), vertices(g1)
    assert len(v0) == len(v1)
    # every vertex stays (1e-9 degrees: 0.1 mm) but those within reach of
    # the zoom of the 77-degree turn (docs/quality.md, "Acute turns"): they
    # move out along the route, its corner magnified, and stay within 5 m
    # of its line
    route = route_in(pbf, 25832)
    to_utm = transformer(4326, 25832)
    pt = ogr.Geometry(ogr.wkbPoint)
    moved = []
    for a, b in zip(v0, v1):
        if max_diff([a], [b]) < 1e-9:
            continue
        xa, ya, _ = to_utm.TransformPoint(a[0], a[1])
        xb, yb, _ = to_utm.TransformPoint(b[0], b[1])
        pt.AddPoint_2D(xb, yb)
        moved.append(((xa, ya), route.Distance(pt)))
    assert 5 <= len(moved) <= 20
    assert max(d for _, d in moved) < 5.0
    # all near one apex: within 120 m of each other
    xs, ys = [p[0] for p, _ in moved], [p[1] for p, _ in moved]
    assert max(xs) - min(xs) < 120.0 and max(ys) - min(ys) < 120.0


def test_munich_the_corridor_opens_and_far_streets_stay(munich_plain):
    pbf = need(MUNICH)
    out, err = munich_plain
    route = route_in(pbf, 25832)
    src = osm_features(pbf, "lines")
    dst = osm_features(out, "lines")
    to_utm = transformer(4326, 25832)
    m = re.search(r"working CRS (.*), frame (\S+) (\S+) (\S+) (\S+)", err)
    work = srs_of(m.group(1))
    frame = [float(m.group(i)) for i in range(2, 6)]
    to_work = transformer(4326, m.group(1))
    assert work.IsProjected()
    pt = ogr.Geometry(ogr.wkbPoint)
    near = farther = outside = 0
    for key, (attrs, g0) in src.items():
        if not attrs.get("highway") or g0 is None:
            continue
        v0, v1 = vertices(g0), vertices(dst[key][1])
        assert len(v0) == len(v1)
        for p, q in zip(v0, v1):
            wx, wy = to_work.TransformPoint(*p)[:2]
            if not (frame[0] < wx < frame[2] and frame[1] < wy < frame[3]):
                outside += 1
                assert max_diff([q], [p]) < 1e-9  # beyond the frame nothing moves
                continue
            pt.SetPoint_2D(0, *to_utm.TransformPoint(*p)[:2])
            d0 = pt.Distance(route)
            if 4.0 <= d0 <= 20.0:
                pt.SetPoint_2D(0, *to_utm.TransformPoint(*q)[:2])
                near += 1
                farther += pt.Distance(route) > d0
    assert near > 200
    assert farther >= 0.7 * near, f"{farther} of {near} street vertices moved away"
    assert outside > 1000


def test_helsinki_focus_line_keeps_every_feature(tmp_path):
    pbf = need(HELSINKI)
    copy = tmp_path / "ogr2ogr.gpkg"
    gdal.VectorTranslate(str(copy), str(pbf), format="GPKG")
    want = counts(copy)
    out = tmp_path / "out.gpkg"
    # along Pohjoisesplanadi, given in lon/lat
    _, err = run_ok("-coord_srs", "EPSG:4326", "-focus_line", "24.9450", "60.1680", "24.9530",
                    "60.1675", "6", "18", out, pbf)
    assert counts(out) == dict(want, focus_lines=1)
    s = summary(err)
    assert (s["route"], s["lines"], s["points"]) == (0, 1, 0)
    assert s["features"] == sum(want.values()) > 5000
