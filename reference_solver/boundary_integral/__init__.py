"""Sharp-interface boundary-integral reference for the relaxation of a Stokes drop.

A drop of viscosity ratio lam = eta_drop / eta_host (in [0.1, 10]), surface tension 1, host
viscosity 1 and equivalent radius 1, in an unbounded host, creeping flow, released at rest
from an ellipse (planar, area pi) or a spheroid (axisymmetric, volume 4 pi / 3) of deformation
D0 = (b - a)/(b + a), with b along x1 (the symmetry axis z) and a along x0 (the radius r), as in
:func:`reference_solver.skfem.drop.initial_axes`.

* :func:`deformation_history` -- D(t) at requested times; :func:`relax` -- the same with the
  shapes and the area/volume; :func:`relaxation_rate` -- the decay rate of the linear mode.
* :class:`PlanarDrop` (planar.py: Kress quadrature, spectral) and :class:`AxisymmetricDrop`
  (axisymmetric.py and ring.py: ring kernels with elliptic integrals, spectral) -- the velocity
  and the equations of motion of one discretised shape.

Formulation, quadrature and the measured convergence: docs/boundary_integral.md
(scripts/boundary_integral_convergence.py writes it).
"""

from reference_solver.boundary_integral.axisymmetric import AxisymmetricDrop
from reference_solver.boundary_integral.inputs import GEOMETRIES
from reference_solver.boundary_integral.planar import PlanarDrop
from reference_solver.boundary_integral.relaxation import (
    Relaxation,
    deformation_history,
    relax,
    relaxation_rate,
)

__all__ = [
    "GEOMETRIES",
    "AxisymmetricDrop",
    "PlanarDrop",
    "Relaxation",
    "deformation_history",
    "relax",
    "relaxation_rate",
]
