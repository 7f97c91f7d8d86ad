"""The sharp-interface D(t) of a relaxing Stokes drop, from the boundary-integral reference.

A drop of viscosity ratio lambda released at rest from deformation D0 (an ellipse, a b = 1, or a
prolate spheroid, a^2 b = 1) in an unbounded host relaxes in creeping flow; its D(t) =
(b - a)/(b + a), time in eta_host R / sigma, was computed by the boundary-integral solver of
``reference_solver/boundary_integral`` (docs/boundary_integral.md: spectral in the points,
small-deformation rates within 4e-6 of Rallison's and the 2D mode rate) and stored in
``data/boundary_integral_retraction.csv`` by ``scripts/boundary_integral_reference.py``, with the
difference from a coarser run as each curve's ``uncertainty``. The suite reads the table, never
the solver (``tests/test_imports.py``). Tabulated: D0 = 0.45/2.05 (the paper's planar a0, b0),
0.3556/2.1444 (axisymmetric) and 0.3; lambda = 0.5, 1, 2; t in [0, 8] every 0.05.
"""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np

TABLE = Path(__file__).resolve().parent / "data" / "boundary_integral_retraction.csv"


@functools.lru_cache(maxsize=1)
def _table():
    import pandas as pd

    return pd.read_csv(TABLE, comment="#")


def _curve(geometry: str, D0: float, viscosity_ratio: float):
    t = _table()
    rows = t[
        (t.geometry == geometry)
        & np.isclose(t.D0, D0, rtol=0, atol=1e-9)
        & np.isclose(t.viscosity_ratio, viscosity_ratio)
    ]
    if rows.empty:
        have = sorted({(g, round(d, 6), v) for g, d, v in zip(t.geometry, t.D0, t.viscosity_ratio)})
        raise ValueError(
            f"no sharp-interface curve for geometry {geometry!r}, D0 = {D0!r}, viscosity_ratio = "
            f"{viscosity_ratio!r}; tabulated (geometry, D0, viscosity_ratio): {have}"
        )
    return rows.sort_values("t")


def available(geometry: str, D0: float, viscosity_ratio: float) -> bool:
    """Whether the table holds this drop."""
    try:
        _curve(geometry, D0, viscosity_ratio)
        return True
    except ValueError:
        return False


def deformation(geometry: str, D0: float, viscosity_ratio: float, t):
    """D(t) of the sharp-interface drop (cubic interpolation between the tabulated times, whose
    spacing 0.05 leaves an interpolation error far below the tabulated uncertainty)."""
    from scipy.interpolate import CubicSpline

    rows = _curve(geometry, D0, viscosity_ratio)
    times = rows.t.to_numpy(float)
    tt = np.asarray(t, dtype=float)
    if np.any(tt < times[0]) or np.any(tt > times[-1]):
        raise ValueError(f"t = {t!r}: the sharp-interface curve covers [{times[0]:g}, {times[-1]:g}]")
    return CubicSpline(times, rows.D.to_numpy(float))(tt)


def uncertainty(geometry: str, D0: float, viscosity_ratio: float) -> float:
    """The curve's stated error bound: max |D_fine - D_check| of two resolutions."""
    return float(_curve(geometry, D0, viscosity_ratio).uncertainty.max())


def largest_error(geometry: str, D0: float, viscosity_ratio: float, t, D) -> float:
    """max |D - D_sharp| over the times t (each within the tabulated range)."""
    return float(np.max(np.abs(np.asarray(D, dtype=float) - deformation(geometry, D0, viscosity_ratio, t))))
