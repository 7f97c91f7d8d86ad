"""Energy laws: the discrete energy falls and the budget closes; a broken coupling is caught."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from lcverify import energy_budget as budget
from lcverify.protocol import EnergyProblem
from lcverify.scenes.energy.energy_decay import coefficients
from reference_solver.skfem import energy


def _late_residual(subsystem, dt, cells=4):
    table, _ = energy.solve(EnergyProblem(subsystem, coefficients(subsystem), cells, dt, 0.1))
    late = table[table.t > 0.05 + 1e-12]
    return float(np.abs(late.residual).max() / late.dissipation.max()), float(np.diff(table.E.values).max())


@pytest.mark.parametrize("subsystem", ["ch", "q"])
def test_budget_closes_at_first_order(subsystem):
    (r1, up1), (r2, up2) = _late_residual(subsystem, 0.01), _late_residual(subsystem, 0.005)
    assert up1 < 0 and up2 < 0
    assert np.log2(r1 / r2) > 0.85


def test_a_coupling_without_its_adjoint_breaks_the_budget(monkeypatch):
    """Q with flow, the nematic stress kept and the co-rotation dropped: the order and the
    flow exchange energy one way only, and the residual no longer falls with dt."""
    monkeypatch.setitem(
        energy.SUBSYSTEMS, "q-flow", (("flow", "nematic"), ("advect_Q", "nematic_stress", "inertia"))
    )
    r1, _ = _late_residual("q-flow", 0.01)
    r2, _ = _late_residual("q-flow", 0.005)
    assert r2 > 0.8 * r1, (r1, r2)


def test_unknown_subsystem_is_refused():
    with pytest.raises(ValueError, match="subsystem"):
        energy.solve(EnergyProblem("nope", coefficients("ch")))


# --- the budget of a run's observables (lcverify.energy_budget) ---------------------------------
def _decaying(n):
    """E = exp(-t), dissipation = exp(-t): dE/dt + D = 0 exactly."""
    t = np.linspace(0.0, 1.0, n + 1)
    return pd.DataFrame({"t": t, "E": np.exp(-t), "dissipation": np.exp(-t)})


def test_budget_residual_is_second_order_after_the_first_step():
    coarse, fine = (budget.relative_residual(_decaying(n), 0.2) for n in (20, 40))
    assert coarse < 1e-3
    assert np.log2(coarse / fine) == pytest.approx(2.0, abs=0.05)


def test_budget_sees_a_missing_dissipation_and_a_rise():
    table = _decaying(20)
    table["dissipation"] *= 0.5  # half of the dissipation unaccounted for
    assert budget.relative_residual(table, 0.2) == pytest.approx(1.0, rel=0.03)
    assert budget.energy_increase(table) < 0
    table.loc[10, "E"] += 0.1
    assert budget.energy_increase(table) > 0


def test_budget_refuses_tables_it_cannot_judge():
    with pytest.raises(ValueError, match="dissipation"):
        budget.budget_residual(pd.DataFrame({"t": [0.0, 1.0], "E": [1.0, 0.5]}))
    with pytest.raises(ValueError, match="increasing"):
        budget.budget_residual(pd.DataFrame({"t": [0.0, 0.0], "E": [1.0, 0.5], "dissipation": [1, 1]}))


def test_results_without_the_energy_columns_fail_both_checks_naming_them():
    from lcverify.scenes import get

    scene = get("defect-annihilation")
    table = pd.DataFrame({"t": [0.0, 1.0], "d": [10.0, 9.0]})
    verdicts = budget.budget_verdicts(scene, table, 0.0, "law")
    assert [v.check for v in verdicts] == list(budget.ENERGY_CHECKS)
    assert not any(v.passed for v in verdicts)
    assert all("E, dissipation" in v.detail for v in verdicts)


# --- the energy law in the reference solver's runs ----------------------------------------------
def _retraction_residual(rtol=1e-3):
    from lcverify.protocol import RetractionProblem
    from reference_solver.skfem.drop import solve_retraction

    p = RetractionProblem("planar", 0.1, 1.0, 0.08, 0.08**2, 0.0, 1.0, (), 4.0, 1.5, rtol)
    table, _ = solve_retraction(p)
    return budget.relative_residual(table, 0.2), budget.energy_increase(table)


def test_retraction_closes_its_budget_and_the_unbalanced_korteweg_force_breaks_it(monkeypatch):
    """CHNS drop: E = F_m + F_kin falls and dE/dt + D closes to the time error; with the advection
    of phi switched off, the capillary force mu grad phi does work that nothing pays for."""
    closed, rise = _retraction_residual()
    assert closed < budget.BUDGET_TOL and rise < 0
    from lcverify.model.terms import Terms
    from reference_solver.skfem import drop

    only = Terms.only
    monkeypatch.setattr(
        drop.Terms, "only", staticmethod(lambda *on: only(*(t for t in on if t != "advect_phi")))
    )
    broken, _ = _retraction_residual()
    assert broken > 5 * budget.BUDGET_TOL, (closed, broken)


def test_defect_pair_with_flow_closes_its_budget_only_with_h_in_the_test_space_of_q(monkeypatch):
    """Backflow pair, Dirichlet Q on the walls: with H zero there (full_model.H_WITH_Q) the budget
    closes; with H left free there, about a tenth of the dissipation goes unaccounted."""
    from lcverify.protocol import DefectProblem
    from reference_solver.skfem import defects

    p = DefectProblem(d0=6.0, domain_half=12.0, cells_per_coherence=1.0, dt_max=0.2, t_end=2.0, backflow=True)
    table, _ = defects.solve(p)
    closed = budget.relative_residual(table, 1.0)
    monkeypatch.setattr(defects, "H_WITH_Q", ())
    table, _ = defects.solve(p)
    leaky = budget.relative_residual(table, 1.0)
    assert closed < budget.BUDGET_TOL < leaky, (closed, leaky)


def _full_budget(dt, mutant=None):
    """Plain and corrected (P subtracted) late residuals of the full model on a 3 x 3 mesh."""
    import contextlib

    from lcverify import mutants

    c = coefficients("q-flow").with_(gamma=0.05)
    with mutants.applied(mutant) if mutant else contextlib.nullcontext():
        table, _ = energy.solve(EnergyProblem("full", c, 3, dt, 0.02))
    late = table[table.t > 0.01 + 1e-12]
    d = late.dissipation.max()
    return np.abs(late.residual).max() / d, np.abs(late.residual - late.missing_power).max() / d


def test_the_missing_power_of_eq_10_closes_the_full_budget():
    """dE/dt + D does not fall with dt (eq. 10 leaves mu_nem out of mu); dE/dt + D - P does, at
    first order; with the anchoring field's sign flipped, the dynamics no longer descend F_a
    and the corrected residual stays O(1)."""
    (plain1, corr1), (plain2, corr2) = _full_budget(0.004), _full_budget(0.002)
    assert plain2 > 0.8 * plain1 and plain2 > 1.0
    assert np.log2(corr1 / corr2) > 0.85
    _, wrong = _full_budget(0.002, "anchoring-field-sign")
    assert wrong > 3 * corr2


def test_the_full_budget_verdict_judges_every_gamma():
    from lcverify import scenes

    scene = scenes.get("energy-budget-full")
    rows = [
        {"gamma": g, "dt": dt, "late_residual_less_P": r}
        for g, pair in ((0.05, (0.2, 0.1)), (0.0125, (0.1, 0.05)))
        for dt, r in zip((0.005, 0.0025), pair)
    ]
    assert scene._closure_verdict(pd.DataFrame(rows)).passed
    rows[-1]["late_residual_less_P"] = 0.09  # one gamma stalls: a floor that dt does not remove
    assert not scene._closure_verdict(pd.DataFrame(rows)).passed
