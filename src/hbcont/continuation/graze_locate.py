"""Locating a grazing point inside a continuation step: regula falsi on exact hyperplane solutions.

Between two accepted points A and B whose zero counts of one law differ, a bracket [lo, hi] is
kept with count(lo) = count(A) != count(hi).  Each new point solves R = 0 on a hyperplane — on
the whole step, through the Hermite interpolant of A and B at the chord parameter tau with the
chord as normal; once the bracket is below ``GrazingOptions.local_plane`` of the step, through
the line between the bracket's ends with their chord as normal (a fold or another crossing in
the step cannot then capture the solve).  The solves use the exact residual and the relaxed
corrector, so located points satisfy the residual like every other point.

tau comes from Illinois regula falsi on the signed margin of the grazing extremum (followed by
its phase: the extremum in the shortest zero interval on the side with more zeros), which is
continuous through the grazing point; bisection when the margin does not bracket (e.g. the
extremum itself was born inside the step).  This is the test-function bracketing that
:mod:`hbcont.continuation.folds` uses for folds (Govaerts 2000), and the event location of
piecewise-smooth continuation (di Bernardo et al., *Piecewise-smooth Dynamical Systems*, 2008).
Solves that fail (Newton's small window around a near-triple zero) close the bracket in from
both sides; such an event stays ``"bracketed"`` and inserts no point.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .stepper import _solve


@dataclass
class GrazingEvent:
    """A grazing point crossed by a continuation step.

    Attributes
    ----------
    law : str
        The monitor's name (which element and law).
    omega : float
        Estimate of the parameter at the grazing point (the margin interpolated between lo and hi;
        at a near-triple zero, the parameter of the end that has the extremum).
    status : str
        ``"located"`` (both bracket points within ``locate_tol`` of grazing, or the bracket below
        ``omega_tol``, or one end within ``locate_tol`` while the other has no extremum at the
        pair's phase: a near-triple zero, where extrema and zeros are born together; the two
        points are inserted into the branch), ``"bracketed"`` (nothing inserted) or
        ``"not located"`` (location switched off or outside the window).
    lo, hi : (x, lam, s) or None
        The bracket's ends: on the side of the step's start, and the other side.
    lam_before, lam_after : float
        The parameter at the ends of the step (or of its part) that crossed it.
    count_before, count_after : int
        The zero counts at those ends.
    solves : int
        Hyperplane solves spent.
    pairs : int
        Grazing points merged into this one (the half-period twin of a symmetric orbit: 2).
    """

    law: str
    omega: float
    status: str
    lo: tuple | None
    hi: tuple | None
    lam_before: float
    lam_after: float
    count_before: int
    count_after: int
    solves: int = 0
    pairs: int = 1


def hermite(yA, tA, yB, tB, tau: float, w) -> np.ndarray:
    """The cubic Hermite interpolant of two points with unit tangents (scaled metric w) at tau in [0, 1].

    Parameters
    ----------
    yA, tA, yB, tB : (n+1,) arrays
    tau : float
    w : (n+1,) array
        Metric weights.

    Returns
    -------
    (n+1,) array
    """
    d = math.sqrt(float(np.dot(w * (yB - yA), yB - yA)))
    t2, t3 = tau * tau, tau ** 3
    return ((2 * t3 - 3 * t2 + 1) * yA + (t3 - 2 * t2 + tau) * d * tA + (3 * t2 - 2 * t3) * yB
            + (t3 - t2) * d * tB)


def hyperplane_solve(system, y_guess, normal, w, options, counters):
    """Newton on ``R(y) = 0, <w normal, y - y_guess> = 0`` with the relaxed corrector's limits.

    Converged when |R| <= ``options.ftol``, or |R| <= ``grazing.locate_ftol`` and the scaled update
    is below ``grazing.locate_xtol`` (or its quadratic estimate is); gives up after
    ``grazing.bad_steps`` updates that contract by less than ``grazing.contraction``.

    Parameters
    ----------
    system : Residual
    y_guess : (n+1,) array
        Start and point of the plane.
    normal : (n+1,) array
    w : (n+1,) array
        Metric weights.
    options : ContinuationOptions
    counters : dict
        ``linearize`` is incremented.

    Returns
    -------
    (y, converged)
    """
    g = options.grazing
    n = y_guess.size - 1
    y = y_guess.copy()
    A = np.empty((n + 1, n + 1))
    rhs = np.zeros(n + 1)
    wn = w * normal
    last = prev = None
    bad = 0
    for _ in range(g.max_iter + 1):
        r, Jx, Jl = system.linearize(y[:n], y[n], True)
        counters["linearize"] += 1
        rmax = float(np.abs(r).max())
        if not math.isfinite(rmax):
            return y, False
        if rmax <= options.ftol or (rmax <= g.locate_ftol and last is not None and (last <= g.locate_xtol or (
                prev is not None and last * last <= options.quadratic_factor * g.locate_xtol * prev))):
            return y, True
        A[:n, :n], A[:n, n], A[n] = Jx, Jl, wn
        rhs[:n], rhs[n] = -r, -np.dot(wn, y - y_guess)
        try:
            dy = _solve(A, rhs)
        except np.linalg.LinAlgError:
            return y, False
        size = math.sqrt(float(np.dot(w * dy, dy)))
        if not math.isfinite(size):
            return y, False
        bad = bad + 1 if last is not None and size > g.contraction * last else 0
        if bad >= g.bad_steps:
            return y, False
        y = y + dy
        prev, last = last, size
    return y, False


class _Bracket:
    """The state of one location: the bracket ends [tau, y, count], the falsi values, failed taus."""

    def __init__(self, A, B):
        self.lo = [0.0, A[0], A[2]]
        self.hi = [1.0, B[0], B[2]]
        self.f = None           # (f_lo, f_hi) of the regula falsi
        self.kept = 0           # which end the last falsi point replaced (+1 lo, -1 hi)
        self.fails = []
        self.toggle = False
        self.solves = 0
        self.theta = np.nan

    def margins(self, mon, g):
        """Signed margins at both ends of the extremum at the pair's phase (nan if not the same extremum)."""
        many = self.lo[1] if self.lo[2] > self.hi[2] else self.hi[1]
        self.theta = mon.pair_phase(many[:-1], many[-1])
        s_lo, th_lo = mon.margin(self.lo[1][:-1], self.lo[1][-1], self.theta)
        s_hi, th_hi = mon.margin(self.hi[1][:-1], self.hi[1][-1], self.theta)
        if not np.isfinite(self.theta) or abs(np.angle(np.exp(1j * (th_lo - th_hi)))) > g.phase_tol:
            return np.nan, np.nan
        return s_lo, s_hi

    def next_tau(self, s_lo, s_hi, g):
        """The next chord parameter: closing in on failed solves, regula falsi, or bisection."""
        lo, hi = self.lo[0], self.hi[0]
        span = hi - lo
        self.fails = [f for f in self.fails if lo < f < hi]
        if self.fails:
            f_lo, f_hi = min(self.fails), max(self.fails)
            if f_lo - lo < g.fail_gap and hi - f_hi < g.fail_gap:
                return None, "closed"
            self.toggle = not self.toggle
            left = (self.toggle or hi - f_hi < g.fail_gap) and f_lo - lo >= g.fail_gap
            return (0.5 * (lo + f_lo) if left else 0.5 * (f_hi + hi)), "bisect"
        if np.isfinite(s_lo) and np.sign(s_lo) != np.sign(s_hi):
            if self.f is None or self.kept == 0:
                self.f = [s_lo, s_hi]
            tau = lo + self.f[0] * span / (self.f[0] - self.f[1])
            return min(max(tau, lo + g.falsi_clamp * span), hi - g.falsi_clamp * span), "falsi"
        return 0.5 * (lo + hi), "bisect"

    def keep(self, tau, y, count, s_new, mode):
        """Replace the end on the side of the new point (Illinois: halve the other end's value when kept twice)."""
        falsi = mode == "falsi"
        if count == self.lo[2]:
            self.lo = [tau, y, count]
            if falsi:
                self.f[0] = s_new
                if self.kept == 1:
                    self.f[1] *= 0.5
            self.kept = 1 if falsi else 0
        else:
            self.hi = [tau, y, count]
            if falsi:
                self.f[1] = s_new
                if self.kept == -1:
                    self.f[0] *= 0.5
            self.kept = -1 if falsi else 0


def _located(br, mon, s_lo, s_hi, g) -> bool:
    """Both ends within ``locate_tol`` of grazing, or the bracket below ``omega_tol``, or one end within
    ``locate_tol`` and no extremum at the pair's phase at the other (extrema born at the zero: a near-triple zero)."""
    if np.isfinite(s_lo) and max(abs(s_lo), abs(s_hi)) < g.locate_tol:
        return True
    if abs(br.hi[1][-1] - br.lo[1][-1]) < g.omega_tol:
        return True
    s = [_margin_at(mon, y, br.theta, g.phase_tol) for y in (br.lo[1], br.hi[1])]
    return bool(np.isnan(s).sum() == 1 and np.nanmin(np.abs(s)) < g.locate_tol)


def _trial(system, st, A, B, br, tau, options):
    """Solve on the hyperplane of chord parameter tau; None when the solve fails or wanders off."""
    g = options.grazing
    w = st._w
    span = br.hi[0] - br.lo[0]
    if span > g.local_plane:
        guess, normal = hermite(A[0], A[1], B[0], B[1], tau, w), B[0] - A[0]
    else:
        guess = br.lo[1] + (tau - br.lo[0]) / span * (br.hi[1] - br.lo[1])
        normal = br.hi[1] - br.lo[1]
    y, ok = hyperplane_solve(system, guess, normal, w, st.relaxed, st.counters)
    br.solves += 1
    if ok and st.norm(y - guess) > g.wander * st.norm(normal):
        ok = False                     # converged to another part of the curve
    return y if ok else None


def locate_grazing(system, st, A, B, j: int, options, depth: int = 0) -> list:
    """Bracket the grazing point(s) of monitor j between the points A = (y, t, count) and B = (y, t, count).

    Parameters
    ----------
    system : Residual
    st : GrazingStepper
        Supplies the metric, the relaxed options, the counters and the monitors.
    A, B : ((n+1,) array, (n+1,) array, int)
        Point (x, lam), unit tangent and the law's zero count at both ends (counts differ).
    j : int
        Index of the monitor.
    options : ContinuationOptions
    depth : int
        Recursion depth (several grazing points of the law inside one step).

    Returns
    -------
    list of GrazingEvent
    """
    g = options.grazing
    mon = st.monitors[j]
    br = _Bracket(A, B)
    status = "bracketed"
    for _ in range(g.locate_max):
        s_lo, s_hi = br.margins(mon, g)
        if _located(br, mon, s_lo, s_hi, g):
            status = "located"
            break
        tau, mode = br.next_tau(s_lo, s_hi, g)
        if tau is None:
            break
        y = _trial(system, st, A, B, br, tau, options)
        if y is None:
            br.fails.append(tau)
            br.kept = 0
            continue
        br.keep(tau, y, mon.count(y[:-1], y[-1]), mon.margin(y[:-1], y[-1], br.theta)[0], mode)
    return _events(system, st, A, B, j, br, status, options, depth)


def _margin_at(mon, y, theta, phase_tol) -> float:
    """The signed margin of the extremum at the phase theta; nan when there is none (a near-triple zero)."""
    s, th = mon.margin(y[:-1], y[-1], theta)
    return s if np.isfinite(theta) and abs(np.angle(np.exp(1j * (th - theta)))) <= phase_tol else float("nan")


def _events(system, st, A, B, j, br, status, options, depth):
    """The event of a finished bracket, and those of the rest of the step (recursively)."""
    mon = st.monitors[j]
    g = options.grazing
    (y0, n0), (y1, n1) = (br.lo[1], br.lo[2]), (br.hi[1], br.hi[2])
    s0, s1 = (_margin_at(mon, y, br.theta, g.phase_tol) for y in (y0, y1))
    if np.isfinite(s0) and np.isfinite(s1) and np.sign(s0) != np.sign(s1):
        omega = y0[-1] + s0 * (y1[-1] - y0[-1]) / (s0 - s1)
    elif np.isfinite(s0) != np.isfinite(s1):        # a near-triple zero: at the end that has the extremum
        omega = y0[-1] if np.isfinite(s0) else y1[-1]
    else:
        omega = 0.5 * (y0[-1] + y1[-1])
    ev = GrazingEvent(mon.name, float(omega), status, (y0[:-1], float(y0[-1]), float(s0)),
                      (y1[:-1], float(y1[-1]), float(s1)), float(A[0][-1]), float(B[0][-1]), int(n0), int(n1),
                      br.solves)
    out = [ev]
    if n1 != B[2] and depth < g.max_depth and status == "located" and abs(B[0][-1] - y1[-1]) > g.omega_tol:
        _, Jx, Jl = system.linearize(y1[:-1], y1[-1], True)
        st.counters["linearize"] += 1
        out += locate_grazing(system, st, (y1, st._tangent(Jx, Jl, B[1]), n1), B, j, options, depth + 1)
    return out


__all__ = ["GrazingEvent", "hermite", "hyperplane_solve", "locate_grazing"]
