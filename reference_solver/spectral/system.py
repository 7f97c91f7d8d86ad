r"""The pseudo-spectral right-hand side of the Q equation (11)-(15) at phi = -1, with or without
backflow (eqs. 16, 18, 21), on a periodic :class:`~reference_solver.spectral.grid.Grid`.

The state is the transform of q = (Q_xx, Q_xy, Q_yy), kept in the 2/3 band (and of v with
inertia). Split as d_t q = L q + N(t, q) for :mod:`integrator`:

.. math::
   L &= -\Gamma L_1 |k|^2 \quad (\text{the elastic part of } \Gamma H,\ \text{eq. 12}), \\
   N &= \mathcal P\big[\Gamma M(Q) + S(\nabla v, Q) - v\cdot\nabla Q + s_Q\big],

with P the 2/3-rule filter, s_Q a manufactured source and v = 0 without backflow. With
backflow the flow is driven by tau_n(Q, H~), H~ = P M(Q) + L1 lap Q (the band part of H):
creeping (rho = 0, :func:`stokes.solve`) by default, or with inertia (``density`` rho > 0),
v then part of the state,

.. math:: \rho\,\partial_t \hat v = -\eta |k|^2 \hat v
          + \Pi_k \mathcal P\big[\hat f - \rho\,\widehat{(v\cdot\nabla) v}\big], \qquad
          \Pi_k = I - k k / |k|^2,

eq. (16) with the viscous term in L (the finite-element defect scene has rho = 0.1). Nonlinear
products are formed at the nodes from band-limited factors. The flow terms in the Q equation
are explicit: they add to the stiffness about Gamma L1 |k|^2 times O(q^2 / (Gamma eta)), which
the defect runs (eta = Gamma = 1) bear at dt = 0.4 on 192^2 modes.

Energy (eq. 2 at phi = -1): F = int f_LdG dA (nodes' rule) + L1/2 int |grad Q|^2 dA (exact for
the band), plus F_kin = rho/2 int |v|^2 dA with inertia. The semi-discrete law (no sources) is

.. math:: \frac{d(F + F_{kin})}{dt} = -\Gamma \int \tilde H : \tilde H \, dA - \int 2\eta D : D \, dA,

exact with the "force" form of the distortion stress (see :mod:`stokes`); with inertia the
nodes' rule integrates v.(v.grad v) exactly for a band-limited v, so that term drops as in the
continuum.
"""

from __future__ import annotations

import math

import numpy as np

from reference_solver.spectral import qtensor as qt
from reference_solver.spectral import stokes
from reference_solver.spectral.grid import Grid


class BerisEdwards:
    """The Q equation at phi = -1 on ``grid`` with ``params`` (:class:`qtensor.NematicParameters`).

    ``backflow``: couple to the flow (eq. 21) or keep v = 0. ``density``: rho of eq. (16) with
    backflow, 0 for creeping flow. ``source(t)``: None or a callable returning nodal
    (s_Q (3, nx, ny), s_v (2, nx, ny) or None), the manufactured sources of the Q equation and of
    the momentum balance. ``ericksen``: "force" or "stress" (:mod:`stokes`).
    """

    def __init__(
        self,
        grid: Grid,
        params: qt.NematicParameters,
        backflow: bool = False,
        source=None,
        ericksen: str = "force",
        density: float = 0.0,
    ):
        if not isinstance(grid, Grid):
            raise ValueError(f"grid must be a spectral Grid, got {type(grid).__name__}")
        if not isinstance(params, qt.NematicParameters):
            raise ValueError(f"params must be NematicParameters, got {type(params).__name__}")
        if ericksen not in stokes.ERICKSEN_FORMS:
            raise ValueError(f"ericksen = {ericksen!r} must be one of {stokes.ERICKSEN_FORMS}")
        if source is not None and not callable(source):
            raise ValueError("source must be None or a callable t -> (s_Q, s_v)")
        if not (isinstance(density, (int, float)) and math.isfinite(density) and density >= 0):
            raise ValueError(f"density = {density!r} must be a finite number >= 0")
        if density > 0 and not backflow:
            raise ValueError(f"density = {density!r} needs backflow=True (without flow it must be 0)")
        self.grid, self.p, self.backflow = grid, params, bool(backflow)
        self.source, self.ericksen, self.rho = source, ericksen, float(density)
        lin_q = -params.Gamma * params.L1 * grid.k2
        if self.rho > 0:
            lin_v = -(params.eta / self.rho) * grid.k2
            self.linear = np.array([lin_q] * 3 + [lin_v] * 2)
        else:
            self.linear = lin_q

    @property
    def inertial(self) -> bool:
        """True when the velocity is part of the state (density > 0)."""
        return self.rho > 0

    # --- state ---------------------------------------------------------------------------------
    def state(self, q: np.ndarray, v: np.ndarray | None = None) -> np.ndarray:
        """The band-limited transform of nodal components q = (Q_xx, Q_xy, Q_yy) (3, nx, ny)
        (and, with inertia, of the velocity v (2, nx, ny), zero by default)."""
        g = self.grid
        q = np.asarray(q, dtype=float)
        if q.shape != (3, *g.shape):
            raise ValueError(f"q has shape {q.shape}, must be (3, {g.nx}, {g.ny})")
        qh = g.dealias(g.fft(q))
        if not self.inertial:
            if v is not None:
                raise ValueError("v is part of the state only with inertia (density > 0)")
            return qh
        vh = np.zeros((2, *g.spectral_shape), complex) if v is None else g.dealias(g.fft(v))
        return np.concatenate([qh, stokes.project(g, vh)])

    def nodal(self, uh: np.ndarray) -> np.ndarray:
        """Nodal components (3, nx, ny) of Q in the state."""
        return self.grid.ifft(uh[:3])

    def fields(self, qh: np.ndarray) -> dict:
        """Q, d_x Q, d_y Q (3x3 nodal), M-hat (band part of M(Q), transform) and H~ (3x3 nodal)."""
        g = self.grid
        Q = qt.embed(g.ifft(qh))
        mh = g.dealias(g.fft(qt.components(qt.ldg_field(Q, self.p))))
        out = {"Q": Q, "Mh": mh}
        if self.backflow:
            out["H"] = qt.embed(g.ifft(mh + self.p.L1 * g.laplacian(qh)))
            out["dQx"] = qt.embed(g.ifft(g.dx(qh)))
            out["dQy"] = qt.embed(g.ifft(g.dy(qh)))
        return out

    def _sources(self, t):
        if self.source is None:
            return None, None
        sq, sv = self.source(t)
        sqh = self.grid.dealias(self.grid.fft(np.asarray(sq, dtype=float)))
        svh = None if sv is None else self.grid.fft(np.asarray(sv, dtype=float))
        return sqh, svh

    def force(self, f: dict, svh=None) -> np.ndarray:
        """Transform of the body force div tau_n (+ source) on the flow, eq. (21)."""
        fh = stokes.nematic_force(self.grid, f["Q"], f["H"], f["dQx"], f["dQy"], self.p, self.ericksen)
        return fh if svh is None else fh + svh

    def velocity(self, t: float, uh: np.ndarray, f: dict | None = None, svh=None) -> np.ndarray | None:
        """Transform of the velocity (2, ...): None without backflow, the state's with inertia,
        else the creeping flow driven by tau_n of the state (``svh``: a body-force source)."""
        if not self.backflow:
            return None
        if self.inertial:
            return uh[3:]
        f = f or self.fields(uh)
        return stokes.solve(self.grid, self.force(f, svh), self.p.eta)

    def nonlinear(self, t: float, uh: np.ndarray) -> np.ndarray:
        """N(t, u) of the module docstring (transform, shape (3 or 5, nx, ny/2 + 1))."""
        g, p = self.grid, self.p
        qh = uh[:3]
        f = self.fields(qh)
        sqh, svh = self._sources(t)
        out = p.Gamma * f["Mh"]
        if self.backflow:
            vh = self.velocity(t, uh, f, svh)
            v = g.ifft(vh)
            grad_v = stokes.velocity_gradient(g, vh)
            S = qt.corotation(grad_v, f["Q"], p.xi)
            adv = v[0] * f["dQx"] + v[1] * f["dQy"]
            out = out + g.dealias(g.fft(qt.components(S - adv)))
        if sqh is not None:
            out = out + sqh
        if not self.inertial:
            return out
        convective = g.fft(grad_v[0, :2] * v[0] + grad_v[1, :2] * v[1])  # (v.grad) v_j = v_i d_i v_j
        dv = stokes.project(g, g.dealias(self.force(f, svh) - self.rho * convective)) / self.rho
        return np.concatenate([out, dv])

    def rate(self, t: float, uh: np.ndarray) -> np.ndarray:
        """d_t u = L u + N(t, u) (transform)."""
        return self.linear * uh + self.nonlinear(t, uh)

    # --- energy law --------------------------------------------------------------------------
    def energy(self, uh: np.ndarray) -> dict:
        """F_LdG and F_e of eq. (2) (module docstring), F_kin and their sum F."""
        g, qh = self.grid, uh[:3]
        Q = qt.embed(g.ifft(qh))
        f_ldg = float(g.integrate(qt.ldg_energy_density(Q, self.p)))
        # |grad Q|^2 over the 3x3 entries: Q_xy twice, Q_zz = -(Q_xx + Q_yy)
        diagonal = [g.spectral_norm2(d(c)) for d in (g.dx, g.dy) for c in (qh[0], qh[2], qh[0] + qh[2])]
        cross = [g.spectral_norm2(d(qh[1])) for d in (g.dx, g.dy)]
        f_e = 0.5 * self.p.L1 * (sum(diagonal) + 2.0 * sum(cross))
        f_kin = 0.5 * self.rho * sum(g.spectral_norm2(c) for c in uh[3:]) if self.inertial else 0.0
        return {"F_LdG": f_ldg, "F_e": f_e, "F_kin": f_kin, "F": f_ldg + f_e + f_kin}

    def dissipation(self, t: float, uh: np.ndarray) -> dict:
        """Gamma int H~:H~ dA and int 2 eta D:D dA (no sources) and their sum D."""
        g, p, qh = self.grid, self.p, uh[:3]
        Hh = g.dealias(g.fft(qt.components(qt.ldg_field(qt.embed(g.ifft(qh)), p)))) + p.L1 * g.laplacian(qh)
        # H~:H~ with the 3x3 weights: xx, yy, zz = -(xx + yy) once, xy twice
        hh = sum(g.spectral_norm2(c) for c in (Hh[0], Hh[2], Hh[0] + Hh[2])) + 2.0 * g.spectral_norm2(Hh[1])
        d_q = p.Gamma * hh
        d_v = 0.0
        if self.backflow:
            d_v = stokes.viscous_dissipation(g, self.velocity(t, uh), p.eta)
        return {"D_Q": d_q, "D_visc": d_v, "D": d_q + d_v}
