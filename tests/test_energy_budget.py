"""Energy laws: the discrete energy falls and the budget closes; a broken coupling is caught."""

from __future__ import annotations

import numpy as np
import pytest

from lcverify.protocol import EnergyProblem
from lcverify.scenes.energy_decay import coefficients
from reference_solver.skfem import energy


def _late_residual(subsystem, dt, cells=4):
    table, _ = energy.solve(EnergyProblem(subsystem, coefficients(subsystem), cells, dt, 0.1))
    late = table[table.t > 0.05 + 1e-12]
    return float(np.abs(late.residual).max() / late.D.max()), float(np.diff(table.F.values).max())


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
