"""Candidate D: candidate C's level map, realised as the time-1 flow of one smooth vector field.

C moves every point P along the gradient lines of the smooth route distance d_s from its level c = d_s(P)
to Psi_F(c) = F D(c/F; c0/F, c1/F), with a fade length F_P evaluated at P only.  Where F_P differs between
points of one gradient line (ridge cap, frame term), C is not one map and folds.

D integrates instead, for t in [0, 1],

    dX/dt = v(X, t),   v(X, t) = rho(F(X)) * (Psi_F(y) - y) * g(X) / max(|g(X)|^2, gmin^2)

    g = grad d_s,  c = d_s(X),  F(X) = smin_T(F_max, c + b(X))   (b = distance to the frame border),
    y = H_t^-1(c),  H_t(y) = y + t rho (Psi_F(y) - y)   (the level the point had at t = 0 if it followed
                                                          the level map exactly: y = c_start),
    rho(F) = smoothstep((F - r0 c1) / ((r1 - r0) c1))   (no room for the corridor: no motion),
    smin_T(a, b) = -T log(exp(-a/T) + exp(-b/T)).

Where F is constant along a gradient line and |g| >= gmin, d/dt d_s(X) = rho (Psi_F(y) - y) and the flow
reproduces C exactly: X(1) lies on level Psi_F(c_start).  Everywhere, v is a Lipschitz field of (X, t)
(d_s is smooth off the route, v -> 0 on the route, at ridges (g -> 0) and on the frame border (F -> c)),
so its flow is one-to-one and keeps the frame: no folds except through the time discretisation.

d_s is C's field (levelset.LevelSetModel.field), sampled as q = d_s^2 (smooth across the route, exact for a
straight line) on a grid of step h over the frame and interpolated by a bicubic spline (C^2), so v is
evaluated in closed form from the spline.  Integration: N steps of classical RK4 in t.
"""
import numpy as np
from scipy.interpolate import RectBivariateSpline
import levelset

np.seterr(all='ignore')


def dist_deriv(s, s0, s1):
    """D'(s; s0, s1)."""
    e = (s0 - s1) / s0 ** 2; f = 2 * s1 / s0 - 1
    g = (s0 - s1) / (1 - s1) ** 2; h = 2 * (1 - s0) / (1 - s1) - 1
    x = 1 - s
    S = np.sqrt(np.maximum(h * h + 4 * g * x, 0))
    hi = (2 * (h + S) - 4 * g * x / np.maximum(S, 1e-300)) / (h + S) ** 2
    return np.where(s <= s0, 2 * e * s + f, hi)


def smoothstep(t):
    t = np.clip(t, 0, 1)
    return t * t * (3 - 2 * t)


class FlowModel:
    def __init__(self, frame, routes, W0=8., W1=40., F=100., T=10., k_lo=0.84, k_hi=1.0, gmin=0.5,
                 room=(1.5, 2.5), N=32, h=2.0, newton=3, field_model=None, cap='trace', gr=None, hl=2.0, kappa=None, block=(0.3, 0.6, 3.0)):
        self.block = block
        self.kappa = kappa
        self.frame = frame
        self.w0, self.w1 = W0 / 2, W1 / 2
        self.c0, self.c1 = k_lo * self.w0, k_hi * self.w1
        self.Fmax, self.T, self.gmin, self.room, self.N, self.newton = F, T, gmin, room, N, newton
        L = field_model or levelset.LevelSetModel(frame, routes, W0=W0, W1=W1, k_lo=k_lo, k_hi=k_hi)
        self.L = L
        # spline of q = d_s^2 on a grid covering the frame (one cell beyond it)
        gx = np.arange(frame[0] - 2 * h, frame[2] + 3 * h, h)
        gy = np.arange(frame[1] - 2 * h, frame[3] + 3 * h, h)
        GX, GY = np.meshgrid(gx, gy, indexing='ij')
        q = np.empty(GX.size)
        fx, fy = GX.ravel(), GY.ravel()
        for s in range(0, len(fx), 20000):
            d = L.field(fx[s:s + 20000], fy[s:s + 20000])
            q[s:s + 20000] = np.minimum(d, 4 * F) ** 2   # beyond 4 F nothing moves; keeps the spline tame
        self.spl = RectBivariateSpline(gx, gy, q.reshape(GX.shape), kx=3, ky=3)
        self.cap = cap
        self.gr = gmin if gr is None else gr
        if cap in ('trace', 'blockage'):
            self._trace_grid(hl)

    def _g(self, x, y):
        q = np.maximum(self.spl.ev(x, y), 1e-18)
        c = np.sqrt(q)
        return c, self.spl.ev(x, y, dx=1) / (2 * c), self.spl.ev(x, y, dy=1) / (2 * c)

    def _trace(self, x, y):
        """ell(X): the level at which the gradient line through X, followed from the route outwards, first
        reaches |g| < gr or the frame border (F_max if neither happens below F_max).  Backward part: if the
        line below X already had |g| < gr (or left the frame), ell = the lowest such level (<= c(X): X stays)."""
        fr = self.frame
        c, gx, gy = self._g(x, y)
        ell = np.full_like(c, self.Fmax)
        # backward (descending) to level 1 m
        bx, by, bc = x.copy(), y.copy(), c.copy()
        act = bc > 1.0
        for it in range(200):
            if not act.any():
                break
            i = np.flatnonzero(act)
            cc, ggx, ggy = self._g(bx[i], by[i])
            g2 = ggx * ggx + ggy * ggy
            bad = (g2 < self.gr ** 2)
            ell[i[bad]] = np.minimum(ell[i[bad]], cc[bad])
            dc = np.minimum(0.5 + 0.1 * cc, cc - 0.9)
            g2c = np.maximum(g2, 1e-4)
            mx, my = bx[i] - 0.5 * dc * ggx / g2c, by[i] - 0.5 * dc * ggy / g2c
            c2, hx, hy = self._g(mx, my)
            h2 = np.maximum(hx * hx + hy * hy, 1e-4)
            bx[i] -= dc * hx / h2; by[i] -= dc * hy / h2
            act[i] = (cc - dc > 1.0) & ~bad
        done = ell < self.Fmax
        # forward (ascending) until |g| < gr, the frame, or F_max
        fx, fy = x.copy(), y.copy()
        act = ~done & (c < self.Fmax)
        for it in range(400):
            if not act.any():
                break
            i = np.flatnonzero(act)
            cc, ggx, ggy = self._g(fx[i], fy[i])
            g2 = ggx * ggx + ggy * ggy
            b = np.minimum.reduce([fx[i] - fr[0], fr[2] - fx[i], fy[i] - fr[1], fr[3] - fy[i]])
            stop = (g2 < self.gr ** 2) | (b <= 0) | (cc >= self.Fmax)
            ell[i[stop]] = np.minimum(cc[stop], self.Fmax)
            dc = 0.5 + 0.05 * cc
            mx, my = fx[i] + 0.5 * dc * ggx / g2, fy[i] + 0.5 * dc * ggy / g2
            c2, hx, hy = self._g(mx, my)
            h2 = np.maximum(hx * hx + hy * hy, self.gr ** 2)
            fx[i] += dc * hx / h2; fy[i] += dc * hy / h2
            act[i] = ~stop
        return np.minimum(ell, np.maximum(c, self.Fmax))

    def _beta(self, g2):
        lo, hi, _ = self.block
        return smoothstep((hi - np.sqrt(g2)) / (hi - lo))

    def _trace_block(self, x, y):
        """ell(X) = the level at which the blockage B(c) = int_0^c beta(|g|) dc' along the gradient line through X
        (from the route outwards) reaches B*, with beta = smoothstep((g_hi - |g|)/(g_hi - g_lo)); or the level where
        the line leaves the frame; at most F_max.  B is continuous across gradient lines, so ell is (no first-hit switch)."""
        fr = self.frame
        Bs = self.block[2]
        c, gx, gy = self._g(x, y)
        ell = np.full_like(c, self.Fmax)
        B = np.zeros_like(c)
        bx, by = x.copy(), y.copy()
        act = c > 1.0
        for it in range(200):
            if not act.any():
                break
            i = np.flatnonzero(act)
            cc, ggx, ggy = self._g(bx[i], by[i])
            g2 = ggx * ggx + ggy * ggy
            dc = np.minimum(0.5 + 0.05 * cc, cc - 0.9)
            g2c = np.maximum(g2, self.gmin ** 2)
            mx, my = bx[i] - 0.5 * dc * ggx / g2c, by[i] - 0.5 * dc * ggy / g2c
            c2, hx, hy = self._g(mx, my)
            h2 = hx * hx + hy * hy
            B[i] += self._beta(h2) * dc
            h2 = np.maximum(h2, self.gmin ** 2)
            bx[i] -= dc * hx / h2; by[i] -= dc * hy / h2
            act[i] = (cc - dc > 1.0)
        done = B >= Bs
        ell[done] = c[done]                # blocked below X: X stays
        fx, fy = x.copy(), y.copy()
        act = ~done & (c < self.Fmax)
        for it in range(400):
            if not act.any():
                break
            i = np.flatnonzero(act)
            cc, ggx, ggy = self._g(fx[i], fy[i])
            g2 = ggx * ggx + ggy * ggy
            b = np.minimum.reduce([fx[i] - fr[0], fr[2] - fx[i], fy[i] - fr[1], fr[3] - fy[i]])
            stop = (B[i] >= Bs) | (b <= 0) | (cc >= self.Fmax)
            ell[i[stop]] = np.minimum(cc[stop], self.Fmax)
            dc = 0.5 + 0.05 * cc
            g2c = np.maximum(g2, self.gmin ** 2)
            mx, my = fx[i] + 0.5 * dc * ggx / g2c, fy[i] + 0.5 * dc * ggy / g2c
            c2, hx, hy = self._g(mx, my)
            h2 = hx * hx + hy * hy
            # exact crossing level inside the step (linear in the step)
            bet = self._beta(h2)
            need = np.where(bet > 0, (Bs - B[i]) / np.maximum(bet, 1e-12), np.inf)
            hit = ~stop & (need < dc)
            ell[i[hit]] = np.minimum(cc[hit] + need[hit], self.Fmax)
            B[i] += bet * dc
            h2 = np.maximum(h2, self.gmin ** 2)
            fx[i] += dc * hx / h2; fy[i] += dc * hy / h2
            act[i] = ~stop & ~hit
        return np.minimum(ell, np.maximum(c, self.Fmax))

    def _trace_grid(self, hl):
        from scipy.interpolate import RegularGridInterpolator
        fr = self.frame
        gx = np.arange(fr[0], fr[2] + hl, hl); gy = np.arange(fr[1], fr[3] + hl, hl)
        GX, GY = np.meshgrid(gx, gy, indexing='ij')
        x, y = GX.ravel(), GY.ravel()
        c = np.sqrt(np.maximum(self.spl.ev(x, y), 0))
        ell = np.full(len(x), float(self.Fmax))
        sel = np.flatnonzero(c < self.Fmax + 3 * self.T)
        for s in range(0, len(sel), 50000):
            i = sel[s:s + 50000]
            ell[i] = self._trace(x[i], y[i]) if self.cap == 'trace' else self._trace_block(x[i], y[i])
        self.ell = RegularGridInterpolator((gx, gy), ell.reshape(GX.shape), method='linear', bounds_error=False,
                                           fill_value=float(self.Fmax))

    # --- the level map and its homotopy
    def psi(self, y, F):
        s = np.clip(y / F, 0, 1)
        return np.where(y < F, F * levelset.distortion(s, self.c0 / F, self.c1 / F), y)

    def dpsi(self, y, F):
        s = np.clip(y / F, 0, 1)
        return np.where(y < F, dist_deriv(s, self.c0 / F, self.c1 / F), 1.0)

    def fade(self, x, y, c):
        fr = self.frame
        b = np.maximum(np.minimum.reduce([x - fr[0], fr[2] - x, y - fr[1], fr[3] - y]), 0)
        T = self.T
        if self.cap in ('trace', 'blockage'):
            a1, a2 = self.Fmax, self.ell(np.column_stack([x, y]))
        else:
            a1, a2 = self.Fmax, c + b
        m = np.minimum(a1, a2)
        F = m - T * np.log(np.exp(-(a1 - m) / T) + np.exp(-(a2 - m) / T))
        F = np.maximum(F, c)                       # smin can dip below c + b = c at the border: clamp (Lipschitz)
        if self.room:
            r0, r1 = self.room
            rho = smoothstep((F - r0 * self.c1) / ((r1 - r0) * self.c1))
        else:
            rho = np.ones_like(F)
        rho = np.where(F > self.c1 * 1.0001, rho, 0.0)
        if self.kappa is not None:   # bound the compression at the fade end: d(target)/dc >= kappa there
            s0 = self.c0 / np.maximum(F, self.c1 * 1.0001); s1 = self.c1 / np.maximum(F, self.c1 * 1.0001)
            hh = 2 * (1 - s0) / (1 - s1) - 1
            rho = rho * np.minimum(1.0, (1 - self.kappa) / np.maximum(1 - 1 / hh, 1e-12))
        return np.maximum(F, self.c1 * 1.0001), rho

    def vel(self, x, y, t, yl):
        """velocity at positions (x, y), time t; yl = warm start for the level inverse (updated in place)."""
        q = np.maximum(self.spl.ev(x, y), 1e-18)
        qx = self.spl.ev(x, y, dx=1); qy = self.spl.ev(x, y, dy=1)
        c = np.sqrt(q)
        gx, gy = qx / (2 * c), qy / (2 * c)
        F, rho = self.fade(x, y, c)
        # y = H_t^-1(c) by Newton (H_t is increasing: H_t' = 1 + t rho (Psi' - 1) > 0)
        z = np.clip(yl, 0, c) if yl is not None else c.copy()
        for _ in range(self.newton):
            H = z + t * rho * (self.psi(z, F) - z) - c
            dH = 1 + t * rho * (self.dpsi(z, F) - 1)
            z = np.clip(z - H / dH, 0, np.maximum(c, F))
        z = np.where(c < F, z, c)
        if yl is not None:
            yl[:] = z
        u = rho * (self.psi(z, F) - z)
        u = np.where(c < F, u, 0.0)
        g2 = np.maximum(gx * gx + gy * gy, self.gmin ** 2)
        return u * gx / g2, u * gy / g2

    def warp(self, P, chunk=50000):
        out = P.copy()
        fr = self.frame
        inside = (P[:, 0] > fr[0]) & (P[:, 0] < fr[2]) & (P[:, 1] > fr[1]) & (P[:, 1] < fr[3])
        c = np.sqrt(np.maximum(self.spl.ev(P[:, 0], P[:, 1]), 0))
        mv = np.flatnonzero(inside & (c < self.Fmax + 3 * self.T))
        dt = 1.0 / self.N
        for s in range(0, len(mv), chunk):
            idx = mv[s:s + chunk]
            x = P[idx, 0].copy(); y = P[idx, 1].copy()
            yl = np.sqrt(np.maximum(self.spl.ev(x, y), 0))
            for k in range(self.N):
                t = k * dt
                k1 = self.vel(x, y, t, yl)
                k2 = self.vel(x + 0.5 * dt * k1[0], y + 0.5 * dt * k1[1], t + 0.5 * dt, yl.copy())
                k3 = self.vel(x + 0.5 * dt * k2[0], y + 0.5 * dt * k2[1], t + 0.5 * dt, yl.copy())
                k4 = self.vel(x + dt * k3[0], y + dt * k3[1], t + dt, yl.copy())
                x = x + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
                y = y + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
            out[idx, 0] = x; out[idx, 1] = y
        return out
