import numpy as np, time, metrics, levelset
sc = metrics.Scene('munich','munich_gaertnerplatz')
m = levelset.LevelSetModel(sc.frame, sc.routes)
print('F', m.F, 'n seg', len(m.A), 'vertex terms', (m.cv>0).sum(), m.cv.max())
band = (sc.d0 > 4) & (sc.d0 < 30)
P = sc.samp[band]
t=time.time(); ds = m.field(P[:,0], P[:,1]); print('field time', time.time()-t, len(P))
k = ds/sc.d0[band]
for a,b in [(4,6),(6,10),(10,20),(20,30)]:
    s=(sc.d0[band]>=a)&(sc.d0[band]<b); print(a,b,'kappa min/5%/median/95%/max', np.percentile(k[s],[0,5,50,95,100]).round(3))
# straight line check
L = levelset.LevelSetModel((-1000,-1000,1000,1000),[np.array([[-500,0],[500,0.]])])
print(L.field(np.array([0,0,0.]),np.array([1,4,20.])), L.field(np.array([510., 504]), np.array([0, 0.])), L.field(np.array([500.]), np.array([4.])))
