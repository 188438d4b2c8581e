#!/usr/bin/python3
"""Draws the pictures of docs/quality.md: the demo town before the warp,
with the paper's model and with the flow model (and the flow with
-legs keep for the parallel legs, with -turns none for the acute turn),
zoomed on a route end, on the acute turn, on the roundabout (also with a
fountain on its island, kept and enlarged) and on the parallel legs. Runs ogrfocusline from a build tree.

    quality_pictures.py <ogrfocusline> <town.gpkg> <work folder> <images folder>

Needs Debian's python3-gdal and python3-matplotlib (/usr/bin/python3).
"""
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
]


# the panels after "before": label and the options that make them
PANELS = [("-blend paper", ["-blend", "paper"]),
          ("-blend flow (default)", ["-blend", "flow"])]
LEGS_PANEL = ("-blend flow -legs keep", ["-blend", "flow", "-legs", "keep"])
LEGS_DEFAULT = ("-blend flow (default: legs moved apart)", ["-blend", "flow"])
TURNS_PANEL = ("-blend flow -turns none", ["-blend", "flow", "-turns", "none"])
EXTRA = {"parallel_legs": LEGS_PANEL, "acute_turn": TURNS_PANEL}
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


def warp(exe, town, out, route_layer, options):
    subprocess.run([exe, "-q", "-overwrite", "-route_layer", route_layer, *options,
                    "-grid", "10", out, town], check=True)


def main(argv):
    if len(argv) != 5:
        print(__doc__, file=sys.stderr)
        return 1
    exe, town, work, images = argv[1:]
    os.makedirs(work, exist_ok=True)
    island = os.path.join(work, "town_island.gpkg")
    if os.path.exists(island):
        os.remove(island)
    town_with_fountain(town, island)
    for name, layer, box, what in VIEWS:
        panels = PANELS if name not in EXTRA else (
            [PANELS[0], EXTRA[name], LEGS_DEFAULT] if name == "parallel_legs"
            else [PANELS[0], EXTRA[name], PANELS[1]])
        source = town
        if name == "roundabout_island":
            panels, source = ISLAND_PANELS, island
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
