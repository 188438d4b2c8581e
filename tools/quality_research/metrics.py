"""The five measurements of the brief, for any warp function P(n,2) -> P'(n,2)."""
from paths import LIBRARY, OUT, SHARED  # noqa: F401
import json, time
import numpy as np
import data

W0, W1 = 8.0, 40.0
w0, w1 = W0 / 2, W1 / 2


def load_route(name):
    g = json.load(open(OUT + f'/routes/{name}.geojson'))
    return [np.array(f['geometry']['coordinates'], float) for f in g['features']]


def densify(a, step):
    seg = np.diff(a, axis=0)
    L = np.hypot(seg[:, 0], seg[:, 1])
    out = [a[:1]]
    for i in range(len(seg)):
        k = max(1, int(np.ceil(L[i] / step)))
        t = (np.arange(1, k + 1) / k)[:, None]
        out.append(a[i] + t * seg[i])
    return np.concatenate(out)


def dist_to_polylines(P, lines, chunk=20000):
    A = np.concatenate([l[:-1] for l in lines]); B = np.concatenate([l[1:] for l in lines])
    AB = B - A
    L2 = np.maximum((AB ** 2).sum(1), 1e-300)
    out = np.empty(len(P))
    for s in range(0, len(P), chunk):
        p = P[s:s + chunk]
        ap = p[:, None, :] - A[None]
        t = np.clip((ap * AB[None]).sum(2) / L2[None], 0, 1)
        q = ap - t[..., None] * AB[None]
        out[s:s + chunk] = np.sqrt((q ** 2).sum(2).min(1))
    return out


def in_frame(P, fr):
    return (P[:, 0] >= fr[0]) & (P[:, 0] <= fr[2]) & (P[:, 1] >= fr[1]) & (P[:, 1] <= fr[3])


def seg_pairs_intersecting(X, lid, cell=8.0):
    """X: list of polylines (arrays), returns set of (i,j) line pairs i<j with intersecting segments."""
    A = np.concatenate([x[:-1] for x in X]); B = np.concatenate([x[1:] for x in X])
    L = np.concatenate([np.full(len(x) - 1, i) for i, x in zip(lid, X)])
    lo = np.minimum(A, B); hi = np.maximum(A, B)
    c0 = np.floor(lo / cell).astype(np.int64); c1 = np.floor(hi / cell).astype(np.int64)
    # segments are short (<= ~1 m before warp; may stretch after): expand to all covered cells
    span = (c1 - c0 + 1)
    reps = span[:, 0] * span[:, 1]
    sidx = np.repeat(np.arange(len(A)), reps)
    off = np.arange(reps.sum()) - np.repeat(np.cumsum(reps) - reps, reps)
    cx = c0[sidx, 0] + off % span[sidx, 0]; cy = c0[sidx, 1] + off // span[sidx, 0]
    key = cx * 1000003 + cy
    order = np.argsort(key, kind='stable'); key = key[order]; sidx = sidx[order]
    starts = np.flatnonzero(np.r_[True, key[1:] != key[:-1]])
    ends = np.r_[starts[1:], len(key)]
    I, J = [], []
    for s, e in zip(starts, ends):
        if e - s < 2:
            continue
        m = sidx[s:e]
        ii, jj = np.triu_indices(len(m), 1)
        a, b = m[ii], m[jj]
        keep = L[a] != L[b]
        I.append(a[keep]); J.append(b[keep])
    if not I:
        return set()
    a = np.concatenate(I); b = np.concatenate(J)
    # bbox prefilter
    ok = (lo[a] <= hi[b]).all(1) & (lo[b] <= hi[a]).all(1)
    a, b = a[ok], b[ok]

    def orient(p, q, r):
        return np.sign((q[:, 0] - p[:, 0]) * (r[:, 1] - p[:, 1]) - (q[:, 1] - p[:, 1]) * (r[:, 0] - p[:, 0]))
    o1 = orient(A[a], B[a], A[b]); o2 = orient(A[a], B[a], B[b]); o3 = orient(A[b], B[b], A[a]); o4 = orient(A[b], B[b], B[a])
    hit = (o1 * o2 <= 0) & (o3 * o4 <= 0)
    # collinear-disjoint case is rejected by bbox overlap test above approximately; fine for street data
    la, lb = L[a[hit]], L[b[hit]]
    return set(zip(np.minimum(la, lb).tolist(), np.maximum(la, lb).tolist()))


class Scene:
    def __init__(self, city, route_name, with_buildings=True):
        self.city = city; self.route_name = route_name
        d = data.load(city)
        self.d = d
        fr = self.frame = d['frame']
        self.routes = load_route(route_name)
        streets = d['streets']
        # 1. samples at W0/4 = 2 m plus vertices
        S = [densify(a, W0 / 4) for a in streets]
        samp = np.concatenate(S)
        kinds = [np.zeros(len(samp), int)]
        if with_buildings:
            Bs = np.concatenate([densify(a, W0 / 4) for a in d['buildings']])
            samp = np.concatenate([samp, Bs, d['pois']])
            kinds += [np.ones(len(Bs), int), np.full(len(d['pois']), 2)]
        kinds = np.concatenate(kinds)
        m = in_frame(samp, fr)
        self.samp = samp[m]; self.kind = kinds[m]
        self.d0 = dist_to_polylines(self.samp, self.routes)
        # 2. grid every W0/2 = 4 m
        nx = int(np.ceil((fr[2] - fr[0]) / (W0 / 2))) + 1; ny = int(np.ceil((fr[3] - fr[1]) / (W0 / 2))) + 1
        gx = np.linspace(fr[0], fr[2], nx); gy = np.linspace(fr[1], fr[3], ny)
        GX, GY = np.meshgrid(gx, gy)
        self.grid_shape = GX.shape
        self.grid = np.column_stack([GX.ravel(), GY.ravel()])
        # 3. street lines densified at 1 m, clipped to those touching the frame
        self.lines1 = [densify(a, 1.0) for a in streets]
        self.lines_len = np.array([len(x) for x in self.lines1])
        self.lines_cat = np.concatenate(self.lines1)
        self.cross0 = seg_pairs_intersecting(self.lines1, range(len(self.lines1)))
        # 4. junctions: graph vertices of degree >= 3 (street ends meeting after splitting at shared vertices)
        self._junctions()
        # 5. roundabout ring and parallel legs
        rb = [a for a, t in zip(streets, d['stags']) if '"junction"=>"roundabout"' in t[2]]
        self.ring = densify(np.concatenate(rb), 1.0) if rb else None
        if self.ring is not None:
            on = dist_to_polylines(self.ring, self.routes)
            self.ring_on_route = bool((on < 0.5).sum() > 10)
        self._legs()
        self.route1 = [densify(r, 1.0) for r in self.routes]

    def _junctions(self):
        from collections import defaultdict
        inc = defaultdict(list)
        for li, a in enumerate(self.d['streets']):
            for k in range(len(a)):
                key = (a[k, 0], a[k, 1])
                if k > 0:
                    inc[key].append((li, k, -1))
                if k < len(a) - 1:
                    inc[key].append((li, k, +1))
        J, branches = [], []
        fr = self.frame
        for key, br in inc.items():
            if len(br) < 3:
                continue
            p = np.array(key)
            if not (fr[0] + 10 < p[0] < fr[2] - 10 and fr[1] + 10 < p[1] < fr[3] - 10):
                continue
            pts = []
            for li, k, s in br:
                a = self.d['streets'][li]
                # walk 10 m along the street
                rem = 10.0; cur = a[k]; j = k
                while True:
                    nj = j + s
                    if nj < 0 or nj >= len(a):
                        break
                    L = np.hypot(*(a[nj] - cur))
                    if L >= rem:
                        cur = cur + (a[nj] - cur) * rem / L; break
                    rem -= L; cur = a[nj]; j = nj
                if np.hypot(*(cur - p)) > 0.5:
                    pts.append(cur)
            if len(pts) >= 3:
                J.append(p); branches.append(np.array(pts))
        J = np.array(J)
        dj = dist_to_polylines(J, self.routes)
        keep = dj > 80
        self.junc = J[keep]; self.branches = [b for b, k in zip(branches, keep) if k]

    def _legs(self):
        P = self.routes[0]
        seg = np.diff(P, axis=0); L = np.hypot(*seg.T)
        cum = np.concatenate([[0], np.cumsum(L)])
        mid = (P[:-1] + P[1:]) / 2
        ang = np.arctan2(seg[:, 1], seg[:, 0])
        D = np.hypot(*(mid[:, None] - mid[None]).transpose(2, 0, 1))
        along = np.abs(cum[:-1, None] - cum[None, :-1])
        par = (D < 70) & (along > 150) & (np.abs(np.cos(ang[:, None] - ang[None])) > 0.95)
        if not par.any():
            self.legs = None; return
        i, j = np.nonzero(np.triu(par))
        # leg A = segments i.., leg B = segments j..; extend to contiguous ranges
        a0, a1 = i.min(), i.max(); b0, b1 = j.min(), j.max()
        if b0 <= a1:  # overlapping ranges: take the pair with the largest along distance only
            k = np.argmax(along[i, j]); a0 = a1 = i[k]; b0 = b1 = j[k]
        self.legs = (densify(P[a0:a1 + 2], 1.0), densify(P[b0:b1 + 2], 1.0), (int(a0), int(a1), int(b0), int(b1)))

    def evaluate(self, warp, route_moves=False, label=''):
        sets = [self.samp, self.grid, self.lines_cat, self.junc, np.concatenate(self.branches) if self.branches else np.zeros((0, 2))]
        if self.ring is not None:
            sets.append(self.ring)
        if self.legs is not None:
            sets += [self.legs[0], self.legs[1]]
        sets += self.route1
        allp = np.concatenate(sets)
        t = time.time()
        W = warp(allp)
        dt = time.time() - t
        parts = np.split(W, np.cumsum([len(s) for s in sets])[:-1])
        samp_w, grid_w, lines_w, junc_w, br_w = parts[:5]
        k = 5
        ring_w = None
        if self.ring is not None:
            ring_w = parts[k]; k += 1
        legs_w = None
        if self.legs is not None:
            legs_w = parts[k:k + 2]; k += 2
        routes_w = parts[k:]
        R2 = routes_w if route_moves else self.routes
        res = dict(label=label, route=self.route_name, time_s=dt, n_points=len(allp))
        res['nonfinite'] = int((~np.isfinite(W)).any(1).sum())
        # 1. intrusions
        d1 = dist_to_polylines(samp_w, R2)
        inside = in_frame(self.samp, self.frame)
        intr = inside & (self.d0 > w0) & (d1 < w1 - 1e-6)
        res['intrusions'] = int(intr.sum())
        res['intr_by_kind'] = [int((intr & (self.kind == q)).sum()) for q in range(3)]
        band = inside & (self.d0 > w0) & (self.d0 < w1)
        res['moved_out'] = float((d1[band] >= w1).mean()) if band.any() else float('nan')
        res['n_band'] = int(band.sum())
        # 2. folds
        G = grid_w.reshape(self.grid_shape + (2,))
        p00 = G[:-1, :-1]; p10 = G[:-1, 1:]; p11 = G[1:, 1:]; p01 = G[1:, :-1]

        def area(a, b, c):
            return (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0])
        t1 = area(p00, p10, p11); t2 = area(p00, p11, p01)
        fold = (t1 <= 0) | (t2 <= 0)
        res['folds'] = int(fold.sum())
        # 3. new crossings
        Xw = np.split(lines_w, np.cumsum(self.lines_len)[:-1])
        c1 = seg_pairs_intersecting(Xw, range(len(Xw)))
        res['new_crossings'] = len(c1 - self.cross0)
        # 4. displacement by band (street samples only)
        disp = np.hypot(*(samp_w - self.samp).T)
        st = self.kind == 0
        bands = [(0, 40), (40, 80), (80, 200), (200, 400), (400, 1e9)]
        res['disp'] = [(float(disp[st & (self.d0 >= a) & (self.d0 < b)].mean()), float(disp[st & (self.d0 >= a) & (self.d0 < b)].max())) for a, b in bands]
        # junction angles
        ch = []
        o = 0
        for j, b in enumerate(self.branches):
            bw = br_w[o:o + len(b)]; o += len(b)
            a0 = np.arctan2(*(b - self.junc[j]).T[::-1]); a1 = np.arctan2(*(bw - junc_w[j]).T[::-1])
            srt = np.argsort(a0)
            da0 = np.diff(np.r_[a0[srt], a0[srt][0] + 2 * np.pi]); da1 = np.diff(np.r_[a1[srt], a1[srt][0] + 2 * np.pi])
            da1 = (da1 + 2 * np.pi) % (2 * np.pi)
            ch.append(np.degrees(np.abs(((da1 - da0) + np.pi) % (2 * np.pi) - np.pi)))
        ch = np.concatenate(ch) if ch else np.zeros(1)
        res['junction_deg'] = (float(ch.mean()), float(ch.max()), len(self.branches))
        # 5. roundabout and parallel legs
        if ring_w is not None:
            def spread(r):
                c = r.mean(0); rr = np.hypot(*(r - c).T); return float(rr.max() / rr.min())
            res['roundabout'] = (spread(self.ring), spread(ring_w), self.ring_on_route)
        if legs_w is not None:
            res['legs'] = (float(dist_to_polylines(self.legs[0], [self.legs[1]]).min()),
                           float(dist_to_polylines(legs_w[0], [legs_w[1]]).min()), self.legs[2])
        return res


def fmt(r):
    s = (f"{r['route']:22s} {r['label']:26s} intr={r['intrusions']:5d} {r['intr_by_kind']} out={100*r['moved_out']:5.1f}% "
         f"folds={r['folds']:5d} cross={r['new_crossings']:4d} t={r['time_s']:.2f}s\n   disp " +
         ' '.join(f"{m:.1f}/{M:.1f}" for m, M in r['disp']) + f"  junc {r['junction_deg'][0]:.2f}/{r['junction_deg'][1]:.1f} (n={r['junction_deg'][2]})")
    if 'roundabout' in r:
        s += f"  ring spread {r['roundabout'][0]:.3f}->{r['roundabout'][1]:.3f} on_route={r['roundabout'][2]}"
    if 'legs' in r:
        s += f"  legs {r['legs'][0]:.1f}->{r['legs'][1]:.1f} segs{r['legs'][2]}"
    return s
