"""Nonlinear force laws of a scalar argument (a displacement or a velocity).

Each law gives the force and its derivative on an array of samples; the
harmonic-balance quadratures in :mod:`hbcont.hb.aft` turn them into Fourier
coefficients.  A law is *smooth* when its force is a polynomial (then a
uniform-grid AFT with enough samples is exact); otherwise the force has a
kink or an infinite slope at zero and is integrated piecewise between the
zero crossings (``docs/theory.md``, "Integrating power laws").

Every law declares what the quadratures and the stability methods need to know
(:class:`hbcont._typing.ForceLaw`): ``coefficient``, ``smooth``, ``degree`` (the
polynomial degree, 0 when not a polynomial), ``exponent`` (of a power law) and
``bounded_slope`` (f' finite everywhere).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.special import gammaln

from ..errors import InputError
from ..limits import MAX_EXPONENT


@dataclass(frozen=True)
class PowerLaw:
    """``f(u) = c u |u|^(e-1)`` for a real exponent e > 0 (sign-safe).

    ``f'(u) = c e |u|^(e-1)``, infinite at u = 0 when e < 1.

    Attributes
    ----------
    coefficient : float
        c, finite.
    exponent : float
        e, 0 < e <= 10 (:data:`hbcont.limits.MAX_EXPONENT`).

    Raises
    ------
    InputError
        An exponent outside (0, 10] or a non-finite coefficient.

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.models.nonlinear import PowerLaw
    >>> law = PowerLaw(2.0, 0.5)
    >>> law.force(np.array([-4.0, 0.0, 4.0])), law.smooth, law.bounded_slope
    (array([-4.,  0.,  4.]), False, False)
    """

    coefficient: float
    exponent: float

    #: integrated between the zero crossings of u (:mod:`hbcont.hb.zero_crossing`) unless a polynomial
    quadrature = "power"

    def __post_init__(self):
        if not (np.isfinite(self.exponent) and 0 < self.exponent <= MAX_EXPONENT):
            raise InputError("exponent", self.exponent, f"use 0 < exponent <= {MAX_EXPONENT:g}")
        if not np.isfinite(self.coefficient):
            raise InputError("coefficient", self.coefficient, "use a finite number")

    @property
    def smooth(self) -> bool:
        """True for odd integer exponents, where u|u|^(e-1) = u^e is a polynomial."""
        e = self.exponent
        return float(e).is_integer() and int(e) % 2 == 1

    @property
    def degree(self) -> int:
        """Polynomial degree (odd integer exponents), else 0."""
        return int(self.exponent) if self.smooth else 0

    @property
    def bounded_slope(self) -> bool:
        """f'(u) = c e |u|^(e-1) is finite at u = 0 exactly when e >= 1."""
        return self.exponent >= 1.0

    @property
    def breakpoints(self) -> tuple:
        """Where the law is not smooth: (0.0,) unless it is a polynomial."""
        return () if self.smooth else (0.0,)

    def force(self, u):
        """The force ``c sign(u) |u|^e`` (``c u`` exactly for e = 1).

        Parameters
        ----------
        u : array_like
            Samples of the argument (a displacement or a velocity).

        Returns
        -------
        array, the shape of ``u``
            Finite for every e > 0, 0 at u = 0.
        """
        e = self.exponent
        if e == 1.0:
            return self.coefficient * u
        return self.coefficient * np.sign(u) * np.abs(u) ** e  # finite at u = 0 for every e > 0

    def derivative(self, u):
        """The slope ``f'(u) = c e |u|^(e-1)`` (the constant c for e = 1).

        Parameters
        ----------
        u : array_like
            Samples of the argument (a displacement or a velocity).

        Returns
        -------
        array, the shape of ``u``
            Infinite at u = 0 when e < 1.
        """
        e = self.exponent
        if e == 1.0:
            return np.full_like(np.asarray(u, dtype=float), self.coefficient)
        return self.coefficient * e * np.abs(u) ** (e - 1.0)


@dataclass(frozen=True)
class Cubic:
    """``f(u) = c u^3`` (the Duffing spring); ``f'(u) = 3 c u^2``."""

    coefficient: float

    smooth = True
    degree = 3
    exponent = 3.0
    bounded_slope = True
    quadrature = "power"
    breakpoints = ()

    def force(self, u):
        """The force ``c u^3``.

        Parameters
        ----------
        u : array_like
            Samples of the argument (a displacement or a velocity).

        Returns
        -------
        array, the shape of ``u``
            ``c u^3``.
        """
        return self.coefficient * u * u * u

    def derivative(self, u):
        """The slope ``f'(u) = 3 c u^2``.

        Parameters
        ----------
        u : array_like
            Samples of the argument (a displacement or a velocity).

        Returns
        -------
        array, the shape of ``u``
            ``3 c u^2``.
        """
        return 3.0 * self.coefficient * u * u


def power_law_lambda(e: float) -> float:
    """lambda_e of eq. (18): the first Fourier coefficient of ``c|c|^(e-1)``, c = cos.

    ``(1/pi) int_0^{2pi} |cos t|^(e+1) dt = (2/sqrt(pi)) Gamma(e/2+1)/Gamma(e/2+3/2)``;
    equals 1 at e = 1 and 3/4 at e = 3.

    Parameters
    ----------
    e : float
        The exponent (p or q), > 0.

    Returns
    -------
    float

    Examples
    --------
    >>> from hbcont.hb.first_harmonic import power_law_lambda
    >>> round(power_law_lambda(1.0), 12), round(power_law_lambda(3.0), 12)
    (1.0, 0.75)
    """
    return float(2.0 / np.sqrt(np.pi) * np.exp(gammaln(e / 2.0 + 1.0) - gammaln(e / 2.0 + 1.5)))


@dataclass(frozen=True)
class Polynomial:
    """``f(u) = sum_k c_k u^k`` over the powers k >= 1 of ``coefficients`` (a tuple of (k, c_k) pairs).

    A smooth law (the uniform AFT on (degree + 1) H + 1 samples is exact), odd or not: with an
    even power the force has a mean and the orbits lose the half-wave symmetry, which makes
    period doubling possible (e.g. the escape equation x'' + b x' + x - x^2 = F sin(w t),
    ``Polynomial(((2, -1.0),))`` on a unit oscillator; Thompson 1989).

    Parameters
    ----------
    coefficients : tuple of (int, float)
        The powers k >= 1 and their coefficients c_k.

    Examples
    --------
    >>> import numpy as np
    >>> law = Polynomial(((2, -1.0), (3, 0.5)))
    >>> law.force(np.array([2.0])), law.derivative(np.array([2.0])), law.degree
    (array([0.]), array([2.]), 3)
    """

    coefficients: tuple

    smooth = True
    exponent = None
    bounded_slope = True
    quadrature = "power"
    breakpoints = ()

    def __post_init__(self):
        pairs = tuple((int(k), float(c)) for k, c in self.coefficients)
        if not pairs or any(k < 1 or not np.isfinite(c) for k, c in pairs):
            raise InputError("coefficients", self.coefficients, "use (power >= 1, finite coefficient) pairs")
        object.__setattr__(self, "coefficients", pairs)

    @property
    def coefficient(self) -> float:
        """The coefficient of the highest power."""
        return max(self.coefficients)[1]

    @property
    def degree(self) -> int:
        """The highest power."""
        return max(k for k, _ in self.coefficients)

    def force(self, u):
        """f(u) = sum c_k u^k.

        Parameters
        ----------
        u : array_like
            The element coordinate.

        Returns
        -------
        ndarray
        """
        u = np.asarray(u, dtype=float)
        return sum(c * u ** k for k, c in self.coefficients)

    def derivative(self, u):
        """f'(u) = sum k c_k u^(k-1).

        Parameters
        ----------
        u : array_like
            The element coordinate.

        Returns
        -------
        ndarray
        """
        u = np.asarray(u, dtype=float)
        return sum(k * c * u ** (k - 1) for k, c in self.coefficients)
