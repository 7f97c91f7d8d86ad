"""What exact resuming costs: a planar retraction run without checkpoints, and with a checkpoint
every 10 accepted steps (each dropping the kept PARDISO analysis and the factorised Jacobian, so
that a resumed run reproduces the uninterrupted one bit for bit; docs/results_format.md).

Run: ``pytest benchmarks/test_checkpoint_cost.py --benchmark-only -o addopts=""``; the ratio of
the two rows of one run is the figure (benchmarks/README.md).
"""

import pytest

from lcverify.protocol import RetractionProblem
from reference_solver.skfem.drop import solve_retraction

#: a planar retraction like the scene's level 0 (cahn 0.04 with its mobility 4e-5 (0.04/0.02)^2,
#: lambda = 1, D0 = 0.05, rtol 2.5e-4), to t = 2 only, on one cell per eps
PROBLEM = RetractionProblem("planar", 0.05, 1.0, 0.04, 1.6e-4, 0.0, 2.0, (), 10.0, 1.0, rtol=2.5e-4)


@pytest.mark.parametrize("every", [None, 10], ids=["no checkpoints", "checkpoint every 10 steps"])
def test_checkpoint_cost(benchmark, tmp_path, every):
    def run():
        path = None if every is None else str(tmp_path / "ckpt.npz")
        table, cost = solve_retraction(PROBLEM, checkpoint=path, checkpoint_every=every or 10)
        for f in tmp_path.glob("ckpt*.npz"):
            f.unlink()  # every round from the start
        return cost

    cost = benchmark.pedantic(run, rounds=2, iterations=1)
    benchmark.extra_info.update(steps=cost["steps"], factorizations=cost.get("factorizations"))
