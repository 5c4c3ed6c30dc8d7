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

    Parameters
    ----------
    period : int
        n: the orbit has period n 2 pi / Omega and is expanded in harmonics of Omega / n.
    harmonics : int
        H, the number of those harmonics.

    Returns
    -------
    int

    Raises
    ------
    InputError
        A period that is not an integer >= 1, or one above H (named ``analysis.period`` /
        ``analysis.harmonics``).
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

    Parameters
    ----------
    H : int
        Highest harmonic, >= 0.
    N : int, optional
        Number of time samples per period, >= 2H+1; 0 (default) takes
        :meth:`hbcont.options.HBOptions.samples`: ``max(64, 8 (2H+1))``.

    Attributes
    ----------
    H : int
        Highest harmonic.
    N : int
        Number of time samples per period.
    E : (N, 2H+1) array
        Synthesis: ``u(theta_j) = E @ x``.
    P : (2H+1, N) array
        Analysis (trapezoidal rule, equal to ``forward``): ``x = P @ u``.
    D : (2H+1, 2H+1) array
        Derivative d/dtheta in coefficient space: ``(a_k, b_k) -> (k b_k, -k a_k)``.

    Raises
    ------
    InputError
        For H that is not an integer >= 0, or N < 2H+1.

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.hb.basis import HarmonicBasis
    >>> b = HarmonicBasis(2)                       # u = 0.5 + cos(theta) + 0.25 sin(2 theta)
    >>> x = np.array([0.5, 1.0, 0.0, 0.0, 0.25])
    >>> b.N, b.k
    (64, array([0, 1, 1, 2, 2]))
    >>> bool(np.allclose(b.forward(b.inverse(x)), x)), b.parseval(x)
    (True, 0.78125)
    >>> b.to_complex(x)
    array([0.5+0.j  , 1. +0.j  , 0. -0.25j])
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
        """Number of real coefficients, 2H+1."""
        return 2 * self.H + 1

    @property
    def theta(self) -> np.ndarray:
        """The sample phases theta_j = 2 pi j / N, j = 0..N-1, shape (N,)."""
        return 2.0 * np.pi * np.arange(self.N) / self.N

    @property
    def k(self) -> np.ndarray:
        """Harmonic number of each coefficient: [0, 1, 1, 2, 2, ...]."""
        return np.concatenate([[0], np.repeat(np.arange(1, self.H + 1), 2)])

    def synthesis(self, theta) -> np.ndarray:
        """Basis functions [1, cos theta, sin theta, ..., cos H theta, sin H theta] at arbitrary phases.

        Parameters
        ----------
        theta : float or array_like
            Phases theta = Omega T [rad].

        Returns
        -------
        array of shape ``theta.shape + (2H+1,)``
            ``synthesis(theta) @ x`` is u(theta).
        """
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
        """Samples -> real coefficients by ``numpy.fft.rfft`` (the analysis of the AFT).

        The trapezoidal rule on the grid; with N = 2H the Nyquist cosine is counted once.

        Parameters
        ----------
        u : (N, ...) array
            Samples at the phases :attr:`theta` (any trailing shape).

        Returns
        -------
        (2H+1, ...) array
            ``[a0, a1, b1, ..., aH, bH]`` along the first axis.
        """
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
        """Real coefficients -> samples by ``numpy.fft.irfft`` (the synthesis of the AFT).

        Parameters
        ----------
        x : (2H+1, ...) array
            Real coefficients along the first axis.

        Returns
        -------
        (N, ...) array
            u at the phases :attr:`theta`.
        """
        x = np.asarray(x, dtype=float)
        c = np.zeros((self.N // 2 + 1,) + x.shape[1:], dtype=complex)
        c[0] = x[0]
        c[1:self.H + 1] = 0.5 * (x[1::2] - 1j * x[2::2])
        return np.fft.irfft(c, n=self.N, axis=0) * self.N

    @staticmethod
    def to_complex(x: np.ndarray) -> np.ndarray:
        """Real coefficients -> complex harmonics ``U_0 = a0, U_k = a_k - i b_k``.

        Parameters
        ----------
        x : (2H+1, ...) array

        Returns
        -------
        (H+1, ...) complex array
            With ``u = Re sum_k U_k e^{i k theta}``.
        """
        x = np.asarray(x)
        return np.concatenate([x[:1].astype(complex), x[1::2] - 1j * x[2::2]])

    @staticmethod
    def from_complex(U: np.ndarray) -> np.ndarray:
        """Complex harmonics -> real coefficients (inverse of :meth:`to_complex`); Im U_0 is dropped.

        Parameters
        ----------
        U : (H+1, ...) complex array

        Returns
        -------
        (2H+1, ...) array
        """
        U = np.asarray(U)
        H = U.shape[0] - 1
        out = np.empty((2 * H + 1,) + U.shape[1:])
        out[0] = U[0].real
        out[1::2] = U[1:].real
        out[2::2] = -U[1:].imag
        return out

    @staticmethod
    def complex_operator(Z: np.ndarray) -> np.ndarray:
        """Real (2H+1) x (2H+1) matrix of multiplying harmonic k by the complex Z_k.

        ``U_k -> Z_k U_k`` acts on ``(a_k, b_k)`` as ``[[Re Z, Im Z], [-Im Z, Re Z]]``;
        the k = 0 entry uses Re Z_0 only.

        Parameters
        ----------
        Z : (H+1,) complex array
            One factor per harmonic (e.g. a receptance at k Omega).

        Returns
        -------
        (2H+1, 2H+1) array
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
        """Mean square <u^2> = a0^2 + 1/2 sum_k (a_k^2 + b_k^2) over one period.

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients of u.

        Returns
        -------
        float
        """
        x = np.asarray(x)
        return float(x[0] ** 2 + 0.5 * np.sum(x[1:] ** 2))
