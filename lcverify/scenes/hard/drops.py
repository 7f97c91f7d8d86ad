r"""hard-thin-interface, hard-large-steps, hard-density-viscosity-ratio: Newtonian drops built to
break the solver (the Cahn-Hilliard-Navier-Stokes model of the retraction scenes, axisymmetric,
quarter domain, units R = sigma = eta_host = 1, mobility gamma = 4e-4 (eps/0.02)^2).

Bounds judged in every scene:

* phi within the Gibbs-Thomson band. At rest mu is uniform and its jump condition
  mu [phi] = sigma kappa with mu = lambda eps^-2 (phi^3 - phi) ~ 2 lambda eps^-2 (phi -+ 1) and
  lambda = 3 eps sigma / (2 sqrt 2) (eq. 23) shift both bulks by
  delta = sqrt(2) kappa eps / 6 = sqrt(2) eps / (3 R) for a sphere (kappa = 2/R): phi = -1 - delta
  inside (measured -1.038 at eps = 0.08 R, delta = 0.0377). The band is |phi| <= 1 + 2 delta:
  twice the equilibrium shift, for the transient and the higher curvature of a deformed drop.
* every recorded value finite, and the solver's own flag that every unknown is finite.
* a run that cannot continue stops with a message naming the step, the time and the reason
  (an implementation raises RuntimeError, the reference solver's StepFailure, optionally with
  ``table`` and ``cost`` of the steps done); the scene records it in the table ``cases``.

Drop volume: the spheroid through the axis crossings, V = 4 pi a^2 b / 3 (exact for the initial
spheroid and for a sphere, O(D^2) for a relaxing drop); the phase integral int (1 - phi)/2, which
the scheme conserves by construction, is given alongside. The volume inside phi = 0 is what the
Cahn-Hilliard shrinkage (Yue, Zhou & Feng, J. Fluid Mech. 2007) takes away.

``hard-thin-interface``: a drop at rest at Cahn number eps/R = 0.01, 2 cells per eps in the band
(drop.band_mesh), t_end = 0.06 (3 steps). Checks: completes, phi band, finite, the pressure jump
against Young-Laplace 2 sigma/R within 1 % (the diffuse-interface correction falls like eps^2:
0.46 % at eps = 0.025, static-drop-axi, so about 0.07 % here), the volume inside phi = 0 within
1 %, spurious currents below 1e-3 sigma/eta (the bound of static-drop-axi).

``hard-large-steps``: the retraction of newtonian-retraction-axi (D0 = 0.05, lambda = 1) at
eps = 0.08 R, L = 4 R, to t = 3, once with dt0 = dt_max = 1 (0.46 tau, far too large: Newton
fails on the first step) and once at the normal steps (dt0 = 0.02, dt_max = 0.25). Checks:
rejected steps counted (> 0: the case was hard), both runs complete, D at t = 1, 2, 3 agrees
with the normal-step run within 2 % (the normal run's own time-step error on tau is 0.6 %,
retraction.py, so about 0.8 % on D at t = 1.4 tau; two runs, twice that, rounded up), phi band,
finite. Measured: 1 rejection (Newton at dt = 1), 9 accepted steps against 21, D within +1.05 %,
+0.84 %, +0.02 % at t = 1, 2, 3. With dt_large = 0.5 Newton converges and the first step, which
the stepper accepts without an error estimate (it has no predictor yet), is taken whole: D is
then +3.6 % off at every time and the check fails.

``hard-density-viscosity-ratio``: a deformed drop (D0 = 0.05, eps = 0.04 R, L = 4 R, host
Reynolds number rho_host sigma R / eta_host^2 = 1) with density ratio 1000 and viscosity ratio
100, eqs. (17)-(18), both ways round: a heavy viscous drop in a light host (water in air:
rho_drop/rho_host = 1000, eta_drop/eta_host = 100, t_end = 2; tau = 96 by Rallison, so D falls
only about 2 %) and a light bubble in a heavy host (air in water: host/drop = 1000 and 100,
t_end = 2). Checks for each: completes or fails cleanly with step, time and reason (either is the
outcome asked for this case); phi band; finite; the density of eq. (17) positive at the extremes
of phi (a density is positive; rho(phi) is linear, so it turns negative where
phi < -(rho_i + rho_n)/(rho_i - rho_n) = -1.002 for the bubble, which the Gibbs-Thomson shift
-1 - delta = -1.019 passes); D decays (|D| at the last time below |D(0)|); the volume inside
phi = 0 within 1 %. Measured: the heavy drop completes (D 0.0500 -> 0.0487) but loses 2.6 % of
its volume inside phi = 0 by t = 2 (Cahn-Hilliard shrinkage at eps = 0.04 R, not the ratios);
the bubble stops cleanly at step 3, t = 0.06, where phi = -1.003 gives rho = -4.7e-4 rho_host
(the reference solver refuses a negative density; without that, at eps = 0.08 R, it ran on to
t = 0.24 and blew up, max |v| ~ 1e4, after about 400 s). Both failures are recorded as failed
checks.
Hard-thin-interface measured: phi in [-1.0014, 1], Delta p = 2.0008 (+0.04 %), volume -0.06 %,
max |v| = 4.6e-5.

Cost (measured, CPU seconds of one core; wall with the 2-core machine shared in brackets):
hard-thin-interface 22 s (34 s; 140 k DOFs), hard-large-steps 29 s (44 s; 20 k DOFs, two
runs), hard-density-viscosity-ratio 27 s (31 s; 43 k DOFs, two runs).
"""

from __future__ import annotations

import math
import time
from abc import abstractmethod
from types import SimpleNamespace

import numpy as np
import pandas as pd

from lcverify import model as m
from lcverify.protocol import RetractionProblem, load
from lcverify.scenes.base import Setting
from lcverify.scenes.drops.retraction import RETRACTION_SOLVER, mobility
from lcverify.scenes.hard.common import VOLUME_TOL, CaseRuns, case_row

GEOMETRY = "axisymmetric"
LAPLACE_TOL = 0.01
SPURIOUS_MAX = 1e-3
LARGE_STEP_D_TOL = 0.02
NORMAL_STEPS = (0.02, 0.25)  # dt0, dt_max of drop.DropOptions, used by newtonian-retraction-axi


def spheroid_volume(a, b):
    """V = 4 pi a^2 b / 3 of the spheroid with semi-axes a (equatorial) and b (polar)."""
    return 4.0 * math.pi * np.asarray(a) ** 2 * np.asarray(b) / 3.0


def density(phi, rho_host: float, rho_drop: float):
    """rho = (1 + phi)/2 rho_i + (1 - phi)/2 rho_n, eq. (17) (phi = 1: host, phi = -1: drop), from
    :func:`lcverify.model.density`."""
    return m.density(phi, SimpleNamespace(rho_i=rho_host, rho_n=rho_drop))


def attempt(solve, problem: RetractionProblem, case: str, progress=None) -> tuple[pd.DataFrame, dict]:
    """Run ``solve`` on ``problem``: (table, row of the table ``cases``); a RuntimeError (the run
    cannot continue) is recorded with the steps done before it, not raised."""
    start = time.perf_counter()
    failure, cost = "", {}
    try:
        table, cost = solve(problem, progress=progress)
    except RuntimeError as exc:
        failure = f"{exc}" or type(exc).__name__
        table, cost = getattr(exc, "table", None), getattr(exc, "cost", None) or {}
    table = table if isinstance(table, pd.DataFrame) else pd.DataFrame()
    return table, case_row(case, problem.t_end, table, cost, failure, start)


class HardDrop(CaseRuns):
    """A drop scene whose runs are stored as tables ``series_<key>`` plus one table ``cases``."""

    problem_kind = "retraction"
    band_geometry = GEOMETRY

    @abstractmethod
    def problems(self, settings) -> list[tuple[str, RetractionProblem]]:
        """(key, problem) pairs, one per run."""

    def attempt_case(self, settings, key, problem, progress):
        return attempt(load(settings["solver"], self.problem_kind), problem, key, progress)

    def volume(self, check, run, key):
        """|V(t_last)/V(0) - 1| of the spheroid through the axis crossings (module docstring)."""
        s = self.series(run, key)
        if len(s) < 2:
            return self.verdict(check, math.nan, 0.0, VOLUME_TOL, False, f"{key}: fewer than two times")
        v = spheroid_volume(s.a, s.b)
        loss = abs(v[-1] / v[0] - 1.0)
        phase = abs(s.volume.iloc[-1] / s.volume.iloc[0] - 1.0) if "volume" in s else math.nan
        detail = (
            f"inside phi = 0: {v[-1] / v[0] - 1:+.3%} by t = {s.t.iloc[-1]:g}; phase integral "
            f"int (1 - phi)/2: {phase:.1e}"
        )
        return self.verdict(check, loss, 0.0, VOLUME_TOL, bool(loss <= VOLUME_TOL), detail)


class ThinInterface(HardDrop):
    name = "hard-thin-interface"
    summary = "drop at rest at Cahn number 0.01: phi band, finite, Laplace jump (1 %), volume (1 %)"
    settings = {
        "solver": RETRACTION_SOLVER,
        "cahn": Setting(0.01, "eps / R", low=0.005, high=0.04),
        "cells_per_eps": Setting(2.0, "fine-mesh cells per eps", low=1.0, high=4.0),
        "t_end": Setting(0.06, "end time, in eta R / sigma", low=0.02, high=1.0),
        "domain_half": Setting(3.0, "half edge of the box, in R", low=2.0, high=8.0),
    }

    def problems(self, s):
        cahn = s["cahn"]
        args = (GEOMETRY, 0.0, 1.0, cahn, mobility(cahn), 0.0, s["t_end"], (), s["domain_half"])
        return [("static", RetractionProblem(*args, s["cells_per_eps"]))]

    def check_names(self, settings):
        return [
            "run completes to t_end",
            "phi within the Gibbs-Thomson band",
            "every value finite",
            "pressure jump against Young-Laplace (1 %)",
            "drop volume inside phi = 0 conserved (1 %)",
            "spurious currents below 1e-3 sigma/eta",
        ]

    def checks(self, run):
        from lcverify import theory

        names, s = self.check_names(run.parameters), self.series(run, "static")
        cahn = float(run.parameters["cahn"])
        laplace = theory.laplace_pressure_jump(1.0, 1.0, GEOMETRY)
        jump = float(s.pressure_jump.iloc[-1]) if len(s) > 1 else math.nan
        speed = float(s.max_speed.iloc[-1]) if len(s) > 1 else math.nan
        return [
            self.completes(names[0], run, ["static"]),
            self.phi_band(names[1], run, ["static"], cahn),
            self.finite(names[2], run, ["static"]),
            self.within(
                names[3], jump, laplace, LAPLACE_TOL, f"eps = {cahn:g}; 2 sigma / R at the last step"
            ),
            self.volume(names[4], run, "static"),
            self.verdict(
                names[5], speed, 0.0, SPURIOUS_MAX, speed <= SPURIOUS_MAX, "max |v| at the last step"
            ),
        ]


class LargeSteps(HardDrop):
    name = "hard-large-steps"
    summary = "retraction with dt0 = dt_max = 1: rejections counted, D(t) against normal steps (2 %)"
    settings = {
        "solver": RETRACTION_SOLVER,
        "dt_large": Setting(1.0, "requested first step and step cap, in eta R / sigma", low=0.25, high=4.0),
        "cahn": Setting(0.08, "eps / R", low=0.02, high=0.1),
        "t_end": Setting(3.0, "end time (D compared at t = 1, 2, ..., t_end)", low=1.0, high=5.0),
        "domain_half": Setting(4.0, "half edge of the box, in R", low=3.0, high=8.0),
    }

    def problems(self, s):
        cahn, times = s["cahn"], tuple(float(t) for t in np.arange(1.0, s["t_end"] + 1e-9))
        base = (GEOMETRY, 0.05, 1.0, cahn, mobility(cahn), 0.0, s["t_end"], times, s["domain_half"], 2.0)
        return [
            ("large", RetractionProblem(*base, dt0=s["dt_large"], dt_max=s["dt_large"])),
            ("normal", RetractionProblem(*base, dt0=NORMAL_STEPS[0], dt_max=NORMAL_STEPS[1])),
        ]

    def check_names(self, settings):
        return [
            "rejected steps counted (> 0)",
            "both runs complete to t_end",
            "D(t) agrees with the run at normal steps (2 %)",
            "phi within the Gibbs-Thomson band (both runs)",
            "every value finite (both runs)",
        ]

    def checks(self, run):
        names, keys = self.check_names(run.parameters), ["large", "normal"]
        large = self.case(run, "large")
        rejected = int(large["rejected_steps"])
        return [
            self.verdict(
                names[0],
                float(rejected),
                0.0,
                0.0,
                rejected > 0,
                f"{rejected} rejected, {large['steps']} accepted with dt0 = dt_max = "
                f"{run.parameters['dt_large']:g}",
            ),
            self.completes(names[1], run, keys),
            self.agreement(names[2], run),
            self.phi_band(names[3], run, keys, float(run.parameters["cahn"])),
            self.finite(names[4], run, keys),
        ]

    def agreement(self, check, run):
        """max over the output times t >= 1 of |D_large(t) / D_normal(t) - 1|."""
        a, b = self.series(run, "large"), self.series(run, "normal")
        if not len(a) or not len(b):
            return self.verdict(check, math.nan, 0.0, LARGE_STEP_D_TOL, False, "a run recorded nothing")
        both = a[a.t >= 1.0 - 1e-9].merge(b, on="t", suffixes=("_large", "_normal"))
        if not len(both):
            return self.verdict(check, math.nan, 0.0, LARGE_STEP_D_TOL, False, "no common output time")
        rel = (both.D_large / both.D_normal - 1.0).abs()
        worst = float(rel.max())
        detail = ", ".join(f"t = {t:g}: {r:+.2%}" for t, r in zip(both.t, both.D_large / both.D_normal - 1))
        return self.verdict(check, worst, 0.0, LARGE_STEP_D_TOL, bool(worst <= LARGE_STEP_D_TOL), detail)


#: the two pairs, (key, rho_drop/rho_host and eta_drop/eta_host as powers of the set ratios)
PAIRS = (("heavy_drop", 1.0), ("bubble", -1.0))


class DensityViscosityRatio(HardDrop):
    name = "hard-density-viscosity-ratio"
    known_failures = {
        "heavy_drop: drop volume inside phi = 0 conserved (1 %)": (
            "-2.6 % by t = 2: Cahn-Hilliard shrinkage of the phi = 0 contour at eps = 0.04 R (the "
            "phase integral int (1 - phi)/2 is conserved to 2e-8), not the density or viscosity ratio"
        ),
        "bubble: density of eq. (17) positive": (
            "rho of eq. (17), linear in phi, is negative wherever phi < -1.002 at the ratio 1000, and "
            "the bubble's Gibbs-Thomson interior is about -1.019: the run stops cleanly at step 3, "
            "t = 0.06 (phi = -1.003, rho = -4.7e-4). Evaluating rho at phi clipped to [-1, 1] "
            "lets it run to t = 2 (D 0.05 -> 0.0101); that remedy is not in the solver yet"
        ),
    }
    summary = "density ratio 1000, viscosity ratio 100, heavy drop and bubble: clean end, bounds, decay"
    settings = {
        "solver": RETRACTION_SOLVER,
        "density_ratio": Setting(1000.0, "heavier over lighter phase density", low=1.0, high=1000.0),
        "viscosity_ratio": Setting(100.0, "more over less viscous phase viscosity", low=1.0, high=100.0),
        "reynolds": Setting(1.0, "host Reynolds number rho_host sigma R / eta_host^2", low=0.01, high=10.0),
        "cahn": Setting(0.04, "eps / R", low=0.02, high=0.1),
        "t_end": Setting(2.0, "end time, in eta_host R / sigma", low=0.1, high=10.0),
        "domain_half": Setting(4.0, "half edge of the box, in R", low=3.0, high=8.0),
    }

    def problems(self, s):
        out = []
        for key, power in PAIRS:
            out.append(
                (
                    key,
                    RetractionProblem(
                        GEOMETRY,
                        0.05,
                        s["viscosity_ratio"] ** power,
                        s["cahn"],
                        mobility(s["cahn"]),
                        s["reynolds"],
                        s["t_end"],
                        (),
                        s["domain_half"],
                        2.0,
                        density_ratio=s["density_ratio"] ** power,
                    ),
                )
            )
        return out

    def check_names(self, settings):
        return [
            f"{key}: {what}"
            for key, _ in PAIRS
            for what in (
                "completes or fails cleanly (step, time, reason)",
                "phi within the Gibbs-Thomson band",
                "every value finite",
                "density of eq. (17) positive",
                "D decays (|D| at the end below |D(0)|)",
                "drop volume inside phi = 0 conserved (1 %)",
            )
        ]

    def checks(self, run):
        names, out = self.check_names(run.parameters), []
        cahn = float(run.parameters["cahn"])
        for k, (key, power) in enumerate(PAIRS):
            n = names[6 * k : 6 * k + 6]
            s = self.series(run, key)
            out += [
                self.completes(n[0], run, [key], clean_failure_ok=True),
                self.phi_band(n[1], run, [key], cahn),
                self.finite(n[2], run, [key]),
                self.positive_density(n[3], s, float(run.parameters["density_ratio"]) ** power),
                self.decays(n[4], s),
                self.volume(n[5], run, key),
            ]
        return out

    def positive_density(self, check, s, rho_drop):
        """min rho of eq. (17) over the recorded extremes of phi (rho linear in phi), rho_host = 1."""
        if not {"phi_min", "phi_max"} <= set(s.columns) or not len(s):
            return self.verdict(check, math.nan, 0.0, 0.0, False, "no phi_min/max recorded")
        rho = np.minimum(density(s.phi_min, 1.0, rho_drop), density(s.phi_max, 1.0, rho_drop))
        k = int(np.argmin(rho))
        lowest = float(rho.iloc[k])
        detail = f"min rho/rho_host = {lowest:.3g} at t = {s.t.iloc[k]:g} (rho_drop/rho_host = {rho_drop:g})"
        return self.verdict(check, lowest, 0.0, 0.0, lowest > 0, detail)

    def decays(self, check, s):
        if len(s) < 2:
            return self.verdict(check, math.nan, 0.0, 0.0, False, "fewer than two times recorded")
        d0, d1 = abs(float(s.D.iloc[0])), abs(float(s.D.iloc[-1]))
        detail = f"|D| from {d0:.5f} to {d1:.5f} at t = {s.t.iloc[-1]:g}"
        return self.verdict(check, d1 / d0, 1.0, 0.0, d1 < d0, detail)


SCENES = [ThinInterface(), LargeSteps(), DensityViscosityRatio()]
