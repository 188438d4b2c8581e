"""ctypes wrapper around the C library's paper model (candidate A)."""
from paths import LIBRARY, OUT, SHARED  # noqa: F401
import ctypes as C
import numpy as np
lib = C.CDLL(LIBRARY)
dp = C.POINTER(C.c_double)
lib.fl_model_new.argtypes = [C.c_double] * 4 + [C.c_void_p]; lib.fl_model_new.restype = C.c_void_p
lib.fl_model_add_polyline.argtypes = [C.c_void_p, C.c_int, dp, C.c_size_t, dp, C.c_size_t, C.c_size_t,
                                      C.c_double, C.c_double, C.c_double, C.c_void_p, C.c_void_p]
lib.fl_model_add_polyline.restype = C.c_int
lib.fl_model_add_focus_point.argtypes = [C.c_void_p] + [C.c_double] * 4 + [C.c_void_p]
lib.fl_model_add_focus_point.restype = C.c_int
lib.fl_warp_xy.argtypes = [C.c_void_p, dp, C.c_size_t, dp, C.c_size_t, C.c_size_t, C.c_void_p, C.c_void_p]
lib.fl_warp_xy.restype = C.c_int
lib.fl_model_free.argtypes = [C.c_void_p]


class PaperModel:
    def __init__(self, frame, routes, W0=8., W1=40., a=40., focus_points=()):
        self.m = lib.fl_model_new(*frame, None)
        for r in routes:
            x = np.ascontiguousarray(r[:, 0], float); y = np.ascontiguousarray(r[:, 1], float)
            rc = lib.fl_model_add_polyline(self.m, 0, x.ctypes.data_as(dp), 8, y.ctypes.data_as(dp), 8, len(x), W0, W1, a, None, None)
            assert rc == 0
        for fp in focus_points:
            assert lib.fl_model_add_focus_point(self.m, *fp, None) == 0

    def warp(self, P):
        x = np.ascontiguousarray(P[:, 0], float).copy(); y = np.ascontiguousarray(P[:, 1], float).copy()
        rc = lib.fl_warp_xy(self.m, x.ctypes.data_as(dp), 8, y.ctypes.data_as(dp), 8, len(x), None, None)
        assert rc == 0
        return np.column_stack([x, y])

    def __del__(self):
        lib.fl_model_free(self.m)
