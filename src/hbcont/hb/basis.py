"""Real Fourier basis for harmonics 0..H, built once per (H, N).

A periodic signal in the phase theta = Omega T is stored as the real vector

    x = [a0, a1, b1, a2, b2, ..., aH, bH],   u(theta) = a0 + sum_k a_k cos k theta + b_k sin k theta,

of length 2H+1.  Its complex harmonics (``u = Re sum_k U_k e^{i k theta}``) are
``U_0 = a0, U_k = a_k - i b_k``.  The time grid has N >= 2H+1 equidistant
samples theta_j = 2 pi j / N.  ``forward`` is the numpy.fft.rfft-based
analysis; ``P`` is the same map as a matrix (exact for trigonometric
polynomials of degree < N/2), used for Jacobians.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..options import HBOptions


def check_period(period, harmonics: int) -> int:
    """n of period-n orbits: an integer >= 1 with n <= H (the forcing harmonic n must be resolved).

    Raises
    ------
    InputError
    """
    if isinstance(period, bool) or not isinstance(period, (int, np.integer)) or period < 1:
        raise InputError("analysis.period", period, "use an integer n >= 1 (orbits of period n 2 pi / Omega)")
    if harmonics < period:
        raise InputError("analysis.harmonics", harmonics,
                         f"a period-{period} orbit needs harmonics >= period = {period} (harmonics count "
                         f"multiples of Omega / {period})")
    return int(period)


@dataclass(frozen=True)
class HarmonicBasis:
    """Index maps, synthesis/analysis matrices and the derivative operator.

    Attributes
    ----------
    H : int
        Highest harmonic.
    N : int
        Number of time samples per period (default :meth:`hbcont.options.HBOptions.samples`: ``max(64, 8 (2H+1))``).
    E : (N, 2H+1) array
        Synthesis: ``u(theta_j) = E @ x``.
    P : (2H+1, N) array
        Analysis (trapezoidal rule, equal to ``forward``): ``x = P @ u``.
    D : (2H+1, 2H+1) array
        Derivative d/dtheta in coefficient space: ``(a_k, b_k) -> (k b_k, -k a_k)``.
    """

    H: int
    N: int = 0
    E: np.ndarray = field(init=False, repr=False)
    P: np.ndarray = field(init=False, repr=False)
    D: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        H = self.H
        if isinstance(H, bool) or not isinstance(H, (int, np.integer)) or H < 0:
            raise InputError("harmonics", H, "use an integer >= 0")
        N = self.N or HBOptions().samples(H)
        if N < 2 * H + 1:
            raise InputError("time_samples", N, f"use N >= 2H+1 = {2 * H + 1}")
        object.__setattr__(self, "N", int(N))
        theta = self.theta
        E = self.synthesis(theta)
        P = self._analysis_matrix(int(N))
        k = np.arange(1, H + 1)
        D = np.zeros((2 * H + 1, 2 * H + 1))
        D[2 * k - 1, 2 * k] = k       # new a_k = k b_k
        D[2 * k, 2 * k - 1] = -k      # new b_k = -k a_k
        for name, val in (("E", E), ("P", P), ("D", D)):
            val.setflags(write=False)
            object.__setattr__(self, name, val)

    @property
    def size(self) -> int:
        return 2 * self.H + 1

    @property
    def theta(self) -> np.ndarray:
        return 2.0 * np.pi * np.arange(self.N) / self.N

    @property
    def k(self) -> np.ndarray:
        """Harmonic number of each coefficient: [0, 1, 1, 2, 2, ...]."""
        return np.concatenate([[0], np.repeat(np.arange(1, self.H + 1), 2)])

    def synthesis(self, theta) -> np.ndarray:
        """Basis functions [1, cos k theta, sin k theta] at arbitrary phases, shape (len, 2H+1)."""
        theta = np.asarray(theta, dtype=float)
        out = np.empty(theta.shape + (self.size,))
        out[..., 0] = 1.0
        kt = theta[..., None] * np.arange(1, self.H + 1)
        out[..., 1::2] = np.cos(kt)
        out[..., 2::2] = np.sin(kt)
        return out

    def _analysis_matrix(self, N) -> np.ndarray:
        return self.forward(np.eye(N))

    def forward(self, u: np.ndarray) -> np.ndarray:
        """Samples (N, ...) -> coefficients (2H+1, ...) by numpy.fft.rfft."""
        u = np.asarray(u, dtype=float)
        c = np.fft.rfft(u, axis=0) / self.N
        out = np.empty((self.size,) + u.shape[1:])
        out[0] = c[0].real
        H = self.H
        out[1::2] = 2.0 * c[1:H + 1].real
        out[2::2] = -2.0 * c[1:H + 1].imag
        if 2 * H == self.N:  # Nyquist harmonic is counted once
            out[2 * H - 1] *= 0.5
        return out

    def inverse(self, x: np.ndarray) -> np.ndarray:
        """Coefficients (2H+1, ...) -> samples (N, ...) by numpy.fft.irfft."""
        x = np.asarray(x, dtype=float)
        c = np.zeros((self.N // 2 + 1,) + x.shape[1:], dtype=complex)
        c[0] = x[0]
        c[1:self.H + 1] = 0.5 * (x[1::2] - 1j * x[2::2])
        return np.fft.irfft(c, n=self.N, axis=0) * self.N

    @staticmethod
    def to_complex(x: np.ndarray) -> np.ndarray:
        """Real coefficients (2H+1, ...) -> complex harmonics U_k (H+1, ...)."""
        x = np.asarray(x)
        return np.concatenate([x[:1].astype(complex), x[1::2] - 1j * x[2::2]])

    @staticmethod
    def from_complex(U: np.ndarray) -> np.ndarray:
        """Complex harmonics U_k (H+1, ...) -> real coefficients; Im U_0 is dropped."""
        U = np.asarray(U)
        H = U.shape[0] - 1
        out = np.empty((2 * H + 1,) + U.shape[1:])
        out[0] = U[0].real
        out[1::2] = U[1:].real
        out[2::2] = -U[1:].imag
        return out

    @staticmethod
    def complex_operator(Z: np.ndarray) -> np.ndarray:
        """Real (2H+1)x(2H+1) matrix of multiplying harmonic k by the complex Z_k (H+1,).

        ``U_k -> Z_k U_k`` acts on ``(a_k, b_k)`` as ``[[Re Z, Im Z], [-Im Z, Re Z]]``;
        the k = 0 entry uses Re Z_0 only.
        """
        Z = np.asarray(Z, dtype=complex)
        H = Z.size - 1
        M = np.zeros((2 * H + 1, 2 * H + 1))
        M[0, 0] = Z[0].real
        i = np.arange(1, H + 1)
        a, b = 2 * i - 1, 2 * i
        M[a, a] = M[b, b] = Z[1:].real
        M[a, b] = Z[1:].imag
        M[b, a] = -Z[1:].imag
        return M

    def parseval(self, x: np.ndarray) -> float:
        """Mean square <u^2> = a0^2 + 1/2 sum (a_k^2 + b_k^2)."""
        x = np.asarray(x)
        return float(x[0] ** 2 + 0.5 * np.sum(x[1:] ** 2))
