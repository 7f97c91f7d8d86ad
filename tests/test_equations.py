"""The equations of lcverify.model.equations through the solvers' reduction.

Each equation is evaluated twice on the same manufactured fields: on the 3D Cartesian lift
(sympy, :mod:`lcverify.manufactured.geometry`, read back in the reduced frame) and on the reduced 3D
tensors a finite-element backend builds from the fields' values and (x0, x1)-derivatives
(``reference_solver.common.reduced``, with the axisymmetric hoop entries). Both R and the flux
must agree: a wrong hoop entry or a frame mix-up in the reduction fails here, whatever the
equations say.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from lcverify import model as m
from lcverify.manufactured import calculus as C
from lcverify.manufactured import catalogue
from lcverify.manufactured.calculus import TIME
from lcverify.manufactured.geometry import S0, S1, resolve_geometry
from lcverify.model import equations
from lcverify.model.algebra import sympy_algebra
from lcverify.model.terms import Terms
from reference_solver.common import reduced

POINTS = (np.array([0.23, 0.61, 0.87]), np.array([0.31, 0.52, 0.74]), 0.4)
#: the axisymmetric reduced frame (r, z, theta) is Cartesian (x, z, y) on the plane y = 0
FRAME = {"planar": (0, 1, 2), "axisymmetric": (0, 2, 1)}


def _coefficients():
    return (
        m.preset("qiu2021-planar")
        .coefficients()
        .with_(eps=0.3, gamma=0.05, lam=0.3, rho_n=3.0, eta_n=4.0, g=1.0, L1=0.5, Gamma=2.0, W=0.7, xi=0.6)
    )


def _numeric(expr):
    fn = sp.lambdify((S0, S1, TIME), expr, "numpy")
    x0, x1, t = POINTS
    return np.broadcast_to(np.asarray(fn(x0, x1, t), dtype=float), x0.shape)


def _read(obj, G, geometry):
    """A 3D Cartesian scalar, vector, tensor or third-order tensor read in the reduced frame."""
    idx = FRAME[geometry]
    if isinstance(obj, list):
        return [_read(obj[idx[k]], G, geometry) for k in range(3)]
    return _numeric(G.read_scalar(sp.sympify(obj)))


def _cartesian(f, G, c, terms, anchoring):
    phi, v, p, Q = G.lift_scalar(f.phi), G.lift_vector(f.v), G.lift_scalar(f.p), G.lift_tensor(f.Q)
    H = G.lift_tensor(f.H)
    mu = G.lift_scalar(f.mu)
    grad_phi, grad_v, grad_Q = C.grad_scalar(phi), C.grad_vector(v), C.grad_tensor(Q)
    model = dict(
        c=c, terms=terms, anchoring=anchoring, threshold=m.PAPER_THRESHOLD, out_of_plane=G.out_of_plane()
    )
    g = G.lift_vector((sp.Integer(0), sp.Float(-c.g)))
    alg = {"alg": sympy_algebra}
    dQ = C.time_derivative(Q)
    return {
        "momentum": equations.momentum(
            C.time_derivative(v), v, grad_v, p, phi, grad_phi, mu, Q, grad_Q, H, g, **model, **alg
        ),
        "order_parameter": equations.order_parameter(
            dQ, v, grad_v, Q, grad_Q, phi, grad_phi, H, **model, **alg
        ),
        "order_parameter_H_inserted": equations.order_parameter(
            dQ, v, grad_v, Q, grad_Q, phi, grad_phi, None, **model, **alg
        ),
        "molecular_field": equations.molecular_field_equation(H, Q, grad_Q, phi, grad_phi, **model, **alg),
        "cahn_hilliard": equations.cahn_hilliard(
            C.time_derivative(phi), v, grad_phi, C.grad_scalar(mu), c, terms
        ),
        "chemical_potential": equations.chemical_potential(mu, phi, grad_phi, c),
        "continuity": (equations.continuity(grad_v), None),
    }


def _reduced(f, geometry, c, terms, anchoring):
    """The fields as a backend sees them: values and (x0, x1)-derivatives at points, reduced."""

    def parts(expr):
        return [_numeric(e) for e in (expr, sp.diff(expr, S0), sp.diff(expr, S1), sp.diff(expr, TIME))]

    r = POINTS[0]
    phi, mu = parts(f.phi), parts(f.mu)
    vs = [parts(e) for e in f.v]
    v, grad_v = reduced.vector([u[0] for u in vs], [u[1] for u in vs], [u[2] for u in vs], geometry, r)
    v_rate = [vs[0][3], vs[1][3], 0.0 * r]

    def tensor(comps):
        frame = [parts(e) for e in comps]
        unknown = [reduced.unknown_components([q[k] for q in frame], geometry) for k in range(4)]
        value, grad = reduced.tensor(unknown[0], unknown[1], unknown[2], geometry, r)
        rate = reduced.tensor(unknown[3], unknown[1], unknown[2], geometry, r)[0]
        return value, grad, rate

    Q, grad_Q, Q_rate = tensor(f.Q)
    H = tensor(f.H)[0]
    p = _numeric(f.p)
    grad_phi = [phi[1], phi[2], 0.0 * r]
    model = dict(
        c=c, terms=terms, anchoring=anchoring, threshold=m.PAPER_THRESHOLD, out_of_plane=m.THIRD_AXIS
    )
    return {
        "momentum": equations.momentum(
            v_rate, v, grad_v, p, phi[0], grad_phi, mu[0], Q, grad_Q, H, reduced.gravity(c), **model
        ),
        "order_parameter": equations.order_parameter(
            Q_rate, v, grad_v, Q, grad_Q, phi[0], grad_phi, H, **model
        ),
        "order_parameter_H_inserted": equations.order_parameter(
            Q_rate, v, grad_v, Q, grad_Q, phi[0], grad_phi, None, **model
        ),
        "molecular_field": equations.molecular_field_equation(H, Q, grad_Q, phi[0], grad_phi, **model),
        "cahn_hilliard": equations.cahn_hilliard(phi[3], v, grad_phi, [mu[1], mu[2], 0.0 * r], c, terms),
        "chemical_potential": equations.chemical_potential(mu[0], phi[0], grad_phi, c),
        "continuity": (equations.continuity(grad_v), None),
    }


def _flat(obj):
    if obj is None:
        return np.zeros(0)
    if isinstance(obj, (list, tuple)):
        return np.concatenate([_flat(o) for o in obj]) if obj else np.zeros(0)
    return np.atleast_1d(np.asarray(obj, dtype=float)).ravel()


@pytest.mark.parametrize("geometry", ["planar", "axisymmetric"])
@pytest.mark.parametrize("anchoring", [m.HOMEOTROPIC, m.PLANAR])
def test_the_reduction_agrees_with_the_3d_lift(geometry, anchoring):
    short = "planar" if geometry == "planar" else "axi"
    f = catalogue.get(f"full-{short}-time").fields
    G, c, terms = resolve_geometry(geometry), _coefficients(), Terms(threshold=True)
    cart, red = _cartesian(f, G, c, terms, anchoring), _reduced(f, geometry, c, terms, anchoring)
    for name in cart:
        for part, (a, b) in zip(("R", "flux"), zip(cart[name], red[name])):
            if a is None:
                assert b is None, (name, part)
                continue
            expected, got = (
                _flat(_read(a, G, geometry) if isinstance(a, list) else _numeric(G.read_scalar(a))),
                _flat(b),
            )
            scale = max(np.abs(expected).max(), 1.0)
            np.testing.assert_allclose(
                got, expected, atol=1e-10 * scale, rtol=1e-10, err_msg=f"{name} {part}"
            )


def test_a_wrong_hoop_entry_fails_the_comparison(monkeypatch):
    """The check can fail: the axisymmetric u_r/r entry of grad v dropped in the reduction."""
    from lcverify.model import axisymmetric as ax

    def no_hoop(u, du_dr, du_dz, r):
        return [[du_dr[0], du_dr[1], 0.0], [du_dz[0], du_dz[1], 0.0], [0.0, 0.0, 0.0 * u[0]]]

    monkeypatch.setattr(ax, "grad_vector", no_hoop)
    with pytest.raises(AssertionError, match="momentum|continuity"):
        test_the_reduction_agrees_with_the_3d_lift("axisymmetric", m.HOMEOTROPIC)
