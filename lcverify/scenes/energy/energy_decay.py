r"""energy-decay-*: the discrete free energy falls and its budget closes as dt -> 0.

Four subsystems whose continuous model dissipates its free energy
(:class:`lcverify.protocol.EnergyProblem`, unit square with walls, smooth non-equilibrium data,
implicit Euler, dt = 0.02 / 2^k, k = 0..3, to t = 0.2):

* ``energy-decay-ch``: Cahn-Hilliard, dF_m/dt = -gamma int |grad mu|^2;
* ``energy-decay-q``: the Q gradient flow, d(F_LdG + F_e)/dt = -(1/Gamma) int |d_t Q|^2;
* ``energy-decay-chns``: Cahn-Hilliard-Navier-Stokes (uniform density, no gravity),
  d(F_m + F_kin)/dt = -gamma int |grad mu|^2 - int 2 eta D:D;
* ``energy-decay-q-flow``: Q with flow at phi = -1 (advection, co-rotation, the nematic stress,
  inertia), d(F_LdG + F_e + F_kin)/dt = -Gamma int H:H - int 2 eta D:D. The co-rotation S
  and the nematic stress tau_n exchange energy between order and flow; the budget closes only
  if the two are each other's adjoint, so this checks the coupling's structure (with S
  switched off and tau_n kept, the residual stays at 12-18 % of the dissipation whatever dt).

Checks: E(t^{n+1}) <= E(t^n) (E = F + F_kin) at every step of every run; the budget residual
r = (E^{n+1} - E^n)/dt + D^{n+1}, its maximum over the second half of the run relative to the
dissipation there, falls at order >= 1 - 0.15 (implicit Euler is first order) on the last pair.
The first half is left out: the initial layer of the non-equilibrium data is stiff, and there
the closure converges more slowly (order 0.5-0.9 measured), as expected of implicit Euler on a
stiff transient.

Cost at level 0: seconds each (q-flow about 1 minute).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from lcverify.convergence import ORDER_TOL, judge_order
from lcverify.errors import SettingError
from lcverify.protocol import EnergyProblem, load
from lcverify.runs import Cost, Run, Timer
from lcverify.scenes.base import Scene, Setting

DT0 = 0.02
T_END = 0.2


def coefficients(subsystem: str):
    """The mms-full coefficients with uniform density and no gravity (so the kinetic energy is
    the only other reservoir); CHNS with a slower Cahn-Hilliard and a thinner fluid, so that
    the capillary force drives a flow that matters in the budget."""
    from lcverify.scenes.mms.nematic import coefficients as full

    c = full().with_(rho_n=1.0, rho_i=1.0, g=0.0)
    if subsystem == "chns":
        c = c.with_(gamma=0.005, eta_i=0.05, eta_n=0.05)
    return c


class EnergyDecay(Scene):
    max_level = 1
    problem_kind = "energy"
    subsystem = ""

    settings = {
        "solver": Setting(
            "reference_solver.skfem.energy:solve",
            "implementation: package.module:callable taking an EnergyProblem",
        ),
        "cells": Setting(8, "cells per side of the unit square", low=2, high=64),
    }

    def check_names(self, settings):
        return ["free energy non-increasing at every step", "energy budget closes at order 1 in dt"]

    def run(self, level, settings, progress=None, workdir=None):
        self.check_level(level)
        solve = load(settings["solver"], self.problem_kind)
        cost, rows, last = Cost(), [], None
        with Timer(cost):
            for k in range(4 + level):
                dt = DT0 / 2**k
                table, c = solve(
                    EnergyProblem(self.subsystem, coefficients(self.subsystem), settings["cells"], dt, T_END),
                    progress=progress,
                )
                cost.dofs += int(c["dofs"])
                cost.steps += int(c["steps"])
                cost.newton_iterations += int(c.get("newton_iterations", 0))
                late = table[table.t > T_END / 2 + 1e-12]
                rows.append(
                    {
                        "dt": dt,
                        "max_increase": float(np.diff(table.E.values).max()),
                        "late_residual": float(np.abs(late.residual).max() / late.dissipation.max()),
                        "closure": float(
                            abs(table.E.iloc[-1] - table.E.iloc[0] + dt * table.dissipation.iloc[1:].sum())
                            / (table.E.iloc[0] - table.E.iloc[-1])
                        ),
                        "E_start": float(table.E.iloc[0]),
                        "E_end": float(table.E.iloc[-1]),
                        "max_diss_visc_over_D": float((table.diss_visc / table.dissipation).max()),
                        "wall_seconds": float(c["wall_seconds"]),
                    }
                )
                last = table
        return Run(self.name, level, settings, last, cost, tables={"budget": pd.DataFrame(rows)})

    def checks(self, run):
        lad = run.tables["budget"]
        worst = float(lad.max_increase.max())
        p, ok, rule = judge_order(lad.dt, lad.late_residual, 1.0, ORDER_TOL, "min")
        return [
            self.verdict(
                "free energy non-increasing at every step",
                worst,
                0.0,
                0.0,
                worst <= 0.0,
                f"largest F^(n+1) - F^n over {len(lad)} runs (dt {lad.dt.max():g} .. {lad.dt.min():g})",
            ),
            self.verdict(
                "energy budget closes at order 1 in dt",
                p,
                1.0,
                ORDER_TOL,
                ok,
                f"{rule}; relative residual over t > {T_END / 2:g}: "
                + ", ".join(f"{v:.3e}" for v in lad.late_residual),
            ),
        ]

    def report_section(self, run, out_dir):
        from lcverify.report.tables import markdown_table

        return "## Budget over the dt ladder\n\n" + markdown_table(run.tables["budget"]) + "\n"


GAMMAS = (0.05, 0.0125, 0.003125)


class EnergyBudgetFull(EnergyDecay):
    """energy-budget-full: the full model, where eq. (10) keeps the nematic energy out of mu.

    Then the energy law is dE/dt = -D + P with the missing power P = -gamma int grad mu_nem .
    grad mu, mu_nem = dF_nem/dphi (concentration, anchoring; the nematic and anchoring Ericksen
    stresses balance the advective part, reference_solver.skfem.energy.missing_power). So the
    plain residual dE/dt + D does not vanish as dt -> 0 and falls with the mobility, and the
    residual with P subtracted closes at O(dt). Measured over gamma = 0.05, 0.0125, 0.003125 at
    dt = 0.005 and 0.0025 (t <= 0.1, the same data as energy-decay-q-flow plus a wavy phi).
    Checks: the plain residual is a model effect (halving dt changes it by less than 25 %) and
    falls as gamma falls (the fitted exponent is reported); the residual less P, relative to the
    dissipation, falls at order >= 1 - 0.15 in dt at every gamma (implicit Euler). The last check
    judges every term of the model against F: a wrong sign or factor in M, G, S, tau_n, tau_ae or
    the concentration that the energies do not share leaves an O(1) residual.
    """

    name = "energy-budget-full"
    summary = "full model: the budget residual left by the simplified mu of eq. (10), against gamma"
    subsystem = "full"
    max_level = 0
    settings = {
        **EnergyDecay.settings,
        "gammas": Setting(
            ",".join(f"{g:g}" for g in GAMMAS), "the mobilities gamma of the ladder (comma list, >= 2 values)"
        ),
    }

    @staticmethod
    def gammas(text) -> list[float]:
        try:
            values = sorted({float(v) for v in str(text).split(",") if v.strip()}, reverse=True)
        except ValueError:
            raise SettingError(f"setting 'gammas': expected a comma list of numbers, got {text!r}") from None
        if len(values) < 2 or not all(0.0 < v <= 1.0 and np.isfinite(v) for v in values):
            raise SettingError(f"setting 'gammas' = {text!r}: needs at least 2 values in (0, 1]")
        return values

    def check_names(self, settings):
        return [
            "budget residual is not a time-step error",
            "budget residual falls with gamma",
            "budget with the missing power of eq. (10) closes at order 1 in dt",
        ]

    def run(self, level, settings, progress=None, workdir=None):
        self.check_level(level)
        solve = load(settings["solver"], self.problem_kind)
        cost, rows = Cost(), []
        with Timer(cost):
            for gamma in self.gammas(settings["gammas"]):
                for dt in (0.005, 0.0025):
                    c = coefficients("q-flow").with_(gamma=gamma)
                    table, info = solve(
                        EnergyProblem("full", c, settings["cells"], dt, 0.1), progress=progress
                    )
                    cost.dofs += int(info["dofs"])
                    cost.steps += int(info["steps"])
                    late = table[table.t > 0.05 + 1e-12]
                    rows.append(
                        {
                            "gamma": gamma,
                            "dt": dt,
                            "late_residual": float(np.abs(late.residual).max() / late.dissipation.max()),
                            "late_residual_less_P": float(
                                np.abs(late.residual - late.missing_power).max() / late.dissipation.max()
                            ),
                            "max_increase": float(np.diff(table.E.values).max()),
                            "wall_seconds": float(info["wall_seconds"]),
                        }
                    )
        table = pd.DataFrame(rows)
        fine = table[table.dt == table.dt.min()]
        obs = pd.DataFrame(
            [{"t": 0.1, **{f"residual_gamma_{g:g}": r for g, r in zip(fine.gamma, fine.late_residual)}}]
        )
        return Run(self.name, level, settings, obs, cost, tables={"budget": table})

    def checks(self, run):
        lad = run.tables["budget"]
        fine = lad[lad.dt == lad.dt.min()].sort_values("gamma")
        coarse = lad[lad.dt == lad.dt.max()].sort_values("gamma")
        change = float((np.abs(fine.late_residual.values / coarse.late_residual.values - 1.0)).max())
        res = fine.late_residual.values
        slope = float(np.polyfit(np.log(fine.gamma.values), np.log(res), 1)[0])
        falls = bool(np.all(np.diff(res) > 0))  # sorted by increasing gamma
        return [
            self.verdict(
                "budget residual is not a time-step error",
                change,
                0.0,
                0.25,
                change <= 0.25,
                "largest relative change of the residual when dt halves (0.005 -> 0.0025)",
            ),
            self.verdict(
                "budget residual falls with gamma",
                slope,
                0.0,
                0.0,
                falls,
                "relative residual at gamma "
                + ", ".join(f"{g:g}: {v:.3e}" for g, v in zip(fine.gamma, res))
                + f"; fitted exponent {slope:.2f}",
            ),
            self._closure_verdict(lad),
        ]

    def _closure_verdict(self, lad):
        orders = []
        for gamma, g in lad.groupby("gamma"):
            p, _, _ = judge_order(g.dt, g.late_residual_less_P, 1.0, ORDER_TOL, "min")
            orders.append((gamma, p, g.sort_values("dt").late_residual_less_P.iloc[0]))
        worst = min(p for _, p, _ in orders)
        return self.verdict(
            "budget with the missing power of eq. (10) closes at order 1 in dt",
            worst,
            1.0,
            ORDER_TOL,
            worst >= 1.0 - ORDER_TOL,
            "order of |dE/dt + D - P| / D (t > 0.05) from dt 0.005 to 0.0025 at gamma "
            + ", ".join(f"{g:g}: {p:.2f} (finest {r:.2e})" for g, p, r in orders),
        )


def _scene(subsystem, summary):
    cls = type(f"EnergyDecay_{subsystem}", (EnergyDecay,), {})
    cls.name, cls.subsystem, cls.summary = f"energy-decay-{subsystem}", subsystem, summary
    return cls()


SCENES = [
    _scene("ch", "Cahn-Hilliard: discrete energy falls, budget with gamma |grad mu|^2 closes at O(dt)"),
    _scene("q", "Q gradient flow: discrete energy falls, budget with |d_t Q|^2 / Gamma closes at O(dt)"),
    _scene(
        "chns", "Cahn-Hilliard-Navier-Stokes: energy falls, budget with capillary and viscous dissipation"
    ),
    _scene("q-flow", "Q with flow: energy falls, budget closes only if co-rotation and nematic stress match"),
    EnergyBudgetFull(),
]
