"""Saturn ring on both implementations, on the same mesh, in one run: wall time, Newton
iterations and the result, with dolfinx's form compilation on a cold cache and on a warm one,
and dolfinx under mpirun -n 1 and -n 2.

    .venv/bin/python benchmarks/backends.py [a/ell_c] [cells per ell_c]

Needs .venv (scikit-fem with PARDISO) and .venv-dolfinx (`make dolfinx`). Each case runs in
its own process; the table gives the ratios to the scikit-fem run.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = """
import sys, time
t0 = time.perf_counter()
from lcverify.protocol import SaturnProblem
from reference_solver.{backend}.saturn import solve
a, cpc = float(sys.argv[1]), float(sys.argv[2])
r = solve(SaturnProblem(a, cells_per_coherence=cpc, theta_cells_per_coherence=cpc / 2))
try:
    from mpi4py import MPI
    rank = MPI.COMM_WORLD.rank
except ImportError:
    rank = 0
if rank == 0:
    print(f"RESULT {{r.r_ring:.7f}} {{r.F:.7f}} {{r.dofs}} {{r.steps}} {{r.newton_iterations}}"
          f" {{r.wall_seconds:.2f}} {{time.perf_counter() - t0:.2f}}")
"""


def run(python, backend, args, mpi=0, cache=None):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    if cache:
        env["XDG_CACHE_HOME"] = cache
    if mpi:
        env["OMP_NUM_THREADS"] = "1"
    with tempfile.NamedTemporaryFile("w", suffix=".py", delete=False) as f:
        f.write(SCRIPT.format(backend=backend))
    cmd = [python, f.name, *args]
    if mpi:
        cmd = ["mpirun", "-n", str(mpi), "--oversubscribe", *cmd]
    start = time.perf_counter()
    out = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=ROOT, check=True)
    total = time.perf_counter() - start
    line = next(ln for ln in out.stdout.splitlines() if ln.startswith("RESULT "))
    r_ring, F, dofs, steps, its, solve_s, _ = line.split()[1:]
    return {
        "r_ring": float(r_ring),
        "F": float(F),
        "dofs": int(dofs),
        "steps": int(steps),
        "newton": int(its),
        "solve_s": float(solve_s),
        "process_s": total,
    }


def main(argv):
    args = argv[1:3] if len(argv) >= 3 else ["10", "2"]
    cold = tempfile.mkdtemp(prefix="ffcx-cold-")
    rows = {
        "skfem (PARDISO)": run(str(ROOT / ".venv/bin/python"), "skfem", args),
        "dolfinx, cold form cache": run(str(ROOT / ".venv-dolfinx/bin/python"), "dolfinx", args, cache=cold),
        "dolfinx, warm cache": run(str(ROOT / ".venv-dolfinx/bin/python"), "dolfinx", args, cache=cold),
        "dolfinx, mpirun -n 2": run(
            str(ROOT / ".venv-dolfinx/bin/python"), "dolfinx", args, mpi=2, cache=cold
        ),
    }
    base = rows["skfem (PARDISO)"]["process_s"]
    print(f"Saturn ring a/ell_c = {args[0]}, {args[1]} cells per ell_c")
    print("| run | r_ring | F | DOFs | steps | Newton | solve s | process s | / skfem |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, r in rows.items():
        print(
            f"| {name} | {r['r_ring']:.7f} | {r['F']:.7f} | {r['dofs']} | {r['steps']} | {r['newton']} | "
            f"{r['solve_s']:.1f} | {r['process_s']:.1f} | {r['process_s'] / base:.2f} |"
        )


if __name__ == "__main__":
    main(sys.argv)
