"""Planted errors and the kill matrix: what the suite catches.

A *mutant* is one plausible mistake (a sign in a formula, a dropped hoop term, a shifted time
column), applied at run time by :func:`applied` without editing a file. ``lcverify mutants``
runs each mutant through the scenes chosen for it, each in a fresh process, and a mutant is
*killed* when at least one check fails that passes without it (:mod:`lcverify.mutants.matrix`).
Kills by physical scenes (everything but ``mms-*``) are counted apart from kills by the
manufactured solutions alone, whose sources share the model's formulas and so cannot see a
wrong formula.

The mutant named in the environment variable ``LCVERIFY_MUTANT`` is applied in every worker
process the suite spawns (:func:`apply_from_environment`), so scenes that run their drops in
worker processes see it too.
"""

from __future__ import annotations

import contextlib
import fnmatch
import os

from lcverify.errors import SettingError
from lcverify.mutants.catalogue import CATALOGUE, DATA, DISCRETISATION, GROUPS, MODEL, Mutant

ENVIRONMENT = "LCVERIFY_MUTANT"


def names() -> list[str]:
    return [m.name for m in CATALOGUE]


def get(name: str) -> Mutant:
    for m in CATALOGUE:
        if m.name == name:
            return m
    raise SettingError(f"unknown mutant {name!r}; known mutants: {', '.join(names())}")


def select(pattern: str | None) -> list[Mutant]:
    """The mutants whose names match the fnmatch ``pattern`` (comma-separated alternatives)."""
    if not pattern:
        return list(CATALOGUE)
    pats = [p.strip() for p in pattern.split(",") if p.strip()]
    chosen = [m for m in CATALOGUE if any(fnmatch.fnmatchcase(m.name, p) for p in pats)]
    if not chosen:
        raise SettingError(f"--mutants {pattern!r} matches no mutant; known mutants: {', '.join(names())}")
    return chosen


@contextlib.contextmanager
def applied(name: str):
    """Apply the mutant ``name`` for the duration of the block (all its changes, undone on exit)."""
    mutant = get(name)
    with contextlib.ExitStack() as stack:
        for change in mutant.changes:
            stack.enter_context(change())
        yield mutant


_ACTIVE = contextlib.ExitStack()


def apply_from_environment() -> str | None:
    """Apply, for the rest of this process, the mutant named in ``LCVERIFY_MUTANT`` (if any)."""
    name = os.environ.get(ENVIRONMENT)
    if name:
        _ACTIVE.enter_context(applied(name))
    return name or None


__all__ = [
    "CATALOGUE",
    "DATA",
    "DISCRETISATION",
    "ENVIRONMENT",
    "GROUPS",
    "MODEL",
    "Mutant",
    "applied",
    "apply_from_environment",
    "get",
    "names",
    "select",
]
