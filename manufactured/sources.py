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
(:mod:`manufactured.geometry`), lifted to 3D, differentiated there and read back, so a reduced
form is never the source of its own test.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from lcverify import model as m
from lcverify.model.algebra import sympy_algebra
from lcverify.model.terms import Terms
from manufactured import calculus as C
from manufactured.geometry import resolve_geometry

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
    """All strong residuals as 3D Cartesian sympy expressions (see the module docstring)."""
    G = resolve_geometry(geometry)
    sw = switches
    phi = G.lift_scalar(f.phi) if f.phi is not None else sp.Float(f.phi_constant)
    v = G.lift_vector(f.v) if f.v is not None else _zero_vector()
    p = G.lift_scalar(f.p) if f.p is not None else sp.Integer(0)
    Q = G.lift_tensor(f.Q) if f.Q is not None else _zero_tensor()
    n = G.out_of_plane()
    th = threshold if sw.threshold else None

    grad_phi, grad_v, grad_Q = C.grad_scalar(phi), C.grad_vector(v), C.grad_tensor(Q)
    conc = m.nematic_concentration(phi, th, alg=sympy_algebra)
    mu_defined = m.chemical_potential(phi, C.laplacian(phi), c)
    mu = G.lift_scalar(f.mu) if f.mu is not None else mu_defined

    c_anchor = c if sw.anchoring_field else c.with_(W=0.0)
    div_flux = C.div_third(m.distortional_flux(conc, grad_Q, c))
    H_defined = m.molecular_field(conc, Q, grad_phi, div_flux, c_anchor, anchoring, n)
    H = G.lift_tensor(f.H) if f.H is not None else H_defined

    out = {"phi": C.time_derivative(phi) - c.gamma * C.laplacian(mu), "mu": mu - mu_defined, "mu_field": mu}
    if sw.advect_phi:
        out["phi"] += C.advect_scalar(v, phi)

    S = m.corotation(grad_v, Q, conc, c) if sw.corotation else _zero_tensor()
    adv = C.advect_tensor(v, Q) if sw.advect_Q else _zero_tensor()
    h_adv = m.smoothed_heaviside(th.phi_c - phi, th.d, sympy_algebra) if th else 1
    dQ = C.time_derivative(Q)
    out["Q"] = [
        [dQ[i][j] + h_adv * adv[i][j] - S[i][j] - c.Gamma * H[i][j] for j in range(3)] for i in range(3)
    ]
    out["H"] = [[H[i][j] - H_defined[i][j] for j in range(3)] for i in range(3)]
    out["H_field"] = H

    out["continuity"] = C.div_vector(v)
    c_rho = c if sw.density_contrast else c.with_(rho_n=c.rho_i)
    c_eta = c if sw.viscosity_contrast else c.with_(eta_n=c.eta_i)
    rho = m.density(phi, c_rho)
    tau = m.viscous_stress(phi, m.rate_of_strain(grad_v), c_eta)
    tau = [[tau[i][j] - (p if i == j else 0) for j in range(3)] for i in range(3)]
    if f.Q is not None and (sw.nematic_stress or sw.anchoring_stress):  # no Q: no nematic phase
        tau_ae = m.anchoring_ericksen_stress(Q, grad_phi, c, anchoring, n)
        tau_n = m.nematic_stress(conc, Q, H, grad_Q, grad_phi, c, anchoring, n)
        for i in range(3):
            for j in range(3):
                if sw.nematic_stress:
                    tau[i][j] += tau_n[i][j] - tau_ae[i][j]
                if sw.anchoring_stress:
                    tau[i][j] += tau_ae[i][j]
    gravity = G.lift_vector((sp.Integer(0), sp.Float(-c.g)))
    dv = C.time_derivative(v)
    inertia = C.advect_vector(v, v) if sw.inertia else _zero_vector()
    div_tau = C.div_tensor(tau)
    out["momentum"] = [
        rho * (dv[j] + inertia[j]) - rho * gravity[j] - div_tau[j] - (mu * grad_phi[j] if sw.korteweg else 0)
        for j in range(3)
    ]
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
