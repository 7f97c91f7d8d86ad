r"""Damped Newton with the exact Jacobian (optionally kept across iterations and calls), and the
Taylor test that checks the Jacobian.

Newton: solve :math:`J(x_j)\,\delta x = -R(x_j)` with :math:`\delta x = 0` on the fixed
(Dirichlet) DOFs and set :math:`x_{j+1} = x_j + s\,\delta x`; the step length :math:`s` is halved
from 1 until :math:`\|R\|_\infty` decreases (at most ``max_halvings`` times; a step already below
the tolerance is taken whole). Converged when
:math:`s\|\delta x\|_\infty \le \mathrm{rtol}\,(1 + \|x\|_\infty)` or
:math:`\|R\|_\infty \le \mathrm{atol}`.

Jacobian reuse ("modified Newton", a :class:`JacobianReuse` passed as ``reuse``): the factorised
:math:`J(x_k)` of an earlier iterate serves later iterations, and later calls with the same
``key`` (for a time stepper: the BDF order, step and step ratio, on which J depends). It is
refreshed

* when the key changes;
* when it has served ``reuse.fast`` iterations of one call without convergence;
* when it gives no descent (the full step increases :math:`\|R\|_\infty`): the step is then
  recomputed with :math:`J(x_j)`, and only a fresh Jacobian's step is damped.

With a kept Jacobian the iteration converges linearly (rate about
:math:`\|I - J(x_k)^{-1}J(x_j)\|`), so each iteration costs one residual and one
back-substitution instead of an assembly and a factorisation.

Taylor test: for a direction dx, ||R(x + d dx) - R(x) - d J(x) dx|| = O(d^2) when J is the
derivative of R; a wrong Jacobian leaves O(d).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from reference_solver.skfem import linalg


@dataclass
class NewtonReport:
    iterations: int = 0
    residuals: list = field(default_factory=list)
    solver: str = ""
    factorizations: int = 0


class NewtonDivergence(RuntimeError):
    """Newton failed: the caller (the time stepper) retries with a smaller step.

    ``report``: the iterations and factorisations spent before it failed.
    """

    def __init__(self, message: str, report: NewtonReport | None = None):
        super().__init__(message)
        self.report = report


@dataclass
class JacobianReuse:
    """A factorised Jacobian kept between Newton iterations and calls (see the module docstring).

    ``fast``: iterations one Jacobian may serve within one call before it is refreshed.
    ``factorizations``: counted over the object's life (the time stepper's statistic).
    """

    fast: int = 4
    solve: Callable | None = None
    key: object = None
    factorizations: int = 0

    def invalidate(self) -> None:
        self.solve = None


def newton(
    residual,
    jacobian,
    x0,
    fixed,
    rtol=1e-10,
    atol=1e-11,
    max_iter=25,
    max_halvings=6,
    solver_name=None,
    reuse: JacobianReuse | None = None,
    key=None,
) -> tuple[np.ndarray, NewtonReport]:
    """Solve R(x) = 0 from x0 with x[fixed] kept; returns (x, report) or raises NewtonDivergence.

    ``reuse=None``: a fresh Jacobian at every iteration (plain damped Newton).
    """
    x = np.array(x0, dtype=float)
    free = np.setdiff1d(np.arange(x.size), np.asarray(fixed, dtype=int))
    report = NewtonReport(solver=linalg.choose(solver_name))
    cache = reuse if reuse is not None else JacobianReuse()
    if reuse is None or cache.key != key:
        cache.invalidate()
    cache.key = key
    R = residual(x)
    norm = np.linalg.norm(R[free], np.inf)
    report.residuals.append(norm)
    uses = 0  # iterations of this call with the current Jacobian

    def direction(state, R):
        if cache.solve is None:
            J = jacobian(state).tocsr()
            cache.solve = linalg.factorize(J[free][:, free], report.solver)
            cache.factorizations += 1
            report.factorizations += 1
        dx = np.zeros_like(state)
        dx[free] = cache.solve(-R[free])
        return dx

    for it in range(1, max_iter + 1):
        if not np.isfinite(norm):
            raise NewtonDivergence(f"residual is not finite at iteration {it}", report)
        if norm <= atol:
            report.iterations = it - 1
            return x, report
        if reuse is None or uses == cache.fast:
            cache.invalidate()  # plain Newton, or slow convergence: a fresh Jacobian
        fresh = cache.solve is None
        uses = 1 if fresh else uses + 1
        dx = direction(x, R)
        step, halvings = 1.0, 0
        while True:
            trial = x + step * dx
            R_trial = residual(trial)
            trial_norm = np.linalg.norm(R_trial[free], np.inf)
            small = np.linalg.norm(dx, np.inf) <= rtol * (1.0 + np.linalg.norm(x, np.inf))
            if np.isfinite(trial_norm) and (small or trial_norm < norm or trial_norm <= atol):
                break  # descent, or a step below the tolerance (the residual is at round-off)
            if not fresh:  # a kept Jacobian that gives no descent: refresh it, step again
                cache.invalidate()
                fresh, uses, dx = True, 1, direction(x, R)
                continue
            if halvings == max_halvings:
                if not np.isfinite(trial_norm) or trial_norm > 10 * norm:
                    raise NewtonDivergence(
                        f"no descent along the Newton direction at iteration {it} "
                        f"(residual {norm:.3e} -> {trial_norm:.3e})",
                        report,
                    )
                break
            step, halvings = 0.5 * step, halvings + 1
        x, R, norm = trial, R_trial, trial_norm
        report.residuals.append(norm)
        report.iterations = it
        if step * np.linalg.norm(dx, np.inf) <= rtol * (1.0 + np.linalg.norm(x, np.inf)) or norm <= atol:
            return x, report
    cache.invalidate()
    raise NewtonDivergence(
        f"Newton did not converge in {max_iter} iterations (residual {report.residuals[0]:.3e} -> "
        f"{norm:.3e}); history {report.residuals}",
        report,
    )


def taylor_test(residual, jacobian, x, dx, deltas=(1e-1, 5e-2, 2.5e-2, 1.25e-2, 6.25e-3)):
    """(deltas, remainders, observed orders): remainder ||R(x+d dx) - R(x) - d J dx||_2."""
    R0 = residual(x)
    Jdx = jacobian(x) @ dx
    rem = np.array([np.linalg.norm(residual(x + d * dx) - R0 - d * Jdx) for d in deltas])
    orders = np.log(rem[:-1] / rem[1:]) / np.log(np.asarray(deltas[:-1]) / np.asarray(deltas[1:]))
    return np.asarray(deltas), rem, orders
