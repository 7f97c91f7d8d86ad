"""`lcverify check SCENE --from DIR`: stored results are judged like fresh ones; bad files are refused."""

import json

import pandas as pd
import pytest

from lcverify.cli import main


@pytest.fixture(scope="module")
def stored(tmp_path_factory):
    out = tmp_path_factory.mktemp("runs") / "mappings"
    assert main(["run", "anchoring-mappings", "--out", str(out), "--quiet"]) == 0
    return out


def _copy(src, dst):
    from results_dirs import hand_written_copy

    return hand_written_copy(src, dst)


def test_stored_results_pass(stored, capsys):
    assert main(["check", "anchoring-mappings", "--from", str(stored), "--json", "--quiet"]) == 0
    *lines, summary = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert len(lines) == 12 and all(obj["passed"] for obj in lines) and summary["passed"] == 12


def test_altered_results_fail_for_the_right_reason(stored, tmp_path, capsys):
    d = _copy(stored, tmp_path / "altered")
    obs = pd.read_csv(d / "observables.csv")
    obs["sigma_quadrature"] *= 1.001  # a code whose surface tension is 0.1 % off
    obs.to_csv(d / "observables.csv", index=False)
    assert main(["check", "anchoring-mappings", "--from", str(d), "--json", "--quiet"]) == 1
    verdicts = {
        o["check"]: o["passed"] for o in map(json.loads, capsys.readouterr().out.splitlines()) if "check" in o
    }
    assert verdicts["sigma by quadrature (eq. 23)"] is False
    assert sum(not ok for ok in verdicts.values()) == 1


@pytest.mark.parametrize(
    "damage,needle",
    [
        (lambda d: (d / "run.json").write_text("{not json"), "run.json: cannot read"),
        (
            lambda d: (d / "run.json").write_text(json.dumps({"scene": "anchoring-mappings"})),
            "missing field 'level'",
        ),
        (
            lambda d: (d / "run.json").write_text(
                json.dumps({"scene": "x", "level": "0", "parameters": {}, "cost": {}})
            ),
            "field 'level' must be int",
        ),
        (lambda d: (d / "observables.csv").write_text(""), "observables.csv: cannot read"),
        (lambda d: (d / "tables" / "fe_ladder.csv").unlink(), "fe_ladder.csv: cannot read"),
        (lambda d: pd.DataFrame({"t": [0.0]}).to_csv(d / "observables.csv", index=False), "lack what scene"),
    ],
)
def test_malformed_results_are_refused_with_file_and_field(stored, tmp_path, capsys, damage, needle):
    d = _copy(stored, tmp_path / "bad")
    damage(d)
    assert main(["check", "anchoring-mappings", "--from", str(d), "--quiet"]) == 2
    assert needle in capsys.readouterr().err


def test_results_of_another_scene_are_refused(stored, capsys):
    assert main(["check", "mms-poisson-planar", "--from", str(stored), "--quiet"]) == 2
    assert "not 'mms-poisson-planar'" in capsys.readouterr().err
