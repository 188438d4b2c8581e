"""Plot the traced cap ell(X) of dflow around a point: /usr/bin/python3 plot_ell.py route config x y [half]"""
from paths import LIBRARY, OUT, SHARED  # noqa: F401
import sys, numpy as np, metrics, dflow
import matplotlib; matplotlib.use('Agg'); import matplotlib.pyplot as plt
from run_a import ROUTES
from run_d import cfgs
rn = sys.argv[1]; city = dict((r, c) for c, r in ROUTES)[rn]
sc = metrics.Scene(city, rn, with_buildings=False)
m = dflow.FlowModel(sc.frame, sc.routes, **cfgs[sys.argv[2]])
fr = sc.frame; x0, y0 = float(sys.argv[3]) + fr[0], float(sys.argv[4]) + fr[1]; H = float(sys.argv[5]) if len(sys.argv) > 5 else 60
gx = np.arange(x0 - H, x0 + H, 1.0); gy = np.arange(y0 - H, y0 + H, 1.0)
GX, GY = np.meshgrid(gx, gy); P = np.column_stack([GX.ravel(), GY.ravel()])
E = m.ell(P).reshape(GX.shape); C = np.sqrt(m.spl.ev(P[:, 0], P[:, 1])).reshape(GX.shape)
fig, ax = plt.subplots(figsize=(9, 8))
im = ax.pcolormesh(GX, GY, E, vmin=0, vmax=m.Fmax, shading='auto'); fig.colorbar(im)
ax.contour(GX, GY, C, levels=np.arange(2, 60, 4), colors='w', linewidths=0.4)
for r in sc.routes: ax.plot(*r.T, 'r-', lw=1.5)
ax.set_xlim(x0 - H, x0 + H); ax.set_ylim(y0 - H, y0 + H); ax.set_aspect('equal')
fig.savefig(OUT + '/plot_ell.png', dpi=70)
