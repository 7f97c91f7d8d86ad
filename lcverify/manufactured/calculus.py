"""Cartesian differential operators on sympy fields (nested lists, as in lcverify.model.tensor).

Index conventions are the model's: ``grad(v)[i][j] = d_i v_j``, ``grad(Q)[i][j][k] = d_i Q_jk``,
and every divergence contracts the first index.
"""

from __future__ import annotations

import sympy as sp

X, Y, Z, TIME = sp.symbols("x y z t", real=True)
CARTESIAN = (X, Y, Z)
_R = range(3)


def grad_scalar(f):
    return [sp.diff(f, c) for c in CARTESIAN]


def grad_vector(v):
    """(grad v)_ij = d_i v_j."""
    return [[sp.diff(v[j], CARTESIAN[i]) for j in _R] for i in _R]


def grad_tensor(Q):
    """(grad Q)_ijk = d_i Q_jk."""
    return [[[sp.diff(Q[j][k], CARTESIAN[i]) for k in _R] for j in _R] for i in _R]


def div_vector(v):
    return sum(sp.diff(v[i], CARTESIAN[i]) for i in _R)


def div_tensor(Tt):
    """(div T)_j = d_i T_ij."""
    return [sum(sp.diff(Tt[i][j], CARTESIAN[i]) for i in _R) for j in _R]


def div_third(F):
    """(div F)_jk = d_i F_ijk."""
    return [[sum(sp.diff(F[i][j][k], CARTESIAN[i]) for i in _R) for k in _R] for j in _R]


def laplacian(f):
    return sum(sp.diff(f, c, 2) for c in CARTESIAN)


def vector_laplacian(v):
    return [laplacian(v[j]) for j in _R]


def advect_scalar(v, f):
    """v . grad f."""
    g = grad_scalar(f)
    return sum(v[i] * g[i] for i in _R)


def advect_vector(v, u):
    """(v . grad) u, component j: v_i d_i u_j."""
    g = grad_vector(u)
    return [sum(v[i] * g[i][j] for i in _R) for j in _R]


def advect_tensor(v, Q):
    """(v . grad) Q, component jk: v_i d_i Q_jk."""
    return [[sum(v[i] * sp.diff(Q[j][k], CARTESIAN[i]) for i in _R) for k in _R] for j in _R]


def time_derivative(obj):
    if isinstance(obj, list):
        return [time_derivative(o) for o in obj]
    return sp.diff(obj, TIME)
