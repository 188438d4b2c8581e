from paths import LIBRARY, OUT, SHARED  # noqa: F401
import numpy as np, metrics, levelset
sc = metrics.Scene('munich','munich_gaertnerplatz', with_buildings=False)
m = levelset.LevelSetModel(sc.frame, sc.routes, F=100.)
G = sc.grid
dg = metrics.dist_to_polylines(G, sc.routes)
sel = dg < 130
W = G.copy(); W[sel] = m.warp(G[sel])
Gr = W.reshape(sc.grid_shape+(2,))
def area(a,b,c): return (b[...,0]-a[...,0])*(c[...,1]-a[...,1])-(b[...,1]-a[...,1])*(c[...,0]-a[...,0])
f = (area(Gr[:-1,:-1],Gr[:-1,1:],Gr[1:,1:])<=0)|(area(Gr[:-1,:-1],Gr[1:,1:],Gr[1:,:-1])<=0)
iy, ix = np.nonzero(f)
C = sc.grid.reshape(sc.grid_shape+(2,))[iy, ix]+2
C = C[metrics.dist_to_polylines(C, sc.routes) < 100]
d = metrics.dist_to_polylines(C, sc.routes)
c = m.field(C[:,0],C[:,1]); Fp = m.fadelen(C[:,0],C[:,1],c)
gx,gy = m.grad(C[:,0],C[:,1])
print('folds', f.sum())
print('d_true pct', np.percentile(d,[0,25,50,75,100]).round(1))
print('F_P pct', np.percentile(Fp,[0,25,50,75,100]).round(1))
print('|g| pct', np.percentile(np.hypot(gx,gy),[0,25,50,75,100]).round(2))
print('c/F_P', np.percentile(c/Fp,[0,25,50,75,100]).round(2))
import matplotlib; matplotlib.use('Agg'); import matplotlib.pyplot as plt
fig,ax=plt.subplots(figsize=(9,8))
for a in sc.d['streets']: ax.plot(*a.T,'-',color='0.8',lw=0.5)
for r in sc.routes: ax.plot(*r.T,'b-',lw=1)
ax.plot(*C.T,'r.',ms=3); ax.set_aspect('equal'); ax.set_xlim(sc.frame[0],sc.frame[2]); ax.set_ylim(sc.frame[1],sc.frame[3])
fig.savefig(OUT + '/folds_gp.png',dpi=80)
