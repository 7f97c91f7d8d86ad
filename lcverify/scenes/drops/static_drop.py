r"""static-drop-planar, static-drop-axi: a drop at rest, pressure jump and spurious currents.

A circular (planar) or spherical (axisymmetric) drop of radius R = 1 in a fluid of equal
viscosity, Stokes limit, sigma = 1; the Cahn-Hilliard-Navier-Stokes model of the newtonian
retraction scenes with D0 = 0. At rest the pressure jump is Young-Laplace's,
Delta p = sigma/R (planar) or 2 sigma/R (axisymmetric) (lcverify.theory.laplace_pressure_jump);
any velocity is a discretisation artefact (spurious current), measured by max |v| in units of
sigma/eta.

Ladder: eps in {0.1, 0.05, 0.025} at 2 cells per eps (level 1 adds 0.0125), and 1 vs 2
cells per eps at eps = 0.1. The diffuse interface adds a correction to the jump that falls like
eps^2. Measured at level 0 (the convergence study behind the tolerances): 2.6/0.70/0.21 %
planar, 6.0/1.6/0.46 % axisymmetric at eps = 0.1/0.05/0.025, pairwise orders 1.9, 1.7 planar
and 1.9, 1.8 axisymmetric; the eps^2 Richardson value of the two finest rungs is within 0.05 %
(planar) and 0.07 % (axisymmetric) of Laplace. Checks, tolerances set after that measurement
with a margin of at least 2:

* Delta p at the finest eps within ``LAPLACE_TOL`` = 1 % of Laplace (twice the axisymmetric
  error measured; it was 3 %, six times the error, when the study had not been made);
* the error falls like eps^2: every pairwise order within ``ORDER_BAND`` = 0.5 of 2 (it was
  "order >= 1", which an O(eps) error passes);
* the eps^2 Richardson extrapolation of the two finest rungs within ``EXTRAPOLATED_TOL`` =
  0.25 % of Laplace (3.5 times the larger error measured): a surface tension 1 % off fails it;
* spurious currents below 1e-3 sigma/eta on the finest mesh and smaller on the finer mesh.

The reference Delta p = sigma/R (planar) or 2 sigma/R is the suite's own
(:func:`lcverify.theory.laplace_pressure_jump`), never a column of stored results. Pressure
means over r < 0.5 and r > 1.5, after t = 1 eta R/sigma.
Cost: about 40 s (axisymmetric), 55 s (planar) on the 2-core machine (band mesh,
reference_solver.skfem.drop.band_mesh: fine only near the interface).
"""

from __future__ import annotations

import pandas as pd

from lcverify.convergence import judge_order, richardson_extrapolate
from lcverify.pool import checkpoint_keyword
from lcverify.protocol import RetractionProblem, load
from lcverify.runs import Cost, Run, Timer
from lcverify.scenes.base import Scene, Setting
from lcverify.scenes.drops.retraction import RETRACTION_SOLVER, VOLUME_TOL, mobility

LAPLACE_TOL = 0.01
ORDER_BAND = 0.5
EXTRAPOLATED_TOL = 0.0025
SPURIOUS_MAX = 1e-3
RUNGS = ((0.1, 1.0), (0.1, 2.0), (0.05, 2.0), (0.025, 2.0))  # (eps, cells per eps)


class StaticDrop(Scene):
    geometry = ""
    max_level = 1
    problem_kind = "retraction"

    def check_names(self, settings):
        return [
            "pressure jump against Young-Laplace (finest eps)",
            "pressure-jump error falls like eps^2",
            "pressure jump extrapolated to eps -> 0 against Young-Laplace",
            "spurious currents, finest mesh (sigma/eta)",
            "spurious currents fall with h at eps = 0.1",
        ]

    #: the bands ``lcverify compare`` judges this scene's observables with (its checks' own)
    compare_tolerances = {
        "pressure_jump": LAPLACE_TOL,
        "max_speed": (0.0, SPURIOUS_MAX),
        "ladder:error": (0.0, LAPLACE_TOL),
        "ladder:volume_change": (0.0, VOLUME_TOL),
    }
    settings = {
        "solver": RETRACTION_SOLVER,
        "t_end": Setting(1.0, "time to relax, in eta R / sigma", low=0.1, high=20.0),
        "domain_half": Setting(3.0, "half edge of the box, in R", low=2.0, high=10.0),
    }

    def run(self, level, settings, progress=None, workdir=None):
        from lcverify import theory

        self.check_level(level)
        solve = load(settings["solver"], self.problem_kind)
        rungs = RUNGS + (((0.0125, 2.0),) if level >= 1 else ())
        cost, rows = Cost(), []
        with Timer(cost):
            for eps, cpe in rungs:
                prob = RetractionProblem(
                    self.geometry,
                    0.0,
                    1.0,
                    eps,
                    mobility(eps),
                    0.0,
                    settings["t_end"],
                    (),
                    settings["domain_half"],
                    cpe,
                )
                table, c = solve(
                    prob, progress=progress, **checkpoint_keyword(workdir, f"eps{eps:g}-cpe{cpe:g}")
                )
                cost.dofs += c["dofs"]
                cost.steps += c["steps"]
                cost.newton_iterations += c["newton_iterations"]
                cost.linear_solver = c.get("linear_solver", "")
                last = table.iloc[-1]
                rows.append(
                    {
                        "eps": eps,
                        "cells_per_eps": cpe,
                        "h": eps / cpe,
                        "dofs": c["dofs"],
                        "pressure_jump": last.pressure_jump,
                        "max_speed": last.max_speed,
                        "volume_change": last.volume / table.volume.iloc[0] - 1.0,
                        "wall_seconds": c["wall_seconds"],
                    }
                )
        ladder = pd.DataFrame(rows)
        laplace = theory.laplace_pressure_jump(1.0, 1.0, self.geometry)
        ladder["laplace"] = laplace
        ladder["error"] = (ladder.pressure_jump / laplace - 1.0).abs()
        obs = pd.DataFrame(
            [
                {
                    "t": settings["t_end"],
                    "pressure_jump": ladder.pressure_jump.iloc[-1],
                    "max_speed": ladder.max_speed.iloc[-1],
                }
            ]
        )
        return Run(self.name, level, settings, obs, cost, tables={"ladder": ladder})

    def checks(self, run):
        from lcverify import theory

        lad = run.tables["ladder"]
        laplace = theory.laplace_pressure_jump(1.0, 1.0, self.geometry)
        eps_ladder = lad[lad.cells_per_eps == 2.0].sort_values("eps", ascending=False)
        error = (eps_ladder.pressure_jump / laplace - 1.0).abs()
        finest = eps_ladder.iloc[-1]
        p, ok, rule = judge_order(eps_ladder.eps, error, 2.0, ORDER_BAND, "all")
        two = eps_ladder.iloc[-2:]
        extrapolated = richardson_extrapolate(two.eps, two.pressure_jump, 2.0)
        h_pair = lad[lad.eps == 0.1].sort_values("h", ascending=False)
        return [
            self.within(
                "pressure jump against Young-Laplace (finest eps)",
                finest.pressure_jump,
                laplace,
                LAPLACE_TOL,
                f"eps = {finest.eps:g}; error {abs(finest.pressure_jump / laplace - 1):.3%}",
            ),
            self.verdict("pressure-jump error falls like eps^2", p, 2.0, ORDER_BAND, ok, rule),
            self.within(
                "pressure jump extrapolated to eps -> 0 against Young-Laplace",
                extrapolated,
                laplace,
                EXTRAPOLATED_TOL,
                f"eps^2 Richardson value of eps = {two.eps.iloc[0]:g}, {two.eps.iloc[1]:g}: "
                f"{extrapolated:.6g}; error {abs(extrapolated / laplace - 1):.3%}",
            ),
            self.verdict(
                "spurious currents, finest mesh (sigma/eta)",
                finest.max_speed,
                0.0,
                SPURIOUS_MAX,
                finest.max_speed <= SPURIOUS_MAX,
                "max |v| at t_end",
            ),
            self.verdict(
                "spurious currents fall with h at eps = 0.1",
                h_pair.max_speed.iloc[-1] / h_pair.max_speed.iloc[0],
                1.0,
                0.0,
                h_pair.max_speed.iloc[-1] < h_pair.max_speed.iloc[0],
                "ratio max|v|(h = eps/2) / max|v|(h = eps); must be < 1",
            ),
        ]

    def report_section(self, run, out_dir):
        from lcverify.report.tables import markdown_table

        return "## Ladder\n\n" + markdown_table(run.tables["ladder"]) + "\n"


class StaticDropPlanar(StaticDrop):
    name = "static-drop-planar"
    summary = "drop at rest, planar: pressure jump against sigma/R, spurious currents, over h and eps"
    geometry = "planar"


class StaticDropAxi(StaticDrop):
    name = "static-drop-axi"
    summary = "drop at rest, axisymmetric: pressure jump against 2 sigma/R, spurious currents, over h and eps"
    geometry = "axisymmetric"


SCENES = [StaticDropPlanar(), StaticDropAxi()]
