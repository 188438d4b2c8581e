"""Distortion grid: the warped grid lines only, for display."""
import os

from qgis.PyQt.QtCore import QVariant
from qgis.core import (
    QgsFeature,
    QgsField,
    QgsFields,
    QgsFeatureSink,
    QgsProcessingException,
    QgsProcessingParameterFeatureSink,
    QgsVectorLayer,
    QgsWkbTypes,
)

from .common import COMMON_HELP, FocusLineAlgorithm


class DistortionGridAlgorithm(FocusLineAlgorithm):
    OUTPUT = "OUTPUT"

    def name(self):
        return "distortiongrid"

    def displayName(self):  # noqa: N802
        return "Distortion grid"

    def shortHelpString(self):  # noqa: N802
        return ("<p>Draws the grid of the Focus Line distortion (as in the paper's "
                "Figure 7): lines every grid spacing across the frame, warped, with "
                "fields <i>axis</i> (x or y) and <i>value</i>, in the route's CRS. "
                "Nothing else is warped.</p>" + COMMON_HELP)

    def initAlgorithm(self, config=None):  # noqa: N802
        self.add_common_parameters(grid_default=50.0)
        self.addParameter(QgsProcessingParameterFeatureSink(self.OUTPUT, "Distortion grid"))

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        if self.parameterAsDouble(parameters, self.GRID, context) <= 0:
            raise QgsProcessingException("The grid spacing must be > 0")
        workdir = self.workdir()
        args = self.build_options(parameters, context, feedback, workdir)
        # the route (or the foci) is the source: something to read the CRS from
        route = self.ogr_layer(parameters, self.ROUTE, context, feedback)
        if route:
            src = [self.write_vrt(os.path.join(workdir, "route.vrt"), [("route", route[0], route[1])])]
        else:
            src = [args[args.index("-foci") + 1]]
        dest = os.path.join(workdir, "grid.gpkg")
        self.run_library(dest, src, args, feedback)
        grid = QgsVectorLayer("%s|layername=grid" % dest, "grid", "ogr")
        if not grid.isValid():
            raise QgsProcessingException("No grid was written")
        fields = QgsFields()
        fields.append(QgsField("axis", QVariant.String))
        fields.append(QgsField("value", QVariant.Double))
        sink, dest_id = self.parameterAsSink(parameters, self.OUTPUT, context, fields,
                                             QgsWkbTypes.LineString, grid.crs())
        if sink is None:
            raise QgsProcessingException(self.invalidSinkError(parameters, self.OUTPUT))
        for feature in grid.getFeatures():
            out = QgsFeature(fields)
            out.setGeometry(feature.geometry())
            out.setAttributes([feature["axis"], feature["value"]])
            sink.addFeature(out, QgsFeatureSink.FastInsert)
        return {self.OUTPUT: dest_id}
