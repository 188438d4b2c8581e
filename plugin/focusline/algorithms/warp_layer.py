"""Warp layer: one layer in, a feature sink out."""
import os

from qgis.core import (
    QgsFeature,
    QgsFeatureSink,
    QgsProcessing,
    QgsProcessingException,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFeatureSource,
    QgsVectorLayer,
)

from .common import COMMON_HELP, FocusLineAlgorithm


class WarpLayerAlgorithm(FocusLineAlgorithm):
    INPUT = "INPUT"
    OUTPUT = "OUTPUT"

    def name(self):
        return "warplayer"

    def displayName(self):  # noqa: N802
        return "Warp layer"

    def shortHelpString(self):  # noqa: N802
        return ("<p>Warps one layer along the route with the Focus Line distortion "
                "into a feature sink (a memory layer, a file, a database table), "
                "keeping its fields and geometry type. Selected features only "
                "works as everywhere in QGIS.</p>" + COMMON_HELP)

    def initAlgorithm(self, config=None):  # noqa: N802
        self.addParameter(QgsProcessingParameterFeatureSource(
            self.INPUT, "Layer to warp", [QgsProcessing.TypeVectorAnyGeometry]))
        self.add_common_parameters()
        self.addParameter(QgsProcessingParameterFeatureSink(self.OUTPUT, "Warped"))

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        source = self.parameterAsSource(parameters, self.INPUT, context)
        if source is None:
            raise QgsProcessingException(self.invalidSourceError(parameters, self.INPUT))
        workdir = self.workdir()
        path, layer = self.ogr_layer(parameters, self.INPUT, context, feedback)
        sources = [self.write_vrt(os.path.join(workdir, "input.vrt"), [("input", path, layer)],
                                  [source.sourceName()])]
        args = self.build_options(parameters, context, feedback, workdir)
        dest = os.path.join(workdir, "warped.gpkg")
        self.run_library(dest, sources, args, feedback)

        warped = QgsVectorLayer("%s|layername=input" % dest, "warped", "ogr")
        if not warped.isValid():
            raise QgsProcessingException("Cannot read the warped layer back from %s" % dest)
        sink, dest_id = self.parameterAsSink(parameters, self.OUTPUT, context, source.fields(),
                                             source.wkbType(), source.sourceCrs())
        if sink is None:
            raise QgsProcessingException(self.invalidSinkError(parameters, self.OUTPUT))
        names = source.fields().names()
        total = max(warped.featureCount(), 1)
        for i, feature in enumerate(warped.getFeatures()):
            if feedback.isCanceled():
                break
            out = QgsFeature(source.fields())
            out.setGeometry(feature.geometry())
            out.setAttributes([feature[n] for n in names])
            sink.addFeature(out, QgsFeatureSink.FastInsert)
            feedback.setProgress(100.0 * i / total)
        return {self.OUTPUT: dest_id}
