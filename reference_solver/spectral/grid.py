r"""A doubly periodic Fourier grid: FFT derivatives, the 2/3-rule filter, grid quadrature.

The box is [x0, x0 + lx) x [y0, y0 + ly) with nx x ny equispaced nodes x_i = x0 + i lx/nx,
y_j = y0 + j ly/ny; a field is an array of shape (..., nx, ny) with the node index (i, j) last,
its transform the real FFT over the last two axes, shape (..., nx, ny/2 + 1):

.. math:: f(x, y) = \sum_{m, n} \hat f_{mn}\, e^{i (k_m (x - x_0) + l_n (y - y_0))}, \qquad
          k_m = 2\pi m / l_x, \quad l_n = 2\pi n / l_y .

Derivatives are exact for the trigonometric interpolant: d_x -> i k_m, d_y -> i l_n,
Laplacian -> -(k_m^2 + l_n^2). The Nyquist wavenumbers are dropped from first derivatives (they
have no real derivative). The 2/3 rule (Orszag 1971, J. Atmos. Sci. 28, 1074) keeps
|m| <= K_x = floor((nx - 1)/3) and |n| <= K_y: the product of two fields in that band is then
free of aliasing on the band. A triple product (the C (Q:Q) Q of eq. 12) is not: its modes
beyond N/2 fold back into the band; that error is of the size of the spectrum's tail, so it
vanishes as fast as the solution is resolved. Integrals use the nodes' rule
int f dA = (lx ly / (nx ny)) sum_ij f_ij, exact for trigonometric polynomials of degree < N,
so that for fields in the 2/3 band int f g dA is exact.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.fft as sfft


def _check_size(name: str, n) -> int:
    if not isinstance(n, (int, np.integer)) or isinstance(n, bool) or n < 4 or n % 2:
        raise ValueError(f"{name} = {n!r} must be an even integer >= 4")
    return int(n)


def _check_length(name: str, value) -> float:
    if not isinstance(value, (int, float, np.floating)) or not math.isfinite(value) or value <= 0:
        raise ValueError(f"{name} = {value!r} must be a finite number > 0")
    return float(value)


class Grid:
    """nx x ny Fourier nodes on the periodic box [x0, x0 + lx) x [y0, y0 + ly)."""

    def __init__(self, nx: int, ny: int, lx: float, ly: float, x0: float = 0.0, y0: float = 0.0):
        self.nx, self.ny = _check_size("nx", nx), _check_size("ny", ny)
        self.lx, self.ly = _check_length("lx", lx), _check_length("ly", ly)
        if not (math.isfinite(x0) and math.isfinite(y0)):
            raise ValueError(f"box origin (x0, y0) = ({x0!r}, {y0!r}) must be finite")
        self.x0, self.y0 = float(x0), float(y0)
        self.hx, self.hy = self.lx / self.nx, self.ly / self.ny
        self.x = self.x0 + self.hx * np.arange(self.nx)
        self.y = self.y0 + self.hy * np.arange(self.ny)
        self.X, self.Y = np.meshgrid(self.x, self.y, indexing="ij")
        m = np.fft.fftfreq(self.nx, 1.0 / self.nx)  # integers 0, 1, ..., -1
        n = np.arange(self.ny // 2 + 1, dtype=float)
        self.kx = (2.0 * math.pi / self.lx) * m[:, None]
        self.ky = (2.0 * math.pi / self.ly) * n[None, :]
        self.k2 = self.kx**2 + self.ky**2
        # first-derivative multipliers without the Nyquist modes
        self._ikx = 1j * np.where(np.abs(m) == self.nx // 2, 0.0, self.kx[:, 0])[:, None]
        self._iky = 1j * np.where(n == self.ny // 2, 0.0, self.ky[0, :])[None, :]
        Kx, Ky = (self.nx - 1) // 3, (self.ny - 1) // 3
        self.mask = (np.abs(m)[:, None] <= Kx) & (n[None, :] <= Ky)
        self.cell = self.hx * self.hy
        # 1 / k^2 with the mean mode set to 0 (the periodic inverse Laplacian on mean-free fields)
        with np.errstate(divide="ignore"):
            self.inv_k2 = np.where(self.k2 > 0, 1.0 / np.where(self.k2 > 0, self.k2, 1.0), 0.0)

    @property
    def shape(self) -> tuple[int, int]:
        """(nx, ny), the shape of a nodal field."""
        return (self.nx, self.ny)

    @property
    def spectral_shape(self) -> tuple[int, int]:
        """(nx, ny/2 + 1), the shape of a transform."""
        return (self.nx, self.ny // 2 + 1)

    # --- transforms ------------------------------------------------------------------------
    def fft(self, f: np.ndarray) -> np.ndarray:
        """The real 2D FFT over the last two axes (no normalisation: inverse by :meth:`ifft`)."""
        return sfft.rfft2(f, axes=(-2, -1), workers=1)

    def ifft(self, fh: np.ndarray) -> np.ndarray:
        """Values at the nodes of the field with transform ``fh``."""
        return sfft.irfft2(fh, s=self.shape, axes=(-2, -1), workers=1)

    def dx(self, fh: np.ndarray) -> np.ndarray:
        """Transform of d f / d x."""
        return self._ikx * fh

    def dy(self, fh: np.ndarray) -> np.ndarray:
        """Transform of d f / d y."""
        return self._iky * fh

    def laplacian(self, fh: np.ndarray) -> np.ndarray:
        """Transform of the Laplacian of f."""
        return -self.k2 * fh

    def dealias(self, fh: np.ndarray) -> np.ndarray:
        """The 2/3-rule filter: modes outside |m| <= (nx-1)//3, |n| <= (ny-1)//3 set to zero."""
        return np.where(self.mask, fh, 0.0)

    def project(self, f: np.ndarray) -> np.ndarray:
        """Nodal values of the 2/3-band part of f (the L2 projection onto the band)."""
        return self.ifft(self.dealias(self.fft(f)))

    # --- quadrature ------------------------------------------------------------------------
    def integrate(self, f: np.ndarray) -> np.ndarray:
        """int f dA over the box by the nodes' rule (sum over the last two axes)."""
        return self.cell * np.sum(f, axis=(-2, -1))

    def spectral_norm2(self, fh: np.ndarray) -> float:
        """int f^2 dA from the transform (Parseval for the real FFT layout)."""
        w = np.full(self.spectral_shape, 2.0)
        w[:, 0] = 1.0
        if self.ny % 2 == 0:
            w[:, -1] = 1.0
        return float(self.cell / (self.nx * self.ny) * np.sum(w * np.abs(fh) ** 2))

    def sample_row(self, f_row: np.ndarray, x: np.ndarray) -> np.ndarray:
        """The trigonometric interpolant in x of one row of nodal values (length nx) at points x."""
        f_row = np.asarray(f_row, dtype=float)
        if f_row.shape != (self.nx,):
            raise ValueError(f"f_row has shape {f_row.shape}, must be ({self.nx},)")
        c = np.fft.rfft(f_row) / self.nx
        m = np.arange(c.size)
        w = np.full(c.size, 2.0)
        w[0] = 1.0
        w[-1] = 1.0  # the Nyquist mode counts once (nx is even)
        phase = np.exp(1j * (2.0 * math.pi / self.lx) * np.outer(np.atleast_1d(x) - self.x0, m))
        # the Nyquist term as cos only, the real part of the interpolant
        return np.real(phase @ (w * c))
