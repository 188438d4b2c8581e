"""Reading OGR layers for comparisons, shared by the plugin and driver
tests (osgeo, Debian's python3)."""


def features(path, layer_name):
    """{fid: (attributes dict, list of (x, y) of every vertex)} of a layer."""
    from osgeo import gdal
    ds = gdal.OpenEx(str(path), gdal.OF_VECTOR)
    assert ds is not None, path
    layer = ds.GetLayerByName(layer_name)
    assert layer is not None, (path, layer_name)
    out = {}
    for f in layer:
        g = f.GetGeometryRef()
        pts = []
        if g is not None:
            stack = [g]
            while stack:
                h = stack.pop(0)
                if h.GetGeometryCount():
                    stack[:0] = [h.GetGeometryRef(i) for i in range(h.GetGeometryCount())]
                else:
                    pts += h.GetPoints() or []
        out[f.GetFID()] = ({k: f.GetField(k) for k in f.keys()}, pts)
    return out


def town_with_island(town, path):
    """A copy of the demo town at path with a fountain (a POI) on Station
    Circle's island, 6 m south of its centre (500700, 5800500), so that the
    roundabout is enlarged. Returns path."""
    from osgeo import gdal, ogr
    gdal.VectorTranslate(str(path), str(town), format="GPKG")
    ds = ogr.Open(str(path), 1)
    layer = ds.GetLayerByName("pois")
    f = ogr.Feature(layer.GetLayerDefn())
    f.SetField("name", "Station Circle Fountain")
    f.SetGeometry(ogr.CreateGeometryFromWkt("POINT (500700 5800494)"))
    assert layer.CreateFeature(f) == 0
    fid = f.GetFID()
    ds = None
    return fid
