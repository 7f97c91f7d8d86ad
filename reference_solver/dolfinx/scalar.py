r"""Scalar diffusion on dolfinx: :class:`lcverify.protocol.ScalarProblem`, as the scikit-fem
model problem (``reference_solver.skfem.scalar``), for the mms-poisson-* and mms-heat-* scenes.

    int ([d_t u] v + kappa grad u . grad v) w dx = int f v w dx,  w = 1 or 2 pi r,

u = exact on the boundary except the axis r = 0; BDF1/BDF2 with a constant step, BDF2 started
from the exact values at t = 0 and dt. Sources and exact fields enter as UFL expressions of the
manufactured solutions' sympy forms (no interpolation error); errors are integrated exactly
the same way. Runs serially or under mpirun.
"""

from __future__ import annotations

import math

import numpy as np
import ufl
from dolfinx import fem
from mpi4py import MPI
from petsc4py import PETSc

from lcverify.protocol import ScalarProblem, ScalarResult
from reference_solver.dolfinx import compat


def solve(problem: ScalarProblem) -> ScalarResult:
    p = problem
    comm = MPI.COMM_WORLD
    domain = compat.rectangle(comm, p.domain, p.cells_per_side)
    V = compat.function_space(domain, p.degree)
    x = ufl.SpatialCoordinate(domain)
    t = fem.Constant(domain, PETSc.ScalarType(0.0))
    w = 2 * math.pi * x[0] if p.geometry == "axisymmetric" else 1.0
    u, v = ufl.TrialFunction(V), ufl.TestFunction(V)
    dx = ufl.Measure("dx", domain=domain, metadata={"quadrature_degree": 2 * p.degree + 3})
    exact = compat.as_ufl(p.exact, x, t)
    source = compat.as_ufl(p.source, x, t)
    a0 = p.domain[0][0]
    on_axis = p.geometry == "axisymmetric" and abs(a0) < 1e-14
    (_, _), (b0, b1) = p.domain

    def off_axis(X):  # true at every vertex of a boundary facet not on r = 0 (corners included)
        return (X[0] > a0 + 1e-12) | np.isclose(X[1], b0) | np.isclose(X[1], b1)

    dofs = compat.boundary_dofs(V, off_axis if on_axis else (lambda X: np.full(X.shape[1], True)))
    g = fem.Function(V)
    exact_expr = fem.Expression(exact, V.element.interpolation_points())

    def set_boundary(time_value):
        t.value = time_value
        g.interpolate(exact_expr)

    bc = fem.dirichletbc(g, dofs)
    steps = 0
    if not p.transient:
        set_boundary(0.0)
        a = p.kappa * ufl.inner(ufl.grad(u), ufl.grad(v)) * w * dx
        L = source * v * w * dx
        uh = compat.linear_problem(a, L, [bc]).solve()
        t_final = 0.0
    else:
        alphas = (1.0, -1.0) if p.scheme == "BDF1" else (1.5, -2.0, 0.5)
        k = len(alphas) - 1
        history = []
        for time_value in [0.0] if k == 1 else [p.dt, 0.0]:
            f = fem.Function(V)
            t.value = time_value
            f.interpolate(exact_expr)
            history.append(f)
        hist_sum = fem.Function(V)
        a = (alphas[0] / p.dt * u * v + p.kappa * ufl.inner(ufl.grad(u), ufl.grad(v))) * w * dx
        L = (source - hist_sum / p.dt) * v * w * dx
        problem_ = compat.linear_problem(a, L, [bc])
        time_value = (k - 1) * p.dt
        for _ in range(int(round(p.t_end / p.dt)) - (k - 1)):
            time_value += p.dt
            hist_sum.x.array[:] = sum(al * h.x.array for al, h in zip(alphas[1:], history))
            set_boundary(time_value)
            uh = problem_.solve()
            new = fem.Function(V)
            new.x.array[:] = uh.x.array
            history = [new] + history[:-1]
            steps += 1
        t_final = time_value
    t.value = t_final
    dq = ufl.Measure("dx", domain=domain, metadata={"quadrature_degree": 2 * p.degree + 6})
    grad_exact = ufl.as_vector([compat.as_ufl(gf, x, t) for gf in p.exact_gradient])
    l2 = math.sqrt(compat.assemble_scalar((uh - exact) ** 2 * w * dq))
    h1 = math.sqrt(
        compat.assemble_scalar(ufl.inner(ufl.grad(uh) - grad_exact, ufl.grad(uh) - grad_exact) * w * dq)
    )
    dofs_total = V.dofmap.index_map.size_global
    return ScalarResult(
        l2, h1, dofs_total, (p.domain[0][1] - p.domain[0][0]) / p.cells_per_side, steps, "mumps (PETSc)"
    )
