"""Where does a warp fold?  /usr/bin/python3 diag_d.py route config  (configs of run_d)"""
from paths import LIBRARY, OUT, SHARED  # noqa: F401
import sys, numpy as np, metrics, dflow
from run_a import ROUTES
from run_d import cfgs
rn = sys.argv[1]; city = dict((r, c) for c, r in ROUTES)[rn]
sc = metrics.Scene(city, rn, with_buildings=False)
m = dflow.FlowModel(sc.frame, sc.routes, **cfgs[sys.argv[2]])
G = sc.grid
dg = metrics.dist_to_polylines(G, sc.routes)
sel = dg < m.Fmax + 40
W = G.copy(); W[sel] = m.warp(G[sel])
Gr = W.reshape(sc.grid_shape + (2,))
def area(a, b, c): return (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0])
f = (area(Gr[:-1, :-1], Gr[:-1, 1:], Gr[1:, 1:]) <= 0) | (area(Gr[:-1, :-1], Gr[1:, 1:], Gr[1:, :-1]) <= 0)
iy, ix = np.nonzero(f)
C = sc.grid.reshape(sc.grid_shape + (2,))[iy, ix] + 2
d = metrics.dist_to_polylines(C, sc.routes)
c = np.sqrt(m.spl.ev(C[:, 0], C[:, 1])); qx = m.spl.ev(C[:, 0], C[:, 1], dx=1); qy = m.spl.ev(C[:, 0], C[:, 1], dy=1)
g = np.hypot(qx, qy) / (2 * c)
fr = sc.frame; b = np.minimum.reduce([C[:, 0] - fr[0], fr[2] - C[:, 0], C[:, 1] - fr[1], fr[3] - C[:, 1]])
print('folds', f.sum())
np.set_printoptions(linewidth=200, suppress=True, precision=1)
print(np.column_stack([C - [fr[0], fr[1]], d, c, g, b])[:60])
