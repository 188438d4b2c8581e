#!/usr/bin/python3
"""The plugin zip has what QGIS's "Install from ZIP" needs: one top folder
named like the plugin with metadata.txt (hasProcessingProvider=yes),
__init__.py with classFactory, and the library under lib/, which loads.

    check_zip.py <focusline-plugin-X.Y.Z.zip>
"""
import ctypes
import os
import sys
import tempfile
import zipfile


def main(argv):
    with zipfile.ZipFile(argv[1]) as z:
        names = z.namelist()
        tops = {n.split("/")[0] for n in names}
        assert tops == {"focusline"}, tops
        for need in ("focusline/metadata.txt", "focusline/__init__.py",
                     "focusline/provider.py", "focusline/libfocusline.py",
                     "focusline/algorithms/warp_map.py"):
            assert need in names, need
        meta = z.read("focusline/metadata.txt").decode()
        assert "hasProcessingProvider=yes" in meta and "qgisMinimumVersion=3.22" in meta
        assert "def classFactory" in z.read("focusline/__init__.py").decode()
        libs = [n for n in names if n.startswith("focusline/lib/libfocusline.so")]
        assert len(libs) == 1, libs
        assert not [n for n in names if "__pycache__" in n]
        with tempfile.TemporaryDirectory() as tmp:
            z.extract(libs[0], tmp)
            lib = ctypes.CDLL(os.path.join(tmp, libs[0]))
            lib.fl_version.restype = ctypes.c_char_p
            print("zip ok: %d files, library %s" % (len(names), lib.fl_version().decode()))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
