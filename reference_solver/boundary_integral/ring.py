r"""Ring kernels: the free-space Stokeslet and stresslet integrated over the azimuth.

A target point (z_0, s_0) and a source ring (z, s) (axial, radial coordinates), dz = z - z_0,
dr = s - s_0, v = 1 - cos(phi), and

    r^2(phi) = dz^2 + dr^2 + 2 s s_0 v,        V_mp = int_0^{2 pi} v^p / r^m dphi,

for (m, p) in (1, 0..1), (3, 0..2), (5, 0..3). The powers of v rather than of cos(phi) (C.
Pozrikidis, *Boundary Integral and Singularity Methods for Linearized Viscous Flow*, CUP 1992,
section 2.4, writes the kernels with cos^n) keep every term of a kernel of the size of the
kernel itself as the target approaches the ring (dz, dr -> 0), where the cos^n forms cancel
terms of order 1/d^4 down to ln d.

Moments. With rho^2 = dz^2 + (s + s_0)^2, k^2 = 4 s s_0 / rho^2, m_1 = 1 - k^2 = (dz^2 + dr^2)/rho^2,
phi = pi - 2 psi gives r^2 = rho^2 Delta^2, Delta^2 = 1 - k^2 sin^2 psi, v = (2/k^2)(Delta^2 - m_1):

    V_mp = (4 / rho^m) (2/k^2)^p sum_j C(p, j) (-m_1)^(p-j) J_(m-2j),    J_q = int_0^{pi/2} Delta^-q dpsi,
    J_-1 = E(k),   J_1 = K(k),   J_3 = E / m_1,   J_5 = [2 (2 - k^2) E - m_1 K] / (3 m_1^2)

(complete elliptic integrals of parameter k^2, K by scipy's ellipkm1(m_1), accurate as m_1 -> 0;
J_5 from J_(q+2) = J_q + (2 k^2 / q) dJ_q/d(k^2) and dE/d(k^2) = (E - K) / (2 k^2)).
For k^2 < K2_SPLIT (a ring near the axis or far away) the powers of
1/k^2 cancel; there the integrand is analytic in |Im phi| < 2 acosh(1/k) and the periodic
trapezoid rule on N_PHI points is used (error ~ exp(-2.4 N_PHI) at the split).

Kernels (3D Stokeslet G_ij = delta_ij/|x^| + x^_i x^_j/|x^|^3, stresslet T_ijk = -6 x^_i x^_j x^_k/|x^|^5,
x^ = x - x_0; a ring density g = (g_r, g_z) means the 3D field g_r e_r(phi) + g_z e_z):

    int_ring G . g s dphi = M . g,     M_zz = s (V10 + dz^2 V30),     M_zr = s dz (dr V30 + s_0 V31),
                                       M_rz = s dz (dr V30 - s V31),
                                       M_rr = s (V10 - V11 + dr^2 (V30 - V31) - s s_0 V32);
    int_ring u . T . n s dphi = Q . u, Q_ab = -6 s int A_b N X_a / r^5 dphi,
        N = n_z dz + n_r dr + n_r s_0 v,   A_z = X_z = dz,   A_r = dr + s_0 v,   X_r = dr - s v.

For the constant Cartesian vector e_r(x_0) (not the ring field e_r(phi)) A_r becomes dr - s v;
QD_a = -6 s int (s + s_0) v N X_a / r^5 dphi is the difference of the two (the r column of
Q - Q~), bounded at the target, with limit 12 n_r / s_0 (radial component) at dz = dr = 0.
"""

from __future__ import annotations

from math import comb

import numpy as np
from scipy.special import ellipe, ellipkm1

K2_SPLIT = 0.3
N_PHI = 24
SL_ORDERS = ((1, 0), (1, 1), (3, 0), (3, 1), (3, 2))
DL_ORDERS = ((5, 0), (5, 1), (5, 2), (5, 3))


def _elliptic(dz, dr, sig0, orders):
    sig = sig0 + dr
    rho2 = dz**2 + (sig + sig0) ** 2
    m1 = (dz**2 + dr**2) / rho2
    k2 = 1.0 - m1  # not 4 s s_0 / rho^2, which rounds above 1 as m_1 -> 0
    K = ellipkm1(m1)
    E = ellipe(k2)
    J = {-1: E, 1: K, 3: E / m1}
    if any(m == 5 for m, _ in orders):
        J[5] = (2.0 * (2.0 - k2) * E - m1 * K) / (3.0 * m1**2)
    out = {}
    for m, p in orders:
        acc = sum(comb(p, j) * (-m1) ** (p - j) * J[m - 2 * j] for j in range(p + 1))
        out[(m, p)] = 4.0 * (2.0 / k2) ** p * acc / np.sqrt(rho2) ** m
    return out


def _trapezoid(dz, dr, sig0, orders):
    # v(phi) is even: nodes 0..pi with weights 1, 2, ..., 2, 1 (times 2 pi / N_PHI)
    phi = 2.0 * np.pi * np.arange(N_PHI // 2 + 1) / N_PHI
    w = np.full(phi.size, 4.0 * np.pi / N_PHI)
    w[0] = w[-1] = 2.0 * np.pi / N_PHI
    v = 1.0 - np.cos(phi)
    sig = sig0 + dr
    r2 = (dz**2 + dr**2)[:, None] + 2.0 * (sig * sig0)[:, None] * v[None, :]
    inv_r = 1.0 / np.sqrt(r2)
    out = {}
    for m in sorted({m for m, _ in orders}):
        ps = [p for mm, p in orders if mm == m]
        vals = inv_r**m @ np.stack([v**p * w for p in ps], axis=1)
        out.update({(m, p): vals[:, k] for k, p in enumerate(ps)})
    return out


def moments(dz, dr, sig0, orders):
    """{(m, p): V_mp} for arrays dz, dr = s - s_0, s_0 > 0 (one shape); s = s_0 + dr >= 0.

    Non-finite at dz = dr = 0 (the target on the ring); callers keep such pairs out.
    """
    dz, dr, sig0 = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (dz, dr, sig0)))
    shape = dz.shape
    dz, dr, sig0 = dz.ravel(), dr.ravel(), sig0.ravel()
    sig = sig0 + dr
    k2 = 4.0 * sig * sig0 / (dz**2 + (sig + sig0) ** 2)
    near = k2 >= K2_SPLIT
    out = {key: np.empty(dz.size) for key in orders}
    for sel, rule in ((near, _elliptic), (~near, _trapezoid)):
        if sel.any():
            for key, val in rule(dz[sel], dr[sel], sig0[sel], orders).items():
                out[key][sel] = val
    return {key: val.reshape(shape) for key, val in out.items()}


def single_layer_kernel(dz, dr, sig0, V=None) -> np.ndarray:
    """M (..., 2, 2), components ordered (r, z): int_ring G . g s dphi = M . g.

    ``V``: the moments SL_ORDERS if already computed (:func:`moments`).
    """
    V = moments(dz, dr, sig0, SL_ORDERS) if V is None else V
    sig = sig0 + dr
    M = np.empty(dz.shape + (2, 2))
    M[..., 1, 1] = sig * (V[1, 0] + dz**2 * V[3, 0])
    M[..., 1, 0] = sig * dz * (dr * V[3, 0] + sig0 * V[3, 1])
    M[..., 0, 1] = sig * dz * (dr * V[3, 0] - sig * V[3, 1])
    M[..., 0, 0] = sig * (V[1, 0] - V[1, 1] + dr**2 * (V[3, 0] - V[3, 1]) - sig * sig0 * V[3, 2])
    return M


def _contract(poly, V):
    """sum_p poly[p] V_5p for a coefficient list in powers of v."""
    return sum(c * V[5, p] for p, c in enumerate(poly))


def _mul(p, q):
    out = [0.0] * (len(p) + len(q) - 1)
    for i, a in enumerate(p):
        for j, b in enumerate(q):
            out[i + j] = out[i + j] + a * b
    return out


def double_layer_kernel(dz, dr, sig0, n_r, n_z, V=None):
    """(Q (..., 2, 2), QD (..., 2)), components (r, z); n = (n_r, n_z) the normal at the source.

    ``V``: the moments DL_ORDERS if already computed (:func:`moments`).
    """
    V = moments(dz, dr, sig0, DL_ORDERS) if V is None else V
    sig = sig0 + dr
    Npol = [n_z * dz + n_r * dr, n_r * sig0]
    Xpol = ([dr, -sig], [dz])
    Apol = ([dr, sig0], [dz])
    Q = np.empty(dz.shape + (2, 2))
    QD = np.empty(dz.shape + (2,))
    for a in (0, 1):
        NX = _mul(Npol, Xpol[a])
        for b in (0, 1):
            Q[..., a, b] = -6.0 * sig * _contract(_mul(Apol[b], NX), V)
        QD[..., a] = -6.0 * sig * (sig + sig0) * _contract(_mul([0.0, 1.0], NX), V)
    return Q, QD
