"""Warp map along route: several layers in, one GeoPackage out."""
import os

from qgis.core import (
    QgsProcessing,
    QgsProcessingContext,
    QgsProcessingException,
    QgsProcessingOutputMultipleLayers,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterMultipleLayers,
    QgsProcessingUtils,
    QgsVectorLayer,
)
from osgeo import ogr

from .common import COMMON_HELP, FocusLineAlgorithm


class WarpMapAlgorithm(FocusLineAlgorithm):
    INPUTS = "INPUTS"
    OUTPUT = "OUTPUT"
    OUTPUT_LAYERS = "OUTPUT_LAYERS"

    def name(self):
        return "warpmap"

    def displayName(self):  # noqa: N802
        return "Warp map along route"

    def shortHelpString(self):  # noqa: N802
        return ("<p>Warps every input layer along the route with the Focus Line "
                "distortion, so that the route symbol can be drawn with the new "
                "width, and writes them all to one GeoPackage (one layer per input "
                "layer, same names, fields and CRS, plus the foci used and the "
                "grid). The layers are loaded into the project.</p>" + COMMON_HELP)

    def initAlgorithm(self, config=None):  # noqa: N802
        self.addParameter(QgsProcessingParameterMultipleLayers(
            self.INPUTS, "Layers to warp", QgsProcessing.TypeVectorAnyGeometry))
        self.add_common_parameters()
        self.addParameter(QgsProcessingParameterFileDestination(
            self.OUTPUT, "Warped map", "GeoPackage (*.gpkg)"))
        self.addOutput(QgsProcessingOutputMultipleLayers(self.OUTPUT_LAYERS, "Warped layers"))

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        layers = self.parameterAsLayerList(parameters, self.INPUTS, context)
        if not layers:
            raise QgsProcessingException("No layers to warp")
        workdir = self.workdir()
        entries, used = [], set()
        for layer in layers:
            # a file layer as it is; memory and database layers are exported
            path, src_layer = QgsProcessingUtils.convertToCompatibleFormatAndLayerName(
                layer, False, "input", ["gpkg", "shp", "geojson", "fgb"], "gpkg",
                context, feedback)
            src_layer = src_layer or os.path.splitext(os.path.basename(path))[0]
            # a file layer keeps its own layer name, as with ogrfocusline;
            # others (memory, database) are named as in the project
            base = src_layer if layer.providerType() == "ogr" else layer.name()
            name, k = base, 2
            while name.lower() in used:
                name = "%s_%d" % (base, k)
                k += 1
            used.add(name.lower())
            entries.append((name, path, src_layer))
        sources = [self.write_vrt(os.path.join(workdir, "inputs.vrt"), entries)]
        args = self.build_options(parameters, context, feedback, workdir)
        dest = self.parameterAsFileOutput(parameters, self.OUTPUT, context)
        self.run_library(dest, sources, args, feedback)

        out_layers = []
        ds = ogr.Open(dest)
        names = [ds.GetLayer(i).GetName() for i in range(ds.GetLayerCount())]
        ds = None
        for name in names:
            uri = "%s|layername=%s" % (dest, name)
            out_layers.append(uri)
            # loaded into the project when run from the GUI
            layer = QgsVectorLayer(uri, name, "ogr")
            if layer.isValid():
                context.temporaryLayerStore().addMapLayer(layer)
                context.addLayerToLoadOnCompletion(
                    layer.id(), QgsProcessingContext.LayerDetails(name, context.project(),
                                                                  self.OUTPUT_LAYERS))
        return {self.OUTPUT: dest, self.OUTPUT_LAYERS: out_layers}
