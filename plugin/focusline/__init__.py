"""The Focus Line QGIS plugin: a Processing provider over libfocusline."""


def classFactory(iface):  # noqa: N802 (QGIS's name)
    """Called by QGIS; iface is None under qgis_process."""
    from .plugin import FocusLinePlugin
    return FocusLinePlugin(iface)
