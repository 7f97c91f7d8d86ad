#!/usr/bin/env python
"""Convergence and verification tables of the boundary-integral drop-relaxation reference.

Runs reference_solver.boundary_integral and writes docs/boundary_integral.md: the formulation,
the convergence of D(t) in the number of points and in the Runge-Kutta tolerance (from
D0 = 0.2 planar, 0.17 axisymmetric), the small-deformation relaxation times at D0 = +-0.01
against lcverify.theory.retraction for three viscosity ratios in both geometries, and the
area/volume drift. Takes about two minutes on one core:

    OMP_NUM_THREADS=1 .venv/bin/python scripts/boundary_integral_convergence.py [--out PATH]
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np

from lcverify.theory.retraction import retraction_time_axisymmetric, retraction_time_planar
from reference_solver.boundary_integral import relax, relaxation_rate

DOC = Path(__file__).resolve().parents[1] / "docs" / "boundary_integral.md"
COMMAND = "OMP_NUM_THREADS=1 .venv/bin/python scripts/boundary_integral_convergence.py"
D0_LARGE = {"planar": 0.2, "axisymmetric": 0.17}
T_OUT = np.array([0.0, 1.0, 2.0, 4.0])
N_LADDER = {
    ("planar", 1.0): (16, 32, 64, 128, 256),
    ("planar", 2.0): (16, 32, 64, 128, 256),
    ("axisymmetric", 1.0): (8, 16, 32, 64, 128),
    ("axisymmetric", 2.0): (8, 16, 32, 64),
}
N_REF = {"planar": 128, "axisymmetric": 32}  # fixed N of the tolerance study (N-converged to 1e-6 or better)
N_RATE = {"planar": 64, "axisymmetric": 32}
RTOL_POINTS = 1e-12
FLOOR = 1e-12
RTOLS = (1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12)
RTOL_REF = 1e-13
RATE_LAMBDAS = (0.5, 1.0, 2.0)
RATE_WINDOW = (2.0, 5.0)  # fit window in units of the theory's tau
THEORY = {"planar": retraction_time_planar, "axisymmetric": retraction_time_axisymmetric}


def timed(*args, **kw):
    """relax(*args, **kw) and its wall time in seconds."""
    t0 = time.perf_counter()
    r = relax(*args, **kw)
    return r, time.perf_counter() - t0


def fmt(x, spec=".3e"):
    """A number for a markdown table ('--' for None or NaN)."""
    return "--" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, spec)


def points_table(geometry, lam):
    """Rows of the N ladder: D at t = 1, 2, 4, the change from N/2 and its observed order."""
    rows, prev, prev_diff = [], None, None
    for N in N_LADDER[geometry, lam]:
        r, wall = timed(geometry, D0_LARGE[geometry], lam, T_OUT, n_points=N, rtol=RTOL_POINTS)
        D = r.D[1:]
        diff = None if prev is None else float(np.max(np.abs(D - prev)))
        # below ~1e-12 the change is the time integrator's (rtol 1e-12) and round-off, not spatial
        order = math.log2(prev_diff / diff) if prev_diff and diff and diff > FLOOR else None
        rows.append(
            f"| {N} | {D[0]:.12f} | {D[1]:.12f} | {D[2]:.12f} | {fmt(diff)} | {fmt(order, '.1f')} "
            f"| {fmt(float(np.max(np.abs(r.size_drift))), '.1e')} | {r.nfev} | {wall:.1f} |"
        )
        prev, prev_diff = D, diff
    head = (
        "| N | D(1) | D(2) | D(4) | max_t abs(D_N - D_N/2) | order log2 | max abs drift | RHS evals | s |\n"
        "|---|---|---|---|---|---|---|---|---|"
    )
    return head + "\n" + "\n".join(rows)


def tolerance_table(geometry, lam):
    """Rows of the tolerance ladder at N_REF: the change of D from the RTOL_REF run, order per decade."""
    N = N_REF[geometry]
    ref, _ = timed(geometry, D0_LARGE[geometry], lam, T_OUT, n_points=N, rtol=RTOL_REF)
    rows, prev = [], None
    for rtol in RTOLS:
        r, wall = timed(geometry, D0_LARGE[geometry], lam, T_OUT, n_points=N, rtol=rtol)
        err = float(np.max(np.abs(r.D[1:] - ref.D[1:])))
        order = math.log10(prev / err) if prev and err else None
        rows.append(
            f"| {rtol:.0e} | {r.D[3]:.12f} | {fmt(err)} | {fmt(order, '.2f')} "
            f"| {fmt(float(np.max(np.abs(r.size_drift))), '.1e')} | {r.nfev} | {wall:.1f} |"
        )
        prev = err
    head = (
        f"| rtol | D(4) | max_t abs(D - D[rtol {RTOL_REF:.0e}]) | order per decade | max abs drift "
        "| RHS evals | s |\n|---|---|---|---|---|---|---|"
    )
    return head + "\n" + "\n".join(rows)


def amplitude_rows():
    """Rows: the relative error of tau (D0 > 0 alone and the +-D0 pair) as D0 halves, lambda = 1."""
    rows = []
    for geometry, N in (("planar", 32), ("axisymmetric", 16)):
        tau = THEORY[geometry](1.0)
        times = np.linspace(0.0, RATE_WINDOW[1] * tau, 51)
        for D0 in (0.01, 0.005, 0.0025):
            k = []
            for sign in (1.0, -1.0):
                r, _ = timed(geometry, sign * D0, 1.0, times, n_points=N, rtol=1e-11)
                k.append(relaxation_rate(times, r.D, geometry, RATE_WINDOW[0] * tau, RATE_WINDOW[1] * tau))
            err_p, err_pair = 1.0 / (k[0] * tau) - 1.0, 2.0 / ((k[0] + k[1]) * tau) - 1.0
            rows.append(f"| {geometry} | {N} | {D0} | {err_p:+.2e} | {err_pair:+.2e} |")
    head = "| geometry | N | D0 | rel. err tau (+D0) | rel. err tau pair |\n|---|---|---|---|---|"
    return head + "\n" + "\n".join(rows)


def rate_rows(geometry):
    """Rows of the rate table: tau from D0 = +0.01, -0.01 and their mean rate, against the theory."""
    rows = []
    for lam in RATE_LAMBDAS:
        tau = THEORY[geometry](lam)
        times = np.linspace(0.0, RATE_WINDOW[1] * tau, 51)
        k, drift = [], 0.0
        for D0 in (0.01, -0.01):
            r, _ = timed(geometry, D0, lam, times, n_points=N_RATE[geometry], rtol=1e-10)
            k.append(relaxation_rate(times, r.D, geometry, RATE_WINDOW[0] * tau, RATE_WINDOW[1] * tau))
            drift = max(drift, float(np.max(np.abs(r.size_drift))))
        tau_p, tau_m, tau_pair = 1.0 / k[0], 1.0 / k[1], 2.0 / (k[0] + k[1])
        rows.append(
            f"| {geometry} | {lam} | {tau:.6f} | {tau_p:.6f} | {tau_p / tau - 1:+.2e} | {tau_m:.6f} "
            f"| {tau_m / tau - 1:+.2e} | {tau_pair:.6f} | {tau_pair / tau - 1:+.2e} | {drift:.1e} |"
        )
    return rows


FORMULATION = r"""
# Boundary-integral reference: Stokes drop relaxation

`reference_solver.boundary_integral` computes the relaxation of one viscous drop (viscosity
ratio $\lambda = \eta_d/\eta$, surface tension $\sigma = 1$, host viscosity $\eta = 1$,
equivalent radius $R = 1$, unbounded host, creeping flow) released at rest from an ellipse
(planar, $ab = 1$) or a spheroid (axisymmetric, $a^2 b = 1$, $b$ along the axis) with
$b/a = (1+D_0)/(1-D_0)$, the shapes of `reference_solver.skfem.drop.initial_axes`. It returns
$D(t) = (b-a)/(b+a)$, $b$ along $x_1$ (the axis $z$), $a$ along $x_0$ (the radius $r$).
Times are in $\eta R/\sigma$.

```python
from reference_solver.boundary_integral import deformation_history, relax, relaxation_rate
D = deformation_history("axisymmetric", 0.17, 2.0, [0, 1, 2, 4], n_points=64, rtol=1e-10)
```

## Equation and conventions

$n$ points out of the drop; $\kappa$ is the curvature ($\kappa_1 + \kappa_2$ axisymmetric, $2/R$ on
a sphere), positive on a convex drop, $dt/ds = -\kappa_1 n$. With $\hat x = x - x_0$, the free-space
Stokeslet and stresslet

$$G^{2D}_{ij} = -\delta_{ij}\ln|\hat x| + \frac{\hat x_i\hat x_j}{|\hat x|^2},\quad
T^{2D}_{ijk} = -4\frac{\hat x_i\hat x_j\hat x_k}{|\hat x|^4},\qquad
G^{3D}_{ij} = \frac{\delta_{ij}}{|\hat x|} + \frac{\hat x_i\hat x_j}{|\hat x|^3},\quad
T^{3D}_{ijk} = -6\frac{\hat x_i\hat x_j\hat x_k}{|\hat x|^5},$$

the reciprocal theorem in the host ($x_0$ outside) plus $\lambda$ times that in the drop, and the
jump of the double layer at the interface give (Rallison & Acrivos, J. Fluid Mech. 89 (1978) 191;
Pozrikidis, *Boundary Integral and Singularity Methods for Linearized Viscous Flow*, CUP 1992,
ch. 5; $c = 4\pi$ planar, $8\pi$ in 3D)

$$\frac{1+\lambda}{2}\,u_j(x_0) = -\frac{1}{c}\int \Delta f_i\,G_{ij}\,dS
 + \frac{1-\lambda}{c}\,\mathrm{PV}\!\!\int u_i\,T_{ijk}\,n_k\,dS,\qquad
 \Delta f = (\sigma_{host} - \sigma_{drop})\cdot n = \sigma\kappa n .$$

Checks of the signs: a constant $u$ has $\mathrm{PV}\int T_{ijk}n_k\,dS/c = -\delta_{ij}/2$
(test: $10^{-15}$); the exterior flow of a 2D Stokeslet inside the drop satisfies the exterior
identity $u/2 = -\frac1c\int f\cdot G + \frac1c\mathrm{PV}\int u\cdot T\cdot n$ (test: $10^{-15}$ at
N = 128); on the unit sphere $u = n$, $f = -4n$ (the flow $x/|x|^3$) gives $\mathrm{PV}\int n\cdot
T\cdot n/c = n/2$ (test: $10^{-14}$). For $\lambda = 1$ only the single layer is left; for
$\lambda \ne 1$ the second-kind system is solved densely. The double-layer operator
$\mathrm{PV}\int u\cdot T\cdot n\,dS/c$ has its spectrum in $[-\frac12, \frac12]$ (computed: $-\frac12$
thrice planar, for the rigid-body motions, once axisymmetric; $+\frac12$ once), so the system's
eigenvalues $\frac{1+\lambda}{2} - (1-\lambda)k$ vanish at $\lambda = 0$ and degenerate, relative to
the others, as $\lambda\to\infty$; the solver admits $\lambda \in [0.1, 10]$.

Both geometries use $\int G\cdot n\,dS = 0$ (the Stokeslet is solenoidal) and evaluate the single
layer as $-\frac{\sigma}{c}\int G\cdot n\,(\kappa - \kappa(x_0))\,dS$: zero on a circle/sphere,
so the quadrature error scales with the deformation.

**Planar** (`planar.py`). $N$ points equispaced in $\alpha \in [0, 2\pi)$. The log of $G$ is
split as $\ln|\hat x| = \frac12\ln(4\sin^2\beta) + \ln\frac{|\hat x|}{2|\sin\beta|}$,
$\beta = (\alpha-\alpha_0)/2$:
the first term is integrated with Kress's weights (Kress, *Linear Integral Equations*, ch. 12:
$\int_0^{2\pi}\ln(4\sin^2\frac{t-\tau}{2})f\,d\tau \approx \sum_j R_j(t)f(t_j)$, exact for
trigonometric polynomials of degree $< N/2$), the smooth rest (diagonal $\ln s_\alpha$) and
$\hat x_i\hat x_j/|\hat x|^2$ (diagonal $t_it_j$) with the trapezoid rule. The double-layer kernel
is smooth: expanding about the source point $x$, $\hat x = s\,t + \frac{s^2}{2}\kappa n + O(s^3)$, so
$T_{ijk}n_k \to -2\kappa t_it_j$. All rules are spectrally accurate.

**Axisymmetric** (`axisymmetric.py`, `ring.py`). The generating curve $\theta\in[0,\pi]$ from
pole to pole carries $N$ points at $\theta_j = (j+\frac12)\pi/N$ (none on the axis); $r$ is odd
and $z$ even about the poles, so derivatives and interpolation are spectral on the 2N-periodic
extension. The azimuthal integrals are the ring kernels (Pozrikidis 1992, §2.4), written with
$v = 1-\cos\phi$ and the moments $V_{mp} = \int_0^{2\pi} v^p |\hat x|^{-m}\,d\phi$, which are
complete elliptic integrals $K, E$ of $k^2 = 4 r r_0/(\Delta z^2 + (r + r_0)^2)$
($K$ from `ellipkm1` of $m_1 = 1-k^2$; the trapezoid rule in $\phi$ where $k^2 < 0.3$). In powers
of $v$ every term of a kernel stays of the kernel's size as the target reaches the ring; in
powers of $\cos\phi$, terms of order $d^{-4}$ cancel to $\ln d$. The constant vector
$u_0 = u(x_0)$ (Cartesian, not the ring field $u_r e_r(\phi)$) with
$\mathrm{PV}\int T_{ijk}n_k\,dS = -4\pi\delta_{ij}$ turns the equation into

$$u(x_0) - \frac{1-\lambda}{8\pi}\int (u - u_0)\cdot T\cdot n\,dS
 = -\frac{\sigma}{8\pi}\int G\cdot n\,(\kappa-\kappa_0)\,dS,$$

whose integrands are bounded at the target ($O(d\ln d)$; the constant-vector part tends to
$12 n_r u_{0r}/r_0$). For every target the meridian integral is split at $\theta_i$ and each part
integrated by the tanh-sinh rule (Takahasi & Mori 1974), clustered at the log singularity and at
the poles, where for a target next to a pole the mirror image of the singularity lies just
outside the interval. Geometry, curvature and the unknown velocity are evaluated at those nodes
by trigonometric interpolation from the $N$ points: a Nyström discretisation with spectral
accuracy. The rule's step shrinks like $1/N$ (about $3.7N$ nodes per target): it has to resolve
every mode of the $N$-point interpolant, and with a step fixed in $N$ the highest modes near the
poles were integrated wrongly and made the discrete dynamics unstable from $N \approx 112$ on.
The cost is $O(N^3)$ in memory and time; $N \le 128$.

**Motion.** $dX/dt = (u\cdot n)\,n + T\,t$ with the tangential velocity of Hou, Lowengrub &
Shelley (J. Comput. Phys. 114 (1994) 312), $T = -\int_0^\alpha (U\kappa_1 s_\alpha - \langle
U\kappa_1 s_\alpha\rangle)$, which keeps the points equispaced in arclength and on the symmetry
axes ($a$, $b$: the points $\alpha = 0$, $\pi/2$ planar; spectral interpolation at $\theta = 0$,
$\pi/2$ axisymmetric). Time integration: scipy's Dormand–Prince 5(4) (`solve_ivp`, `RK45`) with
`rtol` and `atol = rtol/100`, D read from its dense output. The problem is only mildly stiff
(the fastest mode decays at a rate $\propto N$).

**Relaxation rate.** `relaxation_rate(times, D, geometry, t_min, t_max)` fits $\ln|\delta|$ by
least squares, $\delta$ = `lcverify.theory.retraction.shape_amplitude(D)`: $D$ planar,
$4D/(3-D)$ axisymmetric, which removes the kinematic $O(\delta)$ bias of $D = 3\delta/(4+\delta)$.
The dynamics' own nonlinearity is $O(\delta)$ axisymmetric (prolate and oblate drops are not
mirror images) and $O(\delta^2)$ planar; the table below fits $[2\tau, 5\tau]$ ($\delta$ from
about $1.8\times10^{-3}$ to $9\times10^{-5}$) and also gives the mean rate of $D_0 = \pm 0.01$,
which cancels the $O(\delta)$ term.
"""


def main():
    """Run all studies and write the markdown report."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=DOC, help="markdown file to write")
    args = parser.parse_args()
    t0 = time.perf_counter()
    parts = [FORMULATION.strip(), "", "## Convergence in the number of points", ""]
    parts.append(
        f"D at t = 1, 2, 4 from D0 = {D0_LARGE['planar']} (planar) / {D0_LARGE['axisymmetric']} "
        f"(axisymmetric), rtol = {RTOL_POINTS:.0e}. The change from N/2 to N falls faster than any "
        "power (spectral convergence) down to the time integrator's level (~1e-13); 'order' is "
        "log2 of the ratio of successive changes. Drift: max over t of abs(area or volume / exact - 1)."
    )
    for (geometry, lam), _ in N_LADDER.items():
        parts += ["", f"**{geometry}, lambda = {lam}**", "", points_table(geometry, lam)]
        print("points", geometry, lam, f"{time.perf_counter() - t0:.0f} s", flush=True)
    parts += ["", "## Convergence in the time tolerance", ""]
    parts.append(
        f"Same D0, lambda = 2 (the double layer on), N = {N_REF['planar']} planar / "
        f"{N_REF['axisymmetric']} axisymmetric; the change is against a run at rtol = {RTOL_REF:.0e}. "
        "'order per decade' = log10 of the ratio of successive changes (1 means error proportional "
        "to rtol)."
    )
    for geometry in ("planar", "axisymmetric"):
        parts += ["", f"**{geometry}**", "", tolerance_table(geometry, 2.0)]
        print("tolerance", geometry, f"{time.perf_counter() - t0:.0f} s", flush=True)
    parts += ["", "## Small-deformation relaxation times against theory", ""]
    parts.append(
        f"D0 = +0.01 and -0.01, N = {N_RATE['planar']} planar / {N_RATE['axisymmetric']} "
        f"axisymmetric, rtol = 1e-10, 51 samples on [0, 5 tau]; tau = 1/k with k from "
        f"`relaxation_rate` on [{RATE_WINDOW[0]:g} tau, {RATE_WINDOW[1]:g} tau]; 'pair' = 2/(k+ + k-). "
        "Theory: `retraction_time_planar` (tau = 1 + lambda, the n = 2 mode) and "
        "`retraction_time_axisymmetric` (tau = (2 lambda + 3)(19 lambda + 16)/(40 (lambda + 1)), "
        "Rallison 1984). Drift: max abs(area or volume / exact - 1) over both runs."
    )
    head = (
        "| geometry | lambda | tau theory | tau (D0 = +0.01) | rel. err | tau (D0 = -0.01) | rel. err "
        "| tau pair | rel. err | max abs drift |\n|---|---|---|---|---|---|---|---|---|---|"
    )
    rows = rate_rows("planar") + rate_rows("axisymmetric")
    print("rates", f"{time.perf_counter() - t0:.0f} s", flush=True)
    parts += ["", head, *rows, "", "**The residual is the nonlinearity, not the numerics.**", ""]
    parts.append(
        "Halving D0 (lambda = 1, rtol = 1e-11, same fit window) halves the error of the D0 > 0 fit "
        "(O(delta): axisymmetric) and quarters that of the pair and of the planar fit (O(delta^2)), "
        "down to the time integrator's level (~3e-8); N = 16 and 32 (axisymmetric) give the same "
        "digits."
    )
    parts += ["", amplitude_rows()]
    print("amplitudes", f"{time.perf_counter() - t0:.0f} s", flush=True)
    parts += ["", "## Reproduce", "", "```", COMMAND, "```", ""]
    parts.append(
        f"(This file was written by that command; {time.perf_counter() - t0:.0f} s on one core.) "
        "Fast tests: `tests/test_boundary_integral.py`."
    )
    args.out.write_text("\n".join(parts) + "\n")
    print("wrote", args.out)


if __name__ == "__main__":
    main()
