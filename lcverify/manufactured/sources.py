r"""Source terms of every equation of the model, for manufactured fields.

Strong residuals, 3D Cartesian, built from the functions of :mod:`lcverify.model` applied to the
fields (Qiu, Feng & Loudet 2021):

* Cahn-Hilliard (9):  R_phi = d_t phi + v.grad phi - gamma lap mu
* chemical potential (10): R_mu = mu - lambda(-lap phi + phi(phi^2 - 1)/eps^2)
* Q (11)-(15):  R_Q = d_t Q + h_s v.grad Q - S - Gamma H,  H of eq. (12) (or R_H = H - H(Q, phi))
* continuity (16): R_p = div v
* momentum (16)-(21): R_v = rho (d_t v + v.grad v) - rho g - div tau - mu grad phi,
  tau = -p I + (1+phi) eta_i D + (1-phi) eta_n D + tau_n (with tau_ae)

A solver that solves R(u_h) = f with f = R(u_manufactured) has u_manufactured as its exact
solution. Fields are given in the reduced 2D components of a geometry
(:mod:`lcverify.manufactured.geometry`), lifted to 3D, differentiated there and read back, so a reduced
form is never the source of its own test.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from lcverify import model as m
from lcverify.manufactured import calculus as C
from lcverify.manufactured.geometry import resolve_geometry
from lcverify.model import equations
from lcverify.model.algebra import sympy_algebra
from lcverify.model.terms import Terms

#: The term switches of lcverify.model.terms, under the name the manufactured API uses.
Switches = Terms


@dataclass(frozen=True)
class Fields:
    """Manufactured fields in reduced components, sympy expressions of (S0, S1, T).

    Absent fields are not solved for: phi defaults to the constant ``phi_constant`` (a pure
    nematic), v and Q to zero, p to zero. mu and H are auxiliary: ``None`` means they are
    defined by eqs. (10) and (12); given, they get a source of their own.
    """

    phi: sp.Expr | None = None
    v: tuple | None = None
    p: sp.Expr | None = None
    Q: tuple | None = None
    mu: sp.Expr | None = None
    H: tuple | None = None
    phi_constant: float = -1.0


def _zero_vector():
    return [sp.Integer(0)] * 3


def _zero_tensor():
    return [[sp.Integer(0)] * 3 for _ in range(3)]


def cartesian_residuals(
    f: Fields,
    c,
    geometry,
    anchoring=m.HOMEOTROPIC,
    switches=Switches(),
    threshold: m.Threshold = m.PAPER_THRESHOLD,
) -> dict:
    """All strong residuals R - div(flux) of :mod:`lcverify.model.equations` as 3D Cartesian
    sympy expressions (see the module docstring)."""
    G = resolve_geometry(geometry)
    model = dict(c=c, terms=switches, anchoring=anchoring, threshold=threshold, out_of_plane=G.out_of_plane())
    alg = dict(alg=sympy_algebra)
    phi = G.lift_scalar(f.phi) if f.phi is not None else sp.Float(f.phi_constant)
    v = G.lift_vector(f.v) if f.v is not None else _zero_vector()
    p = G.lift_scalar(f.p) if f.p is not None else sp.Integer(0)
    Q = G.lift_tensor(f.Q) if f.Q is not None else _zero_tensor()

    grad_phi, grad_v, grad_Q = C.grad_scalar(phi), C.grad_vector(v), C.grad_tensor(Q)
    mu = G.lift_scalar(f.mu) if f.mu is not None else m.chemical_potential(phi, C.laplacian(phi), c)
    if f.H is not None:
        H = G.lift_tensor(f.H)
    else:  # eq. (12) with its divergence taken here
        conc = equations.concentration(phi, switches, threshold, **alg)
        div_flux = C.div_third(m.distortional_flux(conc, grad_Q, c))
        local = equations.local_molecular_field(Q, phi, grad_phi, **model, **alg)
        H = [[local[i][j] + div_flux[i][j] for j in range(3)] for i in range(3)]

    out = {"mu_field": mu, "H_field": H}
    R, flux = equations.cahn_hilliard(C.time_derivative(phi), v, grad_phi, C.grad_scalar(mu), c, switches)
    out["phi"] = R - C.div_vector(flux)
    R, flux = equations.chemical_potential(mu, phi, grad_phi, c)
    out["mu"] = R - C.div_vector(flux)
    out["Q"] = equations.order_parameter(
        C.time_derivative(Q), v, grad_v, Q, grad_Q, phi, grad_phi, H, **model, **alg
    )[0]
    R, flux = equations.molecular_field_equation(H, Q, grad_Q, phi, grad_phi, **model, **alg)
    div_flux = C.div_third(flux)
    out["H"] = [[R[i][j] - div_flux[i][j] for j in range(3)] for i in range(3)]
    out["continuity"] = equations.continuity(grad_v)
    gravity = G.lift_vector((sp.Integer(0), sp.Float(-c.g)))
    Q_or_none = Q if f.Q is not None else None  # no Q: no nematic phase, no nematic stress
    R, tau = equations.momentum(
        C.time_derivative(v), v, grad_v, p, phi, grad_phi, mu, Q_or_none, grad_Q, H, gravity, **model, **alg
    )
    div_tau = C.div_tensor(tau)
    out["momentum"] = [R[j] - div_tau[j] for j in range(3)]
    return out


def sources(
    f: Fields,
    c,
    geometry,
    anchoring=m.HOMEOTROPIC,
    switches=Switches(),
    threshold: m.Threshold = m.PAPER_THRESHOLD,
) -> dict:
    """Residuals read back in reduced components: phi, mu, continuity (scalars), momentum
    (2 components), Q and H (3 components: 00, 01, 11) and Q_full, H_full (3x3, reduced frame);
    and the auxiliary fields the solution implies: mu_field (eq. 10), H_field (eq. 12, 3 components)."""
    G = resolve_geometry(geometry)
    res = cartesian_residuals(f, c, G, anchoring, switches, threshold)
    out = {k: G.read_scalar(res[k]) for k in ("phi", "mu", "continuity")}
    out["mu_field"] = G.read_scalar(res["mu_field"])
    H = G.read_tensor(res["H_field"])
    out["H_field"] = [H[0][0], H[0][1], H[1][1]]
    out["momentum"] = G.read_vector(res["momentum"])
    for k in ("Q", "H"):
        full = G.read_tensor(res[k])
        out[k + "_full"] = full
        out[k] = [full[0][0], full[0][1], full[1][1]]
    return out


def diffusion_source(u, kappa, geometry, transient: bool = False):
    """f = [d_t u] - div(kappa grad u), the scalar model problem of the convergence machinery."""
    G = resolve_geometry(geometry)
    U = G.lift_scalar(u)
    R = -kappa * C.laplacian(U)
    if transient:
        R = R + C.time_derivative(U)
    return G.read_scalar(R)
