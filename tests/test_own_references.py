"""`check --from` judges against the suite's own references: a results directory that edits the
reference it states (tau_theory, the expected orders) is judged exactly as before the edit."""

import json
import shutil
from pathlib import Path

import pandas as pd
import pytest

from lcverify.cli import main

STORED = Path(__file__).resolve().parents[1] / "reports" / "data"


def _verdicts(capsys):
    return {o["check"]: o for o in map(json.loads, capsys.readouterr().out.splitlines()) if "check" in o}


def _judged(scene, d, capsys):
    code = main(["check", scene, "--from", str(d), "--json", "--quiet"])
    return code, _verdicts(capsys)


@pytest.mark.parametrize("factor", [2.0, 0.5])
def test_an_edited_tau_theory_is_not_the_reference(tmp_path, capsys, factor):
    src = STORED / "newtonian-retraction-planar"
    code0, before = _judged("newtonian-retraction-planar", src, capsys)
    d = shutil.copytree(src, tmp_path / "edited")
    meta = json.loads((d / "run.json").read_text())
    meta["parameters"]["tau_theory"] *= factor
    (d / "run.json").write_text(json.dumps(meta))
    code, after = _judged("newtonian-retraction-planar", d, capsys)
    check = "decay time of D against small-deformation theory"
    assert code == code0 == 0
    assert after[check]["reference"] == pytest.approx(before[check]["reference"], rel=1e-12)
    assert after[check]["value"] == pytest.approx(before[check]["value"], rel=1e-12)
    assert after[check]["passed"] is True


def test_the_edited_tau_theory_is_reported(tmp_path, capsys):
    d = shutil.copytree(STORED / "newtonian-retraction-planar", tmp_path / "edited")
    meta = json.loads((d / "run.json").read_text())
    meta["parameters"]["tau_theory"] = 1.0
    (d / "run.json").write_text(json.dumps(meta))
    main(["check", "newtonian-retraction-planar", "--from", str(d), "--quiet"])
    out = capsys.readouterr().out
    assert "the results state tau_theory 1, not used" in out


def test_edited_expected_orders_are_not_the_reference(tmp_path, capsys):
    src = STORED / "mms-poisson-planar"
    d = shutil.copytree(src, tmp_path / "edited")
    table = pd.read_csv(d / "tables" / "convergence.csv")
    # a P1 solver that would pass if it could declare its own orders: errors of order 1 in L2
    p1 = table.case == "P1"
    table.loc[p1, "expected"] = 1.0
    h = table.loc[p1, "h"].to_numpy()
    table.loc[p1, "error"] = h
    table.to_csv(d / "tables" / "convergence.csv", index=False)
    code, verdicts = _judged("mms-poisson-planar", d, capsys)
    assert code == 1
    assert verdicts["P1 L2 order"]["passed"] is False
    assert verdicts["P1 L2 order"]["reference"] == 2.0
    assert verdicts["P2 L2 order"]["passed"] is True


def test_a_time_step_ladder_on_the_same_steps_proves_no_convergence(tmp_path, capsys):
    """An error estimate that no longer steers the step gives two identical runs: the former
    check passed them with a change of exactly 0."""
    d = shutil.copytree(STORED / "defect-annihilation", tmp_path / "same-steps")
    name = next((d / "tables").glob("*.csv")).name
    table = pd.read_csv(d / "tables" / name)
    coarse = table[(table.ladder == "mesh") & (table.cells_per_coherence == 1.0)].iloc[0]
    table.loc[table.ladder == "time step", ["steps", "annihilation_time"]] = [
        coarse.steps,
        coarse.annihilation_time,
    ]
    table.to_csv(d / "tables" / name, index=False)
    code, verdicts = _judged("defect-annihilation", d, capsys)
    assert code == 1
    assert [c for c, v in verdicts.items() if not v["passed"]] == [
        "annihilation time converged in the time step"
    ]
