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
