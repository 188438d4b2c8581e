"""Where and how a warp folds, on a lattice of points finer than the report's grids.

    fold_probe.py map REPORT.json X Y HALF STEP OUT.png [ogrfocusline options...]
    fold_probe.py cells REPORT.json [K] [ogrfocusline options...]

Both warp points (MultiPoints, which ogrfocusline moves exactly, with no
densification) with the report's route (OUT/routes/<name>.geojson, the
name of the report's file), frame and working CRS, so the map is the one
the report measured (the flow model depends on the route, the frame and
the roundabouts of the sources: a route along a roundabout needs the
sources' ring, which these points do not have).

map: the square of HALF metres about (X, Y), a lattice every STEP metres;
each lattice cell is split into two triangles and coloured by the smaller
ratio of warped to original area (below 0: folded), with the route drawn
in blue; prints the least ratio and the number of folded cells.

cells: for each of the report's fine folded cells (folds.fine.first, centres),
a lattice of K x K micro-cells (K = 16: 6 cm for a grid of 1 m); prints how
many of them hold a folded micro-cell: a straight-edged cell image can flip
where the map bends strongly but stays one-to-one at the finer scale.
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from osgeo import ogr, osr

from paths import OUT, ROOT

BIN = os.environ.get("FOCUSLINE_OGRFOCUSLINE", os.path.join(ROOT, "build", "apps", "ogrfocusline"))


def twice_area(a, b, c):
    return (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0])


def least_ratio(w, step):
    """The smaller warped/original area ratio of each lattice cell's two triangles."""
    a, b, c, d = w[:-1, :-1], w[:-1, 1:], w[1:, :-1], w[1:, 1:]
    return np.minimum(twice_area(a, b, d), twice_area(a, d, c)) / (step * step)


def warp_lattices(report_path, lattices, extra):
    """Warps each lattice (an (n, n, 2) array) with the report's model."""
    with open(report_path) as f:
        rep = json.load(f)
    name = os.path.basename(report_path)[:-len(".json")]
    tmp = tempfile.mkdtemp()
    srs = osr.SpatialReference()
    srs.SetFromUserInput(rep["working_crs"])
    ds = ogr.GetDriverByName("GPKG").CreateDataSource(os.path.join(tmp, "p.gpkg"))
    layer = ds.CreateLayer("p", srs, ogr.wkbMultiPoint)
    for lat in lattices:
        m = ogr.Geometry(ogr.wkbMultiPoint)
        for x, y in lat.reshape(-1, 2):
            p = ogr.Geometry(ogr.wkbPoint)
            p.AddPoint_2D(float(x), float(y))
            m.AddGeometry(p)
        feat = ogr.Feature(layer.GetLayerDefn())
        feat.SetGeometry(m)
        layer.CreateFeature(feat)
    ds = None
    out = os.path.join(tmp, "o.gpkg")
    cmd = [BIN, "-q", "-f", "GPKG", "-route", os.path.join(OUT, "routes", name + ".geojson"),
           "-frame"] + [repr(v) for v in rep["frame"]] + ["-work_srs", rep["working_crs"]] + extra + [
           out, os.path.join(tmp, "p.gpkg")]
    p = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ, PROJ_NETWORK="OFF"))
    if p.returncode:
        sys.exit(p.stderr)
    o = ogr.Open(out)
    warped = []
    for lat, feat in zip(lattices, o.GetLayerByName("p")):
        g = feat.GetGeometryRef()
        pts = [g.GetGeometryRef(k).GetPoint_2D() for k in range(g.GetGeometryCount())]
        warped.append(np.array(pts).reshape(lat.shape))
    return rep, name, warped


def lattice(x0, y0, step, n):
    xs = x0 + step * np.arange(n)
    ys = y0 + step * np.arange(n)
    return np.stack(np.meshgrid(xs, ys), axis=-1)


def probe_map(args):
    report, x, y, half, step, png = args[0], *map(float, args[1:5]), args[5]
    n = int(round(2 * half / step)) + 1
    lat = lattice(x - half, y - half, step, n)
    rep, name, (w,) = warp_lattices(report, [lat], args[6:])
    r = least_ratio(w, step)
    j, i = np.unravel_index(r.argmin(), r.shape)
    print("least area ratio %.3f at %.3f %.3f; folded cells %d of %d" % (
        r.min(), lat[j, i, 0] + step / 2, lat[j, i, 1] + step / 2, int((r <= 0).sum()), r.size))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(10, 10))
    ext = [x - half, x + half, y - half, y + half]
    im = ax.imshow(np.clip(r, -1, 2), origin="lower", extent=ext, cmap="RdYlGn", vmin=-1, vmax=2)
    if r.min() <= 0 < r.max():
        ax.contour(lat[:-1, :-1, 0] + step / 2, lat[:-1, :-1, 1] + step / 2, r, levels=[0], colors="k")
    fig.colorbar(im, label="warped / original area")
    src = ogr.Open(os.path.join(OUT, "routes", name + ".geojson"))
    for feat in src.GetLayer(0):
        g = feat.GetGeometryRef()
        parts = [g.GetGeometryRef(k) for k in range(g.GetGeometryCount())] if g.GetGeometryCount() else [g]
        for part in parts:
            pts = np.array(part.GetPoints())
            ax.plot(pts[:, 0], pts[:, 1], "b-", lw=1.5)
    ax.set_xlim(ext[0], ext[1])
    ax.set_ylim(ext[2], ext[3])
    fig.savefig(png, dpi=100)


def probe_cells(args):
    report = args[0]
    k = int(args[1]) if len(args) > 1 and args[1].isdigit() else 16
    extra = args[2:] if len(args) > 1 and args[1].isdigit() else args[1:]
    with open(report) as f:
        fine = json.load(f)["folds"]["fine"]
    g = fine["grid_step"]
    cells = fine["first"]
    if not cells:
        print("no fine folded cell")
        return
    lats = [lattice(cx - g / 2, cy - g / 2, g / k, k + 1) for cx, cy in cells]
    _, _, warped = warp_lattices(report, lats, extra)
    flips = sum(1 for w in warped if (least_ratio(w, g / k) <= 0).any())
    print("fine folded cells %d (confirmed %d, listed %d): %d hold a folded cell of 1/%d" % (
        fine["count"], fine["confirmed"], len(cells), flips, k))


if __name__ == "__main__":
    {"map": probe_map, "cells": probe_cells}[sys.argv[1]](sys.argv[2:])
