"""Fold repair driven by a finer grid (step h, default 2 m, offset h/2 against the metric's 4 m grid):
folded cells are detected on the h grid, and the fold-free map S is D's displacement sampled on the h grid,
Gaussian-smoothed (sigma in m) and interpolated bilinearly.  Otherwise as repair.py (window smoothstep,
r_in = 3 m, radius R * 1.5^iteration).  Reports the metric (4 m grid) and the folds on the h grid.
/usr/bin/python3 repair_fine.py [routes] [sigma:R,...] [h] [both]  (both: detect on the h grid and the 4 m grid)"""
from paths import LIBRARY, OUT, SHARED  # noqa: F401
import sys, time, json
import numpy as np
from scipy.ndimage import gaussian_filter
from scipy.interpolate import RegularGridInterpolator
import metrics, dflow, repair
from run_a import ROUTES
from run_d import cfgs


class Grid:
    def __init__(self, pts, shape):
        self.grid, self.grid_shape = pts, shape


if __name__ == '__main__':
    rsel = sys.argv[1].split(',') if len(sys.argv) > 1 and sys.argv[1] else [r for c, r in ROUTES]
    variants = [tuple(float(a) for a in v.split(':')) for v in (sys.argv[2] if len(sys.argv) > 2 else '3:6').split(',')]
    h = float(sys.argv[3]) if len(sys.argv) > 3 else 2.0
    both = len(sys.argv) > 4 and sys.argv[4] == 'both'
    out = []
    for city, rn in ROUTES:
        if rn not in rsel:
            continue
        sc = metrics.Scene(city, rn)
        m = dflow.FlowModel(sc.frame, sc.routes, **cfgs['D4 blockage 0.3-0.6 B3'])
        D = repair.Memo(m.warp)
        r = sc.evaluate(D, label='D4 blockage 0.3-0.6 B3'); print(metrics.fmt(r), flush=True)
        fr = sc.frame
        fx = np.arange(fr[0] + h / 2, fr[2], h); fy = np.arange(fr[1] + h / 2, fr[3], h)
        GX, GY = np.meshgrid(fx, fy); F = np.column_stack([GX.ravel(), GY.ravel()])
        c = np.sqrt(np.maximum(m.spl.ev(F[:, 0], F[:, 1]), 0))
        near = c < m.Fmax + 3 * m.T + 5
        t = time.time(); WD = F.copy(); WD[near] = m.warp(F[near]); tf = time.time() - t
        g = Grid(F, GX.shape)
        n0 = len(repair.folded(g, WD))
        dd = (WD - F).reshape(GX.shape + (2,))
        for sig, R in variants:
            ip = [RegularGridInterpolator((fy, fx), gaussian_filter(dd[..., q], sig / h, mode='nearest'),
                                          bounds_error=False, fill_value=0.0) for q in (0, 1)]
            S = (lambda ip: lambda P: P + np.column_stack([ip[q](P[:, ::-1]) for q in (0, 1)]))(ip)
            if not both:
                cent, hist = repair.repair(g, WD, S(F), R)
            else:   # folds detected on the h grid and on the metric's 4 m grid together
                gD4 = D.val[len(sc.samp):len(sc.samp) + len(sc.grid)]; gS4 = S(sc.grid); gSF = S(F)
                cent, hist = [], []
                C = np.concatenate([repair.folded(g, WD), repair.folded(sc, gD4)])
                hist.append(len(C))
                for it in range(8):
                    if not len(C):
                        break
                    cent.append((C, R * 1.5 ** it))
                    kf = repair.window(F, cent)[:, None]; k4 = repair.window(sc.grid, cent)[:, None]
                    C = np.concatenate([repair.folded(g, F + (1 - kf) * (WD - F) + kf * (gSF - F)),
                                        repair.folded(sc, sc.grid + (1 - k4) * (gD4 - sc.grid) + k4 * (gS4 - sc.grid))])
                    hist.append(len(C))
            r = sc.evaluate(repair.blended(D, S, cent), label=f'D4+rep{h:g}m{"+4m" if both else ""} S{sig:g} R{R:g}')
            r['fold_hist_fine'] = hist
            print(metrics.fmt(r), f'folds on the {h:g} m grid per iteration', hist, f'(D4 on it: {n0}, warp {tf:.0f}s, {len(F)} pts)', flush=True)
            out.append(r)
    json.dump(out, open(OUT + f'/results_repair_fine_{int(time.time())}.json', 'w'))
