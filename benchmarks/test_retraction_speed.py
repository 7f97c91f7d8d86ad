"""Wall seconds against accuracy of the axisymmetric drop retraction (pytest-benchmark).

Targets (reported in ``extra_info``, timings never asserted):

* tau within 3 % of Rallison's in at most 60 s wall: one run at the scene's defaults (cahn 0.04,
  gamma_0 = 4e-5, L = 8, the prolate and the oblate drop side by side, judged on their mean
  rate), and one of the prolate drop alone at cahn 0.04 with the planar preset's gamma_0
  (``mobility_factor`` 1), where the Cahn-Hilliard diffusion cancels most of the width error
  (docs/retraction_theory.md);
* the three-rung ladder cahn 0.08, 0.04, 0.02 (the report's settings): the Richardson
  extrapolation of the rate within 1 % in at most 10 minutes.

The accuracy is asserted through the scene's own checks (the tolerances the scene judges with).
Run: ``pytest benchmarks/test_retraction_speed.py --benchmark-only -o addopts=""`` (about 9
minutes); ``python benchmarks/retraction_speed.py`` prints the same rows with the wall-time
breakdown.
"""

import pytest
from retraction_speed import measure  # benchmarks/ is on sys.path (pytest prepends it)

CASES = {
    "single-rung": ({}, 60.0, "decay time of D against small-deformation theory"),
    "single-rung-cahn0.04-planar-mobility": (
        {"cahn": "0.04", "mobility_factor": "1", "shapes": "prolate"},
        60.0,
        "decay time of D against small-deformation theory",
    ),
    "richardson-3-rungs": (
        {"cahn": "0.02", "rungs": "3"},
        600.0,
        "decay time extrapolated to cahn -> 0 against theory",
    ),
}


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(CASES))
def test_axisymmetric_retraction_speed_against_accuracy(benchmark, case):
    overrides, wall_target, judged = CASES[case]
    result = benchmark.pedantic(measure, args=("axi", overrides), kwargs={"profile": False}, rounds=1)
    verdict = next(v for v in result["verdicts"] if v["check"] == judged)
    benchmark.extra_info.update(
        rows=result["rows"],
        wall_seconds=result["wall_seconds"],
        wall_target_seconds=wall_target,
        within_wall_target=result["wall_seconds"] <= wall_target,
        load_average=result["load_average_1min_at_start"],
        judged=judged,
        relative_error=verdict["value"] / verdict["reference"] - 1.0,
        tolerance=verdict["tolerance"],
    )
    assert all(v["passed"] for v in result["verdicts"]), result["verdicts"]
