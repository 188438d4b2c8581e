"""Which rings of the data -roundabouts auto takes for roundabouts on the
route, on maps made here: a ring drawn as three ways, a square block the
route runs along, a ring too large, a ring the route only touches."""
import json
import math

import pytest

from conftest import run_ok, write_layers


def ring_points(cx, cy, r, n=24, start=-90.0):
    """n + 1 points of a circle, counter-clockwise from the angle start
    (degrees), the last equal to the first."""
    pts = [(cx + r * math.cos(math.radians(start + 360.0 * k / n)),
            cy + r * math.sin(math.radians(start + 360.0 * k / n))) for k in range(n)]
    return pts + [pts[0]]


def wkt(pts):
    return "LINESTRING (%s)" % ", ".join("%r %r" % p for p in pts)


def town(path, streets):
    """A map in EPSG:25833 with the given streets (list of point lists) and
    a route up from the south to the ring's bottom, a quarter along the
    ring of radius 25 m round (0, 0), and out east."""
    ring = ring_points(500000.0, 5800000.0, 25.0)
    route = [(500000.0, 5799700.0)] + ring[0:7] + [(500300.0, 5800000.0)]
    write_layers(path, [
        {"name": "streets", "srs": 25833, "geom": 2,
         "features": [{"fid": i + 1, "wkt": wkt(s)} for i, s in enumerate(streets)]},
        {"name": "route", "srs": 25833, "geom": 2, "features": [{"wkt": wkt(route)}]},
    ])
    return ring


def report(tmp_path, src, *args):
    out, rep = tmp_path / "out.gpkg", tmp_path / "report.json"
    run_ok("-route_layer", "route", "-report", rep, *args, out, src)
    with open(rep, encoding="utf-8") as fh:
        return json.load(fh)


def test_a_ring_drawn_as_three_ways_is_one_roundabout(tmp_path):
    ring = ring_points(500000.0, 5800000.0, 25.0)
    src = tmp_path / "three.gpkg"
    town(src, [ring[0:9], ring[8:17], ring[16:25]])
    r = report(tmp_path, src)
    rb = r["roundabouts"]
    assert rb["count"] == 1
    assert sorted(f["fid"] for f in rb["kept"][0]["features"]) == [1, 2, 3]
    assert rb["kept"][0]["spread_before"] < 1e-3
    assert abs(rb["kept"][0]["spread_after"] - rb["kept"][0]["spread_before"]) < 1e-6
    # none: the flow pushes the rest of the ring off the route's arc
    (tmp_path / "none").mkdir()
    r = report(tmp_path / "none", src, "-roundabouts", "none")
    assert r["roundabouts"]["count"] == 0


def no_roundabout_cases():
    """(streets, route) of maps with a ring that is no roundabout on the
    route."""
    ring = ring_points(500000.0, 5800000.0, 25.0)
    big = ring_points(500000.0, 5800000.0, 45.0)
    square = [(499975.0, 5799975.0), (500025.0, 5799975.0), (500025.0, 5800025.0),
              (499975.0, 5800025.0), (499975.0, 5799975.0)]
    return {
        # a square block of 50 m drawn as one closed way, the route along
        # two of its sides: not round
        "square block": (square, [(500025.0, 5799700.0), (500025.0, 5800025.0),
                                  (499975.0, 5800025.0), (499975.0, 5800300.0)]),
        # radius 45 m > W1 = 40 m: a square of houses, not a roundabout
        "larger than W1": (big, [(500000.0, 5799700.0)] + big[0:7] + [(500300.0, 5800000.0)]),
        # the route passes the ring's bottom point and goes on straight
        "only touched": (ring, [(499700.0, 5799975.0), (500000.0, 5799975.0),
                                (500300.0, 5799975.0)]),
        # a route once round the ring: nothing of it is left to keep
        "wholly on the route": (ring, ring),
    }


@pytest.mark.parametrize("case", sorted(no_roundabout_cases()))
def test_rings_that_are_no_roundabout_on_the_route(tmp_path, case):
    street, route = no_roundabout_cases()[case]
    src = tmp_path / "map.gpkg"
    write_layers(src, [
        {"name": "streets", "srs": 25833, "geom": 2,
         "features": [{"fid": 1, "wkt": wkt(street)}]},
        {"name": "route", "srs": 25833, "geom": 2, "features": [{"wkt": wkt(route)}]},
    ])
    assert report(tmp_path, src)["roundabouts"]["count"] == 0
