"""Manufactured solutions as source code in C, Fortran, Julia or Python, and a table of values.

``lcverify mms export NAME --lang c --out DIR`` writes, for the catalogue entry NAME:

- ``DIR/NAME.c`` (``.f90``, ``.jl``, ``.py``): one function per field and per source term, each
  ``f(s0, s1, t)`` in the entry's reduced coordinates ((x, y) planar, (r, z) axisymmetric), the
  common subexpressions of each hoisted (sympy's ``cse``) and printed by sympy's code printers;
- ``DIR/NAME-values.csv``: every function at sample points of the entry's domain (off the axis
  r = 0, where the axisymmetric sources hold 1/r terms whose limit a code evaluates by itself),
  in 17 significant digits, for a code to test its reading of the functions against;
- ``DIR/NAME.md``: the names, what each function is, the coefficients used.

The exact fields are the catalogue's (mu and H from eqs. (10) and (12) where the entry does not
give them); the sources are those of :mod:`lcverify.manufactured.sources` with the coefficients and term
switches of the scene that uses the entry (``mms-chns-*``, ``mms-q-*``, ``mms-full-*``, or
kappa = 1 for the scalar scenes), i.e. what that scene's solver is given. Names: ``v_0``, ``p``,
``phi``, ``mu``, ``Q_k`` (the reduced components, in the catalogue's order), ``H_k``, and
``source_<equation>[_i[_j]]``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import sympy as sp

from lcverify.errors import SettingError
from lcverify.manufactured import catalogue
from lcverify.manufactured.calculus import TIME
from lcverify.manufactured.geometry import S0, S1

LANGUAGES = {"c": ".c", "fortran": ".f90", "julia": ".jl", "python": ".py"}
ARGS = (S0, S1, TIME)
#: the math.h constants sympy's C printer uses, which strict C99 does not define
_MATH_H = {
    "M_E": math.e,
    "M_LOG2E": 1 / math.log(2),
    "M_LOG10E": 1 / math.log(10),
    "M_LN2": math.log(2),
    "M_LN10": math.log(10),
    "M_PI": math.pi,
    "M_PI_2": math.pi / 2,
    "M_PI_4": math.pi / 4,
    "M_1_PI": 1 / math.pi,
    "M_2_PI": 2 / math.pi,
    "M_2_SQRTPI": 2 / math.sqrt(math.pi),
    "M_SQRT2": math.sqrt(2),
    "M_SQRT1_2": math.sqrt(0.5),
}
C_CONSTANTS = "\n".join(f"#ifndef {k}\n#define {k} {v:.17g}\n#endif" for k, v in _MATH_H.items())


def _scene_using(name: str):
    """(coefficients, terms, kappa, transient) of the scene that solves entry ``name``."""
    from lcverify import scenes
    from lcverify.scenes.mms.manufactured import ManufacturedScene
    from lcverify.scenes.mms.scalar import ScalarMMS

    for scene_name in scenes.names():
        scene = scenes.get(scene_name)
        if isinstance(scene, ManufacturedScene):
            used = {
                scene.space_solution.format(short=scene.short),
                scene.time_solution.format(short=scene.short),
            }
            if name in used:
                return scene.coefficients(), scene.all_terms, None, None
        elif isinstance(scene, ScalarMMS) and name in (scene.space_solution, scene.time_solution):
            transient = scene.transient or name == scene.time_solution
            return None, None, scene.settings["kappa"].default, transient
    raise SettingError(f"manufactured solution {name!r} is used by no scene")


def expressions(name: str) -> tuple[dict[str, sp.Expr], str]:
    """{function name: sympy expression of (s0, s1, t)} for entry ``name``, and a line on the
    coefficients used."""
    from lcverify.manufactured.sources import diffusion_source, sources

    if name not in catalogue.names():
        raise SettingError(f"manufactured solution {name!r}: must be one of {catalogue.names()}")
    sol = catalogue.get(name)
    coefficients, terms, kappa, transient = _scene_using(name)
    if sol.u is not None:
        source = diffusion_source(sol.u, kappa, sol.geometry, transient)
        what = f"kappa = {kappa:g}, {'transient' if transient else 'steady'} (d_t u - div(kappa grad u) = f)"
        return {"u": sol.u, "source_u": source}, what
    f = sol.fields
    s = sources(f, coefficients, sol.geometry, switches=terms)
    out: dict[str, sp.Expr] = {}
    for k, e in enumerate(f.v or ()):
        out[f"v_{k}"] = e
    if f.p is not None:
        out["p"] = f.p
    if f.phi is not None:
        out["phi"] = f.phi
        out["mu"] = f.mu if f.mu is not None else s["mu_field"]
    if f.Q is not None:
        for k, e in enumerate(f.Q):
            out[f"Q_{k}"] = e
        for k, e in enumerate(f.H if f.H is not None else s["H_field"]):
            out[f"H_{k}"] = e
    for k, e in enumerate(s["momentum"]):
        out[f"source_momentum_{k}"] = e
    out["source_continuity"] = s["continuity"]
    if f.phi is not None:
        out["source_phi"], out["source_mu"] = s["phi"], s["mu"]
    if f.Q is not None:
        for i in range(3):
            for j in range(3):
                out[f"source_Q_{i}{j}"] = s["Q_full"][i][j]
                out[f"source_H_{i}{j}"] = s["H_full"][i][j]
    what = f"coefficients {coefficients!r}; terms {terms!r}"
    return {k: sp.sympify(v) for k, v in out.items()}, what


def _function(lang: str, fname: str, expr: sp.Expr) -> str:
    """One function of (s0, s1, t) in ``lang``, its common subexpressions hoisted."""
    subs, (reduced,) = sp.cse(expr, symbols=sp.numbered_symbols("w"))
    if lang == "c":
        body = [f"    const double {w} = {sp.ccode(e, standard='c99')};" for w, e in subs]
        return "\n".join(
            [
                f"double {fname}(double s0, double s1, double t)\n{{",
                *body,
                f"    return {sp.ccode(reduced)};",
                "}",
            ]
        )
    if lang == "fortran":  # pi as the module's parameter (fcode would declare it in each function)
        pi = sp.Symbol("pi")
        subs = [(w, e.subs(sp.pi, pi)) for w, e in subs]
        reduced = reduced.subs(sp.pi, pi)
        decl = [f"    real(8) :: {', '.join(str(w) for w, _ in subs)}"] if subs else []
        body = [f"    {sp.fcode(e, assign_to=w, source_format='free', standard=95)}" for w, e in subs]
        ret = sp.fcode(reduced, assign_to=fname, source_format="free", standard=95)
        return "\n".join(
            [
                f"  pure function {fname}(s0, s1, t)",
                "    real(8), intent(in) :: s0, s1, t",
                f"    real(8) :: {fname}",
                *decl,
                *body,
                f"    {ret}",
                f"  end function {fname}",
            ]
        )
    if lang == "julia":
        body = [f"    {w} = {sp.julia_code(e)}" for w, e in subs]
        return "\n".join(
            [f"function {fname}(s0, s1, t)", *body, f"    return {sp.julia_code(reduced)}", "end"]
        )
    body = [f"    {w} = {sp.pycode(e, fully_qualified_modules=True)}" for w, e in subs]
    ret = sp.pycode(reduced, fully_qualified_modules=True)
    return "\n".join([f"def {fname}(s0, s1, t):", *body, f"    return {ret}", ""])


def source_text(name: str, lang: str, exprs: dict[str, sp.Expr], what: str) -> str:
    """The whole source file for ``lang`` (one function per expression)."""
    ident = name.replace("-", "_")
    header = f"manufactured solution {catalogue.get(name).key} ({catalogue.get(name).geometry}); {what}"
    functions = [_function(lang, f"{ident}_{k}", e) for k, e in exprs.items()]
    if lang == "c":
        return "\n\n".join([f"/* {header} */\n#include <math.h>\n{C_CONSTANTS}", *functions]) + "\n"
    if lang == "fortran":
        return (
            "\n".join(
                [
                    f"! {header}",
                    f"module {ident}",
                    "  implicit none",
                    "  real(8), parameter :: pi = 3.14159265358979323846264338327950288d0",
                    "contains",
                    *functions,
                    f"end module {ident}",
                ]
            )
            + "\n"
        )
    if lang == "julia":
        return "\n\n".join([f"# {header}", *functions]) + "\n"
    return "\n\n".join([f'"""{header}"""\nimport math', *functions])


def sample_points(name: str, per_side: int = 5) -> np.ndarray:
    """(s0, s1, t) rows: a per_side^2 grid inside the domain (no point on its edges, so none on
    the axis) at t = 0.25 and 0.75."""
    (a0, b0), (a1, b1) = catalogue.get(name).domain
    frac = (np.arange(per_side) + 0.5) / per_side
    g0, g1 = np.meshgrid(a0 + (b0 - a0) * frac, a1 + (b1 - a1) * frac, indexing="ij")
    rows = [np.column_stack([g0.ravel(), g1.ravel(), np.full(g0.size, t)]) for t in (0.25, 0.75)]
    return np.vstack(rows)


def export(name: str, lang: str, out_dir) -> list[Path]:
    """Write NAME.<ext>, NAME-values.csv and NAME.md into ``out_dir``; their paths."""
    if lang not in LANGUAGES:
        raise SettingError(f"--lang {lang!r}: must be one of {sorted(LANGUAGES)}")
    from lcverify.manufactured.numeric import to_numpy

    exprs, what = expressions(name)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    code = out / f"{name}{LANGUAGES[lang]}"
    code.write_text(source_text(name, lang, exprs, what))
    pts = sample_points(name)
    columns = {
        k: np.broadcast_to(to_numpy(e)(pts[:, 0], pts[:, 1], pts[:, 2]), len(pts)) for k, e in exprs.items()
    }
    values = out / f"{name}-values.csv"
    lines = [",".join(["s0", "s1", "t", *columns])]
    for k, p in enumerate(pts):
        lines.append(",".join(f"{v:.17g}" for v in (*p, *(c[k] for c in columns.values()))))
    values.write_text("\n".join(lines) + "\n")
    readme = out / f"{name}.md"
    readme.write_text(
        f"# {catalogue.get(name).key}\n\n{catalogue.get(name).description}\n\n"
        f"Geometry {catalogue.get(name).geometry}, domain {catalogue.get(name).domain}; {what}.\n\n"
        f"Functions of (s0, s1, t) in `{code.name}`, prefixed `{name.replace('-', '_')}_`: "
        + ", ".join(f"`{k}`" for k in exprs)
        + f".\n\n`{values.name}`: each at sample points, 17 significant digits.\n\n"
        "Written by `lcverify mms export` (lcverify/manufactured/export.py).\n"
    )
    return [code, values, readme]
