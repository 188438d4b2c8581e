"""What the Focus Line algorithms share: the parameters, turning them into
ogrfocusline's options (one parser, one meaning), input layers handed to OGR
through a VRT, and the call into libfocusline."""
import os
import tempfile
from xml.sax.saxutils import escape, quoteattr

from qgis.core import (
    QgsProcessing,
    QgsProcessingAlgorithm,
    QgsProcessingException,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterEnum,
    QgsProcessingParameterExtent,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterNumber,
)

from .. import libfocusline

UNITS = [
    ("Map units of the working CRS", ""),
    ("Metres on the ground", "m"),
    ("Millimetres on paper (needs the scale)", "mm"),
    ("Centimetres on paper (needs the scale)", "cm"),
]

# ogrfocusline's -blend values, the default (as in fl_warp_options_new) first;
# the parameter's values are these words (BLEND=paper), not indices
BLENDS = ["flow", "paper"]
LEGS = ["auto", "separate", "keep"]

COMMON_HELP = """
<p><b>Route</b>: a line layer; every segment becomes a focus line that pushes
the map away from the route. <b>Old width</b> and <b>new width</b> are the
full widths of the route symbol now and as it needs to be (W0, W1), in the
<b>width units</b>; paper units need the <b>map scale</b> (1:scale).
<b>Damping</b>: how far beyond each segment's end the distortion fades out
(default: the new width; the paper's blend only).</p>
<p><b>Focus points</b>: points with numeric fields <i>r_old</i>, <i>r_new</i>
(the disc of radius r_old grows to r_new, e.g. a roundabout kept round).
<b>Focus lines</b>: lines with <i>w_old</i>, <i>w_new</i> and optionally
<i>damping</i>. Their values are in working CRS units (metres).</p>
<p><b>Frame</b>: the map sheet; nothing outside it moves (default: the foci's
bounding box grown by half its size, at least ten new widths).
<b>Densify tolerance</b> (metres, 0 = none): lines follow the curved image
of their straight edges within it. <b>Grid spacing</b> (metres, 0 = none):
adds a warped grid layer.</p>
<p><b>Blend</b>: how the foci make one map, as ogrfocusline's -blend.
<i>flow</i> (the default), the flow model: the route's segments together
push the map away from the route along the gradient lines of a smooth
distance to it, so that what was farther than half the old width from the
route ends farther than half the new width where there is room, without
folding the map; the route itself stays in place (but for close legs moved
apart, below). Focus points apply before
it (moving the route with them), focus lines after it, both with the
paper's blend; the damping length does not apply to the route. It takes a few
seconds more. <i>paper</i>: the paper's model exactly, every focus weighted by the
inverse square of its distance; it opens the corridor only partly around
turns and can fold the map at sharp turns.
<b>Close route legs</b> (flow only, as ogrfocusline's -legs): legs of one
piece of the route that run side by side closer than the new width (a
U-turn, an out-and-back stretch, the sides of a narrow V) can first be moved apart to at least 1.8
times it, so that both corridors fit; the route moves with them. Separate
pieces side by side (the two carriageways of one street) keep their places.
<i>auto</i> (the default): each straight piece of a run of such legs is moved
only if the map then folds no cell of the quality report's grid near it (the
model is built once more per try, a few seconds each). <i>separate</i> (-separate_legs):
all of them, even where the moved legs fold the map at turns. <i>keep</i>
(-keep_legs): none.
<b>Keep roundabouts on the route round</b> (as -roundabouts enlarge, the
default; off is -roundabouts none): closed, round lines of the inputs that
the route runs along are found; the flow keeps the rest of their ring with
the route, and enlarges a roundabout with something on its island by half
the difference of the widths so that the island leaves the corridor; the
quality report counts them as route information.
<b>Zoom acute turns of the route</b> (flow only, as -turns zoom, on by
default; off is -turns none): each turn sharper than 80 degrees is enlarged
about its apex by the new width over the old one, fading out within a few
new widths, so that what lies between its arms moves out of both corridors;
straight arms stay on their lines (their points near the apex slide along
them) and the corner is magnified with its shape. Where the route bends away
within that zoom's reach, the turn is zoomed by half as much (a shorter
reach); where even that would bend the route, or an arm ends within the
zoomed corner, the turn is left to the flow. With a quality report, the
log says how many were zoomed.</p>
<p>The same library and options as the ogrfocusline utility; see its manual
page for the model.</p>
"""


class FocusLineAlgorithm(QgsProcessingAlgorithm):
    """Base: the parameters every Focus Line algorithm takes."""

    ROUTE = "ROUTE"
    WIDTH_OLD = "WIDTH_OLD"
    WIDTH_NEW = "WIDTH_NEW"
    UNITS = "UNITS"
    SCALE = "SCALE"
    DAMPING = "DAMPING"
    FOCUS_POINTS = "FOCUS_POINTS"
    FOCUS_LINES = "FOCUS_LINES"
    FRAME = "FRAME"
    DENSIFY = "DENSIFY"
    GRID = "GRID"
    BLEND = "BLEND"
    LEGS = "LEGS"
    ROUNDABOUTS = "ROUNDABOUTS"
    TURNS = "TURNS"

    def group(self):
        return ""

    def groupId(self):  # noqa: N802
        return ""

    def createInstance(self):  # noqa: N802
        return type(self)()

    def add_common_parameters(self, grid_default=0.0, route_optional=True):
        self.addParameter(QgsProcessingParameterFeatureSource(
            self.ROUTE, "Route", [QgsProcessing.TypeVectorLine],
            optional=route_optional))
        self.addParameter(QgsProcessingParameterNumber(
            self.WIDTH_OLD, "Old width of the route symbol (W0)",
            QgsProcessingParameterNumber.Double, 8.0, minValue=0.0))
        self.addParameter(QgsProcessingParameterNumber(
            self.WIDTH_NEW, "New width of the route symbol (W1)",
            QgsProcessingParameterNumber.Double, 40.0, minValue=0.0))
        self.addParameter(QgsProcessingParameterEnum(
            self.UNITS, "Width units", [u[0] for u in UNITS], defaultValue=1))
        self.addParameter(QgsProcessingParameterNumber(
            self.SCALE, "Map scale 1:", QgsProcessingParameterNumber.Double,
            optional=True, minValue=0.0))
        self.addParameter(QgsProcessingParameterNumber(
            self.DAMPING, "Damping length (width units; default: the new width)",
            QgsProcessingParameterNumber.Double, optional=True, minValue=0.0))
        self.addParameter(QgsProcessingParameterFeatureSource(
            self.FOCUS_POINTS, "Focus points (fields r_old, r_new)",
            [QgsProcessing.TypeVectorPoint], optional=True))
        self.addParameter(QgsProcessingParameterFeatureSource(
            self.FOCUS_LINES, "Focus lines (fields w_old, w_new, damping)",
            [QgsProcessing.TypeVectorLine], optional=True))
        self.addParameter(QgsProcessingParameterExtent(
            self.FRAME, "Frame (map sheet)", optional=True))
        self.addParameter(QgsProcessingParameterNumber(
            self.DENSIFY, "Densify tolerance in metres (0: none)",
            QgsProcessingParameterNumber.Double, 0.1, minValue=0.0))
        self.addParameter(QgsProcessingParameterNumber(
            self.GRID, "Grid spacing in metres (0: no grid)",
            QgsProcessingParameterNumber.Double, grid_default, minValue=0.0))
        self.addParameter(QgsProcessingParameterEnum(
            self.BLEND, "Blend", BLENDS, defaultValue=BLENDS[0], usesStaticStrings=True))
        self.addParameter(QgsProcessingParameterEnum(
            self.LEGS, "Route legs closer than the new width (flow)", LEGS,
            defaultValue=LEGS[0], usesStaticStrings=True))
        self.addParameter(QgsProcessingParameterBoolean(
            self.ROUNDABOUTS, "Keep roundabouts on the route round", defaultValue=True))
        self.addParameter(QgsProcessingParameterBoolean(
            self.TURNS, "Zoom acute turns of the route (flow)", defaultValue=True))

    # -- inputs ---------------------------------------------------------

    @staticmethod
    def layer_in_file(path, layer_name):
        """The layer of path to read for a layer that QGIS made compatible:
        layer_name when path holds it; else, where QGIS exported the layer
        to a file of one layer (named after the file) but gave the source's
        layer name (QGIS 3.22 does so for an OSM .pbf layer), that layer.
        Anything else is left to the library, which names what it cannot
        read."""
        from osgeo import ogr
        ds = ogr.Open(path)
        if ds is None:
            return layer_name
        names = [ds.GetLayer(i).GetName() for i in range(ds.GetLayerCount())]
        if layer_name in names or len(names) != 1:
            return layer_name
        return names[0]

    def ogr_layer(self, parameters, name, context, feedback):
        """(path, layer name) of a source parameter as OGR can open it; a
        memory layer, a database table or a selection is exported to a
        temporary GeoPackage by QGIS. None when the parameter is unset."""
        if parameters.get(name) in (None, ""):
            return None
        if self.parameterAsSource(parameters, name, context) is None:
            return None
        path, layer = self.parameterAsCompatibleSourceLayerPathAndLayerName(
            parameters, name, context, ["gpkg", "shp", "geojson", "fgb"], "gpkg",
            feedback)
        return path, self.layer_in_file(
            path, layer or os.path.splitext(os.path.basename(path))[0])

    def write_vrt(self, path, layers, shown=None):
        """An OGR VRT with one layer per (name, path, source layer). The
        library's messages name the VRT; run_library puts what it reads in
        its place: shown, the names of the layers in the project (one per
        layer), or else their files (which QGIS may have exported)."""
        if not hasattr(self, "_vrt_layers"):
            self._vrt_layers = {}
        self._vrt_layers[path] = " or ".join(
            ["layer '%s'" % name for name in shown] if shown else
            ["'%s' (layer '%s')" % (src, src_layer) for _, src, src_layer in layers])
        with open(path, "w", encoding="utf-8") as fh:
            fh.write("<OGRVRTDataSource>\n")
            for name, src, src_layer in layers:
                fh.write("  <OGRVRTLayer name=%s>\n" % quoteattr(name))
                fh.write("    <SrcDataSource shared=\"0\">%s</SrcDataSource>\n" % escape(src))
                fh.write("    <SrcLayer>%s</SrcLayer>\n" % escape(src_layer))
                fh.write("  </OGRVRTLayer>\n")
            fh.write("</OGRVRTDataSource>\n")
        return path

    def build_options(self, parameters, context, feedback, workdir):
        """The argv options of ogrfocusline for these parameters."""
        unit = UNITS[self.parameterAsEnum(parameters, self.UNITS, context)][1]
        w_old = self.parameterAsDouble(parameters, self.WIDTH_OLD, context)
        w_new = self.parameterAsDouble(parameters, self.WIDTH_NEW, context)
        args = ["-width", "%r%s" % (w_old, unit), "%r%s" % (w_new, unit)]
        if parameters.get(self.SCALE) not in (None, ""):
            args += ["-scale", repr(self.parameterAsDouble(parameters, self.SCALE, context))]
        if parameters.get(self.DAMPING) not in (None, ""):
            damping = self.parameterAsDouble(parameters, self.DAMPING, context)
            args += ["-damping", "%r%s" % (damping, unit)]
        route = self.ogr_layer(parameters, self.ROUTE, context, feedback)
        if route:
            args += ["-route", route[0], "-route_layer", route[1]]
        foci, shown = [], []
        for name, key in (("focus_points", self.FOCUS_POINTS),
                          ("focus_lines", self.FOCUS_LINES)):
            layer = self.ogr_layer(parameters, key, context, feedback)
            if layer:
                foci.append((name, layer[0], layer[1]))
                shown.append(self.parameterAsSource(parameters, key, context).sourceName())
        if foci:
            args += ["-foci", self.write_vrt(os.path.join(workdir, "foci.vrt"), foci, shown)]
        if not route and not foci:
            raise QgsProcessingException(
                "Nothing to distort: give a route, focus points or focus lines")
        if parameters.get(self.FRAME) not in (None, ""):
            rect = self.parameterAsExtent(parameters, self.FRAME, context)
            crs = self.parameterAsExtentCrs(parameters, self.FRAME, context)
            if not rect.isNull():
                args += ["-frame"] + [repr(v) for v in (rect.xMinimum(), rect.yMinimum(),
                                                        rect.xMaximum(), rect.yMaximum())]
                if crs.isValid():
                    args += ["-coord_srs", crs.authid() or crs.toWkt()]
        densify = self.parameterAsDouble(parameters, self.DENSIFY, context)
        args += ["-densify", "%rm" % densify if densify > 0 else "NONE"]
        grid = self.parameterAsDouble(parameters, self.GRID, context)
        if grid > 0:
            args += ["-grid", "%rm" % grid]
        blend = self.parameterAsEnumString(parameters, self.BLEND, context) or BLENDS[0]
        args += ["-blend", blend]
        if blend == "flow":
            # the paper's blend never moves legs: the parameter is moot there
            args += ["-legs", self.parameterAsEnumString(parameters, self.LEGS, context)
                     or LEGS[0]]
            # the paper's blend zooms nothing either
            if not self.parameterAsBoolean(parameters, self.TURNS, context):
                args += ["-turns", "none"]
        if not self.parameterAsBoolean(parameters, self.ROUNDABOUTS, context):
            args += ["-roundabouts", "none"]
        return args

    # -- running --------------------------------------------------------

    def run_library(self, dest, sources, args, feedback):
        """Calls libfocusline; progress and cancelling go through feedback;
        errors become QgsProcessingException with the library's message."""
        try:
            lib = libfocusline.load()
        except OSError as e:
            raise QgsProcessingException(str(e))
        feedback.pushDebugInfo("focusline options: %s" % " ".join(args))
        try:
            libfocusline.warp(lib, dest, sources, ["-overwrite"] + args,
                              progress=lambda done: feedback.setProgress(100.0 * done),
                              is_canceled=feedback.isCanceled)
        except libfocusline.FocusLineError as e:
            if e.cancelled:
                raise QgsProcessingException("Cancelled: no output was written")
            raise QgsProcessingException(self.user_message(str(e)))

    def user_message(self, message):
        """The library's message with the layers a VRT of write_vrt reads
        in the VRT's place: the user knows those, not the VRT."""
        for path, layers in getattr(self, "_vrt_layers", {}).items():
            message = message.replace("'%s'" % path, layers).replace(path, layers)
        return message

    @staticmethod
    def workdir():
        return tempfile.mkdtemp(prefix="focusline-")
