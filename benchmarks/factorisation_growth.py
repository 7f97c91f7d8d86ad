"""Growth of the direct solve with the number of unknowns, on the CHNS Jacobian (Taylor-Hood
P2/P1 + P2 Cahn-Hilliard, axisymmetric, the unit square with n x n cells).

For each n it prints the unknowns, the nonzeros, the first factorisation (PARDISO's analysis and
numerical factorisation) and a second one of the same pattern (numerical only: what a Newton
iteration pays since `linalg` keeps the analysis), and the least-squares exponent p of
time ~ N^p over the sizes run. Timings are this machine's at the time; reported, never asserted.

Usage: ``python benchmarks/factorisation_growth.py [n ...]`` (default 32 64 128 256: 7e4 to 1.1e6).
"""

from __future__ import annotations

import sys
import time

import numpy as np

sys.path.insert(0, __file__.rsplit("/", 1)[0])
from test_chns_costs import _system  # noqa: E402

from reference_solver.skfem import linalg  # noqa: E402


def measure(n: int) -> dict:
    system, x = _system(n)
    J = system.jacobian(x).tocsr()
    free = np.arange(1, J.shape[0])  # one pressure DOF fixed
    A = J[free][:, free].tocsr()
    linalg.release()
    t0 = time.perf_counter()
    solve = linalg.factorize(A)
    first = time.perf_counter() - t0
    B = A.copy()
    B.data = B.data * (1.0 + 1e-3 * np.cos(np.arange(B.nnz)))
    t0 = time.perf_counter()
    solve_b = linalg.factorize(B)
    second = time.perf_counter() - t0
    b = np.ones(A.shape[0])
    residual = np.linalg.norm(B @ solve_b(b) - b) / np.linalg.norm(b)
    del solve, solve_b
    linalg.release()
    return {
        "n": n,
        "unknowns": A.shape[0],
        "nonzeros": A.nnz,
        "first_s": first,
        "numeric_s": second,
        "residual": residual,
    }


def main(sizes):
    rows = []
    print(f"solver {linalg.choose()}")
    print(
        "| n | unknowns | nonzeros | analysis + factorisation s | factorisation, kept analysis s | residual |"
    )
    print("|---|---|---|---|---|---|")
    for n in sizes:
        r = measure(n)
        rows.append(r)
        print(
            f"| {n} | {r['unknowns']} | {r['nonzeros']} | {r['first_s']:.3f} | {r['numeric_s']:.3f} | "
            f"{r['residual']:.1e} |",
            flush=True,
        )
    if len(rows) > 1:
        N = np.log([r["unknowns"] for r in rows])
        for key in ("first_s", "numeric_s"):
            p = np.polyfit(N, np.log([r[key] for r in rows]), 1)[0]
            print(f"exponent of {key}: {p:.2f}")


if __name__ == "__main__":
    main([int(a) for a in sys.argv[1:]] or [32, 64, 128, 256])
