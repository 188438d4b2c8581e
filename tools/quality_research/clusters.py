"""Where the corridor intrusions of the derived routes lie, in clusters.

    clusters.py TAG [distance [count]]

Reads the conflicts layer of each OUT/TAG/<route>.gpkg (derived_reports.py
with KEEP=1 and -conflicts), joins intrusions closer than distance (12 m)
into clusters (single linkage) and prints the count largest (40): size,
route, centre (working CRS, after the warp), the medians of d_before,
d_after and moved, how many did not move (moved below 0.16 m, the
report's not_moved for W0 8 m and W1 40 m) and the running share of all.
docs/quality.md, "Nested roundabouts enlarged together", has a table made
with it. Needs Debian's python3-gdal and python3-numpy (/usr/bin/python3).
"""
import glob
import os
import sys

import numpy as np
from osgeo import ogr

from paths import OUT


def clusters(points, distance):
    """Labels of single-linkage clusters of points (n x 2) at distance."""
    labels = -np.ones(len(points), int)
    n = 0
    for i in range(len(points)):
        if labels[i] >= 0:
            continue
        labels[i] = n
        todo = [i]
        while todo:
            j = todo.pop()
            d = np.hypot(points[:, 0] - points[j, 0], points[:, 1] - points[j, 1])
            near = np.where((d < distance) & (labels < 0))[0]
            labels[near] = n
            todo.extend(near.tolist())
        n += 1
    return labels, n


def main():
    tag = sys.argv[1]
    distance = float(sys.argv[2]) if len(sys.argv) > 2 else 12.0
    count = int(sys.argv[3]) if len(sys.argv) > 3 else 40
    rows = []
    for path in sorted(glob.glob(os.path.join(OUT, tag, "*.gpkg"))):
        name = os.path.basename(path)[:-len(".gpkg")]
        ds = ogr.Open(path)
        layer = ds.GetLayerByName("conflicts") if ds else None
        if layer is None:
            continue
        p = np.array([(f.GetGeometryRef().GetX(), f.GetGeometryRef().GetY(), f["d_before"],
                       f["d_after"], f["moved"]) for f in layer])
        if not len(p):
            continue
        labels, n = clusters(p[:, :2], distance)
        for k in range(n):
            q = p[labels == k]
            rows.append((len(q), name, q[:, 0].mean(), q[:, 1].mean(), np.median(q[:, 2]),
                         np.median(q[:, 3]), np.median(q[:, 4]), int((q[:, 4] < 0.16).sum())))
    rows.sort(key=lambda r: -r[0])
    total = sum(r[0] for r in rows)
    done = 0
    for r in rows[:count]:
        done += r[0]
        print("%5d %-22s (%.0f, %.0f)  d_before %.1f  d_after %.1f  moved %.1f  not moved %d"
              "  %3.0f %%" % (*r, 100.0 * done / total))
    print("%d intrusions in %d clusters" % (total, len(rows)))


if __name__ == "__main__":
    main()
