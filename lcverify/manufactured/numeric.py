"""Sympy expressions of the reduced coordinates as fast numpy callables f(x0, x1, t)."""

from __future__ import annotations

import numpy as np
import sympy as sp

from lcverify.manufactured.calculus import TIME
from lcverify.manufactured.geometry import S0, S1


def to_numpy(expr):
    """f(x0, x1, t=0) evaluated elementwise (common subexpressions shared), shaped like x0."""
    fn = sp.lambdify((S0, S1, TIME), expr, modules="numpy", cse=True)

    def evaluate(x0, x1, t=0.0):
        x0 = np.asarray(x0, dtype=float)
        return np.broadcast_to(np.asarray(fn(x0, x1, t), dtype=float), x0.shape).copy()

    evaluate.expr = expr
    return evaluate


def to_numpy_all(obj):
    """The same structure (dict, list, tuple) with every expression made a callable."""
    if isinstance(obj, dict):
        return {k: to_numpy_all(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return type(obj)(to_numpy_all(v) for v in obj)
    return to_numpy(sp.sympify(obj))
