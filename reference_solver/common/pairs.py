"""Tracking a +-1/2 disclination pair from output to output, for any backend.

The cores are followed as the two zeros nearest to the previous positions (a spurious extra zero
would be far away). Once fewer than two are left the pair has annihilated; the annihilation time
extrapolates d^2 along the straight line through the last three rows, and the meeting point is
the last midpoint.
"""

from __future__ import annotations

import math

import numpy as np


def nearest_pair(cores, prev: tuple[float, float]) -> tuple[float, float]:
    """(x_minus, x_plus): the zeros nearest to the previous positions."""
    return min(cores, key=lambda v: abs(v - prev[0])), min(cores, key=lambda v: abs(v - prev[1]))


def annihilation(t, d, x_minus_last: float, x_plus_last: float, end: float | None) -> tuple[float, float]:
    """(t_ann, x_meet) from the rows t, d of the pair and ``end``, the first output with fewer than
    two cores (None: not annihilated, nan returned). With three rows or more t_ann is the zero of
    the line through the last three d^2 (if it falls); else ``end``."""
    if end is None or not len(t):
        return math.nan, math.nan
    t_ann = end
    if len(t) >= 3:
        slope = np.polyfit(np.asarray(t[-3:]), np.asarray(d[-3:]) ** 2, 1)[0]
        if slope < 0:
            t_ann = float(t[-1] - d[-1] ** 2 / slope)
    return float(t_ann), float((x_minus_last + x_plus_last) / 2)
