"""The anchoring-mappings scene and the command-line contract it is the first user of."""

import json
import subprocess
import sys

import pandas as pd
import pytest

from lcverify import scenes
from lcverify.cli import main

SCENE = scenes.get("anchoring-mappings")


@pytest.fixture(scope="module")
def run0():
    return SCENE.run(0, SCENE.resolve())


def test_every_check_passes_at_level_0(run0):
    verdicts = SCENE.checks(run0)
    assert len(verdicts) == 12
    failed = [v for v in verdicts if not v.passed]
    assert not failed, failed


def test_quadrature_errors_are_below_1e_8(run0):
    obs = run0.observables.iloc[0]
    assert abs(obs.sigma_quadrature / obs.sigma_reference - 1) < 1e-8
    assert abs(obs.quartic_quadrature / obs.quartic_reference - 1) < 1e-8


def test_fe_orders_are_twice_the_degree(run0):
    fe = run0.tables["fe_ladder"]
    last = fe.groupby(["case", "field"])["order"].last()
    assert last[("P1", "sigma")] == pytest.approx(2, abs=0.15)
    assert last[("P2", "quartic")] == pytest.approx(4, abs=0.15)


def test_a_wrong_W_mapping_fails_the_checks(monkeypatch):
    """With W off by 1 % the flat-interface anchoring energy misses the sharp value."""
    from lcverify.model import parameters

    real = parameters.W_from_Ws
    monkeypatch.setattr(parameters, "W_from_Ws", lambda W_s, eps: 1.01 * real(W_s, eps))
    verdicts = {v.check: v for v in SCENE.checks(SCENE.run(0, SCENE.resolve()))}
    assert not verdicts["flat homeotropic anchoring energy = (W_s/2)||Q - Q_easy||^2"].passed
    assert not verdicts["flat planar anchoring energy = (W_s/2)||Q - Q_easy||^2"].passed


def test_a_wrong_sigma_mapping_fails_the_checks(monkeypatch):
    from lcverify.model import parameters

    monkeypatch.setattr(parameters, "lambda_from_sigma", lambda s, e: 3 * e * s / (2 * 1.4))
    verdicts = {v.check: v for v in SCENE.checks(SCENE.run(0, SCENE.resolve()))}
    assert not verdicts["sigma by quadrature (eq. 23)"].passed


def test_cli_run_writes_observables_and_run_json(tmp_path):
    out = tmp_path / "run"
    assert (
        main(
            [
                "run",
                "anchoring-mappings",
                "--level",
                "1",
                "--set",
                "director_angle_deg=30",
                "--out",
                str(out),
                "--quiet",
            ]
        )
        == 0
    )
    obs = pd.read_csv(out / "observables.csv")
    assert list(obs.columns)[0] == "t" and len(obs) == 1
    meta = json.loads((out / "run.json").read_text())
    assert meta["scene"] == "anchoring-mappings" and meta["level"] == 1
    assert meta["parameters"]["director_angle_deg"] == 30.0
    for key in ("dofs", "steps", "newton_iterations", "wall_seconds", "peak_memory_mb"):
        assert key in meta["cost"]
    assert meta["cost"]["dofs"] > 0 and meta["cost"]["newton_iterations"] > 0
    for key in ("git_commit", "numpy", "scikit-fem", "python"):
        assert key in meta["provenance"]
    assert (out / "tables" / "fe_ladder.csv").exists()


def test_cli_check_json_lines_and_exit_code():
    proc = subprocess.run(
        [sys.executable, "-m", "lcverify", "check", "anchoring-mappings", "--json", "--quiet"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    *lines, summary = [json.loads(line) for line in proc.stdout.splitlines()]
    assert len(lines) == 12
    fields = {
        "scene",
        "check",
        "value",
        "reference",
        "tolerance",
        "passed",
        "sanity",
        "detail",
        "known_failure",
    }
    for obj in lines:
        assert set(obj) == fields
        assert obj["passed"] is True and obj["known_failure"] is False
    assert summary == {
        "summary": True,
        "scene": "anchoring-mappings",
        "level": 0,
        "checks": 12,
        "passed": 12,
        "failed": 0,
        "known_failures": 0,
        "exit": 0,
    }


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["check", "anchoring-mappings", "--set", "director_angle_deg=120"], "director_angle_deg"),
        (["check", "anchoring-mappings", "--set", "nonsense=1"], "nonsense"),
        (["check", "anchoring-mappings", "--set", "noequals"], "NAME=VALUE"),
        (["check", "anchoring-mappings", "--level", "9"], "levels 0..4"),
        (["check", "no-such-scene"], "known scenes"),
    ],
)
def test_cli_bad_input_exits_2_with_a_reason(argv, needle, capsys):
    assert main(argv + ["--quiet"]) == 2
    assert needle in capsys.readouterr().err


def test_list_names_every_registered_scene(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for name in scenes.names():
        assert name in out
