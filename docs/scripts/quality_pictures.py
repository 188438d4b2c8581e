#!/usr/bin/python3
"""Draws the pictures of docs/quality.md: the demo town before the warp,
with the paper's model and with the flow model (and the flow with
-legs keep for the parallel legs, with -turns none for the acute turn),
zoomed on a route end, on the acute turn, on the roundabout (also with a
fountain on its island, kept and enlarged, and with a path round the
fountain that the route runs along too), on the parallel legs and on a
U-turn whose legs 15 m apart are sheared apart (with -legs keep and
-legs separate too). Runs ogrfocusline from a build tree.

    quality_pictures.py <ogrfocusline> <town.gpkg> <work folder> <images folder> [name ...]

With names (turn, acute_turn, roundabout, parallel_legs,
roundabout_island, nested_roundabouts, sheared_legs), only those pictures.

Needs Debian's python3-gdal and python3-matplotlib (/usr/bin/python3).
"""
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from before_after import draw  # noqa: E402

# name, route layer, zoom box (EPSG:25833), what it shows
VIEWS = [
    ("turn", "route", (500230, 5800240, 500470, 5800450), "a turn of the route"),
    ("acute_turn", "route", (500520, 5800560, 500790, 5800790), "the 45-degree turn"),
    ("roundabout", "route", (500590, 5800390, 500810, 5800610), "the roundabout on the route"),
    ("parallel_legs", "route_parallel", (500800, 5800250, 501040, 5800450),
     "parallel legs 35 m apart"),
    ("roundabout_island", "route", (500590, 5800390, 500810, 5800610),
     "the roundabout with a fountain on its island"),
    ("nested_roundabouts", "route_nested", (500550, 5800350, 500850, 5800650),
     "a path round the fountain inside the roundabout, both on the route"),
    ("sheared_legs", "route_u_turn", (500330, 5800300, 500780, 5800560),
     "a U-turn with legs 15 m apart"),
]


# the panels after "before": label and the options that make them
PANELS = [("-blend paper", ["-blend", "paper"]),
          ("-blend flow (default)", ["-blend", "flow"])]
LEGS_PANEL = ("-blend flow -legs keep", ["-blend", "flow", "-legs", "keep"])
LEGS_DEFAULT = ("-blend flow (default: legs moved apart)", ["-blend", "flow"])
TURNS_PANEL = ("-blend flow -turns none", ["-blend", "flow", "-turns", "none"])
EXTRA = {"parallel_legs": LEGS_PANEL, "acute_turn": TURNS_PANEL}
SHEAR_PANELS = [("-legs keep", ["-legs", "keep"]),
                ("-legs separate (the legs' flow)", ["-legs", "separate"]),
                ("-legs auto (default: sheared)", [])]
# the U-turn of tests/utility/test_quality_flow.py (u_turn_route)
U_TURN = ("LINESTRING (500400 5800400, 500700 5800400, 500700 5800415, "
          "500400 5800415, 500400 5800600)")
ISLAND_PANELS = [("-roundabouts keep", ["-roundabouts", "keep"]),
                 ("-roundabouts enlarge (default)", ["-roundabouts", "enlarge"])]


def town_with_fountain(town, path):
    """A copy of the town with a fountain 6 m south of Station Circle's
    centre, so that the roundabout has something on its island."""
    from osgeo import gdal, ogr
    gdal.VectorTranslate(path, town, format="GPKG")
    ds = ogr.Open(path, 1)
    layer = ds.GetLayerByName("pois")
    f = ogr.Feature(layer.GetLayerDefn())
    f.SetField("name", "Station Circle Fountain")
    f.SetGeometry(ogr.CreateGeometryFromWkt("POINT (500700 5800494)"))
    layer.CreateFeature(f)
    ds = None


def without_routes(ds):
    """Deletes the town's own route layers from ds; their CRS."""
    srs = ds.GetLayerByName("route").GetSpatialRef().Clone()
    for name in ("route", "route_parallel"):
        for k in range(ds.GetLayerCount()):
            if ds.GetLayer(k).GetName() == name:
                ds.DeleteLayer(k)
                break
    return srs


def ring_wkt(cx, cy, r, n=24):
    """A closed n-gon of radius r about (cx, cy), from its east point."""
    pts = [(cx + r * math.cos(2 * math.pi * k / n), cy + r * math.sin(2 * math.pi * k / n))
           for k in range(n + 1)]
    pts[-1] = pts[0]
    return "LINESTRING (" + ", ".join("%.3f %.3f" % p for p in pts) + ")"


def town_with_nested_rings(town, path):
    """The town with the fountain of town_with_fountain, a footway of
    radius 12 m round it inside Station Circle (radius 25 m) and, instead
    of the town's own routes, a route (layer route_nested) up the south
    arm, along Station Circle's south-east quarter, in along its east arm
    to the footway, along that to its top and out north: the route runs
    along both rings."""
    from osgeo import ogr
    town_with_fountain(town, path)
    ds = ogr.Open(path, 1)
    srs = without_routes(ds)
    streets = ds.GetLayerByName("streets")
    f = ogr.Feature(streets.GetLayerDefn())
    f.SetField("name", "Fountain Path")
    f.SetField("highway", "footway")
    f.SetGeometry(ogr.CreateGeometryFromWkt(ring_wkt(500700.0, 5800500.0, 12.0)))
    streets.CreateFeature(f)
    station_circle = streets.GetFeature(68)  # referenced while its geometry is read
    circle = station_circle.GetGeometryRef().GetPoints()
    # Station Circle's vertices from its bottom round to its east point
    quarter = [p for p in circle if p[0] >= 500700.0 and p[1] <= 5800500.0]
    quarter.sort(key=lambda p: math.atan2(p[1] - 5800500.0, p[0] - 500700.0))
    inner = [(500700.0 + 12.0 * math.cos(math.pi * k / 12),
              5800500.0 + 12.0 * math.sin(math.pi * k / 12)) for k in range(7)]
    pts = [(500700.0, 5800310.0)] + quarter + inner + [(500700.0, 5800690.0)]
    layer = ds.CreateLayer("route_nested", srs, ogr.wkbLineString)
    f = ogr.Feature(layer.GetLayerDefn())
    f.SetGeometry(ogr.CreateGeometryFromWkt(
        "LINESTRING (" + ", ".join("%.3f %.3f" % p for p in pts) + ")"))
    layer.CreateFeature(f)
    ds = None


def town_with_u_turn(town, path):
    """A copy of the town whose only route is U_TURN, in a layer
    route_u_turn (the town's own routes left out)."""
    from osgeo import gdal, ogr
    gdal.VectorTranslate(path, town, format="GPKG")
    ds = ogr.Open(path, 1)
    srs = without_routes(ds)
    layer = ds.CreateLayer("route_u_turn", srs, ogr.wkbLineString)
    f = ogr.Feature(layer.GetLayerDefn())
    f.SetGeometry(ogr.CreateGeometryFromWkt(U_TURN))
    layer.CreateFeature(f)
    ds = None


def warp(exe, town, out, route_layer, options):
    subprocess.run([exe, "-q", "-overwrite", "-route_layer", route_layer, *options,
                    "-grid", "10", out, town], check=True)


def main(argv):
    if len(argv) < 5:
        print(__doc__, file=sys.stderr)
        return 1
    exe, town, work, images = argv[1:5]
    only = set(argv[5:])
    os.makedirs(work, exist_ok=True)
    island = os.path.join(work, "town_island.gpkg")
    u_turn = os.path.join(work, "town_u_turn.gpkg")
    nested = os.path.join(work, "town_nested.gpkg")
    for path, make in ((island, town_with_fountain), (u_turn, town_with_u_turn),
                       (nested, town_with_nested_rings)):
        if os.path.exists(path):
            os.remove(path)
        make(town, path)
    for name, layer, box, what in VIEWS:
        if only and name not in only:
            continue
        panels = PANELS if name not in EXTRA else (
            [PANELS[0], EXTRA[name], LEGS_DEFAULT] if name == "parallel_legs"
            else [PANELS[0], EXTRA[name], PANELS[1]])
        source = town
        if name == "roundabout_island":
            panels, source = ISLAND_PANELS, island
        if name == "nested_roundabouts":
            panels, source = ISLAND_PANELS, nested
        if name == "sheared_legs":
            panels, source = SHEAR_PANELS, u_turn
        fig, axes = plt.subplots(1, 1 + len(panels), figsize=(4.5 * (1 + len(panels)), 4.8))
        draw(axes[0], source, "before", False)
        for k, (label, options) in enumerate(panels):
            out = os.path.join(work, f"town_{name}_{k}.gpkg")
            warp(exe, source, out, layer, options)
            draw(axes[k + 1], out, label, True)
        for ax in axes:
            ax.set_xlim(box[0], box[2])
            ax.set_ylim(box[1], box[3])
        fig.suptitle(f"Demo town, {what}: W0 8 m, W1 40 m")
        fig.tight_layout()
        fig.savefig(os.path.join(images, f"quality_{name}.png"), dpi=90)
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
