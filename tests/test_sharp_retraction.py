"""The large-deformation retraction scenes and the baselines against the sharp-interface drop:
settings, ladders and the checks on synthetic runs whose distance from the sharp D(t) is known."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from lcverify import theory
from lcverify.runs import Run
from lcverify.scenes import SettingError, get
from lcverify.scenes.drops.sharp_retraction import LARGE_TOL, paper_deformation

SCENE = "newtonian-retraction-large-axi"


def test_paper_deformations_are_the_tabulated_ones():
    assert paper_deformation("planar") == pytest.approx(0.45 / 2.05, abs=1e-12)
    assert paper_deformation("axisymmetric") == pytest.approx(0.3556 / 2.1444, abs=1e-4)
    for geometry in ("planar", "axisymmetric"):
        for ratio in (0.5, 1.0, 2.0):
            assert theory.sharp_drop.available(geometry, paper_deformation(geometry), ratio)


def test_settings_are_checked():
    scene = get(SCENE)
    with pytest.raises(SettingError, match="viscosity_ratio"):
        scene.resolve({"viscosity_ratio": "3"})
    with pytest.raises(SettingError, match="cahns"):
        scene.resolve({"cahns": "0.04"})
    with pytest.raises(SettingError, match="boxes"):
        scene.resolve({"boxes": "10,10"})
    with pytest.raises(SettingError, match="boxes"):
        scene.resolve({"boxes": "1,10"})
    rungs = scene.rungs(0, scene.resolve({}))
    assert rungs == [("box", 0.04, 5.0), ("eps", 0.08, 10.0), ("eps", 0.04, 10.0)]
    assert scene.rungs(1, scene.resolve({}))[-1] == ("eps", 0.02, 10.0)


def _synthetic(offsets: dict, D0: float, geometry="axisymmetric") -> Run:
    """A run whose rungs are the sharp D(t) plus offset * D0 * sin(pi t / 4.2) (each rung's
    largest error is offset * D0)."""
    t = np.linspace(0.0, 4.2, 200)
    sharp = theory.sharp_drop.deformation(geometry, D0, 1.0, t)
    bump = np.sin(np.pi * t / 4.2)
    rows, curves = [], []
    for (ladder, cahn, box), offset in offsets.items():
        rows.append(
            {"ladder": ladder, "cahn": cahn, "domain_half": box, "dofs": 1, "steps": 1, "wall_seconds": 1.0}
        )
        curves.append(
            pd.DataFrame({"rung": f"cahn {cahn:g}, box {box:g}", "t": t, "D": sharp + offset * D0 * bump})
        )
    E = np.exp(-t)
    judged = curves[-1].drop(columns="rung").assign(volume=1.0, E=E, dissipation=E)
    return Run(
        SCENE,
        0,
        {"D0": "paper", "viscosity_ratio": 1.0},
        judged,
        tables={"ladder": pd.DataFrame(rows), "curves": pd.concat(curves, ignore_index=True)},
    )


def _verdicts(run):
    return {v.check: v for v in get(SCENE).checks(run)}


def test_checks_pass_within_and_fail_beyond_the_tolerance():
    D0 = paper_deformation("axisymmetric")
    good = {("box", 0.04, 5.0): 0.012, ("eps", 0.08, 10.0): 0.010, ("eps", 0.04, 10.0): 0.5 * LARGE_TOL}
    v = _verdicts(_synthetic(good, D0))
    assert all(x.passed for x in v.values()), [x for x in v.values() if not x.passed]
    assert v["D(t) against the sharp-interface drop"].value == pytest.approx(0.5 * LARGE_TOL, rel=1e-3)
    far = {**good, ("eps", 0.04, 10.0): 1.5 * LARGE_TOL}
    v = _verdicts(_synthetic({("box", 0.04, 5.0): 0.03, ("eps", 0.08, 10.0): 0.025, **far}, D0))
    assert not v["D(t) against the sharp-interface drop"].passed
    # an error that does not fall with eps (a wrong surface tension would leave one) fails
    stuck = {("box", 0.04, 5.0): 0.012, ("eps", 0.08, 10.0): 0.005, ("eps", 0.04, 10.0): 0.006}
    v = _verdicts(_synthetic(stuck, D0))
    assert not v["error falls as eps is refined"].passed
    walls = {("box", 0.04, 5.0): 0.004, ("eps", 0.08, 10.0): 0.010, ("eps", 0.04, 10.0): 0.006}
    assert not _verdicts(_synthetic(walls, D0))["error falls as the box grows"].passed


def test_baseline_is_judged_against_the_sharp_drop():
    scene = get("newtonian-baseline-planar")
    D0 = paper_deformation("planar")
    t = np.linspace(0.0, 4.4, 300)
    E = np.exp(-t)
    obs = pd.DataFrame({"t": t, "D": theory.sharp_drop.deformation("planar", D0, 1.0, t), "volume": 1.0})
    obs = obs.assign(E=E, dissipation=E)
    run = Run(scene.name, 0, {"baseline": "paper", "cahn_used": 0.08}, obs)
    check = "D(t) against the sharp-interface drop (N/N baseline)"
    assert {v.check: v for v in scene.checks(run)}[check].passed
    shifted = obs.assign(D=obs.D + 0.05 * D0 * np.sin(np.pi * t / 4.4))
    run = Run(scene.name, 0, {"baseline": "paper", "cahn_used": 0.08}, shifted)
    verdict = {v.check: v for v in scene.checks(run)}[check]
    assert not verdict.passed and verdict.value == pytest.approx(0.05, rel=1e-3)
