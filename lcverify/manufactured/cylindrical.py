"""Strong forms in cylindrical coordinates, written by hand from the textbook formulas.

An independent derivation, used only to test the Cartesian route of :mod:`lcverify.manufactured.geometry`
(and through it every reduced operator a solver uses). Axisymmetric, no swirl; coordinates
(r, z) = (S0, S1).
"""

from __future__ import annotations

import sympy as sp

from lcverify.manufactured.geometry import S0, S1

r, z = S0, S1


def scalar_laplacian(f):
    """(1/r) d_r (r d_r f) + d_zz f."""
    return sp.diff(r * sp.diff(f, r), r) / r + sp.diff(f, z, 2)


def vector_laplacian(ur, uz):
    """(lap u_r - u_r/r^2, lap u_z): the hoop term u_r/r^2 comes from d_theta e_r = e_theta."""
    return [scalar_laplacian(ur) - ur / r**2, scalar_laplacian(uz)]


def divergence(ur, uz):
    """(1/r) d_r (r u_r) + d_z u_z."""
    return sp.diff(r * ur, r) / r + sp.diff(uz, z)


def div_symmetric_tensor(Trr, Trz, Tzz, Ttt):
    """div T for a symmetric T with T_r th = T_z th = 0:
    r: d_r T_rr + d_z T_rz + (T_rr - T_thth)/r;  z: d_r T_rz + d_z T_zz + T_rz/r."""
    return [sp.diff(Trr, r) + sp.diff(Trz, z) + (Trr - Ttt) / r, sp.diff(Trz, r) + sp.diff(Tzz, z) + Trz / r]
