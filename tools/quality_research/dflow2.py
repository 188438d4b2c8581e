"""Brief step 2: D4 with the per-line fade length ell smoothed across neighbouring lines (Gaussian of the
ell grid, sigma in metres), so that ell changes more slowly between neighbouring flow lines."""
import numpy as np
from scipy.ndimage import gaussian_filter
from scipy.interpolate import RegularGridInterpolator
import dflow
from run_d import cfgs


class SmoothFlowModel(dflow.FlowModel):
    def __init__(self, *a, ell_sigma=6.0, hl=2.0, **k):
        super().__init__(*a, hl=hl, **k)
        E = self.ell.values
        Es = gaussian_filter(E, ell_sigma / hl, mode='nearest')
        self.ell = RegularGridInterpolator(self.ell.grid, Es, method='linear', bounds_error=False,
                                           fill_value=float(self.Fmax))


_d4 = dict(F=100., N=16, room=(1.0, 1.3), gmin=0.3, cap='blockage', block=(0.3, 0.6, 3.0), kappa=0.3)
for s in (4, 6, 8):
    cfgs[f'D5 ell sigma{s}'] = dict(_d4, ell_sigma=float(s), _cls=SmoothFlowModel)
