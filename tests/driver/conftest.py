"""The OGR driver plugin, loaded by GDAL's own programs through
GDAL_DRIVER_PATH (Debian's python3 for osgeo)."""
import os
import sys
import subprocess
from pathlib import Path

import pytest

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import ogr_features  # noqa: E402

ROOT = Path(os.environ.get("FOCUSLINE_SOURCE_DIR") or Path(__file__).resolve().parents[2])
BUILD = Path(os.environ.get("FOCUSLINE_BUILD_DIR") or ROOT / "build")
DRIVER_DIR = BUILD / "ogr_driver"
BINARY = Path(os.environ.get("FOCUSLINE_OGRFOCUSLINE") or BUILD / "apps" / "ogrfocusline")
TOWN = ROOT / "testdata" / "town.gpkg"
SHARED = Path(os.environ.get("FOCUSLINE_SHARED_DATA") or ROOT.parent / "shared" / "data")
MUNICH = SHARED / "munich_altstadt" / "munchen.osm.pbf"
SANITIZED = os.environ.get("FOCUSLINE_SANITIZED", "") not in ("", "0")

ENV = dict(os.environ, GDAL_DRIVER_PATH=str(DRIVER_DIR), PROJ_NETWORK="OFF")


def gdal_program(*args, timeout=120):
    """Runs a GDAL program with the plugin on GDAL_DRIVER_PATH."""
    p = subprocess.run([str(a) for a in args], env=ENV, capture_output=True, text=True,
                       timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def ogrfocusline(*args):
    p = subprocess.run([str(BINARY)] + [str(a) for a in args], capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 0, p.stderr


def write_description(path, body):
    path.write_text('<?xml version="1.0"?>\n<FocusLineDataSource>\n%s\n</FocusLineDataSource>\n'
                    % body, encoding="utf-8")
    return path


@pytest.fixture
def town_map(tmp_path):
    """The demo town, its route widened from 8 m to 40 m, with a grid; the
    source given relative to the description."""
    rel = os.path.relpath(TOWN, tmp_path)
    return write_description(tmp_path / "town.flmap", """
  <Source>%s</Source>
  <Route layer="route"/>
  <Width old="8m" new="40m"/>
  <Grid>50</Grid>""" % rel)


def features(path, layer):
    """{fid: (attributes, vertices)} of a layer, read with the plugin on the
    driver path."""
    from osgeo import gdal
    gdal.SetConfigOption("GDAL_DRIVER_PATH", str(DRIVER_DIR))
    return ogr_features.features(path, layer)