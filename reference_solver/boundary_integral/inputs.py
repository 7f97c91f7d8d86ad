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


def check_viscosity_ratio(value) -> float:
    """lam = eta_drop / eta_host as a float; ValueError unless finite and in [0.1, 10]."""
    lam = _real("viscosity_ratio", value)
    lo, hi = LAMBDA_RANGE
    if not (math.isfinite(lam) and lo <= lam <= hi):
        raise ValueError(f"viscosity_ratio = {value!r} is out of range: must be in [{lo}, {hi}]")
    return lam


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
    D0 = _real("D0", value)
    if not (math.isfinite(D0) and -0.5 < D0 < 0.5):
        raise ValueError(f"D0 = {value!r} is out of range: must be in (-0.5, 0.5)")
    return D0


def check_rtol(value) -> float:
    """The integrator's relative tolerance; ValueError outside RTOL_RANGE."""
    rtol = _real("rtol", value)
    lo, hi = RTOL_RANGE
    if not (math.isfinite(rtol) and lo <= rtol <= hi):
        raise ValueError(f"rtol = {value!r} is out of range: must be in [{lo:g}, {hi:g}]")
    return rtol


def check_times(value) -> np.ndarray:
    """The output times as a 1D float array; ValueError unless finite, >= 0 and non-decreasing."""
    t = np.atleast_1d(np.asarray(value, dtype=float))
    if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)) or t[0] < 0 or np.any(np.diff(t) < 0):
        raise ValueError("times must be a non-empty 1D sequence of finite, non-decreasing values >= 0")
    return t
