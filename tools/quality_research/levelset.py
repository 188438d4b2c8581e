"""Candidate C: level-set flow of a smooth route distance field.

d_s(P) = (3/4 * Phi5(P))^(-1/4),  Phi5(P) = sum_segments  int_seg |P-x|^-5 ds  +  sum_vertices c_v |P-V|^-4
(exact distance for an infinite straight line; the vertex terms stop d_s from over-estimating at route ends
and on the outside of turns).  P moves along the flow dP/dc = g/|g|^2 (g = grad d_s) from level c = d_s(P)
to level Psi(c) (Psi = F * D(c/F; c0/F, c1/F) for c < F, identity beyond): level sets go to level sets,
the map is one-to-one by construction (as long as g != 0 on the way)."""
import numpy as np
np.seterr(all='ignore')

TINY = 1e-300


def distortion(s, s0, s1):
    s = np.asarray(s, float)
    e = (s0 - s1) / s0 ** 2; f = 2 * s1 / s0 - 1
    g = (s0 - s1) / (1 - s1) ** 2; h = 2 * (1 - s0) / (1 - s1) - 1
    x = 1 - s
    lo = e * s * s + f * s
    hi = 1 - 2 * x / (h + np.sqrt(np.maximum(h * h + 4 * g * x, 0)))
    return np.where(s <= s0, lo, hi)


def _tail(x, r2, rho):
    """int_{t<=x} ((x-t)^2 + r^2)^-5/2 dt style primitive, F(x) for x>=0 in stable form; returns F(x) = int_0^x."""
    # F(x) = (3u - u^3)/(3 r^4), u = x/rho; stable for x >= 0: F = 2/(3 r^4) - (3 q^2 - r^2 q^3)/3, q = 1/(rho(rho+x))
    q = 1.0 / (rho * (rho + x))
    return q, (3 * q * q - r2 * q ** 3) / 3.0


def seg_phi5(px, py, A, B):
    """sum over segments of int |P-x|^-5 ds; px,py (n,), A,B (m,2). Returns (n,) and min r2-inside flag."""
    AB = B - A
    L = np.hypot(AB[:, 0], AB[:, 1])
    u = AB / L[:, None]
    dx = px[:, None] - A[None, :, 0]; dy = py[:, None] - A[None, :, 1]
    lam = dx * u[None, :, 0] + dy * u[None, :, 1]
    r2 = np.maximum(dx * dx + dy * dy - lam * lam, 0.0)
    rhoA = np.sqrt(dx * dx + dy * dy)
    bx = px[:, None] - B[None, :, 0]; by = py[:, None] - B[None, :, 1]
    rhoB = np.sqrt(bx * bx + by * by)
    lb = lam - L[None]                # position relative to B
    # G(x) := 2/(3r^4) - F(|x|) = tail beyond |x| (stable), for a half-line part
    qA = 1.0 / np.maximum(rhoA * (rhoA + np.abs(lam)), TINY); tA = (3 * qA * qA - r2 * qA ** 3) / 3.0
    qB = 1.0 / np.maximum(rhoB * (rhoB + np.abs(lb)), TINY); tB = (3 * qB * qB - r2 * qB ** 3) / 3.0
    inside = (lam > 0) & (lb < 0)
    with np.errstate(divide='ignore', invalid='ignore'):
        full = 4.0 / (3.0 * r2 * r2)
        val = np.where(inside, full - tA - tB, np.abs(tA - tB))
    val = np.where(inside & (r2 <= 0), np.inf, val)
    return val.sum(1)


class LevelSetModel:
    def __init__(self, frame, routes, W0=8., W1=40., F=200., K=4, k_lo=0.84, k_hi=1.0, vertex_terms=True,
                 frame_margin=0.9, fade='frame', ridge=True, gmin=0.5, room=(1.5, 2.5)):
        self.room = room
        self.gmin = gmin
        self.fade = fade
        self.frame = frame
        self.w0, self.w1 = W0 / 2, W1 / 2
        A = np.concatenate([r[:-1] for r in routes]); B = np.concatenate([r[1:] for r in routes])
        ok = np.hypot(*(B - A).T) > 1e-9
        self.A, self.B = A[ok], B[ok]
        self.K = K
        # vertex terms
        V, c = [], []
        if vertex_terms:
            for r in routes:
                for i in range(len(r)):
                    if i == 0 or i == len(r) - 1:
                        e = (r[1] - r[0]) if i == 0 else (r[-2] - r[-1])
                        b = -e / np.hypot(*e)
                    else:
                        e1 = r[i - 1] - r[i]; e2 = r[i + 1] - r[i]
                        e1 /= np.hypot(*e1); e2 /= np.hypot(*e2)
                        s = e1 + e2
                        if np.hypot(*s) < 1e-6:
                            continue  # straight
                        b = -s / np.hypot(*s)
                    V.append(r[i]); c.append(b)
        self.V = np.array(V).reshape(-1, 2); self.cv = np.zeros(len(self.V))
        if len(self.V):
            # c_v so that at V + rho0*b the field equals the straight-line value (d_s = rho0)
            for rho0 in (self.w0, self.w1):
                P = self.V + rho0 * np.array(c)
                phi = seg_phi5(P[:, 0], P[:, 1], self.A, self.B)
                need = 4.0 / (3.0 * rho0 ** 4) - phi
                self.cv = np.maximum(self.cv, need * rho0 ** 4)
        # Psi: maps c0 = k_lo*w0 -> c1 = k_hi*w1, fades out at F (<= frame_margin * distance route-frame)
        allr = np.concatenate(routes)
        dfr = min((allr[:, 0] - frame[0]).min(), (frame[2] - allr[:, 0]).min(), (allr[:, 1] - frame[1]).min(), (frame[3] - allr[:, 1]).min())
        self.F = F if fade == 'frame' else min(F, frame_margin * dfr)
        self.c0 = k_lo * self.w0; self.c1 = k_hi * self.w1
        # along-route position of every segment start (per route, offset so that different routes are 'far')
        al = []
        off = 0.0
        for r in routes:
            L = np.hypot(*np.diff(r, axis=0).T)
            cum = np.concatenate([[0], np.cumsum(L)])
            al.append(off + cum[:-1][L > 1e-9]); off += cum[-1] + 1e7
        self.al = np.concatenate(al)
        self.ridge = ridge

    def ridge_level(self, px, py):
        """(d1 + d2)/2: d1 = distance to the nearest route point, d2 = distance to the nearest route point
        farther than 3*d1 + 2*w1 along the route from it (the other leg of a pocket): the level of the ridge
        between them (exact for two parallel legs)."""
        A, B = self.A, self.B
        AB = B - A; L2 = (AB ** 2).sum(1); L = np.sqrt(L2)
        dx = px[:, None] - A[None, :, 0]; dy = py[:, None] - A[None, :, 1]
        t = np.clip((dx * AB[None, :, 0] + dy * AB[None, :, 1]) / L2[None], 0, 1)
        qx = dx - t * AB[None, :, 0]; qy = dy - t * AB[None, :, 1]
        d = np.sqrt(qx * qx + qy * qy)
        j = d.argmin(1); n = np.arange(len(px))
        d1 = d[n, j]
        s1 = self.al[j] + t[n, j] * L[j]
        sj = self.al[None] + t * L[None]
        far = np.abs(sj - s1[:, None]) > 3 * d1[:, None] + 2 * self.w1
        d2 = np.where(far, d, np.inf).min(1)
        return 0.5 * (d1 + d2)

    def field(self, px, py):
        phi = seg_phi5(px, py, self.A, self.B)
        if len(self.V):
            dx = px[:, None] - self.V[None, :, 0]; dy = py[:, None] - self.V[None, :, 1]
            with np.errstate(divide='ignore'):
                phi = phi + (self.cv[None] / (dx * dx + dy * dy) ** 2).sum(1)
        with np.errstate(divide='ignore'):
            return (0.75 * phi) ** -0.25

    def grad(self, px, py, d=None, h=1e-3):
        if d is None:
            d = self.field(px, py)
        hh = h * np.maximum(d, 0.05)
        gx = (self.field(px + hh, py) - self.field(px - hh, py)) / (2 * hh)
        gy = (self.field(px, py + hh) - self.field(px, py - hh)) / (2 * hh)
        return gx, gy

    def fadelen(self, x, y, c):
        if self.fade != 'frame':
            F = np.full_like(c, self.F)
            return np.minimum(F, self.ridge_level(x, y)) if self.ridge else F
        fr = self.frame
        b = np.minimum.reduce([x - fr[0], fr[2] - x, y - fr[1], fr[3] - y])
        F = np.minimum(self.F, c + np.maximum(b, 0))
        if self.ridge:
            F = np.minimum(F, self.ridge_level(x, y))
        return F

    def psi(self, c, F=None):
        F = self.F if F is None else F
        ok = self.c1 / F < 1
        F = np.where(ok, F, 1e9)
        s = np.minimum(c / F, 1.0)
        return np.where(ok & (c < F), F * distortion(s, self.c0 / F, self.c1 / F), c)

    def vel(self, px, py):
        gx, gy = self.grad(px, py)
        g2 = np.maximum(gx * gx + gy * gy, self.gmin ** 2)  # clamp near critical points (ridges between legs)
        return gx / g2, gy / g2

    def warp(self, P, chunk=4000):
        out = P.copy()
        fr = self.frame
        for s in range(0, len(P), chunk):
            px = P[s:s + chunk, 0].copy(); py = P[s:s + chunk, 1].copy()
            c = self.field(px, py)
            inside = (px > fr[0]) & (px < fr[2]) & (py > fr[1]) & (py < fr[3])
            mv = inside & (c > 0) & (c < self.F) & np.isfinite(c)
            if not mv.any():
                continue
            x, y, c = px[mv], py[mv], c[mv]
            Fp = self.fadelen(x, y, c)
            tgt = self.psi(c, Fp)
            if self.room:  # no room for the corridor (acute wedge between legs): fade the shift out smoothly
                t = np.clip((Fp - self.room[0] * self.c1) / ((self.room[1] - self.room[0]) * self.c1), 0, 1)
                tgt = c + (tgt - c) * t * t * (3 - 2 * t)
            dc = (tgt - c) / self.K
            for k in range(self.K):  # RK2 (midpoint) in the level variable
                vx, vy = self.vel(x, y)
                mx, my = x + 0.5 * dc * vx, y + 0.5 * dc * vy
                vx, vy = self.vel(mx, my)
                x, y = x + dc * vx, y + dc * vy
            for it in range(2):  # Newton polish onto the target level
                cc = self.field(x, y)
                vx, vy = self.vel(x, y)
                corr = np.clip(tgt - cc, -1, 1)
                x, y = x + corr * vx, y + corr * vy
            px[mv] = x; py[mv] = y
            out[s:s + chunk, 0] = px; out[s:s + chunk, 1] = py
        return out
