#!/usr/bin/python3
"""A recorded walk made up for the quality report: the route of a GeoJSON
file (in a metric CRS, as routes.py writes them) resampled every `step`
metres with a GPS-like error, a random walk of `sd` metres (AR(1),
correlation 0.95 from point to point), seeded, so that the same call
gives the same track. Written as GeoJSON in the same CRS.

    /usr/bin/python3 track_data.py <route.geojson> <track.geojson> [<step, m> [<sd, m>]]
"""
import json, math, random, sys

src, dst = sys.argv[1], sys.argv[2]
step = float(sys.argv[3]) if len(sys.argv) > 3 else 1.4
sd = float(sys.argv[4]) if len(sys.argv) > 4 else 1.5
route = json.load(open(src))
pts = []
for ft in route["features"]:
    g = ft["geometry"]
    lines = [g["coordinates"]] if g["type"] == "LineString" else g["coordinates"]
    for line in lines:
        pts += [p[:2] for p in line]
rnd = random.Random(1)
rho = 0.95
kick = sd * math.sqrt(1.0 - rho * rho)
ex = ey = 0.0
track = []
for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
    n = max(1, int(math.hypot(x1 - x0, y1 - y0) / step))
    for k in range(n):
        ex = rho * ex + rnd.gauss(0.0, kick)
        ey = rho * ey + rnd.gauss(0.0, kick)
        track.append([x0 + (x1 - x0) * k / n + ex, y0 + (y1 - y0) * k / n + ey])
out = {"type": "FeatureCollection", "crs": route.get("crs"),
       "features": [{"type": "Feature", "properties": {},
                     "geometry": {"type": "LineString", "coordinates": track}}]}
json.dump(out, open(dst, "w"))
print(dst, len(track), "points")
