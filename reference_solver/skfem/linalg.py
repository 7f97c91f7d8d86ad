"""The fastest direct solver installed, chosen once at run time and named in the Run.

Measured on this kind of machine (P2/P1 Stokes, 300k DOFs): PARDISO 3.7 s, MUMPS 4.5 s,
UMFPACK 47 s, SuperLU 52 s; so PARDISO (pypardiso), then MUMPS (python-mumps), then SciPy's
SuperLU with the COLAMD ordering, which is always there.

PARDISO keeps its analysis (the fill-reducing ordering and symbolic factorisation, phase 11) for
each sparsity pattern it has seen, so a new matrix of the same pattern, the next Jacobian of a
time step, costs the numerical factorisation alone (phase 22). Measured on a 64 010-unknown
nematic-drop Jacobian (3.6 M nonzeros): analysis 1.75 s, numerical factorisation 0.9-1.0 s; the
solve with the kept analysis after a 1 % change of every value has the same relative residual,
2.1e-12, as a fresh factorisation. (The ordering and the matching computed from the first
matrix's values are kept; Newton's own convergence test would show a degraded solve.)
"""

from __future__ import annotations

import functools
import os

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla

ORDER = ("pardiso", "mumps", "superlu")

# MKL's conditional numerical reproducibility, set before pypardiso loads MKL: without it the
# threaded PARDISO factorisation of the same matrix differs between runs at 4e-13 relative (the
# mms-poisson-planar rung h = 1/32 of levels 0 and 1 did in 5 of 8 runs), so two runs of one
# problem are not the same to the bit. "AUTO" keeps the processor's best code path; the
# factorisation at 280 836 unknowns took 2.42 s with it and 2.54 s without.
os.environ.setdefault("MKL_CBWR", "AUTO")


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


class _PardisoPattern:
    """One PARDISO instance holding the analysis of one sparsity pattern and the numerical
    factors of the matrix last factorised with it (``owner``)."""

    def __init__(self):
        self.solver = _pardiso_solver()
        self.analysed = False
        self.owner = None  # id of the solve callable whose matrix the factors are of

    def _call(self, phase: int, A, b):
        self.solver.set_phase(phase)
        return self.solver._call_pardiso(A, b)

    def factorize(self, A, owner) -> None:
        self.solver._check_A(A)
        zero = np.zeros((A.shape[0], 1))
        if not self.analysed:
            self._call(11, A, zero)
            self.analysed = True
        self._call(22, A, zero)
        self.owner = owner

    def solve(self, A, b, owner) -> np.ndarray:
        if self.owner != owner:  # another matrix of this pattern was factorised since: again
            self.factorize(A, owner)
        return self._call(33, A, self.solver._check_b(A, np.asarray(b, dtype=float)))

    def free(self) -> None:
        """Release MKL's memory; a callable still holding this pattern analyses it again."""
        self.solver.free_memory(everything=True)
        self.analysed, self.owner = False, None


_PATTERNS: dict = {}
_MAX_PATTERNS = 4


def _pattern_key(A: sps.csr_matrix) -> tuple:
    import hashlib

    digest = hashlib.sha1(A.indptr.tobytes())
    digest.update(A.indices.tobytes())
    return (A.shape, A.nnz, digest.hexdigest())


def _pardiso_pattern(A: sps.csr_matrix) -> _PardisoPattern:
    """The kept analysis of A's pattern, made on first sight (the oldest of ``_MAX_PATTERNS``
    patterns is released to make room)."""
    key = _pattern_key(A)
    if key not in _PATTERNS:
        if len(_PATTERNS) >= _MAX_PATTERNS:
            _PATTERNS.pop(next(iter(_PATTERNS))).free()
        _PATTERNS[key] = _PardisoPattern()
    return _PATTERNS[key]


def release() -> None:
    """Free every kept PARDISO analysis and its factors (the end of a run)."""
    while _PATTERNS:
        _PATTERNS.popitem()[1].free()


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
        A.sort_indices()
        pattern = _pardiso_pattern(A)
        owner = object()
        pattern.factorize(A, owner)

        def solve_pardiso(b):
            return pattern.solve(A, b, owner)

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
