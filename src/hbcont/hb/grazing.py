"""Grazing points of force laws with exponent < 1: the monitors a continuation follows, and notes.

A law ``u|u|^(e-1)`` with e < 1 has an unbounded slope at u = 0.  Where a local extremum of its
signal u(theta) passes through zero, a pair of zero crossings is born or dies: the orbit
*grazes* zero, and the harmonic-balance residual is continuous there but not differentiable
(its Jacobian grows like log(1/eps) for e = 1/2, like eps^(e - 1/2) below; ``docs/continuation.md``,
"Grazing points").  A :class:`LawMonitor` tells the continuation, for one law along a branch,

* the number of zero crossings of its signal (it changes, by two, exactly at a grazing point:
  the complete and cheap test that one was crossed);
* the signed margin of the extremum closest to zero (continuous through the grazing point when
  followed by its phase: the test function that locates it);
* the phase where a newborn pair sits.

Residuals build one monitor per law with an unbounded slope (``grazing_monitors()``); laws with
a bounded slope, and the paper's closed form, have none.
"""
from __future__ import annotations

import numpy as np

from ..options import HBOptions
from .graded import GradedZeroCrossingQuadrature
from .signals import grazing_margin


class LawMonitor:
    """The grazing geometry of one force law with an unbounded slope, as a function of (x, lam).

    Parameters
    ----------
    name : str
        What the law is, for tables and messages (e.g. ``"isolator spring (q = 0.5)"``).
    quadrature : ZeroCrossingQuadrature
        The law's quadrature; its geometry (zeros, extrema) is shared when it is the graded
        one, else a graded quadrature of the same law is made for the geometry only.
    signal : callable
        ``signal(x, lam) -> (2H+1,) array``: the coefficients of the law's argument
        (a displacement, or (Omega / n) D x for a velocity).

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.hb.aft import make_quadrature
    >>> from hbcont.hb.basis import HarmonicBasis
    >>> from hbcont.hb.grazing import LawMonitor
    >>> from hbcont.models.nonlinear import PowerLaw
    >>> b = HarmonicBasis(3)
    >>> m = LawMonitor("spring", make_quadrature(b, PowerLaw(1.0, 0.5)), lambda x, lam: x)
    >>> x = np.array([0.0, 1.0, 0.0, 0.0, 0.0, 0.34, 0.0])
    >>> m.count(x, 1.0), round(m.margin(x, 1.0)[0], 6)
    (6, -0.000697)
    """

    def __init__(self, name: str, quadrature, signal):
        self.name = name
        if not isinstance(quadrature, GradedZeroCrossingQuadrature):
            quadrature = GradedZeroCrossingQuadrature(quadrature.basis, quadrature.law, quadrature.options)
        self.quadrature = quadrature
        self.signal = signal

    def count(self, x, lam) -> int:
        """Number of zero crossings of the signal at (x, lam).

        Parameters
        ----------
        x : array
            The residual's unknowns.
        lam : float
            The parameter (Omega).

        Returns
        -------
        int
        """
        return self.quadrature.zero_count(self.signal(x, lam))

    def margin(self, x, lam, near: float | None = None) -> tuple:
        """Signed margin and phase of the extremum closest to zero (or nearest the phase ``near``).

        Parameters
        ----------
        x : array
        lam : float
        near : float, optional

        Returns
        -------
        (s, theta)
            s > 0: a valley of |u| without crossings, s < 0: a peak of |u| (:meth:`GradedZeroCrossingQuadrature.signed_margin`).
        """
        return self.quadrature.signed_margin(self.signal(x, lam), near)

    def pair_phase(self, x, lam) -> float:
        """Phase of the middle of the shortest interval between zero crossings (where a newborn pair sits).

        Parameters
        ----------
        x : array
        lam : float

        Returns
        -------
        float
        """
        return self.quadrature.pair_phase(self.signal(x, lam))


def ship_monitors(model, basis, spring, damper, period: int) -> list:
    """The monitors of the ship's isolator laws with an unbounded slope (q < 1, p < 1).

    Parameters
    ----------
    model : ShipModel
    basis : HarmonicBasis
    spring, damper : quadratures
        Of the spring on Delta and of the damper on Delta'.
    period : int
        n of period-n orbits (the velocity is (Omega / n) D x).

    Returns
    -------
    list of LawMonitor
    """
    out = []
    if not spring.finite_slope:
        out.append(LawMonitor(f"isolator spring (q = {model.q:g})", spring, lambda x, lam: np.asarray(x, float)))
    if not damper.finite_slope:
        out.append(LawMonitor(f"isolator damper (p = {model.p:g})", damper,
                              lambda x, lam: lam / period * (basis.D @ np.asarray(x, float))))
    return out


def element_monitors(basis, elements, nb: int, period: int) -> list:
    """The monitors of the MDOF element laws with an unbounded slope, per element coordinate.

    Parameters
    ----------
    basis : HarmonicBasis
    elements : list of (list, list)
        Per element coordinate: the quadratures on its displacement and on its velocity.
    nb : int
        2H+1 (the unknowns are stored coordinate after coordinate).
    period : int
        n of period-n orbits.

    Returns
    -------
    list of LawMonitor
    """
    out = []
    for j, (disp, vel) in enumerate(elements):
        sl = slice(j * nb, (j + 1) * nb)
        for q in disp:
            if not q.law.bounded_slope:
                out.append(LawMonitor(f"power law (e = {q.law.exponent:g}) on coordinate {j}", q,
                                      lambda x, lam, sl=sl: np.asarray(x, float)[sl]))
        for q in vel:
            if not q.law.bounded_slope:
                out.append(LawMonitor(f"power law (e = {q.law.exponent:g}) on the velocity of coordinate {j}", q,
                                      lambda x, lam, sl=sl: lam / period * (basis.D @ np.asarray(x, float)[sl])))
    return out


def grazing_notes(monitors, x, lam, options: HBOptions) -> list:
    """One sentence fragment per monitored law whose signal grazes zero at (x, lam).

    Parameters
    ----------
    monitors : list of LawMonitor
    x : array
    lam : float
    options : HBOptions
        ``grazing_threshold`` (smallest |local extremum| / max |u| that counts as grazing) and
        ``grazing_samples``.

    Returns
    -------
    list of str
        ``"the <law> grazes zero (margin <s>)"``.
    """
    out = []
    for m in monitors:
        signal = m.signal(x, lam)
        s = grazing_margin(m.quadrature.basis, signal, options.grazing_samples)
        if s < options.grazing_threshold:
            out.append(f"the {m.name} grazes zero (margin {abs(m.margin(x, lam)[0]):.1e})")
    return out


__all__ = ["LawMonitor", "ship_monitors", "element_monitors", "grazing_notes"]
