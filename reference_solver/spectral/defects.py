r"""The +-1/2 disclination pair of the defect-annihilation scene on the periodic box.

Set-up of lcverify.scenes.nematic.defect_annihilation with ``boundary="periodic"``
(reference_solver.skfem.defects): units ell_c = sqrt(L1/|A|) and 1/(Gamma |A|), A = -1,
B = -6, C = 6, L1 = Gamma = 1; the -1/2 at (-d0/2, 0), the +1/2 at (+d0/2, 0), far field along
x; the box [-L, L)^2 with L = 3 d0, periodic both ways; Q = q_e (n n - I/3) with uniform order
and the director n = (cos th, sin th, 0) of the pair.

Initial director. The finite-element scene uses the free-space angle
th = 1/2 atan2(y, x - d0/2) - 1/2 atan2(y, x + d0/2), which is even in x (continuous across
x = +-L) but odd in y, so its Q_xy jumps at y = +-L (the scene sets it to zero on that line).
That is the default here (``"free-space"``, Q_xy set to zero on the node line y = -L), for a
like-for-like comparison. ``"periodic"`` is the doubly periodic harmonic angle of the pair,
the field of a lattice of pairs,

.. math:: \theta = \tfrac12 \sum_{m=-M}^{M} \arg
   \frac{\sinh(\pi(z - z_+ - 2 L m)/(2L))}{\sinh(\pi(z - z_- - 2 L m)/(2L))},
   \qquad z = x + i y,\ z_\pm = \pm d_0/2,

each term the row of images of the pair periodic in y (period 2 L), the sum over rows in x
converging like e^{-2 pi |m|} (M = 5). Near the pair it equals the free-space angle to
O((d0/L)^2) and its Q_xy vanishes on y = +-L by symmetry; the gradient flow keeps the far
field it starts from, and the lattice pair annihilates about 7 % sooner. A node on a core gets
the mean of the two sides' Q, Q_xx = Q_yy = q_e/6, as in the scene.

Cores (as the scene): on the mirror line y = 0 (a node line; Q_xy = 0 there by the symmetry
y -> -y, which the equations keep), Q_xx - Q_yy is positive outside the pair and negative
between the cores; each core is a zero of it, found on the trigonometric interpolant of the
row (bracketed between nodes, refined by Brent's method). The pair is annihilated once fewer
than two zeros are left; the annihilation time extrapolates d^2 along the line through the last
three rows, the meeting point is the last midpoint (PairTracker.annihilation of the scene), both
from the rows of the merging step repeated with dt/REFINE.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from lcverify.scenes.nematic.defect_reference import crossing
from reference_solver.common.pairs import annihilation, nearest_pair
from reference_solver.spectral import qtensor as qt
from reference_solver.spectral.grid import Grid
from reference_solver.spectral.integrator import integrate
from reference_solver.spectral.system import BerisEdwards

INITIAL_KINDS = ("periodic", "free-space")
WINDOW = (0.3, 0.8)  # d / d0, the scene's approach window
IMAGES = 5
ON_CORE = 1e-9
#: the step in which the cores merge is repeated with dt / REFINE to time the merger
REFINE = 16
#: with inertia a step may not raise F + F_kin by more than this fraction of |F(0)|: the
#: explicit Q-v coupling of an inertial flow limits dt roughly as k_max^-2 (on the d0 = 10 box at
#: rho = 0.1: dt = 0.1 holds on 96^2 modes, fails on 144^2, where 0.05 holds); a failing run
#: does not blow up but drifts, and the energy law shows it
ENERGY_RISE = 1e-9


def pair_grid(n: int, d0: float) -> Grid:
    """n x n nodes on the box [-3 d0, 3 d0)^2 of the scene."""
    if not (isinstance(d0, (int, float)) and math.isfinite(d0) and d0 >= 4.0):
        raise ValueError(f"d0 = {d0!r} must be a finite number >= 4 (cores of about 2 ell_c start apart)")
    half = 3.0 * d0
    return Grid(n, n, 2.0 * half, 2.0 * half, -half, -half)


def periodic_angle(X, Y, d0: float, half: float, images: int = IMAGES) -> np.ndarray:
    """The doubly periodic director angle of the pair (module docstring), box [-half, half)^2."""
    z = X + 1j * Y
    period = 2.0 * half
    th = np.zeros_like(X, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        for m in range(-images, images + 1):
            shift = period * m
            num = np.sinh(np.pi * (z - d0 / 2 - shift) / period)
            den = np.sinh(np.pi * (z + d0 / 2 - shift) / period)
            th += 0.5 * np.angle(num / den)
    return th


def free_space_angle(X, Y, d0: float) -> np.ndarray:
    """th = 1/2 atan2(y, x - d0/2) - 1/2 atan2(y, x + d0/2), the scene's initial angle."""
    return 0.5 * np.arctan2(Y, X - d0 / 2) - 0.5 * np.arctan2(Y, X + d0 / 2)


def initial_q(grid: Grid, d0: float, q_e: float, kind: str = "periodic") -> np.ndarray:
    """Nodal (Q_xx, Q_xy, Q_yy) of q_e (n n - I/3) for the pair (module docstring)."""
    if kind not in INITIAL_KINDS:
        raise ValueError(f"initial = {kind!r} must be one of {INITIAL_KINDS}")
    half = 0.5 * grid.lx
    X, Y = grid.X, grid.Y
    th = periodic_angle(X, Y, d0, half) if kind == "periodic" else free_space_angle(X, Y, d0)
    nx, ny = np.cos(th), np.sin(th)
    q = np.array([q_e * (nx * nx - 1.0 / 3.0), q_e * nx * ny, q_e * (ny * ny - 1.0 / 3.0)])
    q[1][np.abs(Y) < ON_CORE] = 0.0  # the mirror line y = 0
    if kind == "free-space":
        q[1][np.abs(Y + half) < ON_CORE] = 0.0
    for xc in (-d0 / 2, d0 / 2):
        core = (np.abs(X - xc) < ON_CORE) & (np.abs(Y) < ON_CORE)
        q[0][core], q[1][core], q[2][core] = q_e / 6.0, 0.0, q_e / 6.0
    return q


def core_positions(grid: Grid, q: np.ndarray) -> list[float]:
    """x of the zeros of Q_xx - Q_yy on the row y = 0 (module docstring), sorted."""
    j = int(np.argmin(np.abs(grid.y)))
    row = q[0][:, j] - q[2][:, j]

    def f(x):
        return float(grid.sample_row(row, x)[0])

    zeros = []
    for i in range(grid.nx):
        a, b = row[i], row[(i + 1) % grid.nx]
        if a == 0.0:
            zeros.append(float(grid.x[i]))
        elif a * b < 0.0:
            xa = grid.x[i]
            xb = xa + grid.hx
            zeros.append(float(brentq(f, xa, xb, xtol=1e-12)) if f(xa) * f(xb) < 0 else 0.5 * (xa + xb))
    return sorted(zeros)


class PairTracker:
    """The two cores from step to step (the zeros nearest to the previous positions), the
    annihilation time and place once they are gone (module docstring)."""

    def __init__(self, d0: float):
        self.prev, self.end, self.rows = (-d0 / 2, d0 / 2), None, []

    def record(self, t: float, cores, extra=None) -> bool:
        """Add the row at t (``extra``: more columns); False once fewer than two cores are left."""
        if len(cores) < 2:
            if t > 0:
                self.end = t
                return False
            return True
        minus, plus = self.prev = nearest_pair(cores, self.prev)
        self.rows.append({"t": t, "x_minus": minus, "x_plus": plus, "d": plus - minus, **(extra or {})})
        return True

    def annihilation(self) -> tuple[float, float]:
        """(t_ann, x_meet), nan if the pair did not annihilate."""
        if not self.rows:
            return math.nan, math.nan
        t = np.array([r["t"] for r in self.rows])
        d = np.array([r["d"] for r in self.rows])
        last = self.rows[-1]
        return annihilation(t, d, last["x_minus"], last["x_plus"], self.end)


def approach(rows: list[dict], d0: float) -> dict:
    """Mean core speeds over d/d0 in WINDOW, d(d^2)/dt and the linearity of d^2(t) there (the
    scene's lcverify.scenes.nematic.defect_annihilation.approach, except that the window's ends
    are interpolated between rows instead of taken at the first and last row inside it)."""
    lo, hi = WINDOW
    t = np.array([r["t"] for r in rows])
    d = np.array([r["d"] for r in rows])
    inside = (d >= lo * d0) & (d <= hi * d0)
    t1, t2 = crossing(t, d, hi * d0), crossing(t, d, lo * d0)
    if inside.sum() < 4 or not (math.isfinite(t1) and math.isfinite(t2)):
        return {"points": int(inside.sum())}
    xp = np.interp([t1, t2], t, [r["x_plus"] for r in rows])
    xm = np.interp([t1, t2], t, [r["x_minus"] for r in rows])
    v_plus, v_minus = -(xp[1] - xp[0]) / (t2 - t1), (xm[1] - xm[0]) / (t2 - t1)
    d2 = d[inside] ** 2
    slope, intercept = np.polyfit(t[inside], d2, 1)
    resid = d2 - (slope * t[inside] + intercept)
    return {
        "points": int(inside.sum()),
        "v_plus": float(v_plus),
        "v_minus": float(v_minus),
        "speed_ratio": float(v_plus / v_minus),
        "slope": float(slope),
        "linearity": float(np.sqrt(np.mean(resid**2)) / (d2.max() - d2.min())),
        "mean_d": float(np.mean(d[inside])),
    }


def run_pair(
    n: int,
    dt: float,
    d0: float = 10.0,
    backflow: bool = False,
    xi: float = 0.6,
    eta: float = 1.0,
    density: float = 0.0,
    initial: str = "free-space",
    t_end: float | None = None,
    energy_every: int = 0,
    refine: int = REFINE,
) -> dict:
    """Integrate the pair on n x n modes with the step dt until it annihilates (or t_end, by
    default the scene's 20 d0^2/8); ``density``: rho of the momentum balance (0: creeping flow;
    the scene's DefectProblem has 0.1; F + F_kin is then recorded every step and a rise stops the
    run, see ENERGY_RISE). The last step, in which the cores merge, is repeated with
    dt/``refine`` to time the merger. Returns rows (t, x_minus, x_plus, d and, every
    ``energy_every`` steps, F and the dissipation), t_ann, x_meet, the approach statistics
    (:func:`approach`) and the cost."""
    if not isinstance(energy_every, int) or energy_every < 0:
        raise ValueError(f"energy_every = {energy_every!r} must be an integer >= 0")
    if density > 0:
        energy_every = 1
    if not isinstance(refine, int) or refine < 1:
        raise ValueError(f"refine = {refine!r} must be an integer >= 1")
    start = time.perf_counter()
    grid = pair_grid(n, d0)
    p = qt.defect_units(xi=xi, eta=eta)
    system = BerisEdwards(grid, p, backflow=backflow, density=density)
    uh = system.state(initial_q(grid, d0, p.q_e, initial))
    t_end = 20.0 * d0**2 / 8.0 if t_end is None else t_end
    t_end = dt * math.ceil(t_end / dt - 1e-9)
    j0 = int(np.argmin(np.abs(grid.y)))
    state = {"steps": 0, "mirror": 0.0, "last": (0.0, uh)}

    def tracking(tracker, energies):
        def on_step(t, u):
            q = system.nodal(u)
            state["mirror"] = max(state["mirror"], float(np.max(np.abs(q[1][:, j0]))))
            extra = None
            if energies and state["steps"] % energy_every == 0:
                extra = {"F": system.energy(u)["F"], **system.dissipation(t, u)}
            state["steps"] += 1
            alive = tracker.record(t, core_positions(grid, q), extra)
            if alive:
                state["last"] = (t, u)
            return alive

        return on_step

    tracker = PairTracker(d0)
    integrate(system, uh, 0.0, t_end, dt, tracking(tracker, bool(energy_every)))
    coarse_steps = state["steps"] - 1
    t_ann, x_meet = tracker.annihilation()
    F = [r["F"] for r in tracker.rows if "F" in r]
    rise = float(np.max(np.diff(F))) if len(F) > 1 else math.nan
    if density > 0 and rise > ENERGY_RISE * abs(F[0]):
        raise RuntimeError(
            f"the energy rose by {rise:.3g} in a step: dt = {dt!r} is too large for the explicit "
            f"coupling of Q and the inertial flow on {n}^2 modes (halve it)"
        )
    if tracker.end is not None and refine > 1 and tracker.rows:
        t_last, u_last = state["last"]
        fine = PairTracker(d0)
        fine.prev = tracker.prev
        integrate(system, u_last, t_last, t_last + dt, dt / refine, tracking(fine, False))
        if fine.end is not None:
            t_ann, x_meet = fine.annihilation()
    return {
        "n": n,
        "dt": dt,
        "d0": d0,
        "backflow": backflow,
        "density": density,
        "initial": initial,
        "rows": tracker.rows,
        "t_ann": t_ann,
        "x_meet": x_meet,
        **approach(tracker.rows, d0),
        "mirror_Qxy_max": state["mirror"],
        "max_energy_increase": rise,
        "steps": coarse_steps,
        "wall_seconds": time.perf_counter() - start,
    }


# --- the scene's protocol ------------------------------------------------------------------------

#: the fixed step per unit of the problem's rtol (rtol 1e-3: dt = 0.1, where t_ann changes by
#: 5.6e-5 on halving; docs/spectral_solver.md, table "PAIR_DT")
STEP_PER_RTOL = 100.0
#: with inertia, the explicit Q-v coupling holds for dt <= 0.1 (h / INERTIAL_H)^2, h the node
#: spacing (dt = 0.1 holds on 96^2 nodes of the d0 = 10 box, h = 0.625; 0.05 on 144^2)
INERTIAL_H = 0.625
#: halvings of dt tried when the energy law shows the inertial coupling unstable
HALVINGS = 3


def modes_for(p) -> int:
    """Nodes per side for ``p.cells_per_coherence`` nodes per ell_c on the box [-L, L): the
    nearest multiple of 12, which puts the cores x = +-d0/2 = +-L/6 on nodes."""
    return 12 * max(1, round(p.cells_per_coherence * 2.0 * p.domain_half / 12.0))


def step_for(p, n: int) -> float:
    """The fixed step STEP_PER_RTOL rtol, with inertia times min(1, (h / INERTIAL_H)^2) (module
    constants), at most dt_max."""
    dt = STEP_PER_RTOL * p.rtol
    if p.backflow and p.density > 0:
        dt *= min(1.0, (2.0 * p.domain_half / n / INERTIAL_H) ** 2)
    return min(dt, p.dt_max)


def solve(p, progress=None):
    """The pair of a :class:`lcverify.protocol.DefectProblem` with ``boundary="periodic"`` and
    L = 3 d0 (the box of :func:`pair_grid`): (observables table, cost dict) as the
    finite-element implementation returns them. ``cells_per_coherence`` is read as Fourier nodes
    per ell_c (:func:`modes_for`), ``rtol`` sets the fixed step (:func:`step_for`; with inertia
    the step is halved while the energy law shows the explicit coupling unstable)."""
    if p.boundary != "periodic":
        raise ValueError(f"boundary = {p.boundary!r}: the spectral solver has the periodic box only")
    if abs(p.domain_half - 3.0 * p.d0) > 1e-9 * p.d0:
        raise ValueError(f"domain_half = {p.domain_half!r}: the spectral box is L = 3 d0 = {3 * p.d0:g}")
    n = modes_for(p)
    dt = step_for(p, n)
    density = p.density if p.backflow else 0.0
    for attempt in range(HALVINGS + 1):
        if progress:
            progress(f"spectral pair d0 = {p.d0:g} ell_c, backflow {p.backflow}: {n}^2 nodes, dt {dt:.4g}")
        try:
            out = run_pair(n, dt, p.d0, p.backflow, p.xi, p.viscosity, density, t_end=p.t_end, energy_every=1)
            break
        except RuntimeError:
            if attempt == HALVINGS:
                raise
            dt /= 2.0
    rows = [
        {
            "t": r["t"],
            "x_minus": r["x_minus"],
            "y_minus": 0.0,
            "x_plus": r["x_plus"],
            "y_plus": 0.0,
            "d": r["d"],
            "E": r["F"],
            "dissipation": r["D"],
        }
        for r in out["rows"]
    ]
    fields = 5 if (p.backflow and density > 0) else 3
    cost = {
        "dofs": fields * n * n,
        "steps": out["steps"],
        "newton_iterations": 0,
        "wall_seconds": out["wall_seconds"],
        "annihilation_time": out["t_ann"],
        "annihilation_place": out["x_meet"],
        "dt": dt,
        "nodes_per_side": n,
    }
    return pd.DataFrame(rows), cost
