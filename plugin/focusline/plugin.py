"""Registers the Focus Line Processing provider."""
from qgis.core import QgsApplication

from .provider import FocusLineProvider


class FocusLinePlugin:
    def __init__(self, iface):
        self.iface = iface
        self.provider = None  # keep a reference, or the algorithms vanish

    def initProcessing(self):  # noqa: N802
        self.provider = FocusLineProvider()
        QgsApplication.processingRegistry().addProvider(self.provider)

    def initGui(self):  # noqa: N802
        self.initProcessing()

    def unload(self):
        if self.provider is not None:
            QgsApplication.processingRegistry().removeProvider(self.provider)
            self.provider = None
