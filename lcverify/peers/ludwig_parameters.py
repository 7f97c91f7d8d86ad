"""Ludwig's liquid-crystal parameters mapped onto the paper's (docs/peers_ludwig.md, "The parameter
mapping"): the bulk constants, the amplitude convention, the units of time, viscosity and density.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from lcverify.model.parameters import equilibrium_order
from lcverify.peers.ludwig_files import read_input

NAME = "Ludwig"
VERSION = "0.23.0"
URL = "https://github.com/ludwig-cf/ludwig"
#: the commit the stored runs were made with (tests/data/peers/ludwig/README.md)
COMMIT = "7a12d0017bde3b238650910bddb64b0934623aeb"
#: Ludwig's order of the five independent Q components (src/field.h, NQAB)
COMPONENTS = ("xx", "xy", "xz", "yy", "yz")
APPROACH_KEYS = ("speed_ratio", "v_plus", "v_minus", "slope", "linearity", "mean_d")
#: the paper's bulk ratios in the scene's units (A = -1)
PAPER_ABC = (-1.0, -6.0, 6.0)


def ludwig_amplitude(gamma: float) -> float:
    """Ludwig's equilibrium amplitude a of Q = (a/2)(3 n n - I) (blue_phase.c:
    fe_lc_amplitude_compute)."""
    return (2.0 / 3.0) * (0.25 + 0.75 * math.sqrt(1.0 - 8.0 / (3.0 * gamma)))


def frank_constant(L1: float, q: float) -> float:
    """One-constant Frank constant K = 2 L1 q^2 of Q = q (n n - I/3) (lcverify.theory.defects)."""
    return 2.0 * L1 * q * q


def rotational_viscosity(q: float, Gamma: float) -> float:
    """gamma_1 = 2 q^2 / Gamma of Q = q (n n - I/3) (lcverify.theory.defects)."""
    return 2.0 * q * q / Gamma


@dataclass(frozen=True)
class LudwigParameters:
    """Ludwig's input for the pair, lattice units (dx = dt = 1).

    a0, gamma: lc_a0, lc_gamma; kappa: lc_kappa0 = lc_kappa1 (lc_q0 = 0); Gamma: lc_Gamma;
    xi: lc_xi; eta: ``viscosity`` (LB shear viscosity, tau = 3 eta + 1/2); rho0: the LB mean
    density; size: the lattice (Lx, Ly, 1); hydrodynamics: Ludwig's ``hydrodynamics`` switch.
    """

    a0: float
    gamma: float
    kappa: float
    Gamma: float
    xi: float
    eta: float
    rho0: float = 1.0
    size: tuple = (120, 120, 1)
    hydrodynamics: bool = True

    @property
    def A(self) -> float:
        return self.a0 * (1.0 - self.gamma / 3.0)

    @property
    def B(self) -> float:
        return -self.a0 * self.gamma

    @property
    def C(self) -> float:
        return self.a0 * self.gamma

    @property
    def ell_c(self) -> float:
        """ell_c = sqrt(kappa / |A|) in lattice spacings."""
        return math.sqrt(self.kappa / abs(self.A))

    @property
    def dt(self) -> float:
        """One lattice step in the scene's time unit 1/(Gamma |A|)."""
        return self.Gamma * abs(self.A)

    @property
    def tau(self) -> float:
        """The LB shear relaxation time, 3 eta + 1/2."""
        return 3.0 * self.eta + 0.5

    def to_paper(self) -> dict:
        """The paper's coefficients: ``lattice`` (A, B, C, L1, Gamma, xi, eta, rho in lattice
        units) and ``scene`` (the same in the scene's units, |A| = L1 = Gamma = 1), with the
        scales ell_c (lattice spacings), dt (scene time per step) and the box in ell_c."""
        a = abs(self.A)
        lattice = {
            "A": self.A,
            "B": self.B,
            "C": self.C,
            "L1": self.kappa,
            "Gamma": self.Gamma,
            "xi": self.xi,
            "viscosity": self.eta,
            "density": self.rho0,
        }
        scene = {
            "A": self.A / a,
            "B": self.B / a,
            "C": self.C / a,
            "L1": 1.0,
            "Gamma": 1.0,
            "xi": self.xi,
            "viscosity": self.eta * self.Gamma,
            "density": self.rho0 * self.Gamma**2 * self.kappa,
        }
        return {
            "lattice": lattice,
            "scene": scene,
            "ell_c": self.ell_c,
            "dt": self.dt,
            "box": [n / self.ell_c for n in self.size[:2]],
        }

    @classmethod
    def from_scene(
        cls,
        ell_c: float,
        dt: float,
        viscosity: float = 1.0,
        density: float | None = None,
        Gamma: float | None = None,
        xi: float = 0.6,
        box: float = 60.0,
        abc: tuple = PAPER_ABC,
        rho0: float = 1.0,
        hydrodynamics: bool = True,
    ) -> LudwigParameters:
        """The inverse of :meth:`to_paper`. The free scales: ``ell_c`` (lattice spacings per
        ell_c), ``dt`` (the scene time of one step, Gamma |A|), and Gamma, given directly or
        through the scene density rho' = rho0 Gamma^2 kappa = rho0 Gamma dt ell_c^2 (neither:
        Gamma = 1). ``abc``: the paper's A, B, C (only their ratios count; Ludwig's form needs
        C = -B and B/A > 3). ``box``: the box side in ell_c (the scene's 6 d0)."""
        A, B, C = abc
        if not (A < 0 and math.isclose(C, -B, rel_tol=1e-12)):
            raise ValueError(f"Ludwig's bulk form needs A < 0 and C = -B; got A, B, C = {abc}")
        b = B / A
        if b <= 3.0:
            raise ValueError(f"B/A = {b!r} must exceed 3 for a Ludwig gamma > 3 (A < 0)")
        gamma = 3.0 * b / (b - 3.0)
        if density is not None and Gamma is not None:
            raise ValueError("give Gamma or density, not both")
        if density is not None:
            Gamma = density / (rho0 * dt * ell_c**2)
        Gamma = 1.0 if Gamma is None else Gamma
        a = dt / Gamma  # |A| in lattice units
        n = box * ell_c
        if abs(n - round(n)) > 1e-9:
            raise ValueError(f"box * ell_c = {n!r} must be a whole number of lattice sites")
        return cls(
            a0=a / (gamma / 3.0 - 1.0),
            gamma=gamma,
            kappa=a * ell_c**2,
            Gamma=Gamma,
            xi=xi,
            eta=viscosity / Gamma,
            rho0=rho0,
            size=(int(round(n)), int(round(n)), 1),
            hydrodynamics=hydrodynamics,
        )

    @classmethod
    def from_input(cls, path: str | Path) -> LudwigParameters:
        """From a Ludwig ``input`` file (the keys this module writes)."""
        keys = read_input(path)
        if float(keys.get("lc_kappa0", "nan")) != float(keys.get("lc_kappa1", "nan")):
            raise ValueError(f"{path}: lc_kappa0 != lc_kappa1 (the mapping needs one constant)")
        if float(keys.get("lc_q0", "0")) != 0.0:
            raise ValueError(f"{path}: lc_q0 must be 0 (a nematic)")
        hydro = keys.get("hydrodynamics", "yes").lower() not in ("no", "off", "0")
        return cls(
            a0=float(keys["lc_a0"]),
            gamma=float(keys["lc_gamma"]),
            kappa=float(keys["lc_kappa0"]),
            Gamma=float(keys["lc_Gamma"]),
            xi=float(keys["lc_xi"]),
            eta=float(keys.get("viscosity", "nan")),
            rho0=float(keys.get("fluid_rho0", "1.0")),
            size=tuple(int(v) for v in keys["size"].split("_")),
            hydrodynamics=hydro,
        )


def ludwig_derived(p: LudwigParameters) -> dict:
    """q_e, ell_c, K, gamma_1 from Ludwig's own formulas, in the scene's units: q = 3 a / 2 with
    a Ludwig's amplitude; ell_c = sqrt(kappa/|A|) over the lattice spacings per ell_c;
    K = 2 kappa q^2 over the L1 unit kappa; gamma_1 = 2 q^2 / lc_Gamma over the viscosity unit
    1/lc_Gamma."""
    q = 1.5 * ludwig_amplitude(p.gamma)
    ell = math.sqrt(p.kappa / abs(p.a0 * (1.0 - p.gamma / 3.0)))
    return {
        "q_e": q,
        "ell_c": ell / p.ell_c,
        "ell_c_lattice": ell,
        "K": frank_constant(p.kappa, q) / p.kappa,
        "gamma_1": rotational_viscosity(q, p.Gamma) * p.Gamma,
        "K_lattice": frank_constant(p.kappa, q),
        "gamma_1_lattice": rotational_viscosity(q, p.Gamma),
    }


def paper_derived(A: float, B: float, C: float, L1: float = 1.0, Gamma: float = 1.0) -> dict:
    """q_e (eq. 3), ell_c = sqrt(L1/|A|), K = 2 L1 q_e^2, gamma_1 = 2 q_e^2 / Gamma."""
    q = equilibrium_order(A, B, C)
    return {
        "q_e": q,
        "ell_c": math.sqrt(L1 / abs(A)),
        "K": frank_constant(L1, q),
        "gamma_1": rotational_viscosity(q, Gamma),
    }
