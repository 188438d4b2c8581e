"""Derive walking routes from the OSM street graph (own Dijkstra via scipy csgraph) and write GeoJSON
(in the working CRS, with the EPSG code as a 'crs' member) to the output folder's routes/."""
from paths import LIBRARY, OUT, SHARED  # noqa: F401
import json, sys
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra
import data

WALK = {'footway', 'residential', 'pedestrian', 'secondary', 'service', 'steps', 'path', 'tertiary', 'living_street',
        'unclassified', 'primary', 'cycleway', 'trail', 'secondary_link', 'tertiary_link'}


def graph(d):
    key = {}
    xy = []
    rows, cols, w = [], [], []
    fr = d['frame']
    for a, t in zip(d['streets'], d['stags']):
        if t[0] not in WALK:
            continue
        ids = []
        for p in a:
            k = (p[0], p[1])
            if k not in key:
                key[k] = len(xy); xy.append(p)
            ids.append(key[k])
        for i, j in zip(ids[:-1], ids[1:]):
            if i != j:
                L = np.hypot(*(xy[i] - xy[j]))
                rows += [i, j]; cols += [j, i]; w += [L, L]
    xy = np.array(xy)
    n = len(xy)
    G = coo_matrix((w, (rows, cols)), shape=(n, n)).tocsr()
    inside = (xy[:, 0] > fr[0] + 60) & (xy[:, 0] < fr[2] - 60) & (xy[:, 1] > fr[1] + 60) & (xy[:, 1] < fr[3] - 60)
    return xy, G, inside


def path(G, pred, s, t):
    out = [t]
    while out[-1] != s:
        p = pred[out[-1]]
        if p < 0:
            return None
        out.append(p)
    return out[::-1]


def chain(G, wps):
    ids = []
    for a, b in zip(wps[:-1], wps[1:]):
        dist, pred = dijkstra(G, indices=a, return_predecessors=True)
        p = path(G, pred, a, b)
        if p is None:
            return None
        ids += p if not ids else p[1:]
    return ids


def stats(P):
    seg = np.diff(P, axis=0)
    L = np.hypot(seg[:, 0], seg[:, 1])
    ang = np.degrees(np.arctan2(seg[:, 1], seg[:, 0]))
    turn = np.abs((np.diff(ang) + 180) % 360 - 180)
    # parallel legs: pairs of segments >= 150 m apart along the route, < 70 m apart, nearly (anti)parallel
    cum = np.concatenate([[0], np.cumsum(L)])
    mid = (P[:-1] + P[1:]) / 2
    D = np.hypot(*(mid[:, None, :] - mid[None, :, :]).transpose(2, 0, 1))
    along = np.abs(cum[:-1, None] - cum[None, :-1])
    cosang = np.abs(np.cos(np.radians(ang[:, None] - ang[None, :])))
    par = (D < 70) & (along > 150) & (cosang > 0.95)
    return dict(n=len(seg), length=cum[-1], sharp=int((turn > 60).sum()), uturnish=int((turn > 120).sum()),
                par=int(par.sum() // 2), selfhit=bool(len(set(map(tuple, P))) < len(P)))


def search(city, n_try=3000, seed=1, want=4, must_near=None, nwp=(3, 4, 5)):
    d = data.load(city)
    xy, G, inside = graph(d)
    cand = np.nonzero(inside)[0]
    rng = np.random.default_rng(seed)
    found = []
    for it in range(n_try):
        k = rng.choice(nwp)
        wps = list(rng.choice(cand, k))
        if must_near is not None:
            dd = np.hypot(*(xy[cand] - must_near).T)
            wps[1] = cand[np.argmin(dd + rng.uniform(0, 15, len(dd)))]
        ids = chain(G, wps)
        if ids is None or len(set(ids)) < len(ids):
            continue
        P = xy[ids]
        s = stats(P)
        if not (60 <= s['n'] <= 100) or s['sharp'] < 4 or s['length'] < 700:
            continue
        score = s["sharp"] + 3 * min(s["par"], 8) + 2 * s["uturnish"] + (20 if s["par"] > 0 else 0)
        found.append((score, s, [int(w) for w in wps], P))
    found.sort(key=lambda f: -f[0])
    return found[:want], d


def write(name, P, epsg, props):
    gj = dict(type='FeatureCollection', crs=dict(type='name', properties=dict(name=f'urn:ogc:def:crs:EPSG::{epsg}')),
              features=[dict(type='Feature', properties=props, geometry=dict(type='LineString', coordinates=P.tolist()))])
    json.dump(gj, open(OUT + f'/routes/{name}.geojson', 'w'))


def traumpfad():
    d = data.load('munich')
    fr = d['frame']
    parts = [p for nm, ot, ps in d['relations'] if 'Traumpfad' in nm for p in ps]
    # chain parts end to end (they are ordered and share end points)
    pts = []
    for p in parts:
        inside = (p[:, 0] > fr[0]) & (p[:, 0] < fr[2]) & (p[:, 1] > fr[1]) & (p[:, 1] < fr[3])
        if not inside.any():
            continue
        q = p if not pts or np.allclose(pts[-1], p[0]) else p[::-1]
        if pts and not np.allclose(pts[-1], q[0]):
            # orientation fix for first part
            if np.allclose(pts[0], q[0]) or np.allclose(pts[0], q[-1]):
                pts = pts[::-1]
                q = q if np.allclose(pts[-1], q[0]) else q[::-1]
        pts += list(q if not pts else q[1:])
    P = np.array(pts)
    inside = (P[:, 0] > fr[0] + 1) & (P[:, 0] < fr[2] - 1) & (P[:, 1] > fr[1] + 1) & (P[:, 1] < fr[3] - 1)
    P = P[inside]
    keep = np.concatenate([[True], np.hypot(*np.diff(P, axis=0).T) > 1e-9])
    return P[keep]


# more routes for a wider look (`routes.py 600 more`): one per seed, named
# <city>_<seed>
MORE = (('munich', (21, 23, 29, 31)), ('helsinki', (37, 41, 43)), ('krems', (47, 53, 59)))


def more(n_try):
    for city, seeds in MORE:
        for sd in seeds:
            f, dd = search(city, n_try=n_try, seed=sd, want=1)
            if f:
                sc, s, wps, P = f[0]
                write(f'{city}_{sd}', P, dd['epsg'], dict(name=f'{city}_{sd}', waypoints=wps))
                print(city, sd, s)


if __name__ == '__main__' and sys.argv[2:3] == ['more']:
    more(int(sys.argv[1]))
elif __name__ == '__main__':
    P = traumpfad()
    print('traumpfad', stats(P))
    write('munich_traumpfad', P, 25832, dict(name='Traumpfad Muenchen-Venedig (part inside frame)', source='OSM relation'))
    d = data.load('munich')
    # Gaertnerplatz roundabout centre
    rb = [a for a, t in zip(d['streets'], d['stags']) if '"junction"=>"roundabout"' in t[2]]
    gp = np.concatenate(rb).mean(axis=0)
    print('gaertnerplatz', gp)
    for city, seed, near, nm in [('munich', 3, gp, 'munich_gaertnerplatz'), ('munich', 5, None, 'munich_loop'),
                                 ('helsinki', 7, None, 'helsinki_a'), ('helsinki', 11, None, 'helsinki_b'),
                                 ('krems', 13, None, 'krems_a'), ('krems', 17, None, 'krems_b')]:
        f, dd = search(city, n_try=int(sys.argv[1]) if len(sys.argv) > 1 else 1500, seed=seed, must_near=near)
        for sc, s, wps, P in f[:3]:
            print(city, nm, sc, s, wps)
        if f:
            sc, s, wps, P = f[0]
            write(nm, P, dd['epsg'], dict(name=nm, waypoints=wps, **{k: (float(v) if not isinstance(v, bool) else v) for k, v in s.items()}))
