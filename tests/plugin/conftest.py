"""Real QGIS 3.22, headless, for the plugin's tests (Debian's python3)."""
import os
import subprocess
import sys

import pytest

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import ogr_features  # noqa: E402

ROOT = os.environ.get("FOCUSLINE_SOURCE_DIR",
                      os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
BINARY = os.environ.get("FOCUSLINE_OGRFOCUSLINE",
                        os.path.join(ROOT, "build", "apps", "ogrfocusline"))
LIBRARY = os.environ.get("FOCUSLINE_LIBRARY",
                         os.path.join(ROOT, "build", "src", "libfocusline.so"))
TOWN = os.path.join(ROOT, "testdata", "town.gpkg")
SHARED = os.environ.get("FOCUSLINE_SHARED_DATA",
                        os.path.join(os.path.dirname(ROOT), "shared", "data"))
MUNICH = os.path.join(SHARED, "munich_altstadt", "munchen.osm.pbf")
TRAUMPFAD = "name = 'Traumpfad München-Venedig'"



def pytest_collection_modifyitems(config, items):
    """The sanitized library cannot be loaded into QGIS's Python."""
    if os.environ.get("FOCUSLINE_SANITIZED"):
        skip = pytest.mark.skip(reason="libfocusline is built with sanitizers")
        for item in items:
            item.add_marker(skip)


os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
os.environ["FOCUSLINE_LIBRARY"] = LIBRARY
sys.path.append("/usr/share/qgis/python/plugins")
sys.path.insert(0, os.path.join(ROOT, "plugin"))


@pytest.fixture(scope="session")
def qgis_app():
    from qgis.testing import start_app
    app = start_app()
    from processing.core.Processing import Processing
    Processing.initialize()
    from qgis.core import QgsApplication
    from focusline.provider import FocusLineProvider
    provider = FocusLineProvider()
    QgsApplication.processingRegistry().addProvider(provider)
    yield app
    # release Python's references to QGIS objects (e.g. in the tracebacks
    # that pytest.raises kept) while QGIS still runs, not after exitQgis
    import gc
    gc.collect()


@pytest.fixture
def town_layer(qgis_app):
    """Makes layers of the demo town. They belong to the project (C++), which
    deletes them after the test: Python must not delete a QGIS layer at
    interpreter exit, after QGIS has gone."""
    from qgis.core import QgsProject, QgsVectorLayer

    def make(name):
        layer = QgsVectorLayer("%s|layername=%s" % (TOWN, name), name, "ogr")
        assert layer.isValid(), name
        QgsProject.instance().addMapLayer(layer, False)
        return layer
    yield make
    QgsProject.instance().removeAllMapLayers()


def ogrfocusline(*args):
    """Runs the utility; returns (code, stderr)."""
    p = subprocess.run([BINARY] + [str(a) for a in args], capture_output=True, text=True,
                       timeout=300)
    return p.returncode, p.stderr


features = ogr_features.features


def assert_same_layer(path_a, layer_a, path_b, layer_b, tol=1e-9):
    a = features(path_a, layer_a)
    b = features(path_b, layer_b)
    assert len(a) == len(b) and len(a) > 0
    worst = 0.0
    for fid, (attrs, pts) in a.items():
        other_attrs, other_pts = b[fid]
        assert attrs == other_attrs, fid
        assert len(pts) == len(other_pts), fid
        for p, q in zip(pts, other_pts):
            worst = max(worst, abs(p[0] - q[0]), abs(p[1] - q[1]))
    assert worst <= tol, "coordinates differ by %g" % worst
    return len(a)
