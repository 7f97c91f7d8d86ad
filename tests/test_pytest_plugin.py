"""The pytest plugin: an outside implementation plugs in with no change to the suite."""

import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def _pytest(tmp_path, *args):
    env = {**os.environ, "PYTHONPATH": str(HERE) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    proc = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *args],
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
        assert f"FAILED ::mms-poisson-axi::{check}" in out
    assert "mms-poisson-planar" not in out.split("short test summary")[1]
    assert "| case | field | norm |" in out  # the judged table is shown


def test_reference_by_entry_point_and_skips_for_missing_kinds(tmp_path):
    rc, out = _pytest(tmp_path, "--lcverify-solver=reference", "--lcverify-scenes=mms-poisson-planar")
    assert rc == 0 and "4 passed" in out, out
    rc, out = _pytest(
        tmp_path, "--lcverify-solver=toy_implementation:make", "--lcverify-scenes=static-drop-*", "-rs"
    )
    assert rc == 0 and "10 skipped" in out and "no solve_retraction" in out, out  # 2 scenes x 5 checks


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
