"""Constant-step BDF1/BDF2 of a manufactured-solution problem on dolfinx, and its result record
(shared by :mod:`chns` and :mod:`nematic`)."""

from __future__ import annotations

import math
import time

import ufl
from dolfinx import fem
from mpi4py import MPI
from petsc4py import PETSc

from lcverify.protocol import CoupledProblem, CoupledResult
from reference_solver.dolfinx import compat
from reference_solver.skfem import bdf


def setup(p: CoupledProblem, make_space):
    """(W, (U, U1, U2), x, t, dt, a) for a problem on its rectangle: the space
    ``make_space(domain)``, the unknown and its two previous steps, the spatial coordinate, the
    time and the step as Constants, and the BDF weights (a0, a1, a2) of the scheme as Constants
    (the rate is (a0 U + a1 U1 + a2 U2) / dt)."""
    domain = compat.rectangle(MPI.COMM_WORLD, p.domain, p.cells_per_side)
    W = make_space(domain)
    x = ufl.SpatialCoordinate(domain)
    t = fem.Constant(domain, PETSc.ScalarType(p.t0))
    dt = fem.Constant(domain, PETSc.ScalarType(p.dt))
    order = 1 if p.scheme == "BDF1" else 2
    a = [fem.Constant(domain, PETSc.ScalarType(w)) for w in (*bdf.weights(order), 0.0)[:3]]
    return W, (fem.Function(W), fem.Function(W), fem.Function(W)), x, t, dt, a


def march_with_clock(p: CoupledProblem, U, U1, U2, t, fill, update, newton, label: str):
    """:func:`march` for solvers whose exact fields read the time Constant ``t``: it is set
    before ``fill(V)`` and ``update()``; left at the final time."""

    def fill_at(V, time_value):
        t.value = time_value
        fill(V)

    def update_at(time_value):
        t.value = time_value
        update()

    time_now, steps, iterations = march(p, U, U1, U2, fill_at, update_at, newton, label)
    t.value = time_now
    return steps, iterations


def march(p: CoupledProblem, U, U1, U2, fill, update, newton, label: str):
    """From t0 to t_end in steps of dt: BDF2 starts from the exact solution at t0 and t0 + dt
    (``fill(V, t)`` interpolates it into V), BDF1 from t0. Each step calls ``update(t)`` (the
    Dirichlet data and the sources' time) and Newton from the last step's solution.
    (final time, steps, Newton iterations)."""
    order = 1 if p.scheme == "BDF1" else 2
    times = [p.t0 + k * p.dt for k in range(order)]
    if order == 2:
        fill(U2, times[0])
    fill(U1, times[-1])
    time_now, steps, iterations = times[-1], 0, 0
    for _ in range(int(round((p.t_end - p.t0) / p.dt)) - (order - 1)):
        time_now += p.dt
        update(time_now)
        U.x.array[:] = U1.x.array
        its, converged = newton.solve(U)
        if not converged:
            raise RuntimeError(f"dolfinx {label}: Newton did not converge at t = {time_now:g}")
        iterations += its
        steps += 1
        U2.x.array[:] = U1.x.array
        U1.x.array[:] = U.x.array
    return time_now, steps, iterations


def result(p: CoupledProblem, W, errors: dict, steps: int, iterations: int, start: float) -> CoupledResult:
    """The CoupledResult of a run that began at perf_counter() = ``start`` on the space W."""
    (a0, a1), _ = p.domain
    dofs = W.dofmap.index_map.size_global * W.dofmap.index_map_bs
    return CoupledResult(
        errors,
        dofs,
        (a1 - a0) / p.cells_per_side,
        steps,
        iterations,
        "mumps (PETSc)",
        time.perf_counter() - start,
    )


def mean_free_l2(integral, e, x) -> float:
    """The L2 norm of e minus its mean (the pressure error: p is fixed only up to a constant);
    ``integral(expr)`` integrates with the problem's weight."""
    mean = integral(e) / integral(1.0 + 0.0 * x[0])
    return math.sqrt(integral((e - mean) * (e - mean)))
