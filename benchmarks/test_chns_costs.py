"""Cost of the CHNS building blocks at three sizes: assembly, factorisation, one Newton step.

Run: ``make benchmark`` (pytest-benchmark; not part of the default tests). The growth
exponents come from comparing the three sizes in one run. ``linalg`` keeps PARDISO's analysis
of a pattern, so after the warm-up round the factorisation benchmark times the numerical
factorisation alone (what a Newton iteration pays); `factorisation_growth.py` prints both.
"""

import numpy as np
import pytest
import skfem

from lcverify import model as m
from lcverify.model.terms import Terms
from reference_solver.skfem import linalg
from reference_solver.skfem.chns import CHNS, StepContext
from reference_solver.skfem.spaces import Spaces

SIZES = [8, 16, 32]
FACTOR_SIZES = [16, 32, 64, 128]  # 4.6e3 .. 2.8e5 DOFs: the growth exponent of the direct solve
C = m.preset("qiu2021-planar").coefficients().with_(eps=0.1, gamma=1e-3, rho_n=1.0, eta_n=1.0)


def _system(n):
    mesh = skfem.MeshTri.init_tensor(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1))
    S = Spaces(mesh, ("v", "p", "phi", "mu"))
    system = CHNS(S, C, "axisymmetric", Terms())
    rng = np.random.default_rng(1)
    system.ctx = StepContext(t=0.0, dt=0.1, a0=1.0, history={k: np.zeros(S.bases[k].N) for k in ("v", "phi")})
    x = 0.1 * rng.normal(size=S.N)
    return system, x


@pytest.mark.parametrize("n", SIZES)
def test_jacobian_assembly(benchmark, n):
    system, x = _system(n)
    benchmark.extra_info["dofs"] = system.S.N
    benchmark.pedantic(system.jacobian, args=(x,), rounds=3, warmup_rounds=1)


@pytest.mark.parametrize("n", SIZES)
def test_residual_assembly(benchmark, n):
    system, x = _system(n)
    benchmark.extra_info["dofs"] = system.S.N
    benchmark.pedantic(system.residual, args=(x,), rounds=3, warmup_rounds=1)


@pytest.mark.parametrize("n", FACTOR_SIZES)
def test_factorisation(benchmark, n):
    system, x = _system(n)
    J = system.jacobian(x).tocsr()
    free = np.arange(1, J.shape[0])  # one pressure DOF fixed
    A = J[free][:, free]
    benchmark.extra_info.update(dofs=system.S.N, solver=linalg.choose())
    benchmark.pedantic(linalg.factorize, args=(A,), rounds=3, warmup_rounds=1)
