"""Ludwig's runs of the +-1/2 pair (docs/peers_ludwig.md): the parameter mapping, the reader of
its native Q files, and the stored converted results judged by the scenes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from lcverify.peers import ludwig as lw
from lcverify.runs import read_run
from lcverify.scenes.nematic import defect_reference
from lcverify.scenes.nematic.defect_annihilation import SCENES

DATA = Path(__file__).parent / "data" / "peers" / "ludwig"
INPUTS = sorted((DATA / "inputs").glob("*.input"))
RAW = DATA / "raw" / "q-000001010.001-001"
#: the spectral reference's t_ann (docs/spectral_solver.md without flow; with flow at the runs'
#: rho' = 0.09, eta' = 1: the suite's reference ladder, reference/defect-annihilation-backflow-periodic.csv)
SPECTRAL_T_ANN = {"defect-annihilation-periodic": 23.3616, "defect-annihilation-backflow-periodic": 20.0462}
#: Ludwig against the spectral t_ann: twice the change of t_ann between the two finest lattices of
#: each ladder (docs/peers_ludwig.md: 0.165 % between ell_c = 3 and 4 without flow, 0.80 % between
#: 2 and 3 with flow). For an O(h^2) error the finer lattice is off by 9/7 (3 -> 4) or 4/5
#: (2 -> 3) of that change; measured without flow: 0.23 % against a tolerance of 0.33 %
LATTICE_FACTOR = 2.0
JUDGED = [s for s in SCENES if s.name in SPECTRAL_T_ANN]
FIGURES = ("t_ann", "x_meet", "t@0.8", "t@0.5", "t@0.3", "speed_ratio")


def test_the_stored_inputs_exist():
    assert len(INPUTS) >= 5, INPUTS


@pytest.mark.parametrize("path", INPUTS, ids=lambda p: p.stem)
def test_mapping_gives_the_papers_parameters(path):
    p = lw.LudwigParameters.from_input(path)
    mapped = p.to_paper()
    scene = mapped["scene"]
    for key, value in zip("ABC", lw.PAPER_ABC, strict=True):
        assert scene[key] == pytest.approx(value, rel=1e-12)
    assert scene["L1"] == scene["Gamma"] == 1.0
    assert scene["xi"] == 0.6
    if p.hydrodynamics:
        assert scene["viscosity"] == pytest.approx(1.0, rel=1e-10)
        assert scene["density"] == pytest.approx(0.09, rel=1e-10)
    ours, paper = lw.ludwig_derived(p), lw.paper_derived(*lw.PAPER_ABC)
    for key in ("q_e", "ell_c", "K", "gamma_1"):
        assert ours[key] == pytest.approx(paper[key], rel=1e-12), key
    assert paper["q_e"] == pytest.approx(0.809, abs=5e-4)
    assert ours["ell_c_lattice"] == pytest.approx(round(ours["ell_c_lattice"]), rel=1e-10)
    # the round trip: the scene's values and the free scales give back Ludwig's input
    back = lw.LudwigParameters.from_scene(
        ell_c=mapped["ell_c"],
        dt=mapped["dt"],
        viscosity=scene["viscosity"],
        Gamma=p.Gamma,
        xi=scene["xi"],
        box=mapped["box"][0],
        hydrodynamics=p.hydrodynamics,
    )
    for name in ("a0", "gamma", "kappa", "Gamma", "xi", "eta", "rho0"):
        assert getattr(back, name) == pytest.approx(getattr(p, name), rel=1e-10), name
    assert back.size == p.size


def test_from_scene_by_density_and_refusals():
    p = lw.LudwigParameters.from_scene(ell_c=3, dt=0.01, viscosity=1.0, density=0.04)
    assert p.to_paper()["scene"]["density"] == pytest.approx(0.04)
    assert p.tau == pytest.approx(3 * p.eta + 0.5)
    assert p.size == (180, 180, 1)
    with pytest.raises(ValueError, match="C = -B"):
        lw.LudwigParameters.from_scene(ell_c=2, dt=0.01, abc=(-1.0, -6.0, 5.0))
    with pytest.raises(ValueError, match="whole number"):
        lw.LudwigParameters.from_scene(ell_c=2.5, dt=0.01, box=60.1)


def test_reader_on_a_raw_snapshot():
    """Step 1010 of the ell_c = 1 lattice (60^2, no flow): t = 10 after the start at step 10."""
    meta = lw.read_metadata(lw.metadata_path(RAW))
    q5 = lw.read_field(RAW, meta)
    assert q5.shape == (60, 60, 1, 5)
    assert np.all(np.isfinite(q5))
    Q = lw.q_tensor(q5[:, :, 0, :])
    assert np.allclose(Q, np.swapaxes(Q, -1, -2))
    assert np.max(np.abs(np.trace(Q, axis1=-2, axis2=-1))) < 1e-14
    assert np.max(np.abs(q5[..., 2])) == 0.0 and np.max(np.abs(q5[..., 4])) == 0.0  # planar
    q_e = 1.5 * lw.ludwig_amplitude(6.0)
    ev = np.linalg.eigvalsh(Q)
    assert ev.min() >= -q_e / 3 - 1e-6 and ev.max() <= 2 * q_e / 3 + 1e-6
    far = Q[5, 5]  # far field along x, order q_e
    assert far[0, 0] == pytest.approx(2 * q_e / 3, rel=2e-2)
    cores = lw.core_positions(q5, 1.0)
    assert len(cores) == 2
    assert cores[0] == pytest.approx(-cores[1], abs=1e-12)  # the pair's mirror symmetry in x
    # the finest stored lattice (ell_c = 3) has the cores at +-3.54 at t = 10; the 60^2 lattice is
    # 3 % off there (lattice pinning at one site per ell_c)
    fine = read_run(DATA / "defect-annihilation-periodic").observables
    x_fine = float(np.interp(10.0, fine.t, fine.x_plus))
    assert cores[1] == pytest.approx(x_fine, rel=0.05)


def _stored_ladder(name: str) -> tuple:
    """The suite's spectral reference ladder at the runs' settings, as ``scripts/ludwig_runs.py
    --convert`` stored it (the figures; the rows' tables are not kept)."""
    return defect_reference.ladder_from_table(pd.read_csv(DATA / "reference" / f"{name}.csv"))


def _judge(scene, run, replay: bool):
    if not replay:
        return scene.judge(run)
    ladder = _stored_ladder(scene.name)
    real = defect_reference.reference_ladder

    def stored(problem, reference=defect_reference.REFERENCE, progress=None):
        assert problem.boundary == "periodic" and problem.backflow == scene.backflow
        assert problem.d0 == run.parameters["d0"] and problem.xi == run.parameters["xi"]
        if scene.backflow:
            assert problem.density == run.parameters["density"]
            assert problem.viscosity == run.parameters["viscosity"]
        return ladder

    defect_reference.reference_ladder = stored
    try:
        return scene.judge(run)
    finally:
        defect_reference.reference_ladder = real


def _check(scene, replay: bool):
    run = read_run(DATA / scene.name, scene_names=[s.name for s in SCENES])
    assert run.code["name"] == "Ludwig" and run.code["commit"] == lw.COMMIT
    assert run.parameters["boundary"] == "periodic"
    verdicts = _judge(scene, run, replay)
    failed = [(v.check, v.detail) for v in verdicts if not v.passed]
    assert not failed, failed
    assert any("spectral reference" in v.check for v in verdicts)
    lad = run.tables["ladder"]
    mesh = lad[lad.ladder == "mesh"].sort_values("cells_per_coherence")
    t_fine, t_coarse = mesh.annihilation_time.iloc[-1], mesh.annihilation_time.iloc[-2]
    tol = LATTICE_FACTOR * abs(t_fine / t_coarse - 1.0)
    ref = SPECTRAL_T_ANN[scene.name]
    assert abs(t_fine / ref - 1.0) <= tol, (t_fine, ref, tol)
    assert {"E", "dissipation"} <= set(run.observables.columns)
    return run


@pytest.mark.parametrize("scene", JUDGED, ids=lambda s: s.name)
def test_stored_results_are_judged_by_the_scene(scene):
    """The scene's verdicts, its spectral reference replayed from the stored ladder."""
    _check(scene, replay=True)


@pytest.mark.slow
@pytest.mark.parametrize("scene", JUDGED, ids=lambda s: s.name)
def test_stored_results_against_the_live_reference(scene):
    """The same with the reference run by the suite (minutes with flow); and the stored ladder is
    what the suite computes."""
    run = _check(scene, replay=False)
    live = defect_reference.ladder_table(scene._reference(scene.settings_of(run)))
    stored = pd.read_csv(DATA / "reference" / f"{scene.name}.csv")
    for k in FIGURES:
        assert np.allclose(live[k], stored[k], rtol=1e-9, atol=1e-12), k


def test_the_import_command(tmp_path, capsys):
    """``lcverify import ludwig RUN_DIR --out DIR`` on a folder holding one raw snapshot: one row,
    the code recorded; a folder without Ludwig's files is refused with exit 2."""
    import shutil

    from lcverify.cli import main

    folder = tmp_path / "qa_h1"
    shutil.copytree(RAW.parent, folder)
    assert main(["import", "ludwig", str(folder), "--out", str(tmp_path / "out")]) == 0
    run = read_run(tmp_path / "out")
    assert run.scene == "defect-annihilation-periodic" and run.code["name"] == "Ludwig"
    assert len(run.observables) == 1 and run.observables.t.iloc[0] == pytest.approx(10.0)
    assert main(["import", "ludwig", str(tmp_path / "none"), "--out", str(tmp_path / "out2")]) == 2
    assert "input" in capsys.readouterr().err
