r"""Axisymmetric Stokes drop: ring-kernel boundary integrals on the generating curve.

Conventions. The generating curve X(theta) = (r, z)(theta), theta in [0, pi], runs from the
pole on +z (theta = 0) to the pole on -z. The N points sit at the midpoints
theta_j = (j + 1/2) pi / N, so none is on the axis. z is even and r odd in theta about both
poles, so functions on the curve are represented on the 2N-periodic extension (r -> -r beyond
the poles) and differentiated and interpolated there by the FFT. s = |X_theta|,
t = X_theta / s, n = (-t_z, t_r) (pointing out of the drop), kappa_1 = (r'' z' - z'' r') / s^3
(the meridian curvature, dt/ds = -kappa_1 n), kappa_2 = n_r / r; the Laplace law has
kappa = kappa_1 + kappa_2 (2/R on a sphere). Host viscosity 1, drop viscosity lam, surface
tension sigma.

Equation (the 3D form of planar.py's; Pozrikidis, *Boundary Integral and Singularity Methods
for Linearized Viscous Flow*, CUP 1992, chapter 5; ring kernels section 2.4), x_0 on S,
x^ = x - x_0, G and T the Stokeslet and stresslet of :mod:`ring`:

    (1 + lam)/2 u(x_0) = -1/(8 pi) int_S G . Df dS + (1 - lam)/(8 pi) PV int_S u . T . n dS,

with Df = sigma kappa n.

Two exact identities remove the singular densities. int_S G . n dS = 0, so the single layer is
-sigma/(8 pi) int_S G . n (kappa - kappa(x_0)) dS (zero on a sphere). PV int_S T_ijk n_k dS =
-4 pi delta_ij for a constant vector; with u_0 = u_r(x_0) e_r(x_0) + u_z(x_0) e_z (a constant
Cartesian vector, not the ring field u_r e_r(phi)) the equation becomes

    u(x_0) - (1 - lam)/(8 pi) int_S (u(x) - u_0) . T . n dS = -sigma/(8 pi) int_S G . n (kappa - kappa_0) dS.

After the azimuthal integration (ring kernels M, Q and QD of :mod:`ring`) both integrands are
bounded at x = x_0: (kappa - kappa_0) M and Q . (u - u_0) are O(d ln d), and the constant-vector
part QD u_0r tends to 12 n_r u_0r / r_0.

Quadrature. For every target theta_i the meridian integral over [0, pi] is split at theta_i,
and each piece integrated by the tanh-sinh rule (:func:`spectral.tanh_sinh`), whose nodes
cluster at theta_i (the log singularity of the ring kernels, at the end of both pieces) and at
the poles (where, for a target near a pole, the mirror image of the singularity lies just
outside the interval); its step shrinks like 1/N (:func:`tanh_sinh_step`), about 3.7 N nodes
per target. Geometry, curvature and the unknown velocity are evaluated at these
nodes by trigonometric interpolation from the N points (the matrices P_even and P_odd, fixed by
N), which makes the scheme a Nystrom discretisation with spectral accuracy in N. The rule is cut
where the node is within TANH_SINH_CUT (relative) of theta_i; the cut weight goes with the
bounded limit of the integrand (QD: 12 n_r / r_0; the rest vanishes at theta_i). The
second-kind system (2N unknowns) is solved densely; it is well posed for lam in [0.1, 10].

Motion: as in planar.py, dX/dt = U n + T t with T = -int_0^theta (U kappa_1 s - <U kappa_1 s>),
equispaced in arclength; T is odd about the poles, which stay on the axis. The volume
-pi int_0^pi r^2 z_theta dtheta uses Fejer-type weights (:func:`spectral.fejer_weights`).
"""

from __future__ import annotations

import math

import numpy as np

from reference_solver.boundary_integral import ring, spectral
from reference_solver.boundary_integral.inputs import check_n_points, check_viscosity_ratio

TANH_SINH_CUT = 1e-8


def tanh_sinh_step(N: int) -> float:
    """The tanh-sinh step for N points: 1/12, finer (8 / (3 N)) from N = 32 on.

    The rule must resolve every trigonometric mode of the N-point interpolant, not only the
    smooth shape: with a step fixed in N the highest modes near the poles are integrated wrongly
    and the discrete dynamics turns unstable (N >= 112 at step 1/12).
    """
    return min(1.0 / 12.0, 8.0 / (3.0 * N))


class AxisymmetricDrop:
    """Ring-kernel velocity and motion of an axisymmetric drop, N points on the generating curve.

    ``viscosity_ratio`` lam in [0.1, 10]; ``n_points`` N in [8, 128]; ``sigma`` the surface
    tension. Shapes are arrays (N, 2) of (r, z) at theta_j = (j + 1/2) pi / N.
    """

    geometry = "axisymmetric"

    def __init__(self, viscosity_ratio: float = 1.0, n_points: int = 64, sigma: float = 1.0):

        self.lam = check_viscosity_ratio(viscosity_ratio)
        self.N = check_n_points(n_points, "axisymmetric")
        self.sigma = float(sigma)
        N = self.N
        self.theta = (np.arange(N) + 0.5) * np.pi / N
        self.W = spectral.fejer_weights(N)
        # per target i: tanh-sinh on [0, theta_i] and [theta_i, pi], clustered at theta_i
        x, w = spectral.tanh_sinh(tanh_sinh_step(N), TANH_SINH_CUT)
        left, right = self.theta[:, None], np.pi - self.theta[:, None]
        theta_q = np.concatenate([self.theta[:, None] - left * x, self.theta[:, None] + right * x], axis=1)
        self._w = np.concatenate([left * w, right * w], axis=1)
        self._tail = 0.5 * np.pi * (1.0 - w.sum())  # the weight cut at theta_i, both sides
        # interpolation to the nodes: the node theta_j and its mirror -theta_j of the 2N grid
        self._P_even = np.empty(theta_q.shape + (N,))
        self._P_odd = np.empty(theta_q.shape + (N,))
        for i in range(N):
            c_minus = spectral.cardinal(theta_q[i, :, None] - self.theta[None, :], 2 * N)
            c_plus = spectral.cardinal(theta_q[i, :, None] + self.theta[None, :], 2 * N)
            self._P_even[i], self._P_odd[i] = c_minus + c_plus, c_minus - c_plus

    # ---- shape ---------------------------------------------------------------------------------
    def initial_shape(self, D0: float) -> np.ndarray:
        """The spheroid r^2/a^2 + z^2/b^2 = 1, b/a = (1+D0)/(1-D0), a^2 b = 1, equispaced in arclength."""
        ratio = (1.0 + D0) / (1.0 - D0)
        a = ratio ** (-1.0 / 3.0)
        b = ratio * a
        # (z, r) = (b cos v, a sin v): the ellipse of spectral.equal_arclength_angles with axes (b, a)
        v = spectral.equal_arclength_angles(b, a, self.theta, max(1024, 8 * self.N))
        return np.column_stack([a * np.sin(v), b * np.cos(v)])

    def _extend(self, X):
        """The 2N-periodic extension of (r, z) samples: r odd, z even about the poles."""
        return np.concatenate([X, X[::-1] * np.array([-1.0, 1.0])])

    def frame(self, X: np.ndarray):
        """(s, t, n, kappa_1, kappa) at the nodes: arclength speed, tangent, normal, curvatures."""
        Xe = self._extend(X)
        d1 = spectral.derivative(Xe, 1)[: self.N]
        d2 = spectral.derivative(Xe, 2)[: self.N]
        s = np.hypot(d1[:, 0], d1[:, 1])
        t = d1 / s[:, None]
        n = np.column_stack([-t[:, 1], t[:, 0]])
        kappa1 = (d2[:, 0] * d1[:, 1] - d2[:, 1] * d1[:, 0]) / s**3
        return s, t, n, kappa1, kappa1 + n[:, 0] / X[:, 0]

    def axes(self, X: np.ndarray) -> tuple[float, float]:
        """(a, b): the equatorial radius r(pi/2) and the polar half-length z(0), by interpolation."""
        Xe = self._extend(X)
        offset = 0.5 * np.pi / self.N
        a = spectral.interpolate(Xe[:, 0], 0.5 * np.pi, offset)[0]
        b = spectral.interpolate(Xe[:, 1], 0.0, offset)[0]
        return float(a), float(b)

    def deformation(self, X: np.ndarray) -> float:
        """D = (b - a)/(b + a) of the shape X."""
        a, b = self.axes(X)
        return (b - a) / (b + a)

    def volume(self, X: np.ndarray) -> float:
        """The enclosed volume -pi int_0^pi r^2 z_theta dtheta (Fejer-type weights)."""
        dz = spectral.derivative(self._extend(X)[:, 1], 1)[: self.N]
        return -math.pi * float(self.W @ (X[:, 0] ** 2 * dz))

    size = volume

    # ---- boundary integrals --------------------------------------------------------------------
    def _at_targets(self, X, frame):
        """Geometry, curvature and arclength weights at every target's quadrature points (N, Q)."""
        s, t, _, _, kappa = frame
        nodal = np.column_stack([X[:, 0], t[:, 1] * s, X[:, 1], t[:, 0] * s, kappa])
        odd = (self._P_odd.reshape(-1, self.N) @ nodal[:, :2]).reshape(self.N, -1, 2)
        even = (self._P_even.reshape(-1, self.N) @ nodal[:, 2:]).reshape(self.N, -1, 3)
        r, zt = odd[..., 0], odd[..., 1]
        z, rt, kappa_q = even[..., 0], even[..., 1], even[..., 2]
        sq = np.hypot(rt, zt)
        return {
            "dz": z - X[:, 1:2],
            "dr": r - X[:, 0:1],
            "sig0": np.broadcast_to(X[:, 0:1], r.shape),
            "n_r": -zt / sq,
            "n_z": rt / sq,
            "kappa": kappa_q,
            "w": self._w * sq,
        }

    def single_layer(self, X, frame, q=None, V=None) -> np.ndarray:
        """-sigma/(8 pi) int_S G . n (kappa - kappa(x_i)) dS at the nodes, (N, 2) in (r, z)."""
        q = self._at_targets(X, frame) if q is None else q
        M = ring.single_layer_kernel(q["dz"], q["dr"], q["sig0"], V)
        g = np.stack([q["n_r"], q["n_z"]], axis=-1) * ((q["kappa"] - frame[4][:, None]) * q["w"])[..., None]
        return -self.sigma / (8.0 * np.pi) * np.einsum("iqab,iqb->ia", M, g)

    def double_layer_operator(self, X, frame, q=None, V=None) -> np.ndarray:
        """B (2N x 2N) with (B u)_i = int_S (u - u_i) . T . n dS at x_i (u_i the constant vector)."""
        q = self._at_targets(X, frame) if q is None else q
        Q, QD = ring.double_layer_kernel(q["dz"], q["dr"], q["sig0"], q["n_r"], q["n_z"], V)
        w = q["w"]
        Q *= w[..., None, None]
        B = np.empty((self.N, 2, self.N, 2))
        B[:, :, :, 0] = np.matmul(Q[..., 0].transpose(0, 2, 1), self._P_odd)
        B[:, :, :, 1] = np.matmul(Q[..., 1].transpose(0, 2, 1), self._P_even)
        i = np.arange(self.N)
        B[i, :, i, :] -= Q.sum(axis=1)
        B[i, :, i, 0] += np.einsum("iqa,iq->ia", QD, w)
        # the cut-off ends of the tanh-sinh rule at the target: there QD -> (12 n_r / r, 0)
        n = frame[2]
        B[i, 0, i, 0] += self._tail * frame[0] * 12.0 * n[:, 0] / X[:, 0]
        return B.reshape(2 * self.N, 2 * self.N)

    def velocity(self, X: np.ndarray, frame=None) -> np.ndarray:
        """The interface velocity u (N, 2), components (u_r, u_z), of the drop of shape X."""
        frame = self.frame(X) if frame is None else frame
        q = self._at_targets(X, frame)
        orders = ring.SL_ORDERS + (ring.DL_ORDERS if self.lam != 1.0 else ())
        V = ring.moments(q["dz"], q["dr"], q["sig0"], orders)
        rhs = self.single_layer(X, frame, q, V)
        if self.lam == 1.0:
            return rhs
        B = self.double_layer_operator(X, frame, q, V)
        A = np.eye(2 * self.N) - (1.0 - self.lam) / (8.0 * np.pi) * B
        return np.linalg.solve(A, rhs.reshape(-1)).reshape(self.N, 2)

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """dX/dt = U n + T t on the generating curve (equispaced in arclength), flattened."""
        X = y.reshape(self.N, 2)
        frame = self.frame(X)
        s, tan, n, kappa1, _ = frame
        U = np.einsum("ia,ia->i", self.velocity(X, frame), n)
        f = U * kappa1 * s
        T = -spectral.antiderivative(np.concatenate([f, f[::-1]]))[: self.N]
        return (U[:, None] * n + T[:, None] * tan).reshape(-1)
