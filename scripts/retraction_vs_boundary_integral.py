"""Phase-field retraction against the sharp-interface boundary-integral D(t), at large deformation.

The planar and axisymmetric Newtonian drop of the retraction scenes (viscosity ratio 1, creeping
flow, the scenes' mobility gamma = mobility_factor 4e-4 (eps/0.02)^2 with mobility_factor 0.1,
rtol 2.5e-4, 2 cells per eps in the band) released from the paper's deformation (a0 = 0.8,
b0 = 1.25; axisymmetric a0 = 0.8944) is run on an eps ladder (cahn 0.08, 0.04, 0.02 at
domain_half 10) and a box ladder (domain_half 5, 10, 20 at cahn 0.04). D(t) is compared with the
boundary-integral curve of lcverify/theory/data/boundary_integral_retraction.csv at t = 1, 2, 4;
the eps ladder's observed order and Richardson value are reported per time.

Run: ``OMP_NUM_THREADS=1 .venv/bin/python scripts/retraction_vs_boundary_integral.py [planar|axisymmetric]``;
writes docs/data/retraction_vs_bi_GEOMETRY.csv and prints the Markdown tables.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

from lcverify import theory
from lcverify.protocol import RetractionProblem
from lcverify.report.tables import markdown_table
from lcverify.scenes.drops.retraction import mobility
from reference_solver.skfem.drop import solve_retraction

ROOT = Path(__file__).resolve().parent.parent
TIMES = (1.0, 2.0, 4.0)
D0 = {"planar": 0.45 / 2.05, "axisymmetric": 0.3556 / 2.1444}
RUNGS = [(0.08, 10.0), (0.04, 10.0), (0.02, 10.0), (0.04, 5.0), (0.04, 20.0)]


def run(geometry: str, cahn: float, half: float) -> tuple[pd.DataFrame, float]:
    p = RetractionProblem(
        geometry, D0[geometry], 1.0, cahn, 0.1 * mobility(cahn), 0.0, 4.2, (), half, 2.0, rtol=2.5e-4
    )
    start = time.perf_counter()
    table, cost = solve_retraction(p)
    return table, time.perf_counter() - start


def main(geometry: str) -> None:
    sharp = theory.sharp_drop.deformation
    runs = []
    for cahn, half in RUNGS:
        table, wall = run(geometry, cahn, half)
        runs.append((cahn, half, wall, table))
        print(f"cahn {cahn:g}, domain_half {half:g}: {wall:.0f} s", flush=True)
    rows = []
    for cahn, half, wall, table in runs:  # the sharp curve read once every run is done
        t, D = table["t"].to_numpy(float), table["D"].to_numpy(float)
        row = {"cahn": cahn, "domain_half": half, "wall_seconds": wall, "D0_measured": D[0]}
        for tt in TIMES:
            pf = float(np.interp(tt, t, D))
            bi = float(sharp(geometry, D0[geometry], 1.0, tt))
            row[f"D(t={tt:g})"] = pf
            row[f"error(t={tt:g})"] = pf - bi
        rows.append(row)
    out = pd.DataFrame(rows)
    path = ROOT / "docs" / "data" / f"retraction_vs_bi_{geometry}.csv"
    path.parent.mkdir(parents=True, exist_ok=True)
    out.to_csv(path, index=False)
    ladder = out[out.domain_half == 10.0].sort_values("cahn", ascending=False)
    lines = []
    for tt in TIMES:
        e = ladder[f"error(t={tt:g})"].to_numpy(float)
        D = ladder[f"D(t={tt:g})"].to_numpy(float)
        p = np.log(abs(e[1] / e[2])) / np.log(2.0) if e[1] * e[2] > 0 else float("nan")
        ratio = (D[1] - D[0]) / (D[2] - D[1]) if D[2] != D[1] else float("nan")
        q = np.log(abs(ratio)) / np.log(2.0) if ratio > 0 else float("nan")
        rich = D[2] + (D[2] - D[1]) / (2.0**q - 1.0) if np.isfinite(q) and q > 0 else float("nan")
        bi = float(sharp(geometry, D0[geometry], 1.0, tt))
        lines.append(
            f"| {tt:g} | {bi:.6f} | "
            + " | ".join(f"{x:+.2e}" for x in e)
            + f" | {p:.2f} | {q:.2f} | {rich - bi:+.2e} |"
        )
    print(
        "| t | D sharp | error cahn 0.08 | 0.04 | 0.02 | order of the error | order of the rungs "
        "| Richardson - sharp |"
    )
    print("|---|---|---|---|---|---|---|---|")
    print("\n".join(lines))
    print(markdown_table(out))
    print(f"wrote {path}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "planar")
