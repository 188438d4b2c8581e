"""Load OSM extracts into a metric working CRS (read-only sources), cache as pickle in the output folder's cache/."""
from paths import LIBRARY, OUT, SHARED  # noqa: F401
import os, pickle, re
import numpy as np
from osgeo import gdal, ogr, osr
gdal.UseExceptions()

CITIES = {
    'munich': dict(path=SHARED + '/munich_altstadt/munchen.osm.pbf', epsg=25832,
                   bbox=(11.5656571, 48.1314385, 11.5861277, 48.143394)),
    'helsinki': dict(path=SHARED + '/helsinki_centre/Helsinki.osm.pbf', epsg=3067, bbox=None),
    # the old town of Krems an der Donau (the extract's JOSM bounds are
    # 5.3 x 3 km of town, shore and vineyards)
    'krems': dict(path='/vsigzip/' + SHARED + '/krems_altstadt/krems.osm.gz', epsg=25833,
                  bbox=(15.5950, 48.4050, 15.6200, 48.4170)),
}
CACHE = OUT + '/cache'
BAD = re.compile(r'"tunnel"=>"(yes|building_passage|culvert)"|"indoor"=>|"level"=>"-|"layer"=>"-|"location"=>"underground"')


def _tr(epsg):
    s = osr.SpatialReference(); s.ImportFromEPSG(4326); s.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    t = osr.SpatialReference(); t.ImportFromEPSG(epsg); t.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    return osr.CoordinateTransformation(s, t), osr.CoordinateTransformation(t, s)


def load(city):
    os.makedirs(CACHE, exist_ok=True)
    cp = f'{CACHE}/{city}.pkl'
    if os.path.exists(cp):
        return pickle.load(open(cp, 'rb'))
    c = CITIES[city]
    fwd, inv = _tr(c['epsg'])
    gdal.SetConfigOption('OGR_INTERLEAVED_READING', 'YES')
    ds = gdal.OpenEx(c['path'])
    bbox = c['bbox']
    if bbox is None:
        lyr = ds.GetLayerByName('points')
        e = lyr.GetExtent()  # minx, maxx, miny, maxy
        bbox = (e[0], e[2], e[1], e[3])
    # metric frame: bbox of the transformed lon/lat rectangle corners (densified)
    lo = np.linspace(bbox[0], bbox[2], 50); la = np.linspace(bbox[1], bbox[3], 50)
    pts = [(x, bbox[1]) for x in lo] + [(x, bbox[3]) for x in lo] + [(bbox[0], y) for y in la] + [(bbox[2], y) for y in la]
    xy = np.array([fwd.TransformPoint(x, y)[:2] for x, y in pts])
    frame = (xy[:, 0].min(), xy[:, 1].min(), xy[:, 0].max(), xy[:, 1].max())  # envelope in the metric CRS
    ring = ogr.Geometry(ogr.wkbLinearRing)
    for x, y in [(frame[0], frame[1]), (frame[2], frame[1]), (frame[2], frame[3]), (frame[0], frame[3]), (frame[0], frame[1])]:
        ring.AddPoint_2D(x, y)
    fpoly = ogr.Geometry(ogr.wkbPolygon); fpoly.AddGeometry(ring)
    streets, sids, stags, buildings, pois, relations = [], [], [], [], [], []
    while True:
        f, l = ds.GetNextFeature()
        if f is None:
            break
        ln = l.GetName()
        g = f.GetGeometryRef()
        if g is None:
            continue
        if ln == 'lines':
            hw = f.GetField('highway')
            ot = f.GetField('other_tags') or ''
            if not hw or BAD.search(ot) or hw in ('elevator', 'proposed', 'construction', 'platform', 'corridor'):
                continue
            g = g.Clone(); g.Transform(fwd)
            a = np.array(g.GetPoints())[:, :2]
            if not (a[:, 0].max() >= frame[0] and a[:, 0].min() <= frame[2] and a[:, 1].max() >= frame[1] and a[:, 1].min() <= frame[3]):
                continue
            streets.append(a); sids.append(f.GetField('osm_id')); stags.append((hw, f.GetField('name'), ot))
        elif ln == 'multipolygons':
            if not f.GetField('building'):
                continue
            g = g.Clone(); g.Transform(fwd)
            for i in range(g.GetGeometryCount()):
                poly = g.GetGeometryRef(i)
                r = poly.GetGeometryRef(0)
                a = np.array(r.GetPoints())[:, :2]
                if a[:, 0].min() > frame[0] and a[:, 0].max() < frame[2] and a[:, 1].min() > frame[1] and a[:, 1].max() < frame[3]:
                    buildings.append(a)
        elif ln == 'points':
            ot = f.GetField('other_tags') or ''
            if f.GetField('name') or 'amenity' in ot or 'shop' in ot or 'tourism' in ot:
                g = g.Clone(); g.Transform(fwd)
                pois.append((g.GetX(), g.GetY()))
        elif ln == 'multilinestrings':
            nm = f.GetField('name') or ''
            ot = f.GetField('other_tags') or ''
            if 'hiking' in ot or 'foot' in ot or 'Traumpfad' in nm:
                g = g.Clone(); g.Transform(fwd)
                parts = [np.array(g.GetGeometryRef(i).GetPoints())[:, :2] for i in range(g.GetGeometryCount())]
                relations.append((nm, ot, parts))
    out = dict(frame=frame, streets=streets, sids=sids, stags=stags, buildings=buildings,
               pois=np.array(pois).reshape(-1, 2), relations=relations, epsg=c['epsg'])
    pickle.dump(out, open(cp, 'wb'))
    return out


if __name__ == '__main__':
    for c in CITIES:
        d = load(c)
        fr = d['frame']
        print(c, 'frame', [round(v, 1) for v in fr], 'size', round(fr[2] - fr[0]), round(fr[3] - fr[1]),
              'streets', len(d['streets']), 'buildings', len(d['buildings']), 'pois', len(d['pois']),
              'relations', [(r[0], len(r[2])) for r in d['relations']])
