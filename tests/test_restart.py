"""A run killed mid-way and restarted from its checkpoint ends where an uninterrupted one does."""

import numpy as np
import pytest

from lcverify.protocol import RetractionProblem
from reference_solver.skfem import stepper
from reference_solver.skfem.drop import solve_retraction

PROBLEM = RetractionProblem("planar", 0.05, 1.0, 0.2, 1e-2, 0.0, 0.6, (), 2.5, 1.0)


class Killed(RuntimeError):
    pass


def test_restart_from_checkpoint_reproduces_the_uninterrupted_run(tmp_path, monkeypatch):
    full, _ = solve_retraction(PROBLEM, checkpoint=str(tmp_path / "whole.npz"), checkpoint_every=3)
    plain, _ = solve_retraction(PROBLEM)
    ckpt = str(tmp_path / "ckpt.npz")
    real_save = stepper.save_checkpoint
    calls = {"n": 0}

    def save_then_die(*args, **kwargs):
        real_save(*args, **kwargs)
        calls["n"] += 1
        raise Killed("simulated kill after the first checkpoint")

    monkeypatch.setattr(stepper, "save_checkpoint", save_then_die)
    with pytest.raises(Killed):
        solve_retraction(PROBLEM, checkpoint=ckpt, checkpoint_every=3)
    monkeypatch.setattr(stepper, "save_checkpoint", real_save)
    resumed, cost = solve_retraction(PROBLEM, checkpoint=ckpt, checkpoint_every=3)
    assert calls["n"] == 1
    assert cost["resumed"] and cost["wall_seconds"] > 0
    assert len(resumed) == len(full)
    assert list(resumed.columns) == list(full.columns)  # the energy budget included
    # bit for bit: a run that checkpoints drops its Jacobian and PARDISO analysis at each
    # checkpoint, as a resumed run starts without them
    assert np.array_equal(resumed.to_numpy(), full.to_numpy())
    # a run without checkpoints keeps them, so it differs from one with at round-off only
    assert np.allclose(plain.to_numpy(), full.to_numpy(), rtol=1e-10, atol=1e-12)
