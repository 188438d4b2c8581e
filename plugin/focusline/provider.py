"""The Processing provider "Focus Line"."""
from qgis.core import QgsProcessingProvider

from .algorithms import DistortionGridAlgorithm, WarpLayerAlgorithm, WarpMapAlgorithm


class FocusLineProvider(QgsProcessingProvider):
    def id(self):
        return "focusline"

    def name(self):
        return "Focus Line"

    def longName(self):  # noqa: N802
        return "Focus Line map distortion"

    def loadAlgorithms(self):  # noqa: N802
        for alg in (WarpMapAlgorithm(), WarpLayerAlgorithm(), DistortionGridAlgorithm()):
            self.addAlgorithm(alg)
