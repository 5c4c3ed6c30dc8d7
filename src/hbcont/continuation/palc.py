"""Pseudo-arclength continuation of ``R(x, lam) = 0`` (Keller; Moore–Penrose option).

Generic over the residual protocol: ``system.linearize(x, lam, need_lambda=True)``
returns ``(R, dR/dx, dR/dlam)`` (n equations in n unknowns plus the
parameter).  The method (Keller 1977; Allgower & Georg 1990, ch. 2; Seydel
2010, ch. 4):

* tangent ``t`` solves ``[R_x R_lam; c^T] t = e_{n+1}`` (c the previous tangent),
  normalised in the scaled metric of :class:`hbcont.options.ContinuationOptions`;
* predictor ``y + ds t`` (or the secant);
* corrector: Newton on ``R(y) = 0`` and ``<t, y - y_pred> = 0`` (Keller), or
  with the update kept orthogonal to the current null vector (Moore–Penrose);
* step control from the corrector's iteration count and contraction, and from
  the angle between consecutive tangents; bounded retries, then a
  :class:`hbcont.errors.Termination` status.

:class:`PALCStepper` is the stepping object; :func:`continue_branch` is the
thin driver that adds the parameter window, fold handling and stopping.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from ..errors import Termination
from ..progress import report
from ..options import ContinuationOptions, NewtonOptions
from ..solvers.newton import newton
from .folds import FoldPoint, locate_fold
from .stepper import PALCStepper, StepFailure

log = logging.getLogger(__name__)


@dataclass
class ContinuationResult:
    """Points of a continuation run, its folds and why it stopped.

    Attributes
    ----------
    lam : (k,) array
        Parameter of each point (located folds and the end on the window edge included).
    x : (k, n) array
        The unknowns at each point.
    tangent : (k, n+1) array
        Unit tangent (dx, dlam) at each point, in the scaled metric of the point
        (a fold stores its null vector with dlam = 0).
    folds : list of (int, FoldPoint)
        Index into the point list and the located fold.
    termination : Termination
    message : str
        What happened and, on failure, what to change.
    counters : dict
        ``steps``, ``rejected``, ``linearize``, ``solves``, ``points`` and the
        step size ``last_ds`` to resume with.
    """

    lam: np.ndarray
    x: np.ndarray
    tangent: np.ndarray
    folds: list = field(default_factory=list)
    termination: Termination = Termination.REACHED_END
    message: str = ""
    counters: dict = field(default_factory=dict)




def _solve_at(system, x0, lam, opts: ContinuationOptions):
    return newton(lambda z: system.linearize(z, lam, False)[:2], x0,
                  NewtonOptions(xtol=opts.xtol, ftol=opts.ftol, max_iter=opts.end_max_iter))


def _insert_fold(system, st, points, window, options, lam_name="lam"):
    """Locate the fold between the last stored point and the stepper's new one; insert it if in the window."""
    lams, xs, ts, folds = points
    fold = locate_fold(system, (xs[-1], lams[-1], ts[-1]), (st.x, st.lam, st.t), options)
    st.counters["linearize"] += fold.evaluations
    log.info("fold %s at %s = %.10g (precision %.2g, %d evaluations)", fold.status, lam_name, fold.lam,
             fold.precision, fold.evaluations)
    if window[0] <= fold.lam <= window[1]:
        folds.append((len(xs), fold))
        lams.append(fold.lam)
        xs.append(fold.x)
        ts.append(np.append(fold.null_vector, 0.0))


def _end_at_edge(system, st, points, window, direction, options, lam_name):
    """The step left the window: correct the last point onto the edge; (termination, message)."""
    lams, xs, ts = points
    lo, hi = window
    edge = hi if st.lam > hi else lo
    s = (edge - lams[-1]) / (st.lam - lams[-1])
    guess = xs[-1] + s * (st.x - xs[-1])
    end = _solve_at(system, guess, edge, options)
    if end.converged:
        lams.append(edge)
        xs.append(end.x)
        ts.append(st.t)
    if edge == (hi if direction > 0 else lo):
        return Termination.REACHED_END, f"reached the end of the window at {lam_name} = {edge:.10g}"
    term = Termination.LEFT_WINDOW
    return term, f"left the window at {lam_name} = {edge:.10g}, the side it started from; {term.advice}"


def continue_branch(system, x0, lam0: float, lam_end: float, *, options: ContinuationOptions = ContinuationOptions(),
                    should_stop=None, window=None, tangent_hint=None, ds0=None, on_step=None,
                    lam_name: str = "lam", closed: bool = False, stop_when=None,
                    progress=None) -> ContinuationResult:
    """Follow the branch through ``(x0, lam0)`` until lam leaves the window.

    The window is ``[lam0, lam_end]`` (or ``window=(lo, hi)``).  Folds (sign
    changes of d lam / ds) are located by :func:`locate_fold` and inserted into
    the point list, so that segments split exactly there.  The last point is
    corrected onto the window edge exactly.  Generic over
    :class:`hbcont._typing.Residual`: the circle below is as good a residual as a
    harmonic balance.

    Parameters
    ----------
    system : Residual
        ``linearize(x, lam, need_lambda) -> (R, dR/dx, dR/dlam)``.
    x0 : (n,) array
        Start point (corrected at fixed ``lam0``).
    lam0 : float
        Start parameter.
    lam_end : float
        The end aimed at; the run starts towards it.
    options : ContinuationOptions
        Stepper, fold and stopping settings (default ``ContinuationOptions()``).
    should_stop : callable, optional
        ``should_stop() -> bool``, polled before every step; True ends the run with
        ``Termination.USER_STOP``.
    window : (float, float), optional
        ``(lo, hi)`` instead of ``[min(lam0, lam_end), max(lam0, lam_end)]``.
    tangent_hint : (n+1,) array, optional
        Orientation of the first tangent (resume: the secant of the last two points).
    ds0 : float, optional
        First step size (resume: the stored ``counters["last_ds"]``).
    on_step : callable, optional
        ``on_step(stepper)``, called after every accepted step.
    lam_name : str
        Name of the parameter in messages (default ``"lam"``; ``"Omega"`` for frequency responses).
    closed : bool
        Also end the run when the branch comes back to its start (an isolated
        closed curve), closing the point list (default False).
    stop_when : callable, optional
        ``stop_when(x, lam) -> str or None``, asked after every accepted point; a message
        ends the run there with ``Termination.EVENT`` (e.g. a switched branch that has
        rejoined the branch it left).
    progress : callable, optional
        ``progress(Progress)`` after every accepted point (task ``"continuation"``:
        points so far, lam reached, the window, folds found; :mod:`hbcont.progress`).

    Returns
    -------
    ContinuationResult
        ``termination`` is ``REACHED_END`` (the ``lam_end`` edge, or a closed
        curve), ``LEFT_WINDOW`` (the branch turned back and left through the
        edge it started from), ``MAX_STEPS``, ``DS_BELOW_MIN``, ``UNBOUNDED``
        (|x|_2 above ``x_max``), ``EVENT`` (``stop_when``), ``USER_STOP`` or ``START_FAILED``; never raises
        on a numerical failure.

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.continuation.palc import continue_branch
    >>> class Circle:                        # (x - 2)^2 + lam^2 = 1: a fold at lam = 1
    ...     n_unknowns = 1
    ...     def residual(self, x, lam):
    ...         return np.array([(x[0] - 2.0) ** 2 + lam ** 2 - 1.0])
    ...     def linearize(self, x, lam, need_lambda=True):
    ...         dlam = np.array([2.0 * lam]) if need_lambda else None
    ...         return self.residual(x, lam), np.array([[2.0 * (x[0] - 2.0)]]), dlam
    >>> res = continue_branch(Circle(), np.array([1.1]), 0.0, 2.0)
    >>> [(f.status, round(f.lam, 10), round(float(f.x[0]), 10)) for _, f in res.folds]
    [('located', 1.0, 2.0)]
    >>> res.termination.value, round(float(res.x[-1, 0]), 10), float(res.lam[-1])
    ('left-window', 3.0, 0.0)
    """
    lo, hi = window if window is not None else (min(lam0, lam_end), max(lam0, lam_end))
    direction = 1.0 if lam_end >= lam0 else -1.0
    try:
        st = PALCStepper(system, x0, lam0, direction=direction, options=options, tangent_hint=tangent_hint,
                         ds0=ds0)
    except StepFailure as exc:
        return ContinuationResult(np.zeros(0), np.zeros((0, np.size(x0))), np.zeros((0, np.size(x0) + 1)), [],
                                  Termination.START_FAILED,
                                  f"{exc}; {Termination.START_FAILED.advice}".replace("lam =", f"{lam_name} ="), {})
    lams, xs, ts, folds = [st.lam], [st.x], [st.t], []
    term, msg = Termination.MAX_STEPS, ""
    for _ in range(options.max_steps):
        if should_stop is not None and should_stop():
            term, msg = Termination.USER_STOP, f"stopped by the user at {lam_name} = {st.lam:.10g}"
            break
        try:
            st.step()
        except StepFailure as exc:
            term, msg = Termination.DS_BELOW_MIN, f"{exc}; {Termination.DS_BELOW_MIN.advice}".replace(
                "lam =", f"{lam_name} =")
            break
        if on_step is not None:
            on_step(st)

        size = float(np.linalg.norm(st.x))
        if size > options.x_max:
            term = Termination.UNBOUNDED
            msg = (f"|x| = {size:.3g} exceeds x_max = {options.x_max:g} near {lam_name} = {st.lam:.10g}; "
                   f"{term.advice}")
            break
        if options.detect_folds and np.sign(st.t[-1]) != np.sign(ts[-1][-1]) and st.t[-1] != 0:
            _insert_fold(system, st, (lams, xs, ts, folds), (lo, hi), options, lam_name)
        if st.lam > hi or st.lam < lo:
            term, msg = _end_at_edge(system, st, (lams, xs, ts), (lo, hi), direction, options, lam_name)
            break
        lams.append(st.lam)
        xs.append(st.x)
        ts.append(st.t)
        report(progress, "continuation", len(lams), omega=st.lam, window=(lo, hi), found=len(folds))
        event = stop_when(st.x, st.lam) if stop_when is not None else None
        if event:
            term, msg = Termination.EVENT, f"{event} at {lam_name} = {st.lam:.10g}"
            break
        if closed and st.counters["steps"] > options.closed_min_steps \
                and st.norm(np.append(xs[0] - st.x, lams[0] - st.lam)) < st.ds:
            lams.append(lams[0])
            xs.append(xs[0])
            ts.append(ts[0])
            term, msg = Termination.REACHED_END, f"closed curve: back at the start, {lam_name} = {lams[0]:.10g}"
            break
    else:
        msg = f"used all {options.max_steps} steps at {lam_name} = {st.lam:.10g}; {Termination.MAX_STEPS.advice}"
    return _finish(st, (lams, xs, ts, folds), term, msg, (lo, hi), progress, f"{lam_name} = {lam0:.10g}")


def _finish(st, points, term, msg, window, progress, start) -> ContinuationResult:
    """The result of a run: log its end, report the last point, counters with ``points`` and ``last_ds``."""
    lams, xs, ts, folds = points
    log.info("continuation from %s: %s after %d points (%d steps, %d rejected): %s", start, term.value, len(lams),
             st.counters["steps"], st.counters["rejected"], msg)
    report(progress, "continuation", len(lams), omega=lams[-1], window=window, found=len(folds))
    counters = dict(st.counters)
    counters["points"] = len(lams)
    counters["last_ds"] = st.ds
    return ContinuationResult(np.array(lams), np.array(xs), np.array(ts), folds, term, msg, counters)


__all__ = ["PALCStepper", "continue_branch", "ContinuationResult", "StepFailure", "FoldPoint"]
