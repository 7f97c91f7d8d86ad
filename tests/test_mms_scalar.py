"""The scalar MMS scenes: they pass with the reference solver and fail with a wrong one."""

import dataclasses

import pytest

from lcverify import scenes
from lcverify.convergence import TABLE_COLUMNS
from lcverify.protocol import ScalarProblem
from reference_solver.skfem import scalar

NAMES = ["mms-poisson-planar", "mms-poisson-axi", "mms-heat-axi"]


@pytest.mark.parametrize("name", NAMES)
def test_scene_passes_with_the_reference_solver(name):
    scene = scenes.get(name)
    run = scene.run(0, scene.resolve())
    verdicts = scene.checks(run)
    assert len(verdicts) == (8 if name == "mms-heat-axi" else 4)
    assert all(v.passed for v in verdicts), [v for v in verdicts if not v.passed]
    table = run.tables["convergence"]
    assert set(table.columns) >= set(TABLE_COLUMNS)
    assert run.cost.dofs > 0 and run.cost.linear_solver


def solve_without_r_weight(problem: ScalarProblem):
    """An axisymmetric solver that forgot the r in dV = 2 pi r dr dz."""
    return scalar.solve(dataclasses.replace(problem, geometry="planar"))


def solve_bdf1_always(problem: ScalarProblem):
    return scalar.solve(dataclasses.replace(problem, scheme="BDF1"))


def test_missing_r_weight_is_caught():
    scene = scenes.get("mms-poisson-axi")
    run = scene.run(0, scene.resolve({"solver": f"{__name__}:solve_without_r_weight"}))
    failed = {v.check for v in scene.checks(run) if not v.passed}
    assert {"P1 L2 order", "P2 L2 order", "P2 H1 order"} <= failed


def test_wrong_time_scheme_is_caught():
    scene = scenes.get("mms-heat-axi")
    run = scene.run(0, scene.resolve({"solver": f"{__name__}:solve_bdf1_always"}))
    verdicts = {v.check: v for v in scene.checks(run)}
    assert not verdicts["BDF2 L2 order"].passed
    assert verdicts["BDF2 L2 order"].value == pytest.approx(1.0, abs=0.15)
    assert verdicts["BDF1 L2 order"].passed


def test_bad_solver_path_is_refused():
    from lcverify.errors import SettingError

    scene = scenes.get("mms-poisson-planar")
    with pytest.raises(SettingError, match="no 'nope'"):
        scene.run(0, scene.resolve({"solver": "reference_solver.skfem.scalar:nope"}))
    with pytest.raises(SettingError, match="no entry point of that name in 'lcverify.solvers'"):
        scene.run(0, scene.resolve({"solver": "justaname"}))
    with pytest.raises(SettingError, match="package.module:callable"):
        scene.run(0, scene.resolve({"solver": ":nope"}))
