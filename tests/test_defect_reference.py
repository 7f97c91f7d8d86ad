"""The periodic defect pair against the spectral reference: the figures, the reference's protocol,
and planted errors in the backflow stress that the comparison must see."""

from __future__ import annotations

import contextlib
import dataclasses
import math

import numpy as np
import pandas as pd
import pytest

from lcverify import mutants
from lcverify.protocol import DefectProblem
from lcverify.runs import read_run
from lcverify.scenes import get
from lcverify.scenes.nematic import defect_reference as ref
from reference_solver.skfem import defects as fe
from reference_solver.spectral import defects as spectral

D0 = 4.0
#: the smallest pair the scene allows, 1 cell per ell_c: about 12 s for the finite-element run
SMALL = DefectProblem(
    d0=D0,
    domain_half=3 * D0,
    cells_per_coherence=1.0,
    backflow=True,
    t_end=20 * D0**2 / 8,
    dt_max=D0**2 / 200,
    boundary="periodic",
)


def test_figures_of_a_pair_with_known_motion():
    """x_plus = 5 - 0.3 t and x_minus = -5 + 0.2 t: d = 10 - 0.5 t, v+/v- = 1.5, t@s = (10 - 10 s) / 0.5."""
    t = np.linspace(0.0, 19.0, 400)
    table = pd.DataFrame({"t": t, "x_minus": -5 + 0.2 * t, "x_plus": 5 - 0.3 * t})
    table["d"] = table.x_plus - table.x_minus
    got = ref.pair_figures(table, 20.0, 1.0, 10.0)
    for s in ref.SEPARATIONS:
        # d^2 is interpolated linearly between rows: exact to the rows' spacing squared
        assert got[f"t@{s:g}"] == pytest.approx((10 - 10 * s) / 0.5, rel=1e-4)
    assert got["speed_ratio"] == pytest.approx(1.5, rel=1e-12)
    assert (got["t_ann"], got["x_meet"]) == (20.0, 1.0)
    assert math.isnan(ref.pair_figures(table[table.d > 6], 20.0, 1.0, 10.0)["t@0.3"])


def test_the_spectral_solver_answers_the_defect_protocol():
    table, cost = spectral.solve(dataclasses.replace(SMALL, backflow=False))
    assert list(table.columns) == ["t", "x_minus", "y_minus", "x_plus", "y_plus", "d", "E", "dissipation"]
    assert cost["nodes_per_side"] == 24 and cost["dt"] == pytest.approx(0.08)  # dt_max = d0^2/200
    assert 0 < cost["annihilation_time"] < SMALL.t_end and abs(cost["annihilation_place"]) < 1e-9
    assert np.all(np.diff(table.E) <= 0)
    with pytest.raises(ValueError, match="periodic box only"):
        spectral.solve(dataclasses.replace(SMALL, boundary="dirichlet"))
    with pytest.raises(ValueError, match="L = 3 d0"):
        spectral.solve(dataclasses.replace(SMALL, domain_half=20.0))


def test_inertial_step_follows_the_node_spacing():
    p = dataclasses.replace(SMALL, d0=10.0, domain_half=30.0, dt_max=0.5)
    assert spectral.step_for(p, 96) == pytest.approx(0.1)
    assert spectral.step_for(p, 192) == pytest.approx(0.025)
    assert spectral.step_for(dataclasses.replace(p, backflow=False), 192) == pytest.approx(0.1)
    assert spectral.modes_for(dataclasses.replace(p, cells_per_coherence=2.4)) == 144


JUDGED = ("t_ann", "speed_ratio")


def _judged(scene, problem, mutant=None):
    ctx = mutants.applied(mutant) if mutant else contextlib.nullcontext()
    with ctx:
        table, cost = fe.solve(problem)
    figures = ref.pair_figures(table, cost["annihilation_time"], cost["annihilation_place"], problem.d0)
    ladder = ref.reference_ladder(problem)
    # at d0 = 4 the reference's t@0.8 (the initial layer) is not converged to the scene's share
    # (2.6e-3 against 2e-3), the figures judged here are, by a factor 10 or more
    for name, error in ref.reference_error(ladder, JUDGED, problem.d0).items():
        assert error <= 0.1 * ref.TOLERANCES[name][0]
    verdicts = ref.verdicts(scene, figures, ladder, problem.d0, True)
    return {v.check.split(" against")[0]: v for v in verdicts}


def test_a_sign_error_in_the_backflow_stress_fails_the_comparison():
    """The distortion stress of eq. (21) with the wrong sign (``ericksen-stress-sign``): the
    unmutated pair meets the reference's t_ann and v+/v- (0.8 % and 0.3 % off at this coarse
    mesh, tolerances 1 % and 2 %), the mutated one misses both (3.4 % and 5.4 % off)."""
    scene = get("defect-annihilation-backflow-periodic")
    same = _judged(scene, SMALL)
    assert same["annihilation time"].passed and same["v_plus / v_minus"].passed
    planted = _judged(scene, SMALL, "ericksen-stress-sign")
    assert not planted["annihilation time"].passed
    assert not planted["v_plus / v_minus"].passed


@pytest.mark.slow
def test_a_doubled_distortion_stress_fails_the_comparison():
    """2 L1 in the distortion stress only (``ericksen-L1-doubled-in-stress``), which the energy
    law of the backflow scene does not see: v+/v- is 3.2 % off the reference (tolerance 2 %)."""
    scene = get("defect-annihilation-backflow-periodic")
    planted = _judged(scene, SMALL, "ericksen-L1-doubled-in-stress")
    assert not planted["v_plus / v_minus"].passed


def test_the_reference_is_run_by_the_suite_not_read_from_the_results(tmp_path, capsys):
    """The spectral solver judged as the scene's solver (on 24^2 and 48^2 nodes, too coarse for
    its energy budget: those checks fail, exit 1); a forged tables/reference.csv in its results
    changes no verdict (the reference is recomputed at check time)."""
    from lcverify.cli import main

    out = tmp_path / "run"
    args = ["--set", f"d0={D0:g}", "--set", "solver=reference_solver.spectral.defects:solve"]
    code = main(["check", "defect-annihilation-periodic", *args, "--out", str(out)])
    first = capsys.readouterr().out
    run = read_run(out)
    forged = run.tables["reference"].copy()
    forged[["t_ann", "t@0.8", "t@0.5", "t@0.3"]] *= 1.5
    run.tables["reference"] = forged
    run.write(out)
    assert main(["check", "defect-annihilation-periodic", "--from", str(out)]) == code
    again = capsys.readouterr().out
    against = [line for line in first.splitlines() if "spectral reference" in line]
    assert len(against) == 5 and all(line in again for line in against)
