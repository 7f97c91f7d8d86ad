"""What differs between dolfinx versions, in one place (written against 0.5.2)."""

from __future__ import annotations

import numpy as np
import ufl
from dolfinx import fem
from dolfinx import mesh as dmesh
from mpi4py import MPI

VERSION = tuple(int(v) for v in __import__("dolfinx").__version__.split(".")[:2])


def _ffcx_zero_blocks() -> None:
    """FFCx 0.5 reads ``.args`` of every term of a bilinear block, but a term whose factors
    multiply to a literal zero is a bare ``LiteralFloat``, which has none ("'LiteralFloat'
    object has no attribute 'args'"). It appears when the expanded Jacobian of a tensor
    equation has a product whose coefficients cancel (the axisymmetric reduced basis of Q and
    H, the carried H of the full model). An empty ``args`` makes FFCx keep the term, which
    adds zero."""
    try:
        from ffcx.codegeneration.C import cnodes
    except ImportError:  # another FFCx layout: nothing to patch
        return
    if not hasattr(cnodes.LiteralFloat, "args"):
        cnodes.LiteralFloat.args = ()


_ffcx_zero_blocks()


def function_space(domain, degree: int):
    """Scalar Lagrange space of a degree (0.5: FunctionSpace(mesh, ("CG", k)))."""
    return fem.FunctionSpace(domain, ("CG", degree))


def rectangle(comm, domain, n: int):
    """Structured n x n triangulation of [a0, a1] x [b0, b1], each square cut along one diagonal
    (as scikit-fem's MeshTri.init_tensor)."""
    (a0, a1), (b0, b1) = domain
    return dmesh.create_rectangle(
        comm, [np.array([a0, b0]), np.array([a1, b1])], [n, n], dmesh.CellType.triangle, dmesh.GhostMode.none
    )


def rectangle_boundary(domain, box, geometry: str):
    """(every boundary facet, the facets off the axis, whether x0 = a0 is the axis) of the
    rectangle ``box`` = ((a0, a1), (b0, b1)); off the axis is every facet when it is not one."""
    (a0, _), (b0, b1) = box
    on_axis = geometry == "axisymmetric" and abs(a0) < 1e-14
    fdim = domain.topology.dim - 1

    def off_axis(X):
        return (X[0] > a0 + 1e-12) | np.isclose(X[1], b0) | np.isclose(X[1], b1)

    everywhere = dmesh.locate_entities_boundary(domain, fdim, lambda X: np.full(X.shape[1], True))
    outer = dmesh.locate_entities_boundary(domain, fdim, off_axis) if on_axis else everywhere
    return everywhere, outer, on_axis


def mesh_from(comm, points, cells):
    """A P1 triangle mesh from (n, 2) points and (m, 3) cells given on rank 0 (e.g. a scikit-fem
    mesh's p.T and t.T), distributed by dolfinx."""
    if comm.rank != 0:
        points, cells = np.empty((0, 2)), np.empty((0, 3), dtype=np.int64)
    element = ufl.VectorElement("Lagrange", "triangle", 1)
    return dmesh.create_mesh(
        comm, np.asarray(cells, dtype=np.int64), np.asarray(points, dtype=float), ufl.Mesh(element)
    )


def nodes_on_axis(space, values, along: int, comm, upper: float = np.inf):
    """(s, values) at the nodes of ``space`` on the line x_{1-along} = 0 with x_along <= upper,
    gathered from every rank and sorted by s = x_along. ``values``: one entry (or row, for a
    blocked space) per local node; returned as one row per node."""
    coords = space.tabulate_dof_coordinates()[:, :2]  # one row per node of a blocked space
    owned = space.dofmap.index_map.size_local
    values = np.asarray(values).reshape(coords.shape[0], -1)
    on_line = np.abs(coords[:owned, 1 - along]) < 1e-12
    sel = np.nonzero(on_line & (coords[:owned, along] <= upper + 1e-9))[0]
    gathered = np.vstack(comm.allgather(np.column_stack([coords[sel, along], values[sel]])))
    gathered = gathered[np.argsort(gathered[:, 0])]
    return gathered[:, 0], gathered[:, 1:]


def boundary_dofs(V, marker):
    domain = V.mesh
    facets = dmesh.locate_entities_boundary(domain, domain.topology.dim - 1, marker)
    return fem.locate_dofs_topological(V, domain.topology.dim - 1, facets)


def assemble_scalar(form) -> float:
    """A functional over the whole (distributed) mesh."""
    local = fem.assemble_scalar(fem.form(form))
    return MPI.COMM_WORLD.allreduce(local, op=MPI.SUM) if MPI.COMM_WORLD.size > 1 else local


def linear_problem(a, L, bcs):
    """A direct solve (MUMPS through PETSc)."""
    from dolfinx.fem.petsc import LinearProblem

    options = {"ksp_type": "preonly", "pc_type": "lu", "pc_factor_mat_solver_type": "mumps"}
    return LinearProblem(a, L, bcs=bcs, petsc_options=options)


def newton_solver(comm, F, U, bcs, rtol=1e-10, atol=1e-12, max_it=25, criterion="residual"):
    """PETSc-side Newton (dolfinx.nls.petsc since 0.5) with the UFL Jacobian and MUMPS at every
    iteration. ``criterion``: "residual" (|F| against rtol |F_0| and atol) or "incremental" (the
    Newton update against rtol |U| and atol, as the reference's Newton measures its steps)."""
    from dolfinx.fem.petsc import NonlinearProblem
    from dolfinx.nls.petsc import NewtonSolver

    newton = NewtonSolver(comm, NonlinearProblem(F, U, bcs=bcs, J=ufl.derivative(F, U)))
    newton.rtol, newton.atol, newton.max_it = rtol, atol, max_it
    newton.convergence_criterion = criterion
    ksp = newton.krylov_solver
    ksp.setType("preonly")
    ksp.getPC().setType("lu")
    ksp.getPC().setFactorSolverType("mumps")
    return newton


def as_ufl(fn, x, t):
    """A manufactured callable (lcverify's ``to_numpy``, which keeps its sympy expression) as a
    UFL expression of the spatial coordinate x and the time constant t (:func:`sympy_to_ufl`)."""
    from lcverify.manufactured.calculus import TIME
    from lcverify.manufactured.geometry import S0, S1

    expr = getattr(fn, "expr", None)
    if expr is None:
        raise TypeError(
            "the dolfinx backend needs manufactured callables with their sympy expression (.expr)"
        )
    return sympy_to_ufl(expr, {S0: x[0], S1: x[1], TIME: t})


def sympy_to_ufl(expr, symbols: dict):
    """The sympy expression ``expr`` rebuilt in UFL, ``symbols`` mapping its free symbols to UFL.

    Arithmetic, the elementary functions, and Piecewise (the clipping of the thresholding in the
    manufactured sources) with relational, And and Or conditions, as nested ``ufl.conditional``.
    """
    import sympy as sp

    def conv(e):
        if e in symbols:
            return symbols[e]
        if e is sp.true or e is sp.false:
            return bool(e)
        if e.is_Number or e is sp.pi or e is sp.E:
            return float(e)
        if isinstance(e, sp.Piecewise):
            out = None
            for value, cond in reversed(e.args):
                v = conv(value)
                out = v if cond is sp.true or out is None else ufl.conditional(conv(cond), v, out)
            return out
        args = [conv(a) for a in e.args]
        if isinstance(e, sp.Add):
            return _fold(lambda u, w: u + w, args)
        if isinstance(e, sp.Mul):
            return _fold(lambda u, w: u * w, args)
        if isinstance(e, sp.Pow):
            return args[0] ** args[1]
        if isinstance(e, sp.Or):
            return _fold(ufl.Or, args)
        if isinstance(e, sp.And):
            return _fold(ufl.And, args)
        relation = {sp.LessThan: ufl.le, sp.StrictLessThan: ufl.lt, sp.GreaterThan: ufl.ge}
        relation[sp.StrictGreaterThan] = ufl.gt
        if type(e) in relation:
            return relation[type(e)](*args)
        functions = {sp.sin: ufl.sin, sp.cos: ufl.cos, sp.exp: ufl.exp, sp.tanh: ufl.tanh, sp.log: ufl.ln}
        functions[sp.Abs] = abs
        if e.func in functions:
            return functions[e.func](*args)
        raise TypeError(f"sympy_to_ufl: no UFL counterpart for {type(e).__name__} in {e}")

    return conv(sp.sympify(expr))


def _fold(op, items):
    out = items[0]
    for item in items[1:]:
        out = op(out, item)
    return out
