from paths import LIBRARY, OUT, SHARED  # noqa: F401
import sys, time, json, numpy as np
import metrics, flc
from run_a import ROUTES
def flow(m, N):
    def w(P):
        P = P.copy()
        for k in range(N):
            P = P + (m.warp(P) - P) / N
        return P
    return w
if __name__ == '__main__':
    out=[]
    for city, rn in ROUTES:
        sc = metrics.Scene(city, rn)
        m = flc.PaperModel(sc.frame, sc.routes)
        for N in (8, 32):
            r = sc.evaluate(flow(m, N), label=f'B flow N={N}'); print(metrics.fmt(r), flush=True); out.append(r)
    json.dump(out, open(OUT + '/results_b.json','w'))
