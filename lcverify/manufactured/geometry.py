"""Reduced geometries as 3D Cartesian fields, and back.

A 2D planar field is a Cartesian field without z-dependence (Q_xz = Q_yz = 0). An
axisymmetric field (no swirl, no twist) given in (r, z) components is rotated about the z axis:
``u = u_r e_r + u_z e_z``, ``Q = sum Q_ab e_a e_b`` over (r, z, theta) with
Q_thth = -(Q_rr + Q_zz), where r = sqrt(x^2 + y^2), e_r = (x, y, 0)/r, e_th = (-y, x, 0)/r.
Operators are applied to the Cartesian fields; results are read back in the plane y = 0, x = r,
where e_r = e_x, e_th = e_y, e_z = e_z, so (r, z, theta) components are the (x, z, y) ones.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from lcverify.manufactured.calculus import X, Y, Z

#: Coordinates of the reduced 2D domain: (x, y) planar, (r, z) axisymmetric.
S0, S1 = sp.symbols("s0 s1", real=True)
R_POS = sp.Symbol("r", positive=True)


@dataclass(frozen=True)
class Planar:
    name: str = "planar"
    #: reduced component index -> Cartesian index, for vectors (x, y) and tensors (x, y, z)
    order: tuple = (0, 1, 2)

    def lift_scalar(self, f):
        return f.subs({S0: X, S1: Y}, simultaneous=True)

    def lift_vector(self, v2):
        return [self.lift_scalar(v2[0]), self.lift_scalar(v2[1]), sp.Integer(0)]

    def lift_tensor(self, q):
        """(Q_xx, Q_xy, Q_yy) -> the traceless 3x3 of lcverify.model.tensor.embed_planar."""
        qxx, qxy, qyy = (self.lift_scalar(c) for c in q)
        zero = sp.Integer(0)
        return [[qxx, qxy, zero], [qxy, qyy, zero], [zero, zero, -(qxx + qyy)]]

    def read_scalar(self, f):
        return f.subs({X: S0, Y: S1, Z: 0}, simultaneous=True)

    def read_vector(self, v):
        return [self.read_scalar(v[i]) for i in (0, 1)]

    def read_tensor(self, A):
        """3x3 in the reduced frame (x, y, z)."""
        return [[self.read_scalar(A[i][j]) for j in range(3)] for i in range(3)]

    def out_of_plane(self):
        return [sp.Integer(0), sp.Integer(0), sp.Integer(1)]


@dataclass(frozen=True)
class Axisymmetric:
    name: str = "axisymmetric"

    @staticmethod
    def _r():
        return sp.sqrt(X**2 + Y**2)

    def basis(self):
        r = self._r()
        e_r = [X / r, Y / r, sp.Integer(0)]
        e_z = [sp.Integer(0), sp.Integer(0), sp.Integer(1)]
        e_t = [-Y / r, X / r, sp.Integer(0)]
        return e_r, e_z, e_t  # the (r, z, theta) frame of lcverify.model.tensor

    def lift_scalar(self, f):
        return f.subs({S0: self._r(), S1: Z}, simultaneous=True)

    def lift_vector(self, v2):
        e_r, e_z, _ = self.basis()
        ur, uz = (self.lift_scalar(c) for c in v2)
        return [ur * e_r[i] + uz * e_z[i] for i in range(3)]

    def lift_tensor(self, q):
        """(Q_rr, Q_rz, Q_zz), Q_thth = -(Q_rr + Q_zz), rotated to Cartesian."""
        qrr, qrz, qzz = (self.lift_scalar(c) for c in q)
        e = self.basis()
        comp = [[qrr, qrz, 0], [qrz, qzz, 0], [0, 0, -(qrr + qzz)]]
        return [
            [sum(comp[a][b] * e[a][i] * e[b][j] for a in range(3) for b in range(3)) for j in range(3)]
            for i in range(3)
        ]

    def lift_symmetric(self, Trr, Trz, Tzz, Ttt):
        """A symmetric tensor with independent T_thth (not necessarily traceless)."""
        e = self.basis()
        comp = [[Trr, Trz, 0], [Trz, Tzz, 0], [0, 0, Ttt]]
        comp = [[self.lift_scalar(sp.sympify(c)) for c in row] for row in comp]
        return [
            [sum(comp[a][b] * e[a][i] * e[b][j] for a in range(3) for b in range(3)) for j in range(3)]
            for i in range(3)
        ]

    def read_scalar(self, f):
        return f.subs({Y: 0}).subs({X: R_POS}).subs({R_POS: S0, Z: S1}, simultaneous=True)

    def read_vector(self, v):
        """(r, z) components: the x and z components at y = 0."""
        return [self.read_scalar(v[0]), self.read_scalar(v[2])]

    def read_tensor(self, A):
        """3x3 in the reduced frame (r, z, theta): Cartesian (x, z, y) at y = 0."""
        idx = (0, 2, 1)
        return [[self.read_scalar(A[idx[a]][idx[b]]) for b in range(3)] for a in range(3)]

    def out_of_plane(self):
        return self.basis()[2]


PLANAR = Planar()
AXISYMMETRIC = Axisymmetric()
GEOMETRIES = {"planar": PLANAR, "axisymmetric": AXISYMMETRIC}


def resolve_geometry(geometry):
    """A geometry object from its name ("planar", "axisymmetric") or the object itself."""
    if not isinstance(geometry, str):
        return geometry
    if geometry not in GEOMETRIES:
        raise ValueError(f"geometry must be one of {sorted(GEOMETRIES)}, got {geometry!r}")
    return GEOMETRIES[geometry]
