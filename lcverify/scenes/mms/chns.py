r"""mms-chns-planar, mms-chns-axi: the Newtonian two-phase model by manufactured solutions.

Equations (9), (10), (16)-(18) of Qiu, Feng & Loudet (2021) without the nematic phase: Cahn-
Hilliard for (phi, mu), Navier-Stokes with interpolated density and viscosity, the Korteweg
force mu grad phi and gravity. Sources from ``lcverify.manufactured.sources`` (the Cartesian route) for
the catalogue sets ``chns-*`` (spatial: linear in t, BDF-exact) and ``chns-*-time`` (temporal:
Taylor-Hood/P2-exact polynomials in space, mu given as an auxiliary field).

Configurations: the base problem (Stokes + Cahn-Hilliard, uniform rho and eta, no coupling),
each coupling term alone (advection of phi, Korteweg force, inertia, density contrast,
viscosity contrast), then everything together.

Expected orders (Taylor-Hood P2/P1, P2 mixed CH): L2 v 3, p 2, phi 3, mu 3; H1 v 2, phi 2,
mu 2; BDF1 1, BDF2 2 (every field). Judged on the last pair of rungs within 0.15, except the
pressure of the single-term runs: their four rungs stop before the pressure's asymptotic range
on these structured meshes (it superconverges, 2.2-2.7, at h = 1/16..1/32), so there the rule
is "order >= 2 - 0.15"; the all-terms run adds a rung (h = 1/64) and judges the pressure
within 0.15 like every other field.

The ladders, the runner and the checks are :mod:`manufactured_scene`'s. Cost at level 0: about
2-3 minutes per geometry (dominated by the 70k-DOF rung of the
all-terms ladder and the 4 x 2 temporal runs).
"""

from __future__ import annotations

from lcverify import model as m
from lcverify.model.terms import Terms
from lcverify.scenes.mms.manufactured import ManufacturedScene

SINGLE_TERMS = ("advect_phi", "korteweg", "inertia", "density_contrast", "viscosity_contrast")
NEWTONIAN_TERMS = Terms(
    advect_Q=False, corotation=False, anchoring_field=False, nematic_stress=False, anchoring_stress=False
)
SPACE_ORDERS = {
    ("v", "L2"): 3,
    ("v", "H1"): 2,
    ("p", "L2"): 2,
    ("phi", "L2"): 3,
    ("phi", "H1"): 2,
    ("mu", "L2"): 3,
    ("mu", "H1"): 2,
}
PRESSURE_NOTE = "superconverges (2.2-2.7) before its asymptotic range on the single-term ladders"


def coefficients():
    """O(1) coefficients so that every term matters: contrast 3 in rho, 4 in eta."""
    return (
        m.preset("qiu2021-planar")
        .coefficients()
        .with_(eps=0.2, gamma=0.05, lam=0.3, rho_i=1.0, rho_n=3.0, eta_i=1.0, eta_n=4.0, g=1.0)
    )


class MMSCHNS(ManufacturedScene):
    modules = ("flow", "phase")
    space_solution, time_solution = "chns-{short}", "chns-{short}-time"
    single_terms = SINGLE_TERMS
    all_terms = NEWTONIAN_TERMS
    space_orders = SPACE_ORDERS
    superconvergent = {("p", "L2"): PRESSURE_NOTE}
    coefficients = staticmethod(coefficients)


class MMSCHNSPlanar(MMSCHNS):
    name = "mms-chns-planar"
    summary = "Cahn-Hilliard-Navier-Stokes MMS, planar: each coupling term alone, then all; BDF1/2"
    geometry, short = "planar", "planar"


class MMSCHNSAxi(MMSCHNS):
    name = "mms-chns-axi"
    summary = "Cahn-Hilliard-Navier-Stokes MMS, axisymmetric (axis included): each term, then all; BDF1/2"
    geometry, short = "axisymmetric", "axi"


SCENES = [MMSCHNSPlanar(), MMSCHNSAxi()]
