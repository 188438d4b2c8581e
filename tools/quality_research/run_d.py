"""Candidate D (dflow.FlowModel) over all routes (the best, D4, first):
/usr/bin/python3 run_d.py [config,config,...] [route,route,...]"""
from paths import LIBRARY, OUT, SHARED  # noqa: F401
import sys, time, json
import metrics, dflow
from run_a import ROUTES
cfgs = {
    'D4 blockage 0.35-0.7 B2': dict(F=100., N=16, room=(1.0, 1.3), gmin=0.3, cap='blockage', block=(0.35, 0.7, 2.0), kappa=0.3),
    'D4 blockage 0.3-0.6 B3': dict(F=100., N=16, room=(1.0, 1.3), gmin=0.3, cap='blockage', block=(0.3, 0.6, 3.0), kappa=0.3),
    'D4 blockage 0.2-0.5 B5': dict(F=100., N=16, room=(1.0, 1.3), gmin=0.3, cap='blockage', block=(0.2, 0.5, 5.0), kappa=0.3),
    'D3 g0.3 k0.3': dict(F=100., N=16, room=(1.0, 1.3), gr=0.3, gmin=0.3, cap='trace', kappa=0.3),
    'D3 g0.5 k0.3': dict(F=100., N=16, room=(1.0, 1.3), gr=0.5, gmin=0.5, cap='trace', kappa=0.3),
    'D2 trace g0.3 room1-1.3 N48': dict(F=100., N=48, room=(1.0, 1.3), gr=0.3, gmin=0.3, cap='trace'),
    'D2 trace g0.2 room1-1.3': dict(F=100., N=16, room=(1.0, 1.3), gr=0.2, gmin=0.2, cap='trace'),
    'D2 trace g0.3 room1-1.3': dict(F=100., N=16, room=(1.0, 1.3), gr=0.3, gmin=0.3, cap='trace'),
    'D2 trace F100 N16 room1-1.3': dict(F=100., N=16, room=(1.0, 1.3), cap='trace'),
    'D2 trace F100 N16 room1.5-2.5': dict(F=100., N=16, room=(1.5, 2.5), cap='trace'),
    'D flow F100 N32': dict(F=100., N=32, cap='frame'),
    'D flow F100 N16': dict(F=100., N=16, cap='frame'),
    'D flow F100 N64': dict(F=100., N=64, cap='frame'),
    'D flow F100 N32 h1': dict(F=100., N=32, h=1.0, cap='frame'),
    'D flow F200 N32': dict(F=200., N=32, cap='frame'),
    'D flow F100 N32 noroom': dict(F=100., N=32, room=None, cap='frame'),
    'D flow F100 N32 room1-1.5': dict(F=100., N=32, room=(1.0, 1.5), cap='frame'),
}
if __name__ == '__main__':
    sel = sys.argv[1].split(',') if len(sys.argv) > 1 else list(cfgs)
    rsel = sys.argv[2].split(',') if len(sys.argv) > 2 else [r for c, r in ROUTES]
    out = []
    for city, rn in ROUTES:
        if rn not in rsel:
            continue
        sc = metrics.Scene(city, rn)
        for name in sel:
            t = time.time(); m = dflow.FlowModel(sc.frame, sc.routes, **cfgs[name]); tb = time.time() - t
            r = sc.evaluate(m.warp, label=name); r['build_s'] = tb
            print(metrics.fmt(r), f'build {tb:.1f}s', flush=True); out.append(r)
    json.dump(out, open(OUT + f'/results_d_{int(time.time())}.json', 'w'))
