"""How a planted error is applied at run time, without editing a file.

Three kinds of change, each undone on exit:

* :func:`replaced` - one object (a function, a constant) is replaced by another in every loaded
  module that holds it, so ``from x import f`` bindings and ``module.f`` attribute lookups both
  see the change;
* :func:`source_edited` - a function's or method's source, with exact text edits (each must occur
  exactly ``count`` times), compiled in its module's namespace and put in its place: a mistake
  inside a long function (a sign, a dropped term, a wrong index) without rewriting the function;
* :func:`wrapped` - a function replaced by ``wrapper(original)``.

Each resolves its target by dotted name (``package.module:qualname``) when applied, so the
catalogue imports nothing until a mutant is used.
"""

from __future__ import annotations
import __future__ as _future

import contextlib
import importlib
import inspect
import sys
import textwrap
from collections.abc import Callable


class MutationError(RuntimeError):
    """A mutant cannot be applied: its target or its text is not where the catalogue says."""


def resolve(target: str):
    """(owner, attribute name, object) of ``package.module:Qual.name``."""
    module_name, _, qualname = target.partition(":")
    if not qualname:
        raise MutationError(f"target {target!r}: expected 'package.module:name'")
    owner = importlib.import_module(module_name)
    *path, attr = qualname.split(".")
    for part in path:
        owner = getattr(owner, part)
    if not hasattr(owner, attr):
        raise MutationError(f"target {target!r}: {owner!r} has no attribute {attr!r}")
    return owner, attr, getattr(owner, attr)


def _holders(obj) -> list[tuple[object, str]]:
    """(namespace owner, name) of every loaded module attribute and class attribute that is ``obj``."""
    out = []
    for module in list(sys.modules.values()):
        namespace = getattr(module, "__dict__", None)
        if not isinstance(namespace, dict):
            continue
        for name, value in list(namespace.items()):
            if value is obj:
                out.append((module, name))
            elif isinstance(value, type) and value.__module__ == module.__name__:
                for cname, cvalue in list(vars(value).items()):
                    if cvalue is obj:
                        out.append((value, cname))
    return out


@contextlib.contextmanager
def replaced(target: str, make: Callable):
    """Replace the object at ``target`` by ``make(original)`` wherever it is bound."""
    owner, attr, original = resolve(target)
    replacement = make(original)
    holders = _holders(original) or [(owner, attr)]
    for holder, name in holders:
        setattr(holder, name, replacement)
    try:
        yield replacement
    finally:
        for holder, name in holders:
            setattr(holder, name, original)


def wrapped(target: str, wrapper: Callable):
    """``target`` replaced by ``wrapper(original)``."""
    return replaced(target, wrapper)


def constant(target: str, value):
    """A module constant (or any attribute) replaced by ``value``."""
    return replaced(target, lambda _original: value)


_FLAGS = _future.annotations.compiler_flag


def edited_function(original, edits: tuple[tuple[str, str, int], ...], label: str):
    """``original`` recompiled from its source with ``edits`` ((old, new, count) each)."""
    func = inspect.unwrap(original)
    if isinstance(func, (staticmethod, classmethod)):
        raise MutationError(f"{label}: static and class methods are not supported")
    source = textwrap.dedent(inspect.getsource(func))
    for old, new, count in edits:
        found = source.count(old)
        if found != count:
            raise MutationError(f"{label}: text {old!r} occurs {found} times, the mutant expects {count}")
        source = source.replace(old, new)
    if source.lstrip().startswith("@"):
        raise MutationError(f"{label}: decorated functions are not supported")
    namespace: dict = {}
    code = compile(source, f"<mutant of {label}>", "exec", flags=_FLAGS, dont_inherit=True)
    exec(code, func.__globals__, namespace)  # the module's own globals: later lookups stay live
    new = namespace[func.__name__]
    new.__qualname__ = func.__qualname__
    if func.__closure__ or new.__code__.co_freevars:
        raise MutationError(f"{label}: functions with closures (super(), nested scopes) are not supported")
    return new


def source_edited(target: str, *edits: tuple[str, str] | tuple[str, str, int]):
    """``target`` (a function or method) with the exact text edits applied to its source."""
    norm = tuple((e[0], e[1], e[2] if len(e) > 2 else 1) for e in edits)
    return replaced(target, lambda original: edited_function(original, norm, target))
