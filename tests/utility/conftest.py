"""Shared helpers for the ogrfocusline tests.

The binary, the library and the data are found through the environment that
CTest sets (tests/CMakeLists.txt), with fallbacks to the usual build tree so
that `/usr/bin/python3 -m pytest tests/utility` also runs by hand.

Everything here is built on the GDAL Python bindings (osgeo); the reference
model at the end is written from docs/libfocusline.md, independently of the
C code, so that the CLI's coordinates can be checked vertex by vertex.
"""
import math
import os
import re
import subprocess
from pathlib import Path

import pytest
from osgeo import gdal, ogr, osr

gdal.UseExceptions()
ogr.UseExceptions()
osr.UseExceptions()

_HERE = Path(__file__).resolve().parent
SOURCE_DIR = Path(os.environ.get("FOCUSLINE_SOURCE_DIR") or _HERE.parents[1])
BINARY = Path(os.environ.get("FOCUSLINE_OGRFOCUSLINE")
              or SOURCE_DIR / "build" / "apps" / "ogrfocusline")
LIBRARY = Path(os.environ.get("FOCUSLINE_LIBRARY")
               or SOURCE_DIR / "build" / "src" / "libfocusline.so")
SHARED_DATA = Path(os.environ.get("FOCUSLINE_SHARED_DATA")
                   or SOURCE_DIR.parent / "shared" / "data")
SANITIZED = os.environ.get("FOCUSLINE_SANITIZED", "") not in ("", "0")
TOWN = SOURCE_DIR / "testdata" / "town.gpkg"

MUNICH = SHARED_DATA / "munich_altstadt" / "munchen.osm.pbf"
HELSINKI = SHARED_DATA / "helsinki_centre" / "Helsinki.osm.pbf"
KREMS = SHARED_DATA / "krems_altstadt" / "krems.osm.gz"
TRAUMPFAD = "name = 'Traumpfad München-Venedig'"

# town.gpkg, as testdata/README.md describes it
TOWN_COUNTS = {"streets": 77, "pois": 40, "buildings": 35, "route": 1,
               "route_parallel": 1, "frame": 1}
TOWN_X0, TOWN_Y0 = 500000.0, 5800000.0

RUN_TIMEOUT = 120 if SANITIZED else 60


# ---------------------------------------------------------------------------
# Running the utility
# ---------------------------------------------------------------------------

def run(*args, cwd=None, timeout=RUN_TIMEOUT):
    """Runs ogrfocusline with args; returns (returncode, stdout, stderr)."""
    assert BINARY.is_file() and os.access(BINARY, os.X_OK), \
        f"ogrfocusline not built at {BINARY} (set FOCUSLINE_OGRFOCUSLINE)"
    env = dict(os.environ)
    env.setdefault("PROJ_NETWORK", "OFF")
    proc = subprocess.run([str(BINARY)] + [str(a) for a in args], cwd=cwd,
                          env=env, capture_output=True, timeout=timeout)
    return (proc.returncode, proc.stdout.decode("utf-8", "replace"),
            proc.stderr.decode("utf-8", "replace"))


def run_ok(*args, **kw):
    """run() that must succeed; returns (stdout, stderr)."""
    rc, out, err = run(*args, **kw)
    assert rc == 0, f"ogrfocusline {' '.join(map(str, args))} failed ({rc}):\n{err}"
    return out, err


@pytest.fixture(name="run")
def run_fixture():
    return run


@pytest.fixture(name="town")
def town_fixture():
    assert TOWN.is_file(), f"{TOWN} is missing"
    return TOWN


def need(path):
    """Skips the test when a shared data file is absent."""
    if not Path(path).is_file():
        pytest.skip(f"shared data {path} is not available")
    return Path(path)


SUMMARY_RE = re.compile(
    r"wrote (?P<dest>.*?): (?P<layers>\d+) layers, (?P<features>\d+) features, "
    r"(?P<vin>\d+) vertices in, (?P<vout>\d+) out\n"
    r"\s*working CRS (?P<work>.*), frame (?P<frame>\S+ \S+ \S+ \S+)\n"
    r"\s*foci: (?P<route>\d+) route segments \(W0 (?P<w0>\S+), W1 (?P<w1>\S+), "
    r"damping (?P<damping>\S+)\), (?P<lines>\d+) free focus lines, "
    r"(?P<points>\d+) focus points; densify (?P<densify>\S+)")


def summary(stderr):
    """The summary ogrfocusline prints on stderr, as a dict."""
    m = SUMMARY_RE.search(stderr)
    assert m, f"no summary in stderr:\n{stderr}"
    d = m.groupdict()
    out = {k: int(d[k]) for k in ("layers", "features", "vin", "vout", "route",
                                  "lines", "points")}
    out.update({k: float(d[k]) for k in ("w0", "w1", "damping")})
    out["frame"] = tuple(float(v) for v in d["frame"].split())
    out["work"] = d["work"]
    out["densify"] = d["densify"]
    out["dest"] = d["dest"]
    return out


def listing(folder):
    """Every entry below folder, as relative paths (for 'nothing left')."""
    folder = Path(folder)
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


def temporaries(folder):
    return [p for p in listing(folder) if ".focusline-tmp-" in p]


# ---------------------------------------------------------------------------
# Writing inputs
# ---------------------------------------------------------------------------

def srs_of(epsg_or_def):
    """An SRS with the traditional GIS axis order (x = easting/longitude)."""
    s = osr.SpatialReference()
    if isinstance(epsg_or_def, int):
        s.ImportFromEPSG(epsg_or_def)
    else:
        s.SetFromUserInput(epsg_or_def)
    s.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    return s


def transformer(src, dst):
    return osr.CoordinateTransformation(srs_of(src), srs_of(dst))


_FIELD_TYPES = {int: ogr.OFTInteger, float: ogr.OFTReal, str: ogr.OFTString}


def write_layers(path, layers, driver=None, dsco=None):
    """Writes a dataset with osgeo.

    layers: list of dicts with keys name, geom (OGR geometry type, default
    wkbUnknown), srs (EPSG code, definition or None), fields (list of
    (name, OFT type) pairs), features (list of dicts with optional wkt or
    geometry, fid and attrs)."""
    path = str(path)
    if driver is None:
        driver = {".gpkg": "GPKG", ".geojson": "GeoJSON", ".shp": "ESRI Shapefile",
                  ".csv": "CSV", ".fgb": "FlatGeobuf"}[Path(path).suffix]
    drv = ogr.GetDriverByName(driver)
    ds = drv.CreateDataSource(path, options=dsco or [])
    for spec in layers:
        srs = spec.get("srs", 3857)
        srs = None if srs is None else srs_of(srs)
        lyr = ds.CreateLayer(spec["name"], srs, spec.get("geom", ogr.wkbUnknown),
                             options=spec.get("lco", []))
        for name, ftype in spec.get("fields", []):
            lyr.CreateField(ogr.FieldDefn(name, ftype))
        for feat in spec.get("features", []):
            f = ogr.Feature(lyr.GetLayerDefn())
            if "fid" in feat:
                f.SetFID(feat["fid"])
            for k, v in feat.get("attrs", {}).items():
                if v is None:
                    f.SetFieldNull(k)
                else:
                    f.SetField(k, v)
            if feat.get("geometry") is not None:
                f.SetGeometry(feat["geometry"])
            elif feat.get("wkt") is not None:
                f.SetGeometry(ogr.CreateGeometryFromWkt(feat["wkt"]))
            lyr.CreateFeature(f)
    ds = None
    return Path(path)


def write_points(path, points, name="pts", srs=3857, driver=None):
    """A point layer with one feature per (x, y) and an integer field idx."""
    feats = [{"wkt": f"POINT ({x!r} {y!r})", "attrs": {"idx": i}}
             for i, (x, y) in enumerate(points)]
    return write_layers(path, [{"name": name, "geom": ogr.wkbPoint, "srs": srs,
                                "fields": [("idx", ogr.OFTInteger)],
                                "features": feats}], driver=driver)


def write_line(path, coords, name="route", srs=3857, driver=None):
    wkt = "LINESTRING (" + ", ".join(f"{x!r} {y!r}" for x, y in coords) + ")"
    return write_layers(path, [{"name": name, "geom": ogr.wkbLineString,
                                "srs": srs, "features": [{"wkt": wkt}]}],
                        driver=driver)


def extract_layers(src, dst, layers, srs=None, fmt="GPKG"):
    """ogr2ogr of some layers of src into dst (optionally reprojected)."""
    opts = dict(format=fmt, layers=list(layers))
    if srs:
        opts["dstSRS"] = srs
    gdal.VectorTranslate(str(dst), str(src), **opts)  # closed when dropped
    return Path(dst)


# ---------------------------------------------------------------------------
# Reading outputs
# ---------------------------------------------------------------------------

def open_vector(path):
    return gdal.OpenEx(str(path), gdal.OF_VECTOR)


def layer_names(path):
    ds = open_vector(path)
    return [ds.GetLayer(i).GetName() for i in range(ds.GetLayerCount())]


def read_features(path, layer=None):
    """[(fid, {field: value}, geometry clone or None)] of a layer (the first
    when layer is None), in reading order."""
    ds = open_vector(path)
    lyr = ds.GetLayer(0) if layer is None else ds.GetLayerByName(layer)
    assert lyr is not None, f"{path} has no layer {layer!r}"
    out = []
    for f in lyr:
        g = f.GetGeometryRef()
        out.append((f.GetFID(), f.items(), g.Clone() if g is not None else None))
    return out


def layer_srs(path, layer=None):
    ds = open_vector(path)
    lyr = ds.GetLayer(0) if layer is None else ds.GetLayerByName(layer)
    s = lyr.GetSpatialRef()
    return None if s is None else s.Clone()


def epsg_of(srs):
    if srs is None:
        return None
    srs.AutoIdentifyEPSG()
    code = srs.GetAuthorityCode(None)
    return int(code) if code else None


def vertices(geom, zm=False):
    """All vertices of a geometry, part after part: (x, y) or (x, y, z, m)."""
    out = []
    if geom is None or geom.IsEmpty():
        return out
    n = geom.GetGeometryCount()
    flat = ogr.GT_Flatten(geom.GetGeometryType())
    if n and flat not in (ogr.wkbLineString, ogr.wkbPoint, ogr.wkbLinearRing):
        for i in range(n):
            out.extend(vertices(geom.GetGeometryRef(i), zm))
        return out
    for i in range(geom.GetPointCount()):
        if zm:
            out.append(tuple(geom.GetPointZM(i)))
        else:
            out.append((geom.GetX(i), geom.GetY(i)))
    return out


def xy(path, layer=None):
    """The first vertex of every feature, in reading order (point layers)."""
    return [vertices(g)[0] for _, _, g in read_features(path, layer)]


def max_diff(a, b):
    """Largest coordinate difference between two equally long vertex lists."""
    assert len(a) == len(b), f"{len(a)} vertices against {len(b)}"
    return max((abs(p - q) for u, v in zip(a, b) for p, q in zip(u, v)),
               default=0.0)


def all_vertices(path, layers=None):
    """{layer: [vertex list of every feature]} for the layers of a dataset."""
    ds = open_vector(path)
    res = {}
    for i in range(ds.GetLayerCount()):
        lyr = ds.GetLayer(i)
        if layers is not None and lyr.GetName() not in layers:
            continue
        res[lyr.GetName()] = [vertices(f.GetGeometryRef()) for f in lyr]
    return res


# ---------------------------------------------------------------------------
# The model, from docs/libfocusline.md (eqs. 1-8 of the paper)
# ---------------------------------------------------------------------------

def distortion(s, s0, s1):
    """D of eq. (6)."""
    if s <= s0:
        e = (s0 - s1) / s0 ** 2
        f = 2.0 * s1 / s0 - 1.0
        return e * s * s + f * s
    x = 1.0 - s
    g = (s0 - s1) / (1.0 - s1) ** 2
    h = 2.0 * (1.0 - s0) / (1.0 - s1) - 1.0
    return 1.0 - 2.0 * x / (h + math.sqrt(h * h + 4.0 * g * x))


def radial_shift(r, r_max, half_old, half_new):
    """How far a point at distance r moves away from its focus."""
    if not r > 0.0 or not r_max > r:
        return 0.0
    s1 = half_new / r_max
    if not s1 < 1.0:
        return 0.0
    return distortion(r / r_max, half_old / r_max, s1) * r_max - r


class Model:
    """Frame plus foci; warp() moves one point as the documentation says."""

    def __init__(self, xmin, ymin, xmax, ymax):
        self.frame = (xmin, ymin, xmax, ymax)
        self.foci = []

    def add_line(self, coords, w_old, w_new, damping=None):
        """Every segment of a polyline is one focus line (full widths)."""
        damping = w_new if damping is None else damping
        for (ax, ay), (bx, by) in zip(coords, coords[1:]):
            if (ax, ay) != (bx, by):
                self.foci.append(("line", ax, ay, bx, by, w_old / 2.0,
                                  w_new / 2.0, damping))
        return self

    def add_point(self, cx, cy, r_old, r_new):
        self.foci.append(("point", cx, cy, cx, cy, r_old, r_new, 0.0))
        return self

    def _ray(self, qx, qy, mx, my):
        x0, y0, x1, y1 = self.frame
        if qx < x0 or qx > x1 or qy < y0 or qy > y1:
            return 0.0
        ts = []
        if mx > 0:
            ts.append((x1 - qx) / mx)
        elif mx < 0:
            ts.append((x0 - qx) / mx)
        if my > 0:
            ts.append((y1 - qy) / my)
        elif my < 0:
            ts.append((y0 - qy) / my)
        return min(ts) if ts else 0.0

    def _line(self, f, px, py):
        _, ax, ay, bx, by, w0, w1, a = f
        length = math.hypot(bx - ax, by - ay)
        ux, uy = (bx - ax) / length, (by - ay) / length
        vx, vy = px - ax, py - ay
        lam = vx * ux + vy * uy
        d = vy * ux - vx * uy
        lc = min(max(lam, 0.0), length)
        r2 = (vx - lc * ux) ** 2 + (vy - lc * uy) ** 2
        if d == 0.0 or lam < -a or lam > length + a:
            return r2, 0.0, 0.0
        sign = 1.0 if d > 0 else -1.0
        mx, my = -uy * sign, ux * sign
        r = abs(d)
        k = radial_shift(r, self._ray(ax + lam * ux, ay + lam * uy, mx, my), w0, w1)
        if k and (lam < 0.0 or lam > length):
            t = -lam if lam < 0.0 else lam - length
            ex, ey = (ax, ay) if lam < 0.0 else (bx, by)
            if (px, py) == (ex, ey):  # an end of the segment: on the focus
                return 0.0, 0.0, 0.0
            dmp = 2 * t ** 3 / a ** 3 - 3 * t ** 2 / a ** 2 + 1
            k *= dmp * r / math.hypot(px - ex, py - ey)
        return r2, k * mx, k * my

    def _point(self, f, px, py):
        _, cx, cy, _, _, r0, r1, _ = f
        vx, vy = px - cx, py - cy
        r2 = vx * vx + vy * vy
        if r2 == 0.0:
            return 0.0, 0.0, 0.0
        r = math.sqrt(r2)
        mx, my = vx / r, vy / r
        k = radial_shift(r, self._ray(cx, cy, mx, my), r0, r1)
        return r2, k * mx, k * my

    def warp(self, px, py):
        x0, y0, x1, y1 = self.frame
        if not (x0 < px < x1 and y0 < py < y1):
            return px, py
        sw = sx = sy = 0.0
        for f in self.foci:
            r2, dx, dy = (self._point if f[0] == "point" else self._line)(f, px, py)
            if r2 == 0.0:
                return px, py
            w = 1.0 / r2
            sw += w
            sx += w * dx
            sy += w * dy
        return (px + sx / sw, py + sy / sw) if sw > 0 else (px, py)


def town_route():
    """The route of town.gpkg, in EPSG:25833."""
    return vertices(read_features(TOWN, "route")[0][2])


def town_model(w_old=8.0, w_new=40.0, damping=None, frame=None):
    """The model ogrfocusline builds for -route_layer route on town.gpkg."""
    route = town_route()
    if frame is None:  # the route's box grown by max(half its side, 10 W1)
        xs, ys = [p[0] for p in route], [p[1] for p in route]
        margin = max(0.5 * max(max(xs) - min(xs), max(ys) - min(ys)), 10 * w_new)
        frame = (min(xs) - margin, min(ys) - margin, max(xs) + margin, max(ys) + margin)
    return Model(*frame).add_line(route, w_old, w_new, damping)


# The one-segment example of the brief: frame 0..100 x 0..64, route
# (20,32)-(80,32), -width 32 48, EPSG:3857 (a metre CRS used as is).
SEGMENT = [(20.0, 32.0), (80.0, 32.0)]
SEGMENT_FRAME = ("-frame", "0", "0", "100", "64")
SEGMENT_WIDTH = ("-width", "32", "48")
# The paper's model (eqs. 1-8), whose coordinates the reference model above and
# the hand-computed values give; the default blend is the flow model.
PAPER = ("-blend", "paper")
# input point -> expected output
SEGMENT_CASES = {(50.0, 40.0): (50.0, 46.0), (50.0, 54.0): (50.0, 60.0),
                 (30.0, 10.0): (30.0, 4.0), (50.0, 48.0): (50.0, 56.0),
                 (50.0, 32.0): (50.0, 32.0)}


@pytest.fixture(name="segment")
def segment_fixture(tmp_path):
    """route.geojson (the segment) and pts.gpkg (the hand-computed points)."""
    route = write_line(tmp_path / "route.geojson", SEGMENT)
    pts = write_points(tmp_path / "pts.gpkg", list(SEGMENT_CASES))
    return route, pts
