"""Both implementations on the same mesh, in one run: wall time, Newton iterations and the
result, with dolfinx's form compilation on a cold cache and on a warm one, and dolfinx under
mpirun -n 1 and -n 2.

    .venv/bin/python benchmarks/backends.py saturn [a/ell_c] [cells per ell_c]
    .venv/bin/python benchmarks/backends.py chns [cells per side ...]
    .venv/bin/python benchmarks/backends.py q [cells per side ...]
    .venv/bin/python benchmarks/backends.py retraction-axi|retraction-planar [cahn ...]
    .venv/bin/python benchmarks/backends.py defects [d0 ...]

``saturn``: the Saturn ring (default a/ell_c 10, 2 cells per ell_c). ``chns``: one BDF1 step of
the all-terms Cahn-Hilliard-Navier-Stokes MMS problem of mms-chns-axi (default 16 32 64 cells
per side), with its v L2 error; ``q``: the same for mms-q-axi (Q alone, phi and v prescribed),
with its Q L2 error; ``retraction-axi``, ``retraction-planar``: the whole scene at its default
settings and the given cahn (default 0.04), with the error of tau it leaves, and ``defects``
the defect-annihilation scene at the given d0 (default 6), with its annihilation time: the
time to reach the scene's accuracy, and how many of its checks passed; and the seconds per
Newton iteration (scikit-fem keeps its factorised Jacobian across iterations, dolfinx
refactorises at each).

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
HEADER = """
import sys, time
t0 = time.perf_counter()
try:
    from mpi4py import MPI
    rank = MPI.COMM_WORLD.rank
except ImportError:
    rank = 0
"""
SCRIPTS = {
    "saturn": HEADER
    + """
from lcverify.protocol import SaturnProblem
from reference_solver.{solver} import solve
a, cpc = float(sys.argv[1]), float(sys.argv[2])
r = solve(SaturnProblem(a, cells_per_coherence=cpc, theta_cells_per_coherence=cpc / 2))
if rank == 0:
    print(f"RESULT r_ring={{r.r_ring:.7f}} F={{r.F:.7f}} dofs={{r.dofs}} steps={{r.steps}}"
          f" newton={{r.newton_iterations}} solve_s={{r.wall_seconds:.2f}}")
""",
}
MMS = """
from lcverify.scenes import get
from reference_solver.{solver} import solve
s = get("{scene}")
r = solve(s._problem(s.space_solution, "all", int(sys.argv[1]), "BDF1", 0.5, 0.5))
if rank == 0:
    print(f"RESULT {field}_L2={{r.errors[('{field}', 'L2')]:.6e}} dofs={{r.dofs}}"
          f" newton={{r.newton_iterations}} solve_s={{r.wall_seconds:.2f}}")
"""
#: a whole scene at one setting: the time to reach its accuracy, with what it judged
SCENE = """
from lcverify import scenes
s = scenes.get("{scene}")
over = {{"{knob}": sys.argv[1], "solver": "reference_solver.{solver}"}}
if "processes" in s.settings:  # the axisymmetric drops one after the other: MPI ranks spawn nothing
    over["processes"] = "1"
run = s.run(0, s.resolve(over))
passed = sum(v.passed for v in s.checks(run))
if "tau_theory" in run.parameters:  # a retraction: the error of tau (the pair's, axisymmetric)
    tau = run.parameters["tau_theory"]
    headline = f"tau_error={{s.judged_decay_time(run) / tau - 1:.5f}}"
else:  # a defect pair: the annihilation time on the finest mesh
    ladder = run.tables["ladder"]
    headline = f"t_annihilation={{ladder[ladder.ladder == 'mesh'].annihilation_time.iloc[-1]:.6f}}"
if rank == 0:
    print(f"RESULT {{headline}} checks_passed={{passed}} dofs={{run.cost.dofs}} steps={{run.cost.steps}}"
          f" newton={{run.cost.newton_iterations}} solve_s={{run.cost.wall_seconds:.2f}}")
"""
for _geometry in ("axi", "planar"):
    _scene = SCENE.replace("{scene}", f"newtonian-retraction-{_geometry}")
    SCRIPTS[f"retraction-{_geometry}"] = HEADER + _scene.replace("{knob}", "cahn")
SCRIPTS["defects"] = HEADER + SCENE.replace("{scene}", "defect-annihilation").replace("{knob}", "d0")
SCRIPTS["chns"] = HEADER + MMS.replace("{scene}", "mms-chns-axi").replace("{field}", "v")
SCRIPTS["q"] = HEADER + MMS.replace("{scene}", "mms-q-axi").replace("{field}", "Q")
#: the scikit-fem and the dolfinx module of each case
SOLVERS = {
    "saturn": ("skfem.saturn", "dolfinx.saturn"),
    "chns": ("skfem.mms_full", "dolfinx.chns"),
    "q": ("skfem.mms_full", "dolfinx.nematic"),
    "retraction-axi": ("skfem.drop:solve_retraction", "dolfinx.retraction:solve_retraction"),
    "retraction-planar": ("skfem.drop:solve_retraction", "dolfinx.retraction:solve_retraction"),
    "defects": ("skfem.defects:solve", "dolfinx.defects:solve"),
}


def run(case, backend, args, mpi=0, cache=None) -> dict:
    python = str(ROOT / (".venv" if backend == "skfem" else ".venv-dolfinx") / "bin/python")
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    if cache:
        env["XDG_CACHE_HOME"] = cache
    if mpi:
        env["OMP_NUM_THREADS"] = "1"
    with tempfile.NamedTemporaryFile("w", suffix=".py", delete=False) as f:
        solver = SOLVERS[case][0 if backend == "skfem" else 1]
        f.write(SCRIPTS[case].format(backend=backend, solver=solver))
    cmd = [python, f.name, *args]
    if mpi:
        cmd = ["mpirun", "-n", str(mpi), "--oversubscribe", *cmd]
    start = time.perf_counter()
    out = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=ROOT, check=True)
    total = time.perf_counter() - start
    line = next(ln for ln in out.stdout.splitlines() if ln.startswith("RESULT "))
    row = {k: float(v) for k, v in (kv.split("=") for kv in line.split()[1:])}
    return {**row, "process_s": total}


def compare(case, args) -> dict:
    cold = tempfile.mkdtemp(prefix="ffcx-cold-")
    return {
        "skfem (PARDISO)": run(case, "skfem", args),
        "dolfinx, cold form cache": run(case, "dolfinx", args, cache=cold),
        "dolfinx, warm cache": run(case, "dolfinx", args, cache=cold),
        "dolfinx, mpirun -n 2": run(case, "dolfinx", args, mpi=2, cache=cold),
    }


def table(title, rows) -> None:
    base = rows["skfem (PARDISO)"]["process_s"]
    keys = [k for k in next(iter(rows.values())) if k != "process_s"]
    print(title)
    print("| run | " + " | ".join(keys) + " | s per Newton | process s | / skfem |")
    print("|---|" + "---|" * (len(keys) + 3))
    for name, r in rows.items():
        per = r["solve_s"] / r["newton"] if r.get("newton") else float("nan")
        cells = " | ".join(f"{r[k]:.7g}" for k in keys)
        print(f"| {name} | {cells} | {per:.3g} | {r['process_s']:.1f} | {r['process_s'] / base:.2f} |")


def main(argv) -> None:
    case = argv[1] if len(argv) > 1 and argv[1] in SCRIPTS else "saturn"
    rest = argv[2:] if len(argv) > 1 and argv[1] in SCRIPTS else argv[1:]
    if case == "saturn":
        args = rest[:2] if len(rest) >= 2 else ["10", "2"]
        table(f"Saturn ring a/ell_c = {args[0]}, {args[1]} cells per ell_c", compare(case, args))
        return
    if case.startswith("retraction") or case == "defects":
        knob, default = ("d0", "6") if case == "defects" else ("cahn", "0.04")
        for value in rest or [default]:
            table(f"{case}, the scene at {knob} {value} (otherwise its defaults)", compare(case, [value]))
        return
    what = {"chns": "CHNS MMS (mms-chns-axi", "q": "Q MMS (mms-q-axi"}[case]
    for n in rest or ["16", "32", "64"]:
        table(f"{what}, all terms, one BDF1 step), {n} x {n} cells", compare(case, [n]))


if __name__ == "__main__":
    main(sys.argv)
