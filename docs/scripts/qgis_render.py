#!/usr/bin/python3
"""Runs the plugin's "Warp map along route" on the demo town in QGIS
(headless) and renders the result with QGIS itself into a PNG, for
docs/qgis.rst.

    QT_QPA_PLATFORM=offscreen qgis_render.py <out.png> [<work dir>]

Needs libfocusline built (FOCUSLINE_LIBRARY, default build/src/libfocusline.so).
"""
import os
import sys
import tempfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
os.environ.setdefault("FOCUSLINE_LIBRARY", os.path.join(ROOT, "build", "src", "libfocusline.so"))
sys.path.append("/usr/share/qgis/python/plugins")
sys.path.insert(0, os.path.join(ROOT, "plugin"))

from qgis.testing import start_app  # noqa: E402

APP = start_app()

from qgis.PyQt.QtCore import QSize  # noqa: E402
from qgis.PyQt.QtGui import QColor  # noqa: E402
from qgis.core import (  # noqa: E402
    QgsApplication, QgsMapRendererParallelJob, QgsMapSettings, QgsProject,
    QgsRectangle, QgsVectorLayer)
from processing.core.Processing import Processing  # noqa: E402

Processing.initialize()
import processing  # noqa: E402
from focusline.provider import FocusLineProvider  # noqa: E402

STYLE = {
    "grid": ("line", "#9ecae1", 0.2),
    "buildings": ("fill", "#d9d9d9", 0.2),
    "streets": ("line", "#404040", 0.4),
    "route": ("line", "#d62728", 1.2),
    "route_parallel": ("line", "#ff7f0e", 1.2),
    "pois": ("marker", "#2ca02c", 1.6),
}


def style(layer, kind, color, size):
    symbol = layer.renderer().symbol()
    symbol.setColor(QColor(color))
    if kind == "line":
        symbol.setWidth(size)
    elif kind == "marker":
        symbol.setSize(size)
    else:
        symbol.symbolLayer(0).setStrokeColor(QColor("#969696"))


def main(argv):
    out_png = argv[1]
    work = argv[2] if len(argv) > 2 else tempfile.mkdtemp(prefix="focusline-render-")
    provider = FocusLineProvider()
    QgsApplication.processingRegistry().addProvider(provider)
    town = os.path.join(ROOT, "testdata", "town.gpkg")
    project = QgsProject.instance()
    inputs = []
    for name in ("streets", "pois", "buildings", "route_parallel"):
        layer = QgsVectorLayer("%s|layername=%s" % (town, name), name, "ogr")
        project.addMapLayer(layer, False)
        inputs.append(layer)
    route = QgsVectorLayer("%s|layername=route" % town, "route", "ogr")
    project.addMapLayer(route, False)
    warped = os.path.join(work, "town_warped.gpkg")
    processing.run("focusline:warpmap", {
        "INPUTS": inputs, "ROUTE": route, "WIDTH_OLD": 8, "WIDTH_NEW": 40, "UNITS": 1,
        "GRID": 50, "OUTPUT": warped})
    layers = []
    for name in ("pois", "route", "route_parallel", "streets", "buildings", "grid"):
        layer = QgsVectorLayer("%s|layername=%s" % (warped, name), name, "ogr")
        style(layer, *STYLE[name])
        project.addMapLayer(layer, False)
        layers.append(layer)
    settings = QgsMapSettings()
    settings.setLayers(layers)
    settings.setDestinationCrs(layers[0].crs())
    settings.setExtent(QgsRectangle(500050, 5800050, 501150, 5800950))
    settings.setOutputSize(QSize(1100, 900))
    settings.setBackgroundColor(QColor("white"))
    job = QgsMapRendererParallelJob(settings)
    job.start()
    job.waitForFinished()
    job.renderedImage().save(out_png, "png")
    project.removeAllMapLayers()
    print("rendered %s from %s" % (out_png, warped))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
