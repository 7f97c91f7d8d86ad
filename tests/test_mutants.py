"""Planted errors: each applies, changes what it names, is undone; the kill matrix counts right."""

import importlib

import numpy as np
import pytest

from lcverify import model as m
from lcverify import mutants
from lcverify.mutants import catalogue
from lcverify.mutants import matrix as mx
from lcverify.mutants.job import BASELINE
from lcverify.mutants.patching import MutationError, source_edited
from lcverify.mutants.report import write_page

SOLVER_MODULES = (
    "reference_solver.skfem.chns",
    "reference_solver.skfem.drop",
    "reference_solver.skfem.energy",
    "reference_solver.skfem.full_model",
    "reference_solver.skfem.nematic_drop",
    "reference_solver.skfem.saturn",
    "lcverify.manufactured.sources",
)


@pytest.fixture(scope="module", autouse=True)
def loaded():
    for name in SOLVER_MODULES:
        importlib.import_module(name)


def test_the_catalogue_is_large_enough_and_names_what_each_mimics():
    assert len(catalogue.CATALOGUE) >= 30
    for group in catalogue.GROUPS:
        assert sum(mu.group == group for mu in catalogue.CATALOGUE) >= 5
    from lcverify import scenes

    known = set(scenes.names())
    for mu in catalogue.CATALOGUE:
        assert mu.mimics and mu.scenes
        assert {mx.split_column(s)[0] for s in mu.all_scenes()} <= known, mu.name


@pytest.mark.parametrize("name", mutants.names())
def test_every_mutant_applies_twice_in_a_row(name):
    """Its texts are where it says (a refactor that moves one fails here), and the first
    application left the originals in place for the second."""
    with mutants.applied(name) as mutant:
        assert mutant.name == name
    with mutants.applied(name):
        pass


def _ldg(Q):
    c = m.preset("qiu2021-planar").coefficients()
    return np.array(m.ldg_molecular_field(Q, c), dtype=float)


def test_a_formula_mutant_reaches_every_binding_and_is_undone():
    from reference_solver.skfem import full_model

    Q = m.uniaxial(0.4, [0.6, 0.8, 0.0])
    before = _ldg(Q)
    original = m.ldg_molecular_field
    with mutants.applied("ldg-B-sign"):
        assert full_model.m.ldg_molecular_field is not original
        assert m.nematic.ldg_molecular_field is m.ldg_molecular_field
        assert not np.allclose(_ldg(Q), before)
    assert m.ldg_molecular_field is original
    np.testing.assert_array_equal(_ldg(Q), before)


def test_a_method_mutant_changes_the_class():
    from reference_solver.skfem.chns import CHNS

    original = CHNS._build_forms
    with mutants.applied("korteweg-sign"):
        assert CHNS._build_forms is not original
    assert CHNS._build_forms is original


def test_an_edit_whose_text_moved_is_refused():
    with pytest.raises(MutationError, match="occurs 0 times"):
        with source_edited("lcverify.model.nematic:corotation", ("no such text", "x")):
            pass


def test_a_mutant_reaches_spawned_worker_processes(monkeypatch):
    from lcverify.pool import worker_pool

    monkeypatch.setenv(mutants.ENVIRONMENT, "mixing-energy-gradient-halved")
    with worker_pool(1) as pool:
        mutated = pool.submit(_mixing_energy).result()
    monkeypatch.delenv(mutants.ENVIRONMENT)
    assert mutated == pytest.approx(0.5 * _mixing_energy())


def _mixing_energy():
    c = m.preset("qiu2021-planar").coefficients()
    return float(
        m.mixing_energy_density(0.0, [1.0, 0.0, 0.0], c) - m.mixing_energy_density(0.0, [0.0, 0.0, 0.0], c)
    )


def _record(mutant, scene, verdicts, status="ok"):
    return {
        "mutant": mutant,
        "scene": scene,
        "status": status,
        "seconds": 1.0,
        "verdicts": [{"check": k, "passed": v} for k, v in verdicts.items()],
    }


def test_outcomes_count_only_checks_the_baseline_passes():
    x = mx.Matrix()
    x.records[(BASELINE, "s")] = _record(BASELINE, "s", {"a": True, "known": False})
    x.records[("m1", "s")] = _record("m1", "s", {"a": True, "known": False})
    x.records[("m2", "s")] = _record("m2", "s", {"a": False, "known": False})
    x.records[("m3", "s")] = _record("m3", "s", {}, status="error")
    x.records[("m4", "s")] = _record("m4", "s", {}, status="timeout")
    assert x.outcome("m1", "s") == (mx.SURVIVED, [])
    assert x.outcome("m2", "s") == (mx.KILLED, ["a"])
    assert x.outcome("m3", "s")[0] == mx.CRASH
    assert x.outcome("m4", "s")[0] == mx.TIMEOUT
    x.records[(BASELINE, "t")] = _record(BASELINE, "t", {}, status="error")
    x.records[("m1", "t")] = _record("m1", "t", {"a": False})
    assert x.outcome("m1", "t")[0] == mx.BASELINE_ERROR


def test_the_plan_runs_a_baseline_per_scene_and_refuses_empty_selections():
    cells = mx.plan("ldg-B-sign,mixing-energy-gradient-halved")
    assert {(c.mutant, c.scene) for c in cells} >= {
        (BASELINE, "energy-decay-q"),
        (BASELINE, "energy-decay-ch"),
        ("ldg-B-sign", "energy-decay-q"),
        ("mixing-energy-gradient-halved", "energy-decay-ch"),
    }
    from lcverify.errors import SettingError

    with pytest.raises(SettingError, match="matches no mutant"):
        mx.plan("no-such-mutant")
    with pytest.raises(SettingError, match="leaves no cell"):
        mx.plan("ldg-B-sign", "static-*")


def test_smoke_two_mutants_through_the_matrix(tmp_path):
    """Two cheap mutants with their baselines, two processes: both killed by a physical scene
    (the energy budgets), the MMS scene of the first does not see it, and the page is written."""
    out = tmp_path / "reports"
    result = mx.run(out / "data" / "mutants", "ldg-B-sign,mixing-energy-gradient-halved", "energy-*", jobs=2)
    assert result.baseline("energy-decay-q")["status"] == "ok"
    status, failed = result.outcome("ldg-B-sign", "energy-decay-q")
    assert status == mx.KILLED and "energy budget closes at order 1 in dt" in failed
    status, failed = result.outcome("mixing-energy-gradient-halved", "energy-decay-ch")
    assert status == mx.KILLED
    table = mx.mutant_table(result)
    assert set(table.verdict) == {"killed (physical)"}
    page = write_page(result, out, "test", 1.0)
    assert (out / "figures" / "mutants-matrix.png").stat().st_size > 1000
    assert "| model formula | 2 | 0 | 2 | 2 | 0 | 0 | 100% |" in page.read_text()
