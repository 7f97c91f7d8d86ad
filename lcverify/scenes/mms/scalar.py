r"""mms-poisson-planar, mms-poisson-axi, mms-heat-axi: the convergence machinery, proven.

.. math::

    [\partial_t u] - \nabla\cdot(\kappa\nabla u) = f, \qquad u = u_{\rm exact} \text{ on the boundary
    (the axis r = 0 excepted)},

with f derived from catalogue solutions (manufactured.catalogue) by the Cartesian route
(manufactured.sources.diffusion_source): for the axisymmetric scenes the 3D Laplacian of the
rotated field, never the reduced (1/r) d_r(r d_r u) a solver discretises.

Expected orders (standard a-priori estimates for Lagrange elements on quasi-uniform meshes and
for BDF-k with exact starting values): L2 p+1 and H1 p for P1/P2; BDF1 order 1, BDF2 order 2.
Checked on the last two rungs within 0.15.

Spatial ladders use solutions linear in t (exact for BDF), the temporal ladder a solution
quadratic in (r, z) (exact for P2) and non-polynomial in t, so each ladder sees one error only.
Cost: about a second at level 0 (cells per side 4..32, dt 0.1..0.0125).
"""

from __future__ import annotations

import functools

import pandas as pd
import sympy as sp

from lcverify.convergence import ORDER_TOL, convergence_table, judge_table, missing_rungs, with_expected
from lcverify.errors import SettingError
from lcverify.protocol import ScalarProblem, load
from lcverify.runs import Cost, Run, Timer
from lcverify.scenes.base import Scene, Setting

SPACE_EXPECTED = {("P1", "u", "L2"): 2, ("P1", "u", "H1"): 1, ("P2", "u", "L2"): 3, ("P2", "u", "H1"): 2}
TIME_EXPECTED = {
    ("BDF1", "u", "L2"): 1,
    ("BDF1", "u", "H1"): 1,
    ("BDF2", "u", "L2"): 2,
    ("BDF2", "u", "H1"): 2,
}


@functools.lru_cache
def _callables(solution_name: str, kappa: float, transient: bool):
    from lcverify.manufactured import catalogue
    from lcverify.manufactured.geometry import S0, S1
    from lcverify.manufactured.numeric import to_numpy
    from lcverify.manufactured.sources import diffusion_source

    sol = catalogue.get(solution_name)
    source = to_numpy(diffusion_source(sol.u, kappa, sol.geometry, transient))
    grad = (to_numpy(sp.diff(sol.u, S0)), to_numpy(sp.diff(sol.u, S1)))
    return sol, to_numpy(sol.u), grad, source


def _problem_factory(solution_name: str, kappa: float, transient: bool):
    """ScalarProblem(degree, cells, transient, scheme, dt, t_end) for one catalogue solution."""
    sol, exact, grad, source = _callables(solution_name, kappa, transient)

    def problem(degree, cells, transient_, scheme, dt, t_end):
        return ScalarProblem(
            sol.geometry, sol.domain, kappa, exact, grad, source, degree, cells, transient_, scheme, dt, t_end
        )

    return problem


class ScalarMMS(Scene):
    """A spatial ladder (P1, P2) and optionally a temporal one (BDF1, BDF2)."""

    space_solution = ""
    time_solution = ""
    transient = False
    max_level = 3
    problem_kind = "scalar"

    def cases(self, settings) -> list[str]:
        """The ladders these settings run: P1 and/or P2 in space, BDF1 and BDF2 in time (the
        temporal ladder runs P2, so it goes with it)."""
        degrees = [f"P{d}" for d in self.degrees(settings["degrees"])]
        return degrees + (["BDF1", "BDF2"] if self.time_solution and "P2" in degrees else [])

    @staticmethod
    def degrees(text: str) -> list[int]:
        parts = [d.strip() for d in text.split(",")]
        if any(d not in ("1", "2") for d in parts) or len(set(parts)) < len(parts):
            raise SettingError(f"setting 'degrees' = {text!r}: must be '1,2', '1' or '2'")
        return sorted(int(d) for d in parts)

    def check_settings(self, values):
        self.degrees(values["degrees"])

    def check_names(self, settings):
        return [f"{c} {n} order" for c in self.cases(settings) for n in ("L2", "H1")]

    def coverage(self, run, settings):
        """The P1, P2 (and BDF1, BDF2) ladders, each with its 4 + level rungs."""
        cases = self.cases(settings)
        table = run.tables.get("convergence")
        if table is None:
            return ["table 'convergence'"]
        return missing_rungs(table, dict.fromkeys(cases, 4 + run.level), [("u", "L2"), ("u", "H1")])

    settings = {
        "solver": Setting(
            "reference_solver.skfem.scalar:solve",
            "implementation: package.module:callable taking a ScalarProblem",
        ),
        "kappa": Setting(1.0, "diffusivity", low=1e-3, high=1e3),
        "coarsest_cells": Setting(4, "cells per side on the coarsest rung", low=2, high=64),
        "dt_coarsest": Setting(0.1, "coarsest time step of the temporal ladder", low=1e-4, high=0.5),
        "degrees": Setting(
            "1,2", "element degrees of the spatial ladders: '1,2', '1' or '2' (P2 also runs BDF)"
        ),
    }

    def run(self, level, settings, progress=None, workdir=None):
        self.check_level(level)
        solve = load(settings["solver"], self.problem_kind)
        rungs = 4 + level
        cost = Cost()
        records = []
        with Timer(cost):
            problem = _problem_factory(self.space_solution, settings["kappa"], self.transient)
            for degree in self.degrees(settings["degrees"]):
                for k in range(rungs):
                    n = settings["coarsest_cells"] * 2**k
                    t_end = 0.5 if self.transient else 0.0
                    prob = problem(degree, n, self.transient, "BDF2", 0.25, t_end)
                    records += self._solve(solve, prob, f"P{degree}", cost, progress)
            if "BDF1" in self.cases(settings):
                problem = _problem_factory(self.time_solution, settings["kappa"], True)
                for scheme in ("BDF1", "BDF2"):
                    for k in range(rungs):
                        prob = problem(2, 8, True, scheme, settings["dt_coarsest"] / 2**k, 1.0)
                        records += self._solve(solve, prob, scheme, cost, progress)
        table = convergence_table(records, {**SPACE_EXPECTED, **TIME_EXPECTED}, ORDER_TOL, "last2")
        finest = table.groupby(["case", "norm"]).tail(1)
        obs = {"t": 0.5 if self.transient else 0.0}
        obs.update({f"{r.case}_{r.norm}_error": r.error for r in finest.itertuples()})
        return Run(self.name, level, settings, pd.DataFrame([obs]), cost, tables={"convergence": table})

    @staticmethod
    def _solve(solve, prob, case, cost, progress):
        res = solve(prob)
        cost.dofs += res.dofs
        cost.steps += res.steps
        cost.linear_solver = res.linear_solver
        ladder = {"h": res.h} if case.startswith("P") else {"dt": prob.dt}
        if progress:
            progress(f"{case} n={prob.cells_per_side} dt={prob.dt:g}: L2 {res.l2_error:.3e}")
        return [
            {"case": case, "field": "u", "norm": norm, "dofs": res.dofs, "error": err, **ladder}
            for norm, err in (("L2", res.l2_error), ("H1", res.h1_error))
        ]

    def checks(self, run):
        table, notes = with_expected(run.tables["convergence"], {**SPACE_EXPECTED, **TIME_EXPECTED})
        verdicts = judge_table(table, ORDER_TOL, "last2")
        out = []
        for v in verdicts.itertuples():
            group = table[(table.case == v.case) & (table.norm == v.norm)]
            finest = group["error"].iloc[-1]
            out.append(
                self.verdict(
                    f"{v.case} {v.norm} order",
                    v.observed,
                    v.expected,
                    ORDER_TOL,
                    bool(v.passed),
                    f"last two pairwise orders; finest error {finest:.3e}"
                    + "".join(f"; {n}" for n in notes if n.startswith(f"{v.case} {v.field} {v.norm}:")),
                )
            )
        return out

    def report_section(self, run, out_dir):
        from lcverify.report.figures import convergence_figure
        from lcverify.report.tables import markdown_table

        table = run.tables["convergence"]
        fig = convergence_figure(table, out_dir / "figures" / f"{self.name}.png", self.name)
        return "\n".join(
            [
                "## Convergence\n",
                f"![convergence](figures/{fig.name})\n",
                markdown_table(table.drop(columns=["field"])) + "\n",
            ]
        )


class MMSPoissonPlanar(ScalarMMS):
    name = "mms-poisson-planar"
    summary = "Poisson, 2D planar, P1/P2: L2 orders 2/3, H1 orders 1/2"
    space_solution = "poisson-planar"


class MMSPoissonAxi(ScalarMMS):
    name = "mms-poisson-axi"
    summary = "Poisson, axisymmetric (r-weighted, axis included), P1/P2: L2 orders 2/3, H1 orders 1/2"
    space_solution = "poisson-axi"


class MMSHeatAxi(ScalarMMS):
    name = "mms-heat-axi"
    summary = "heat equation, axisymmetric: P1/P2 in space, BDF1/BDF2 orders 1/2 in time"
    space_solution = "heat-axi-space"
    time_solution = "heat-axi-time"
    transient = True


SCENES = [MMSPoissonPlanar(), MMSPoissonAxi(), MMSHeatAxi()]
