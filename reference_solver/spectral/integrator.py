r"""ETDRK4: the fourth-order exponential time differencing Runge-Kutta scheme of Cox & Matthews
(J. Comput. Phys. 176, 430 (2002)), with the coefficients evaluated by the contour integrals of
Kassam & Trefethen (SIAM J. Sci. Comput. 26, 1214 (2005)).

For u' = L u + N(t, u) with L diagonal in Fourier space (here -Gamma L1 |k|^2, the stiff
elastic part of Gamma H, eq. 12, integrated exactly) and a step h:

.. math::
   a &= e^{Lh/2} u_n + \tfrac{h}{2}\varphi_1(Lh/2) N(t_n, u_n), \\
   b &= e^{Lh/2} u_n + \tfrac{h}{2}\varphi_1(Lh/2) N(t_n + h/2, a), \\
   c &= e^{Lh/2} a + \tfrac{h}{2}\varphi_1(Lh/2)\,(2 N(t_n + h/2, b) - N(t_n, u_n)), \\
   u_{n+1} &= e^{Lh} u_n + h\,[f_1 N_u + 2 f_2 (N_a + N_b) + f_3 N_c],

f_1 = (-4 - z + e^z (4 - 3z + z^2))/z^3, f_2 = (2 + z + e^z (z - 2))/z^3,
f_3 = (-4 - 3z - z^2 + e^z (4 - z))/z^3 at z = Lh: each is the mean over M points on a circle of
radius 1 about z (exact to round-off where the formulas cancel, near z = 0). The scheme is of
order 4 for smooth non-autonomous N; the error control of this solver is the convergence
study in h (scripts/spectral_verification.py).
"""

from __future__ import annotations

import math

import numpy as np


def _check_step(dt) -> float:
    if not isinstance(dt, (int, float, np.floating)) or not math.isfinite(dt) or dt <= 0:
        raise ValueError(f"time step dt = {dt!r} must be a finite number > 0")
    return float(dt)


class ETDRK4:
    """ETDRK4 coefficients for the diagonal linear part L (any shape) and the step dt."""

    def __init__(self, L: np.ndarray, dt: float, contour_points: int = 32):
        self.dt = _check_step(dt)
        if not isinstance(contour_points, int) or contour_points < 8:
            raise ValueError(f"contour_points = {contour_points!r} must be an integer >= 8")
        L = np.asarray(L, dtype=float)
        h = self.dt
        self.E = np.exp(L * h)
        self.E2 = np.exp(L * h / 2.0)
        r = np.exp(1j * math.pi * (np.arange(1, contour_points + 1) - 0.5) / contour_points)
        z = (L * h)[..., None] + r
        ez = np.exp(z)
        self.Qc = h * np.real(np.mean((np.exp(z / 2.0) - 1.0) / z, axis=-1))
        self.f1 = h * np.real(np.mean((-4.0 - z + ez * (4.0 - 3.0 * z + z * z)) / z**3, axis=-1))
        self.f2 = h * np.real(np.mean((2.0 + z + ez * (z - 2.0)) / z**3, axis=-1))
        self.f3 = h * np.real(np.mean((-4.0 - 3.0 * z - z * z + ez * (4.0 - z)) / z**3, axis=-1))

    def step(self, N, t: float, u: np.ndarray) -> np.ndarray:
        """u(t + dt) from u(t) for u' = L u + N(t, u) (module docstring)."""
        h = self.dt
        Nu = N(t, u)
        a = self.E2 * u + self.Qc * Nu
        Na = N(t + h / 2.0, a)
        b = self.E2 * u + self.Qc * Na
        Nb = N(t + h / 2.0, b)
        c = self.E2 * a + self.Qc * (2.0 * Nb - Nu)
        Nc = N(t + h, c)
        return self.E * u + self.f1 * Nu + 2.0 * self.f2 * (Na + Nb) + self.f3 * Nc


def steps_for(t0: float, t_end: float, dt: float) -> int:
    """The number of steps dt from t0 to t_end; t_end - t0 must be a whole number of steps."""
    dt = _check_step(dt)
    if not (math.isfinite(t0) and math.isfinite(t_end)) or t_end < t0:
        raise ValueError(f"time interval [{t0!r}, {t_end!r}] must be finite with t_end >= t0")
    n = round((t_end - t0) / dt)
    if abs(n * dt - (t_end - t0)) > 1e-9 * max(1.0, abs(t_end)):
        raise ValueError(f"t_end - t0 = {t_end - t0!r} must be a whole number of steps dt = {dt!r}")
    return int(n)


def integrate(system, uh: np.ndarray, t0: float, t_end: float, dt: float, callback=None):
    """(t, u) at t_end from u(t0) = uh by ETDRK4 with the fixed step dt, for a system with
    ``linear`` (the diagonal L) and ``nonlinear(t, u)``. ``callback(t, u)`` runs after every step
    (and at t0); returning False stops the integration there."""
    n = steps_for(t0, t_end, dt)
    scheme = ETDRK4(system.linear, dt)
    t, u = float(t0), uh
    if callback is not None and callback(t, u) is False:
        return t, u
    for k in range(n):
        u = scheme.step(system.nonlinear, t, u)
        t = t0 + (k + 1) * dt
        if not np.all(np.isfinite(u)):
            raise FloatingPointError(f"the solution is not finite at t = {t:.6g} (dt = {dt:g} too large?)")
        if callback is not None and callback(t, u) is False:
            break
    return t, u
