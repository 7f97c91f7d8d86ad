r"""Annihilation of a +1/2 and a -1/2 disclination on dolfinx, Q alone (the defect-annihilation
scene with walls), beside :func:`reference_solver.skfem.defects.solve`.

The gradient flow of eq. (11) without flow, c = (1 - phi)/2 = 1 everywhere (phi = -1):

.. math::

    \int [d_t Q - \Gamma M(Q)] : \Psi + \Gamma L_1 \nabla Q \mathbin{\vdots} \nabla\Psi = 0
    \quad\text{for every } \Psi = \psi_0 B_0 + \psi_1 B_1 + \psi_2 B_2,

Q = q0 B0 + q1 B1 + q2 B2 (planar reduced components, P2 each, one blocked space), M and the
flux L1 grad Q from lcverify.model on UFL. The reference's mesh (built on rank 0, distributed),
initial director field and boundary conditions: the walls |x| = L and y = L hold the initial Q,
the mirror line y = 0 has Q_xy = 0. Adaptive BDF1/BDF2 with the reference's error control
(:mod:`reference_solver.dolfinx.adaptive`, rtol = atol = the problem's rtol, on Q).

Cores: the sign changes of Q_xx - Q_yy on y = 0, sampled at the reference's 2000 points from
the P2 trace along the line (the field's own quadratic on each edge) and interpolated as the
reference does; the pair, the annihilation time and place by the reference's
:class:`~reference_solver.skfem.defects.PairTracker`. Energies per step (times 2, the upper
half): F_LdG, F_e, and the dissipation (1/Gamma) int |d_t Q|^2 with the step's BDF rate.
Backflow and the periodic box are the reference's only.
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd
import ufl
from dolfinx import fem
from dolfinx import mesh as dmesh
from mpi4py import MPI
from petsc4py import PETSc

from lcverify import model as m
from lcverify.model import tensor as T
from lcverify.protocol import DefectProblem
from reference_solver.dolfinx import adaptive, compat, nematic
from reference_solver.skfem import defects as reference
from reference_solver.skfem import reduced
from reference_solver.skfem.probes import zero_crossings

PLANAR = "planar"
COPIES = 2.0  # the upper half of the mirror-symmetric pair
SAMPLES = 2000  # as the reference's core_finder


def _check(p: DefectProblem) -> None:
    if p.backflow or p.boundary != "dirichlet":
        raise ValueError(
            "the dolfinx defect solver runs Q alone between walls: it needs backflow = False and "
            f"boundary = 'dirichlet', got backflow = {p.backflow!r}, boundary = {p.boundary!r}"
        )


def _rate(U, U1, U2, dt, a):
    """d_t Q as the BDF rate (a0 Q + a1 Q1 + a2 Q2)/dt, a tensor of UFL expressions."""
    Qs = [reduced.tensor([V[k] for k in range(3)], [0.0] * 3, [0.0] * 3, PLANAR, 0.0)[0] for V in (U, U1, U2)]
    return [[(a[0] * Qs[0][i][j] + a[1] * Qs[1][i][j] + a[2] * Qs[2][i][j]) / dt for j in range(3)] for i in range(3)]


def residual(U, U1, U2, test, c, dt, a, x):
    """The weak form of the module docstring."""
    Q, GQ = nematic.tensor_of([U[k] for k in range(3)], PLANAR, x[0])
    Psi, GPsi = nematic.tensor_of([test[k] for k in range(3)], PLANAR, x[0])
    M = m.molecular_field(1.0, Q, [0.0, 0.0, 0.0], T.zeros(), c, m.HOMEOTROPIC, m.THIRD_AXIS)
    flux = m.distortional_flux(1.0, GQ, c)
    rate = _rate(U, U1, U2, dt, a)
    form = 0.0
    for i in range(3):
        for j in range(3):
            form = form + (rate[i][j] - c.Gamma * M[i][j]) * Psi[i][j]
            form = form + c.Gamma * sum(flux[k][i][j] * GPsi[k][i][j] for k in range(3))
    dx = ufl.Measure("dx", domain=x.ufl_domain(), metadata={"quadrature_degree": nematic.QUADRATURE_DEGREE})
    return form * dx


def _initial(p: DefectProblem, q_e):
    """The three component functions of the initial Q (as callables of dolfinx's X)."""
    return [lambda X, k=k: reference.initial_q(X[0], X[1], p.d0, q_e)[k] for k in range(3)]


def _boundary_conditions(W, domain, p: DefectProblem, initial):
    L, fdim = p.domain_half, domain.topology.dim - 1
    walls = dmesh.locate_entities_boundary(
        domain, fdim, lambda X: (np.abs(X[0]) > L - 1e-9) | (X[1] > L - 1e-9)
    )
    line = dmesh.locate_entities_boundary(domain, fdim, lambda X: X[1] < 1e-12)
    bcs = []
    for k in range(3):
        sub = W.sub(k)
        space, _ = sub.collapse()
        g = fem.Function(space)
        g.interpolate(initial[k])
        bcs.append(fem.dirichletbc(g, fem.locate_dofs_topological((sub, space), fdim, walls), sub))
    sub = W.sub(1)
    space, _ = sub.collapse()
    bcs.append(fem.dirichletbc(fem.Function(space), fem.locate_dofs_topological((sub, space), fdim, line), sub))
    return bcs


def p2_trace(s, f, xs):
    """The piecewise-quadratic trace through the P2 nodes (s, f) of a line (vertex, midpoint,
    vertex per edge, sorted), evaluated at xs."""
    if s.size % 2 != 1:
        raise ValueError(f"p2_trace: expected vertex-midpoint-vertex nodes (an odd count), got {s.size}")
    k = 2 * np.clip(np.searchsorted(s[0::2], xs, side="right") - 1, 0, (s.size - 1) // 2 - 1)
    s0, s1, s2, f0, f1, f2 = s[k], s[k + 1], s[k + 2], f[k], f[k + 1], f[k + 2]
    return (
        f0 * (xs - s1) * (xs - s2) / ((s0 - s1) * (s0 - s2))
        + f1 * (xs - s0) * (xs - s2) / ((s1 - s0) * (s1 - s2))
        + f2 * (xs - s0) * (xs - s1) / ((s2 - s0) * (s2 - s1))
    )


class _Observer:
    """Cores, eigenvalue bounds and energies of the state in U (see the module docstring)."""

    def __init__(self, U, U1, U2, c, dt, a, p: DefectProblem):
        self.U, self.p, self.comm = U, p, U.function_space.mesh.comm
        W = U.function_space
        self.owned = W.dofmap.index_map.size_local * W.dofmap.index_map_bs
        x = ufl.SpatialCoordinate(W.mesh)
        Q, GQ = nematic.tensor_of([U[k] for k in range(3)], PLANAR, x[0])
        rate = _rate(U, U1, U2, dt, a)
        dx = ufl.Measure("dx", domain=W.mesh, metadata={"quadrature_degree": nematic.QUADRATURE_DEGREE})
        self.forms = {
            "F_LdG": fem.form(m.ldg_energy_density(Q, c) * dx),
            "F_e": fem.form(m.elastic_energy_density(GQ, c) * dx),
            "diss_Q": fem.form(T.ddot(rate, rate) / c.Gamma * dx),
        }
        self.xs = np.linspace(-p.d0 / 2 - 3.0, p.d0 / 2 + 3.0, SAMPLES)
        self.bounds = reference.EigenBounds()

    def cores(self):
        s, q = compat.nodes_on_axis(self.U.function_space, self.U.x.array, 0, self.comm)
        return zero_crossings(self.xs, p2_trace(s, q[:, 0] - q[:, 2], self.xs))

    def track_bounds(self) -> None:
        q = self.U.x.array[: self.owned].reshape(-1, 3)
        self.bounds.add(q[:, 0], q[:, 1], q[:, 2], bool(np.all(np.isfinite(q))))

    def energies(self, moving: bool) -> dict:
        ints = {
            k: COPIES * self.comm.allreduce(fem.assemble_scalar(f), op=MPI.SUM)
            for k, f in self.forms.items()
            if moving or k != "diss_Q"
        }
        diss = ints.get("diss_Q", 0.0)  # at t = 0 there is no step, as in the reference
        F = ints["F_LdG"] + ints["F_e"]
        energies = {"F_m": 0.0, "F_LdG": ints["F_LdG"], "F_e": ints["F_e"], "F_a": 0.0, "F_kin": 0.0}
        rates = {"diss_CH": 0.0, "diss_visc": 0.0, "diss_Q": diss, "dissipation": diss}
        return {**energies, "F": F, "E": F, **rates}

    def global_bounds(self) -> dict:
        b = self.bounds
        return {
            "eig_min": self.comm.allreduce(b.eig_min, op=MPI.MIN),
            "eig_max": self.comm.allreduce(b.eig_max, op=MPI.MAX),
            "finite": self.comm.allreduce(b.finite, op=MPI.LAND),
        }


def solve(p: DefectProblem, progress=None, checkpoint=None):
    """(observables table, cost dict), as the reference's; ``checkpoint`` is accepted and not
    used (a rerun starts again)."""
    start = time.perf_counter()
    _check(p)
    comm = MPI.COMM_WORLD
    c = reference.coefficients(p)
    skm = reference.mesh_for(p) if comm.rank == 0 else None
    domain = compat.mesh_from(comm, skm.p.T if skm is not None else None, skm.t.T if skm is not None else None)
    W = nematic.q_space(domain)
    U, U1, U2 = fem.Function(W), fem.Function(W), fem.Function(W)
    x = ufl.SpatialCoordinate(domain)
    dt = fem.Constant(domain, PETSc.ScalarType(p.dt0))
    a = [fem.Constant(domain, PETSc.ScalarType(w)) for w in (1.0, -1.0, 0.0)]
    initial = _initial(p, c.q_e)
    for k in range(3):
        space, dofs = W.sub(k).collapse()
        f = fem.Function(space)
        f.interpolate(initial[k])
        U1.x.array[np.asarray(dofs)] = f.x.array
    U1.x.scatter_forward()
    bcs = _boundary_conditions(W, domain, p, initial)
    newton = compat.newton_solver(comm, residual(U, U1, U2, ufl.TestFunction(W), c, dt, a, x), U, bcs)
    observe = _Observer(U, U1, U2, c, dt, a, p)
    if progress:
        progress(f"dolfinx defect pair d0 = {p.d0:g} ell_c: {W.dofmap.index_map.size_global * 3} DOFs")
    pair = reference.PairTracker(p.d0)
    U.x.array[:] = U1.x.array

    def on_step(t, moving=True):
        observe.track_bounds()
        return pair.record(t, observe.cores(), lambda: observe.energies(moving))

    on_step(0.0, moving=False)
    stats = adaptive.integrate(
        U, U1, U2, newton, a, dt, p.t_end, p.dt0, on_step, np.arange(observe.owned),
        rtol=p.rtol, atol=p.rtol, dt_max=p.dt_max, progress=progress,
    )
    table = pd.DataFrame(pair.rows)
    t_ann, place = pair.annihilation(table)
    cost = {
        "dofs": W.dofmap.index_map.size_global * W.dofmap.index_map_bs,
        "steps": stats.accepted,
        "rejected_steps": stats.rejected,
        "newton_iterations": stats.newton_iterations,
        "wall_seconds": time.perf_counter() - start,
        "annihilation_time": t_ann,
        "annihilation_place": place,
        "q_e": c.q_e,
        "linear_solver": "mumps (PETSc)",
        **observe.global_bounds(),
    }
    return table, cost
