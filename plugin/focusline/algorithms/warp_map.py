"""Warp map along route: several layers in, one GeoPackage out."""
import os

from qgis.core import (
    QgsProcessing,
    QgsProcessingContext,
    QgsProcessingException,
    QgsProcessingOutputMultipleLayers,
    QgsProcessingParameterBoolean,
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
    REPORT = "REPORT"
    CONFLICTS = "CONFLICTS"
    CORRIDOR = "CORRIDOR"

    def name(self):
        return "warpmap"

    def displayName(self):  # noqa: N802
        return "Warp map along route"

    def shortHelpString(self):  # noqa: N802
        return ("<p>Warps every input layer along the route with the Focus Line "
                "distortion, so that the route symbol can be drawn with the new "
                "width, and writes them all to one GeoPackage (one layer per input "
                "layer, same names, fields and CRS, plus the foci used and the "
                "grid). The layers are loaded into the project.</p>"
                "<p><b>Quality report</b> (optional JSON file), <b>conflicts</b> and "
                "<b>corridor</b>: what the warp did to the map (corridor intrusions, "
                "folds, new crossings, polygons made invalid), as ogrfocusline's -report, "
                "-conflicts and -corridor.</p>" + COMMON_HELP)

    def initAlgorithm(self, config=None):  # noqa: N802
        self.addParameter(QgsProcessingParameterMultipleLayers(
            self.INPUTS, "Layers to warp", QgsProcessing.TypeVectorAnyGeometry))
        self.add_common_parameters()
        self.addParameter(QgsProcessingParameterBoolean(
            self.CONFLICTS, "Add the layers conflicts, folds, crossings and invalid_polygons (quality report)", False))
        self.addParameter(QgsProcessingParameterBoolean(
            self.CORRIDOR, "Add the layer corridor (the widened route symbol)", False))
        self.addParameter(QgsProcessingParameterFileDestination(
            self.REPORT, "Quality report", "JSON (*.json)", optional=True,
            createByDefault=False))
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
            entries.append((name, path, self.layer_in_file(path, src_layer)))
        sources = [self.write_vrt(os.path.join(workdir, "inputs.vrt"), entries,
                                  [layer.name() for layer in layers])]
        args = self.build_options(parameters, context, feedback, workdir)
        report = self.parameterAsFileOutput(parameters, self.REPORT, context)
        if report:
            args += ["-report", report]
        if self.parameterAsBool(parameters, self.CONFLICTS, context):
            args.append("-conflicts")
        if self.parameterAsBool(parameters, self.CORRIDOR, context):
            args.append("-corridor")
        dest = self.parameterAsFileOutput(parameters, self.OUTPUT, context)
        self.run_library(dest, sources, args, feedback)
        if report:
            self.push_report_summary(report, feedback)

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
        result = {self.OUTPUT: dest, self.OUTPUT_LAYERS: out_layers}
        if report:
            result[self.REPORT] = report
        return result

    @staticmethod
    def push_report_summary(path, feedback):
        """The quality report's main numbers, in the log (docs/quality.md)."""
        import json
        with open(path, encoding="utf-8") as fh:
            r = json.load(fh)
        legs = r.get("close_legs", {})
        if legs.get("runs"):
            # as ogrfocusline's summary (-legs, docs/ogrfocusline.rst)
            feedback.pushInfo(
                "Close legs: %d of %d runs moved apart (%d of %d pieces%s)%s"
                % (legs["moved_apart"], legs["runs"], legs["pieces_moved_apart"],
                   legs["pieces"],
                   ", %d of them sheared" % legs["pieces_sheared"]
                   if legs.get("pieces_sheared") else "",
                   "; moving the others folds the map, legs \"separate\" moves them all"
                   if legs["pieces_moved_apart"] < legs["pieces"] else ""))
        turns = r.get("acute_turns", {})
        if turns.get("found"):
            feedback.pushInfo(
                "Acute turns: %d of %d zoomed (%d of them by half)%s"
                % (turns["zoomed"], turns["found"], turns["zoomed_by_half"],
                   "; the others are left to the flow (their zoom would bend the route, "
                   "pass an arm's end, reach the frame's border or meet another zoom)"
                   if turns["zoomed"] < turns["found"] else ""))
        rings = r.get("roundabouts", {})
        if rings.get("with_island") and r.get("blend", "flow") == "flow":
            feedback.pushInfo(
                "Roundabouts: %d kept round, %d with something on the island, %d of them "
                "enlarged%s%s"
                % (rings["count"], rings["with_island"], rings["enlarged"],
                   " (%d together, nested about one centre)" % rings["enlarged_together"]
                   if rings.get("enlarged_together") else "",
                   "; the others keep their size (their enlargement would push the route "
                   "sideways or reach the frame's border)"
                   if rings["enlarged"] < rings["with_island"] else ""))
        c = r["corridor_intrusions"]
        def plural(n):
            return "" if n == 1 else "s"
        folds, crossings = r["folds"]["count"], r["new_crossings"]["count"]
        invalid = r["polygons_made_invalid"]["count"]
        feedback.pushInfo(
            "Quality: %d corridor intrusion%s (%.1f %% of the samples between W0/2 and W1/2 "
            "moved out), %d folded grid cell%s (%d of W0/8 near the route), %d new crossing%s, "
            "%d polygon%s made invalid"
            % (c["count"], plural(c["count"]), 100.0 * c["moved_out_share"], folds,
               plural(folds), r["folds"]["fine"]["count"], crossings, plural(crossings),
               invalid, plural(invalid)))
        if c["count"]:
            feedback.pushInfo(
                "Of the intrusions, %d did not move (no room to push them, as between route "
                "legs closer than W1) and %d moved too little"
                % (c["not_moved"], c["count"] - c["not_moved"]))
        close = (r["new_crossings"]["closer_than_tolerance"],
                 r["polygons_made_invalid"]["closer_than_tolerance"])
        if any(close):
            feedback.pushInfo(
                "Of these, %d crossings and %d invalid polygons come from parts closer "
                "than the densify tolerance (%g) before: a smaller tolerance keeps them "
                "apart" % (close[0], close[1], r["new_crossings"]["tolerance"]))
        folds = r["folds"]
        if folds["count"] or folds["fine"]["count"]:
            feedback.pushInfo(
                "Folded cells that fold on their 4 x 4 sub-cells too: %d of %d (W0/2), %d of %d "
                "(W0/8); the others lie where the map bends strongly but stays one-to-one at a "
                "quarter of their size" % (folds["confirmed"], folds["count"],
                                           folds["fine"]["confirmed"], folds["fine"]["count"]))
