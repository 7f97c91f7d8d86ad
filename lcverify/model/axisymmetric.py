"""Reduced axisymmetric kinematics (no swirl, no twist) in the (r, z, theta) frame.

What a solver on the meridional (r, z) half plane needs to evaluate the model's 3D tensor
formulas: the full 3x3 gradients with their hoop entries, from values and (r, z) derivatives.
Physical components, frame (r, z, theta), gradient first: ``G[i][j] = d_i u_j``.

* grad u: [[d_r u_r, d_r u_z, 0], [d_z u_r, d_z u_z, 0], [0, 0, u_r/r]]
* grad Q (Q_thth = -(Q_rr + Q_zz)): the (r, z) derivatives of the components, plus
  (grad Q)_{th r th} = (grad Q)_{th th r} = (Q_rr - Q_thth)/r and
  (grad Q)_{th z th} = (grad Q)_{th th z} = Q_rz/r.
* div u = d_r u_r + u_r/r + d_z u_z.

The weak forms are weighted by r (dV = 2 pi r dr dz). tests/test_manufactured_axisymmetric.py
checks each entry against the Cartesian route of :mod:`lcverify.manufactured.geometry`.
"""

from __future__ import annotations

from lcverify.model.tensor import embed_axisymmetric


def grad_vector(u, du_dr, du_dz, r):
    """3x3 grad of u = (u_r, u_z) with the hoop entry u_r/r."""
    return [[du_dr[0], du_dr[1], 0.0], [du_dz[0], du_dz[1], 0.0], [0.0, 0.0, u[0] / r]]


def divergence(u, du_dr, du_dz, r):
    """div u = d_r u_r + u_r / r + d_z u_z."""
    return du_dr[0] + u[0] / r + du_dz[1]


def grad_tensor(q, dq_dr, dq_dz, r):
    """3x3x3 grad of Q from (Q_rr, Q_rz, Q_zz), their r- and z-derivatives, and r."""
    Q = embed_axisymmetric(*q)
    Qr = embed_axisymmetric(*dq_dr)
    Qz = embed_axisymmetric(*dq_dz)
    zero = 0.0 * r
    hoop_rt = (Q[0][0] - Q[2][2]) / r
    hoop_zt = Q[0][1] / r
    G_theta = [[zero, zero, hoop_rt], [zero, zero, hoop_zt], [hoop_rt, hoop_zt, zero]]
    return [Qr, Qz, G_theta]
