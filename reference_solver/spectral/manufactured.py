r"""A manufactured periodic solution of eqs. (11)-(15), (16), (18), (21) at phi = -1, with the
sources derived symbolically (sympy) from the equations, not from the discrete operators.

On the box [0, 2 pi)^2, with the analytic (not band-limited) fields

.. math::
   Q_{xx} &= \frac{0.3\cos t}{2 + \cos x \sin y}, \quad
   Q_{xy} = \frac{0.2\,(1 + 0.5\sin t)\sin(x + y)}{2 + \cos(x - y)}, \quad
   Q_{yy} = -0.1 + \frac{0.2\cos 2t}{2 + \sin x \cos y}, \\
   \psi &= \frac{0.3\sin(t + 0.5)}{2 + \cos(x + y)}, \quad v = (\partial_y\psi, -\partial_x\psi)

(Q_zz = -(Q_xx + Q_yy)), the sources are

.. math::
   s_Q &= \partial_t Q + v\cdot\nabla Q - S(\nabla v, Q) - \Gamma H(Q), \\
   s_v &= -\eta\nabla^2 v - \nabla\cdot\tau_n(Q, H(Q))\quad (p = 0),

with H, S, tau_n as eqs. (12), (15), (21) write them (the distortion stress
-L1 d_iQ_kl d_jQ_kl differentiated as it stands). Without backflow v = 0 and s_v is unused.
Their Fourier coefficients decay geometrically (poles off the real axis), so a spectral
discretisation converges exponentially in the number of modes.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import sympy as sp

from reference_solver.spectral.qtensor import NematicParameters

BOX = 2.0 * np.pi
_x, _y, _t = sp.symbols("x y t", real=True)


def exact_fields():
    """The sympy expressions (Q_xx, Q_xy, Q_yy) and psi of the module docstring."""
    x, y, t = _x, _y, _t
    qxx = sp.Rational(3, 10) * sp.cos(t) / (2 + sp.cos(x) * sp.sin(y))
    qxy = sp.Rational(1, 5) * (1 + sp.sin(t) / 2) * sp.sin(x + y) / (2 + sp.cos(x - y))
    qyy = -sp.Rational(1, 10) + sp.Rational(1, 5) * sp.cos(2 * t) / (2 + sp.sin(x) * sp.cos(y))
    psi = sp.Rational(3, 10) * sp.sin(t + sp.Rational(1, 2)) / (2 + sp.cos(x + y))
    return (qxx, qxy, qyy), psi


def _symbolic_sources(p: NematicParameters, backflow: bool):
    x, y, t = _x, _y, _t
    (qxx, qxy, qyy), psi = exact_fields()
    Q = sp.Matrix([[qxx, qxy, 0], [qxy, qyy, 0], [0, 0, -qxx - qyy]])
    eye = sp.eye(3)
    A, B, C, L1, Gam, xi, eta = (sp.nsimplify(v) for v in (p.A, p.B, p.C, p.L1, p.Gamma, p.xi, p.eta))
    QQ = sum(Q[i, j] ** 2 for i in range(3) for j in range(3))
    lapQ = Q.applyfunc(lambda e: sp.diff(e, x, 2) + sp.diff(e, y, 2))
    H = -A * Q - B * (Q * Q - QQ / 3 * eye) - C * QQ * Q + L1 * lapQ  # eq. (12), phi = -1
    if backflow:
        v = [sp.diff(psi, y), -sp.diff(psi, x), sp.Integer(0)]
    else:
        v = [sp.Integer(0)] * 3
    coords = (x, y, sp.Integer(0))
    grad_v = sp.Matrix(3, 3, lambda i, j: sp.diff(v[j], coords[i]) if i < 2 else 0)  # d_i v_j
    W = grad_v.T
    D, Om = (W + W.T) / 2, (W - W.T) / 2
    P = Q + eye / 3
    QW = sum(Q[i, j] * W[i, j] for i in range(3) for j in range(3))
    S = (xi * D + Om) * P + P * (xi * D - Om) - 2 * xi * QW * P  # eq. (15)
    adv = v[0] * Q.diff(x) + v[1] * Q.diff(y)
    sQ = Q.diff(t) + adv - S - Gam * H  # eq. (11)
    out_q = [sQ[0, 0], sQ[0, 1], sQ[1, 1]]
    if not backflow:
        return out_q, None
    QH = sum(Q[i, j] * H[i, j] for i in range(3) for j in range(3))
    dQ = (Q.diff(x), Q.diff(y))
    tau = sp.Matrix(
        2,
        2,
        lambda i, j: (
            -(
                xi * (H * P)[i, j]
                + xi * (P * H)[i, j]
                - 2 * xi * P[i, j] * QH
                + L1 * sum(dQ[i][k, m] * dQ[j][k, m] for k in range(3) for m in range(3))
            )
            + (H * Q)[i, j]
            - (Q * H)[i, j]
        ),
    )  # eq. (21), phi = -1, no anchoring
    lap_v = [sp.diff(v[j], x, 2) + sp.diff(v[j], y, 2) for j in range(2)]
    div_tau = [sp.diff(tau[0, j], x) + sp.diff(tau[1, j], y) for j in range(2)]
    return out_q, [-eta * lap_v[j] - div_tau[j] for j in range(2)]


def _cse(exprs):
    # sympy 1.14's cse() with its default optimizations returned a wrong reduced form of s_v
    # (2.7e-4 off at a point); with the "basic" pre/post-processing it is exact, which
    # tests/test_spectral.py checks against direct substitution
    return sp.cse(exprs, optimizations="basic")


@lru_cache(maxsize=8)
def _compiled(p: NematicParameters, backflow: bool):
    (qxx, qxy, qyy), psi = exact_fields()
    sq, sv = _symbolic_sources(p, backflow)
    args = (_x, _y, _t)
    q_fn = sp.lambdify(args, [qxx, qxy, qyy], "numpy")
    v_fn = sp.lambdify(args, [sp.diff(psi, _y), -sp.diff(psi, _x)], "numpy")
    sq_fn = sp.lambdify(args, sq, "numpy", cse=_cse)
    sv_fn = None if sv is None else sp.lambdify(args, sv, "numpy", cse=_cse)
    return q_fn, v_fn, sq_fn, sv_fn


def symbolic_sources(params: NematicParameters, backflow: bool):
    """The sympy expressions of (s_Q components, s_v components or None) in x, y, t."""
    return _symbolic_sources(params, bool(backflow))


SYMBOLS = (_x, _y, _t)


def _stack(values, shape) -> np.ndarray:
    return np.array([np.broadcast_to(np.asarray(v, dtype=float), shape) for v in values])


class Manufactured:
    """The exact fields and sources of the module docstring for ``params``, with or without
    backflow, evaluated at the nodes of a grid on [0, 2 pi)^2."""

    def __init__(self, params: NematicParameters, backflow: bool):
        if not isinstance(params, NematicParameters):
            raise ValueError(f"params must be NematicParameters, got {type(params).__name__}")
        self.params, self.backflow = params, bool(backflow)
        self._q, self._v, self._sq, self._sv = _compiled(params, self.backflow)

    def q(self, X, Y, t: float) -> np.ndarray:
        """(Q_xx, Q_xy, Q_yy) at the points (X, Y), shape (3, *X.shape)."""
        return _stack(self._q(X, Y, t), X.shape)

    def v(self, X, Y, t: float) -> np.ndarray:
        """The exact velocity (zero without backflow), shape (2, *X.shape)."""
        if not self.backflow:
            return np.zeros((2, *X.shape))
        return _stack(self._v(X, Y, t), X.shape)

    def source(self, X, Y):
        """t -> (s_Q, s_v) at the points (X, Y), for :class:`system.BerisEdwards`."""

        def at(t):
            sq = _stack(self._sq(X, Y, t), X.shape)
            sv = None if self._sv is None else _stack(self._sv(X, Y, t), X.shape)
            return sq, sv

        return at
