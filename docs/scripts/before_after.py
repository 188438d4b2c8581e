#!/usr/bin/python3
"""Draws a map before and after ogrfocusline, side by side, with the warped
grid, from the project's own output.

    before_after.py <source.gpkg> <warped.gpkg> <out.png> [title]

Draws the layers streets, buildings, pois and route (or route_parallel,
route_u_turn, route_nested) when present, and the grid layer of the warped dataset. Needs Debian's
python3-gdal and python3-matplotlib (run with /usr/bin/python3).
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from osgeo import ogr  # noqa: E402

ogr.UseExceptions()


def parts(geom):
    """Yields lists of (x, y) for every line string and ring of geom."""
    t = ogr.GT_Flatten(geom.GetGeometryType())
    if t in (ogr.wkbLineString, ogr.wkbLinearRing):
        yield geom.GetPoints()
    elif t == ogr.wkbPoint:
        yield [(geom.GetX(), geom.GetY())]
    else:
        for i in range(geom.GetGeometryCount()):
            yield from parts(geom.GetGeometryRef(i))


def draw(ax, path, title, grid):
    ds = ogr.Open(path)
    style = {
        "grid": dict(color="#9ecae1", lw=0.5),
        "buildings": dict(color="#bdbdbd", lw=0.6),
        "streets": dict(color="#404040", lw=0.9),
        "route": dict(color="#d62728", lw=2.5),
        "route_parallel": dict(color="#ff7f0e", lw=2.5),
        "route_u_turn": dict(color="#d62728", lw=2.5),
        "route_nested": dict(color="#d62728", lw=2.5),
    }
    for name in ["grid", "buildings", "streets", "route", "route_parallel", "route_u_turn",
                 "route_nested", "pois"]:
        layer = ds.GetLayerByName(name)
        if layer is None or (name == "grid" and not grid):
            continue
        for f in layer:
            g = f.GetGeometryRef()
            if g is None:
                continue
            for pts in parts(g):
                xs = [p[0] for p in pts]
                ys = [p[1] for p in pts]
                if name == "pois":
                    ax.plot(xs, ys, "o", ms=3, color="#2ca02c")
                else:
                    ax.plot(xs, ys, **style[name])
    ax.set_aspect("equal")
    ax.set_title(title)
    ax.set_xticks([])
    ax.set_yticks([])


def main(argv):
    if len(argv) < 4:
        sys.stderr.write(__doc__)
        return 1
    fig, axes = plt.subplots(1, 2, figsize=(14, 7))
    draw(axes[0], argv[1], "before", False)
    draw(axes[1], argv[2], "after ogrfocusline (warped grid in blue)", True)
    for ax in axes:
        ax.set_xlim(axes[1].get_xlim())
        ax.set_ylim(axes[1].get_ylim())
    if len(argv) > 4:
        fig.suptitle(argv[4])
    fig.tight_layout()
    fig.savefig(argv[3], dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
