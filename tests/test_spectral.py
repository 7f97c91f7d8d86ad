"""The pseudo-spectral Q-tensor solver (reference_solver.spectral): its terms against the model's
(lcverify.model.nematic), spectral accuracy on a manufactured solution, the order of ETDRK4,
the energy law with and without backflow, the uniform-shear ODE against lcverify.theory.shear,
the defect pair's symmetries, and input validation. Measurements: docs/spectral_solver.md."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import simpson

from lcverify import model as m
from lcverify.model import nematic as nm
from lcverify.model import tensor as T
from lcverify.theory import shear as theory
from reference_solver.spectral import defects, shear, stokes
from reference_solver.spectral import qtensor as qt
from reference_solver.spectral.grid import Grid
from reference_solver.spectral.integrator import ETDRK4, integrate, steps_for
from reference_solver.spectral.manufactured import SYMBOLS, Manufactured, symbolic_sources
from reference_solver.spectral.system import BerisEdwards

P = qt.defect_units()


def _model_coefficients(p):
    return (
        m.preset("qiu2021-planar")
        .coefficients()
        .with_(A=p.A, B=p.B, C=p.C, L1=p.L1, Gamma=p.Gamma, xi=p.xi, W=0.0)
    )


def _smooth_q(grid, scale=1.0):
    X, Y = 2 * np.pi * grid.X / grid.lx, 2 * np.pi * grid.Y / grid.ly
    return scale * np.array(
        [0.3 * np.cos(X) + 0.1 * np.sin(X + Y), 0.25 * np.sin(X) * np.cos(Y), 0.2 * np.cos(2 * Y) + 0.1]
    )


# --- the terms against lcverify.model --------------------------------------------------------


def test_terms_match_the_model_pointwise():
    rng = np.random.default_rng(3)
    p = qt.defect_units(xi=0.7)
    c = _model_coefficients(p)
    for _ in range(5):
        q, h = rng.normal(size=3) * 0.4, rng.normal(size=3)
        Q, H = qt.embed(q[:, None])[..., 0], qt.embed(h[:, None])[..., 0]
        Qm = T.embed_planar(*q)
        g = np.zeros((3, 3))
        g[:2, :2] = rng.normal(size=(2, 2))
        g[1, 1] = -g[0, 0]  # divergence free
        dQ = [qt.embed(rng.normal(size=(3, 1)))[..., 0] for _ in range(2)] + [np.zeros((3, 3))]
        assert np.allclose(qt.ldg_field(Q, p), np.array(nm.ldg_molecular_field(Qm, c), float), atol=1e-14)
        assert np.allclose(qt.corotation(g, Q, p.xi), np.array(nm.corotation(g.tolist(), Qm, 1.0, c), float))
        tau_model = nm.nematic_stress(1.0, Qm, H.tolist(), [d.tolist() for d in dQ], [0.0] * 3, c, "planar")
        tau = qt.order_stress(Q, H, p.xi)[:2, :2] + qt.ericksen_stress(dQ[0], dQ[1], p.L1)
        assert np.allclose(tau, np.array(tau_model, float)[:2, :2], atol=1e-13)
        # the order stress is the adjoint of the co-rotation: tau_S : grad v = -H : S
        assert math.isclose(
            float(np.sum(qt.order_stress(Q, H, p.xi) * g)), -float(np.sum(H * qt.corotation(g, Q, p.xi)))
        )
        f_ldg = qt.ldg_energy_density(Q, p)
        f_model = float(m.ldg_energy_density(Qm, c))
        assert math.isclose(float(f_ldg), f_model, rel_tol=1e-13, abs_tol=1e-15)


# --- grid and Stokes -------------------------------------------------------------------------


def test_grid_derivatives_and_quadrature_are_exact_for_the_band():
    g = Grid(24, 16, 3.0, 2.0, x0=-1.0, y0=0.5)
    a, b = 2 * np.pi / 3.0, 2 * np.pi / 2.0
    f = np.sin(3 * a * (g.X + 1.0)) * np.cos(2 * b * (g.Y - 0.5))
    fh = g.fft(f)
    dfx = 3 * a * np.cos(3 * a * (g.X + 1.0)) * np.cos(2 * b * (g.Y - 0.5))
    assert np.allclose(g.ifft(g.dx(fh)), dfx, atol=1e-12)
    assert np.allclose(g.ifft(g.laplacian(fh)), -((3 * a) ** 2 + (2 * b) ** 2) * f, atol=1e-11)
    assert math.isclose(g.spectral_norm2(fh), float(g.integrate(f * f)), rel_tol=1e-12)
    assert math.isclose(float(g.integrate(f * f)), 3.0 * 2.0 / 4, rel_tol=1e-12)
    xs = g.x + 0.1 * g.hx
    row = np.sin(3 * a * (xs + 1.0)) * np.cos(2 * b * (g.y[3] - 0.5))
    assert np.allclose(g.sample_row(f[:, 3], xs), row, atol=1e-12)
    kept = g.dealias(np.ones(g.spectral_shape))
    assert kept[7, 0] == 1 and kept[8, 0] == 0 and kept[0, 5] == 1 and kept[0, 6] == 0


def test_stokes_velocity_is_divergence_free_and_balances_the_force():
    g = Grid(32, 32, 2 * np.pi, 2 * np.pi)
    f = np.array([np.sin(g.Y) * np.cos(2 * g.X), np.cos(g.X + g.Y)])
    vh = stokes.solve(g, g.fft(f), eta=2.0)
    assert np.abs(g.ifft(g.dx(vh[0]) + g.dy(vh[1]))).max() < 1e-13
    r = 2.0 * g.laplacian(vh) + g.dealias(g.fft(f))  # = grad p: curl free
    assert np.abs(g.ifft(g.dx(r[1]) - g.dy(r[0]))).max() < 1e-12
    assert np.abs(g.ifft(vh).mean(axis=(1, 2))).max() < 1e-15


def test_force_and_stress_forms_give_the_same_flow():
    g = Grid(64, 64, 2 * np.pi, 2 * np.pi)
    q = _smooth_q(g, 1.5)
    v = {}
    for form in stokes.ERICKSEN_FORMS:
        s = BerisEdwards(g, P, backflow=True, ericksen=form)
        v[form] = g.ifft(s.velocity(0.0, s.state(q)))
    assert np.abs(v["force"]).max() > 1e-2
    assert np.abs(v["force"] - v["stress"]).max() < 1e-12


# --- energy law ---------------------------------------------------------------------------------


@pytest.mark.parametrize("backflow", [False, True])
def test_semi_discrete_energy_law_holds_to_round_off(backflow):
    """dF/dt along the discrete right-hand side is -D, for an under-resolved random state too.
    F is a quartic polynomial in the state, so the centred difference with Richardson's
    extrapolation in eps is exact up to round-off. With the "stress" form of the distortion stress
    the law holds only to the spatial error (5e-4 of D here)."""
    g = Grid(16, 16, 8.0, 8.0)
    q = np.random.default_rng(1).normal(size=(3, 16, 16)) * 0.3
    residual = {}
    for form in stokes.ERICKSEN_FORMS:
        s = BerisEdwards(g, P, backflow=backflow, ericksen=form)
        qh = s.state(q)
        r = s.rate(0.0, qh)

        def centred(eps, s=s, qh=qh, r=r):
            return (s.energy(qh + eps * r)["F"] - s.energy(qh - eps * r)["F"]) / (2 * eps)

        dF = (4.0 * centred(5e-4) - centred(1e-3)) / 3.0
        D = s.dissipation(0.0, qh)
        assert (D["D_visc"] > 0.01 * D["D"]) if backflow else (D["D_visc"] == 0.0)
        residual[form] = abs(dF + D["D"]) / D["D"]
    assert residual["force"] < 1e-12
    if backflow:
        assert residual["stress"] > 1e-6
    else:
        assert residual["stress"] < 1e-12


def test_semi_discrete_energy_law_with_inertia():
    """With rho > 0 the velocity is part of the state and F includes F_kin = rho/2 int |v|^2."""
    g = Grid(16, 16, 8.0, 8.0)
    rng = np.random.default_rng(2)
    s = BerisEdwards(g, P, backflow=True, density=0.1)
    uh = s.state(rng.normal(size=(3, 16, 16)) * 0.3, rng.normal(size=(2, 16, 16)))
    r = s.rate(0.0, uh)

    def centred(eps):
        return (s.energy(uh + eps * r)["F"] - s.energy(uh - eps * r)["F"]) / (2 * eps)

    dF = (4.0 * centred(5e-4) - centred(1e-3)) / 3.0
    D = s.dissipation(0.0, uh)
    assert s.energy(uh)["F_kin"] > 0 and D["D_visc"] > 0.01 * D["D"]
    assert abs(dF + D["D"]) < 1e-12 * D["D"]


def test_small_density_tends_to_creeping_flow():
    g = Grid(32, 32, 4 * np.pi, 4 * np.pi)
    creeping = BerisEdwards(g, P, backflow=True)
    qh = creeping.state(_smooth_q(g, 1.5))
    v_stokes = g.ifft(creeping.velocity(0.0, qh))
    gaps = []
    for rho in (1e-2, 1e-3):
        s = BerisEdwards(g, P, backflow=True, density=rho)
        _, uh = integrate(s, s.state(g.ifft(qh)), 0.0, 0.05, 0.005)
        ref = BerisEdwards(g, P, backflow=True)
        _, qref = integrate(ref, qh, 0.0, 0.05, 0.005)
        gaps.append(np.abs(g.ifft(uh[3:]) - g.ifft(ref.velocity(0.05, qref))).max() / np.abs(v_stokes).max())
    assert gaps[1] < 0.02 and gaps[0] / gaps[1] > 5.0  # O(rho) once the initial layer has passed


@pytest.mark.parametrize("backflow", [False, True])
def test_energy_decays_and_the_budget_closes_at_fourth_order(backflow):
    g = Grid(32, 32, 4 * np.pi, 4 * np.pi)
    s = BerisEdwards(g, P, backflow=backflow)
    qh0 = s.state(_smooth_q(g))
    residual = []
    for dt in (0.05, 0.025):
        t, F, D = [], [], []

        def log(tt, u, t=t, F=F, D=D):
            t.append(tt)
            F.append(s.energy(u)["F"])
            D.append(s.dissipation(tt, u)["D"])

        integrate(s, qh0, 0.0, 1.0, dt, log)
        assert np.all(np.diff(F) < 0)
        dissipated = simpson(D, x=t)
        residual.append(abs(F[-1] - F[0] + dissipated) / dissipated)
    assert residual[0] < 1e-2
    assert residual[0] / residual[1] > 8.0  # fourth order: 16 asymptotically


# --- manufactured solution -------------------------------------------------------------------------


def _mms_error(mf, n, dt, t_end, backflow=False):
    g = Grid(n, n, 2 * np.pi, 2 * np.pi)
    s = BerisEdwards(g, mf.params, backflow=backflow, source=mf.source(g.X, g.Y))
    _, qh = integrate(s, s.state(mf.q(g.X, g.Y, 0.0)), 0.0, t_end, dt)
    return float(np.abs(s.nodal(qh) - mf.q(g.X, g.Y, t_end)).max())


def test_manufactured_solution_converges_spectrally():
    mf = Manufactured(P, backflow=False)
    ns = (16, 24, 32, 48)
    errors = [_mms_error(mf, n, 0.005, 0.25) for n in ns]
    rate = -np.polyfit(ns, np.log(errors), 1)[0]
    assert errors[-1] < 1e-8
    assert all(b < a / 10 for a, b in zip(errors, errors[1:]))
    assert rate > 0.3  # error ~ exp(-rate n): exponential in the number of modes


def test_etdrk4_is_fourth_order_on_the_manufactured_solution():
    mf = Manufactured(P, backflow=False)
    errors = [_mms_error(mf, 48, dt, 1.0) for dt in (0.2, 0.1, 0.05)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all((orders > 3.6) & (orders < 4.4)), orders


@pytest.mark.slow  # 13 s: the sympy source of the coupled system
def test_manufactured_solution_with_backflow_converges_spectrally():
    """The flow sources (s_v of eq. 21's stress differentiated symbolically) make the computed flow
    and Q converge to the exact ones; the compiled source is checked against substitution (the
    reason: :func:`reference_solver.spectral.manufactured._cse`)."""
    mf = Manufactured(P, backflow=True)
    _, sv = symbolic_sources(P, True)
    point = (0.3, 1.1, 0.2)
    exact = [float(e.subs(dict(zip(SYMBOLS, point)))) for e in sv]
    compiled = mf.source(np.array([point[0]]), np.array([point[1]]))(point[2])[1][:, 0]
    assert np.allclose(compiled, exact, rtol=1e-12, atol=1e-14)
    errors = [_mms_error(mf, n, 0.005, 0.25, backflow=True) for n in (16, 32, 48)]
    assert errors[-1] < 1e-8
    assert all(b < a / 100 for a, b in zip(errors, errors[1:]))


# --- uniform shear ---------------------------------------------------------------------------------


def test_shear_aligning_nematic_settles_at_the_leslie_angle():
    p = qt.defect_units(xi=1.0)
    diffs = []
    for rate in (1e-2, 1e-3):
        th, q = shear.steady_angle(p, rate, 60.0 / rate)
        diffs.append(th - theory.leslie_angle(p.xi, q, rate))
    # the theory freezes q and uniaxiality, which shear changes by O(gdot / (Gamma |A|)); the
    # measured difference is -6.5e-3 gdot (docs/spectral_solver.md)
    assert abs(diffs[0]) < 1e-2 * 1e-2
    assert 8.0 < diffs[0] / diffs[1] < 12.0


def test_shear_tumbling_period_matches_theory():
    p = qt.defect_units(xi=0.6)
    rel = []
    for rate in (1e-1, 1e-2):
        period, _ = shear.tumbling_period(p, rate, periods=1)
        rel.append(period / theory.tumbling_period(p.xi, p.q_e, rate) - 1.0)
    # the difference is O(gdot^2): measured -1.5e-3 gdot^2 (docs/spectral_solver.md)
    assert abs(rel[1]) < 1e-6
    assert 80.0 < rel[0] / rel[1] < 120.0


# --- the defect pair -------------------------------------------------------------------------------


def test_periodic_pair_angle_is_periodic_and_tends_to_free_space_near_the_pair():
    rng = np.random.default_rng(0)
    X, Y = rng.uniform(-12, 12, 200), rng.uniform(-12, 12, 200)

    def director(th):
        return np.array([np.cos(2 * th), np.sin(2 * th)])

    a = director(defects.periodic_angle(X, Y, 4.0, 12.0))
    assert np.abs(a - director(defects.periodic_angle(X + 24.0, Y, 4.0, 12.0))).max() < 1e-9
    assert np.abs(a - director(defects.periodic_angle(X, Y - 24.0, 4.0, 12.0))).max() < 1e-9
    # on circles of radius 1 about the cores the images change the director by O((d0/L)^2)
    s = np.linspace(0.0, 2 * np.pi, 64, endpoint=False)
    Xc, Yc = np.concatenate([2 + np.cos(s), -2 + np.cos(s)]), np.concatenate([np.sin(s)] * 2)
    gap = [
        np.abs(
            director(defects.periodic_angle(Xc, Yc, 4.0, L)) - director(defects.free_space_angle(Xc, Yc, 4.0))
        ).max()
        for L in (12.0, 24.0)
    ]
    assert gap[0] < 0.05 and 3.5 < gap[0] / gap[1] < 4.5  # measured 0.021 and 3.9


@pytest.mark.parametrize("backflow", [False, True])
def test_small_pair_annihilates_with_the_expected_symmetry(backflow):
    r = defects.run_pair(48, 0.1, d0=4.0, backflow=backflow)
    assert math.isfinite(r["t_ann"]) and r["mirror_Qxy_max"] < 1e-12
    if backflow:
        assert r["speed_ratio"] > 1.0 and r["x_meet"] < 0.0
    else:
        assert abs(r["speed_ratio"] - 1.0) < 1e-9 and abs(r["x_meet"]) < 1e-9


@pytest.mark.slow
def test_pair_annihilation_time_is_converged():
    """Q alone, d0 = 10: the annihilation time on 192^2 and 288^2 modes (docs/spectral_solver.md)."""
    t = [defects.run_pair(n, 0.1)["t_ann"] for n in (192, 288)]
    assert abs(t[0] / t[1] - 1.0) < 1e-4


# --- input validation ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "make, name",
    [
        (lambda: Grid(5, 8, 1.0, 1.0), "nx"),
        (lambda: Grid(8, 2, 1.0, 1.0), "ny"),
        (lambda: Grid(8, 8, 0.0, 1.0), "lx"),
        (lambda: Grid(8, 8, 1.0, math.inf), "ly"),
        (lambda: qt.NematicParameters(L1=0.0), "L1"),
        (lambda: qt.NematicParameters(B=1.0), "B"),
        (lambda: qt.NematicParameters(A=2.0), "A"),
        (lambda: qt.NematicParameters(eta=math.nan), "eta"),
        (lambda: ETDRK4(np.zeros(3), -0.1), "dt"),
        (lambda: steps_for(0.0, 1.0, 0.3), "whole number"),
        (lambda: BerisEdwards(Grid(8, 8, 1.0, 1.0), P, ericksen="weak"), "ericksen"),
        (lambda: BerisEdwards(Grid(8, 8, 1.0, 1.0), P).state(np.zeros((2, 8, 8))), "shape"),
        (lambda: BerisEdwards(Grid(8, 8, 1.0, 1.0), P, density=0.1), "density"),
        (lambda: BerisEdwards(Grid(8, 8, 1.0, 1.0), P, backflow=True, density=-1.0), "density"),
        (lambda: stokes.solve(Grid(8, 8, 1.0, 1.0), np.zeros((2, 8, 5)), 0.0), "eta"),
        (lambda: defects.pair_grid(32, 3.0), "d0"),
        (lambda: defects.initial_q(Grid(8, 8, 1.0, 1.0), 4.0, 0.8, "lattice"), "initial"),
        (lambda: shear.integrate_uniform(P, 0.0, 1.0), "shear_rate"),
        (lambda: shear.tumbling_period(qt.defect_units(xi=1.0), 0.01), "xi"),
    ],
)
def test_bad_input_is_refused_naming_the_parameter(make, name):
    with pytest.raises(ValueError, match=name):
        make()
