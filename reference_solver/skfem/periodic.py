r"""Periodic boundaries by DOF identification, around any system of the Newton/stepper interface.

Each DOF on the side x0 = hi (a *slave*) is identified with the DOF of the same field at the same
x1 on the side x0 = lo (its *master*). The unknown vector keeps its full size, so the stepper, the
BDF history and the observables see an ordinary state; only the equations change:

.. math::

    R'_m = R_m + R_s, \qquad R'_s = x_s - x_m,

i.e. the master's row is tested with the whole hat function across the seam (the two half hats
of the slave and the master), and the slave copies its master. On a mesh whose two sides carry
the same x1 nodes this is the periodic finite-element space; the Jacobian follows row by row.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sps


def periodic_pairs(S, names, lo: float, hi: float, skip=(), tol: float = 1e-9):
    """(slaves, masters): global DOFs of the fields ``names`` on x0 = hi and x0 = lo, matched by
    x1. DOFs in ``skip`` (e.g. Dirichlet DOFs, equal on both sides) are left out."""
    skip = set(np.asarray(skip, dtype=int).tolist())
    slaves, masters = [], []
    for name in names:
        x0, x1 = S.bases[name].doflocs
        right = np.flatnonzero(np.abs(x0 - hi) < tol)
        left = np.flatnonzero(np.abs(x0 - lo) < tol)
        order_l = left[np.argsort(x1[left])]
        order_r = right[np.argsort(x1[right])]
        if order_l.size != order_r.size or not np.allclose(x1[order_l], x1[order_r], atol=tol):
            raise ValueError(
                f"periodic boundary: field {name!r} has different nodes on x0 = {lo:g} and x0 = {hi:g}; "
                "the mesh must carry the same x1 nodes on both sides"
            )
        for s, m in zip(S.global_dofs(name, order_r), S.global_dofs(name, order_l)):
            if int(s) not in skip and int(m) not in skip:
                slaves.append(int(s))
                masters.append(int(m))
    return np.array(slaves, dtype=int), np.array(masters, dtype=int)


class Periodic:
    """``system`` (residual, jacobian, S, ctx) with the slaves identified with their masters."""

    def __init__(self, system, slaves, masters):
        self.inner = system
        self.S = system.S
        self.slaves = np.asarray(slaves, dtype=int)
        self.masters = np.asarray(masters, dtype=int)
        n, k = self.S.N, self.slaves.size
        self._add = sps.csr_matrix((np.ones(k), (self.masters, self.slaves)), shape=(n, n))
        self._keep = np.ones(n)
        self._keep[self.slaves] = 0.0
        rows = np.concatenate([self.slaves, self.slaves])
        cols = np.concatenate([self.slaves, self.masters])
        self._constraint = sps.csr_matrix(
            (np.concatenate([np.ones(k), -np.ones(k)]), (rows, cols)), shape=(n, n)
        )

    @property
    def ctx(self):
        return self.inner.ctx

    @ctx.setter
    def ctx(self, value):
        self.inner.ctx = value

    def residual(self, x):
        r = np.array(self.inner.residual(x), dtype=float)
        r[self.masters] += r[self.slaves]
        r[self.slaves] = x[self.slaves] - x[self.masters]
        return r

    def jacobian(self, x, only=None):
        if only is not None:
            raise ValueError("a periodic system assembles the whole Jacobian only")
        J = self.inner.jacobian(x).tocsr()
        J = sps.diags(self._keep) @ (J + self._add @ J)
        return (J + self._constraint).tocsr()

    def make_periodic(self, x):
        """x with every slave set to its master's value."""
        y = np.array(x, dtype=float)
        y[self.slaves] = y[self.masters]
        return y
