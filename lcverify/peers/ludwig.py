r"""Ludwig (lattice Boltzmann, https://github.com/ludwig-cf/ludwig) on the +-1/2 pair of the
defect-annihilation scenes: the parameter mapping, a reader of its native Q output, and the
conversion of a set of runs into a results directory of the suite.

Mapping (docs/peers_ludwig.md has the derivation and the source references). Ludwig's
``lc_blue_phase`` free energy (src/blue_phase.c: fe_lc_compute_fed, fe_lc_compute_h) with
q0 = 0 and kappa0 = kappa1 = kappa,

.. math:: f = \tfrac{A_0}{2}(1 - \tfrac{\gamma}{3}) Q{:}Q - \tfrac{A_0\gamma}{3} \mathrm{tr}\,Q^3
   + \tfrac{A_0\gamma}{4} (Q{:}Q)^2 + \tfrac{\kappa}{2}\big[(\partial_b Q_{ab})^2
   + (\epsilon_{acd}\partial_c Q_{db})^2\big],

is the paper's with A = A0 (1 - gamma/3), B = -A0 gamma, C = A0 gamma and L1 = kappa (the two
gradient forms differ by a null Lagrangian: the same molecular field kappa lap Q and, on a
periodic box, the same energy). The paper's ratios B = 6 A, C = -6 A need gamma = 6, so
A = -A0. Ludwig's Q equation (src/blue_phase_beris_edwards.c) is the paper's with Gamma =
lc_Gamma and xi = lc_xi (same S, same sign of xi, W_ab = d_b u_a); its stress, transposed to
the suite's index order, is the paper's eq. (21) plus an isotropic part. Lattice units: dx =
dt = 1, LB density rho0 = 1, shear viscosity eta = (tau - 1/2)/3. Scene units: length ell_c =
sqrt(kappa/|A|) lattice spacings, time 1/(Gamma |A|) steps, stress |A|; so viscosity
eta' = eta Gamma and density rho' = rho0 Gamma^2 kappa.

Order parameter amplitude: Ludwig writes a uniaxial Q as (a/2)(3 n n - I) (blue_phase.c:
fe_lc_q_uniaxial), the suite as q (n n - I/3), so q = 3 a / 2; Ludwig's equilibrium amplitude
a = (2/3)(1/4 + 3/4 sqrt(1 - 8/(3 gamma))) (fe_lc_amplitude_compute) is eq. (3)'s q_e = 0.809
for gamma = 6. The Q files hold the components (xx, xy, xz, yy, yz) themselves, so no rescaling
is needed on reading.

Native output (src/field.c: field_io_write; src/io_subfile.c, io_metadata.c): for each field a
JSON metadata file ``NAME-metadata.001-001`` (sizes, record format, element count,
endianness) and per output step ``NAME-%09d.001-001``, the sites in x-major, z-fastest order,
each site ``Count`` values, binary doubles or ASCII records of `` %22.15e``.

Observables (:func:`import_run`): the cores are the zeros of Q_xx - Q_yy on the lattice row
y = 0 (the periodic cubic spline through the row, refined by its roots, below the lattice
spacing); t_ann extrapolates d^2 linearly through the last three snapshots with two cores (as
reference_solver.spectral.defects.PairTracker), x_meet is the last midpoint; speeds, slope
and linearity are the scene's :func:`~lcverify.scenes.nematic.defect_annihilation.approach`.
The energy E (F_LdG + F_e, plus rho/2 |v|^2 with flow) and the dissipation Gamma int H:H
(+ 2 eta int D:D with flow) are evaluated on each snapshot with lattice stencils (forward
differences for F_e, whose variation is Ludwig's five-point Laplacian; central differences for
grad v, as Ludwig's): the energy law is then a check of Ludwig's time integration and of its
discrete coupling, not of an energy Ludwig reports itself. A flow run needs its velocity files
(``vel_io_freq`` = ``q_io_freq``) for them; :func:`read_run` without them (or with
``energies=False``) leaves E and dissipation out, and :func:`import_run` refuses such a run,
because without those columns the scenes' energy checks cannot be made and fail.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from lcverify.peers.ludwig_files import (
    metadata_path,
    q_tensor,
    read_field,
    read_input,
    read_metadata,
    snapshots,
)
from lcverify.peers.ludwig_parameters import (
    APPROACH_KEYS,
    COMMIT,
    NAME,
    PAPER_ABC,
    URL,
    VERSION,
    LudwigParameters,
    ludwig_amplitude,
    ludwig_derived,
    paper_derived,
)
from lcverify.runs import Cost, Run, hardware, provenance
from lcverify.scenes.nematic.defect_annihilation import approach

__all__ = [
    "COMMIT",
    "PAPER_ABC",
    "LudwigParameters",
    "import_run",
    "ludwig_amplitude",
    "ludwig_derived",
    "metadata_path",
    "paper_derived",
    "q_tensor",
    "read_field",
    "read_input",
    "read_metadata",
    "read_run",
]


# ---------------------------------------------------------------------------------------------
# geometry, cores, energies


def site_x(n: int, ell_c: float) -> np.ndarray:
    """x (in ell_c) of the sites 0..n-1 of a lattice row: site n/2 at x = 0, site 0 at -n/(2 ell_c)
    (the scene's box [-3 d0, 3 d0) with the cores on sites 25 ell_c and 35 ell_c for d0 = 10)."""
    return (np.arange(n) - n // 2) / ell_c


def core_positions(q5: np.ndarray, ell_c: float) -> list[float]:
    """x (in ell_c) of the zeros of Q_xx - Q_yy on the row y = 0 (j = Ly/2), sorted: the roots
    of the periodic cubic spline through the row."""
    from scipy.interpolate import CubicSpline

    nx, ny = q5.shape[:2]
    j0 = ny // 2
    row = q5[:, j0, 0, 0] - q5[:, j0, 0, 3]
    x = site_x(nx, ell_c)
    xs = np.append(x, x[-1] + 1.0 / ell_c)
    spline = CubicSpline(xs, np.append(row, row[0]), bc_type="periodic")
    roots = spline.roots(extrapolate=False)
    return sorted(float(r) for r in roots if x[0] <= r < xs[-1])


def _fwd(a, axis):
    return np.roll(a, -1, axis=axis) - a


def _ctr(a, axis):
    return 0.5 * (np.roll(a, -1, axis=axis) - np.roll(a, 1, axis=axis))


def molecular_field(Q: np.ndarray, p: LudwigParameters) -> np.ndarray:
    """Ludwig's H (blue_phase.c: fe_lc_compute_h, q0 = 0) on a (Lx, Ly, 3, 3) lattice field,
    with the five-point Laplacian of gradient_2d_5pt_fluid.c."""
    q2 = np.einsum("...ab,...ab->...", Q, Q)[..., None, None]
    QQ = np.einsum("...ac,...bc->...ab", Q, Q)
    eye = np.eye(3)
    lap = sum(np.roll(Q, s, axis=ax) for ax in (0, 1) for s in (1, -1)) - 4.0 * Q
    return (
        -p.a0 * (1.0 - p.gamma / 3.0) * Q
        + p.a0 * p.gamma * (QQ - q2 * eye / 3.0)
        - p.a0 * p.gamma * q2 * Q
        + p.kappa * lap
    )


def lattice_energy(Q: np.ndarray, p: LudwigParameters) -> float:
    """F_LdG + F_e on the lattice (lattice units, per unit Lz): the bulk density of
    fe_lc_compute_fed summed over the sites and kappa/2 |forward differences|^2, whose
    variation is the five-point kappa lap Q of :func:`molecular_field`."""
    q2 = np.einsum("...ab,...ab->...", Q, Q)
    q3 = np.einsum("...ab,...bc,...ca->...", Q, Q, Q)
    bulk = 0.5 * p.A * q2 + p.B / 3.0 * q3 + p.C / 4.0 * q2 * q2
    grad = sum(np.sum(_fwd(Q, ax) ** 2, axis=(-2, -1)) for ax in (0, 1))
    return float(np.sum(bulk) + 0.5 * p.kappa * np.sum(grad))


def lattice_budget(Q: np.ndarray, p: LudwigParameters, vel: np.ndarray | None = None) -> dict:
    """E (with rho0/2 |v|^2 when ``vel`` is given) and the dissipation Gamma sum H:H
    (+ 2 eta sum D:D, D from central differences of v) of one snapshot, in the scene's units
    (energy |A| ell_c^2, per unit Lz; power |A| ell_c^2 Gamma |A|)."""
    H = molecular_field(Q, p)
    E = lattice_energy(Q, p)
    D = p.Gamma * float(np.sum(H * H))
    if vel is not None:
        v = vel[:, :, 0, :]
        E += 0.5 * p.rho0 * float(np.sum(v * v))
        W = np.zeros(v.shape[:2] + (3, 3))
        for b, ax in ((0, 0), (1, 1)):
            for a in range(3):
                W[..., a, b] = _ctr(v[..., a], ax)
        Dm = 0.5 * (W + np.swapaxes(W, -1, -2))
        D += 2.0 * p.eta * float(np.sum(Dm * Dm))
    e_unit = abs(p.A) * p.ell_c**2
    return {"E": E / e_unit, "dissipation": D / (e_unit * p.dt)}


# ---------------------------------------------------------------------------------------------
# runs


@dataclass
class LudwigRun:
    """One Ludwig run folder, read: its parameters, the start step, rows of cores and energies."""

    path: Path
    params: LudwigParameters
    n_start: int
    steps: int
    rows: list = field(default_factory=list)
    t_ann: float = math.nan
    x_meet: float = math.nan
    wall_seconds: float = math.nan
    eig: tuple = (math.nan, math.nan)
    finite: bool = True


def _wall_seconds(run_dir: Path) -> float:
    """The 'Total' line of Ludwig's timer report in ``log`` (seconds), nan if absent."""
    log = run_dir / "log"
    if log.exists():
        for line in log.read_text(encoding="utf-8", errors="replace").splitlines():
            if line.strip().startswith("Total:"):
                try:
                    return float(line.split(":", 1)[1].split()[2])
                except (IndexError, ValueError):
                    pass
    return math.nan


def read_run(run_dir: str | Path, d0: float = 10.0, energies: bool = True) -> LudwigRun:
    """Track the cores through a Ludwig run folder (``input``, ``log``, ``q-*`` files and,
    with flow, ``vel-*`` files at the same steps). The first Q file (step N_start) is the
    initial field; t = (step - N_start) Gamma |A|."""
    d = Path(run_dir)
    p = LudwigParameters.from_input(d / "input")
    keys = read_input(d / "input")
    n_start = int(keys.get("N_start", "0"))
    files = [(s, f) for s, f in snapshots(d, "q") if s >= n_start]
    if not files:
        raise ValueError(f"{d}: no q files from step {n_start}")
    q_meta = read_metadata(metadata_path(files[0][1]))
    vel = dict(snapshots(d, "vel")) if p.hydrodynamics else {}
    vel_meta = read_metadata(metadata_path(next(iter(vel.values())))) if vel else None
    use_energy = energies and (not p.hydrodynamics or bool(vel))
    run = LudwigRun(d, p, n_start, int(keys.get("N_cycles", "0")), wall_seconds=_wall_seconds(d))
    prev = (-d0 / 2, d0 / 2)
    eig_lo, eig_hi = math.inf, -math.inf
    for step, f in files:
        q5 = read_field(f, q_meta)
        run.finite &= bool(np.all(np.isfinite(q5)))
        t = (step - n_start) * p.dt
        Q = q_tensor(q5[:, :, 0, :])
        ev = np.linalg.eigvalsh(Q)
        eig_lo, eig_hi = min(eig_lo, float(ev.min())), max(eig_hi, float(ev.max()))
        cores = core_positions(q5, p.ell_c)
        if len(cores) < 2:
            if t > 0:
                break
            continue
        minus = min(cores, key=lambda v: abs(v - prev[0]))
        plus = min(cores, key=lambda v: abs(v - prev[1]))
        prev = (minus, plus)
        row = {"t": t, "x_minus": minus, "y_minus": 0.0, "x_plus": plus, "y_plus": 0.0, "d": plus - minus}
        if use_energy:
            v = None
            if p.hydrodynamics:
                if step not in vel:
                    raise ValueError(f"{d}: no vel file at step {step} for the energy of the flow")
                v = read_field(vel[step], vel_meta)
            row.update(lattice_budget(Q, p, v))
        run.rows.append(row)
    else:
        run.eig = (eig_lo, eig_hi)
        return run  # the pair never annihilated: t_ann stays nan
    run.eig = (eig_lo, eig_hi)
    rows = run.rows[-3:]
    if len(rows) >= 3:
        slope = np.polyfit([r["t"] for r in rows], [r["d"] ** 2 for r in rows], 1)[0]
        last = rows[-1]
        run.t_ann = float(last["t"] - last["d"] ** 2 / slope) if slope < 0 else float(t)
        run.x_meet = 0.5 * (last["x_minus"] + last["x_plus"])
    return run


def ladder_row(run: LudwigRun, d0: float = 10.0, ladder: str = "mesh") -> dict:
    """One row of the scene's ``ladder`` table; ``rtol`` holds the time step in scene units
    (Ludwig steps at a fixed dt = 1 lattice unit; there is no error tolerance)."""
    table = pd.DataFrame(run.rows)
    a = approach(table, d0)
    n = math.prod(run.params.size)
    return {
        "ladder": ladder,
        "cells_per_coherence": round(run.params.ell_c, 9),  # the inputs carry 12 digits
        "rtol": run.params.dt,
        "dofs": 5 * n,
        "steps": run.steps,
        "annihilation_time": run.t_ann,
        "annihilation_place": run.x_meet,
        **{k: a.get(k, math.nan) for k in APPROACH_KEYS},
        "eig_min": run.eig[0],
        "eig_max": run.eig[1],
        "finite": run.finite,
        "wall_seconds": run.wall_seconds,
    }


def import_run(
    run_dirs: Mapping[str, str | Path] | Iterable[str | Path],
    out_dir: str | Path,
    d0: float = 10.0,
    time_step: Iterable[str | Path] = (),
    hardware_record: dict | None = None,
) -> Run:
    """Convert Ludwig run folders (one pair set-up at several resolutions; a mapping's keys are
    labels only) into a results directory of ``defect-annihilation-periodic`` (no hydrodynamics)
    or ``defect-annihilation-backflow-periodic`` (with), level 0: observables of the finest lattice, the
    ``ladder`` table with one ``mesh`` row per folder and one ``time step`` row per folder of
    ``time_step`` (the same lattice run with a smaller dt, which the Q-alone scene requires).
    The energy columns E and dissipation are evaluated from the snapshots (module docstring); a
    flow run without velocity files is refused (the scene cannot judge a table without them).
    ``hardware_record``: the machine the runs used (default: this one)."""
    dirs = list(run_dirs.values()) if isinstance(run_dirs, Mapping) else list(run_dirs)
    if not dirs:
        raise ValueError("no Ludwig run folders given")
    runs = [read_run(d, d0) for d in dirs]
    for r in runs:
        if r.rows and "E" not in r.rows[0]:
            raise ValueError(
                f"{r.path}: no velocity files at the Q steps, so no E and dissipation, which the "
                "scene's energy checks need (set vel_io_freq to q_io_freq)"
            )
    hydro = {r.params.hydrodynamics for r in runs}
    if len(hydro) != 1:
        raise ValueError("the folders mix runs with and without hydrodynamics")
    backflow = hydro.pop()
    runs.sort(key=lambda r: r.params.ell_c)
    finest = runs[-1]
    rows = [ladder_row(r, d0) for r in runs]
    for d in time_step:
        rows.append(ladder_row(read_run(d, d0), d0, ladder="time step"))
    scene = "defect-annihilation-backflow-periodic" if backflow else "defect-annihilation-periodic"
    mapped = finest.params.to_paper()
    parameters = {
        "d0": d0,
        "boundary": "periodic",
        "xi": finest.params.xi,
        "viscosity": mapped["scene"]["viscosity"] if backflow else 1.0,
        "q_e": 1.5 * ludwig_amplitude(finest.params.gamma),
        "ludwig_lattice": list(finest.params.size),
        "ludwig_ell_c_lattice": [r.params.ell_c for r in runs],
        "ludwig_dt": finest.params.dt,
        "ludwig_parameters": {
            "lc_a0": finest.params.a0,
            "lc_gamma": finest.params.gamma,
            "lc_kappa0": finest.params.kappa,
            "lc_kappa1": finest.params.kappa,
            "lc_Gamma": finest.params.Gamma,
            "lc_xi": finest.params.xi,
            "viscosity": finest.params.eta,
            "hydrodynamics": backflow,
        },
    }
    if backflow:
        parameters["density"] = mapped["scene"]["density"]
    cost = Cost(
        dofs=sum(int(r["dofs"]) for r in rows),
        steps=sum(int(r["steps"]) for r in rows),
        wall_seconds=float(np.nansum([r["wall_seconds"] for r in rows])),
        linear_solver="none (explicit lattice Boltzmann / finite differences)",
    )
    code = {
        "name": NAME,
        "version": VERSION,
        "url": URL,
        "commit": COMMIT,
        "hardware": hardware_record or {k: v for k, v in hardware().items() if k != "machine"},
    }
    prov = provenance()
    prov["converted_by"] = "lcverify.peers.ludwig.import_run"
    prov["ludwig_runs"] = [Path(d).name for d in dirs] + [Path(d).name for d in time_step]
    run = Run(
        scene,
        0,
        parameters,
        pd.DataFrame(finest.rows),
        cost,
        tables={"ladder": pd.DataFrame(rows)},
        provenance=prov,
        code=code,
    )
    run.write(out_dir)
    return run
