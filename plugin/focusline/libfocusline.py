"""ctypes binding of libfocusline's dataset entry point (focusline_ogr.h).

The plugin passes the same argv options as ogrfocusline to
fl_warp_options_new, so the two mean the same. Every function gets its
argtypes and restype; the library is looked up in FOCUSLINE_LIBRARY, where
cmake --install put it, next to this file (lib/, as packed by the zip
target), then on the system.
"""
import ctypes
import ctypes.util
import os

from osgeo import gdal

PROGRESS = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_double, ctypes.c_char_p,
                            ctypes.c_void_p)


class FocusLineError(Exception):
    """A run failed; the message is the library's."""

    def __init__(self, message, usage_error=False, cancelled=False):
        super().__init__(message)
        self.usage_error = usage_error
        self.cancelled = cancelled


def _candidates():
    env = os.environ.get("FOCUSLINE_LIBRARY")
    if env:
        yield env
    try:  # written by cmake --install
        from ._install_paths import LIBRARY
        yield LIBRARY
    except ImportError:
        pass
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "lib")
    if os.path.isdir(here):
        for name in sorted(os.listdir(here)):
            if name.startswith("libfocusline.so"):
                yield os.path.join(here, name)
    found = ctypes.util.find_library("focusline")
    if found:
        yield found
    yield "libfocusline.so.0"


def load():
    """The library, with its functions declared. Raises OSError."""
    errors = []
    for path in _candidates():
        try:
            lib = ctypes.CDLL(path)
            break
        except OSError as e:
            errors.append(str(e))
    else:
        raise OSError("libfocusline not found: " + "; ".join(errors))
    p = ctypes.c_void_p
    lib.fl_version.argtypes = []
    lib.fl_version.restype = ctypes.c_char_p
    lib.fl_warp_options_new.argtypes = [ctypes.POINTER(ctypes.c_char_p), p]
    lib.fl_warp_options_new.restype = p
    lib.fl_warp_options_free.argtypes = [p]
    lib.fl_warp_options_free.restype = None
    lib.fl_warp_options_set_progress.argtypes = [p, PROGRESS, p]
    lib.fl_warp_options_set_progress.restype = None
    lib.fl_warp_dataset.argtypes = [ctypes.c_char_p, p, ctypes.c_int,
                                    ctypes.POINTER(p), p,
                                    ctypes.POINTER(ctypes.c_int)]
    lib.fl_warp_dataset.restype = p
    return lib


def _argv(args):
    arr = (ctypes.c_char_p * (len(args) + 1))()
    arr[:-1] = [a.encode("utf-8") for a in args]
    arr[-1] = None
    return arr


def warp(lib, dest, sources, args, progress=None, is_canceled=None):
    """Runs fl_warp_dataset: sources are dataset names, args the options of
    ogrfocusline (without the datasets). progress(fraction) reports,
    is_canceled() asks to stop. Returns None; raises FocusLineError with the
    library's message."""
    gdal.ErrorReset()
    opts = lib.fl_warp_options_new(_argv(args), None)
    if not opts:
        raise FocusLineError(gdal.GetLastErrorMsg() or "invalid options",
                             usage_error=True)
    datasets = []
    try:
        for name in sources:
            ds = gdal.OpenEx(name, gdal.OF_VECTOR)
            if ds is None:
                raise FocusLineError("cannot open source '%s': %s"
                                     % (name, gdal.GetLastErrorMsg()))
            datasets.append(ds)

        def report(done, _message, _data):
            if progress:
                progress(done)
            return 0 if (is_canceled and is_canceled()) else 1

        callback = PROGRESS(report)  # kept alive for the call
        lib.fl_warp_options_set_progress(opts, callback, None)
        handles = (ctypes.c_void_p * len(datasets))(
            *[int(ds.this) for ds in datasets])
        usage = ctypes.c_int(0)
        out = lib.fl_warp_dataset(dest.encode("utf-8"), None, len(datasets),
                                  handles, opts, ctypes.byref(usage))
        if not out:
            message = gdal.GetLastErrorMsg() or "the run failed"
            cancelled = gdal.GetLastErrorNo() == 9  # CPLE_UserInterrupt
            raise FocusLineError(message, usage_error=bool(usage.value),
                                 cancelled=cancelled)
        # the dataset is returned open; close it through GDAL's C API
        gdal_lib = _gdal_c()
        gdal_lib.GDALClose(out)
    finally:
        lib.fl_warp_options_free(opts)
        datasets.clear()


def _gdal_c():
    lib = ctypes.CDLL(ctypes.util.find_library("gdal") or "libgdal.so")
    lib.GDALClose.argtypes = [ctypes.c_void_p]
    lib.GDALClose.restype = None
    return lib
