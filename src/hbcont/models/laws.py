"""More element laws: a unilateral spring (gap), regularised Coulomb friction, the Jenkins element, user laws.

Each law carries the attributes of :class:`hbcont._typing.ForceLaw` (``coefficient``,
``smooth``, ``degree``, ``exponent``, ``bounded_slope``) plus ``quadrature``, the name of
the quadrature that integrates it (:func:`hbcont.hb.aft.make_quadrature`), and
``breakpoints``, the values of its argument where it has a kink (what the time integrator
stops at, :mod:`hbcont.timedomain.mdof_ode`):

* :class:`Gap` — ``k (u - g)`` for u > g, else 0 (optionally two-sided: a dead zone of
  half-width g); piecewise linear, integrated between the crossings of ``u = +-g``
  (:mod:`hbcont.hb.breakpoints`).
* :class:`TanhFriction` — ``F tanh(u / eps)``, Coulomb friction regularised over the
  velocity scale eps; smooth, uniform AFT.
* :class:`Jenkins` — a spring k in series with a Coulomb slider of slip force F_s (elastic
  dry friction); the force has memory, so it is defined on a whole period of samples and
  marched until periodic (:mod:`hbcont.hb.hysteresis`).
* :class:`~hbcont.models.user_law.UserLaw` (its own module) — any object with vectorised
  ``force(u)`` and ``derivative(u)``, through the uniform AFT.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError

#: the value of ``exponent`` for laws that are not power laws (the attribute exists for the protocol)
NOT_A_POWER_LAW = float("nan")


def _finite(name, value, positive=False):
    v = float(value)
    if not np.isfinite(v) or (positive and v <= 0):
        raise InputError(name, value, "use a finite number" + (" > 0" if positive else ""))
    return v


@dataclass(frozen=True)
class Gap:
    """Unilateral spring: ``f(u) = k (u - g)`` for u > g, else 0 (contact opening at the clearance g).

    With ``two_sided`` also ``f(u) = k (u + g)`` for u < -g: a dead zone |u| <= g (backlash).

    Attributes
    ----------
    stiffness : float
        k > 0, the contact stiffness.
    gap : float
        g, the clearance (any finite value for one side: g < 0 is a preloaded contact; >= 0 when two-sided).
    two_sided : bool
        Contact on both sides (default False).

    Raises
    ------
    InputError
        A non-positive stiffness, a non-finite gap, a negative gap with ``two_sided``.

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.models.laws import Gap
    >>> Gap(10.0, 0.05).force(np.array([0.0, 0.05, 0.15]))
    array([0., 0., 1.])
    """

    stiffness: float
    gap: float
    two_sided: bool = False

    quadrature = "breakpoints"
    smooth = False
    degree = 0
    bounded_slope = True
    exponent = NOT_A_POWER_LAW

    def __post_init__(self):
        _finite("stiffness", self.stiffness, positive=True)
        _finite("gap", self.gap)
        if self.two_sided and self.gap < 0:
            raise InputError("gap", self.gap, "a two-sided gap (dead zone) needs gap >= 0")

    @property
    def coefficient(self) -> float:
        """The contact stiffness k."""
        return float(self.stiffness)

    @property
    def breakpoints(self) -> tuple:
        """Where the slope jumps: (g,), or (-g, g) when two-sided."""
        return (-float(self.gap), float(self.gap)) if self.two_sided else (float(self.gap),)

    def force(self, u):
        """The contact force ``k max(u - g, 0)`` (plus ``k min(u + g, 0)`` when two-sided).

        Parameters
        ----------
        u : array_like
            Samples of the argument.

        Returns
        -------
        array, the shape of ``u``
        """
        u = np.asarray(u, dtype=float)
        f = self.stiffness * np.maximum(u - self.gap, 0.0)
        if self.two_sided:
            f = f + self.stiffness * np.minimum(u + self.gap, 0.0)
        return f

    def derivative(self, u):
        """The slope: k where the contact is closed, else 0.

        Parameters
        ----------
        u : array_like
            Samples of the argument.

        Returns
        -------
        array, the shape of ``u``
        """
        u = np.asarray(u, dtype=float)
        closed = (u > self.gap) | ((u < -self.gap) if self.two_sided else False)
        return np.where(closed, float(self.stiffness), 0.0)


@dataclass(frozen=True)
class TanhFriction:
    """Regularised Coulomb friction ``f(u) = F tanh(u / eps)`` of a sliding velocity u.

    Attributes
    ----------
    coefficient : float
        F > 0, the friction force (mu times the normal load).
    epsilon : float
        eps > 0, the velocity over which the force changes sign (smaller is closer to Coulomb and
        needs more time samples: resolve eps / max|u'| per period).

    Raises
    ------
    InputError
        A non-positive F or eps.

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.models.laws import TanhFriction
    >>> TanhFriction(0.5, 1e-3).force(np.array([-1.0, 0.0, 1.0]))
    array([-0.5,  0. ,  0.5])
    """

    coefficient: float
    epsilon: float

    quadrature = "uniform"
    smooth = False
    degree = 0
    bounded_slope = True
    exponent = NOT_A_POWER_LAW
    breakpoints = ()

    def __post_init__(self):
        _finite("coefficient", self.coefficient, positive=True)
        _finite("epsilon", self.epsilon, positive=True)

    def force(self, u):
        """``F tanh(u / eps)``.

        Parameters
        ----------
        u : array_like
            Samples of the sliding velocity.

        Returns
        -------
        array, the shape of ``u``
        """
        return self.coefficient * np.tanh(np.asarray(u, dtype=float) / self.epsilon)

    def derivative(self, u):
        """``(F / eps) / cosh^2(u / eps)``.

        Parameters
        ----------
        u : array_like
            Samples of the sliding velocity.

        Returns
        -------
        array, the shape of ``u``
        """
        t = np.tanh(np.asarray(u, dtype=float) / self.epsilon)
        return self.coefficient / self.epsilon * (1.0 - t * t)


@dataclass(frozen=True)
class Jenkins:
    """Elastic dry friction: a spring k in series with a Coulomb slider of slip force F_s.

    The force ``f = k (u - w)`` follows the displacement u while it sticks (|f| < F_s, the
    slider w at rest) and stays at ``+-F_s`` while it slips.  It depends on the history of
    u, so :meth:`force` takes one period of equidistant samples and returns the periodic
    force (marched twice around the period from a slider centred in the range of u: after
    one slip the state has forgotten its start); without slip the slider stays centred.

    Attributes
    ----------
    stiffness : float
        k > 0, the tangential stiffness of the stuck contact.
    limit : float
        F_s > 0, the slip force (mu times the normal load).

    Raises
    ------
    InputError
        A non-positive k or F_s.

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.models.laws import Jenkins
    >>> u = np.cos(2 * np.pi * np.arange(8) / 8)
    >>> Jenkins(1.0, 0.5).force(u).round(3)
    array([ 0.5  ,  0.207, -0.5  , -0.5  , -0.5  , -0.207,  0.5  ,  0.5  ])
    """

    stiffness: float
    limit: float

    quadrature = "hysteretic"
    smooth = False
    degree = 0
    bounded_slope = True
    exponent = NOT_A_POWER_LAW
    breakpoints = ()

    def __post_init__(self):
        _finite("stiffness", self.stiffness, positive=True)
        _finite("limit", self.limit, positive=True)

    @property
    def coefficient(self) -> float:
        """The stuck stiffness k."""
        return float(self.stiffness)

    def march(self, u):
        """The periodic slider state along one period of samples.

        With a range of u above 2 F_s / k the periodic state at the global maximum of u is
        known (the slider at ``u_max - F_s / k``, slipping), so one pass from there gives the
        periodic force: u is split into monotone runs, on each of which the slider is pushed by
        ``u -+ F_s / k`` (a running max or min, vectorised).  Exact when u is monotone between
        consecutive samples (include the extrema of u among the samples).

        Parameters
        ----------
        u : (N,) array_like
            Samples of one period of the displacement, in phase order.

        Returns
        -------
        (f, anchor)
            The force (N,) and, per sample, the index of the sample where the slider last moved
            (``anchor[i] == i`` while slipping), or -1 everywhere when the element never slips
            (the slider centred in the range of u).
        """
        u = np.asarray(u, dtype=float).ravel()
        n, r, k = u.size, self.limit / self.stiffness, self.stiffness
        if u.max() - u.min() <= 2.0 * r:
            return np.clip(k * (u - 0.5 * (u.max() + u.min())), -self.limit, self.limit), np.full(n, -1)
        top = int(np.argmax(u))
        v = np.roll(u, -top)
        step = np.diff(np.append(v, v[0]))
        turns = np.flatnonzero(step[1:] * step[:-1] < 0) + 1
        w, a = v[0] - r, 0
        ws, anchors = np.empty(n), np.empty(n, dtype=int)
        ws[0], anchors[0] = w, 0
        for s_, e_ in zip(np.concatenate([[0], turns]), np.concatenate([turns, [n - 1]])):
            seg = v[s_ + 1:e_ + 1]
            if not seg.size:
                continue
            slip = seg - r >= w if seg[-1] >= v[s_] else seg + r <= w
            ws[s_ + 1:e_ + 1] = np.maximum(w, seg - r) if seg[-1] >= v[s_] else np.minimum(w, seg + r)
            idx = np.arange(s_ + 1, e_ + 1)
            anchors[s_ + 1:e_ + 1] = np.where(slip, idx, a)
            w, a = ws[e_], int(anchors[e_])
        f = np.clip(k * (v - ws), -self.limit, self.limit)
        return np.roll(f, top), (np.roll(anchors, top) + top) % n

    def force(self, u):
        """The periodic force along one period of samples u (see the class docstring).

        Parameters
        ----------
        u : (N,) array_like
            Equidistant samples of one period of the displacement.

        Returns
        -------
        (N,) array
        """
        return self.march(u)[0]

    def derivative(self, u):
        """The local slope along one period of samples: k while stuck, 0 while slipping.

        Parameters
        ----------
        u : (N,) array_like
            Equidistant samples of one period of the displacement.

        Returns
        -------
        (N,) array
        """
        _, anchor = self.march(u)
        return np.where(anchor == np.arange(anchor.size), 0.0, float(self.stiffness))
