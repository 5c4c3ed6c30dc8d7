"""Continuation through grazing points of force laws with exponent < 1.

A grazing point of a law ``u|u|^(e-1)`` with e < 1 is where a local extremum of its signal u
passes through zero and a pair of zero crossings is born or dies.  The harmonic-balance
residual is continuous there but not differentiable; with an accurate quadrature
(:mod:`hbcont.hb.graded`) it is also continuous *as computed*, and the pseudo-arclength
corrector crosses it: near a grazing point at distance eps, Newton converges linearly with
ratio about 1/(log(1/eps) - 1) for e = 1/2 (the affine-covariant Lipschitz constant of the
Jacobian grows like 1/eps: Deuflhard, *Newton Methods for Nonlinear Problems*, 2004), which
gets better as eps -> 0; for e < 1/2 the ratio 1/(e + 1/2) - 1 approaches 1.  This module adds
what the generic stepper lacks there:

* :class:`GrazingStepper` — :class:`~hbcont.continuation.stepper.PALCStepper` whose corrector
  runs relaxed (``GrazingOptions.max_iter``, ``contraction``) when a monitored law is near
  grazing (|s| < ``near``), and retries a failed normal attempt relaxed when the predicted
  point is near grazing; after each accepted step it records every law's signed margin and
  zero count;
* detection: zeros are born and die in pairs only at grazing points, so a change of a law's
  zero count between two accepted points is a complete and cheap test that one was crossed;
* location (:func:`~hbcont.continuation.graze_locate.locate_grazing`): regula falsi on the
  signed margin along the step, each trial point an exact solution on a hyperplane; the two
  points that bracket the grazing point are inserted into the branch.

The monitors come from the residual (``grazing_monitors()`` of :mod:`hbcont.hb`); this module
only calls their ``count``, ``margin``, ``pair_phase`` and reads ``name``.
"""
from __future__ import annotations

import numpy as np

from .folds import locate_fold
from .graze_locate import GrazingEvent, locate_grazing
from .stepper import PALCStepper

#: two points closer than this in the scaled metric are the same point (a fold at the step's end)
SAME_POINT = 1e-9


class GrazingStepper(PALCStepper):
    """:class:`PALCStepper` with a relaxed corrector near grazing points and the monitors' state per point.

    Parameters
    ----------
    system : Residual
    x0 : (n,) array
    lam0 : float
    monitors : sequence of monitors
        Objects with ``name``, ``count(x, lam)``, ``margin(x, lam, near=None) -> (s, theta)`` and
        ``pair_phase(x, lam)`` (:class:`hbcont.hb.grazing.LawMonitor`).
    **kwargs
        Passed to :class:`PALCStepper` (``direction``, ``options``, ``tangent_hint``, ``ds0``).

    Attributes
    ----------
    state : list of (float, int)
        Per monitor: the signed margin s and the zero count at the current point.
    crossed : list of int
        Monitors whose zero count changed in the last step.
    """

    def __init__(self, system, x0, lam0: float, *, monitors, **kwargs):
        super().__init__(system, x0, lam0, **kwargs)
        self.monitors = list(monitors)
        g = self.opts.grazing
        self._normal = self.opts
        self.relaxed = self.opts.replace(max_iter=max(g.max_iter, self.opts.max_iter),
                                         max_contraction=max(g.contraction, self.opts.max_contraction))
        self.counters.update(relaxed_attempts=0, relaxed_rescues=0, grazing_solves=0)
        self.state = self.states(self.x, self.lam)
        self.previous_state = self.state
        self.crossed = []

    def states(self, x, lam) -> list:
        """(signed margin, zero count) of every monitor at (x, lam).

        Parameters
        ----------
        x : (n,) array
        lam : float

        Returns
        -------
        list of (float, int)
        """
        return [(m.margin(x, lam)[0], m.count(x, lam)) for m in self.monitors]

    def near(self, x, lam) -> bool:
        """Is some monitored law within ``GrazingOptions.near`` of grazing at (x, lam)?

        Parameters
        ----------
        x : (n,) array
        lam : float

        Returns
        -------
        bool
        """
        return any(abs(m.margin(x, lam)[0]) < self._normal.grazing.near for m in self.monitors)

    def _attempt(self, ds):
        if any(abs(s) < self._normal.grazing.near for s, _ in self.state):
            return self._relaxed_attempt(ds)
        ok, info = super()._attempt(ds)
        if ok:
            return ok, info
        y = np.append(self.x, self.lam) + ds * self.t           # the predicted point: near grazing?
        if self.near(y[:-1], y[-1]):
            ok2, info2 = self._relaxed_attempt(ds)
            if ok2:
                self.counters["relaxed_rescues"] += 1
                return ok2, info2
        return ok, info

    def _relaxed_attempt(self, ds):
        self.counters["relaxed_attempts"] += 1
        self.opts = self.relaxed
        try:
            return super()._attempt(ds)
        finally:
            self.opts = self._normal

    def step(self):
        """One accepted step (:meth:`PALCStepper.step`); then the monitors' state and ``crossed``.

        Returns
        -------
        (n+1,) array
            The previous point (x, lam).
        """
        y_old = super().step()
        self.previous_state, self.state = self.state, self.states(self.x, self.lam)
        self.crossed = [j for j, (a, b) in enumerate(zip(self.previous_state, self.state)) if a[1] != b[1]]
        return y_old


def _chord_parameter(st, yA, yB, y) -> float:
    d = yB - yA
    return float(np.dot(st._w * (y - yA), d) / max(float(np.dot(st._w * d, d)), np.finfo(float).tiny))


def step_fold(system, st, A, window, options):
    """The fold between the stored point A = (x, lam, t) and the stepper's point, if d lam / ds changed sign.

    Parameters
    ----------
    system : Residual
    st : GrazingStepper
        After the step.
    A : (x, lam, t)
        The stored point the step started from.
    window : (lo, hi)
    options : ContinuationOptions

    Returns
    -------
    (fold or None, fold at the stepper's point or None)
        A located fold strictly inside the step (and the window) is to be inserted; one that
        coincides with the new point is only recorded there.
    """
    if not (options.detect_folds and np.sign(st.t[-1]) != np.sign(A[2][-1]) and st.t[-1] != 0):
        return None, None
    fold = locate_fold(system, A, (st.x, st.lam, st.t), options)
    st.counters["linearize"] += fold.evaluations
    if not window[0] <= fold.lam <= window[1]:
        return None, None
    yF = np.append(fold.x, fold.lam)
    dA, dB = st.norm(yF - np.append(A[0], A[1])), st.norm(yF - np.append(st.x, st.lam))
    if min(dA, dB) >= SAME_POINT:
        return fold, None
    return None, (fold if dB < SAME_POINT else None)


def _stations(st, A, fold):
    """The points that split the step, with their tangents: A, (the fold), B."""
    out = [(np.append(A[0], A[1]), A[2])]
    if fold is not None:
        yA, yB = out[0][0], np.append(st.x, st.lam)
        tF = np.append(fold.null_vector, 0.0)
        tF = tF / st.norm(tF) * (1.0 if np.dot(st._w * tF, yB - yA) > 0 else -1.0)
        out.append((np.append(fold.x, fold.lam), tF))
    out.append((np.append(st.x, st.lam), st.t))
    return out


def step_events(system, st, A, fold, window, options) -> list:
    """The grazing events of the last step (per crossed law and part of the step, merged when simultaneous).

    Parameters
    ----------
    system : Residual
    st : GrazingStepper
        After the step (``st.crossed`` set).
    A : (x, lam, t)
        The point the step started from.
    fold : FoldPoint or None
        A fold inside the step (it splits the step in two parts).
    window : (lo, hi)
    options : ContinuationOptions

    Returns
    -------
    list of GrazingEvent
    """
    g = options.grazing
    before = [c for _, c in st.previous_state]
    after = [c for _, c in st.state]
    if not (g.locate and window[0] <= st.lam <= window[1]):
        return [GrazingEvent(st.monitors[j].name, 0.5 * (A[1] + st.lam), "not located", None, None, A[1], st.lam,
                             before[j], after[j]) for j in st.crossed]
    stations = _stations(st, A, fold)
    counts = [before] + ([[c for _, c in st.states(fold.x, fold.lam)]] if fold is not None else []) + [after]
    events = []
    for j in (st.crossed if fold is None else range(len(st.monitors))):   # across a fold: both parts
        for (ya, ta), (yb, tb), na, nb in zip(stations[:-1], stations[1:], counts[:-1], counts[1:]):
            if na[j] == nb[j]:
                continue
            for ev in locate_grazing(system, st, (ya, ta, na[j]), (yb, tb, nb[j]), j, options):
                if events and events[-1].law == ev.law and abs(ev.omega - events[-1].omega) < g.merge:
                    events[-1].pairs += 1           # the twin: the zero count changes by 2 per pair
                    events[-1].count_after = ev.count_after
                    continue
                st.counters["grazing_solves"] += ev.solves
                events.append(ev)
    return events


def step_inserts(system, st, A, window, options):
    """Points to insert between A and the stepper's new point (folds and grazing brackets, in order).

    Parameters
    ----------
    system : Residual
    st : GrazingStepper
    A : (x, lam, t)
        The last stored point (where the step started).
    window : (lo, hi)
    options : ContinuationOptions

    Returns
    -------
    (inserts, events, fold_at_end)
        ``inserts``: list of (x, lam, t, fold or None) in chord order; ``events``: the grazing
        events; ``fold_at_end``: a fold located at the new point itself (or None).
    """
    fold, fold_at_end = step_fold(system, st, A, window, options)
    events = step_events(system, st, A, fold, window, options) if st.crossed or fold is not None else []
    yA, yB = np.append(A[0], A[1]), np.append(st.x, st.lam)
    rows = []
    if fold is not None:
        rows.append((_chord_parameter(st, yA, yB, np.append(fold.x, fold.lam)),
                     [(fold.x, fold.lam, np.append(fold.null_vector, 0.0), fold)]))
    for ev in events:
        if ev.status == "located":        # its two bracket points, the earlier side first
            rows.append((_chord_parameter(st, yA, yB, np.append(ev.lo[0], ev.lo[1])),
                         [(x, lam, st.t, None) for x, lam, _ in (ev.lo, ev.hi)]))
    rows.sort(key=lambda r: r[0])
    return [p for _, pts in rows for p in pts], events, fold_at_end


__all__ = ["GrazingStepper", "GrazingEvent", "step_inserts", "step_events", "step_fold"]
