r"""The nematic terms of Qiu, Feng & Loudet (2021) in the bulk nematic (phi = -1), pointwise.

With phi = -1 the concentration (1 - phi)/2 is 1, the anchoring field G of eqs. (13)-(14) and
the anchoring stress of eqs. (19)-(20) vanish (grad phi = 0), and the model's Q equation is

.. math::
   \partial_t Q + v\cdot\nabla Q = S(\nabla v, Q) + \Gamma H,                          \quad (11)

   H = M(Q) + L_1 \nabla^2 Q,                                                          \quad (12)

   M(Q) = -A Q - B\,(Q\cdot Q - \tfrac13 (Q:Q) I) - C (Q:Q) Q,

   S = (\xi D + \Omega)\cdot P + P\cdot(\xi D - \Omega) - 2\xi (Q : W) P,
   \quad P = Q + I/3,                                                                  \quad (15)

with W = (grad v)^T (W_ij = d_j v_i), D = (W + W^T)/2, Omega = (W - W^T)/2: the paper's
D = ((grad v)^T + grad v)/2, Omega = ((grad v)^T - grad v)/2 for (grad v)_ij = d_i v_j, and
Q : (grad v)^T = Q : W. The energy is eq. (2):
f_b = A/2 Q:Q + B/3 tr(Q^3) + C/4 (Q:Q)^2 + L1/2 |grad Q|^2.

Sign of the B term of M: H = -dF/dQ + tr(dF/dQ) I/3 gives +(B/3)(Q:Q) I, the sign that makes
M traceless; the paper prints -(B/3)(Q:Q^T) I (the same correction as
lcverify.model.nematic.ldg_molecular_field).

Planar reduction: v = (v_x, v_y, 0) independent of z keeps Q_xz = Q_yz = 0, so Q is carried
as the three components q = (Q_xx, Q_xy, Q_yy) with Q_zz = -(Q_xx + Q_yy): the unknowns
(q0, q1, q2) of the finite-element solver (reference_solver.common.reduced, planar). The
evolution of each component is the (xx), (xy), (yy) entry of the 3x3 equation; products and
contractions below are those of the full 3x3 tensors.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from lcverify.model.parameters import equilibrium_order, nematic_A_limit


@dataclass(frozen=True)
class NematicParameters:
    """A, B, C (LdG), L1 (elastic), Gamma (rotational diffusion), xi (shape), eta (viscosity,
    the viscous stress 2 eta D at phi = -1: (1 - phi) eta_n D of eq. 18)."""

    A: float = -1.0
    B: float = -6.0
    C: float = 6.0
    L1: float = 1.0
    Gamma: float = 1.0
    xi: float = 0.6
    eta: float = 1.0

    def __post_init__(self):
        for name in ("A", "B", "C", "L1", "Gamma", "xi", "eta"):
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"parameter {name} = {value!r} must be a finite real number")
        for name in ("C", "L1", "Gamma", "eta"):
            if getattr(self, name) <= 0:
                raise ValueError(f"parameter {name} = {getattr(self, name)!r} must be > 0")
        if self.B >= 0:
            raise ValueError(f"parameter B = {self.B!r} must be < 0 (the paper's prolate nematic)")
        limit = nematic_A_limit(self.B, self.C)
        if self.A >= limit:
            raise ValueError(f"parameter A = {self.A!r} must be < B^2/(24 C) = {limit:.6g} (eq. 3)")

    @property
    def q_e(self) -> float:
        """The equilibrium scalar order, eq. (3)."""
        return equilibrium_order(self.A, self.B, self.C)

    @classmethod
    def from_coefficients(cls, c, eta: float | None = None) -> NematicParameters:
        """From :class:`lcverify.model.parameters.Coefficients` (eta defaults to its eta_n)."""
        return cls(c.A, c.B, c.C, c.L1, c.Gamma, c.xi, c.eta_n if eta is None else eta)

    def with_(self, **changes) -> NematicParameters:
        """A copy with some values replaced (validated again)."""
        return replace(self, **changes)


def defect_units(xi: float = 0.6, eta: float = 1.0) -> NematicParameters:
    """The defect scene's coefficients (reference_solver.skfem.defects.coefficients): lengths in
    ell_c = sqrt(L1/|A|), time in 1/(Gamma |A|), A = -1, B = 6A, C = -6A (the appendix ratios)."""
    return NematicParameters(A=-1.0, B=-6.0, C=6.0, L1=1.0, Gamma=1.0, xi=xi, eta=eta)


# --- the planar embedding -----------------------------------------------------------------------


def embed(q: np.ndarray) -> np.ndarray:
    """The 3x3 Q (shape (3, 3, ...)) of the components q = (Q_xx, Q_xy, Q_yy) (shape (3, ...))."""
    q = np.asarray(q)
    if q.shape[0] != 3:
        raise ValueError(f"q has {q.shape[0]} components, must have 3 (Q_xx, Q_xy, Q_yy)")
    z = np.zeros_like(q[0])
    return np.array([[q[0], q[1], z], [q[1], q[2], z], [z, z, -(q[0] + q[2])]])


def components(Q: np.ndarray) -> np.ndarray:
    """(Q_xx, Q_xy, Q_yy) of a 3x3 tensor field."""
    return np.array([Q[0, 0], Q[0, 1], Q[1, 1]])


def matmul(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """(A.B)_ij = A_ik B_kj for tensor fields of shape (3, 3, ...) that are block diagonal (an
    in-plane 2x2 block and the zz entry, as every tensor of the planar reduction is)."""
    C = np.zeros(np.broadcast_shapes(A.shape, B.shape), dtype=np.result_type(A, B))
    for i in range(2):
        for j in range(2):
            C[i, j] = A[i, 0] * B[0, j] + A[i, 1] * B[1, j]
    C[2, 2] = A[2, 2] * B[2, 2]
    return C


def ddot(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """A : B = A_ij B_ij for block-diagonal tensor fields (see :func:`matmul`)."""
    return A[0, 0] * B[0, 0] + A[0, 1] * B[0, 1] + A[1, 0] * B[1, 0] + A[1, 1] * B[1, 1] + A[2, 2] * B[2, 2]


def identity_like(Q: np.ndarray) -> np.ndarray:
    """The identity as a tensor field shaped like Q."""
    eye = np.zeros_like(Q)
    for i in range(3):
        eye[i, i] = 1.0
    return eye


# --- energy and molecular field -----------------------------------------------------------------


def ldg_energy_density(Q: np.ndarray, p: NematicParameters) -> np.ndarray:
    """f_LdG = A/2 Q:Q + B/3 tr(Q.Q.Q) + C/4 (Q:Q)^2, eq. (2)."""
    QQ = ddot(Q, Q)
    Q3 = ddot(matmul(Q, Q), Q)  # tr(Q.Q.Q) for a symmetric Q
    return 0.5 * p.A * QQ + p.B / 3.0 * Q3 + 0.25 * p.C * QQ**2


def ldg_field(Q: np.ndarray, p: NematicParameters) -> np.ndarray:
    """M(Q) = -A Q - B (Q.Q - (Q:Q) I/3) - C (Q:Q) Q, the LdG part of H in eq. (12)."""
    QQ = ddot(Q, Q)
    dev = matmul(Q, Q) - identity_like(Q) * (QQ / 3.0)
    return -p.A * Q - p.B * dev - p.C * QQ * Q


def elastic_energy_density(dQx: np.ndarray, dQy: np.ndarray, L1: float) -> np.ndarray:
    """f_e = L1/2 (d_i Q_jk)(d_i Q_jk), eq. (2), from the 3x3 derivatives d_x Q, d_y Q."""
    return 0.5 * L1 * (ddot(dQx, dQx) + ddot(dQy, dQy))


# --- co-rotation ----------------------------------------------------------------------------------


def velocity_gradient_3d(dvx: np.ndarray, dvy: np.ndarray) -> np.ndarray:
    """(grad v)_ij = d_i v_j (3x3) of a planar flow from d_x v = (d_x v_x, d_x v_y), d_y v."""
    z = np.zeros_like(dvx[0])
    return np.array([[dvx[0], dvx[1], z], [dvy[0], dvy[1], z], [z, z, z]])


def corotation(grad_v: np.ndarray, Q: np.ndarray, xi: float) -> np.ndarray:
    """S(grad v, Q) of eq. (15) with phi = -1: (xi D + Omega).P + P.(xi D - Omega) - 2 xi (Q:W) P,
    W = (grad v)^T, P = Q + I/3."""
    W = np.swapaxes(grad_v, 0, 1)
    D = 0.5 * (W + grad_v)
    Om = 0.5 * (W - grad_v)
    P = Q + identity_like(Q) / 3.0
    return matmul(xi * D + Om, P) + matmul(P, xi * D - Om) - 2.0 * xi * ddot(Q, W) * P


def uniform_rate(Q: np.ndarray, grad_v: np.ndarray, p: NematicParameters) -> np.ndarray:
    """dQ/dt of eq. (11) for a uniform Q in a uniform velocity gradient: S + Gamma M(Q)
    (no gradients of Q, so no advection and no L1 term)."""
    return corotation(grad_v, Q, p.xi) + p.Gamma * ldg_field(Q, p)


# --- nematic stress -------------------------------------------------------------------------------


def order_stress(Q: np.ndarray, H: np.ndarray, xi: float) -> np.ndarray:
    """The part of tau_n (eq. 21, phi = -1) that pairs with S:
    -[xi H.P + xi P.H - 2 xi P (Q:H)] + H.Q - Q.H (not symmetric)."""
    P = Q + identity_like(Q) / 3.0
    return -xi * (matmul(H, P) + matmul(P, H) - 2.0 * P * ddot(Q, H)) + matmul(H, Q) - matmul(Q, H)


def ericksen_stress(dQx: np.ndarray, dQy: np.ndarray, L1: float) -> np.ndarray:
    """The in-plane block of -L1 (d_i Q_kl)(d_j Q_kl), the distortion part of eq. (21)."""
    d = (dQx, dQy)
    return np.array([[-L1 * ddot(d[i], d[j]) for j in range(2)] for i in range(2)])


def elastic_force(H: np.ndarray, dQx: np.ndarray, dQy: np.ndarray) -> np.ndarray:
    """-H : d_j Q (j = x, y): the divergence of the distortion stress of eq. (21) up to the
    gradient of f_LdG + f_e (a pressure), d_i(-L1 d_iQ:d_jQ) = -H:d_jQ - d_j(f_LdG + f_e)."""
    return np.array([-ddot(H, dQx), -ddot(H, dQy)])
