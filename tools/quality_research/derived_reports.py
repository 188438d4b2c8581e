"""ogrfocusline with the quality report on every derived route.

    derived_reports.py TAG [ogrfocusline options...]

Runs ogrfocusline (FOCUSLINE_OGRFOCUSLINE, default build/apps/ogrfocusline)
with -route on each route of routes.py (OUT/routes/*.geojson) and its
extract, keeps the reports as OUT/TAG/<route>.json and prints, per route
and in total, intrusions / coarse folded cells (confirmed) / fine folded
cells (confirmed) / new crossings (closer than the tolerance) / polygons
made invalid. ONLY=name,name limits the routes, J the parallel runs (2).
KEEP=1 keeps the outputs as OUT/TAG/<route>.gpkg (pass -conflicts to
have the intrusions in them, for clusters.py).
"""
import glob
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

from paths import OUT, ROOT, SHARED

BIN = os.environ.get("FOCUSLINE_OGRFOCUSLINE", os.path.join(ROOT, "build", "apps", "ogrfocusline"))
SOURCES = {
    "munich": os.path.join(SHARED, "munich_altstadt", "munchen.osm.pbf"),
    "helsinki": os.path.join(SHARED, "helsinki_centre", "Helsinki.osm.pbf"),
    "krems": "/vsigzip/" + os.path.join(SHARED, "krems_altstadt", "krems.osm.gz"),
}


def numbers(report):
    ci, fo = report["corridor_intrusions"], report["folds"]
    nc, pi = report["new_crossings"], report["polygons_made_invalid"]
    return [ci["count"], fo["count"], fo["confirmed"], fo["fine"]["count"],
            fo["fine"]["confirmed"], nc["count"], nc["closer_than_tolerance"], pi["count"]]


def line(v):
    return "%d / %d (%d) / %d (%d) / crossings %d (%d) / invalid %d" % tuple(v)


def run(route, tag, extra):
    name = os.path.basename(route)[:-len(".geojson")]
    out_dir = os.path.join(OUT, tag)
    out = os.path.join(out_dir, name + ".gpkg")
    report = os.path.join(out_dir, name + ".json")
    cmd = [BIN, "-q", "-overwrite", "-f", "GPKG", "-route", route, "-report", report] + extra + [
        out, SOURCES[name.split("_")[0]]]
    env = dict(os.environ, PROJ_NETWORK="OFF", GDAL_NUM_THREADS="1")
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if p.returncode:
        return name, None, p.stderr.strip()[-400:]
    if not os.environ.get("KEEP"):
        os.remove(out)
    with open(report) as f:
        return name, numbers(json.load(f)), None


def main():
    tag, extra = sys.argv[1], sys.argv[2:]
    os.makedirs(os.path.join(OUT, tag), exist_ok=True)
    routes = sorted(glob.glob(os.path.join(OUT, "routes", "*.geojson")))
    only = os.environ.get("ONLY")
    if only:
        routes = [r for r in routes if os.path.basename(r)[:-len(".geojson")] in only.split(",")]
    total = [0] * 8
    with ThreadPoolExecutor(int(os.environ.get("J", "2"))) as ex:
        for name, v, err in ex.map(lambda r: run(r, tag, extra), routes):
            if v is None:
                print("%-22s failed: %s" % (name, err), flush=True)
                continue
            total = [a + b for a, b in zip(total, v)]
            print("%-22s %s" % (name, line(v)), flush=True)
    print("%-22s %s" % ("total", line(total)))


if __name__ == "__main__":
    main()
