"""Fourier coefficients of a nonlinear force and their Jacobian: the quadratures.

For a signal ``u(theta)`` with real coefficients ``x`` (see
:mod:`hbcont.hb.basis`) and a law ``f``, a quadrature returns the coefficients
``F`` of ``f(u(theta))``,

    F_0 = (1/2pi) int f dtheta,  F_ak = (1/pi) int f cos k theta,  F_bk = (1/pi) int f sin k theta,

and ``dF/dx`` (the integrals of ``f'(u) phi_i phi_j``).  Every quadrature offers the same
methods (:class:`hbcont._typing.Quadrature`): ``evaluate(x, jacobian)``,
``evaluate_columns(X)``, ``derivative_harmonics(x, m_max)``,
``derivative_harmonics_many(X, m_max)``, ``pointwise_derivative(u)`` and ``finite_slope``.

* :class:`LinearLaw`: ``f = c u``, exact in coefficient space.
* :class:`UniformAFT` is the classical alternating frequency–time scheme on N
  equidistant samples with ``numpy.fft.rfft``.  It is exact for polynomial
  laws when N > (degree + 1) H, and converges only algebraically for kinked
  laws: for ``u|u|^(e-1)`` the error falls like N^-(e+1).
* :class:`~hbcont.hb.zero_crossing.ZeroCrossingQuadrature` integrates power laws
  piecewise between the zero crossings of ``u`` (Gauss–Jacobi, finite Jacobian for e < 1).
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..options import HBOptions
from .basis import HarmonicBasis
from .zero_crossing import ZeroCrossingQuadrature


class UniformAFT:
    """AFT on an N-point grid.

    For a polynomial law of degree d (``law.degree``) the grid has the smallest
    N that makes the force, the Jacobian and the derivative harmonics up to 2H
    exact: N = (d + 1) H + 1 (the integrands are trigonometric polynomials of
    degree (d + 1) H).  Other laws use the basis' grid (``minimal=False``).
    """

    def __init__(self, basis: HarmonicBasis, law, minimal: bool = True):
        degree = law.degree
        if minimal and degree:
            basis = HarmonicBasis(basis.H, max((degree + 1) * basis.H + 1, 2 * basis.H + 1))
        self.basis = basis
        self.law = law
        self._exact_to = (basis.N - 1 - (degree - 1) * basis.H) if degree else None

    def evaluate(self, x, jacobian: bool = True):
        b = self.basis
        u = b.E @ x
        F = b.P @ self.law.force(u)
        if not jacobian:
            return F, None
        J = b.P @ (self.law.derivative(u)[:, None] * b.E)
        return F, J

    def derivative_harmonics(self, x, m_max: int) -> np.ndarray:
        """Complex Fourier coefficients h_m = (1/2pi) int f'(u) e^{-i m theta}, m = 0..m_max."""
        b = self.basis
        top = self._exact_to if self._exact_to is not None else b.N // 2
        if m_max > top:
            raise ValueError(f"time_samples: N = {b.N} resolves derivative harmonics up to {top}, not {m_max}")
        return np.fft.rfft(self.law.derivative(b.E @ x))[:m_max + 1] / b.N

    def derivative_harmonics_many(self, X, m_max: int) -> np.ndarray:
        """:meth:`derivative_harmonics` of every column of X (2H+1, P) at once: shape (P, m_max + 1)."""
        b = self.basis
        top = self._exact_to if self._exact_to is not None else b.N // 2
        if m_max > top:
            raise ValueError(f"time_samples: N = {b.N} resolves derivative harmonics up to {top}, not {m_max}")
        return (np.fft.rfft(self.law.derivative(b.E @ X), axis=0)[:m_max + 1] / b.N).T

    def evaluate_columns(self, X) -> np.ndarray:
        """Force coefficients of every column of X (2H+1, P) at once."""
        return self.evaluate(X, jacobian=False)[0]

    @property
    def finite_slope(self) -> bool:
        """The law's derivative is bounded."""
        return self.law.bounded_slope

    def pointwise_derivative(self, u) -> np.ndarray:
        """f'(u) at the values u."""
        return self.law.derivative(np.asarray(u, dtype=float))


class LinearLaw:
    """``f(u) = c u``: exact in coefficient space, no sampling (F = c x, J = c I)."""

    finite_slope = True

    def __init__(self, basis: HarmonicBasis, law):
        self.law = law
        self.coefficient = float(law.coefficient)
        self._J = self.coefficient * np.eye(basis.size)

    def evaluate(self, x, jacobian: bool = True):
        return self.coefficient * np.asarray(x, dtype=float), (self._J if jacobian else None)

    def evaluate_columns(self, X) -> np.ndarray:
        """Force coefficients of every column of X: c X."""
        return self.evaluate(X, jacobian=False)[0]

    def pointwise_derivative(self, u) -> np.ndarray:
        """The constant slope c, broadcast to the shape of u."""
        return np.full(np.shape(u), self.coefficient)

    def derivative_harmonics(self, x, m_max: int) -> np.ndarray:
        h = np.zeros(m_max + 1, dtype=complex)
        h[0] = self.coefficient
        return h

    def derivative_harmonics_many(self, X, m_max: int) -> np.ndarray:
        h = np.zeros((np.shape(X)[1], m_max + 1), dtype=complex)
        h[:, 0] = self.coefficient
        return h


def make_quadrature(basis: HarmonicBasis, law, options: HBOptions = HBOptions()):
    """The quadrature for ``law`` chosen by ``options.quadrature``.

    ``"auto"``: exact for linear laws (degree 1), the minimal uniform AFT for other
    polynomial laws, zero-crossing Gauss–Jacobi otherwise; ``"uniform"`` forces the
    N-point AFT, ``"zero-crossing"`` the piecewise quadrature.

    Parameters
    ----------
    basis : HarmonicBasis
    law : ForceLaw
    options : HBOptions

    Returns
    -------
    LinearLaw, UniformAFT or ZeroCrossingQuadrature
    """
    method = options.quadrature
    if method == "auto" and law.degree == 1:
        return LinearLaw(basis, law)
    if method == "uniform":
        return UniformAFT(basis, law, minimal=False)
    if method == "auto" and law.smooth:
        return UniformAFT(basis, law)
    if method in ("auto", "zero-crossing"):
        return ZeroCrossingQuadrature(basis, law, options)
    raise InputError("quadrature", method, "use 'auto', 'uniform' or 'zero-crossing'")
