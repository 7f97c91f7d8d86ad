"""Write (and optionally run) the Ludwig inputs of the +-1/2 pair, docs/peers_ludwig.md.

Each run folder gets Ludwig's ``input`` and a restart at step N_start: the pair's Q field
(``q-STEP.001-001``, binary, written here), the LB distributions at rest (f_i = w_i rho0,
``dist-STEP.001-001``), rho = rho0 and v = 0 (``rho-``, ``vel-``). Ludwig has no option to
read an initial Q from a file at step 0 (blue_phase_rt.c: blue_phase_rt_initial_conditions
knows only its built-in textures), but it restarts from its own files at N_start > 0
(ludwig.c: ludwig_rt), which is how the field enters.

    .venv/bin/python scripts/ludwig_runs.py --out /tmp/ludwig/runs            # write the inputs
    .venv/bin/python scripts/ludwig_runs.py --out /tmp/ludwig/runs --run \\
        --ludwig /tmp/ludwig/src/src/Ludwig.exe                                 # and run them
    .venv/bin/python scripts/ludwig_runs.py --out /tmp/ludwig/runs --convert tests/data/peers/ludwig

Lattice: the box [-30, 30) ell_c, site i at x = (i - N/2)/ell_c, so the cores (x = -5, +5 on
y = 0, the row j = N/2) sit on lattice sites, which get the mean Q of the two sides
(Q_xx = Q_yy = q_e/6, Q_xy = 0) as in the finite-element and spectral solvers; Q_xy is set to
zero on the mirror row y = 0 and on the row y = -L, where the free-space field jumps.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from lcverify.peers import ludwig as lw  # noqa: E402
from lcverify.scenes.nematic.defect_reference import crossing  # noqa: E402
from reference_solver.skfem.defects import director_angle  # noqa: E402

D0 = 10.0
#: the time step in scene units, Gamma |A| dt (dt = 1 lattice step)
DT = 0.01
#: snapshots every SNAP scene time units
SNAP = 0.1
#: the density rho' = rho0 Gamma^2 kappa (scene units) that fixes Gamma: 0.04 for the runs without
#: flow (where only Gamma |A| and Gamma kappa count), 0.09 with flow at every lattice (Ludwig's LB
#: at rho' = 0.04 and ell_c = 3 needs tau = 7.25 and diverges within 100 steps; rho' = 0.09 keeps
#: tau <= 3.5 at ell_c <= 3, docs/peers_ludwig.md)
DENSITY = {False: 0.04, True: 0.09}
#: the D2Q9 weights of Ludwig's lb_d2q9.h, in its velocity order
WEIGHTS = np.array([16, 1, 4, 1, 4, 4, 1, 4, 1]) / 36.0
#: name: (ell_c in lattice spacings, dt, hydrodynamics, t_end)
RUNS = {
    "qa_h1": (1, DT, False, 27.0),
    "qa_h2": (2, DT, False, 27.0),
    "qa_h3": (3, DT, False, 27.0),
    "qa_h4": (4, DT, False, 27.0),
    "qa_h2_dt": (2, DT / 2, False, 27.0),
    "bf_h1": (1, DT, True, 23.0),
    "bf_h2": (2, DT, True, 23.0),
    "bf_h3": (3, DT, True, 23.0),
    "bf_h2_dt": (2, DT / 2, True, 23.0),
}
METADATA = """{{
\t"coords":\t{{
\t\t"options":\t{{
\t\t\t"System size (total)":\t[{n}, {n}, 1],
\t\t\t"Periodic boundaries":\t[1, 1, 1],
\t\t\t"Left-end limit Lmin":\t[0.5, 0.5, 0.5]
\t\t}}
\t}},
\t"io_options":\t{{"Mode": "mpiio", "Record format": "binary", "Metadata version": 3}},
\t"io_element":\t{{"MPI_Datatype": "MPI_DOUBLE", "Size (bytes)": 8, "Count": {count},
\t\t"Endianness": "LITTLE_ENDIAN"}},
\t"io_subfile":\t{{"Number of files": 1, "File index": 0, "Topology": [1, 1, 1],
\t\t"Coordinate": [0, 0, 0], "Data ndims": 3, "File size (sites)": [{n}, {n}, 1],
\t\t"File offset (sites)": [0, 0, 0]}}
}}
"""


def parameters(ell_c: int, dt: float, hydro: bool) -> lw.LudwigParameters:
    return lw.LudwigParameters.from_scene(
        ell_c=ell_c, dt=dt, viscosity=1.0, density=DENSITY[hydro], xi=0.6, box=6 * D0, hydrodynamics=hydro
    )


def initial_q5(p: lw.LudwigParameters) -> np.ndarray:
    """(N, N, 1, 5) Ludwig components of q_e (n n - I/3) for the pair (module docstring)."""
    n = p.size[0]
    x = lw.site_x(n, p.ell_c)
    X, Y = np.meshgrid(x, x, indexing="ij")
    q = 1.5 * lw.ludwig_amplitude(p.gamma)
    th = director_angle(X, Y, D0)
    nx, ny = np.cos(th), np.sin(th)
    q5 = np.zeros((n, n, 1, 5))
    q5[:, :, 0, 0] = q * (nx * nx - 1.0 / 3.0)
    q5[:, :, 0, 1] = q * nx * ny
    q5[:, :, 0, 3] = q * (ny * ny - 1.0 / 3.0)
    q5[:, n // 2, 0, 1] = 0.0  # the mirror row y = 0 (the cores' Q_xx = Q_yy = q/6 follow)
    q5[:, 0, 0, 1] = 0.0  # the row y = -L, where the free-space Q_xy jumps
    return q5


def input_text(p: lw.LudwigParameters, n_start: int, n_cycles: int, every: int) -> str:
    n = p.size[0]
    lines = [
        "# +-1/2 disclination pair of the defect-annihilation scene (docs/peers_ludwig.md)",
        f"# ell_c = {p.ell_c:g} lattice spacings, dt = {p.dt:g} (1/(Gamma|A|)), box [-30, 30)^2 ell_c",
        f"N_start {n_start}",
        f"N_cycles {n_cycles}",
        f"size {n}_{n}_1",
        "grid 1_1_1",
        "periodicity 1_1_1",
        f"hydrodynamics {'yes' if p.hydrodynamics else 'no'}",
        f"viscosity {p.eta:.12g}",
        f"viscosity_bulk {p.eta:.12g}",
        "isothermal_fluctuations off",
        "free_energy lc_blue_phase",
        "fd_advection_scheme_order 3",
        "fd_gradient_calculation 2d_5pt_fluid",
        f"lc_a0 {p.a0:.12g}",
        f"lc_gamma {p.gamma:.12g}",
        "lc_q0 0.0",
        f"lc_kappa0 {p.kappa:.12g}",
        f"lc_kappa1 {p.kappa:.12g}",
        f"lc_xi {p.xi:.12g}",
        f"lc_Gamma {p.Gamma:.12g}",
        "lc_q_initialisation nematic",
        "lc_init_nematic 1.0_0.0_0.0",
        f"lc_q_init_amplitude {lw.ludwig_amplitude(p.gamma):.12g}",
        "default_io_format binary",
        f"q_io_freq {every}",
        f"freq_statistics {every * 10}",
        "config_at_end no",
    ]
    if p.hydrodynamics:
        lines += [f"vel_io_freq {every}"]
    return "\n".join(lines) + "\n"


def write_run(out: Path, name: str) -> Path:
    ell_c, dt, hydro, t_end = RUNS[name]
    p = parameters(ell_c, dt, hydro)
    every = int(round(SNAP / p.dt))
    n_start = every
    n_cycles = int(round(t_end / p.dt))
    d = out / name
    d.mkdir(parents=True, exist_ok=True)
    (d / "input").write_text(input_text(p, n_start, n_cycles, every), encoding="utf-8")
    n = p.size[0]
    step = f"{n_start:09d}"
    initial_q5(p).astype("<f8").tofile(d / f"q-{step}.001-001")
    np.tile(WEIGHTS * p.rho0, (n, n, 1, 1)).astype("<f8").tofile(d / f"dist-{step}.001-001")
    np.full((n, n, 1, 1), p.rho0).astype("<f8").tofile(d / f"rho-{step}.001-001")
    np.zeros((n, n, 1, 3)).astype("<f8").tofile(d / f"vel-{step}.001-001")
    for stub, count in (("q", 5), ("vel", 3)):
        meta = d / f"{stub}-metadata.001-001"
        if not meta.exists():  # Ludwig overwrites it with its own on its first output
            meta.write_text(METADATA.format(n=n, count=count), encoding="utf-8")
    return d


def run(d: Path, exe: str) -> float:
    start = time.perf_counter()
    with open(d / "log", "w") as log:
        subprocess.run(["nice", "-n", "10", exe], cwd=d, stdout=log, stderr=subprocess.STDOUT, check=True)
    wall = time.perf_counter() - start
    (d / "wall_seconds").write_text(f"{wall:.2f}\n")
    return wall


def convert(out: Path, dest: Path) -> None:
    """The results directories, the inputs, the raw snapshot of the reader's test, and the
    suite's spectral reference ladder at the runs' settings (``reference/SCENE.csv``)."""
    from lcverify.scenes import get
    from lcverify.scenes.nematic import defect_reference

    sets = {
        "defect-annihilation-periodic": (["qa_h2", "qa_h3", "qa_h4"], ["qa_h2_dt"]),
        "defect-annihilation-backflow-periodic": (["bf_h2", "bf_h3"], ["bf_h2_dt"]),
    }
    (dest / "inputs").mkdir(parents=True, exist_ok=True)
    (dest / "reference").mkdir(parents=True, exist_ok=True)
    for scene_name, (mesh, dt) in sets.items():
        run = lw.import_run([out / n for n in mesh], dest / scene_name, time_step=[out / n for n in dt])
        for n in mesh + dt:
            shutil.copy(out / n / "input", dest / "inputs" / f"{n}.input")
        if (dest / "reference" / f"{scene_name}.csv").exists():
            continue  # computed already (minutes with flow); delete the file to recompute
        scene = get(scene_name)
        settings = scene.settings_of(run)
        ladder = defect_reference.reference_ladder(scene._problem(settings, 1.0, 1e-3), scene.reference)
        table = defect_reference.ladder_table(ladder)
        table.to_csv(dest / "reference" / f"{scene_name}.csv", index=False)
    raw = dest / "raw"
    raw.mkdir(exist_ok=True)
    for name in ("q-000001010.001-001", "q-metadata.001-001", "input"):
        shutil.copy(out / "qa_h1" / name, raw / name)


def summary(label: str, t, d, t_ann, x_meet, v_plus, v_minus) -> dict:
    t, d = np.asarray(t, float), np.asarray(d, float)
    row = {"run": label, "t_ann": t_ann}
    row.update({f"t(d={lev:g})": crossing(t, d, lev) for lev in (8, 5, 3, 2)})
    row.update({"x_meet": x_meet, "v_plus": v_plus, "v_minus": v_minus, "v+/v-": v_plus / v_minus})
    return row


def compare(out: Path, n: int = 144) -> None:
    """Ludwig at each lattice against the spectral reference at the same parameters (markdown)."""
    import pandas as pd

    from lcverify.scenes.nematic.defect_annihilation import approach
    from reference_solver.spectral.defects import run_pair

    refs = {
        False: [("spectral N=144, dt=0.1", {"dt": 0.1})],
        True: [
            (f"spectral N=144, dt=0.05, rho={DENSITY[True]:g}", {"dt": 0.05, "density": DENSITY[True]}),
            ("spectral N=144, dt=0.1, rho=0", {"dt": 0.1, "density": 0.0}),
        ],
    }
    for hydro in (False, True):
        rows = []
        for name in sorted(RUNS):
            if RUNS[name][2] != hydro or not (out / name / "log").exists():
                continue
            r = lw.read_run(out / name, energies=False)
            tab = pd.DataFrame(r.rows)
            a = approach(tab, D0)
            label = f"Ludwig ell_c={r.params.ell_c:g}, dt={r.params.dt:g}, {r.wall_seconds:.0f} s"
            rows.append(summary(label, tab.t, tab.d, r.t_ann, r.x_meet, a["v_plus"], a["v_minus"]))
        for label, kw in refs[hydro]:
            res = run_pair(n, kw["dt"], backflow=hydro, density=kw.get("density", 0.0), xi=0.6, eta=1.0)
            rr = res["rows"]
            rows.append(
                summary(
                    f"{label}, {res['wall_seconds']:.0f} s",
                    [x["t"] for x in rr],
                    [x["d"] for x in rr],
                    res["t_ann"],
                    res["x_meet"],
                    res["v_plus"],
                    res["v_minus"],
                )
            )
        print(markdown(rows), flush=True)
        print()


def markdown(rows: list[dict]) -> str:
    cols = list(rows[0])
    fmt = [" | ".join(cols), " | ".join("---" for _ in cols)]
    for r in rows:
        fmt.append(" | ".join(v if isinstance(v, str) else f"{v:.5g}" for v in r.values()))
    return "\n".join(f"| {line} |" for line in fmt)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("/tmp/ludwig/runs"))
    ap.add_argument("--only", nargs="*", default=list(RUNS), choices=list(RUNS))
    ap.add_argument("--run", action="store_true", help="run Ludwig in each folder (serially)")
    ap.add_argument("--ludwig", default=os.environ.get("LUDWIG", "/tmp/ludwig/src/src/Ludwig.exe"))
    ap.add_argument("--convert", type=Path, help="write results directories here")
    ap.add_argument("--compare", action="store_true", help="tables against the spectral reference")
    args = ap.parse_args(argv)
    if args.compare:
        compare(args.out)
        return 0
    if args.convert:
        convert(args.out, args.convert)
        return 0
    for name in args.only:
        d = write_run(args.out, name)
        print(name, d, lw.LudwigParameters.from_input(d / "input").to_paper(), flush=True)
        if args.run:
            print(f"  {run(d, args.ludwig):.1f} s", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
