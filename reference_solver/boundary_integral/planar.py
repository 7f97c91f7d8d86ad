r"""Planar (2D) Stokes drop: the boundary-integral equation on a closed curve and its quadrature.

Conventions. The interface C is the closed curve X(alpha), alpha in [0, 2 pi), traversed
counterclockwise; s_alpha = |X_alpha|, t = X_alpha / s_alpha, n = (t_1, -t_0) the normal pointing
out of the drop, kappa = (x_alpha y_aa - y_alpha x_aa) / s_alpha^3 (> 0 on a convex drop), so that
dt/ds = -kappa n and dn/ds = kappa t. Host viscosity 1, drop viscosity lam, surface tension sigma.

Equation (Rallison & Acrivos, J. Fluid Mech. 89 (1978) 191; C. Pozrikidis, *Boundary Integral
and Singularity Methods for Linearized Viscous Flow*, CUP 1992, chapter 5, in 2D). With the
Stokeslet and stresslet of free space, r = x - x_0,

    G_ij = -delta_ij ln|r| + r_i r_j / |r|^2,        T_ijk = -4 r_i r_j r_k / |r|^4,

the reciprocal theorem applied to the host (x_0 outside the drop) and, times lam, to the drop,
and the jump of the double layer as x_0 reaches C, give for x_0 on C

    (1 + lam)/2 u_j(x_0) = -1/(4 pi) int_C Df_i G_ij dl + (1 - lam)/(4 pi) PV int_C u_i T_ijk n_k dl,

with the traction jump Df = (sigma_host - sigma_drop) . n = sigma kappa n (the Laplace law).
Since int_C G_ij n_i dl = 0 on a closed curve (the Stokeslet is solenoidal), the single layer is
evaluated as -sigma/(4 pi) int_C G . n (kappa - kappa(x_0)) dl: exactly zero on a circle, so its
quadrature error scales with the deformation.

Quadrature (N equispaced alpha_j, weight h = 2 pi / N). The log part of G is split as
ln|r| = (1/2) ln(4 sin^2((alpha - alpha_0)/2)) + ln(|r| / (2 |sin((alpha - alpha_0)/2)|)): the
first term is integrated with Kress's weights (:func:`spectral.kress_log_weights`), the second
is smooth with the diagonal limit ln s_alpha and goes with the trapezoid rule, as do r_i r_j /|r|^2
(diagonal limit t_i t_j) and the double-layer kernel, which is smooth on a smooth curve: with
x = x(s), x_0 = x(0), Taylor expansion about x gives r = s t(x) + (s^2/2) kappa n(x) + O(s^3), so
r . n(x) = kappa s^2 / 2 + O(s^3) and T_ijk n_k(x) -> -2 kappa t_i t_j. All rules are spectrally
accurate. For lam != 1 the second-kind system for u (2N unknowns) is solved densely. The
double-layer operator K = PV int u . T . n / (4 pi) has its spectrum in [-1/2, 1/2]: the system's
eigenvalues (1 + lam)/2 - (1 - lam) k vanish at lam = 0 (k = 1/2, one mode) and, relative to the
others, as lam -> infinity (k = -1/2: the rigid-body motions); the solver admits lam in [0.1, 10].

Motion. dX/dt = (u . n) n + T t with the tangential velocity of Hou, Lowengrub & Shelley
(J. Comput. Phys. 114 (1994) 312), T(alpha) = -int_0^alpha (U kappa s_alpha - <U kappa s_alpha>),
which keeps s_alpha uniform (d s_alpha/dt = U kappa s_alpha + T_alpha = <U kappa s_alpha>): the
points stay equispaced in arclength, alpha = 0 stays on the x0 axis and alpha = pi/2 on x1.
"""

from __future__ import annotations

import math

import numpy as np

from reference_solver.boundary_integral import spectral
from reference_solver.boundary_integral.inputs import check_n_points, check_viscosity_ratio


class PlanarDrop:
    """The boundary-integral velocity and motion of a planar drop of N points, equispaced in arclength.

    ``viscosity_ratio`` lam = eta_drop / eta_host in [0.1, 10]; ``n_points`` N a multiple of 4 in
    [16, 1024]; ``sigma`` the surface tension (the host viscosity is 1).
    """

    geometry = "planar"

    def __init__(self, viscosity_ratio: float = 1.0, n_points: int = 128, sigma: float = 1.0):

        self.lam = check_viscosity_ratio(viscosity_ratio)
        self.N = check_n_points(n_points, "planar")
        self.sigma = float(sigma)
        N = self.N
        self.h = 2.0 * np.pi / N
        self.alpha = self.h * np.arange(N)
        idx = (np.arange(N)[:, None] - np.arange(N)[None, :]) % N
        self._kress = -0.5 * spectral.kress_log_weights(N)[idx]
        dsin = 2.0 * np.abs(np.sin(0.5 * (self.alpha[:, None] - self.alpha[None, :])))
        np.fill_diagonal(dsin, 1.0)
        self._log_dsin = np.log(dsin)

    # ---- shape ---------------------------------------------------------------------------------
    def initial_shape(self, D0: float) -> np.ndarray:
        """The ellipse x0^2/a^2 + x1^2/b^2 = 1 with b/a = (1+D0)/(1-D0), a b = 1, equispaced in arclength.

        Returns X, shape (N, 2): X_j = (a cos theta_j, b sin theta_j) with the arclength from
        theta = 0 equal to alpha_j L / (2 pi) (:func:`spectral.equal_arclength_angles`).
        """
        ratio = (1.0 + D0) / (1.0 - D0)
        a = 1.0 / math.sqrt(ratio)
        b = ratio * a
        theta = spectral.equal_arclength_angles(a, b, self.alpha, max(1024, 4 * self.N))
        return np.column_stack([a * np.cos(theta), b * np.sin(theta)])

    def frame(self, X: np.ndarray):
        """(s_alpha, t, n, kappa) of the curve X (N, 2) by FFT differentiation."""
        d1 = spectral.derivative(X, 1)
        d2 = spectral.derivative(d1, 1)
        s = np.hypot(d1[:, 0], d1[:, 1])
        t = d1 / s[:, None]
        n = np.column_stack([t[:, 1], -t[:, 0]])
        kappa = (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / s**3
        return s, t, n, kappa

    def axes(self, X: np.ndarray) -> tuple[float, float]:
        """(a, b): the semi-axes along x0 (the point alpha = 0) and x1 (alpha = pi/2)."""
        return float(X[0, 0]), float(X[self.N // 4, 1])

    def deformation(self, X: np.ndarray) -> float:
        """D = (b - a)/(b + a) of the shape X."""
        a, b = self.axes(X)
        return (b - a) / (b + a)

    def area(self, X: np.ndarray) -> float:
        """The enclosed area (1/2) oint (x dy - y dx), trapezoid rule (spectral)."""
        d1 = spectral.derivative(X, 1)
        return 0.5 * self.h * float(np.sum(X[:, 0] * d1[:, 1] - X[:, 1] * d1[:, 0]))

    size = area

    # ---- boundary integrals ----------------------------------------------------------------------
    def _pairs(self, X):
        r = X[None, :, :] - X[:, None, :]  # r[i, j] = x_j - x_i
        dist = np.hypot(r[..., 0], r[..., 1])
        np.fill_diagonal(dist, 1.0)
        return r / dist[..., None], dist

    def stokeslet_integral(self, X, g, frame=None) -> np.ndarray:
        """int_C G(x_i, x) . g(x) dl(x) at the nodes for a density g (N, 2) per unit length."""
        s, t, n, kappa = self.frame(X) if frame is None else frame
        e, dist = self._pairs(X)
        smooth_log = np.log(dist) - self._log_dsin
        np.fill_diagonal(smooth_log, np.log(s))
        L = self._kress - self.h * smooth_log  # int (-ln|r|) phi dalpha ~ L @ phi
        dens = g * s[:, None]
        ed = np.einsum("ijb,jb->ij", e, dens)
        diag = np.einsum("ib,ib->i", t, dens)
        # e[i, i] is 0 as built; the diagonal of e_a e_b is t_a t_b
        return L @ dens + self.h * (np.einsum("ija,ij->ia", e, ed) + t * diag[:, None])

    def single_layer(self, X, frame=None) -> np.ndarray:
        """-sigma/(4 pi) int_C G . n (kappa - kappa(x_i)) dl at the nodes, shape (N, 2)."""
        frame = self.frame(X) if frame is None else frame
        n, kappa = frame[2], frame[3]
        # the density depends on the target through kappa_i: by linearity, two plain integrals
        both = self.stokeslet_integral(X, n * kappa[:, None], frame)
        both -= kappa[:, None] * self.stokeslet_integral(X, n, frame)
        return -self.sigma / (4.0 * np.pi) * both

    def double_layer_matrix(self, X, frame=None) -> np.ndarray:
        """K (2N x 2N) with (K u)_i ~ PV int_C u_a T_abc n_c dl at x_i, nodes-major (i, b) x (j, a)."""
        s, t, n, kappa = self.frame(X) if frame is None else frame
        e, dist = self._pairs(X)
        en = np.einsum("ijc,jc->ij", e, n)
        K = -4.0 * (en / dist * s[None, :] * self.h)[:, :, None, None] * e[:, :, :, None] * e[:, :, None, :]
        i = np.arange(self.N)
        K[i, i] = -2.0 * (kappa * s * self.h)[:, None, None] * t[:, :, None] * t[:, None, :]
        return K.transpose(0, 2, 1, 3).reshape(2 * self.N, 2 * self.N)

    def velocity(self, X: np.ndarray, frame=None) -> np.ndarray:
        """The interface velocity u (N, 2) of the drop of shape X."""
        frame = self.frame(X) if frame is None else frame
        rhs = self.single_layer(X, frame)
        if self.lam == 1.0:
            return rhs
        A = 0.5 * (1.0 + self.lam) * np.eye(2 * self.N)
        A -= (1.0 - self.lam) / (4.0 * np.pi) * self.double_layer_matrix(X, frame)
        return np.linalg.solve(A, rhs.reshape(-1)).reshape(self.N, 2)

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """dX/dt = U n + T t (normal velocity plus the equal-arclength tangential one), flattened."""
        X = y.reshape(self.N, 2)
        frame = self.frame(X)
        s, tan, n, kappa = frame
        U = np.einsum("ia,ia->i", self.velocity(X, frame), n)
        f = U * kappa * s
        T = -spectral.antiderivative(f)
        T -= T[0]  # alpha = 0 stays on the x0 axis
        return (U[:, None] * n + T[:, None] * tan).reshape(-1)
