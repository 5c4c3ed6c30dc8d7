"""Zero-crossing quadrature that stays accurate next to grazing points (laws with exponent < 1).

The plain rule of :class:`~hbcont.hb.zero_crossing.ZeroCrossingQuadrature` (one n-point
Gauss–Jacobi rule per interval between zero crossings) is spectrally accurate only while
``|u|^(e-1)`` divided by its endpoint weight is analytic in a wide Bernstein ellipse around the
interval (Trefethen, *Approximation Theory and Approximation Practice*, ch. 19).  Next to a
grazing point it is not: a valley of |u| close to zero puts a complex-conjugate pair of zeros
of u at distance ``l = sqrt(2 |u_e / u''_e|)`` from the real axis, and just after the pair is born
the long neighbouring intervals end at a zero whose partner lies just outside.  The error then
becomes algebraic (up to 4.5e-4 relative on the paper's ship at H = 7), differs on the two
sides of the grazing point, and the *discrete* residual jumps there, so no corrector can cross.

:class:`GradedZeroCrossingQuadrature` decides per interval, cheapest first:

1. **the plain rule** when an embedded n/2-point rule agrees with it to ``graded_estimate_tol``
   on the force (spectral convergence: the n-point error is then ~ the square of that) and no
   cheap geometric trigger fires (a neighbouring zero, a root of the local cubic Taylor model at
   a zero, or a valley of |u| narrower than a fraction of the interval);
2. **a 2n-point rule** when the estimate is below ``graded_estimate_tol2`` and the complex zeros
   of u (:func:`~hbcont.hb.graded_geometry.complex_zeros`) show no narrow feature;
3. **graded panels** otherwise: the interval is split at its near-real complex zeros and
   graded geometrically (:class:`~hbcont.hb.graded_rules.PanelRules`) towards every
   near-singular point down to its scale.

No boundary terms enter dF/dx: f vanishes at the zeros and the integrand is continuous at the
interior breakpoints.  The signal's geometry is computed once per coefficient vector and
reused by the force, the Jacobian, the derivative harmonics and the grazing monitors.
"""
from __future__ import annotations

import numpy as np

from ..options import HBOptions
from .graded_geometry import TWO_PI, extrema, find_zeros, make_signal
from .graded_rules import PanelRules
from .graded_select import Intervals, RuleSelector
from .zero_crossing import ZeroCrossingQuadrature


class GradedZeroCrossingQuadrature(ZeroCrossingQuadrature):
    """Adaptive, graded Gauss–Jacobi quadrature of a power law between zero crossings.

    The plain rule where it is exact to rounding, a doubled rule or geometric panels where a
    near-singularity is close (module docstring); the same methods as the plain rule
    (:class:`hbcont._typing.Quadrature`) plus the grazing geometry of the signal.

    Parameters
    ----------
    basis : HarmonicBasis
    law : PowerLaw
        Exponent < 1 is where it is needed; any exponent works.
    options : HBOptions
        The plain rule's settings and the ``graded_*`` settings.

    Attributes
    ----------
    stats : dict
        ``calls``, ``plain``, ``double`` and ``graded``: how many rules of each kind were built.

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.hb.basis import HarmonicBasis
    >>> from hbcont.hb.graded import GradedZeroCrossingQuadrature
    >>> from hbcont.models.nonlinear import PowerLaw
    >>> q = GradedZeroCrossingQuadrature(HarmonicBasis(3), PowerLaw(1.0, 0.5))
    >>> for c in (0.3, 0.34):                 # cos t + c cos 3t grazes zero at t = pi/2 for c = 1/3
    ...     x = np.array([0.0, 1.0, 0.0, 0.0, 0.0, c, 0.0])
    ...     s, theta = q.signed_margin(x)
    ...     print(q.zero_count(x), f"{s:+.2e}", round(theta, 4))
    2 -1.00e+00 3.1416
    6 -6.97e-04 1.5007
    """

    def __init__(self, basis, law, options: HBOptions = HBOptions()):
        super().__init__(basis, law, options)
        o = options
        self._rules = PanelRules(self._tau.size, o.graded_panel_nodes, law.exponent, o.graded_ratio,
                                 o.graded_min_scale)
        self._last = (None, None)
        self._k3 = self._k2 * basis.k
        self._selector = RuleSelector(self)
        self.stats = {"calls": 0, "plain": 0, "double": 0, "graded": 0}

    # ------------------------------------------------------------ geometry (cached per signal)
    def signal(self, x):
        """The :class:`~hbcont.hb.graded_geometry.Signal` of x with its zero crossings (cached: the last x).

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients of the law's argument.

        Returns
        -------
        Signal
        """
        x = np.ascontiguousarray(x, dtype=float)
        key = x.tobytes()
        if self._last[0] == key:
            return self._last[1]
        sig = make_signal(self.basis, x)
        find_zeros(self, sig)
        self._last = (key, sig)
        return sig

    def zeros(self, x) -> np.ndarray:
        """Sorted zero crossings in [0, 2 pi), also three inside one grid cell (:func:`~hbcont.hb.graded_geometry.find_zeros`).

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients of the law's argument.

        Returns
        -------
        (z,) array
        """
        return self.signal(x).zeros

    def zero_count(self, x) -> int:
        """Number of zero crossings of u = S x (changes by two exactly at a grazing point).

        Parameters
        ----------
        x : (2H+1,) array

        Returns
        -------
        int
        """
        return int(self.signal(x).zeros.size)

    def signed_margin(self, x, near_theta: float | None = None) -> tuple:
        """(s, theta) of the extremum closest to zero, or of the extremum nearest the phase ``near_theta``.

        ``s = u_e sign(u''_e) / max|u|``: s > 0 a valley of |u| (no zero pair there yet), s < 0 a
        peak of |u|.  Followed by its phase, s is continuous through a grazing point; the minimum
        over extrema is not (it can switch extremum).

        Parameters
        ----------
        x : (2H+1,) array
        near_theta : float, optional

        Returns
        -------
        (float, float)
            (inf, nan) without extrema.
        """
        te, s = extrema(self, self.signal(x))
        if not te.size:
            return np.inf, np.nan
        if near_theta is None:
            k = int(np.argmin(np.abs(s)))
        else:
            k = int(np.argmin(np.abs(np.angle(np.exp(1j * (te - near_theta))))))
        return float(s[k]), float(te[k])

    def pair_phase(self, x) -> float:
        """Phase of the middle of the shortest interval between zero crossings (where a new pair sits).

        Parameters
        ----------
        x : (2H+1,) array

        Returns
        -------
        float
            nan with fewer than two crossings.
        """
        t = self.signal(x).zeros
        if t.size < 2:
            return np.nan
        iv = Intervals(t)
        k = int(np.argmin(iv.lens))
        return float(np.mod(iv.mid[k], TWO_PI))

    # ------------------------------------------------------------ the rule
    def rule(self, x):
        """The quadrature for the signal x: ``(theta, weight, S, u, F)`` (F None unless already summed), or None.

        None means no zero crossing and nothing near: the trapezoidal rule on the grid
        (:meth:`ZeroCrossingQuadrature._one_signed`).  Cached with the signal.

        Parameters
        ----------
        x : (2H+1,) array

        Returns
        -------
        tuple or None
        """
        sig = self.signal(x)
        if "rule" not in sig.cache:
            self.stats["calls"] += 1
            sig.cache["rule"] = self._selector.select(sig)
        return sig.cache["rule"]

    # ------------------------------------------------------------ quadrature
    def evaluate(self, x, jacobian: bool = True):
        """Fourier coefficients of f(u(theta)) and their Jacobian, accurate also next to grazing.

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of the argument u(theta) of the law.
        jacobian : bool
            Also return dF/dx (default True).

        Returns
        -------
        (F, J)
            As :meth:`ZeroCrossingQuadrature.evaluate`.
        """
        x = np.asarray(x, dtype=float)
        r = self.rule(x)
        if r is None:
            return self._one_signed(x, jacobian)
        _, weight, S, u, F = r
        Phi = S * self._scale
        if F is None:
            F = Phi.T @ (weight * self.law.force(u))
        if not jacobian:
            return F, None
        with np.errstate(divide="ignore"):
            d = self.law.derivative(u)
        d[~np.isfinite(d)] = 0.0
        return F, (Phi * (weight * d)[:, None]).T @ S

    def derivative_harmonics(self, x, m_max: int) -> np.ndarray:
        """Complex h_m = (1/2pi) int f'(u(theta)) e^{-i m theta} dtheta, m = 0..m_max, on the same nodes.

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients of the argument.
        m_max : int
            Highest coefficient.

        Returns
        -------
        (m_max+1,) complex array
        """
        x = np.asarray(x, dtype=float)
        r = self.rule(x)
        if r is None:
            return super().derivative_harmonics(x, m_max)
        theta, weight, _, u, _ = r
        with np.errstate(divide="ignore"):
            d = self.law.derivative(u)
        d[~np.isfinite(d)] = 0.0
        return (np.exp(-1j * np.outer(np.arange(m_max + 1), theta)) @ (weight * d)) / TWO_PI


__all__ = ["GradedZeroCrossingQuadrature"]
