r"""Nonlinear weak forms from pointwise densities, linearised exactly by complex steps.

Every unknown is a list of scalar Lagrange components on one mesh (a vector field v has v0, v1;
the reduced tensor Q has q0, q1, q2). An equation of the model is written in the strong
"value minus divergence of a flux" form, R(U) - div Phi(U) = 0, at quadrature points, with
U = {component: (value, d0, d1)}. Tested with psi_i B_a (psi_i a scalar basis function, B_a the
component's unit vector or tensor, see :mod:`reference_solver.skfem.fields`) and integrated by
parts, the residual of component a is

.. math::

    r_{a,i} = \int \big(F_a(U)\, \psi_i + P_{a,l}(U)\, \partial_l \psi_i\big)\, w\, dx, \qquad
    F_a = R : B_a + \Phi \,\vdots\, \mathrm{hoop}(B_a), \quad P_{a,l} = \Phi_l : B_a

(w = 1 or 2 pi r). The Jacobian needs dF/dU and dP/dU for every slot of every component:
complex-step differentiation, Im f(U + i h e_s) / h with h = 1e-30, gives them to round-off
(no subtractive cancellation), so the Jacobian is exact for densities written with arithmetic
and analytic functions (the model's clip compares real parts). A Taylor test checks it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sps
import skfem

SLOTS = 3  # value, d/dx0, d/dx1
_H = 1e-30


def _element(kind: str):
    return {"P1": skfem.ElementTriP1, "P2": skfem.ElementTriP2}[kind]()


@dataclass
class Layout:
    """Scalar components on one mesh: names, elements, the block offsets of the unknown vector."""

    mesh: skfem.Mesh
    components: tuple  # ((name, "P1" | "P2"), ...)
    intorder: int = 6
    bases: dict = field(init=False)
    offsets: dict = field(init=False)

    def __post_init__(self):
        by_kind = {}
        self.bases, self.offsets, start = {}, {}, 0
        for name, kind in self.components:
            if kind not in by_kind:
                by_kind[kind] = skfem.CellBasis(self.mesh, _element(kind), intorder=self.intorder)
            self.bases[name] = by_kind[kind]
            self.offsets[name] = (start, start + by_kind[kind].N)
            start += by_kind[kind].N
        self.N = start
        self.names = tuple(n for n, _ in self.components)
        self._tables = {id(b): _BasisTable(b) for b in by_kind.values()}
        any_basis = next(iter(by_kind.values()))
        self.x = np.asarray(any_basis.global_coordinates())
        self.dx = any_basis.dx

    @property
    def fields(self):
        return self.names

    def table(self, name) -> _BasisTable:
        return self._tables[id(self.bases[name])]

    def split(self, x: np.ndarray) -> dict:
        return {n: x[a:b] for n, (a, b) in self.offsets.items()}

    def join(self, parts: dict) -> np.ndarray:
        return np.concatenate([np.asarray(parts[n], dtype=float) for n in self.names])

    def global_dofs(self, name: str, local) -> np.ndarray:
        return np.asarray(local, dtype=int) + self.offsets[name][0]

    def nodal(self, name: str, fn, t: float = 0.0) -> np.ndarray:
        """The Lagrange interpolant of fn(x0, x1, t)."""
        b = self.bases[name]
        return np.broadcast_to(np.asarray(fn(b.doflocs[0], b.doflocs[1], t), dtype=float), (b.N,)).copy()

    def interpolate(self, x: np.ndarray) -> dict:
        """{name: (value, d0, d1)} at the quadrature points."""
        return {n: self.table(n).interpolate(part) for n, part in self.split(x).items()}


class _BasisTable:
    """Basis values and gradients at the quadrature points, as dense arrays (local, elem, qp)."""

    def __init__(self, basis):
        n = basis.Nbfun
        self.dofs = basis.element_dofs  # (n, nelem)
        self.slots = np.empty((SLOTS, n) + basis.dx.shape)
        for i in range(n):
            df = basis.basis[i][0]
            self.slots[0, i] = np.asarray(df)
            self.slots[1, i] = df.grad[0]
            self.slots[2, i] = df.grad[1]

    def interpolate(self, u):
        loc = np.asarray(u)[self.dofs]  # (n, nelem)
        return tuple(np.einsum("ie,ieq->eq", loc, self.slots[s]) for s in range(SLOTS))


class PointwiseSystem:
    """Residual and exact Jacobian of ``densities``.

    ``densities(U) -> {component: (F, (P0, P1))}`` with U = {component: (value, d0, d1)} and
    F, P arrays (or 0) at the quadrature points; ``weight`` (arrays) multiplies every integrand
    (1 or 2 pi r); ``linear`` an optional constant sparse matrix added to the residual as
    ``linear @ x - linear_rhs`` (boundary integrals of Robin conditions); ``value_only`` names
    components whose derivatives no density reads (their gradient slots are not differentiated).
    """

    def __init__(self, layout: Layout, densities, weight=1.0, linear=None, linear_rhs=None, value_only=()):
        self.S = layout
        self.value_only = set(value_only)  # components whose derivatives no density uses
        self.densities = densities
        self.w = np.broadcast_to(weight, layout.dx.shape) * layout.dx
        self.linear = linear
        self.linear_rhs = linear_rhs
        self.evaluations = 0  # density evaluations, for the cost breakdown

    def _evaluate(self, U):
        self.evaluations += 1
        return self.densities(U)

    def residual(self, x: np.ndarray) -> np.ndarray:
        out = np.zeros(self.S.N)
        for name, (F, P) in self._evaluate(self.S.interpolate(x)).items():
            tab = self.S.table(name)
            coeff = [_as_array(F, self.w), _as_array(P[0], self.w), _as_array(P[1], self.w)]
            local = sum(
                np.einsum("ieq,eq->ie", tab.slots[s], coeff[s]) for s in range(SLOTS) if coeff[s] is not None
            )
            if isinstance(local, np.ndarray):
                np.add.at(out, self.S.global_dofs(name, tab.dofs), local)
        if self.linear is not None:
            out += self.linear @ x - (0.0 if self.linear_rhs is None else self.linear_rhs)
        return out

    def jacobian(self, x: np.ndarray, only=None) -> sps.csr_matrix:
        """dR/dx; with ``only`` (component names) just the diagonal block of those components
        (for a segregated solve of one module with the others frozen), zero elsewhere."""
        U = self.S.interpolate(x)
        coeffs = {}  # (test, trial) -> array (SLOTS test, SLOTS trial, elem, qp)
        for trial in only or self.S.names:
            for s in range(1 if trial in self.value_only else SLOTS):
                Uc = dict(U)
                slots = [np.asarray(a, dtype=complex) for a in U[trial]]
                slots[s] = slots[s] + 1j * _H
                Uc[trial] = tuple(slots)
                for test, (F, P) in self._evaluate(Uc).items():
                    if only is not None and test not in only:
                        continue
                    for a, dens in enumerate((F, P[0], P[1])):
                        d = np.imag(dens) / _H if np.iscomplexobj(dens) else None
                        if d is None or not np.any(d):
                            continue
                        block = coeffs.setdefault((test, trial), np.zeros((SLOTS, SLOTS) + self.w.shape))
                        block[a, s] = d * self.w
        rows, cols, vals = [], [], []
        for (test, trial), C in coeffs.items():
            A, B = self.S.table(test), self.S.table(trial)
            # K[e, i, j] = sum_{a, b, q} C[a, b, e, q] A[a, i, e, q] B[b, j, e, q]
            CB = np.einsum("abeq,bjeq->ajeq", C, B.slots, optimize=True)
            na, nb = A.slots.shape[1], B.slots.shape[1]
            left = A.slots.transpose(2, 1, 0, 3).reshape(A.slots.shape[2], na, -1)
            right = CB.transpose(2, 0, 3, 1).reshape(CB.shape[2], -1, nb)
            K = np.matmul(left, right)  # (elem, i, j)
            r = self.S.global_dofs(test, A.dofs)  # (i, elem)
            c = self.S.global_dofs(trial, B.dofs)
            rows.append(np.broadcast_to(r.T[:, :, None], K.shape).ravel())
            cols.append(np.broadcast_to(c.T[:, None, :], K.shape).ravel())
            vals.append(K.ravel())
        J = sps.coo_matrix(
            (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(self.S.N, self.S.N)
        ).tocsr()
        if self.linear is not None:
            J = J + self.linear
        return J


def _as_array(value, w):
    if isinstance(value, (int, float)) and value == 0:
        return None
    return np.real(np.asarray(value)) * w
