#!/usr/bin/env python3
"""An independent implementation of the Focus Line model (docs/model.md),
written from the equations and not from the C code, that computes the
expected warped coordinates of tests/data/reference_cases.txt.

It uses the paper's printed form of eq. (6), (h - sqrt(h^2 + 4g(1-s)))/(2g) + 1,
where the C library uses the conjugate form, and plain 1/r^2 weights, where
the C library rescales them, so the two share no code and few formulas.

    model_reference.py            print the case file to stdout
    model_reference.py --check F  exit 1 when F differs from what this prints
"""
import math
import sys


def distortion(s, s0, s1):
    """Eq. (6) as printed, with s0 < s1 (the cases never use s0 = s1)."""
    if s <= s0:
        e = (s0 - s1) / s0 ** 2
        f = 2 * s1 / s0 - 1
        return e * s * s + f * s
    g = (s0 - s1) / (1 - s1) ** 2
    h = 2 * (1 - s0) / (1 - s1) - 1
    return (h - math.sqrt(h * h + 4 * g * (1 - s))) / (2 * g) + 1


def ray_to_border(frame, q, m):
    xmin, ymin, xmax, ymax = frame
    if not (xmin <= q[0] <= xmax and ymin <= q[1] <= ymax):
        return 0.0
    ts = []
    for qc, mc, lo, hi in ((q[0], m[0], xmin, xmax), (q[1], m[1], ymin, ymax)):
        if mc > 0:
            ts.append((hi - qc) / mc)
        elif mc < 0:
            ts.append((lo - qc) / mc)
    return min(ts)


def radial(r, rmax, w0, w1):
    """|p'| - |p| of eq. (1)."""
    if r == 0 or rmax <= r or w1 / rmax >= 1:
        return 0.0
    return distortion(r / rmax, w0 / rmax, w1 / rmax) * rmax - r


def line_focus(frame, f, p):
    """Displacement and distance to the core segment for a focus line."""
    (ax, ay), (bx, by), big_w0, big_w1, a = f
    length = math.hypot(bx - ax, by - ay)
    u = ((bx - ax) / length, (by - ay) / length)
    n = (-u[1], u[0])
    lam = (p[0] - ax) * u[0] + (p[1] - ay) * u[1]
    d = (p[0] - ax) * n[0] + (p[1] - ay) * n[1]
    # distance to the segment
    if lam < 0:
        dist = math.hypot(p[0] - ax, p[1] - ay)
    elif lam > length:
        dist = math.hypot(p[0] - bx, p[1] - by)
    else:
        dist = abs(d)
    if d == 0 or lam < -a or lam > length + a:
        return (0.0, 0.0), dist
    m = (n[0], n[1]) if d > 0 else (-n[0], -n[1])
    q = (ax + lam * u[0], ay + lam * u[1])
    k = radial(abs(d), ray_to_border(frame, q, m), big_w0 / 2, big_w1 / 2)
    if lam < 0 or lam > length:
        t = -lam if lam < 0 else lam - length
        e = (ax, ay) if lam < 0 else (bx, by)
        dmp_d = 2 * t ** 3 / a ** 3 - 3 * t ** 2 / a ** 2 + 1
        dmp_a = abs(d) / math.hypot(p[0] - e[0], p[1] - e[1])
        k *= dmp_d * dmp_a
    return (k * m[0], k * m[1]), dist


def point_focus(frame, f, p):
    (cx, cy), r0, r1 = f
    r = math.hypot(p[0] - cx, p[1] - cy)
    if r == 0:
        return (0.0, 0.0), 0.0
    m = ((p[0] - cx) / r, (p[1] - cy) / r)
    k = radial(r, ray_to_border(frame, (cx, cy), m), r0, r1)
    return (k * m[0], k * m[1]), r


def warp(case, p):
    frame = case["frame"]
    xmin, ymin, xmax, ymax = frame
    if not (xmin < p[0] < xmax and ymin < p[1] < ymax):
        return p
    terms = []
    for kind, f in case["foci"]:
        delta, dist = (point_focus if kind == "point" else line_focus)(frame, f, p)
        if dist == 0:
            return p
        terms.append((dist ** -2, delta))
    if not terms:
        return p
    total = sum(w for w, _ in terms)
    return (p[0] + sum(w * d[0] for w, d in terms) / total,
            p[1] + sum(w * d[1] for w, d in terms) / total)


def segments(vertices):
    out = []
    for a, b in zip(vertices, vertices[1:]):
        if a != b:
            out.append((a, b))
    return out


def make_cases():
    """The cases: name, frame, foci as (kind, params), points to warp."""
    cases = []

    def case(name, frame, foci, points):
        cases.append({"name": name, "frame": frame, "foci": foci,
                      "points": points})

    # An oblique route segment: r_max meets different borders on each side.
    case("oblique focus line, core and damping", (0, 0, 400, 300),
         [("route", ((100, 80), (260, 200), 20, 60, 30))],
         [(180, 160), (200, 120), (150, 180), (280, 230), (90, 60),
          (300, 200), (80, 100), (395, 290)])
    # Two foci of different kinds, point inside both areas.
    case("blend of a focus line and a focus point", (0, 0, 500, 500),
         [("route", ((100, 250), (300, 250), 10, 40, 50)),
          ("point", ((380, 300), 15, 40))],
         [(200, 270), (340, 280), (320, 250), (380, 330), (250, 100),
          (450, 450)])
    # A route of many segments with turns, a free line and two points.
    route = [(120, 100), (300, 110), (320, 300), (500, 320), (520, 520),
             (700, 560), (710, 700), (880, 720)]
    foci = [("route", (a, b, 8, 40, 40)) for a, b in segments(route)]
    foci += [("line", ((200, 600), (450, 640), 6, 30, 25)),
             ("point", ((600, 300), 20, 45)),
             ("point", ((250, 850), 30, 50))]
    pts = []
    for j in range(7):
        for i in range(7):
            pts.append((70.0 + 137.0 * i + 11.0 * j, 60.0 + 141.0 * j + 7.0 * i))
    case("many foci: route of 7 segments, a free line, two points",
         (0, 0, 1000, 1000), foci, pts)
    # Near the frame: the new width does not fit on one side (s1 >= 1).
    case("focus line near the frame, s1 >= 1 on the near side",
         (0, 0, 200, 100),
         [("route", ((50, 20), (150, 20), 10, 41, 20))],
         [(100, 10), (100, 5), (100, 40), (100, 70), (160, 30)])
    return cases


def fmt(v):
    return repr(float(v))


def render():
    lines = ["# Generated by tests/reference/model_reference.py; do not edit.",
             "# case <name> / frame xmin ymin xmax ymax /",
             "# route|line x1 y1 x2 y2 W0 W1 damping / point cx cy R0 R1 /",
             "# warp x y expected_x expected_y / end"]
    for c in make_cases():
        lines.append("case " + c["name"])
        lines.append("frame " + " ".join(fmt(v) for v in c["frame"]))
        for kind, f in c["foci"]:
            if kind == "point":
                (cx, cy), r0, r1 = f
                vals = (cx, cy, r0, r1)
            else:
                (ax, ay), (bx, by), w0, w1, a = f
                vals = (ax, ay, bx, by, w0, w1, a)
            lines.append(kind + " " + " ".join(fmt(v) for v in vals))
        for p in c["points"]:
            q = warp(c, p)
            lines.append("warp " + " ".join(fmt(v) for v in (p[0], p[1], q[0], q[1])))
        lines.append("end")
    return "\n".join(lines) + "\n"


def main(argv):
    text = render()
    if len(argv) == 3 and argv[1] == "--check":
        with open(argv[2], encoding="utf-8") as fh:
            if fh.read() != text:
                sys.stderr.write("%s differs from what %s computes; "
                                 "regenerate it\n" % (argv[2], argv[0]))
                return 1
        return 0
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
