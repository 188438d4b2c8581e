from paths import LIBRARY, OUT, SHARED  # noqa: F401
import sys, time, json, numpy as np
import metrics, levelset, flc
from run_a import ROUTES
cfgs = {
 'C levelset frame F200': dict(F=200.),
 'C levelset frame F400': dict(F=400.),
 'C levelset compact': dict(F=200., fade='compact'),
 'C levelset noridge': dict(F=200., ridge=False),
 'C levelset F100 noroom': dict(F=100., room=None),
 'C levelset F100': dict(F=100.),
 'C levelset F100 room1.0-1.4': dict(F=100., room=(1.0, 1.4)),
}
if __name__ == '__main__':
    sel = sys.argv[1].split(',') if len(sys.argv) > 1 else list(cfgs)
    rsel = sys.argv[2].split(',') if len(sys.argv) > 2 else [r for c, r in ROUTES]
    out = []
    for city, rn in ROUTES:
        if rn not in rsel: continue
        sc = metrics.Scene(city, rn)
        for name in sel:
            t = time.time(); m = levelset.LevelSetModel(sc.frame, sc.routes, **cfgs[name]); tb = time.time() - t
            r = sc.evaluate(m.warp, label=name); r['build_s'] = tb
            print(metrics.fmt(r), flush=True); out.append(r)
    json.dump(out, open(OUT + f'/results_c_{int(time.time())}.json', 'w'))
