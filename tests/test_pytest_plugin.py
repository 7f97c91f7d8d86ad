"""The pytest plugin: an outside implementation plugs in with no change to the suite."""

import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def _pytest(tmp_path, *args, path=HERE, cache=False):
    """pytest in ``tmp_path`` with ``path`` importable; its exit status and output."""
    env = {**os.environ, "PYTHONPATH": str(path) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    flags = [] if cache else ["-p", "no:cacheprovider"]
    proc = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", *flags, *args],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    return proc.returncode, proc.stdout + proc.stderr


def test_toy_implementation_fails_the_axisymmetric_scene_for_the_right_reason(tmp_path):
    rc, out = _pytest(
        tmp_path, "--lcverify-solver=toy_implementation:make", "--lcverify-scenes=mms-poisson-*"
    )
    assert rc == 1, out
    assert "4 failed, 4 passed" in out
    for check in ("P1 L2 order", "P1 H1 order", "P2 L2 order", "P2 H1 order"):
        assert f"FAILED lcverify::mms-poisson-axi::{check}" in out
    assert "mms-poisson-planar" not in out.split("short test summary")[1]
    assert "| case | field | norm |" in out  # the judged table is shown


def test_reference_by_entry_point_and_skips_for_missing_kinds(tmp_path):
    rc, out = _pytest(tmp_path, "--lcverify-solver=reference", "--lcverify-scenes=mms-poisson-planar")
    assert rc == 0 and "4 passed" in out, out
    rc, out = _pytest(
        tmp_path, "--lcverify-solver=toy_implementation:make", "--lcverify-scenes=static-drop-*"
    )
    assert "lcverify: 0 items" in out and "no tests ran" in out, out  # it has no solve_retraction


def test_fixture_for_hand_written_tests(tmp_path):
    (tmp_path / "test_mine.py").write_text(
        "def test_heat(lcverify_scene_run):\n"
        "    run, verdicts = lcverify_scene_run('mms-poisson-planar', coarsest_cells=4)\n"
        "    assert verdicts['P2 L2 order'].passed\n"
    )
    rc, out = _pytest(tmp_path)  # no --lcverify-solver: the fixture uses the reference solver
    assert rc == 0 and "1 passed" in out, out
    rc, out = _pytest(tmp_path, "--lcverify-solver=toy_implementation:make", "--lcverify-scenes=none")
    assert rc == 0 and "1 passed" in out, out  # the toy's planar Poisson is right


OUTSIDE = """
import dataclasses


class Solver:
    \"\"\"P1 only, planar only; its H1 error is measured on the wrong scale (times h^-1/2).\"\"\"

    element_orders = (1,)
    geometries = ("planar",)

    @staticmethod
    def solve_scalar(problem):
        from reference_solver.skfem.scalar import solve

        res = solve(problem)
        return dataclasses.replace(res, h1_error=res.h1_error * res.h ** -0.5)


def make():
    return Solver()
"""


def _outside(tmp_path, *args, cache=True):
    """pytest in a fresh directory holding an outside solver package ``mysolver``."""
    pkg = tmp_path / "mysolver"
    pkg.mkdir(exist_ok=True)
    (pkg / "__init__.py").write_text(OUTSIDE)
    return _pytest(tmp_path, "-rA", *args, path=tmp_path, cache=cache)


def test_an_outside_p1_planar_solver_gets_its_scenes_only_and_lf_reruns_the_failure(tmp_path):
    rc, out = _outside(tmp_path, "--lcverify-solver=mysolver:make", "--lcverify-scenes=mms-*")
    assert rc == 1, out
    assert "lcverify: 2 items" in out  # mms-poisson-planar P1 only: no P2, no axisymmetric, no coupled
    assert "PASSED lcverify::mms-poisson-planar::P1 L2 order" in out
    assert "FAILED lcverify::mms-poisson-planar::P1 H1 order" in out
    rc, out = _outside(tmp_path, "--lcverify-solver=mysolver:make", "--lcverify-scenes=mms-*", "--lf")
    assert rc == 1 and "1 failed, 1 deselected" in out, out
    rc, out = _outside(tmp_path, "--lcverify-solver=mysolver:make", "-k", "L2", cache=False)
    assert rc == 0 and "1 passed" in out, out


def test_known_failures_are_strict_xfails(tmp_path):
    (tmp_path / "conftest.py").write_text(
        "from lcverify import scenes\n"
        "scenes.get('mms-poisson-planar').known_failures = {'P1 H1 order': 'planted: the H1 scale'}\n"
    )
    rc, out = _outside(
        tmp_path, "--lcverify-solver=mysolver:make", "--lcverify-scenes=mms-poisson-*", cache=False
    )
    assert rc == 0 and "1 passed, 1 xfailed" in out and "planted: the H1 scale" in out, out


def test_a_broken_solver_path_is_a_usage_error_and_a_raising_solver_one_line(tmp_path):
    rc, out = _outside(tmp_path, "--lcverify-solver=mysolver:nothing", cache=False)
    assert rc == 4 and "ERROR: --lcverify-solver=mysolver:nothing:" in out and "Traceback" not in out, out
    (tmp_path / "broken.py").write_text(
        "class S:\n    @staticmethod\n    def solve_scalar(problem):\n        raise RuntimeError('boom')\n"
        "def make():\n    return S()\n"
    )
    rc, out = _outside(
        tmp_path, "--lcverify-solver=broken:make", "--lcverify-scenes=mms-poisson-planar", cache=False
    )
    assert rc == 1 and out.count("the run raised RuntimeError: boom") >= 4 and "Traceback" not in out, out
