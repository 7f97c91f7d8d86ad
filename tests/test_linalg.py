"""The direct solvers: every installed one solves, and PARDISO's kept analysis gives the same
solutions as fresh factorisations, whichever matrix of a pattern was factorised last."""

import numpy as np
import pytest
import scipy.sparse as sps

from reference_solver.skfem import linalg


def _matrix(n=200, seed=0, shift=4.0):
    rng = np.random.default_rng(seed)
    A = sps.random(n, n, density=0.03, random_state=rng, format="csr") + shift * sps.eye(n)
    return sps.csr_matrix(A)


@pytest.mark.parametrize("name", linalg.available())
def test_each_installed_solver_solves(name):
    A, b = _matrix(), np.arange(200.0)
    x = linalg.factorize(A, name)(b)
    assert np.linalg.norm(A @ x - b) <= 1e-10 * np.linalg.norm(b)


@pytest.mark.skipif("pardiso" not in linalg.available(), reason="pypardiso is not installed")
def test_pardiso_kept_analysis_serves_two_live_matrices_of_one_pattern():
    A = _matrix()
    B = A.copy()
    B.data = B.data * 1.5 + 0.1  # same pattern, other values
    b = np.ones(A.shape[0])
    solve_a = linalg.factorize(A, "pardiso")
    solve_b = linalg.factorize(B, "pardiso")  # refactorises the shared instance
    xa, xb = solve_a(b), solve_b(b)  # solve_a must notice and factorise A again
    assert np.linalg.norm(A @ xa - b) <= 1e-10 * np.linalg.norm(b)
    assert np.linalg.norm(B @ xb - b) <= 1e-10 * np.linalg.norm(b)
    assert len(linalg._PATTERNS) >= 1
    linalg.release()
    assert not linalg._PATTERNS
    x = solve_b(b)  # a callable outliving the release analyses its pattern again
    assert np.linalg.norm(B @ x - b) <= 1e-10 * np.linalg.norm(b)
