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
* :class:`~hbcont.hb.breakpoints.BreakpointQuadrature` integrates piecewise-smooth laws
  (a gap) between the crossings of their breakpoints (Gauss–Legendre).
* :class:`~hbcont.hb.hysteresis.HysteresisAFT` marches a law with memory (the Jenkins
  element) around the sampled period.
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..options import HBOptions
from .basis import HarmonicBasis
from ..models.nonlinear import PowerLaw
from .polynomial_force import PiecewisePolynomialForce, is_even_integer
from .graded import GradedZeroCrossingQuadrature
from .breakpoints import BreakpointQuadrature
from .hysteresis import HysteresisAFT
from .zero_crossing import ZeroCrossingQuadrature


class UniformAFT:
    """The classical alternating frequency–time scheme on an N-point grid.

    For a polynomial law of degree d (``law.degree``) the grid has the smallest
    N that makes the force, the Jacobian and the derivative harmonics up to 2H
    exact: N = (d + 1) H + 1 (the integrands are trigonometric polynomials of
    degree (d + 1) H).  Other laws use the basis' grid (``minimal=False``), where
    a kinked law u|u|^(e-1) converges like N^-(e+1).

    Parameters
    ----------
    basis : HarmonicBasis
        Supplies H and the sample grid.
    law : ForceLaw
        The scalar law f(u) (:mod:`hbcont.models.nonlinear`).
    minimal : bool
        Use the smallest exact grid for a polynomial law (default True).

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.hb.aft import UniformAFT
    >>> from hbcont.hb.basis import HarmonicBasis
    >>> from hbcont.models.nonlinear import Cubic
    >>> aft = UniformAFT(HarmonicBasis(3), Cubic(1.0))     # cos^3 = 3/4 cos + 1/4 cos 3 theta
    >>> F, J = aft.evaluate(np.array([0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]))
    >>> aft.basis.N, round(float(F[1]), 12), round(float(F[5]), 12)
    (13, 0.75, 0.25)
    """

    def __init__(self, basis: HarmonicBasis, law, minimal: bool = True):
        degree = law.degree
        if minimal and degree:
            basis = HarmonicBasis(basis.H, max((degree + 1) * basis.H + 1, 2 * basis.H + 1))
        self.basis = basis
        self.law = law
        self._exact_to = (basis.N - 1 - (degree - 1) * basis.H) if degree else None

    def evaluate(self, x, jacobian: bool = True):
        """Fourier coefficients of f(u(theta)) and their Jacobian.

        Sampled on the grid: ``F = P f(E x)``, ``J = P diag(f'(E x)) E``.

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of the argument u(theta) of the law.
        jacobian : bool
            Also return dF/dx (default True).

        Returns
        -------
        (F, J)
            F (2H+1,): ``F_0 = (1/2pi) int f``, ``F_ak, F_bk = (1/pi) int f (cos, sin) k theta``;
            J (2H+1, 2H+1): dF/dx, or None when ``jacobian`` is False.
        """
        b = self.basis
        u = b.E @ x
        F = b.P @ self.law.force(u)
        if not jacobian:
            return F, None
        J = b.P @ (self.law.derivative(u)[:, None] * b.E)
        return F, J

    def derivative_harmonics(self, x, m_max: int) -> np.ndarray:
        """Complex Fourier coefficients h_m = (1/2pi) int f'(u(theta)) e^{-i m theta} dtheta, m = 0..m_max.

        The periodic coefficients of the variational equations (:mod:`hbcont.hb.variational`).

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of the argument u(theta) of the law.
        m_max : int
            Highest coefficient (2H for Hill's method).

        Returns
        -------
        (m_max+1,) complex array

        Raises
        ------
        ValueError
            When the grid does not resolve coefficients up to ``m_max`` exactly
            (N - 1 - (d - 1) H for a polynomial of degree d, N/2 otherwise).
        """
        return self.derivative_harmonics_many(np.asarray(x, dtype=float)[:, None], m_max)[0]

    def derivative_harmonics_many(self, X, m_max: int) -> np.ndarray:
        """:meth:`derivative_harmonics` of every column of X at once.

        Parameters
        ----------
        X : (2H+1, P) array
            P coefficient vectors of the argument, one per column.
        m_max : int
            Highest coefficient.

        Returns
        -------
        (P, m_max+1) complex array

        Raises
        ------
        ValueError
            As :meth:`derivative_harmonics`, when the grid does not resolve ``m_max``.
        """
        b = self.basis
        top = self._exact_to if self._exact_to is not None else b.N // 2
        if m_max > top:
            raise ValueError(f"time_samples: N = {b.N} resolves derivative harmonics up to {top}, not {m_max}")
        h = (np.fft.rfft(self.law.derivative(b.E @ X), axis=0)[:m_max + 1] / b.N).T
        if h.shape[1] < m_max + 1:       # f' of a polynomial of degree d has no harmonic above (d - 1) H
            h = np.hstack([h, np.zeros((h.shape[0], m_max + 1 - h.shape[1]), dtype=complex)])
        return h

    def evaluate_columns(self, X) -> np.ndarray:
        """Force coefficients of every column of X at once.

        Parameters
        ----------
        X : (2H+1, P) array
            P coefficient vectors of the argument, one per column.

        Returns
        -------
        (2H+1, P) array
        """
        return self.evaluate(X, jacobian=False)[0]

    @property
    def finite_slope(self) -> bool:
        """The law's derivative is bounded (``law.bounded_slope``)."""
        return self.law.bounded_slope

    def pointwise_derivative(self, u) -> np.ndarray:
        """f'(u) at the values u.

        Parameters
        ----------
        u : array_like
            Values of the argument.

        Returns
        -------
        array, the shape of ``u``
        """
        return self.law.derivative(np.asarray(u, dtype=float))


class LinearLaw:
    """``f(u) = c u``: exact in coefficient space, no sampling (F = c x, J = c I).

    Parameters
    ----------
    basis : HarmonicBasis
        Supplies the coefficient count 2H+1.
    law : ForceLaw
        The scalar law f(u) (:mod:`hbcont.models.nonlinear`).
        Only ``law.coefficient`` is used.
    """

    finite_slope = True

    def __init__(self, basis: HarmonicBasis, law):
        self.law = law
        self.coefficient = float(law.coefficient)
        self._J = self.coefficient * np.eye(basis.size)

    def evaluate(self, x, jacobian: bool = True):
        """Fourier coefficients of f(u(theta)) and their Jacobian.

        Exact: ``F = c x`` and ``J = c I``.

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of the argument u(theta) of the law.
        jacobian : bool
            Also return dF/dx (default True).

        Returns
        -------
        (F, J)
            F (2H+1,): ``F_0 = (1/2pi) int f``, ``F_ak, F_bk = (1/pi) int f (cos, sin) k theta``;
            J (2H+1, 2H+1): dF/dx, or None when ``jacobian`` is False.
        """
        return self.coefficient * np.asarray(x, dtype=float), (self._J if jacobian else None)

    def evaluate_columns(self, X) -> np.ndarray:
        """Force coefficients of every column of X at once: ``c X``.

        Parameters
        ----------
        X : (2H+1, P) array
            P coefficient vectors of the argument, one per column.

        Returns
        -------
        (2H+1, P) array
        """
        return self.evaluate(X, jacobian=False)[0]

    def pointwise_derivative(self, u) -> np.ndarray:
        """The constant slope c, broadcast to the shape of u.

        Parameters
        ----------
        u : array_like
            Values of the argument.

        Returns
        -------
        array, the shape of ``u``
        """
        return np.full(np.shape(u), self.coefficient)

    def derivative_harmonics(self, x, m_max: int) -> np.ndarray:
        """Complex Fourier coefficients h_m = (1/2pi) int f'(u(theta)) e^{-i m theta} dtheta, m = 0..m_max.

        The periodic coefficients of the variational equations (:mod:`hbcont.hb.variational`).
        For ``f = c u`` this is ``h_0 = c`` and zero otherwise.

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of the argument u(theta) of the law.
        m_max : int
            Highest coefficient (2H for Hill's method).

        Returns
        -------
        (m_max+1,) complex array
        """
        h = np.zeros(m_max + 1, dtype=complex)
        h[0] = self.coefficient
        return h

    def derivative_harmonics_many(self, X, m_max: int) -> np.ndarray:
        """:meth:`derivative_harmonics` of every column of X at once: row after row ``[c, 0, ..., 0]``.

        Parameters
        ----------
        X : (2H+1, P) array
            P coefficient vectors of the argument, one per column.
        m_max : int
            Highest coefficient.

        Returns
        -------
        (P, m_max+1) complex array
        """
        h = np.zeros((np.shape(X)[1], m_max + 1), dtype=complex)
        h[:, 0] = self.coefficient
        return h


def make_quadrature(basis: HarmonicBasis, law, options: HBOptions = HBOptions()):
    """The quadrature for ``law`` chosen by ``options.quadrature``.

    ``"auto"``: exact for linear laws (degree 1), the minimal uniform AFT for other
    polynomial laws, the closed form between the zero crossings for power laws with an
    even integer exponent (:class:`~hbcont.hb.polynomial_force.PiecewisePolynomialForce`,
    exact to rounding), the graded zero-crossing quadrature for laws with an unbounded slope
    (exponent < 1: accurate next to grazing points, :mod:`hbcont.hb.graded`), zero-crossing
    Gauss–Jacobi otherwise; ``"uniform"`` forces the N-point AFT, ``"zero-crossing"`` the
    plain piecewise quadrature, ``"closed-form"`` the closed form (even integer exponents
    only), ``"graded"`` the graded one for every non-polynomial law.
    The other laws name their quadrature (``law.quadrature``, :mod:`hbcont.models.laws`):
    ``"breakpoints"`` (a gap: Gauss–Legendre between the crossings of its breakpoints; the
    N-point AFT with ``"uniform"``), ``"uniform"`` (regularised friction, user laws) and
    ``"hysteretic"`` (the Jenkins element, always marched on its own grid).

    Parameters
    ----------
    basis : HarmonicBasis
        H and the sample grid (N = ``options.samples(H)`` in the residuals).
    law : ForceLaw
        The scalar law (:class:`~hbcont.models.nonlinear.PowerLaw`,
        :class:`~hbcont.models.nonlinear.Cubic`).
    options : HBOptions
        ``quadrature`` and the zero-crossing settings (default ``HBOptions()``).

    Returns
    -------
    LinearLaw, UniformAFT, PiecewisePolynomialForce, ZeroCrossingQuadrature, GradedZeroCrossingQuadrature,
    BreakpointQuadrature or HysteresisAFT
        All with the methods of :class:`hbcont._typing.Quadrature`.

    Raises
    ------
    InputError
        For an unknown ``options.quadrature``, or ``"closed-form"`` for a law that is not a
        power law with an even integer exponent.

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.hb.aft import make_quadrature
    >>> from hbcont.hb.basis import HarmonicBasis
    >>> from hbcont.hb.first_harmonic import power_law_lambda
    >>> from hbcont.models.nonlinear import PowerLaw
    >>> quad = make_quadrature(HarmonicBasis(3), PowerLaw(1.0, 0.5))
    >>> F, _ = quad.evaluate(np.array([0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]))
    >>> type(quad).__name__, bool(abs(F[1] - power_law_lambda(0.5)) < 1e-12)
    ('GradedZeroCrossingQuadrature', True)
    """
    method = options.quadrature
    kind = law.quadrature
    if kind == "hysteretic":
        return HysteresisAFT(basis, law, options)
    if kind == "uniform" or (kind == "breakpoints" and method == "uniform"):
        return UniformAFT(basis, law, minimal=False)
    if kind == "breakpoints":
        return BreakpointQuadrature(basis, law, options)
    adaptive = method in ("auto", "graded")
    if adaptive and law.degree == 1:
        return LinearLaw(basis, law)
    if method == "uniform":
        return UniformAFT(basis, law, minimal=False)
    if adaptive and law.smooth:
        return UniformAFT(basis, law)
    closed = isinstance(law, PowerLaw) and is_even_integer(law.exponent)
    if method == "closed-form" or (method == "auto" and closed):
        if not closed:
            raise InputError("quadrature", method, "the closed form needs a power law with an even integer "
                             "exponent; use 'auto' or 'zero-crossing'")
        return PiecewisePolynomialForce(basis, law, options)
    if method == "graded" or (method == "auto" and not law.bounded_slope):
        return GradedZeroCrossingQuadrature(basis, law, options)
    if method in ("auto", "zero-crossing"):
        return ZeroCrossingQuadrature(basis, law, options)
    raise InputError("quadrature", method, "use 'auto', 'uniform', 'zero-crossing', 'closed-form' or 'graded'")
