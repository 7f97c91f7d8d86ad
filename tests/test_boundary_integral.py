"""The boundary-integral reference for Stokes drop relaxation (reference_solver.boundary_integral).

Operators against exact identities, ring kernels against direct azimuthal sums, spectral
convergence in N, area/volume conservation, the small-deformation relaxation times against
lcverify.theory.retraction, and input validation. Tolerances come from the measured tables in
docs/boundary_integral.md (scripts/boundary_integral_convergence.py); each test names its margin.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from lcverify.theory.retraction import retraction_time_axisymmetric, retraction_time_planar
from reference_solver.boundary_integral import (
    AxisymmetricDrop,
    PlanarDrop,
    deformation_history,
    relax,
    relaxation_rate,
    ring,
    spectral,
)

THEORY = {"planar": retraction_time_planar, "axisymmetric": retraction_time_axisymmetric}


# ---- quadrature rules and kernels ---------------------------------------------------------------
def test_kress_weights_integrate_the_periodic_log_exactly():
    N = 16
    t = 2 * np.pi * np.arange(N) / N
    R = spectral.kress_log_weights(N)
    for m in range(1, N // 2):  # int ln(4 sin^2(tau/2)) cos(m tau) = -2 pi / m
        assert R @ np.cos(m * t) == pytest.approx(-2 * np.pi / m, abs=1e-13)
    assert R @ np.ones(N) == pytest.approx(0.0, abs=1e-13)


def test_fejer_and_tanh_sinh_rules():
    N = 12
    theta = (np.arange(N) + 0.5) * np.pi / N
    W = spectral.fejer_weights(N)
    for m in range(1, N + 1):  # sin(m theta) = sin(theta) U_{m-1}(cos theta): exact for m <= N
        assert W @ np.sin(m * theta) == pytest.approx((1 - (-1) ** m) / m, abs=1e-14)
    x, w = spectral.tanh_sinh(1 / 12, 1e-15)
    assert w @ (np.log(x) * np.cos(3 * x)) == pytest.approx(
        quad(lambda s: np.log(s) * np.cos(3 * s), 0, 1)[0]
    )


@pytest.mark.parametrize("dz, r, r0", [(0.3, 0.6, 0.6), (0.5, 0.2, 0.9), (1.0, 0.05, 1.0), (0.02, 0.3, 0.31)])
def test_ring_moments_match_direct_quadrature(dz, r, r0):
    orders = ring.SL_ORDERS + ring.DL_ORDERS
    V = ring.moments(np.array([dz]), np.array([r - r0]), np.array([r0]), orders)
    for m, p in orders:

        def f(ph, m=m, p=p):
            return (1 - np.cos(ph)) ** p / (dz * dz + r * r + r0 * r0 - 2 * r * r0 * np.cos(ph)) ** (m / 2)

        exact = 2 * quad(f, 0, np.pi, points=[1e-3, 1e-2, 0.1], limit=400, epsabs=0, epsrel=1e-13)[0]
        assert V[m, p][0] == pytest.approx(exact, rel=1e-11)


def test_ring_kernels_match_the_azimuthal_sum_of_the_3d_kernels():
    z0, r0, z, r, nr, nz = 0.1, 0.8, 0.5, 0.6, 0.6, 0.8
    phi = 2 * np.pi * np.arange(4000) / 4000
    x = np.stack([r * np.cos(phi), r * np.sin(phi), np.full_like(phi, z)], 1)
    xh = x - np.array([r0, 0.0, z0])
    d = np.linalg.norm(xh, axis=1)
    e_r = np.stack([np.cos(phi), np.sin(phi), 0 * phi], 1)
    e_z = np.broadcast_to([0.0, 0.0, 1.0], e_r.shape)
    n = nr * e_r + nz * e_z
    out = (np.array([1.0, 0, 0]), np.array([0, 0, 1.0]))  # e_r(x_0), e_z
    M = np.empty((2, 2))
    Q = np.empty((2, 2))
    for b, g in enumerate((e_r, e_z)):
        Gg = g / d[:, None] + xh * (np.sum(xh * g, 1) / d**3)[:, None]
        Tg = -6 * xh * (np.sum(xh * g, 1) * np.sum(xh * n, 1) / d**5)[:, None]
        for a in range(2):
            M[a, b] = r * (2 * np.pi / phi.size) * np.sum(Gg @ out[a])
            Q[a, b] = r * (2 * np.pi / phi.size) * np.sum(Tg @ out[a])
    Tc = -6 * xh * ((xh @ out[0]) * np.sum(xh * n, 1) / d**5)[:, None]  # the constant vector e_r(x_0)
    QD = Q[:, 0] - r * (2 * np.pi / phi.size) * np.array([np.sum(Tc @ o) for o in out])
    M_ring = ring.single_layer_kernel(np.array(z - z0), np.array(r - r0), np.array(r0))
    Q_ring, QD_ring = ring.double_layer_kernel(np.array(z - z0), np.array(r - r0), np.array(r0), nr, nz)
    np.testing.assert_allclose(M_ring, M, atol=1e-13)
    np.testing.assert_allclose(Q_ring, Q, atol=1e-13)
    np.testing.assert_allclose(QD_ring, QD, atol=1e-13)


def test_constant_vector_part_of_the_ring_double_layer_tends_to_its_limit():
    r0, nr, nz = 0.7, math.cos(0.3), math.sin(0.3)
    for d in (1e-4, 1e-6):  # along the tangent (-n_z, n_r): QD -> (12 n_r / r0, 0), O(d ln d) away
        _, QD = ring.double_layer_kernel(np.array(d * nr), np.array(-d * nz), np.array(r0), nr, nz)
        bound = 20 * d * math.log(1 / d)
        assert QD[0] == pytest.approx(12 * nr / r0, rel=bound)
        assert abs(QD[1]) < bound


# ---- boundary-integral identities -----------------------------------------------------------------
def test_planar_operators_reproduce_the_exterior_stokeslet_flow():
    # exterior flow of a 2D Stokeslet g at y inside: u/2 = -1/(4 pi) int f.G + 1/(4 pi) PV int u.T.n
    drop = PlanarDrop(0.5, 128)
    X = drop.initial_shape(0.3)
    s, t, n, kappa = drop.frame(X)
    y, g = np.array([0.1, 0.2]), np.array([0.3, -0.7])
    r = X - y
    d = np.hypot(r[:, 0], r[:, 1])
    u = (-np.log(d)[:, None] * g + r * (r @ g)[:, None] / d[:, None] ** 2) / (4 * np.pi)
    f = -r * ((r @ g) * np.sum(r * n, 1) / d**4)[:, None] / np.pi
    DL = (drop.double_layer_matrix(X) @ u.reshape(-1)).reshape(-1, 2) / (4 * np.pi)
    SL = -drop.stokeslet_integral(X, f) / (4 * np.pi)
    np.testing.assert_allclose(SL + DL, u / 2, atol=1e-13)
    K = drop.double_layer_matrix(X).reshape(128, 2, 128, 2).sum(axis=2) / (4 * np.pi)
    np.testing.assert_allclose(K, np.broadcast_to(-0.5 * np.eye(2), K.shape), atol=1e-13)


@pytest.mark.parametrize("N", [8, 32])
def test_sphere_double_layer_of_the_normal_and_zero_single_layer(N):
    # the flow x/|x|^3 outside the unit sphere: u = n, f = -4 n, so PV int n.T.n dS / (8 pi) = n/2
    drop = AxisymmetricDrop(0.5, N)
    X = drop.initial_shape(0.0)
    frame = drop.frame(X)
    n = frame[2]
    B = drop.double_layer_operator(X, frame)
    DL = (B @ n.reshape(-1)).reshape(N, 2) / (8 * np.pi) - n / 2
    np.testing.assert_allclose(DL, n / 2, atol=1e-13)
    assert np.abs(drop.single_layer(X, frame)).max() < 1e-14
    assert np.abs(drop.velocity(X)).max() < 1e-14


def test_axisymmetric_velocity_converges_spectrally():
    # U = u.n of the D0 = 0.17 spheroid, interpolated to fixed theta; measured changes 1.5e-4 (8 -> 16),
    # 9.9e-8 (16 -> 32 is below 1e-6, a factor > 1000): assert a factor 100
    thetas = np.array([0.0, 0.3, np.pi / 2, 2.0])
    vals = []
    for N in (8, 16, 32):
        drop = AxisymmetricDrop(0.5, N)
        X = drop.initial_shape(0.17)
        frame = drop.frame(X)
        U = np.sum(drop.velocity(X, frame) * frame[2], axis=1)
        vals.append(spectral.interpolate(np.concatenate([U, U[::-1]]), thetas, 0.5 * np.pi / N))
    d1, d2 = np.abs(vals[1] - vals[0]).max(), np.abs(vals[2] - vals[1]).max()
    assert d1 < 1e-2 and d2 < d1 / 100


# ---- relaxation -------------------------------------------------------------------------------------
@pytest.mark.parametrize("geometry, tol", [("planar", 1e-14), ("axisymmetric", 1e-10)])
def test_initial_shape_has_the_deformation_and_the_size_of_the_unit_drop(geometry, tol):
    # planar: a and b are nodes; axisymmetric: interpolated at theta = 0 and pi/2, and the volume is a
    # quadrature; measured at N = 32, D0 = 0.2: D 5.3e-11 and volume 2.8e-11 off (2e-16 at N = 64),
    # planar area 2.1e-11 off
    r = relax(geometry, 0.2, 1.0, [0.0], n_points=32)
    size = math.pi if geometry == "planar" else 4 * math.pi / 3
    assert r.D[0] == pytest.approx(0.2, abs=tol)
    assert r.size[0] == pytest.approx(size, rel=1e-10)
    drop = PlanarDrop(1.0, 32) if geometry == "planar" else AxisymmetricDrop(1.0, 32)
    s = drop.frame(r.shapes[0])[0]  # equispaced in arclength
    assert np.ptp(s) < 1e-3 * s.mean()


@pytest.mark.parametrize(
    "geometry, Ns, lam, ratio",
    # measured max_t changes (t = 1, 2; docs/boundary_integral.md): planar lam 2: 7.0e-5 then 5.5e-8
    # (x1300); axisymmetric lam 1: 3.6e-4 then 2.0e-6 (x170): assert a factor 50
    [("planar", (16, 32, 64), 2.0, 50.0), ("axisymmetric", (8, 16, 32), 1.0, 50.0)],
)
def test_deformation_converges_in_the_number_of_points(geometry, Ns, lam, ratio):
    D0 = 0.2 if geometry == "planar" else 0.17
    D = [deformation_history(geometry, D0, lam, [0.0, 1.0, 2.0], n_points=N, rtol=1e-11)[1:] for N in Ns]
    d1, d2 = np.abs(D[1] - D[0]).max(), np.abs(D[2] - D[1]).max()
    assert d2 < d1 / ratio
    assert d2 < 1e-5


@pytest.mark.parametrize("geometry", ["planar", "axisymmetric"])
def test_area_and_volume_are_conserved(geometry):
    # max over t in [0, 4] of abs(area or volume / exact - 1), N = 32, rtol 1e-10; measured: planar
    # 5.2e-12 (D0 0.17, lam 2) and 8.1e-13 (D0 0.01, lam 0.5), axisymmetric 2.8e-12 and 3.5e-13 (at
    # N = 16 the volume quadrature's own error on the D0 = 0.17 spheroid, 2e-7, dominates): assert 5e-11
    for D0, lam in ((0.17, 2.0), (0.01, 0.5)):
        r = relax(geometry, D0, lam, np.linspace(0, 4, 9), n_points=32, rtol=1e-10)
        assert np.abs(r.size_drift).max() < 5e-11


def _tau(geometry, D0, lam, N):
    tau = THEORY[geometry](lam)
    t = np.linspace(0.0, 5 * tau, 51)
    D = deformation_history(geometry, D0, lam, t, n_points=N, rtol=1e-10)
    return 1.0 / relaxation_rate(t, D, geometry, 2 * tau, 5 * tau), tau


@pytest.mark.parametrize("lam", [1.0, 2.0])
def test_planar_relaxation_time_matches_small_deformation_theory(lam):
    # tau = 1 + lam (retraction_time_planar, n = 2). Measured at D0 = 0.01, fit [2 tau, 5 tau], N = 32
    # or 64: +5.6e-7 for lam 0.5, 1, 2 (the O(delta^2) nonlinearity); tolerance 5e-6, margin 9x
    tau_bi, tau = _tau("planar", 0.01, lam, 32)
    assert tau_bi == pytest.approx(tau, rel=5e-6)


@pytest.mark.parametrize("lam", [1.0, 0.5])
def test_axisymmetric_relaxation_time_matches_small_deformation_theory(lam):
    # tau = (2 lam + 3)(19 lam + 16)/(40 (lam + 1)) (Rallison 1984). Measured at D0 = +-0.01, fit
    # [2 tau, 5 tau], N = 16 or 32: D0 = +0.01 alone +2.8e-4 / +2.9e-4 (lam 1 / 0.5; the O(delta)
    # nonlinearity), tolerance 1e-3 (the 0.1 % target, margin 3.4x); the mean rate of +-0.01 +3.5e-6 /
    # +3.6e-6, tolerance 2e-5 (margin 5x)
    tau_p, tau = _tau("axisymmetric", 0.01, lam, 16)
    tau_m, _ = _tau("axisymmetric", -0.01, lam, 16)
    assert tau_p == pytest.approx(tau, rel=1e-3)
    assert 2.0 / (1 / tau_p + 1 / tau_m) == pytest.approx(tau, rel=2e-5)


def test_relaxation_rate_recovers_an_exponential_and_refuses_bad_windows():
    t = np.linspace(0, 5, 21)
    delta = 0.01 * np.exp(-t / 2.1875)
    D = 3 * delta / (4 + delta)
    assert relaxation_rate(t, D, "axisymmetric") == pytest.approx(1 / 2.1875, rel=1e-12)
    assert relaxation_rate(t, -0.01 * np.exp(-t / 2), "planar") == pytest.approx(0.5, rel=1e-12)
    with pytest.raises(ValueError, match="fewer than 3"):
        relaxation_rate(t, D, "planar", 4.6, 5.0)
    with pytest.raises(ValueError, match="one sign"):
        relaxation_rate(t, np.cos(t), "planar")
    with pytest.raises(ValueError, match="shape"):
        relaxation_rate(t, D[:-1], "planar")


# ---- validation ----------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"geometry": "spherical"}, "geometry"),
        ({"D0": 0.5}, "D0"),
        ({"D0": float("nan")}, "D0"),
        ({"viscosity_ratio": 0.05}, "viscosity_ratio"),
        ({"viscosity_ratio": 20.0}, "viscosity_ratio"),
        ({"viscosity_ratio": "1"}, "viscosity_ratio"),
        ({"n_points": 30}, "n_points"),
        ({"n_points": 8}, "n_points"),
        ({"n_points": 2048}, "n_points"),
        ({"geometry": "axisymmetric", "n_points": 256}, "n_points"),
        ({"geometry": "axisymmetric", "n_points": 4.0}, "n_points"),
        ({"rtol": 0.0}, "rtol"),
        ({"rtol": 0.1}, "rtol"),
        ({"times": [1.0, 0.5]}, "times"),
        ({"times": [-1.0, 0.5]}, "times"),
        ({"times": []}, "times"),
    ],
)
def test_bad_input_is_refused_with_the_parameter_named(kwargs, name):
    args = {"geometry": "planar", "D0": 0.1, "viscosity_ratio": 1.0, "times": [0.0, 1.0], "n_points": 32}
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        deformation_history(**args)


@pytest.mark.slow
def test_axisymmetric_run_at_128_points_is_stable_and_agrees_with_64():
    # with a tanh-sinh step fixed in N (1/12) the discrete dynamics has modes near the poles growing at
    # rate ~36 (N = 128, lam = 1): this run then stalls ("required step size is less than spacing").
    # Measured change 64 -> 128 at rtol 1e-9: 8e-10 (the time integrator's level); assert 1e-8
    t = [0.0, 1.0, 2.0]
    D = [deformation_history("axisymmetric", 0.17, 1.0, t, n_points=N, rtol=1e-9) for N in (64, 128)]
    np.testing.assert_allclose(D[1], D[0], atol=1e-8)
