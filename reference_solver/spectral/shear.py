r"""A uniform nematic in an imposed simple shear v = (gdot y, 0, 0): eq. (11) becomes the ODE

.. math:: \frac{dQ}{dt} = S(\nabla v, Q) + \Gamma M(Q), \qquad (\nabla v)_{yx} = \partial_y v_x = \dot\gamma,

(S of eq. 15, M of eq. 12; a uniform Q has no gradients, so neither advection nor L1 enters).
It is integrated with the pointwise terms of :mod:`qtensor` (the ones the spectral right-hand
side uses) by scipy's LSODA (Adams/BDF switching, rtol 1e-11). The director is the in-plane
eigenvector of the largest eigenvalue of Q, its angle th from the flow direction;
q = sqrt(3/2 Q:Q) (Sec. II A).

Reference (lcverify.theory.shear): with lambda = xi (q + 2)/(3 q), an aligning nematic
(|lambda| > 1) settles at the Leslie angle cos 2 th_L = 1/lambda; a tumbling one turns with the
period T = 2 pi / (gdot sqrt(1 - lambda^2)). The theory keeps q fixed and Q uniaxial; the ODE
lets shear change q and make Q biaxial, by O(gdot / (Gamma |A|)), so the two agree as
gdot -> 0.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from lcverify.theory.shear import tumbling_period as theory_period
from reference_solver.spectral import qtensor as qt


def _uniaxial(q: float, th: float) -> np.ndarray:
    """(Q_xx, Q_xy, Q_yy) of q (n n - I/3), n = (cos th, sin th, 0)."""
    n = np.array([math.cos(th), math.sin(th)])
    return np.array([q * (n[0] ** 2 - 1.0 / 3.0), q * n[0] * n[1], q * (n[1] ** 2 - 1.0 / 3.0)])


def shear_gradient(shear_rate: float) -> np.ndarray:
    """(grad v)_ij = d_i v_j of v = (gdot y, 0, 0): the single entry (y, x)."""
    G = np.zeros((3, 3))
    G[1, 0] = shear_rate
    return G


def _solve(params: qt.NematicParameters, shear_rate: float, t_end: float, theta0: float, t_eval=None):
    if not (math.isfinite(shear_rate) and shear_rate != 0.0):
        raise ValueError(f"shear_rate = {shear_rate!r} must be finite and non-zero")
    if not (math.isfinite(t_end) and t_end > 0):
        raise ValueError(f"t_end = {t_end!r} must be a finite number > 0")
    G = shear_gradient(shear_rate)

    def rhs(t, y):
        return qt.components(qt.uniform_rate(qt.embed(y), G, params))

    y0 = _uniaxial(params.q_e, theta0)
    sol = solve_ivp(
        rhs, (0.0, t_end), y0, method="LSODA", rtol=1e-11, atol=1e-13, t_eval=t_eval, dense_output=True
    )
    if not sol.success:
        raise RuntimeError(f"the uniform-shear ODE failed: {sol.message}")
    return sol


def integrate_uniform(
    params: qt.NematicParameters, shear_rate: float, t_end: float, theta0: float = 0.3, samples: int = 4001
):
    """(t, q(t)) of the ODE of the module docstring from q_e (n n - I/3) at angle theta0;
    q(t) as the components (Q_xx, Q_xy, Q_yy), shape (samples, 3)."""
    if not isinstance(samples, int) or samples < 2:
        raise ValueError(f"samples = {samples!r} must be an integer >= 2")
    sol = _solve(params, shear_rate, t_end, theta0, np.linspace(0.0, t_end, samples))
    return sol.t, sol.y.T


def director_angle(q: np.ndarray) -> np.ndarray:
    """Angle (from x) of the in-plane eigenvector of the largest eigenvalue of Q, in (-pi/2, pi/2]."""
    q = np.atleast_2d(q)
    return 0.5 * np.arctan2(2.0 * q[:, 1], q[:, 0] - q[:, 2])


def scalar_order(q: np.ndarray) -> np.ndarray:
    """q = sqrt(3/2 Q:Q) with the 3x3 Frobenius product (Q_xy twice, Q_zz = -(Q_xx + Q_yy))."""
    q = np.atleast_2d(q)
    return np.sqrt(1.5 * (q[:, 0] ** 2 + 2.0 * q[:, 1] ** 2 + q[:, 2] ** 2 + (q[:, 0] + q[:, 2]) ** 2))


def steady_angle(params: qt.NematicParameters, shear_rate: float, t_end: float) -> tuple[float, float]:
    """(th, q) at t_end, by which an aligning nematic has settled (the caller picks t_end)."""
    t, q = integrate_uniform(params, shear_rate, t_end, samples=2)
    return float(director_angle(q[-1])[0]), float(scalar_order(q[-1])[0])


def tumbling_period(params: qt.NematicParameters, shear_rate: float, periods: int = 3) -> tuple[float, float]:
    """(T, mean q) of a tumbling nematic: the mean time for the director to turn by pi, over
    ``periods`` turns after the first; the crossings of the unwrapped angle are found by Brent's
    method on the integrator's dense output."""
    if not isinstance(periods, int) or periods < 1:
        raise ValueError(f"periods = {periods!r} must be an integer >= 1")
    estimate = theory_period(params.xi, params.q_e, shear_rate)
    if not math.isfinite(estimate):
        raise ValueError(f"xi = {params.xi!r} does not tumble at q_e = {params.q_e:.4g}")
    t_end = (periods + 1.5) * estimate
    samples = 64 * (periods + 2) + 1
    t = np.linspace(0.0, t_end, samples)
    sol = _solve(params, shear_rate, t_end, 0.3, t)
    th = np.unwrap(2.0 * director_angle(sol.y.T)) / 2.0
    sense = -np.sign(shear_rate)  # the vorticity of gdot > 0 turns the director clockwise
    turned = sense * (th - th[0])
    crossings = []
    for k in range(1, periods + 2):
        i = int(np.argmax(turned >= k * math.pi))
        if turned[i] < k * math.pi:
            raise RuntimeError("the director did not complete the expected turns")
        # near the crossing the unwrapped angle differs from the wrapped one by a constant
        offset = turned[i] - sense * (director_angle(sol.y[:, i])[0] - th[0])

        def f(s, offset=offset, k=k):
            return sense * (director_angle(sol.sol(s))[0] - th[0]) + offset - k * math.pi

        crossings.append(brentq(f, t[i - 1], t[i], xtol=1e-12 * t_end))
    period = float(np.mean(np.diff(crossings)))
    return period, float(np.mean(scalar_order(sol.y.T)))
