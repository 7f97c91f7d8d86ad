r"""newtonian-retraction-large-planar, newtonian-retraction-large-axi: the paper's deformation
against the sharp-interface drop.

The Newtonian drop of the retraction scenes (creeping flow, viscosity ratio lambda, the scenes'
mobility gamma = 0.1 gamma_0 (eps/0.02)^2, step tolerance 2.5e-4, 2 cells per eps in the band)
released from a large deformation, the paper's a0 = 0.8, b0 = 1.25 (D0 = 0.2195 planar, 0.1658
axisymmetric) or D0 = 0.3, relaxes for t in [0, 4.2] (eta_host R / sigma). Small-deformation
theory does not reach these amplitudes; the reference is the sharp-interface Stokes drop in an
unbounded host computed by the boundary-integral solver (:mod:`lcverify.theory.sharp_drop`,
stored D(t), spectrally accurate, uncertainty below 1e-10; it shares no formula with the
phase-field model but the Stokes equations and the Young-Laplace jump).

Runs: an eps ladder at the largest box (``cahns``, coarse to fine, the last judged) and a box
ladder at the finest eps (``boxes``; free-slip walls at domain_half). Checks, on the judged run
(finest eps, largest box), all against the sharp D(t) read at the run's own times:

* the largest |D - D_sharp| over the run within ``LARGE_TOL`` D0;
* the error falls as eps is refined (at the largest box): the run's largest error below the
  coarser rung's (the observed order is in the detail; the diffuse interface's correction is
  first order in eps, the walls' does not fall with eps);
* the walls slow the drop: the error falls as the box grows (at the finest eps);
* the drop's volume and the energy law, as in the retraction scenes.

LARGE_TOL = 1.5 % of D0 was set after the first measurement at lambda = 1
(docs/boundary_integral.md: 0.43 % planar at 20 R, 0.78 % axisymmetric at 10 R, cahn 0.04),
with a margin of about 2; a 10 % error in the surface tension moves D(2) by about 4 % of D0.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from lcverify import model as m
from lcverify import theory
from lcverify.energy_budget import ENERGY_CHECKS, budget_verdicts
from lcverify.pool import solve_all
from lcverify.protocol import RetractionProblem, load
from lcverify.runs import Cost, Run, Timer
from lcverify.scenes.base import Scene, Setting, SettingError
from lcverify.scenes.drops.retraction import (
    FIT_WINDOW,
    LAW,
    MOBILITY_FACTOR,
    RETRACTION_SOLVER,
    RTOL,
    VOLUME_TOL,
    mobility,
)

LARGE_TOL = 0.015  # of D0
T_END = 4.2
#: the times at which the ladder table reports the error
TIMES = (1.0, 2.0, 4.0)
CHECKS = (
    "D(t) against the sharp-interface drop",
    "error falls as eps is refined",
    "error falls as the box grows",
    "drop volume loss",
)


def _numbers(name: str, text: str) -> list[float]:
    try:
        values = [float(x) for x in str(text).split(",")]
    except ValueError:
        raise SettingError(f"setting {name!r} = {text!r}: a comma list of numbers") from None
    if len(values) < 2 or len(set(values)) != len(values) or not all(v > 0 for v in values):
        raise SettingError(f"setting {name!r} = {text!r}: two or more distinct positive numbers")
    return values


def paper_deformation(geometry: str) -> float:
    """D0 of the paper's a0, b0 (appendix; equal area or volume)."""
    g = m.DROP_GEOMETRY["qiu2021-planar" if geometry == "planar" else "qiu2021-axisymmetric"]
    return (g["b0"] - g["a0"]) / (g["b0"] + g["a0"])


def max_error(table: pd.DataFrame, geometry: str, D0: float, ratio: float) -> float:
    """max_t |D(t) - D_sharp(t)| over the rows of ``table``."""
    return theory.sharp_drop.largest_error(geometry, D0, ratio, table.t.to_numpy(float), table.D)


class LargeRetraction(Scene):
    geometry = ""
    quick = False
    max_level = 1
    problem_kind = "retraction"

    def check_settings(self, settings):
        cahns = _numbers("cahns", settings["cahns"])
        boxes = _numbers("boxes", settings["boxes"])
        if any(not 2.0 <= b <= 40.0 for b in boxes) or any(not 0.005 <= c <= 0.2 for c in cahns):
            raise SettingError("settings 'boxes' in [2, 40] R and 'cahns' in [0.005, 0.2]")
        D0 = self.deformation(settings)
        if not theory.sharp_drop.available(self.geometry, D0, settings["viscosity_ratio"]):
            raise SettingError(
                f"no sharp-interface curve for D0 = {D0:.6g}, "
                f"viscosity_ratio = {settings['viscosity_ratio']!r}"
            )

    def check_names(self, settings):
        return [*CHECKS, *ENERGY_CHECKS]

    def deformation(self, settings) -> float:
        return paper_deformation(self.geometry) if settings["D0"] == "paper" else float(settings["D0"])

    def rungs(self, level, settings) -> list[tuple[str, float, float]]:
        """(ladder, cahn, domain_half), coarse to fine; the last is the judged run."""
        cahns = sorted(_numbers("cahns", settings["cahns"]), reverse=True)
        cahns = [c / 2**level for c in cahns]
        boxes = sorted(_numbers("boxes", settings["boxes"]))
        out = [("box", cahns[-1], b) for b in boxes[:-1]]
        out += [("eps", c, boxes[-1]) for c in cahns]
        return out

    def run(self, level, settings, progress=None, workdir=None):
        self.check_level(level)
        solve = load(settings["solver"], self.problem_kind)
        D0, ratio = self.deformation(settings), settings["viscosity_ratio"]
        rungs = self.rungs(level, settings)
        problems = [
            RetractionProblem(
                self.geometry, D0, ratio, c, MOBILITY_FACTOR * mobility(c), 0.0, T_END, (), L, 2.0, rtol=RTOL
            )
            for _, c, L in rungs
        ]
        names = [f"large-cahn{c:g}-box{L:g}" for _, c, L in rungs]
        cost = Cost()
        with Timer(cost):
            results = solve_all(solve, problems, names, progress, workdir, settings["processes"])
        rows, curves = [], []
        for (ladder, c, L), (table, rc) in zip(rungs, results):
            cost.dofs += rc["dofs"]
            cost.steps += rc["steps"]
            cost.newton_iterations += rc["newton_iterations"]
            row = {"ladder": ladder, "cahn": c, "domain_half": L, "dofs": rc["dofs"], "steps": rc["steps"]}
            for tt in TIMES:
                row[f"D(t={tt:g})"] = float(np.interp(tt, table.t, table.D))
            row["wall_seconds"] = rc["wall_seconds"]
            rows.append(row)
            curves.append(pd.DataFrame({"rung": f"cahn {c:g}, box {L:g}", "t": table.t, "D": table.D}))
        judged = results[-1][0].copy()
        judged["D_sharp"] = theory.sharp_drop.deformation(self.geometry, D0, ratio, judged.t.to_numpy(float))
        params = {**settings, "D0_value": D0, "cahn_used": rungs[-1][1], "domain_half_used": rungs[-1][2]}
        tables = {"ladder": pd.DataFrame(rows), "curves": pd.concat(curves, ignore_index=True)}
        return Run(self.name, level, params, judged, cost, tables=tables)

    def _errors(self, run, settings):
        """Each rung's largest error against the sharp D(t), from the stored curves."""
        D0, ratio = self.deformation(settings), settings["viscosity_ratio"]
        lad = run.tables["ladder"]
        curves = run.tables["curves"]
        out = []
        for row in lad.itertuples():
            curve = curves[curves.rung == f"cahn {row.cahn:g}, box {row.domain_half:g}"]
            out.append(max_error(curve, self.geometry, D0, ratio) if len(curve) else math.nan)
        return lad.assign(max_error=out)

    def _richardson(self, run, coarse, fine, D0, ratio) -> float:
        """max_t |D_0 - D_sharp| of the first-order extrapolation D_0 = (r D_fine - D_coarse)/(r - 1),
        r = cahn_coarse / cahn_fine, on the fine rung's times."""
        curves = run.tables["curves"]
        a = curves[curves.rung == f"cahn {coarse.cahn:g}, box {coarse.domain_half:g}"]
        b = curves[curves.rung == f"cahn {fine.cahn:g}, box {fine.domain_half:g}"]
        t = b.t.to_numpy(float)
        t = t[t <= a.t.max()]
        r = coarse.cahn / fine.cahn
        D0_ex = (r * np.interp(t, b.t, b.D) - np.interp(t, a.t, a.D)) / (r - 1.0)
        return theory.sharp_drop.largest_error(self.geometry, D0, ratio, t, D0_ex)

    def checks(self, run):
        settings = self.settings_of(run)
        D0, ratio = self.deformation(settings), settings["viscosity_ratio"]
        obs = run.observables
        worst = max_error(obs, self.geometry, D0, ratio)
        lad = self._errors(run, settings)
        fine = lad.iloc[-1]
        out = [
            self.verdict(
                CHECKS[0],
                worst / D0,
                0.0,
                LARGE_TOL,
                worst <= LARGE_TOL * D0,
                f"max_t |D - D_sharp| = {worst:.3e} ({worst / D0:.2%} of D0 = {D0:.4g}) at cahn "
                f"{fine.cahn:g}, box {fine.domain_half:g}; sharp curve's uncertainty "
                f"{theory.sharp_drop.uncertainty(self.geometry, D0, ratio):.1e}",
            )
        ]
        eps = lad[lad.ladder == "eps"]
        coarse = eps.iloc[-2]
        order = math.log(coarse.max_error / fine.max_error) / math.log(coarse.cahn / fine.cahn)
        rich = self._richardson(run, coarse, fine, D0, ratio)
        out.append(
            self.verdict(
                CHECKS[1],
                fine.max_error / coarse.max_error,
                1.0,
                0.0,
                fine.max_error < coarse.max_error,
                f"largest error {coarse.max_error:.3e} (cahn {coarse.cahn:g}) -> {fine.max_error:.3e} "
                f"(cahn {fine.cahn:g}), observed order {order:.2f}; extrapolated to eps -> 0 at first "
                f"order: {rich:.3e}",
            )
        )
        box = lad[(lad.ladder == "box") | (lad.index == lad.index[-1])].sort_values("domain_half")
        falls = bool(np.all(np.diff(box.max_error.to_numpy(float)) < 0))
        out.append(
            self.verdict(
                CHECKS[2],
                float(box.max_error.iloc[-1] / box.max_error.iloc[0]),
                1.0,
                0.0,
                falls,
                "largest error by box (cahn "
                f"{fine.cahn:g}): "
                + ", ".join(f"{r.domain_half:g} R {r.max_error:.3e}" for r in box.itertuples()),
            )
        )
        loss = abs(obs.volume.iloc[-1] / obs.volume.iloc[0] - 1.0)
        out.append(self.verdict(CHECKS[3], loss, 0.0, VOLUME_TOL, loss <= VOLUME_TOL, "|V(t_end)/V(0) - 1|"))
        small = (
            theory.retraction_time_planar
            if self.geometry == "planar"
            else theory.retraction_time_axisymmetric
        )
        out += budget_verdicts(self, obs, FIT_WINDOW[0] * small(ratio), LAW)
        return out

    def report_section(self, run, out_dir):
        from lcverify.report.figures import plt, scene_figure
        from lcverify.report.tables import markdown_table

        settings = self.settings_of(run)
        D0, ratio = self.deformation(settings), settings["viscosity_ratio"]
        lad = self._errors(run, settings)
        fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
        t = np.linspace(0.0, T_END, 400)
        sharp = theory.sharp_drop.deformation(self.geometry, D0, ratio, t)
        ax[0].plot(t, sharp, "k-", lw=2.5, alpha=0.4, label="sharp interface (boundary integral)")
        for rung, curve in run.tables["curves"].groupby("rung", sort=False):
            ax[0].plot(curve.t, curve.D, label=rung)
            error = curve.D - theory.sharp_drop.deformation(self.geometry, D0, ratio, curve.t.to_numpy(float))
            ax[1].plot(curve.t, error / D0, label=rung)
        ax[0].set(xlabel="t  (eta_host R / sigma)", ylabel="D")
        ax[0].legend(fontsize=7)
        ax[1].axhline(0.0, color="k", lw=0.8)
        ax[1].set(xlabel="t  (eta_host R / sigma)", ylabel="(D - D_sharp) / D0")
        ax[1].legend(fontsize=7)
        for ladder, marker in (("eps", "o-"), ("box", "s")):
            part = lad[(lad.ladder == ladder) | ((ladder == "box") & (lad.index == lad.index[-1]))]
            ax[2].loglog(part.wall_seconds, part.max_error / D0, marker, label=f"{ladder} ladder")
            for r in part.itertuples():
                ax[2].annotate(
                    f"{r.cahn:g}/{r.domain_half:g}R", (r.wall_seconds, r.max_error / D0), fontsize=7
                )
        ax[2].set(xlabel="wall seconds", ylabel="max |D - D_sharp| / D0")
        ax[2].legend(fontsize=7)
        fig.suptitle(f"{self.name}, lambda = {ratio:g}, D0 = {D0:.4g}", fontsize=10)
        path = scene_figure(fig, out_dir, self.name)
        return (
            f"## D(t) against the sharp-interface drop\n\n![D(t)](figures/{path.name})\n\n"
            + markdown_table(lad)
            + "\n"
        )


def _settings(boxes: str) -> dict:
    return {
        "solver": RETRACTION_SOLVER,
        "viscosity_ratio": Setting(
            1.0, "eta_drop / eta_host (the sharp curves are tabulated at 0.5, 1, 2)", choices=(0.5, 1.0, 2.0)
        ),
        "D0": Setting(
            "paper", "'paper' (a0 = 0.8, b0 = 1.25 of the appendix) or '0.3'", choices=("paper", "0.3")
        ),
        "cahns": Setting("0.08,0.04", "eps / R ladder at the largest box (level 1 halves each)"),
        "boxes": Setting(boxes, "domain_half ladder (R) at the finest eps; the largest holds the eps ladder"),
        "processes": Setting(2, "worker processes running the rungs side by side", low=1, high=2),
    }


class LargeRetractionPlanar(LargeRetraction):
    name = "newtonian-retraction-large-planar"
    summary = "the paper's planar drop deformation (D0 0.22) relaxing, against the boundary-integral D(t)"
    geometry = "planar"
    # 2D Stokes walls cost about (R/L)^2 (docs/boundary_integral.md): the eps ladder at 20 R
    settings = _settings("10,20")


class LargeRetractionAxi(LargeRetraction):
    name = "newtonian-retraction-large-axi"
    summary = (
        "the paper's axisymmetric drop deformation (D0 0.17) relaxing, against the boundary-integral D(t)"
    )
    geometry = "axisymmetric"
    settings = _settings("5,10")


SCENES = [LargeRetractionPlanar(), LargeRetractionAxi()]
