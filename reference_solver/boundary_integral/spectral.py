"""Spectral tools on periodic grids and the quadrature weights of the boundary-integral solvers.

A periodic grid has M points theta_j = offset + 2 pi j / M on [0, 2 pi). Functions are
represented by their trigonometric interpolant; the Nyquist mode of an even M is split as
cos(M theta / 2) (zeroed in odd derivatives), so derivatives and interpolants of real data are
real.

Quadrature rules:

* Kress (R. Kress, *Linear Integral Equations*, 3rd ed., Springer 2014, chapter 12, Nystrom method),
  for N = 2n points t_j = pi j / n:

      int_0^{2 pi} ln(4 sin^2((t - tau)/2)) f(tau) dtau  ~  sum_j R_j(t) f(t_j),
      R_j(t) = -(2 pi / n) sum_{m=1}^{n-1} cos(m (t - t_j)) / m - (pi / n^2) cos(n (t - t_j)),

  exact for trigonometric polynomials f of degree < n, which uses
  int_0^{2 pi} ln(4 sin^2(tau/2)) cos(m tau) dtau = -2 pi / m (m >= 1), 0 (m = 0).
* The tanh-sinh (double-exponential) rule of Takahasi & Mori (Publ. RIMS 9 (1974) 721) on
  [0, 1], x = 1 / (1 + exp(-pi sinh t)), t = k tau: exponentially convergent for integrands
  analytic inside the interval with integrable (e.g. log) singularities at its ends.
* Fejer's first rule (L. Fejer 1933; J. Waldvogel, BIT 46 (2006) 195) on the midpoints
  theta_j = (j + 1/2) pi / N, for int_{-1}^{1} g(c) dc = int_0^pi g(cos theta) sin theta dtheta:
  w_j = (2/N) [1 - 2 sum_{k=1}^{N/2} cos(2 k theta_j) / (4 k^2 - 1)]. Divided by sin theta_j it
  integrates int_0^pi h dtheta for h = sin(theta) g(cos theta), the form of every integrand over
  the generating curve of a smooth axisymmetric surface (odd in theta about both poles).
"""

from __future__ import annotations

import numpy as np
from scipy.special import expit


def wavenumbers(M: int) -> np.ndarray:
    """Integer wavenumbers k of numpy's FFT of length M (the Nyquist one, for even M, as -M/2)."""
    return np.fft.fftfreq(M, 1.0 / M)


def derivative(f: np.ndarray, order: int = 1) -> np.ndarray:
    """d^order f / dtheta^order of periodic samples on [0, 2 pi) (axis 0), by the FFT."""
    M = f.shape[0]
    k = wavenumbers(M)
    mult = (1j * k) ** order
    if M % 2 == 0 and order % 2 == 1:
        mult[M // 2] = 0.0
    shape = (M,) + (1,) * (f.ndim - 1)
    return np.real(np.fft.ifft(np.fft.fft(f, axis=0) * mult.reshape(shape), axis=0))


def antiderivative(f: np.ndarray) -> np.ndarray:
    """The periodic antiderivative of f - mean(f) with zero mean over the grid (axis 0)."""
    M = f.shape[0]
    k = wavenumbers(M)
    mult = np.zeros(M, dtype=complex)
    mult[1:] = 1.0 / (1j * k[1:])
    if M % 2 == 0:
        mult[M // 2] = 0.0
    shape = (M,) + (1,) * (f.ndim - 1)
    return np.real(np.fft.ifft(np.fft.fft(f, axis=0) * mult.reshape(shape), axis=0))


def interpolate(f: np.ndarray, theta, offset: float = 0.0) -> np.ndarray:
    """The trigonometric interpolant of samples f at offset + 2 pi j / M, evaluated at theta."""
    M = f.shape[0]
    k = wavenumbers(M)
    c = np.fft.fft(f) / M
    theta = np.atleast_1d(np.asarray(theta, dtype=float)) - offset
    phase = np.exp(1j * np.outer(theta, k))
    if M % 2 == 0:
        phase[:, M // 2] = np.cos(0.5 * M * theta)
    return np.real(phase @ c)


def equal_arclength_angles(a: float, b: float, targets: np.ndarray, M: int = 1024) -> np.ndarray:
    """The angles theta with s(theta) = targets L / (2 pi) on the ellipse (a cos theta, b sin theta).

    s is the arclength from theta = 0, L the perimeter; s(theta) is integrated spectrally on M
    points and inverted by Newton's method.
    """

    def speed(th):
        return np.sqrt((a * np.sin(th)) ** 2 + (b * np.cos(th)) ** 2)

    grid = 2.0 * np.pi * np.arange(M) / M
    g = speed(grid)
    mean = g.mean()
    periodic = antiderivative(g)  # s(theta) = mean theta + periodic(theta) - periodic(0)
    p0 = interpolate(periodic, 0.0)[0]
    theta = np.array(targets, dtype=float)
    for _ in range(50):
        step = (mean * theta + interpolate(periodic, theta) - p0 - mean * targets) / speed(theta)
        theta -= step
        if np.max(np.abs(step)) < 1e-15:
            break
    return theta


def cardinal(x, M: int) -> np.ndarray:
    """The trigonometric cardinal function of M (even) equispaced points, sin(M x/2) cot(x/2) / M."""
    x = np.asarray(x, dtype=float)
    half = np.sin(0.5 * x)
    small = np.abs(half) < 1e-14
    with np.errstate(divide="ignore", invalid="ignore"):
        val = np.sin(0.5 * M * x) * np.cos(0.5 * x) / (M * half)
    return np.where(small, 1.0, val)


def tanh_sinh(tau: float = 1.0 / 12.0, x_min: float = 1e-8):
    """Nodes x (ascending) and weights w of the tanh-sinh rule on [0, 1], cut where x < x_min.

    The weight the cut drops at each end is (1 - sum(w)) / 2.
    """
    K = int(np.ceil(np.arcsinh(np.log(1.0 / x_min) / np.pi) / tau))
    t = tau * np.arange(-K, K + 1)
    u = np.pi * np.sinh(t)
    x = expit(u)
    return x, tau * np.pi * np.cosh(t) * x * expit(-u)


def kress_log_weights(N: int) -> np.ndarray:
    """R_m = R_j(t_i) for m = (i - j) mod N: Kress's weights for the periodic log kernel, N even."""
    n = N // 2
    d = 2.0 * np.pi * np.arange(N) / N
    m = np.arange(1, n)
    R = -(2.0 * np.pi / n) * (np.cos(np.outer(d, m)) / m).sum(axis=1)
    return R - (np.pi / n**2) * np.cos(n * d)


def fejer_weights(N: int) -> np.ndarray:
    """W_j with int_0^pi h dtheta ~ sum_j W_j h(theta_j), theta_j = (j + 1/2) pi / N, h odd.

    W_j = w_j / sin(theta_j), w_j Fejer's first-rule weights; exact for h = sin(theta) p(cos theta)
    with p a polynomial of degree < N.
    """
    theta = (np.arange(N) + 0.5) * np.pi / N
    k = np.arange(1, N // 2 + 1)
    w = (2.0 / N) * (1.0 - 2.0 * (np.cos(2.0 * np.outer(theta, k)) / (4.0 * k**2 - 1.0)).sum(axis=1))
    return w / np.sin(theta)
