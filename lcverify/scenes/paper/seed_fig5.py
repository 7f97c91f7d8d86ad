r"""Figs. 5 and 7 of Qiu, Feng & Loudet (2021): the steady drop elongation against l_ec*.

Scenes ``seed-fig5-planar`` (Cases 1-4) and ``seed-fig5-axi`` (Cases 5-8). Each runs the nematic
drop of every case of its geometry (:mod:`lcverify.scenes.paper.seed_cases`, the same problem, mesh
and stepping; no N/N baseline) at each elastocapillary length l_ec* = L1 / (sigma R) of the
``l_ec`` setting, and takes at t_end:

* |b - a|, the elongation of the phi = 0 contour (Fig. 5), and its sign (the axis of Fig. 3);
* d_s, the distance of the core nearest the interface to phi = 0 (Fig. 7, planar cases).

Checks, with the paper's words:

* "the deformation |b_s - a_s| is indeed approximately proportional to l_ec*" (Fig. 5: "the lines
  are least-square fitted"): per case, the exponent p of the least-squares power law
  |b - a| = C l_ec*^p (a line in log-log), with its standard error, within ``EXPONENT_TOL`` = 0.2
  of 1; and b - a keeps the sign of Fig. 3's axis at every l_ec*. The band is this scene's
  reading of "approximately", chosen after the level-0 sweeps (p = 0.85-0.92 planar, 0.92-0.97
  axisymmetric, standard errors 0.006-0.034; docs/seed_cases.md). The former test, an RMS
  residual of at most 10 % about the line through the origin, passed any power law with
  0.7 <= p <= 1.45 on three points. The slope k of the line through the origin
  (:func:`proportional_fit`) is still reported and compared between Cases 1 and 3. Case 7
  ("degenerate with negligible drop deformation regardless of l_ec*") is judged instead by
  |b - a| < ``SPHERICAL_TOL`` R at every l_ec*.
* "In Cases 1 and 3 ... the data points overlap" (Fig. 7 text, of Fig. 5a): their slopes differ
  by at most ``OVERLAP_TOL`` (planar).
* Fig. 7: "the defect gradually approaches the drop interface and d_s* decreases"; "the
  dependence is stronger in Cases 2 and 4": d_s at the largest l_ec* below that at the smallest,
  for Cases 2 and 4. Cases 1 and 3 ("weak") are reported, not judged.

Observables: one row at t = t_end with each case's slope and residual; the points are in the
table ``points`` and each point's end state is a field snapshot (the insets of Fig. 7).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from lcverify.errors import SettingError
from lcverify.pool import checkpoint_keyword
from lcverify.protocol import load
from lcverify.runs import Cost, Run, Timer
from lcverify.scenes.base import Scene, Setting
from lcverify.scenes.paper.seed_cases import CASES, SPHERICAL_TOL, SeedCase, snapshot_kwargs
from lcverify.scenes.paper.seed_pages import AXIS_NAMES

#: |p - 1| of the fitted power law |b - a| ~ l_ec*^p
EXPONENT_TOL = 0.2
#: Cases 1 and 3 overlap: their slopes differ by at most this, relative
OVERLAP_TOL = 0.10
GEOMETRY_CASES = {"planar": (1, 2, 3, 4), "axisymmetric": (5, 6, 7, 8)}
#: the seed-case settings a sweep passes on to each run
PASSED_ON = ("cahn", "cells_per_eps", "t_end", "rtol", "l_e")


def power_fit(l_ec, elongation) -> tuple[float, float]:
    """(p, standard error of p) of the least-squares line ln|y| = ln C + p ln l (se nan with 2 points)."""
    x, y = np.log(np.asarray(l_ec, float)), np.log(np.abs(np.asarray(elongation, float)))
    p, c = np.polyfit(x, y, 1)
    if len(x) < 3:
        return float(p), math.nan
    r = y - (p * x + c)
    return float(p), float(np.sqrt(np.sum(r**2) / (len(x) - 2) / np.sum((x - x.mean()) ** 2)))


def proportional_fit(l_ec, elongation) -> tuple[float, float]:
    """(k, RMS residual / max |y|) of the least-squares line y = k l through the origin."""
    x, y = np.asarray(l_ec, float), np.asarray(elongation, float)
    k = float(np.dot(x, y) / np.dot(x, x))
    return k, float(np.sqrt(np.mean((y - k * x) ** 2)) / np.max(np.abs(y)))


def parse_values(text: str) -> list[float]:
    """The l_ec* ladder from "v1,v2,...": at least two distinct values in [1e-3, 0.2]."""
    try:
        values = sorted({float(v) for v in str(text).split(",")})
    except ValueError:
        raise SettingError(
            f"setting 'l_ec_values' = {text!r}: expected numbers like 0.01,0.02,0.04"
        ) from None
    if len(values) < 2 or not all(1e-3 <= v <= 0.2 for v in values):
        raise SettingError(f"setting 'l_ec_values' = {text!r}: needs two or more values in [0.001, 0.2]")
    return values


class ElastocapillaryScaling(Scene):
    """Figs. 5 and 7 for the cases of one geometry (module docstring)."""

    geometry = "planar"
    max_level = 2
    problem_kind = "nematic_drop"
    #: twelve seed-case runs (about 50 min wall, the two geometries side by side): not in the quick suite
    quick = False

    def __init__(self):
        seed = SeedCase.settings
        self.settings = {
            "l_ec_values": Setting("0.01,0.02,0.04", "the l_ec* ladder, comma-separated (Fig. 5's abscissa)"),
            **{k: seed[k] for k in PASSED_ON},
            "solver": seed["solver"],
        }
        self.cases = GEOMETRY_CASES[self.geometry]
        self.known_failures = {
            f"Fig. 7: d_s falls with l_ec* (Case {n})": (
                "at level 0 d_s rises by about 0.03 R from l_ec* 0.01 to 0.04 (docs/seed_cases.md); the "
                "cores are under-resolved there (h = 0.05 R > l_c = 0.032 R) and their positions are "
                "sampled every h/2"
            )
            for n in self.cases
            if n in (2, 4)
        }

    def seed(self, case: int) -> SeedCase:
        from lcverify import scenes

        return scenes.get(f"seed-case-{case}")

    def check_names(self, settings):
        names = []
        for n in self.cases:
            if CASES[n][4] == "sphere":
                names.append(f"Fig. 5: negligible deformation at every l_ec* (Case {n})")
            else:
                names += [
                    f"Fig. 5: |b - a| proportional to l_ec* (Case {n})",
                    f"Fig. 5: elongated along Fig. 3's axis at every l_ec* (Case {n})",
                ]
        if self.geometry == "planar":
            names.append("Fig. 5: Cases 1 and 3 overlap")
            names += [f"Fig. 7: d_s falls with l_ec* (Case {n})" for n in (2, 4)]
        return names

    def run(self, level, settings, progress=None, workdir=None):
        self.check_level(level)
        values = parse_values(settings["l_ec_values"])
        solve = load(settings["solver"], self.problem_kind)
        rows, cost, fields = [], Cost(), {}
        with Timer(cost):
            for n in self.cases:
                seed = self.seed(n)
                for v in values:
                    chosen = seed.resolve({**{k: settings[k] for k in PASSED_ON}, "l_ec": v})
                    p = seed.problem(level, chosen)
                    if progress:
                        progress(f"{self.name}: Case {n}, l_ec* = {v:g}")
                    point = {}
                    table, c = solve(
                        p,
                        progress=progress,
                        **checkpoint_keyword(workdir, f"case{n}-lec{v:g}"),
                        **snapshot_kwargs(solve, point, (math.inf,)),
                    )
                    fields.update({f"case{n}-lec{v:g}": snap for snap in point.values()})
                    rows.append(_point(n, v, table, c))
                    cost.dofs = max(cost.dofs, int(c["dofs"]))
                    cost.steps += int(c["steps"])
                    cost.newton_iterations += int(c.get("newton_iterations", 0))
                    cost.linear_solver = c.get("linear_solver", "")
        points = pd.DataFrame(rows)
        head = {"t": float(points.t.max())}
        for n, g in points.groupby("case"):
            k, rms = proportional_fit(g.l_ec, g.b_minus_a.abs())
            head.update({f"slope_case{n}": k, f"rms_case{n}": rms})
        run = Run(self.name, level, dict(settings), pd.DataFrame([head]), cost, tables={"points": points})
        run.fields = fields
        return run

    def checks(self, run):
        pts = run.tables["points"]
        out = []
        for n in self.cases:
            g = pts[pts.case == n].sort_values("l_ec")
            y = g.b_minus_a.to_numpy(float)
            ladder = ", ".join(f"{v:g}" for v in g.l_ec)
            if CASES[n][4] == "sphere":
                worst = float(np.max(np.abs(y)))
                out.append(
                    self.verdict(
                        f"Fig. 5: negligible deformation at every l_ec* (Case {n})",
                        worst,
                        0.0,
                        SPHERICAL_TOL,
                        worst < SPHERICAL_TOL,
                        f"largest |b - a| [R] over l_ec* {ladder}",
                    )
                )
                continue
            k, rms = proportional_fit(g.l_ec, np.abs(y))
            p, se = power_fit(g.l_ec, y) if np.all(y != 0) else (math.nan, math.nan)
            out.append(
                self.verdict(
                    f"Fig. 5: |b - a| proportional to l_ec* (Case {n})",
                    p,
                    1.0,
                    EXPONENT_TOL,
                    abs(p - 1.0) <= EXPONENT_TOL,
                    f"|b - a| ~ l_ec*^p: p = {p:.3f} +- {se:.3f} (standard error) over l_ec* {ladder}; "
                    f"line through the origin k = {k:.3f}, RMS residual {rms:.1%} of max |b - a|",
                )
            )
            sign = 1.0 if CASES[n][4] == "x1" else -1.0
            agree = int(np.sum(sign * y > 0))
            out.append(
                self.verdict(
                    f"Fig. 5: elongated along Fig. 3's axis at every l_ec* (Case {n})",
                    agree,
                    len(y),
                    0,
                    agree == len(y),
                    f"points with sign(b - a) = {sign:+g} (b along {'x1' if sign > 0 else 'x0'})",
                )
            )
        if self.geometry == "planar":
            s1, s3 = (
                proportional_fit(pts[pts.case == n].l_ec, pts[pts.case == n].b_minus_a.abs())[0]
                for n in (1, 3)
            )
            out.append(
                self.within(
                    "Fig. 5: Cases 1 and 3 overlap",
                    s3,
                    s1,
                    OVERLAP_TOL,
                    f"slopes k3 = {s3:.3f}, k1 = {s1:.3f}",
                )
            )
            for n in (2, 4):
                g = pts[pts.case == n].sort_values("l_ec")
                change = float(g.d_s.iloc[-1] - g.d_s.iloc[0])
                out.append(
                    self.verdict(
                        f"Fig. 7: d_s falls with l_ec* (Case {n})",
                        change,
                        0.0,
                        0.0,
                        change < 0.0,
                        f"d_s(l_ec* {g.l_ec.iloc[-1]:g}) - d_s(l_ec* {g.l_ec.iloc[0]:g}) [R]",
                    )
                )
        return out

    def report_section(self, run, out_dir):
        from lcverify.report.figures import plt, scene_figure
        from lcverify.report.tables import markdown_table

        pts = run.tables["points"]
        fig, ax = plt.subplots(1, 2, figsize=(10, 4))
        for n, g in pts.groupby("case"):
            g = g.sort_values("l_ec")
            k, _ = proportional_fit(g.l_ec, g.b_minus_a.abs())
            line = ax[0].plot(g.l_ec, g.b_minus_a.abs(), "o", label=f"Case {n}")[0]
            xs = np.linspace(0.0, g.l_ec.max(), 20)
            ax[0].plot(xs, k * xs, "-", color=line.get_color())
            ax[1].plot(g.l_ec, g.d_s, "o-", color=line.get_color(), label=f"Case {n}")
        ax[0].set(xlabel="l_ec*", ylabel="|b - a|  [R]", title="Fig. 5: elongation at t_end")
        ax[1].set(xlabel="l_ec*", ylabel="d_s  [R]", title="Fig. 7: core to interface")
        for a in ax:
            a.legend(fontsize=8)
            a.grid(alpha=0.3)
        path = scene_figure(fig, Path(out_dir), self.name)
        text = f"## Figs. 5 and 7\n\n![fig5](figures/{path.name})\n\n" + markdown_table(pts) + "\n\n"
        return text + self._insets(run, out_dir)

    def _insets(self, run, out_dir) -> str:
        """The end states of the smallest and largest l_ec* of each case (Fig. 7's insets)."""
        from lcverify.report.fields import drop_snapshot_figure

        if not run.snapshots:
            return ""
        pts, lines = run.tables["points"], []
        for n in self.cases:
            g = pts[pts.case == n].sort_values("l_ec")
            ladder = list(g.l_ec)
            stored = {Path(s["file"]).stem: s for s in run.snapshots}
            ends = [(v, f"case{n}-lec{v:g}") for v in (ladder[0], ladder[-1])]
            chosen = [(v, stored[key]) for v, key in ends if key in stored]
            seed = self.seed(n)
            path = drop_snapshot_figure(
                Path(out_dir) / "data" / run.scene,
                [s for _, s in chosen],
                [g[g.l_ec == v] for v, _ in chosen],
                Path(out_dir),
                f"{self.name}-case{n}",
                float(pts.q_e.iloc[0]),
                AXIS_NAMES[self.geometry],
                [f"l_ec* = {v:g}, t = {s['t']:.3g}" for v, s in chosen],
            )
            if path is not None:
                head = f"Case {n} ({seed.drop} drop, {seed.anchoring}), l_ec* {ladder[0]:g}, {ladder[-1]:g}"
                lines.append(f"{head}:\n\n![case{n}](figures/{path.name})\n")
        return "## End states (Fig. 7's insets)\n\n" + "\n".join(lines)


def _point(case: int, l_ec: float, table, cost) -> dict:
    last = table.iloc[-1]
    return {
        "case": case,
        "l_ec": l_ec,
        "t": float(last.t),
        "a": float(last.a),
        "b": float(last.b),
        "b_minus_a": float(last.b - last.a),
        "d_s": float(last.d_s),
        "core_x0": float(last.core_x0),
        "core_x1": float(last.core_x1),
        "core_winding": float(last.core_winding),
        "R_eq": float(last.R_eq),
        "q_e": float(cost.get("q_e", math.nan)),
        "dofs": int(cost["dofs"]),
        "steps": int(cost["steps"]),
        "wall_seconds": float(cost["wall_seconds"]),
    }


class PlanarFig5(ElastocapillaryScaling):
    name = "seed-fig5-planar"
    geometry = "planar"
    summary = "Figs. 5 and 7, Cases 1-4 (2D planar): steady |b - a| proportional to l_ec*, d_s against l_ec*"


class AxisymmetricFig5(ElastocapillaryScaling):
    name = "seed-fig5-axi"
    geometry = "axisymmetric"
    summary = "Fig. 5, Cases 5-8 (axisymmetric): steady |b - a| proportional to l_ec*"


SCENES = [PlanarFig5(), AxisymmetricFig5()]
