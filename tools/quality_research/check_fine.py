"""Does the repaired map (D4 + S repair, found on the 4 m grid) fold on a finer grid?  Counts folded cells of a
2 m grid offset by 1 m (within 130 m of the route) for D4 and for D4 + repair S<sigma> R<R>.
/usr/bin/python3 check_fine.py route sigma R"""
from paths import LIBRARY, OUT, SHARED  # noqa: F401
import sys, numpy as np
import metrics, dflow, repair
from run_a import ROUTES
from run_d import cfgs
from scipy.ndimage import gaussian_filter
from scipy.interpolate import RegularGridInterpolator
rn = sys.argv[1]; sig_m, R = float(sys.argv[2]), float(sys.argv[3])
city = dict((r, c) for c, r in ROUTES)[rn]
sc = metrics.Scene(city, rn, with_buildings=False)
m = dflow.FlowModel(sc.frame, sc.routes, **cfgs['D4 blockage 0.3-0.6 B3'])
gD = m.warp(sc.grid)
G0 = sc.grid.reshape(sc.grid_shape + (2,)); gxs, gys = G0[0, :, 0], G0[:, 0, 1]
dd = (gD - sc.grid).reshape(sc.grid_shape + (2,))
ip = [RegularGridInterpolator((gys, gxs), gaussian_filter(dd[..., q], sig_m / (gxs[1] - gxs[0]), mode='nearest'),
                              bounds_error=False, fill_value=0.0) for q in (0, 1)]
S = lambda P: P + np.column_stack([ip[q](P[:, ::-1]) for q in (0, 1)])
cent, hist = repair.repair(sc, gD, S(sc.grid), R)
fr = sc.frame
fx = np.arange(fr[0] + 1, fr[2] - 1, 2.0); fy = np.arange(fr[1] + 1, fr[3] - 1, 2.0)
GX, GY = np.meshgrid(fx, fy); F = np.column_stack([GX.ravel(), GY.ravel()])
near = metrics.dist_to_polylines(F, sc.routes) < 130
def nfold(W):
    Gr = W.reshape(GX.shape + (2,))
    def area(a, b, c): return (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0])
    return int(((area(Gr[:-1, :-1], Gr[:-1, 1:], Gr[1:, 1:]) <= 0) | (area(Gr[:-1, :-1], Gr[1:, 1:], Gr[1:, :-1]) <= 0)).sum())
WD = F.copy(); WD[near] = m.warp(F[near])
k = repair.window(F, cent)[:, None]
WS = S(F)
WB = F + (1 - k) * (WD - F) + k * (WS - F)
print(rn, f'2 m grid: D4 folds {nfold(WD)}, D4+rep S{sig_m:g} R{R:g} folds {nfold(WB)} (4 m grid history {hist})', flush=True)
