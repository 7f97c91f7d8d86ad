"""A pseudo-spectral Beris-Edwards Q-tensor solver on a doubly periodic box (phi = -1).

An independent discretisation of the nematic equations (11)-(15) of Qiu, Feng & Loudet (2021),
alone or coupled to creeping flow with the nematic stress (21): Fourier collocation with the
2/3-rule filter (:mod:`grid`), the terms pointwise (:mod:`qtensor`), the Stokes solve in
Fourier space (:mod:`stokes`), the right-hand side and the energy law (:mod:`system`), ETDRK4
in time (:mod:`integrator`), a manufactured solution with sympy-derived sources
(:mod:`manufactured`), the uniform-shear ODE (:mod:`shear`) and the +-1/2 defect pair of the
defect-annihilation scene (:mod:`defects`). Measurements: docs/spectral_solver.md.
"""

from reference_solver.spectral.grid import Grid
from reference_solver.spectral.integrator import ETDRK4, integrate
from reference_solver.spectral.qtensor import NematicParameters, defect_units
from reference_solver.spectral.system import BerisEdwards
