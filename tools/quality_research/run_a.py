import sys, time, pickle, numpy as np
import metrics, flc
ROUTES = [('munich','munich_traumpfad'),('munich','munich_gaertnerplatz'),('munich','munich_loop'),('helsinki','helsinki_a'),('helsinki','helsinki_b')]
if __name__ == '__main__':
    for city, rn in ROUTES:
        t=time.time(); sc = metrics.Scene(city, rn); ts=time.time()-t
        m = flc.PaperModel(sc.frame, sc.routes)
        r = sc.evaluate(m.warp, label='A paper')
        print(metrics.fmt(r), f'(scene {ts:.1f}s, {len(sc.samp)} samples)', flush=True)
