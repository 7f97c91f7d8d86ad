"""Write the sharp-interface D(t) curves the retraction scenes are judged against.

A drop released at rest from the paper's deformation (a0 = 0.8, b0 = 1.25 planar; a0 = 0.8944,
b0 = 1.25 axisymmetric, i.e. D0 = 0.45/2.05 and 0.3556/2.1444) and from D0 = 0.3, for viscosity
ratios 0.5, 1 and 2, relaxes in creeping flow in an unbounded host; the boundary-integral
solver (reference_solver/boundary_integral, docs/boundary_integral.md) gives D(t) on t = 0, 0.05,
..., 8. Each curve is computed at two resolutions and tolerances, and the table records the
larger of the two differences as ``uncertainty`` (the reference's own error bound).

Run: ``OMP_NUM_THREADS=1 .venv/bin/python scripts/boundary_integral_reference.py``; writes
lcverify/theory/data/boundary_integral_retraction.csv (the suite reads it, never the solver).
"""

from __future__ import annotations

import subprocess
import time
from pathlib import Path

import numpy as np
import pandas as pd

from reference_solver.boundary_integral import deformation_history

OUT = (
    Path(__file__).resolve().parent.parent
    / "lcverify"
    / "theory"
    / "data"
    / "boundary_integral_retraction.csv"
)
TIMES = np.round(np.arange(0.0, 8.0 + 1e-9, 0.05), 10)
D0 = {"planar": (0.45 / 2.05, 0.3), "axisymmetric": (0.3556 / 2.1444, 0.3)}
#: (points, rtol) of the reported curve and of its check
RESOLUTION = {"planar": ((256, 1e-11), (128, 1e-10)), "axisymmetric": ((96, 1e-11), (64, 1e-10))}


def main() -> None:
    rows = []
    start = time.perf_counter()
    for geometry, d0s in D0.items():
        (n, rtol), (n_check, rtol_check) = RESOLUTION[geometry]
        for d0 in d0s:
            for lam in (0.5, 1.0, 2.0):
                fine = deformation_history(geometry, d0, lam, TIMES, n_points=n, rtol=rtol)
                coarse = deformation_history(geometry, d0, lam, TIMES, n_points=n_check, rtol=rtol_check)
                unc = float(np.max(np.abs(fine - coarse)))
                rows += [
                    {
                        "geometry": geometry,
                        "D0": d0,
                        "viscosity_ratio": lam,
                        "t": t,
                        "D": D,
                        "uncertainty": unc,
                    }
                    for t, D in zip(TIMES, fine)
                ]
                print(f"{geometry} D0 {d0:.4f} lambda {lam:g}: D(8) {fine[-1]:.6g}, |fine - check| {unc:.1e}")
    table = pd.DataFrame(rows)
    commit = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True
    ).stdout.strip()
    OUT.parent.mkdir(parents=True, exist_ok=True)
    with open(OUT, "w") as fh:
        fh.write(f"# boundary-integral D(t); scripts/boundary_integral_reference.py at {commit}; ")
        fh.write(f"points/rtol {RESOLUTION}; {time.perf_counter() - start:.0f} s\n")
        table.to_csv(fh, index=False, float_format="%.12g")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
