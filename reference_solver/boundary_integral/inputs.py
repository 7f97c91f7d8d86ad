"""The inputs of the boundary-integral solvers, checked: each ``check_*`` returns the value or
raises a ValueError naming the parameter and its allowed range."""

from __future__ import annotations

import math

import numpy as np

GEOMETRIES = ("planar", "axisymmetric")
LAMBDA_RANGE = (0.1, 10.0)
N_RANGE = {"planar": (16, 1024), "axisymmetric": (8, 128)}
RTOL_RANGE = (1e-13, 1e-3)


def _real(name, value) -> float:
    if isinstance(value, (bool, str, bytes)) or not hasattr(value, "__float__"):
        raise ValueError(f"{name} = {value!r} is not a real number")
    return float(value)


def _in_range(name: str, value, lo: float, hi: float, low_open: bool = False) -> float:
    """``value`` as a finite float in [lo, hi] ((lo, hi) with ``low_open``), else a ValueError
    naming ``name`` and the interval."""
    x = _real(name, value)
    inside = (lo < x < hi) if low_open else (lo <= x <= hi)
    if not (math.isfinite(x) and inside):
        interval = f"({lo:g}, {hi:g})" if low_open else f"[{lo:g}, {hi:g}]"
        raise ValueError(f"{name} = {value!r} is out of range: must be in {interval}")
    return x


def check_viscosity_ratio(value) -> float:
    """lam = eta_drop / eta_host as a float; ValueError unless finite and in [0.1, 10]."""
    return _in_range("viscosity_ratio", value, *LAMBDA_RANGE)


def check_geometry(value) -> str:
    """The geometry name; ValueError unless "planar" or "axisymmetric"."""
    if value not in GEOMETRIES:
        raise ValueError(f"geometry = {value!r} is not allowed: must be one of {GEOMETRIES}")
    return value


def check_n_points(value, geometry: str) -> int:
    """The number of interface points; ValueError outside N_RANGE (planar: also a multiple of 4)."""
    lo, hi = N_RANGE[geometry]
    rule = f"an integer in [{lo}, {hi}]" + (", a multiple of 4" if geometry == "planar" else "")
    if isinstance(value, bool) or not hasattr(value, "__index__"):
        raise ValueError(f"n_points = {value!r} is out of range: must be {rule}")
    n = value.__index__()
    if not lo <= n <= hi or (geometry == "planar" and n % 4):
        raise ValueError(f"n_points = {value!r} is out of range: must be {rule}")
    return n


def check_D0(value) -> float:
    """The initial deformation; ValueError unless finite and in (-0.5, 0.5)."""
    return _in_range("D0", value, -0.5, 0.5, low_open=True)


def check_rtol(value) -> float:
    """The integrator's relative tolerance; ValueError outside RTOL_RANGE."""
    return _in_range("rtol", value, *RTOL_RANGE)


def check_times(value) -> np.ndarray:
    """The output times as a 1D float array; ValueError unless finite, >= 0 and non-decreasing."""
    t = np.atleast_1d(np.asarray(value, dtype=float))
    if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)) or t[0] < 0 or np.any(np.diff(t) < 0):
        raise ValueError("times must be a non-empty 1D sequence of finite, non-decreasing values >= 0")
    return t
