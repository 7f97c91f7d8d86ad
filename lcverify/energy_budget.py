r"""The energy budget of a run's observables, solver-agnostic.

A run that writes, per time step, its total energy E = F + F_kin (F of eq. (29), F_kin the
kinetic energy) and its dissipation rate D (column ``dissipation``: the sum of
gamma int |grad mu|^2, int 2 eta D:D and Gamma int H:H) closes its budget when dE/dt + D = 0.
Between recorded times t_{n-1} < t_n, with the trapezoidal rule for the dissipation (second
order on smooth runs, as BDF2 is):

.. math::

    r_n = \frac{E_n - E_{n-1}}{t_n - t_{n-1}} + \frac{D_{n-1} + D_n}{2}, \qquad
    \text{relative residual} = \frac{\max_n |r_n|}{\max_n D_n}

over a window of the run. The first interval takes the implicit-Euler form
r_1 = (E_1 - E_0)/(t_1 - t_0) + D_1: the first step of BDF methods is BDF1, and the initial
data's auxiliary fields (mu, a Stokes velocity) are often not yet solved for at t_0, so D_0 may
be meaningless. Windows that judge a run start after its initial layer.

Where the model guarantees the law (Cahn-Hilliard-Navier-Stokes with its variational chemical
potential, the Q gradient flow, Q with flow at fixed phi) the residual
falls with the time step; eq. (10)'s simplified chemical potential breaks it for the full model
(see docs/energy.md), and there it is reported, not judged.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

BUDGET_COLUMNS = ("E", "dissipation")


def budget_residual(table: pd.DataFrame) -> np.ndarray:
    """r_n of the module docstring for n >= 1 (r_0 = 0): one value per row of ``table``
    (columns t, E, dissipation, rows in time order)."""
    missing = [c for c in ("t",) + BUDGET_COLUMNS if c not in table]
    if missing:
        raise ValueError(f"the energy budget needs the columns t, E, dissipation; missing {missing}")
    t, E, D = (np.asarray(table[c], dtype=float) for c in ("t",) + BUDGET_COLUMNS)
    if len(t) > 1 and not np.all(np.diff(t) > 0):
        raise ValueError("the energy budget needs strictly increasing times t")
    r = np.zeros_like(t)
    r[1:] = np.diff(E) / np.diff(t) + 0.5 * (D[1:] + D[:-1])
    if len(t) > 1:
        r[1] = (E[1] - E[0]) / (t[1] - t[0]) + D[1]
    return r


def relative_residual(table: pd.DataFrame, t_from: float = -np.inf, t_to: float = np.inf) -> float:
    """max |r_n| / max D_n over the rows with t_from < t_n <= t_to (nan with fewer than one step
    in the window or no dissipation there)."""
    r = budget_residual(table)
    t = np.asarray(table["t"], dtype=float)
    inside = (t > t_from) & (t <= t_to)
    inside[0] = False  # r_0 is no step
    D = np.asarray(table["dissipation"], dtype=float)[inside]
    if not inside.any() or not np.max(D) > 0:
        return float("nan")
    return float(np.max(np.abs(r[inside])) / np.max(D))


def energy_increase(table: pd.DataFrame) -> float:
    """The largest rise E_n - E_{n-1} between recorded times, relative to |E_0| (<= 0: E never
    rises)."""
    E = np.asarray(table["E"], dtype=float)
    if len(E) < 2:
        return float("nan")
    return float(np.max(np.diff(E)) / max(abs(E[0]), 1e-300))


#: the largest budget residual, relative to the dissipation, a run may leave where the model
#: guarantees the energy law: the adaptive steppers hold the local error of the phase field and
#: Q near 1e-3 relative, and the measured residuals are 0.2-0.7 % (docs/energy.md, "In every run")
BUDGET_TOL = 0.02
#: E may rise between steps by round-off only (relative to |E_0|)
RISE_TOL = 1e-10
ENERGY_CHECKS = ("energy never rises", "energy budget closes")


def budget_verdicts(scene, table: pd.DataFrame, t_from: float, what: str, tol: float = BUDGET_TOL) -> list:
    """The two checks of a run whose model guarantees dE/dt = -D: E_n <= E_{n-1} at every
    recorded step, and the relative residual over t > ``t_from`` within ``tol`` (BUDGET_TOL).
    ``what``: the law, for the table (e.g. "d(F_m)/dt = -gamma|grad mu|^2 - 2 eta D:D").
    Results without the columns E and dissipation fail both, naming what is missing."""
    missing = [c for c in BUDGET_COLUMNS if c not in table.columns]
    if missing:
        note = f"the observables have no column {', '.join(missing)}: the energy law cannot be judged"
        return [scene.verdict(name, math.nan, 0.0, RISE_TOL, False, note) for name in ENERGY_CHECKS]
    rise = energy_increase(table)
    rel = relative_residual(table, t_from)
    return [
        scene.verdict(
            ENERGY_CHECKS[0],
            rise,
            0.0,
            RISE_TOL,
            bool(rise <= RISE_TOL),
            f"largest (E_n - E_(n-1))/|E_0| over {len(table) - 1} steps",
        ),
        scene.verdict(
            ENERGY_CHECKS[1],
            rel,
            0.0,
            tol,
            bool(rel <= tol),
            f"{what}: max |dE/dt + D| / max D over t > {t_from:.3g} (trapezoidal between steps)",
        ),
    ]
