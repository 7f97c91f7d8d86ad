r"""Creeping flow on the periodic box with the nematic stress of eq. (21), in Fourier space.

Eqs. (16), (18) at phi = -1 without inertia (rho -> 0) and gravity:

.. math:: 0 = -\nabla p + \nabla\cdot(2\eta D) + \nabla\cdot\tau_n + f_s, \qquad \nabla\cdot v = 0,

with div contracting the first index, (div tau)_j = d_i tau_ij, and f_s an optional body force
(a manufactured source). With div v = 0, div(2 eta D) = eta lap v, so each Fourier mode k != 0 is

.. math:: \hat v = \frac{1}{\eta |k|^2}\Big(I - \frac{k k}{|k|^2}\Big)\hat f, \qquad
          \hat f_j = i k_i \hat\tau_{ij} + \hat f_{s,j},

and the mean velocity (k = 0) is zero: the k = 0 part of the force (zero for the divergence of a
periodic stress) is dropped, as a uniform pressure gradient would balance it.

tau_n of eq. (21) at phi = -1 is the order stress -xi [H.P + P.H - 2 P (Q:H)] + H.Q - Q.H plus
the distortion stress -L1 (d_i Q_kl)(d_j Q_kl). Two discretisations of the latter's divergence
are offered: "force" uses -H : d_j Q, equal to it up to the gradient d_j(f_LdG + f_e), which
the projection removes (so the velocity is the same); with it the discrete power of the
nematic stress is exactly minus the power that the co-rotation and the advection take from the
free energy, and the semi-discrete energy law holds to round-off. "stress" differentiates
-L1 d_iQ:d_jQ spectrally as eq. (21) writes it (the same to spectral accuracy).
"""

from __future__ import annotations

import numpy as np

from reference_solver.spectral import qtensor as qt
from reference_solver.spectral.grid import Grid

ERICKSEN_FORMS = ("force", "stress")


def project(grid: Grid, fh: np.ndarray) -> np.ndarray:
    """The divergence-free part (I - k k/|k|^2) fh of a vector transform (2, ...), mean mode zero."""
    kx, ky = grid.kx, grid.ky
    kf = (kx * fh[0] + ky * fh[1]) * grid.inv_k2
    out = np.array([fh[0] - kx * kf, fh[1] - ky * kf])
    out[:, 0, 0] = 0.0
    return out


def solve(grid: Grid, fh: np.ndarray, eta: float) -> np.ndarray:
    """Transform of the periodic Stokes velocity (2, ...) for the force transform fh (2, ...),
    filtered to the 2/3 band, mean zero (module docstring; eqs. 16, 18 without inertia)."""
    if not eta > 0:
        raise ValueError(f"viscosity eta = {eta!r} must be > 0")
    # the velocity stays in the 2/3 band of Q
    return project(grid, grid.dealias(fh)) * (grid.inv_k2 / eta)


def divergence(grid: Grid, tau_h: np.ndarray) -> np.ndarray:
    """Transform of (div tau)_j = d_i tau_ij for the in-plane block tau_h[i][j] (2, 2, ...)."""
    return np.array([grid.dx(tau_h[0, j]) + grid.dy(tau_h[1, j]) for j in range(2)])


def velocity_gradient(grid: Grid, vh: np.ndarray) -> np.ndarray:
    """(grad v)_ij = d_i v_j as a 3x3 field (zero out of plane) from the velocity transform."""
    dvx = grid.ifft(grid.dx(vh))
    dvy = grid.ifft(grid.dy(vh))
    return qt.velocity_gradient_3d(dvx, dvy)


def nematic_force(grid: Grid, Q, H, dQx, dQy, p: qt.NematicParameters, form: str = "force") -> np.ndarray:
    """Transform of the body force div tau_n (2, ...), eq. (21) at phi = -1 (module docstring).

    Q, H, dQx, dQy are 3x3 nodal fields; H is the molecular field of eq. (12)."""
    if form not in ERICKSEN_FORMS:
        raise ValueError(f"ericksen form = {form!r} must be one of {ERICKSEN_FORMS}")
    tau = qt.order_stress(Q, H, p.xi)[:2, :2]
    if form == "stress":
        tau = tau + qt.ericksen_stress(dQx, dQy, p.L1)
        return divergence(grid, grid.fft(tau))
    return divergence(grid, grid.fft(tau)) + grid.fft(qt.elastic_force(H, dQx, dQy))


def viscous_dissipation(grid: Grid, vh: np.ndarray, eta: float) -> float:
    """int 2 eta D:D dA, equal to eta int |grad v|^2 for a periodic divergence-free v."""
    return float(eta * sum(grid.spectral_norm2(d(vh[j])) for j in range(2) for d in (grid.dx, grid.dy)))
