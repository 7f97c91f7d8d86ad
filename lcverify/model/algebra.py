"""Algebra namespaces: the few non-polynomial operations the model needs.

Every model function is written with ``+``, ``-``, ``*`` on scalars, so the same code runs on
numpy arrays (values at quadrature points), sympy expressions (manufactured solutions) and
UFL expressions (the dolfinx backend). The handful of other operations (square root, tanh,
clipping) go through an *algebra*: a small namespace chosen from the inputs or passed explicitly.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import sympy as sp


@dataclass(frozen=True)
class Algebra:
    """The operations a model function may call besides arithmetic."""

    name: str
    sqrt: Callable[[Any], Any]
    tanh: Callable[[Any], Any]
    exp: Callable[[Any], Any]
    clip: Callable[[Any, float, float], Any]
    rational: Callable[[int, int], Any]

    def __repr__(self) -> str:
        return f"Algebra({self.name!r})"


def _clip(x, lo, hi):
    """np.clip that also takes complex arrays (comparing real parts), as complex-step
    differentiation of a model function needs: the clipped branches have zero derivative."""
    x = np.asarray(x)
    return np.where(x.real <= lo, lo, np.where(x.real >= hi, hi, x))


numpy_algebra = Algebra(
    name="numpy",
    sqrt=np.sqrt,
    tanh=np.tanh,
    exp=np.exp,
    clip=_clip,
    rational=lambda p, q: p / q,
)

sympy_algebra = Algebra(
    name="sympy",
    sqrt=sp.sqrt,
    tanh=sp.tanh,
    exp=sp.exp,
    # Piecewise, not Max/Min: its derivatives are taken branch by branch, so a C2 function of a
    # clipped argument (the thresholding) has no Dirac terms in its second derivatives.
    clip=lambda x, lo, hi: sp.Piecewise((lo, x <= lo), (hi, x >= hi), (x, True)),
    rational=sp.Rational,
)


@functools.lru_cache(maxsize=1)
def ufl_algebra() -> Algebra:
    """UFL's operations (the dolfinx backend); ufl is imported only when a UFL form is built."""
    import ufl

    def clip(x, lo, hi):
        return ufl.conditional(ufl.le(x, lo), lo, ufl.conditional(ufl.ge(x, hi), hi, x))

    return Algebra(
        name="ufl", sqrt=ufl.sqrt, tanh=ufl.tanh, exp=ufl.exp, clip=clip, rational=lambda p, q: p / q
    )


def _leaves(obj):
    if isinstance(obj, (list, tuple)):
        for item in obj:
            yield from _leaves(item)
    else:
        yield obj


def algebra_of(*objs) -> Algebra:
    """The algebra of the inputs: sympy if any scalar in them is a sympy object, else numpy.

    Tensors are nested lists, so every leaf is inspected.
    """
    for obj in objs:
        for leaf in _leaves(obj):
            if isinstance(leaf, sp.Basic):
                return sympy_algebra
            module = type(leaf).__module__
            if module.startswith(("ufl", "dolfinx")):
                return ufl_algebra()
    return numpy_algebra
