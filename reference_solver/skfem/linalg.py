"""The fastest direct solver installed, chosen once at run time and named in the Run.

Measured on this kind of machine (P2/P1 Stokes, 300k DOFs): PARDISO 3.7 s, MUMPS 4.5 s,
UMFPACK 47 s, SuperLU 52 s; so PARDISO (pypardiso), then MUMPS (python-mumps), then SciPy's
SuperLU with the COLAMD ordering, which is always there.
"""

from __future__ import annotations

import functools
import os
import weakref

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla

ORDER = ("pardiso", "mumps", "superlu")


@functools.lru_cache
def available() -> tuple[str, ...]:
    found = []
    try:
        import pypardiso  # noqa: F401

        found.append("pardiso")
    except ImportError:
        pass
    try:
        import mumps  # noqa: F401

        found.append("mumps")
    except ImportError:
        pass
    found.append("superlu")
    return tuple(found)


def _pardiso_solver():
    """A new PyPardisoSolver. Its constructor looks for MKL's library (find_library, which
    forks, then a recursive glob of the environment: about 0.25 s); the path found the first
    time is handed to the later ones through the variable pypardiso reads."""
    import pypardiso

    solver = pypardiso.PyPardisoSolver()
    os.environ.setdefault("PYPARDISO_MKL_RT", solver.libmkl._name)
    return solver


def choose(preferred: str | None = None) -> str:
    """``preferred`` if installed, else the first of ORDER that is (env LCVERIFY_SOLVER too)."""
    preferred = preferred or os.environ.get("LCVERIFY_SOLVER")
    have = available()
    if preferred:
        if preferred not in ORDER:
            raise ValueError(f"linear solver {preferred!r}: must be one of {ORDER}")
        if preferred in have:
            return preferred
    return have[0]


def factorize(A: sps.spmatrix, name: str | None = None):
    """A solve callable b -> x for the sparse matrix A, reusable for several right-hand sides."""
    name = choose(name)
    A = sps.csr_matrix(A)
    if name == "pardiso":
        solver = _pardiso_solver()
        solver.factorize(A)

        def solve_pardiso(b):
            return solver.solve(A, np.asarray(b, dtype=float))

        # MKL keeps the factors until told otherwise: release them with the last reference
        weakref.finalize(solve_pardiso, solver.free_memory, True)
        return solve_pardiso
    if name == "mumps":
        import mumps

        ctx = mumps.Context()
        ctx.factor(sps.csc_matrix(A))
        return lambda b: ctx.solve(np.asarray(b, dtype=float))
    lu = spla.splu(sps.csc_matrix(A), permc_spec="COLAMD")
    return lu.solve


def solve(A, b, name: str | None = None) -> np.ndarray:
    return factorize(A, name)(b)
