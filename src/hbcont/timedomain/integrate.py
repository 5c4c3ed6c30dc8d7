"""The one time integrator for orbits with kinks: solve_ivp restarted at the zero crossings of the
non-smooth arguments.

The vector field of a power law with a non-odd exponent is not smooth where its
argument (Delta, Delta', an element coordinate) crosses zero; a Runge–Kutta step across
that point breaks the error estimate, and the step sequence then varies from period to
period (period-end states that scatter at ~1e-7 relative for q = 2 with rtol = 1e-10).
Stopping at the crossings (terminal events located on the dense output) keeps every step
inside one smooth piece.  :func:`integrate` is used by the steady states and ramps
(:mod:`hbcont.timedomain.steady_state`, :mod:`hbcont.timedomain.ramp`) and by shooting
(:mod:`hbcont.stability.flow`), which also asks for the dense output of every piece.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from ..options.base import IMPLICIT, METHODS, check_integrator
#: an event this close to the span's start or end (in units of eps * max(1, |t_end|)) is at it
EVENT_EPS = 64.0
#: restarts within one span before the integration gives up (chattering near zero)
MAX_SEGMENTS = 1000


def ivp_settings(ode, method, rtol, atol, max_step) -> dict:
    """Keyword arguments for solve_ivp: tolerances, and the Jacobian for implicit methods.

    Implicit methods (Radau, BDF, LSODA) get ``jac`` when ``ode.has_jacobian``,
    else ``vectorized=True`` (a finite-difference Jacobian in one call).

    Parameters
    ----------
    ode : ShipODE or MDOFODE
    method : str
        A solve_ivp method (:data:`hbcont.options.METHODS`).
    rtol, atol : float
        Tolerances.
    max_step : float
        Largest step (time units of the model); inf leaves it to solve_ivp.

    Returns
    -------
    dict
    """
    kw = {"method": method, "rtol": rtol, "atol": atol}
    if np.isfinite(max_step):
        kw["max_step"] = max_step
    if method in IMPLICIT:
        if ode.has_jacobian:
            kw["jac"] = lambda T, s: ode.jacobian(s)
        else:
            kw["vectorized"] = True   # finite-difference Jacobian in one call
    return kw


def frequency_field(ode, Omega: float):
    """``fun(T, s)`` for solve_ivp with the load ``Re(A(Omega) e^{i Omega T})`` at fixed Omega.

    Parameters
    ----------
    ode : ShipODE or MDOFODE
        Supplies ``forcing(Omega)`` and ``rhs(s, load)``.
    Omega : float
        Forcing frequency (nondimensional encounter frequency for the ship).

    Returns
    -------
    callable
        ``fun(T, s) -> ds/dT``, T in the model's time units, s of shape (size,) or (size, k).
    """
    A = np.array(ode.forcing(Omega), dtype=complex)
    Ar, Ai = A.real.copy(), A.imag.copy()

    def fun(T, s):
        th = Omega * T
        return ode.rhs(s, Ar * np.cos(th) - Ai * np.sin(th))

    return fun


class _Stop:
    """Terminal solve_ivp event that fires at the first step after ``should_stop()`` turned true.

    The event is a step function of time: positive before the time ``t_fire`` at which the
    flag was first seen (the end of an integrator step), negative from there on, so that
    solve_ivp's root finding on the step brackets it.  Its first evaluation (at the start of
    the span) is positive whatever the flag, so the change of sign is always seen.
    """

    terminal = True
    direction = 0.0

    def __init__(self, should_stop, t0: float, forward: bool):
        self.should_stop = should_stop
        self.t_fire = None
        self.t0 = t0
        self.sign = 1.0 if forward else -1.0

    @property
    def fired(self) -> bool:
        """True once ``should_stop()`` was seen true."""
        return self.t_fire is not None

    def __call__(self, t, y):
        if self.t_fire is None and t != self.t0 and self.should_stop():
            self.t_fire = t
        if self.t_fire is None:
            return 1.0
        return 1.0 if self.sign * (t - self.t_fire) < 0 else -1.0


class _Crossing:
    """Terminal solve_ivp event ``g @ y = b`` in one direction."""

    terminal = True

    def __init__(self, g: np.ndarray, direction: float, offset: float = 0.0):
        self.g = g
        self.direction = float(direction)
        self.offset = float(offset)

    def __call__(self, t, y):
        return float(self.g @ y) - self.offset


@dataclass
class Integration:
    """Outcome of :func:`integrate` over one time span.

    Attributes
    ----------
    success : bool
    message : str
    t : float
        Where the integration ended (the span's end on success).
    state : (size,) array
        The state there.
    samples : (size, len(t_eval)) array or None
        The states at ``t_eval`` (None without t_eval; on failure those reached before it).
    amplitude : (size,) array
        The largest |s_i| at the start and at the integrator's steps.
    nfev : int
        Vector-field evaluations (plus one per restart with kinks, for the event sides).
    segments : int
        Smooth pieces integrated.
    last_step : float or None
        A step size to start the next span with.
    pieces : list of (t0, t1, OdeSolution)
        The dense output of every piece (``dense=True`` only).
    """

    success: bool
    message: str
    t: float
    state: np.ndarray
    samples: np.ndarray | None
    amplitude: np.ndarray
    nfev: int
    segments: int
    last_step: float | None
    pieces: list = field(default_factory=list, repr=False)
    stopped: bool = False

    def at(self, times, rows) -> np.ndarray:
        """Components ``rows`` of the state at sorted times inside the span (needs ``dense=True``).

        Parameters
        ----------
        times : (k,) array
            Sorted times in the integrated span.
        rows : sequence of int
            State components to return.

        Returns
        -------
        (len(rows), k) array
        """
        out = np.empty((len(rows), len(times)))
        ends = np.array([p[1] for p in self.pieces])
        which = np.minimum(np.searchsorted(ends, times, side="right"), len(self.pieces) - 1)
        for k, (_, _, dense) in enumerate(self.pieces):
            sel = which == k
            if np.any(sel):
                out[:, sel] = dense(times[sel])[rows]
        return out


def _kink_events(G, fun, t, s, fired, skip, offsets=None):
    """One event per kink, looking for its next zero crossing (away from its current side)."""
    if not len(G):
        return [], []
    b = np.zeros(len(G)) if offsets is None else offsets
    g0 = G @ s - b
    dg0 = G @ fun(t, s)
    events, index = [], []
    for j in range(len(G)):
        if j in skip:
            continue
        # right after a crossing (or exactly at zero) the side is where the argument is heading
        side = np.sign(dg0[j]) if (j == fired or g0[j] == 0.0) else np.sign(g0[j])
        if side != 0.0:
            events.append(_Crossing(G[j], -side, b[j]))
            index.append(j)
    return events, index


def integrate(fun, t_span, s0, settings: dict, *, kinks=None, t_eval=None, first_step=None,
              max_segments: int = MAX_SEGMENTS, dense: bool = False, carry_step: bool = True,
              should_stop=None, kink_offsets=None) -> Integration:
    """solve_ivp over ``t_span``, restarted at every zero crossing of ``kinks @ s - kink_offsets``.

    Parameters
    ----------
    fun : callable ``fun(T, s)``
    t_span : (t0, t1)
    s0 : (size,) array
    settings : dict
        solve_ivp keyword arguments (:func:`ivp_settings`).
    kinks : (k, size) array, optional
        Rows g of the non-smooth arguments (``ode.kinks``); none: one plain call.
    t_eval : array, optional
        Increasing times in [t0, t1] whose last entry is t1; their states are returned.
    first_step : float, optional
    max_segments : int
        Bound on the restarts (default :data:`MAX_SEGMENTS`).
    dense : bool
        Keep every piece's dense output (:meth:`Integration.at`).
    carry_step : bool
        Start each restarted piece with the last step of the previous one (default True;
        False leaves the first step to solve_ivp, as shooting's period maps do).
    should_stop : callable, optional
        Polled at every integrator step (a terminal event that does not change the steps);
        when it returns True the integration ends there: ``success`` False, ``stopped`` True,
        the samples reached so far kept.
    kink_offsets : (k,) array, optional
        The values b of ``g @ s = b`` at which each kink lies (``ode.kink_offsets``; default 0:
        zero crossings; a gap at u = g has its kink at b = g).

    Returns
    -------
    Integration
    """
    t, t_end = float(t_span[0]), float(t_span[1])
    s = np.array(s0, dtype=float)
    G = np.zeros((0, s.size)) if kinks is None else np.asarray(kinks, dtype=float)
    offsets = None if kink_offsets is None or not len(G) else np.asarray(kink_offsets, dtype=float).reshape(len(G))
    te = None if t_eval is None else np.asarray(t_eval, dtype=float)
    tiny = EVENT_EPS * np.finfo(float).eps * max(1.0, abs(t_end))
    amp, pieces, dense_pieces, nfev, fired, skip, last = np.abs(s), [], [], 0, None, set(), first_step
    stop = None
    for seg in range(1, max_segments + 1):
        events, index = _kink_events(G, fun, t, s, fired, skip, offsets)
        if should_stop is not None:
            if should_stop():
                return _stopped(t, s, pieces, te, amp, nfev, seg, last, dense_pieces)
            stop = _Stop(should_stop, t, t_end >= t)
            events = events + [stop]
        nfev += 1 if len(G) else 0
        opts = dict(settings)
        if last is not None:
            opts["first_step"] = min(last, t_end - t)
        if te is not None:
            opts["t_eval"] = te[te >= t] if seg == 1 else te[te > t]
        sol = solve_ivp(fun, (t, t_end), s, events=events or None, dense_output=dense, **opts)
        nfev += sol.nfev
        if dense:
            dense_pieces.append((t, float(sol.t[-1]), sol.sol))
        if te is not None:
            pieces.append(np.asarray(sol.y, dtype=float).reshape(s.size, -1))  # a span may hold no sample
        else:
            amp = np.maximum(amp, np.max(np.abs(sol.y), axis=1))
            if carry_step and sol.t.size >= 3:
                last = float(sol.t[-2] - sol.t[-3])
        if sol.status == -1:
            partial = np.hstack(pieces) if te is not None else None
            return Integration(False, sol.message, float(sol.t[-1]) if sol.t.size else t, s, partial, amp, nfev, seg,
                               last, dense_pieces)
        if stop is not None and stop.fired and sol.status == 1 and sol.t_events[-1].size:
            return _stopped(float(sol.t_events[-1][0]), np.array(sol.y_events[-1][0], dtype=float), pieces, te, amp,
                            nfev, seg, last, dense_pieces)
        if sol.status == 1:
            hit = [(ev[0], j) for j, ev in enumerate(sol.t_events[:len(index)]) if ev.size]
            t_new, i = min(hit)
            skip = {index[i]} if t_new - t <= tiny else set()
            s = np.array(sol.y_events[i][0], dtype=float)
            fired, t = index[i], float(t_new)
            if t_end - t > tiny:
                continue
        else:
            s = np.array(sol.y[:, -1], dtype=float)
        samples = None
        if te is not None:
            samples = np.hstack(pieces)
            if samples.shape[1] < te.size:       # a crossing within rounding of t1 ended the span
                samples = np.hstack([samples, np.repeat(s[:, None], te.size - samples.shape[1], axis=1)])
        return Integration(True, "reached the end of the span", t_end, s, samples, amp, nfev, seg, last, dense_pieces)
    return Integration(False, f"more than {max_segments} zero crossings of a non-smooth argument in one span "
                       "(chattering near zero); set split_at_kinks=False", t, s, None, amp, nfev, max_segments, last,
                       dense_pieces)


def _stopped(t, s, pieces, te, amp, nfev, seg, last, dense_pieces) -> Integration:
    """The Integration of a run stopped by ``should_stop``: what was reached, the samples so far."""
    samples = np.hstack(pieces) if te is not None and pieces else (np.zeros((s.size, 0)) if te is not None else None)
    return Integration(False, "interrupted", t, s, samples, amp, nfev, seg, last, dense_pieces, stopped=True)


__all__ = ["METHODS", "IMPLICIT", "Integration", "integrate", "ivp_settings", "frequency_field", "check_integrator"]
