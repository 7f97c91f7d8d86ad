"""Verification tables of the pseudo-spectral Q-tensor solver (reference_solver.spectral),
written into docs/spectral_solver.md.

    OMP_NUM_THREADS=1 python scripts/spectral_verification.py [--out docs/spectral_solver.md]
        [--fe DIR] [--fe-backflow DIR] [--quick]

The document's prose is kept; the blocks between ``<!-- spectral:KEY -->`` and
``<!-- /spectral:KEY -->`` are replaced by the measured tables: mode convergence and dt
convergence on the manufactured solution (Q alone and with backflow), the energy law, the
uniform-shear ODE against lcverify.theory.shear, and the +-1/2 defect pair (d0 = 10) with its
convergence in modes and dt, with and without backflow.
``--fe DIR`` / ``--fe-backflow DIR``: results directories of
``lcverify check defect-annihilation[-backflow] --level 0 --set boundary=periodic --out DIR``,
compared with the spectral pair at equal separations. ``--quick``: short ladders (a smoke run).
"""

from __future__ import annotations

import argparse
import csv
import math
import platform
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import simpson

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from lcverify.theory import shear as theory  # noqa: E402
from reference_solver.spectral import defects, shear  # noqa: E402
from reference_solver.spectral import qtensor as qt  # noqa: E402
from reference_solver.spectral.grid import Grid  # noqa: E402
from reference_solver.spectral.integrator import integrate  # noqa: E402
from reference_solver.spectral.manufactured import Manufactured  # noqa: E402
from reference_solver.spectral.system import BerisEdwards  # noqa: E402

P = qt.defect_units()


def table(header, rows) -> str:
    def fmt(v):
        if isinstance(v, float):
            if not math.isfinite(v):
                return "-"
            return f"{v:.6g}" if abs(v) >= 1e-3 or v == 0 else f"{v:.3e}"
        return str(v)

    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(fmt(v) for v in r) + " |" for r in rows]
    return "\n".join(out)


def orders(values, ratio=2.0):
    return [math.nan] + [math.log(a / b) / math.log(ratio) for a, b in zip(values, values[1:])]


# --- manufactured solution -------------------------------------------------------------------------


def mms_errors(mf, n, dt, t_end):
    g = Grid(n, n, 2 * np.pi, 2 * np.pi)
    s = BerisEdwards(g, mf.params, backflow=mf.backflow, source=mf.source(g.X, g.Y))
    _, qh = integrate(s, s.state(mf.q(g.X, g.Y, 0.0)), 0.0, t_end, dt)
    eq = float(np.abs(s.nodal(qh) - mf.q(g.X, g.Y, t_end)).max())
    ev = math.nan
    if mf.backflow:
        svh = g.fft(mf.source(g.X, g.Y)(t_end)[1])
        ev = float(np.abs(g.ifft(s.velocity(t_end, qh, svh=svh)) - mf.v(g.X, g.Y, t_end)).max())
    return eq, ev


def mode_table(quick):
    ns = (8, 16, 24, 32) if quick else (8, 16, 24, 32, 48, 64)
    rows = []
    for backflow in (False, True):
        mf = Manufactured(P, backflow)
        for n in ns:
            eq, ev = mms_errors(mf, n, 0.005, 0.5)
            rows.append(("backflow" if backflow else "Q alone", n, (n - 1) // 3, eq, ev))
    return table(("mode", "N", "kept modes K", "max err Q at t = 0.5", "max err v at t = 0.5"), rows)


def dt_table(quick):
    dts = (0.2, 0.1, 0.05) if quick else (0.2, 0.1, 0.05, 0.025, 0.0125)
    rows = []
    for backflow in (False, True):
        mf = Manufactured(P, backflow)
        errs = [mms_errors(mf, 48, dt, 1.0)[0] for dt in dts]
        for dt, e, o in zip(dts, errs, orders(errs)):
            rows.append(("backflow" if backflow else "Q alone", dt, e, o))
    return table(("mode", "dt", "max err Q at t = 1 (N = 48)", "observed order"), rows)


# --- energy law ----------------------------------------------------------------------------------


def smooth_state(g):
    X, Y = 2 * np.pi * g.X / g.lx, 2 * np.pi * g.Y / g.ly
    return np.array(
        [0.3 * np.cos(X) + 0.1 * np.sin(X + Y), 0.25 * np.sin(X) * np.cos(Y), 0.2 * np.cos(2 * Y) + 0.1]
    )


def energy_table(quick):
    dts = (0.1, 0.05, 0.025) if quick else (0.1, 0.05, 0.025, 0.0125)
    g = Grid(32, 32, 4 * np.pi, 4 * np.pi)
    rows = []
    for backflow in (False, True):
        s = BerisEdwards(g, P, backflow=backflow)
        qh0 = s.state(smooth_state(g))
        r = s.rate(0.0, qh0)

        def centred(eps, s=s, qh0=qh0, r=r):
            return (s.energy(qh0 + eps * r)["F"] - s.energy(qh0 - eps * r)["F"]) / (2 * eps)

        semi = abs((4 * centred(5e-4) - centred(1e-3)) / 3 + s.dissipation(0.0, qh0)["D"])
        semi /= s.dissipation(0.0, qh0)["D"]
        res = []
        for dt in dts:
            t, F, D, Dv = [], [], [], []

            def log(tt, u, t=t, F=F, D=D, Dv=Dv, s=s):
                d = s.dissipation(tt, u)
                t.append(tt), F.append(s.energy(u)["F"]), D.append(d["D"]), Dv.append(d["D_visc"])

            integrate(s, qh0, 0.0, 2.0, dt, log)
            dissipated = simpson(D, x=t)
            res.append(abs(F[-1] - F[0] + dissipated) / dissipated)
            rows.append(
                (
                    "backflow" if backflow else "Q alone",
                    dt,
                    float(np.max(np.diff(F))),
                    F[0],
                    F[-1],
                    dissipated,
                    simpson(Dv, x=t) / dissipated,
                    res[-1],
                    semi,
                )
            )
        for k, o in enumerate(orders(res)):
            rows[len(rows) - len(dts) + k] += (o,)
    return table(
        (
            "mode",
            "dt",
            "max F_n+1 - F_n",
            "F(0)",
            "F(2)",
            "int D dt",
            "viscous share",
            "budget residual",
            "semi-discrete residual",
            "order",
        ),
        rows,
    )


# --- shear ------------------------------------------------------------------------------------------


def shear_tables(quick):
    rates = (1e-1, 1e-2) if quick else (1e-1, 1e-2, 1e-3)
    p = qt.defect_units(xi=1.0)
    rows = []
    for rate in rates:
        th, q = shear.steady_angle(p, rate, 60.0 / rate)
        ref_q, ref_e = theory.leslie_angle(p.xi, q, rate), theory.leslie_angle(p.xi, p.q_e, rate)
        rows.append((rate, th, q, ref_q, ref_e, th - ref_q))
    align = table(
        ("gdot", "th ODE [rad]", "q ODE", "th_L(q ODE)", "th_L(q_e)", "ODE - th_L(q ODE)"),
        rows,
    )
    p = qt.defect_units(xi=0.6)
    rows = []
    for rate in rates:
        period, qm = shear.tumbling_period(p, rate, periods=2)
        ref = theory.tumbling_period(p.xi, p.q_e, rate)
        rows.append((rate, period, qm, ref, period / ref - 1.0))
    tumble = table(("gdot", "T ODE", "mean q", "T theory (q_e)", "T / T_theory - 1"), rows)
    return align, tumble


# --- defect pair ------------------------------------------------------------------------------------

PAIR_COLUMNS = (
    "mode",
    "rho",
    "initial",
    "N",
    "dt",
    "t_ann",
    "x_meet",
    "v_plus",
    "v_minus",
    "v+/v-",
    "d(d^2)/dt",
    "linearity",
    "steps",
    "wall s",
)


def pair_figures(r) -> tuple:
    """t_ann, x_meet and the approach statistics of a run_pair result (nan where it has none)."""
    return (r["t_ann"], r["x_meet"]) + tuple(
        r.get(k, math.nan) for k in ("v_plus", "v_minus", "speed_ratio", "slope")
    )


def pair_row(r):
    return (
        ("backflow" if r["backflow"] else "Q alone", r["density"], r["initial"], r["n"], r["dt"])
        + pair_figures(r)
        + (r.get("linearity", math.nan), r["steps"], r["wall_seconds"])
    )


def pair_tables(quick, progress):
    """The pair ladders: modes at dt = 0.1, dt at N = n_dt, and the variants of the initial data."""
    ns = (96, 144) if quick else (96, 144, 192, 288)
    n_dt = ns[-1] if quick else 192
    dts = {False: (0.4, 0.2, 0.1) if quick else (0.4, 0.2, 0.1, 0.05, 0.025)}
    dts[True] = dts[False] if quick else dts[False][:-1]
    runs = {}

    def run(backflow, n, dt, initial="free-space", energy_every=0):
        key = (backflow, n, dt, initial)
        if key not in runs:
            progress(f"pair: backflow {backflow}, N = {n}, dt = {dt}, initial {initial}")
            runs[key] = defects.run_pair(n, dt, backflow=backflow, initial=initial, energy_every=energy_every)
        return runs[key]

    mode_rows, dt_rows, extra_rows, energy_rows = [], [], [], []
    for backflow in (False, True):
        ladder = [run(backflow, n, 0.1, energy_every=1 if n == n_dt else 0) for n in ns]
        mode_rows += [pair_row(r) + (abs(r["t_ann"] / ladder[-1]["t_ann"] - 1.0),) for r in ladder]
        ladder = [run(backflow, n_dt, dt) for dt in dts[backflow]]
        change = [math.nan] + [abs(a["t_ann"] - b["t_ann"]) for a, b in zip(ladder, ladder[1:])]
        order = [math.nan] + orders(change[1:])
        dt_rows += [pair_row(r) + (c, o) for r, c, o in zip(ladder, change, order)]
        extra_rows.append(pair_row(run(backflow, n_dt, 0.1, initial="periodic")))
        r = run(backflow, n_dt, 0.1)
        rows = [x for x in r["rows"] if "F" in x]
        t, F, D = (np.array([x[k] for x in rows]) for k in ("t", "F", "D"))
        late = t >= 0.1 * r["t_ann"]
        dissipated = simpson(D[late], x=t[late])
        budget = abs(F[late][-1] - F[late][0] + dissipated) / dissipated
        mode = "backflow" if backflow else "Q alone"
        energy_rows.append((mode, n_dt, 0.1, float(np.max(np.diff(F))), F[0], F[-1], budget))
    if not quick:
        extra_rows.append(pair_row(run(False, 256, 0.1)))
    inertia_rows = []
    inertial = {}
    for n, dt in (
        ((96, 0.05), (144, 0.05)) if quick else ((96, 0.05), (144, 0.05), (144, 0.025), (192, 0.025))
    ):
        progress(f"pair with inertia rho = 0.1: N = {n}, dt = {dt}")
        r = defects.run_pair(n, dt, backflow=True, density=0.1)
        inertial[(n, dt)] = r
        inertia_rows.append(pair_row(r) + (r["max_energy_increase"],))
    return (
        table(PAIR_COLUMNS + ("max F_n+1 - F_n",), inertia_rows),
        table(PAIR_COLUMNS + ("t_ann / t_ann(finest N) - 1",), mode_rows),
        table(PAIR_COLUMNS + ("change of t_ann from the previous dt", "order"), dt_rows),
        table(PAIR_COLUMNS, extra_rows),
        table(
            ("mode", "N", "dt", "max F_n+1 - F_n", "F(0)", "F(last row)", "budget residual, t > 0.1 t_ann"),
            energy_rows,
        ),
        run(False, n_dt, 0.1),
        run(True, n_dt, 0.1),
        inertial[(144, 0.05)],
    )


# --- finite-element comparison ---------------------------------------------------------------------

SEPARATIONS = (8.0, 5.0, 3.0, 2.0)


def at_separations(t, d, xm, xp):
    """(t, midpoint) where d(t) falls to each of SEPARATIONS, linear between rows."""
    out = []
    for level in SEPARATIONS:
        i = int(np.argmax(d <= level))
        if d[i] > level or i == 0:
            out.append((math.nan, math.nan))
            continue
        f = (d[i - 1] - level) / (d[i - 1] - d[i])
        mid = 0.5 * (xm + xp)
        out.append((t[i - 1] + f * (t[i] - t[i - 1]), mid[i - 1] + f * (mid[i] - mid[i - 1])))
    return out


def fe_table(fe_dir, spectral: dict):
    """The FE ladder, and t and the midpoint at the separations SEPARATIONS, FE against each
    spectral run of ``spectral`` (label -> run)."""
    fe_dir = Path(fe_dir)
    with open(fe_dir / "observables.csv") as fh:
        rows = list(csv.DictReader(fh))
    with open(fe_dir / "tables" / "ladder.csv") as fh:
        ladder = list(csv.DictReader(fh))
    fe = {k: np.array([float(r[k]) for r in rows]) for k in ("t", "d", "x_minus", "x_plus")}
    points = {"FE": at_separations(fe["t"], fe["d"], fe["x_minus"], fe["x_plus"])}
    for label, run in spectral.items():
        sp = {k: np.array([r[k] for r in run["rows"]]) for k in ("t", "d", "x_minus", "x_plus")}
        points[label] = at_separations(sp["t"], sp["d"], sp["x_minus"], sp["x_plus"])
    header = ["separation"] + [f"t {k}" for k in points] + [f"midpoint {k}" for k in points]
    out = [
        (f"d = {lv:g}",) + tuple(points[k][i][0] for k in points) + tuple(points[k][i][1] for k in points)
        for i, lv in enumerate(SEPARATIONS)
    ]
    lad = [
        (
            r["ladder"],
            r["cells_per_coherence"],
            r["rtol"],
            int(r["steps"]),
            float(r["annihilation_time"]),
            float(r["annihilation_place"]),
            float(r["v_plus"]),
            float(r["v_minus"]),
            float(r["speed_ratio"]),
            float(r["slope"]),
        )
        for r in ladder
    ]
    lad += [(label, "-", "-", r["steps"]) + pair_figures(r) for label, r in spectral.items()]
    head = (
        "run",
        "cells/ell_c",
        "rtol",
        "steps",
        "t_ann",
        "x_meet",
        "v_plus",
        "v_minus",
        "v+/v-",
        "d(d^2)/dt",
    )
    return table(head, lad) + "\n\n" + table(header, out)


# --- the document ------------------------------------------------------------------------------------


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "spectral_solver.md"))
    ap.add_argument("--fe", default=None, help="results dir of the FE defect-annihilation (periodic)")
    ap.add_argument("--fe-backflow", default=None, help="results dir of the FE backflow run (periodic)")
    ap.add_argument("--quick", action="store_true", help="short ladders (a smoke run)")
    args = ap.parse_args(argv)
    start = time.perf_counter()

    def progress(msg):
        print(f"[{time.perf_counter() - start:7.1f} s] {msg}", flush=True)

    sections = {}
    progress("manufactured solution: modes")
    sections["MODES"] = mode_table(args.quick)
    progress("manufactured solution: dt")
    sections["DT"] = dt_table(args.quick)
    progress("energy law")
    sections["ENERGY"] = energy_table(args.quick)
    progress("shear")
    sections["ALIGN"], sections["TUMBLE"] = shear_tables(args.quick)
    pinertia, pm, pdt, pextra, penergy, q_run, bf_run, rho_run = pair_tables(args.quick, progress)
    sections.update(PAIR_MODES=pm, PAIR_DT=pdt, PAIR_EXTRA=pextra, PAIR_ENERGY=penergy, PAIR_INERTIA=pinertia)
    fe = []
    spectral_runs = (("Q alone", args.fe, {"spectral": q_run}),)
    spectral_runs += (
        ("backflow", args.fe_backflow, {"spectral rho = 0": bf_run, "spectral rho = 0.1": rho_run}),
    )
    for label, path, runs in spectral_runs:
        if path:
            which = ", ".join(f"{k}: N = {r['n']}, dt = {r['dt']}" for k, r in runs.items())
            fe.append(f"**{label}** (FE results `{Path(path).name}`; {which}):\n\n" + fe_table(path, runs))
    sections["FE"] = "\n\n".join(fe) if fe else "(not run: pass --fe / --fe-backflow)"
    cmd = "OMP_NUM_THREADS=1 .venv/bin/python scripts/spectral_verification.py"
    if args.fe:
        cmd += f" --fe {args.fe}"
    if args.fe_backflow:
        cmd += f" --fe-backflow {args.fe_backflow}"
    if args.quick:
        cmd += " --quick"
    sections["COMMAND"] = cmd
    sections["RUNTIME"] = (
        f"{time.perf_counter() - start:.0f} s on one core ({platform.processor() or platform.machine()}, "
        f"numpy {np.__version__}, Python {platform.python_version()})"
    )
    out = Path(args.out)
    text = out.read_text()
    for key, value in sections.items():
        begin, end = f"<!-- spectral:{key} -->", f"<!-- /spectral:{key} -->"
        if begin not in text or end not in text:
            raise SystemExit(f"{out}: no block {begin} ... {end} to fill")
        head, rest = text.split(begin, 1)
        text = head + begin + "\n" + value + "\n" + end + rest.split(end, 1)[1]
    out.write_text(text)
    progress(f"wrote {args.out}")


if __name__ == "__main__":
    main()
