"""Plot the warped 4 m grid around a point: /usr/bin/python3 plot_d.py route config x y [half]  (x, y relative to the frame corner)"""
from paths import LIBRARY, OUT, SHARED  # noqa: F401
import sys, numpy as np, metrics, dflow
import matplotlib; matplotlib.use('Agg'); import matplotlib.pyplot as plt
from run_a import ROUTES
from run_d import cfgs
rn = sys.argv[1]; city = dict((r, c) for c, r in ROUTES)[rn]
sc = metrics.Scene(city, rn, with_buildings=False)
m = dflow.FlowModel(sc.frame, sc.routes, **cfgs[sys.argv[2]])
fr = sc.frame; x0, y0 = float(sys.argv[3]) + fr[0], float(sys.argv[4]) + fr[1]; H = float(sys.argv[5]) if len(sys.argv) > 5 else 60
gx = np.arange(x0 - H, x0 + H, 4.0); gy = np.arange(y0 - H, y0 + H, 4.0)
GX, GY = np.meshgrid(gx, gy); P = np.column_stack([GX.ravel(), GY.ravel()])
W = m.warp(P).reshape(GX.shape + (2,))
fig, ax = plt.subplots(1, 2, figsize=(16, 8))
for a, G in ((ax[0], np.dstack([GX, GY])), (ax[1], W)):
    for i in range(G.shape[0]): a.plot(G[i, :, 0], G[i, :, 1], 'k-', lw=0.3)
    for j in range(G.shape[1]): a.plot(G[:, j, 0], G[:, j, 1], 'k-', lw=0.3)
    for r in sc.routes: a.plot(*r.T, 'b-', lw=1.5)
    a.set_xlim(x0 - H, x0 + H); a.set_ylim(y0 - H, y0 + H); a.set_aspect('equal')
def area(a, b, c): return (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0])
f = (area(W[:-1, :-1], W[:-1, 1:], W[1:, 1:]) <= 0) | (area(W[:-1, :-1], W[1:, 1:], W[1:, :-1]) <= 0)
iy, ix = np.nonzero(f); ax[0].plot(GX[iy, ix] + 2, GY[iy, ix] + 2, 'r.', ms=6)
fig.savefig(OUT + '/plot_d.png', dpi=70); print('folds in window', f.sum())
