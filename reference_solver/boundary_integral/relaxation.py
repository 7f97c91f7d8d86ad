r"""Relaxation of a drop from an ellipse or a spheroid: time integration, D(t) and its decay rate.

The shape (the N interface points of :class:`~reference_solver.boundary_integral.planar.PlanarDrop`
or :class:`~reference_solver.boundary_integral.axisymmetric.AxisymmetricDrop`) is advanced by
scipy's adaptive explicit Runge-Kutta pair (Dormand-Prince 5(4), ``solve_ivp(method="RK45")``)
with relative tolerance ``rtol`` and absolute tolerance ``rtol * 1e-2`` on the coordinates
(lengths in units of R). D(t) = (b - a)/(b + a) is read at the requested times from the
integrator's dense output. Units: lengths R (the equivalent radius, 1), times eta_host R / sigma.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from lcverify.theory.retraction import shape_amplitude
from reference_solver.boundary_integral.inputs import (
    check_D0,
    check_geometry,
    check_rtol,
    check_times,
)


def make_drop(geometry: str, viscosity_ratio: float, n_points: int):
    """The drop discretisation object of ``geometry`` (PlanarDrop or AxisymmetricDrop)."""
    if check_geometry(geometry) == "planar":
        from reference_solver.boundary_integral.planar import PlanarDrop

        return PlanarDrop(viscosity_ratio, n_points)
    from reference_solver.boundary_integral.axisymmetric import AxisymmetricDrop

    return AxisymmetricDrop(viscosity_ratio, n_points)


@dataclass(frozen=True)
class Relaxation:
    """A computed relaxation: D and the area (planar) or volume (axisymmetric) at ``times``.

    ``shapes`` (len(times), N, 2): the interface points, (x0, x1) planar, (r, z) axisymmetric;
    ``nfev``: right-hand-side evaluations; ``size0``: the exact initial area (pi) or volume (4 pi/3).
    """

    geometry: str
    viscosity_ratio: float
    n_points: int
    rtol: float
    times: np.ndarray
    D: np.ndarray
    size: np.ndarray
    shapes: np.ndarray
    nfev: int
    size0: float

    @property
    def size_drift(self) -> np.ndarray:
        """(area or volume - exact initial value) / exact initial value at ``times``."""
        return self.size / self.size0 - 1.0


def relax(geometry, D0, viscosity_ratio, times, n_points=None, rtol=1e-9) -> Relaxation:
    """Integrate the drop from the ellipse/spheroid of deformation D0 and return the :class:`Relaxation`.

    ``n_points`` defaults to 128 (planar) or 64 (axisymmetric); see :func:`deformation_history`.
    """
    geometry = check_geometry(geometry)
    D0 = check_D0(D0)
    t = check_times(times)
    rtol = check_rtol(rtol)
    if n_points is None:
        n_points = 128 if geometry == "planar" else 64
    drop = make_drop(geometry, viscosity_ratio, n_points)
    y0 = drop.initial_shape(D0).reshape(-1)
    if t[-1] == 0.0:  # nothing to integrate
        shapes, nfev = np.broadcast_to(y0, (t.size, y0.size)).reshape(t.size, drop.N, 2), 0
    else:
        sol = solve_ivp(
            drop.rhs, (0.0, float(t[-1])), y0, method="RK45", t_eval=t, rtol=rtol, atol=1e-2 * rtol
        )
        if not sol.success:
            raise RuntimeError(f"time integration failed: {sol.message}")
        shapes, nfev = sol.y.T.reshape(t.size, drop.N, 2), sol.nfev
    D = np.array([drop.deformation(X) for X in shapes])
    size = np.array([drop.size(X) for X in shapes])
    size0 = math.pi if geometry == "planar" else 4.0 * math.pi / 3.0
    return Relaxation(geometry, drop.lam, drop.N, rtol, t, D, size, shapes, nfev, size0)


def deformation_history(geometry, D0, viscosity_ratio, times, n_points=None, rtol=1e-9) -> np.ndarray:
    """D(t) = (b - a)/(b + a) at ``times`` for a drop released at rest from deformation D0.

    ``geometry`` "planar" (ellipse, a b = 1) or "axisymmetric" (spheroid, a^2 b = 1, b along the
    axis); ``D0`` in (-0.5, 0.5); ``viscosity_ratio`` in [0.1, 10]; ``times`` >= 0, non-decreasing,
    in eta_host R / sigma; ``n_points`` the interface points (planar: multiple of 4 in [16, 1024],
    default 128; axisymmetric: [8, 128], default 64); ``rtol`` the Runge-Kutta relative tolerance
    in [1e-13, 1e-3].
    """
    return relax(geometry, D0, viscosity_ratio, times, n_points, rtol).D


def relaxation_rate(times, D, geometry, t_min=0.0, t_max=math.inf) -> float:
    r"""The decay rate k = -d ln|delta|/dt of the linear mode: least squares over [t_min, t_max].

    delta = :func:`lcverify.theory.retraction.shape_amplitude` (D, geometry): D itself (planar),
    4 D / (3 - D) (axisymmetric, r = R (1 + delta P_2(cos theta))). Fitting ln|delta| rather than
    ln|D| removes the kinematic O(delta) bias of D = 3 delta / (4 + delta); what is left is the
    dynamics' own nonlinearity, O(delta) axisymmetric (prolate and oblate drops are no mirror
    images) and O(delta^2) planar. Hence start the window late (small delta), or average the
    rates of D0 and -D0, which cancels the O(delta) term. Linear theory gives k = 1/tau
    (:mod:`lcverify.theory.retraction`). Needs three or more samples in the window, all of one
    sign of D.
    """
    t = check_times(times)
    D = np.asarray(D, dtype=float)
    if D.shape != t.shape:
        raise ValueError(f"D has shape {D.shape}, times {t.shape}: they must match")
    sel = (t >= t_min) & (t <= t_max)
    if sel.sum() < 3:
        raise ValueError(f"[t_min, t_max] = [{t_min}, {t_max}] holds fewer than 3 samples")
    if not (np.all(D[sel] > 0) or np.all(D[sel] < 0)):
        raise ValueError("D must keep one sign (and not vanish) over [t_min, t_max]")
    delta = shape_amplitude(D[sel], check_geometry(geometry))
    return float(-np.polyfit(t[sel], np.log(np.abs(delta)), 1)[0])
