"""Manufactured solutions exported as code: the C and Fortran sources compile and agree with the
Python callables at the sample points, and so does the exported Python module."""

import importlib.util
import shutil
import subprocess

import numpy as np
import pytest

from lcverify.manufactured import catalogue
from lcverify.manufactured.export import export, expressions, sample_points

#: agreement asked for, relative to max(|value|, 1) (an identically zero source is round-off in
#: both); the exported code and the Python callables evaluate the same expressions in another
#: order (hoisted subexpressions), so they agree to round-off
RTOL = 1e-12


def _reference(name):
    """The expressions evaluated without common-subexpression elimination (plain lambdify), so
    that a fault of sympy's cse, which the export and ``to_numpy`` both use, cannot hide."""
    import sympy as sp

    from lcverify.manufactured.export import ARGS

    exprs, _ = expressions(name)
    pts = sample_points(name)
    plain = {k: sp.lambdify(ARGS, e, "numpy", cse=False) for k, e in exprs.items()}
    return pts, {k: np.broadcast_to(plain[k](*pts.T), len(pts)) for k in exprs}


def _agree(name, values):
    pts, ref = _reference(name)
    for k, want in ref.items():
        got = np.asarray(values[k])
        scale = np.maximum(np.abs(want), 1.0)  # relative, absolute where a value is below 1
        assert np.all(np.abs(got - want) <= RTOL * scale), (name, k, np.max(np.abs(got - want) / scale))


def _harness_c(name, names, pts):
    ident = name.replace("-", "_")
    calls = "\n".join(f'        printf(" %.17g", {ident}_{k}(p[i][0], p[i][1], p[i][2]));' for k in names)
    rows = ",\n".join("{" + ", ".join(repr(float(v)) for v in p) + "}" for p in pts)
    return (
        f'#include <stdio.h>\n#include "{name}.c"\n'
        f"static const double p[{len(pts)}][3] = {{\n{rows}\n}};\n"
        "int main(void) {\n"
        f"    for (int i = 0; i < {len(pts)}; ++i) {{\n{calls}\n"
        '        printf("\\n");\n    }\n    return 0;\n}\n'
    )


@pytest.mark.skipif(shutil.which("gcc") is None, reason="gcc is not installed")
@pytest.mark.parametrize(
    "name", ["poisson-axi", "chns-planar", pytest.param("nematic-planar", marks=pytest.mark.slow)]
)
def test_exported_c_compiles_and_agrees(tmp_path, name):
    export(name, "c", tmp_path)
    names = list(expressions(name)[0])
    pts = sample_points(name)
    (tmp_path / "main.c").write_text(_harness_c(name, names, pts))
    subprocess.run(["gcc", "-std=c99", "-O0", "-o", "main", "main.c", "-lm"], cwd=tmp_path, check=True)
    out = subprocess.run(["./main"], cwd=tmp_path, check=True, capture_output=True, text=True).stdout
    table = np.array([[float(v) for v in line.split()] for line in out.splitlines()])
    _agree(name, {k: table[:, j] for j, k in enumerate(names)})


@pytest.mark.skipif(shutil.which("gfortran") is None, reason="gfortran is not installed")
def test_exported_fortran_compiles_and_agrees(tmp_path):
    name = "chns-planar"
    export(name, "fortran", tmp_path)
    ident = name.replace("-", "_")
    names = list(expressions(name)[0])
    pts = sample_points(name)
    prints = "\n".join(
        f"    write(*, '(ES25.17)', advance='no') {ident}_{k}(p(1,i), p(2,i), p(3,i))" for k in names
    )
    data = ", ".join(f"{v!r}d0" for p in pts for v in map(float, p))
    (tmp_path / "main.f90").write_text(
        f"program main\n  use {ident}\n  implicit none\n  integer :: i\n"
        f"  real(8) :: p(3, {len(pts)}) = reshape([{data}], [3, {len(pts)}])\n"
        f"  do i = 1, {len(pts)}\n{prints}\n    write(*, *)\n  end do\nend program main\n"
    )
    cmd = ["gfortran", "-ffree-line-length-none", "-o", "main", f"{name}.f90", "main.f90"]
    subprocess.run(cmd, cwd=tmp_path, check=True, capture_output=True)
    out = subprocess.run(["./main"], cwd=tmp_path, check=True, capture_output=True, text=True).stdout
    table = np.array([[float(v) for v in line.split()] for line in out.splitlines() if line.strip()])
    _agree(name, {k: table[:, j] for j, k in enumerate(names)})


def test_exported_python_and_values_table_agree(tmp_path):
    name = "heat-axi-time"
    code, values, readme = export(name, "python", tmp_path)
    spec = importlib.util.spec_from_file_location("exported", code)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    names = list(expressions(name)[0])
    pts = sample_points(name)
    ident = name.replace("-", "_")
    _agree(name, {k: [getattr(module, f"{ident}_{k}")(*p) for p in pts] for k in names})
    table = np.genfromtxt(values, delimiter=",", names=True)
    _agree(name, {k: table[k] for k in names})
    assert catalogue.get(name).key in readme.read_text()


def test_export_refuses_unknown_names_and_languages(tmp_path):
    from lcverify.cli import main

    assert main(["mms", "export", "no-such", "--lang", "c", "--out", str(tmp_path)]) == 2
    assert main(["mms", "export", "poisson-planar", "--lang", "cobol", "--out", str(tmp_path)]) == 2
    assert main(["mms", "export", "poisson-planar", "--lang", "julia", "--out", str(tmp_path)]) == 0
    assert "function poisson_planar_u(s0, s1, t)" in (tmp_path / "poisson-planar.jl").read_text()
