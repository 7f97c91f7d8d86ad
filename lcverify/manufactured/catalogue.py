"""Named, versioned manufactured solutions.

Each entry fixes its fields (reduced components in (s0, s1) = (x, y) or (r, z), and t), its
geometry, domain and study type:

* ``space``: exact in time for BDF1/BDF2 (fields at most linear in t), not in the FE space
  in x, so the spatial error is all that is left;
* ``time``: smooth in space and in the P2 space where the equations allow it (scalar problems),
  not polynomial in t, so the BDF error dominates.

Conventions that the tests enforce: on the axis u_r and Q_rz are odd in r, scalars and u_z,
Q_rr, Q_zz even, Q_rr - Q_thth = O(r^2); phi stays inside (-1, 1) on the domain; velocities
come from stream functions (planar v = (d_y psi, -d_x psi); axisymmetric Stokes stream function
psi = r^2 g(r^2, z): u_r = -(1/r) d_z psi, u_z = (1/r) d_r psi), so div v = 0 exactly.
A version changes whenever an entry's fields change, so stored results stay comparable.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from lcverify.manufactured.calculus import TIME as t
from lcverify.manufactured.geometry import S0, S1
from lcverify.manufactured.sources import Fields

pi = sp.pi


@dataclass(frozen=True)
class Solution:
    name: str
    version: int
    geometry: str  # "planar" | "axisymmetric"
    study: str  # "space" | "time"
    description: str
    u: sp.Expr | None = None  # a scalar model problem (Poisson, heat)
    fields: Fields | None = None  # the coupled model
    domain: tuple = ((0.0, 1.0), (0.0, 1.0))
    tags: tuple = field(default_factory=tuple)

    @property
    def key(self) -> str:
        return f"{self.name}/v{self.version}"


def _planar_velocity(psi):
    return (sp.diff(psi, S1), -sp.diff(psi, S0))


def _axisymmetric_velocity(g):
    """u from the Stokes stream function psi = r^2 g(r^2, z) (g given in r, z)."""
    r, z = S0, S1
    psi = r**2 * g
    return (sp.expand(-sp.diff(psi, z) / r), sp.expand(sp.diff(psi, r) / r))


x, y = S0, S1
r, z = S0, S1

_ENTRIES = [
    # --- scalar model problems ------------------------------------------------------------
    Solution(
        "poisson-planar",
        1,
        "planar",
        "space",
        "exp(x) sin(2y + 0.3) on the unit square",
        u=sp.exp(x) * sp.sin(2 * y + sp.Rational(3, 10)),
    ),
    Solution(
        "poisson-axi",
        1,
        "axisymmetric",
        "space",
        "cos(pi r^2/2) exp(z) on (r, z) in [0,1]^2, the axis included",
        u=sp.cos(pi * r**2 / 2) * sp.exp(z),
    ),
    Solution(
        "heat-axi-space",
        1,
        "axisymmetric",
        "space",
        "(1 + t) cos(pi r^2/2) exp(z): linear in t, BDF-exact",
        u=(1 + t) * sp.cos(pi * r**2 / 2) * sp.exp(z),
    ),
    Solution(
        "heat-axi-time",
        1,
        "axisymmetric",
        "time",
        "(1 + r^2 + z + z^2) sin(2t + 1/2): quadratic in (r, z), P2-exact",
        u=(1 + r**2 + z + z**2) * sp.sin(2 * t + sp.Rational(1, 2)),
    ),
]


def _coupled(geometry: str, study: str):
    """Fields of the full model: phi, v, p, Q, with the parity of the geometry."""
    s, w = (x, y)
    time = (1 + t / 2) if study == "space" else (1 + sp.sin(2 * t) / 2)
    phi = sp.Rational(1, 2) * sp.cos(pi * s**2 / 2) * sp.sin(pi * w / 2 + sp.Rational(1, 3)) * time
    p = sp.cos(pi * s**2 / 2) * sp.cos(pi * w) * time
    if geometry == "planar":
        v = _planar_velocity(sp.Rational(1, 10) * sp.sin(pi * s) * sp.sin(pi * w) * time)
    else:
        v = _axisymmetric_velocity(sp.Rational(1, 10) * sp.cos(pi * s**2 / 2) * sp.sin(pi * w) * time)
    a = sp.Rational(1, 5) * sp.cos(pi * w / 2)
    Q = (
        (a + sp.Rational(1, 10) * s**2 * sp.sin(pi * w)) * time,  # Q_rr (Q_xx)
        sp.Rational(1, 10) * s * sp.cos(pi * w) * time,  # Q_rz (Q_xy): odd in r
        (-2 * a + sp.Rational(1, 20) * s**2 * sp.cos(pi * w)) * time,  # Q_zz (Q_yy)
    )
    return Fields(phi=phi, v=v, p=p, Q=Q)


for _geo, _short in (("planar", "planar"), ("axisymmetric", "axi")):
    _ENTRIES.append(
        Solution(
            f"full-{_short}",
            1,
            _geo,
            "space",
            "phi, v (stream function), p, Q with axis parity; 1 + t/2 in time",
            fields=_coupled(_geo, "space"),
        )
    )


def _chns_time(geometry: str):
    """Low-degree polynomials in space (Taylor-Hood and P2 exact) with mu given, smooth in t.

    v quadratic from a cubic stream function (planar) or psi = r^2 g(z) (axisymmetric), p linear,
    phi and mu quadratic: the spatial error vanishes and the BDF error is all that is left.
    """
    s, w = (x, y)
    time = 1 + sp.sin(2 * t) / 2
    if geometry == "planar":
        v = _planar_velocity(sp.Rational(1, 10) * (s**2 * w - w**3 / 3 + s * w) * time)
    else:
        v = _axisymmetric_velocity(sp.Rational(1, 10) * (w**2 / 2 + w) * time)
    return Fields(
        phi=(sp.Rational(1, 5) + sp.Rational(3, 10) * s**2 - sp.Rational(1, 5) * w**2 + w / 10) * time,
        mu=(sp.Rational(1, 2) + s**2 - sp.Rational(3, 10) * w + w**2 / 5) * time,
        v=v,
        p=(sp.Rational(1, 2) + w) * time,
    )


for _geo, _short in (("planar", "planar"), ("axisymmetric", "axi")):
    _full = _coupled(_geo, "space")
    _ENTRIES.append(
        Solution(
            f"chns-{_short}",
            1,
            _geo,
            "space",
            "phi, v (stream function), p of full-" + _short + "; mu from eq. (10); 1 + t/2 in time",
            fields=Fields(phi=_full.phi, v=_full.v, p=_full.p),
        )
    )
    _ENTRIES.append(
        Solution(
            f"chns-{_short}-time",
            1,
            _geo,
            "time",
            "quadratic phi, mu (given), v; linear p; 1 + sin(2t)/2 in time",
            fields=_chns_time(_geo),
        )
    )


def _nematic(geometry: str):
    """Q and v of full-*, with a steady phi that enters the thresholding band (0.85, 0.95) while
    the concentration (1 - phi)/2 stays >= 0.0375: phi = 0.4 + 0.525 cos(pi s^2/2) sin(pi w/2 + 1/3)
    lies in [0.4, 0.925] on the unit square."""
    s, w = (x, y)
    full = _coupled(geometry, "space")
    phi = sp.Rational(2, 5) + sp.Rational(21, 40) * sp.cos(pi * s**2 / 2) * sp.sin(
        pi * w / 2 + sp.Rational(1, 3)
    )
    return Fields(phi=phi, v=full.v, Q=full.Q)


for _geo, _short in (("planar", "planar"), ("axisymmetric", "axi")):
    _ENTRIES.append(
        Solution(
            f"nematic-{_short}",
            1,
            _geo,
            "space",
            "Q of full-" + _short + "; v of full-" + _short + " and a steady phi in [0.4, 0.925] "
            "(through the thresholding band), both prescribed",
            fields=_nematic(_geo),
        )
    )


def _quadratic_tensors():
    """Q and H quadratic in (s, w) (in the P2 space) with the axis parity: Q_rz odd in r and
    2 Q_rr + Q_zz = Q_rr - Q_thth = O(r^2); times 1 + sin(2t)/2."""
    s, w = (x, y)
    time = 1 + sp.sin(2 * t) / 2
    Q = (
        (sp.Rational(1, 10) + s**2 / 10 + w / 20) * time,
        s * w / 10 * time,
        (-sp.Rational(1, 5) - w / 10 + s**2 / 20) * time,
    )
    H = (
        (sp.Rational(3, 10) - s**2 / 5 + w**2 / 10) * time,
        s * w / 5 * time,
        (-sp.Rational(3, 5) - w**2 / 5 + s**2 / 10) * time,
    )
    return Q, H


for _geo, _short in (("planar", "planar"), ("axisymmetric", "axi")):
    _poly = _chns_time(_geo)
    _Q, _H = _quadratic_tensors()
    _ENTRIES.append(
        Solution(
            f"full-{_short}-time",
            2,
            _geo,
            "time",
            "quadratic phi, mu (given), v, Q, H (given); linear p; 1 + sin(2t)/2 in time",
            fields=Fields(phi=_poly.phi, mu=_poly.mu, v=_poly.v, p=_poly.p, Q=_Q, H=_H),
        )
    )
    _ENTRIES.append(
        Solution(
            f"nematic-{_short}-time",
            1,
            _geo,
            "time",
            "quadratic Q; v and phi of chns-" + _short + "-time (prescribed; phi < phi_c - d, the "
            "thresholding inert: its kink would leave a quadrature error)",
            fields=Fields(phi=_poly.phi, v=_poly.v, Q=_Q),
        )
    )

CATALOGUE = {e.name: e for e in _ENTRIES}


def get(name: str) -> Solution:
    if name not in CATALOGUE:
        raise KeyError(f"unknown manufactured solution {name!r}; known: {sorted(CATALOGUE)}")
    return CATALOGUE[name]


def names() -> list[str]:
    return sorted(CATALOGUE)
