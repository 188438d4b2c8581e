#!/usr/bin/python3
"""End-to-end benchmark: ogrfocusline against ogr2ogr -t_srs on the same
data to the same output format, side by side, with wall time, peak memory
(GNU time) and throughput. Not a test.

    bench/bench_e2e.py [--build build] [--sizes 200000,2000000] [--blends flow,paper]
                       [--threads all,1] [--splits 1] [--routes 100,400,1600] [--report]
                       [--keep DIR]

Inputs: the Munich OpenStreetMap extract from ../shared/data (when present),
read from the .pbf with a real route; and generated cities (a street grid
with many vertices per street, in EPSG:25833) of the given vertex counts,
each with a staircase route of 100 segments through it. One row per data
set, blend and thread count (GDAL_NUM_THREADS), and the speed-up from one
thread to all cores. --splits 1,10,100 also times the city with each route
segment cut into that many collinear pieces (the same route, 100 to 10,000
foci): how the cost grows with the number of foci alone; 100b cuts them with
the cut points moved 1 cm to alternate sides, so that no two pieces are
collinear. --routes 100,400,1600 times the set-up alone against the route's
length: a dataset holding only a route of that many 50 m steps (a staircase
that turns back every 40 steps, so its pieces are not collinear), for each
blend, with the time and peak memory per kilometre of route. --report also
times Munich with the quality report.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

from osgeo import gdal, ogr, osr

gdal.UseExceptions()
ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))


def timed(cmd):
    """(seconds, peak MiB, stderr) of a command, via GNU time."""
    p = subprocess.run(["/usr/bin/time", "-f", "%e %M"] + [str(c) for c in cmd],
                       capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("failed: %s\n%s" % (" ".join(map(str, cmd)), p.stderr))
    last = p.stderr.strip().splitlines()[-1].split()
    return float(last[0]), float(last[1]) / 1024.0, p.stderr


def city(path, n_vertices, split=1, bent=False):
    """A square city of streets every 50 m, each street with vertices every
    `step` m, chosen so that the total is about n_vertices; and a route of
    100 segments, each cut into `split` pieces: collinear ones, or with
    bent=True, cut points moved 1 cm to alternate sides (a route of as
    many distinct segments that lies within 1 cm of the straight one)."""
    side = max(1000.0, 5.0 * n_vertices ** 0.5)
    n_streets = int(side / 50.0) + 1
    step = 2.0 * n_streets * side / n_vertices
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(25833)
    x0, y0 = 500000.0, 5800000.0
    ds = ogr.GetDriverByName("GPKG").CreateDataSource(path)
    streets = ds.CreateLayer("streets", srs, ogr.wkbLineString)
    streets.CreateField(ogr.FieldDefn("name", ogr.OFTString))
    streets.StartTransaction()
    count = 0
    for axis in (0, 1):
        for i in range(n_streets):
            g = ogr.Geometry(ogr.wkbLineString)
            k = int(side / step)
            for j in range(k + 1):
                a, b = i * 50.0, j * side / k
                g.AddPoint_2D(x0 + (a if axis == 0 else b), y0 + (b if axis == 0 else a))
            count += k + 1
            f = ogr.Feature(streets.GetLayerDefn())
            f.SetField("name", "street %d-%d" % (axis, i))
            f.SetGeometry(g)
            streets.CreateFeature(f)
    streets.CommitTransaction()
    route = ds.CreateLayer("route", srs, ogr.wkbLineString)
    g = ogr.Geometry(ogr.wkbLineString)
    cx, cy = x0 + side * 0.25, y0 + side * 0.25
    corners = [(cx + 50.0 * ((s + 1) // 2), cy + 50.0 * (s // 2)) for s in range(101)]
    g.AddPoint_2D(*corners[0])
    for (ax, ay), (bx, by) in zip(corners, corners[1:]):  # a staircase, 50 m steps
        nx, ny = -(by - ay) / 50.0, (bx - ax) / 50.0  # unit normal of the step
        for k in range(1, split + 1):
            off = 0.01 * (1 if k % 2 else -1) if bent and k < split else 0.0
            g.AddPoint_2D(ax + (bx - ax) * k / split + off * nx,
                          ay + (by - ay) * k / split + off * ny)
    f = ogr.Feature(route.GetLayerDefn())
    f.SetGeometry(g)
    route.CreateFeature(f)
    ds = None
    return count


def long_route(path, n_steps):
    """A dataset of one route of n_steps steps of 50 m, alternately east and
    north or south (turning back every 40 steps), and nothing else."""
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(25833)
    ds = ogr.GetDriverByName("GPKG").CreateDataSource(path)
    layer = ds.CreateLayer("route", srs, ogr.wkbLineString)
    g = ogr.Geometry(ogr.wkbLineString)
    x, y = 500000.0, 5800000.0
    g.AddPoint_2D(x, y)
    for k in range(n_steps):
        if k % 2 == 0:
            x += 50.0
        else:
            y += 50.0 if (k // 40) % 2 == 0 else -50.0
        g.AddPoint_2D(x, y)
    f = ogr.Feature(layer.GetLayerDefn())
    f.SetGeometry(g)
    layer.CreateFeature(f)
    ds = None


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--sizes", default="200000,2000000")
    ap.add_argument("--keep")
    ap.add_argument("--blends", default="flow,paper",
                    help="ogrfocusline -blend values to time, one row each")
    ap.add_argument("--splits", default="1",
                    help="pieces per route segment of the generated cities; "
                         "K: collinear pieces, Kb: bent by 1 cm")
    ap.add_argument("--routes", default="",
                    help="route-only datasets of these many 50 m steps: the "
                         "set-up's cost against the route's length")
    ap.add_argument("--threads", default="all,1",
                    help="GDAL_NUM_THREADS values to time (all: every core)")
    ap.add_argument("--report", action="store_true",
                    help="also time Munich with the quality report (-report), "
                         "each blend on every core")
    args = ap.parse_args(argv[1:])
    blends = [b for b in args.blends.split(",") if b]
    threads = [t for t in args.threads.split(",") if t]
    runs = [(b, t) for b in blends for t in threads]

    def config(t):
        return [] if t == "all" else ["--config", "GDAL_NUM_THREADS", t]

    def label(blend, t):
        return blend + ("" if t == "all" else ", %s thread%s" % (t, "" if t == "1" else "s"))
    binary = os.path.join(args.build, "apps", "ogrfocusline")
    work = args.keep or tempfile.mkdtemp(prefix="focusline-bench-")
    os.makedirs(work, exist_ok=True)
    rows = []
    munich = os.path.join(ROOT, "..", "shared", "data", "munich_altstadt", "munchen.osm.pbf")
    if os.path.exists(munich):
        t_o2o, m_o2o, _ = timed(["ogr2ogr", "-overwrite", "-t_srs", "EPSG:25832",
                                 os.path.join(work, "munich_o2o.gpkg"), munich])
        for blend, t in runs:
            out = os.path.join(work, "munich_fl.gpkg")
            t_fl, m_fl, err = timed([binary, *config(t), "-overwrite", "-blend", blend,
                                     "-route", munich, "-route_layer", "multilinestrings",
                                     "-route_where", "name = 'Traumpfad München-Venedig'",
                                     out, munich])
            vin = int(err.split(" vertices in")[0].split()[-1])
            foci = int(err.split(" route segments")[0].split()[-1])
            rows.append(("Munich .pbf, all layers, " + label(blend, t), vin, foci, t_fl,
                         t_o2o, m_fl, m_o2o))
        for blend in blends if args.report else []:
            out = os.path.join(work, "munich_fl.gpkg")
            t_fl, m_fl, err = timed([binary, "-overwrite", "-blend", blend,
                                     "-report", os.path.join(work, "munich_report.json"),
                                     "-route", munich, "-route_layer", "multilinestrings",
                                     "-route_where", "name = 'Traumpfad München-Venedig'",
                                     out, munich])
            vin = int(err.split(" vertices in")[0].split()[-1])
            foci = int(err.split(" route segments")[0].split()[-1])
            rows.append(("Munich .pbf, all layers, %s, -report" % blend, vin, foci, t_fl,
                         t_o2o, m_fl, m_o2o))
    cities = [(int(s), int(k.rstrip("b")), k.endswith("b"))
              for s in args.sizes.split(",") if s for k in args.splits.split(",") if k]
    for n, split, bent in cities:
        src = os.path.join(work, "city_%d_%d%s.gpkg" % (n, split, "b" if bent else ""))
        if not os.path.exists(src):
            city(src, n, split, bent)
        t_o2o, m_o2o, _ = timed(["ogr2ogr", "-overwrite", "-t_srs", "EPSG:4326",
                                 os.path.join(work, "city_%d_o2o.gpkg" % n), src])
        for blend, t in runs:
            out = os.path.join(work, "city_%d_fl.gpkg" % n)
            t_fl, m_fl, err = timed([binary, *config(t), "-overwrite", "-blend", blend,
                                     "-route_layer", "route", out, src])
            vin = int(err.split(" vertices in")[0].split()[-1])
            foci = int(err.split(" route segments")[0].split()[-1])
            rows.append(("city, %d vertices, %s" % (n, label(blend, t)), vin, foci, t_fl,
                         t_o2o, m_fl, m_o2o))
            if split > 1:
                rows[-1] = ("city, %d vertices x %d%s, %s" % (
                    n, split, " bent" if bent else "", label(blend, t)),) + rows[-1][1:]
    print("%-42s %10s %6s %9s %9s %7s %10s %10s %16s" % (
        "data", "vertices", "foci", "focusl s", "ogr2ogr s", "ratio", "focusl MiB",
        "ogr2ogr MiB", "vertex*foci/s"))
    for name, vin, foci, t_fl, t_o2o, m_fl, m_o2o in rows:
        print("%-42s %10d %6d %9.2f %9.2f %7.2f %10.1f %10.1f %16.3e" % (
            name, vin, foci, t_fl, t_o2o, t_fl / max(t_o2o, 1e-3), m_fl, m_o2o,
            vin * foci / max(t_fl, 1e-3)))
    seconds = {name: t_fl for name, _, _, t_fl, _, _, _ in rows}
    for name, t_all in seconds.items():
        one = name + ", 1 thread"
        if one in seconds:
            print("speed-up from 1 thread to all %d cores, %s: %.2f" % (
                os.cpu_count() or 1, name, seconds[one] / max(t_all, 1e-3)))
    routes = [int(n) for n in args.routes.split(",") if n]
    if routes:
        print("%-28s %8s %8s %9s %10s %9s %10s" % (
            "route alone", "segments", "km", "seconds", "MiB", "s / km", "MiB / km"))
    for n in routes:
        src = os.path.join(work, "route_%d.gpkg" % n)
        if not os.path.exists(src):
            long_route(src, n)
        for blend in blends:
            t_fl, m_fl, _ = timed([binary, "-q", "-overwrite", "-blend", blend,
                                   "-route_layer", "route",
                                   os.path.join(work, "route_fl.gpkg"), src])
            km = n * 0.05
            print("%-28s %8d %8.1f %9.2f %10.1f %9.3f %10.1f" % (
                "%d steps, %s" % (n, blend), n, km, t_fl, m_fl, t_fl / km, m_fl / km))
    if not args.keep:
        shutil.rmtree(work)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
