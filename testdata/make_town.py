#!/usr/bin/python3
"""Generate the fictional demo town used by focusline's tests and examples.

Usage:  /usr/bin/python3 testdata/make_town.py [OUTPUT.gpkg]

Writes a GeoPackage (default: town.gpkg next to this script) with the layers
streets, pois, buildings, route, route_parallel and frame, in EPSG:25833
(ETRS89 / UTM 33N, metres), covering 500000..501200 x 5800000..5801000.

Everything is computed from explicit coordinates and formulas (no randomness),
and the GeoPackage's timestamps are pinned with OGR_CURRENT_DATE, so running
the script twice yields byte-identical files (with the same GDAL/SQLite).

Needs only the standard library and GDAL's Python bindings (python3-gdal);
use Debian's /usr/bin/python3, which can import osgeo.
"""

import math
import os
import sys

from osgeo import gdal, ogr, osr

gdal.UseExceptions()
ogr.UseExceptions()
osr.UseExceptions()

# All geometry below is written in local metres (0..1200 x 0..1000) and
# shifted by this origin when written.
E0 = 500000.0
N0 = 5800000.0
FRAME_W = 1200.0
FRAME_H = 1000.0
ROUTE_MARGIN = 100.0          # route vertices keep more than this from the frame
EPSG = 25833
CURRENT_DATE = '2026-01-01T00:00:00.000Z'   # GPKG's own timestamp format

# --------------------------------------------------------------------------
# Helpers
# --------------------------------------------------------------------------


def rp(p):
    """Round a local point to the millimetre (keeps shared vertices exact)."""
    return (round(p[0], 3) + 0.0, round(p[1], 3) + 0.0)


def arc(cx, cy, r, a0_deg, a1_deg, step_deg):
    """Points on a circular arc from a0 to a1 (inclusive), step in degrees."""
    n = int(round(abs(a1_deg - a0_deg) / step_deg))
    sgn = 1.0 if a1_deg >= a0_deg else -1.0
    pts = []
    for i in range(n + 1):
        a = math.radians(a0_deg + sgn * i * step_deg)
        pts.append(rp((cx + r * math.cos(a), cy + r * math.sin(a))))
    return pts


def wiggle(a, b, n, amp, periods):
    """Polyline from a to b with n segments, offset sideways by a sine."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    length = math.hypot(dx, dy)
    nx, ny = -dy / length, dx / length
    pts = []
    for i in range(n + 1):
        t = i / n
        off = amp * math.sin(2.0 * math.pi * periods * t)
        pts.append(rp((a[0] + t * dx + off * nx, a[1] + t * dy + off * ny)))
    pts[0], pts[-1] = rp(a), rp(b)
    return pts


def world(p):
    return (E0 + p[0], N0 + p[1])


def line_geom(pts):
    g = ogr.Geometry(ogr.wkbLineString)
    for p in pts:
        x, y = world(p)
        g.AddPoint_2D(x, y)
    return g


def poly_geom(rings):
    g = ogr.Geometry(ogr.wkbPolygon)
    for ring_pts in rings:
        r = ogr.Geometry(ogr.wkbLinearRing)
        pts = list(ring_pts)
        if pts[0] != pts[-1]:
            pts.append(pts[0])
        for p in pts:
            x, y = world(p)
            r.AddPoint_2D(x, y)
        g.AddGeometry(r)
    return g


def point_geom(p):
    g = ogr.Geometry(ogr.wkbPoint)
    x, y = world(p)
    g.AddPoint_2D(x, y)
    return g


def rect(x0, y0, x1, y1):
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def check(cond, msg):
    if not cond:
        raise RuntimeError('make_town: check failed: ' + msg)


def check_valid(g, what):
    check(g.IsValid(), '%s is not valid: %s' % (what, g.ExportToWkt()))


def seg_intersect(p, p2, q, q2, eps=1e-9):
    """Intersection of segments p-p2 and q-q2: (t, u, point) or None.

    Parallel segments never intersect here (the town has no overlapping
    streets; that is checked separately)."""
    rx, ry = p2[0] - p[0], p2[1] - p[1]
    sx, sy = q2[0] - q[0], q2[1] - q[1]
    den = rx * sy - ry * sx
    if abs(den) < 1e-12:
        return None
    qpx, qpy = q[0] - p[0], q[1] - p[1]
    t = (qpx * sy - qpy * sx) / den
    u = (qpx * ry - qpy * rx) / den
    if -eps <= t <= 1 + eps and -eps <= u <= 1 + eps:
        t = min(max(t, 0.0), 1.0)
        u = min(max(u, 0.0), 1.0)
        return t, u, rp((p[0] + t * rx, p[1] + t * ry))
    return None


def split_polyline(pts, cuts):
    """Split a polyline at cut points given as (segment index + t, point)."""
    verts = [(float(i), p, False) for i, p in enumerate(pts)]
    verts += [(prm, p, True) for prm, p in cuts]
    verts.sort(key=lambda v: (v[0], v[2]))
    merged = []
    for prm, p, cut in verts:
        if merged and math.hypot(merged[-1][1][0] - p[0],
                                 merged[-1][1][1] - p[1]) < 1e-6:
            merged[-1] = (merged[-1][0], merged[-1][1], merged[-1][2] or cut)
        else:
            merged.append((prm, p, cut))
    pieces = []
    cur = [merged[0][1]]
    for k in range(1, len(merged)):
        cur.append(merged[k][1])
        if merged[k][2] and k < len(merged) - 1:
            pieces.append(cur)
            cur = [merged[k][1]]
    pieces.append(cur)
    return pieces


# --------------------------------------------------------------------------
# The town (local metres)
# --------------------------------------------------------------------------

GRID_X = [100.0, 300.0, 500.0, 700.0, 900.0, 1100.0]   # north-south streets
GRID_Y = [120.0, 310.0, 500.0, 690.0, 880.0]           # east-west streets
RING_C = (700.0, 500.0)      # roundabout centre (junction Station Rd / High St)
RING_R = 25.0
RING_STEP = 15.0             # 24 vertices

RES = ('residential', None, 7.0)
SEC = ('secondary', 2, 10.0)
PRI = ('primary', 2, 12.0)

COLUMNS = [  # x, name, class
    (100.0, 'West Street', RES),
    (300.0, 'Linden Street', RES),
    (500.0, 'Church Street', RES),
    (700.0, 'Station Road', PRI),
    (900.0, 'Harbour Street', RES),
    (1100.0, 'East Street', RES),
]
ROWS = [  # y, name, class
    (120.0, 'South Street', RES),
    (310.0, 'Market Street', SEC),
    (500.0, 'High Street', PRI),
    (690.0, 'Park Avenue', SEC),
    (880.0, 'North Street', RES),
]


def ring_points():
    pts = arc(RING_C[0], RING_C[1], RING_R, 0.0, 360.0 - RING_STEP, RING_STEP)
    return pts + [pts[0]]


def ring_point(angle_deg):
    a = math.radians(angle_deg)
    return rp((RING_C[0] + RING_R * math.cos(a), RING_C[1] + RING_R * math.sin(a)))


def street_defs():
    """Whole streets as (name, highway, lanes, width, points, splittable)."""
    s = []
    ring_w, ring_e = ring_point(180), ring_point(0)
    ring_s, ring_n = ring_point(270), ring_point(90)
    for x, name, (hw, lanes, width) in COLUMNS:
        if x == RING_C[0]:
            # Station Road runs through the town from edge to edge, broken by
            # the roundabout: two approach roads (south and north).
            s.append((name, hw, lanes, width, [(x, 20.0), ring_s], True))
            s.append((name, hw, lanes, width, [ring_n, (x, 980.0)], True))
        else:
            s.append((name, hw, lanes, width, [(x, GRID_Y[0]), (x, GRID_Y[-1])], True))
    for y, name, (hw, lanes, width) in ROWS:
        if y == RING_C[1]:
            # High Street, the same: west and east approach roads.
            s.append((name, hw, lanes, width, [(20.0, y), ring_w], True))
            s.append((name, hw, lanes, width, [ring_e, (1180.0, y)], True))
        else:
            s.append((name, hw, lanes, width, [(GRID_X[0], y), (GRID_X[-1], y)], True))
    # Roundabout: one closed ring, counter-clockwise, 24 vertices.
    s.append(('Station Circle', 'primary', 1, 8.0, ring_points(), False))
    # Diagonal street cutting the block north-west of the roundabout.
    s.append(('Diagonal Way', 'tertiary', 2, 8.0, [(700.0, 690.0), (500.0, 500.0)], True))
    # Curving road: a quarter circle of radius 150 m round the NW corner.
    s.append(('The Crescent', 'residential', None, 6.0,
              arc(100.0, 880.0, 150.0, -90.0, 0.0, 5.0), True))
    # Winding footpath ~15-27 m beside Diagonal Way (2 sine periods, +-6 m).
    s.append(('Chestnut Path', 'footway', None, 2.5,
              wiggle((500.0, 530.0), (670.0, 690.0), 24, 6.0, 2.0), True))
    # Streets close to and parallel with the routes.
    s.append(('Schoolyard Path', 'footway', None, 3.0,
              [(320.0, 310.0), (320.0, 500.0)], True))
    s.append(('Town Hall Yard', 'service', 1, 4.0,
              [(300.0, 665.0), (480.0, 665.0)], True))
    s.append(('Depot Road', 'service', None, 5.0,
              [(500.0, 290.0), (700.0, 290.0)], True))
    s.append(('Harbour Lane', 'residential', None, 6.0,
              [(935.0, 310.0), (935.0, 690.0)], True))
    s.append(('Allotment Path', 'footway', None, 2.0,
              [(965.0, 310.0), (965.0, 500.0)], True))
    return [(n, h, l, w, [rp(p) for p in pts], sp) for n, h, l, w, pts, sp in s]


def split_streets(defs):
    """Split every splittable street at every junction, like OSM ways."""
    cuts = [[] for _ in defs]
    for i in range(len(defs)):
        for j in range(i + 1, len(defs)):
            a, b = defs[i][4], defs[j][4]
            for si in range(len(a) - 1):
                for sj in range(len(b) - 1):
                    r = seg_intersect(a[si], a[si + 1], b[sj], b[sj + 1])
                    if r is None:
                        continue
                    t, u, p = r
                    cuts[i].append((si + t, p))
                    cuts[j].append((sj + u, p))
    pieces = []
    for (name, hw, lanes, width, pts, splittable), c in zip(defs, cuts):
        parts = split_polyline(pts, c) if splittable else [pts]
        for part in parts:
            check(len(part) >= 2, 'degenerate piece of ' + name)
            pieces.append((name, hw, lanes, width, part))
    return pieces


def main_route():
    """'route with turns': 17 vertices, 90 degree turns, a ~136 degree turn,
    a stretch of the roundabout ring (counter-clockwise, south to east)."""
    pts = [
        (300.0, 310.0),   # start: Linden Street / Market Street
        (300.0, 500.0),   # Linden Street / High Street
        (300.0, 665.0),   # Linden Street / Town Hall Yard
        (300.0, 690.0),   # turn right (90) into Park Avenue
        (500.0, 690.0),   # Church Street
        (700.0, 690.0),   # sharp right turn (~136) into Diagonal Way
        (500.0, 500.0),   # turn left (~47) into Church Street
        (500.0, 310.0),   # turn left (90) into Market Street
        (700.0, 310.0),   # turn left (90) into Station Road
    ]
    pts += [ring_point(a) for a in range(270, 361, 15)]   # ring: S ... E
    pts += [(800.0, 500.0)]                               # end on High Street
    return [rp(p) for p in pts]


def parallel_route():
    """'route with parallel legs': a U whose legs (Harbour Street, x=900, and
    Harbour Lane, x=935) run 35 m apart for 310 m."""
    pts = [
        (900.0, 620.0),   # start on Harbour Street
        (900.0, 500.0),   # High Street
        (900.0, 310.0),   # turn left into Market Street
        (935.0, 310.0),   # turn left into Harbour Lane
        (935.0, 500.0),   # High Street
        (935.0, 620.0),   # end on Harbour Lane
    ]
    return [rp(p) for p in pts]


# Buildings: (rings, name, levels); rings[0] is the outer ring.
BUILDINGS = [
    ([rect(115, 135, 175, 180)], None, 2),
    ([rect(200, 140, 285, 190)], None, 3),
    ([rect(115, 240, 170, 295)], None, 2),
    ([rect(120, 330, 200, 390)], None, 2),
    ([rect(262, 330, 288, 420)], 'Library', 4),
    ([rect(120, 515, 200, 575)], None, 2),
    ([rect(255, 520, 285, 640)], None, 3),
    ([rect(115, 815, 165, 868)], None, 2),
    ([rect(215, 705, 288, 760)], None, 3),
    ([rect(315, 135, 400, 200)], None, 2),
    ([rect(320, 240, 420, 295)], None, 2),
    ([rect(335, 325, 420, 400)], None, 3),
    ([rect(440, 325, 488, 480)], None, 4),
    # Town Hall: L-shaped.
    ([[(315, 515), (420, 515), (420, 560), (360, 560), (360, 650), (315, 650)]],
     'Town Hall', 3),
    ([rect(440, 515, 488, 560)], None, 2),
    ([rect(375, 575, 488, 652)], None, 3),
    ([rect(515, 135, 600, 220)], None, 3),
    ([rect(620, 135, 688, 275)], None, 2),
    # Market Hall: rectangle with a courtyard (inner ring).
    ([rect(525, 335, 675, 450), rect(560, 370, 640, 415)[::-1]], 'Market Hall', 2),
    # Corner House: trapezoid against Diagonal Way.
    ([[(548, 512), (612, 512), (612, 572), (600, 572)]], 'Corner House', 2),
    ([rect(625, 545, 688, 600)], None, 2),
    ([rect(512, 625, 560, 678)], None, 2),
    ([rect(715, 135, 800, 230)], None, 2),
    ([rect(715, 250, 850, 298)], None, 1),
    ([rect(715, 325, 800, 420)], None, 3),
    ([rect(820, 325, 888, 480)], None, 4),
    ([rect(740, 440, 800, 485)], None, 2),
    ([rect(740, 515, 888, 580)], None, 3),
    ([rect(715, 600, 800, 675)], None, 2),
    ([rect(915, 135, 1085, 200)], 'Bus Depot', 1),
    ([rect(977, 325, 1088, 420)], None, 2),
    ([rect(947, 515, 1088, 600)], None, 2),
    ([rect(315, 705, 420, 780)], None, 3),
    ([rect(515, 705, 688, 760)], 'School', 3),
    ([rect(915, 705, 1000, 800)], None, 2),
]

# POIs: (point, name, kind).  Signals, bus stops and crossings are on (or at
# most 3 m beside) a route; shops stand 8-25 m beside a street.
POIS = [
    ((300, 500), 'Linden Street / High Street', 'traffic_signals'),
    ((300, 690), 'Linden Street / Park Avenue', 'traffic_signals'),
    ((500, 690), 'Church Street / Park Avenue', 'traffic_signals'),
    ((700, 690), 'Station Road / Park Avenue', 'traffic_signals'),
    ((500, 500), 'Church Street / High Street', 'traffic_signals'),
    ((500, 310), 'Church Street / Market Street', 'traffic_signals'),
    ((700, 310), 'Station Road / Market Street', 'traffic_signals'),
    ((900, 500), 'Harbour Street / High Street', 'traffic_signals'),
    ((935, 500), 'Harbour Lane / High Street', 'traffic_signals'),
    ((303, 400), 'Linden Street', 'bus_stop'),
    ((420, 693), 'Park Avenue', 'bus_stop'),
    ((630, 623.5), 'Diagonal Way', 'bus_stop'),
    ((503, 420), 'Church Street', 'bus_stop'),
    ((620, 307), 'Market Street', 'bus_stop'),
    ((697, 390), 'Station Road', 'bus_stop'),
    ((770, 503), 'Station Circle East', 'bus_stop'),
    ((897, 560), 'Harbour Street', 'bus_stop'),
    ((938, 420), 'Harbour Lane', 'bus_stop'),
    ((300, 665), 'Town Hall Yard crossing', 'crossing'),
    ((300, 450), 'Linden Street crossing', 'crossing'),
    ((450, 690), 'Park Avenue crossing', 'crossing'),
    ((600, 595), 'Diagonal Way crossing', 'crossing'),
    ((500, 360), 'Church Street crossing', 'crossing'),
    ((650, 310), 'Market Street crossing', 'crossing'),
    ((700, 440), 'Station Road crossing', 'crossing'),
    ((740, 500), 'High Street crossing', 'crossing'),
    ((900, 400), 'Harbour Street crossing', 'crossing'),
    ((935, 400), 'Harbour Lane crossing', 'crossing'),
    ((917.5, 310), 'Market Street east crossing', 'crossing'),
    ((935, 600), 'Harbour Lane north crossing', 'crossing'),
    ((312, 560), 'Bakery', 'shop'),
    ((288, 600), 'Pharmacy', 'shop'),
    ((420, 702), 'Newsagent', 'shop'),
    ((560, 320), 'Greengrocer', 'shop'),
    ((712, 380), 'Cafe', 'shop'),
    ((760, 488), 'Kiosk', 'shop'),
    ((890, 440), 'Fishmonger', 'shop'),
    ((1000, 512), 'Hardware Store', 'shop'),
    ((200, 132), 'Bicycle Shop', 'shop'),
    ((612, 868), 'Bookshop', 'shop'),
]
OSM_ID_BASE = 9000000000      # > 2^31: exercises the integer64 field


# --------------------------------------------------------------------------
# Checks
# --------------------------------------------------------------------------


def inside_frame(p, margin=0.0):
    return (margin < p[0] < FRAME_W - margin) and (margin < p[1] < FRAME_H - margin)


def vertices(g):
    return [(g.GetX(i), g.GetY(i)) for i in range(g.GetPointCount())]


def check_town(streets, routes, buildings, pois, frame):
    # Streets: valid, inside the frame, meeting only at shared vertices.
    sgeoms = []
    for name, hw, lanes, width, pts in streets:
        g = line_geom(pts)
        check_valid(g, 'street ' + name)
        check(g.Length() > 0.5, 'street piece too short: ' + name)
        for p in pts:
            check(inside_frame(p), 'street vertex outside frame: %s %r' % (name, p))
        sgeoms.append(g)
    for i in range(len(sgeoms)):
        vi = vertices(sgeoms[i])
        for j in range(i + 1, len(sgeoms)):
            if not sgeoms[i].Intersects(sgeoms[j]):
                continue
            inter = sgeoms[i].Intersection(sgeoms[j])
            check(inter.GetDimension() == 0,
                  'streets overlap: %s / %s' % (streets[i][0], streets[j][0]))
            vj = vertices(sgeoms[j])
            pts = [inter] if inter.GetGeometryCount() == 0 else \
                [inter.GetGeometryRef(k) for k in range(inter.GetGeometryCount())]
            for q in pts:
                xy = (q.GetX(), q.GetY())
                for vs in (vi, vj):
                    check(min(math.hypot(xy[0] - v[0], xy[1] - v[1]) for v in vs) < 1e-6,
                          'streets cross off-vertex: %s / %s at %r'
                          % (streets[i][0], streets[j][0], xy))
    # Roundabout: closed ring of 24 vertices with 4 approach roads.
    ring = [s for s in streets if s[0] == 'Station Circle']
    check(len(ring) == 1 and len(ring[0][4]) == 25 and ring[0][4][0] == ring[0][4][-1],
          'roundabout ring')
    ring_vs = ring[0][4][:-1]
    approaches = [s for s in streets if s[0] != 'Station Circle'
                  and (s[4][0] in ring_vs or s[4][-1] in ring_vs)]
    check(len(approaches) == 4, 'roundabout needs 4 approach roads')

    union = ogr.Geometry(ogr.wkbMultiLineString)
    for g in sgeoms:
        union.AddGeometry(g)
    street_cover = union.Buffer(0.01, 2)

    # Routes: valid, well inside the frame, following the streets.
    rgeoms = []
    for name, pts in routes:
        g = line_geom(pts)
        check_valid(g, 'route ' + name)
        check(g.IsSimple(), 'route self-intersects: ' + name)
        for p in pts:
            check(inside_frame(p, ROUTE_MARGIN), 'route vertex near frame: %r' % (p,))
            check(point_geom(p).Distance(union) < 1e-6,
                  'route vertex off the streets: %s %r' % (name, p))
        check(g.Difference(street_cover).IsEmpty(), 'route leaves the streets: ' + name)
        rgeoms.append(g)
    check(15 <= len(routes[0][1]) <= 30, 'route vertex count')

    # Turn angles of the main route.
    rpts = routes[0][1]
    turns = []
    for k in range(1, len(rpts) - 1):
        h0 = math.atan2(rpts[k][1] - rpts[k - 1][1], rpts[k][0] - rpts[k - 1][0])
        h1 = math.atan2(rpts[k + 1][1] - rpts[k][1], rpts[k + 1][0] - rpts[k][0])
        d = abs(math.degrees(math.remainder(h1 - h0, 2 * math.pi)))
        turns.append(d)
    check(sum(1 for d in turns if d > 60) >= 4, 'route needs >= 4 turns')
    check(any(125 <= d <= 145 for d in turns), 'route needs a ~135 degree turn')
    check(any(abs(d - 90) < 1e-6 for d in turns), 'route needs 90 degree turns')
    check(sum(1 for p in rpts if p in ring_vs) >= 3, 'route must follow the ring')

    # Parallel legs.
    ppts = routes[1][1]
    leg1 = line_geom(ppts[0:3])
    leg2 = line_geom(ppts[3:6])
    check(30 <= leg1.Distance(leg2) <= 40, 'parallel legs spacing')
    check(leg1.Length() >= 280 and leg2.Length() >= 280, 'parallel legs length')

    # Buildings: valid, disjoint, clear of every street.
    bgeoms = []
    for rings, name, levels in buildings:
        g = poly_geom(rings)
        check_valid(g, 'building %s' % name)
        for k, (sname, hw, lanes, width, pts) in enumerate(streets):
            check(g.Distance(sgeoms[k]) >= width / 2.0 + 4.0,
                  'building %s too close to %s' % (rings[0][0], sname))
        for h in bgeoms:
            check(not g.Intersects(h), 'buildings overlap at %r' % (rings[0][0],))
        bgeoms.append(g)
    near = sum(1 for g in bgeoms if 10 <= min(g.Distance(r) for r in rgeoms) <= 30)
    check(near >= 5, 'need several buildings 10-30 m from a route')
    check(sum(1 for b in buildings if len(b[0]) > 1) >= 1, 'need a courtyard')

    # POIs.
    for p, name, kind in pois:
        g = point_geom(p)
        dr = min(g.Distance(r) for r in rgeoms)
        ds = min(g.Distance(s) for s in sgeoms)
        if kind == 'shop':
            check(8 <= ds <= 25, 'shop %s is %.1f m from the nearest street' % (name, ds))
        else:
            check(dr <= 5, '%s %s is %.1f m from a route' % (kind, name, dr))
        for b in bgeoms:
            check(not b.Intersects(g), 'poi %s inside a building' % name)
    check(sum(1 for p, n, k in pois
              if k == 'shop' and min(point_geom(p).Distance(r) for r in rgeoms) <= 25) >= 3,
          'some shops beside the route')

    for g in [frame]:
        check_valid(g, 'frame')

    # Streets running parallel to a route within 10-30 m (reported only).
    close = 0
    for g in sgeoms:
        d = min(g.Distance(r) for r in rgeoms)
        if 5 <= d <= 35:
            close += 1
    return {'turns': turns, 'near_buildings': near, 'close_streets': close}


# --------------------------------------------------------------------------
# Writing
# --------------------------------------------------------------------------


def make_srs():
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(EPSG)
    srs.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    return srs


def add_fields(lyr, fields):
    for name, ftype in fields:
        lyr.CreateField(ogr.FieldDefn(name, ftype))


def write_layer(ds, name, gtype, fields, rows, description):
    lyr = ds.CreateLayer(name, make_srs(), gtype,
                         options=['FID=fid', 'GEOMETRY_NAME=geom',
                                  'SPATIAL_INDEX=YES', 'DESCRIPTION=' + description])
    add_fields(lyr, fields)
    defn = lyr.GetLayerDefn()
    lyr.StartTransaction()
    for geom, values in rows:
        check_valid(geom, 'feature of ' + name)
        f = ogr.Feature(defn)
        for (fname, ftype), v in zip(fields, values):
            if v is None:
                f.SetFieldNull(fname)
            elif ftype == ogr.OFTInteger64:
                f.SetFieldInteger64(f.GetFieldIndex(fname), v)
            else:
                f.SetField(fname, v)
        f.SetGeometry(geom)
        lyr.CreateFeature(f)
    lyr.CommitTransaction()
    return lyr.GetFeatureCount()


def main(argv):
    here = os.path.dirname(os.path.abspath(__file__))
    out = argv[1] if len(argv) > 1 else os.path.join(here, 'town.gpkg')

    streets = split_streets(street_defs())
    routes = [('route with turns', main_route()),
              ('route with parallel legs', parallel_route())]
    frame = poly_geom([rect(0.0, 0.0, FRAME_W, FRAME_H)])
    info = check_town(streets, routes, BUILDINGS, POIS, frame)

    gdal.SetConfigOption('OGR_CURRENT_DATE', CURRENT_DATE)
    for suffix in ('', '-journal', '-wal', '-shm'):
        if os.path.exists(out + suffix):
            os.remove(out + suffix)
    drv = ogr.GetDriverByName('GPKG')
    ds = drv.CreateDataSource(out)
    counts = []
    counts.append(('streets', write_layer(
        ds, 'streets', ogr.wkbLineString,
        [('name', ogr.OFTString), ('highway', ogr.OFTString),
         ('lanes', ogr.OFTInteger), ('width', ogr.OFTReal)],
        [(line_geom(pts), (n, h, l, w)) for n, h, l, w, pts in streets],
        'Street centrelines, split at junctions')))
    counts.append(('pois', write_layer(
        ds, 'pois', ogr.wkbPoint,
        [('name', ogr.OFTString), ('kind', ogr.OFTString), ('osm_id', ogr.OFTInteger64)],
        [(point_geom(p), (n, k, OSM_ID_BASE + i + 1)) for i, (p, n, k) in enumerate(POIS)],
        'Points of interest')))
    counts.append(('buildings', write_layer(
        ds, 'buildings', ogr.wkbPolygon,
        [('name', ogr.OFTString), ('levels', ogr.OFTInteger)],
        [(poly_geom(r), (n, lv)) for r, n, lv in BUILDINGS],
        'Building footprints')))
    counts.append(('route', write_layer(
        ds, 'route', ogr.wkbLineString, [('name', ogr.OFTString)],
        [(line_geom(routes[0][1]), (routes[0][0],))],
        'Walking route with turns and a roundabout')))
    counts.append(('route_parallel', write_layer(
        ds, 'route_parallel', ogr.wkbLineString, [('name', ogr.OFTString)],
        [(line_geom(routes[1][1]), (routes[1][0],))],
        'U-shaped route with two parallel legs 35 m apart')))
    counts.append(('frame', write_layer(
        ds, 'frame', ogr.wkbPolygon, [('name', ogr.OFTString)],
        [(frame, ('map sheet',))],
        'Suggested map sheet')))
    ds = None
    gdal.SetConfigOption('OGR_CURRENT_DATE', None)

    print('wrote %s' % out)
    for name, n in counts:
        print('  %-15s %3d features' % (name + ':', n))
    print('  route: %d vertices, turns (deg): %s' % (
        len(routes[0][1]), ' '.join('%.1f' % t for t in info['turns'] if t > 1e-6)))
    print('  route_parallel: %d vertices' % len(routes[1][1]))
    print('  buildings 10-30 m from a route: %d; street pieces 5-35 m from a route: %d'
          % (info['near_buildings'], info['close_streets']))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
