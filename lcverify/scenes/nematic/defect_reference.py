r"""The periodic +-1/2 pair judged against an independent discretisation.

With ``boundary=periodic`` the defect scenes compare the run they judge with a second
implementation of the same :class:`lcverify.protocol.DefectProblem` that shares no discrete
operator with the finite-element one: the pseudo-spectral Beris-Edwards solver
(``reference_solver.spectral.defects:solve``, docs/spectral_solver.md). The suite runs the
reference itself, at check time, from the scene's settings (d0, xi, viscosity, density); nothing
of it is read from the results it judges.

Figures of a run, each from its observables table (t, x_minus, x_plus, d) and its own
annihilation time and place:

* ``t_ann`` and ``x_meet``, the annihilation time and meeting point;
* ``t@s``, the time at which d first falls to s d0 for s in :data:`SEPARATIONS` (d^2 linear
  between rows, as it nearly is in t): d(t) over the approach, read at equal separations so that
  neither code's sampling of the merger enters;
* ``speed_ratio``, v_plus / v_minus between the crossings of d = 0.8 d0 and d = 0.3 d0, the
  positions interpolated to those times (the same rule on both codes' rows).

Tolerances (:data:`TOLERANCES`) were set from the two convergence studies at d0 = 10
(docs/spectral_solver.md) before the comparison at the scene's settings was run: the spectral
reference changes t_ann by at most 7e-6 between its finest grids and 6e-5 between its finest
steps, the finite-element run by 0.1 % between 1 and 2 cells per ell_c and by 0.56 % when its
time tolerance is cut from 1e-3 to 1e-4 (Q alone, 1 cell per ell_c). The time tolerance, 1 %,
is that largest own change with a margin of 1.8; v+/v- (2 %) and x_meet (0.02 d0) are the aims
of the comparison, above the finite-element mesh changes (0.7 % and 0.0016 d0 at d0 = 10).
The reference must itself be converged to :data:`REFERENCE_SHARE` of each tolerance over its
own ladder (:data:`REFERENCE_LADDER`), or the comparison is not made.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd

from lcverify.protocol import DefectProblem, load

#: the implementation the periodic box is compared with; a class attribute of the scene, never a
#: setting, so that no results directory can name the code that judges it
REFERENCE = "reference_solver.spectral.defects:solve"
#: the reference's own ladder, (rung, nodes per ell_c, rtol): the last rung is the reference value,
#: the others estimate its error (the spectral solver reads rtol as the fixed step 100 rtol)
REFERENCE_LADDER = (("modes", 2.4, 5e-4), ("time step", 3.6, 1e-3), ("reference", 3.6, 5e-4))
SEPARATIONS = (0.8, 0.5, 0.3)  # d / d0 at which the times are compared
WINDOW = (0.3, 0.8)  # d / d0, the speeds' window (the scene's)
#: figure -> (tolerance, "relative" or "d0": |a - b| / |b| or |a - b| / d0)
TOLERANCES = {
    "t_ann": (0.01, "relative"),
    **{f"t@{s:g}": (0.01, "relative") for s in SEPARATIONS},
    "speed_ratio": (0.02, "relative"),
    "x_meet": (0.02, "d0"),
}
#: the figures judged without flow (with none, v+/v- = 1 and x_meet = 0 in both codes: the
#: symmetry checks judge those)
STILL = ("t_ann", *(f"t@{s:g}" for s in SEPARATIONS))
REFERENCE_SHARE = 0.2


def crossing(t: np.ndarray, y: np.ndarray, level: float) -> float:
    """The first time y(t) falls to ``level``, linear between rows (nan if it never does)."""
    below = np.nonzero(y <= level)[0]
    if not below.size or below[0] == 0:
        return math.nan
    i = below[0]
    return float(t[i - 1] + (y[i - 1] - level) / (y[i - 1] - y[i]) * (t[i] - t[i - 1]))


def pair_figures(table: pd.DataFrame, t_ann: float, x_meet: float, d0: float) -> dict:
    """The compared figures of one run (module docstring)."""
    t, d2 = table.t.to_numpy(float), table.d.to_numpy(float) ** 2
    out = {"t_ann": float(t_ann), "x_meet": float(x_meet)}
    for s in SEPARATIONS:
        out[f"t@{s:g}"] = crossing(t, d2, (s * d0) ** 2)
    lo, hi = WINDOW
    t1, t2 = crossing(t, d2, (hi * d0) ** 2), crossing(t, d2, (lo * d0) ** 2)
    if math.isfinite(t1) and math.isfinite(t2) and t2 > t1:
        xp = np.interp([t1, t2], t, table.x_plus.to_numpy(float))
        xm = np.interp([t1, t2], t, table.x_minus.to_numpy(float))
        out["speed_ratio"] = float((xp[0] - xp[1]) / (xm[1] - xm[0]))
    else:
        out["speed_ratio"] = math.nan
    return out


def difference(name: str, value: float, reference: float, d0: float) -> float:
    """|value - reference| in the figure's measure (:data:`TOLERANCES`)."""
    scale = d0 if TOLERANCES[name][1] == "d0" else abs(reference)
    return abs(value - reference) / scale


_LADDERS: dict = {}


def reference_ladder(problem: DefectProblem, reference: str = REFERENCE, progress=None) -> tuple:
    """The reference's runs of ``problem`` over :data:`REFERENCE_LADDER`: a tuple of
    (rung, nodes per ell_c, rtol, figures, cost, table); computed once per problem in a process."""
    key = (problem, reference)
    if key not in _LADDERS:
        _LADDERS[key] = _run_ladder(problem, reference, progress)
    return _LADDERS[key]


def _run_ladder(problem: DefectProblem, reference: str, progress) -> tuple:
    solve = load(reference, "defects")
    rungs = []
    for rung, cpc, rtol in REFERENCE_LADDER:
        p = dataclasses.replace(problem, cells_per_coherence=cpc, rtol=rtol)
        table, cost = solve(p, progress=progress)
        figures = pair_figures(table, cost["annihilation_time"], cost["annihilation_place"], p.d0)
        rungs.append((rung, cpc, rtol, figures, cost, table))
    return tuple(rungs)


def reference_error(ladder: tuple, names, d0: float) -> dict:
    """Per figure, the largest difference of a lower rung from the last (the reference's error)."""
    best = ladder[-1][3]
    return {n: max(difference(n, r[3][n], best[n], d0) for r in ladder[:-1]) for n in names}


def ladder_table(ladder: tuple) -> pd.DataFrame:
    """The reference's rungs as a table (figures and cost) for the report."""
    rows = []
    for rung, cpc, rtol, figures, cost, _ in ladder:
        rows.append(
            {
                "rung": rung,
                "nodes_per_coherence": cpc,
                "rtol": rtol,
                "nodes_per_side": cost.get("nodes_per_side", math.nan),
                "dt": cost.get("dt", math.nan),
                **figures,
                "steps": int(cost["steps"]),
                "wall_seconds": cost["wall_seconds"],
            }
        )
    return pd.DataFrame(rows)


def ladder_from_table(table: pd.DataFrame) -> tuple:
    """A ladder read back from :func:`ladder_table` (figures and cost; the rows' tables are not
    kept, so :func:`overlay` cannot draw it). For tests that replay a reference the suite
    computed and stored; the scenes' checks never read one from the results they judge."""
    names = ("t_ann", "x_meet", *(f"t@{s:g}" for s in SEPARATIONS), "speed_ratio")
    ladder = []
    for _, r in table.iterrows():
        figures = {n: float(r[n]) for n in names}
        cost = {"steps": int(r["steps"]), "wall_seconds": float(r["wall_seconds"])}
        rtol = float(r["rtol"]) if "rtol" in r else math.nan
        ladder.append((r["rung"], float(r["nodes_per_coherence"]), rtol, figures, cost, None))
    return tuple(ladder)


def overlay(ax, ladder: tuple) -> None:
    """The reference value's cores (ax[0]) and d^2 (ax[1]) over time, dotted, on the scene's figure."""
    table = ladder[-1][5]
    ax[0].plot(table.t, table.x_plus, "k:", label="spectral reference")
    ax[0].plot(table.t, table.x_minus, "k:")
    ax[1].plot(table.t, table.d**2, "k:", label="spectral reference")
    ax[0].legend()
    ax[1].legend()


def verdicts(scene, judged: dict, ladder: tuple, d0: float, backflow: bool) -> list:
    """The reference's convergence, then each figure of ``judged`` against the reference."""
    names = [n for n in TOLERANCES if backflow or n in STILL]
    best = ladder[-1][3]
    error = reference_error(ladder, names, d0)
    worst = max(names, key=lambda n: error[n] / TOLERANCES[n][0])
    share = error[worst] / TOLERANCES[worst][0]
    out = [
        scene.verdict(
            "spectral reference converged",
            share,
            0.0,
            REFERENCE_SHARE,
            share <= REFERENCE_SHARE,
            f"largest change over its ladder / tolerance: {worst} {error[worst]:.2e} "
            f"(tolerance {TOLERANCES[worst][0]:g}); must be <= {REFERENCE_SHARE:g}",
        )
    ]
    for n in names:
        tol, measure = TOLERANCES[n]
        diff = difference(n, judged[n], best[n], d0)
        unit = "d0" if measure == "d0" else "relative"
        out.append(
            scene.verdict(
                f"{label(n)} against the spectral reference",
                judged[n],
                best[n],
                tol,
                diff <= tol,
                f"{judged[n]:.6g} vs {best[n]:.6g}: {diff:.2e} ({unit}; reference's own {error[n]:.1e})",
            )
        )
    return out


def label(name: str) -> str:
    if name.startswith("t@"):
        return f"time at d = {name[2:]} d0"
    return {"t_ann": "annihilation time", "speed_ratio": "v_plus / v_minus", "x_meet": "meeting point"}[name]


def check_names(backflow: bool) -> list[str]:
    names = [n for n in TOLERANCES if backflow or n in STILL]
    return ["spectral reference converged", *(f"{label(n)} against the spectral reference" for n in names)]
