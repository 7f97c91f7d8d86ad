"""The Cartesian route to axisymmetric operators against independent cylindrical derivations.

Fields are rotated about the axis, differentiated in 3D Cartesian coordinates and read back
(manufactured.geometry); the results must equal the textbook cylindrical formulas
(manufactured.cylindrical) and the reduced kinematics a solver evaluates
(lcverify.model.axisymmetric). A dropped hoop term fails here.
"""

import pytest
import sympy as sp

from lcverify.manufactured import calculus as C
from lcverify.manufactured import cylindrical as cyl
from lcverify.manufactured.geometry import AXISYMMETRIC as A
from lcverify.manufactured.geometry import S0, S1
from lcverify.model import axisymmetric as ax

r, z = S0, S1
SCALARS = [sp.cos(r**2) * sp.exp(z), (1 + r**2) * sp.sin(z) + r**4 * z**2]
VECTORS = [(r * sp.cos(z) * (1 + r**2), sp.sin(z) + r**2), (r**3 * z, sp.exp(-(r**2)) * z)]


def zero(expr):
    return sp.simplify(sp.expand(expr)) == 0


@pytest.mark.parametrize("f", SCALARS)
def test_scalar_laplacian(f):
    assert zero(A.read_scalar(C.laplacian(A.lift_scalar(f))) - cyl.scalar_laplacian(f))


@pytest.mark.parametrize("u", VECTORS)
def test_vector_laplacian_has_the_hoop_term(u):
    got = A.read_vector(C.vector_laplacian(A.lift_vector(u)))
    expected = cyl.vector_laplacian(*u)
    assert zero(got[0] - expected[0]) and zero(got[1] - expected[1])


@pytest.mark.parametrize("u", VECTORS)
def test_divergence(u):
    lifted = A.lift_vector(u)
    assert zero(A.read_scalar(C.div_vector(lifted)) - cyl.divergence(*u))
    du_dr = [sp.diff(c, r) for c in u]
    du_dz = [sp.diff(c, z) for c in u]
    assert zero(ax.divergence(u, du_dr, du_dz, r) - cyl.divergence(*u))


def test_div_symmetric_tensor():
    Trr, Trz = sp.cos(z) * (1 + r**2), r * sp.sin(z)
    Tzz, Ttt = sp.exp(z) * r**2 + 1, sp.cos(z) * (1 + 3 * r**2)  # T_rr - T_thth = O(r^2)
    got = A.read_vector(C.div_tensor(A.lift_symmetric(Trr, Trz, Tzz, Ttt)))
    expected = cyl.div_symmetric_tensor(Trr, Trz, Tzz, Ttt)
    assert zero(got[0] - expected[0]) and zero(got[1] - expected[1])


@pytest.mark.parametrize("u", VECTORS)
def test_reduced_velocity_gradient(u):
    cart = A.read_tensor(C.grad_vector(A.lift_vector(u)))
    red = ax.grad_vector(u, [sp.diff(c, r) for c in u], [sp.diff(c, z) for c in u], r)
    assert all(zero(cart[i][j] - red[i][j]) for i in range(3) for j in range(3))


def test_reduced_Q_gradient():
    q = (sp.cos(z) + r**2 * z, r * sp.sin(z), -2 * sp.cos(z) + r**2)
    lifted = A.lift_tensor(q)
    grad = C.grad_tensor(lifted)
    # read back the 3x3x3 gradient in the (r, z, theta) frame at y = 0: indices (x, z, y)
    idx = (0, 2, 1)
    cart = [
        [[A.read_scalar(grad[idx[i]][idx[j]][idx[k]]) for k in range(3)] for j in range(3)] for i in range(3)
    ]
    red = ax.grad_tensor(q, [sp.diff(c, r) for c in q], [sp.diff(c, z) for c in q], r)
    bad = [
        (i, j, k)
        for i in range(3)
        for j in range(3)
        for k in range(3)
        if not zero(cart[i][j][k] - red[i][j][k])
    ]
    assert not bad, bad
