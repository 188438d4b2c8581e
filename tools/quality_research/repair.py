"""Local fold repair of candidate D (brief step 1):
after D's warp, find the folded 4 m grid cells; blend D's displacement with that of a fold-free map M
(B = the paper's field as a flow of N = 16 steps, or the identity I) inside a smooth window around them:

    P' = P + (1 - k(P)) Delta_D(P) + k(P) Delta_M(P),
    k(P) = max_i smoothstep((R_i - |P - C_i|) / (R_i - r_in))      (C_i = centres of folded cells, original positions)

Iterate: re-measure the folds of P' on the grid; every cell still folded becomes a centre with radius
R * grow^iteration (so the window grows where folds remain), until no fold is left or `iters` is reached.
/usr/bin/python3 repair.py [dconfig] [routes] [variants]    variants e.g. B:20,B:30,I:20"""
from paths import LIBRARY, OUT, SHARED  # noqa: F401
import sys, time, json
import numpy as np
from scipy.spatial import cKDTree
import metrics, dflow, flc
from run_a import ROUTES
from run_d import cfgs
import dflow2  # noqa: F401  (adds the step-2 configs to cfgs)


class Memo:
    def __init__(self, f):
        self.f, self.key = f, None

    def __call__(self, P):
        k = (P.shape, float(P[::101].sum()), float(P[-1].sum()))
        if k != self.key:
            self.key, self.val = k, self.f(P)
        return self.val


def bflow(m, N=16):
    def w(P):
        P = P.copy()
        for _ in range(N):
            P = P + (m.warp(P) - P) / N
        return P
    return w


def smoothstep(t):
    t = np.clip(t, 0, 1)
    return t * t * (3 - 2 * t)


def window(P, centres, r_in=3.0):
    """k(P) for a list of (C (n,2), R)."""
    k = np.zeros(len(P))
    for C, R in centres:
        if not len(C):
            continue
        d, _ = cKDTree(C).query(P, distance_upper_bound=R)
        k = np.maximum(k, smoothstep((R - d) / (R - r_in)))
    return k


def folded(sc, G):
    Gr = G.reshape(sc.grid_shape + (2,))
    def area(a, b, c): return (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0])
    f = (area(Gr[:-1, :-1], Gr[:-1, 1:], Gr[1:, 1:]) <= 0) | (area(Gr[:-1, :-1], Gr[1:, 1:], Gr[1:, :-1]) <= 0)
    G0 = sc.grid.reshape(sc.grid_shape + (2,))
    Cc = 0.25 * (G0[:-1, :-1] + G0[:-1, 1:] + G0[1:, 1:] + G0[1:, :-1])
    return Cc[f]


def repair(sc, gD, gM, R, iters=6, grow=1.5):
    """gD, gM: warped grid by D and by M.  Returns the list of window centres and the fold history."""
    cent, hist = [], []
    C = folded(sc, gD); hist.append(len(C))
    for it in range(iters):
        if not len(C):
            break
        cent.append((C, R * grow ** it))
        k = window(sc.grid, cent)[:, None]
        G = sc.grid + (1 - k) * (gD - sc.grid) + k * (gM - sc.grid)
        C = folded(sc, G); hist.append(len(C))
    return cent, hist


def blended(D, M, cent):
    def w(P):
        k = window(P, cent)[:, None]
        return P + (1 - k) * (D(P) - P) + k * (M(P) - P)
    return w


if __name__ == '__main__':
    dcfg = sys.argv[1] if len(sys.argv) > 1 else 'D4 blockage 0.3-0.6 B3'
    rsel = sys.argv[2].split(',') if len(sys.argv) > 2 and sys.argv[2] else [r for c, r in ROUTES]
    variants = [(v.split(':')[0], float(v.split(':')[1])) for v in (sys.argv[3] if len(sys.argv) > 3 else 'B:20,I:20').split(',')]
    out = []
    for city, rn in ROUTES:
        if rn not in rsel:
            continue
        sc = metrics.Scene(city, rn)
        cfg = dict(cfgs[dcfg]); cls = cfg.pop('_cls', dflow.FlowModel)
        t = time.time(); m = cls(sc.frame, sc.routes, **cfg); tb = time.time() - t
        D = Memo(m.warp)
        r = sc.evaluate(D, label=dcfg[:26]); r['build_s'] = tb
        print(metrics.fmt(r), f'build {tb:.1f}s', flush=True); out.append(r)
        pm = flc.PaperModel(sc.frame, sc.routes)
        maps = {'B': Memo(bflow(pm, 16)), 'I': (lambda P: P)}
        G0 = sc.grid.reshape(sc.grid_shape + (2,)); gxs, gys = G0[0, :, 0], G0[:, 0, 1]
        # grid part of evaluate's point set (samples first, then the grid)
        o = len(sc.samp); n = len(sc.grid)
        for base, R in variants:
            allD = D.val
            gD = allD[o:o + n]
            if base in ('B', 'BI') and maps['B'].key is None:
                rb = sc.evaluate(maps['B'], label='B flow N=16')   # fills the memo on the same point set
                print(metrics.fmt(rb), flush=True)
            if base == 'BI' and 'BI' not in maps:
                # B, but blended to the identity around B's own folded cells (window 10 m, grown until none)
                gB = maps['B'].val[o:o + n]
                cB, hB = repair(sc, gB, sc.grid, 10.0)
                print('   B own folds per iteration', hB, flush=True)
                maps['BI'] = blended(maps['B'], maps['I'], cB)
            if base.startswith('S'):
                # D's displacement on the 4 m grid, Gaussian-smoothed (sigma in m), bilinear
                from scipy.ndimage import gaussian_filter
                from scipy.interpolate import RegularGridInterpolator
                sig = float(base[1:]) / (gxs[1] - gxs[0])
                dd = (gD - sc.grid).reshape(sc.grid_shape + (2,))
                ip = [RegularGridInterpolator((gys, gxs), gaussian_filter(dd[..., q], sig, mode='nearest'),
                                              bounds_error=False, fill_value=0.0) for q in (0, 1)]
                maps[base] = (lambda ip: lambda P: P + np.column_stack([ip[q](P[:, ::-1]) for q in (0, 1)]))(ip)
            M = maps[base]
            gM = M(sc.grid)
            cent, hist = repair(sc, gD, gM, R)
            lab = f'{dcfg.split()[0]}+rep {base} R{R:g}'
            r = sc.evaluate(blended(D, M, cent), label=lab)
            r['fold_hist'] = hist; r['n_centres'] = int(sum(len(c) for c, _ in cent))
            print(metrics.fmt(r), 'folds per iteration', hist, flush=True); out.append(r)
    json.dump(out, open(OUT + f'/results_repair_{int(time.time())}.json', 'w'))
