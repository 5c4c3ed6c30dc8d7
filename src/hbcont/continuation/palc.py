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

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg.lapack import dgesv

from ..errors import Termination
from ..options import ContinuationOptions, NewtonOptions
from ..solvers.newton import newton
from .folds import FoldPoint, locate_fold


def _solve(A, b):
    """``A^-1 b`` by LAPACK dgesv (a few microseconds less per call than numpy.linalg.solve for the small
    bordered systems here); raises ``numpy.linalg.LinAlgError`` when A is singular."""
    _, _, x, info = dgesv(A, b)
    if info != 0:
        raise np.linalg.LinAlgError(f"dgesv: singular matrix (info = {info})")
    return x


class StepFailure(Exception):
    """The step size fell below ``ds_min`` (or the start did not converge); carries a message for the user.

    Raised by :class:`PALCStepper`; :func:`continue_branch` turns it into
    ``Termination.DS_BELOW_MIN`` or ``START_FAILED``.
    """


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


class PALCStepper:
    """One pseudo-arclength step at a time (the stepping object behind :func:`continue_branch`).

    The start point is first corrected by Newton at fixed ``lam0``
    (``options.start_max_iter`` iterations).

    Parameters
    ----------
    system : Residual
        ``linearize(x, lam, need_lambda) -> (R, dR/dx, dR/dlam)`` (:class:`hbcont._typing.Residual`).
    x0 : (n,) array
        A point on (or near) the branch at ``lam0``.
    lam0 : float
        Its parameter value.
    direction : float
        +1 or -1: the initial sign of d lam / ds (default +1).
    options : ContinuationOptions
        Step control, corrector, scaling and fold settings.
    tangent_hint : (n+1,) array, optional
        Orient the first tangent along this vector (dx, dlam) instead of
        ``direction`` (a resumed branch: the secant of its last two points).
    ds0 : float, optional
        First step size (default ``options.ds0``).

    Attributes
    ----------
    x, lam : (n,) array and float
        The current point.
    t : (n+1,) array
        Unit tangent at the current point in the scaled metric.
    ds : float
        The step size of the next attempt.
    counters : dict
        ``steps``, ``rejected``, ``linearize``, ``solves``.

    Raises
    ------
    StepFailure
        The start point does not converge, or the first tangent system is singular.
    """

    def __init__(self, system, x0, lam0: float, *, direction: float = 1.0,
                 options: ContinuationOptions = ContinuationOptions(), tangent_hint=None, ds0: float | None = None):
        self.system = system
        self.opts = options
        self.counters = {"steps": 0, "rejected": 0, "linearize": 0, "solves": 0}
        start = newton(lambda z: self._lin(z, lam0, False)[:2], x0,
                       NewtonOptions(xtol=options.xtol, ftol=options.ftol, max_iter=options.start_max_iter))
        if not start.converged:
            raise StepFailure(f"the start point at lam = {lam0:.10g} did not converge ({start.message})")
        self.x = start.x
        self.lam = float(lam0)
        r, Jx, Jl = self._lin(self.x, self.lam)
        self.sigma = self._sigma(self.x)
        if tangent_hint is not None:
            c = np.asarray(tangent_hint, dtype=float)
            self.t = self._tangent(Jx, Jl, c)
        else:
            c = np.zeros(self.x.size + 1)
            c[-1] = float(np.sign(direction) or 1.0)
            self.t = self._tangent(Jx, Jl, c)
            if self.t[-1] * direction < 0:
                self.t = -self.t
        self.ds = float(ds0) if ds0 is not None else options.ds0
        self._prev = None  # previous point, for the secant predictor

    # ------------------------------------------------------------ helpers
    def _lin(self, x, lam, need_lambda=True):
        self.counters["linearize"] += 1
        return self.system.linearize(x, lam, need_lambda)

    def _sigma(self, x) -> float:
        if self.opts.scaling == "none":
            return 1.0
        return max(float(np.linalg.norm(x)), self.opts.x_floor)

    @property
    def sigma(self) -> float:
        """The scale sigma_x = max(|x|_2, x_floor) of the metric at the current point (1 with ``scaling="none"``)."""
        return self._sigma_value

    @sigma.setter
    def sigma(self, value):
        """Set sigma_x and the metric weights (1/sigma_x^2 on x, 1/lam_scale^2 on lam)."""
        self._sigma_value = value
        n = self.x.size
        self._w = np.full(n + 1, 1.0 / value ** 2)
        self._w[-1] = 1.0 / self.opts.lam_scale ** 2

    def _weights(self, n) -> np.ndarray:
        return self._w

    def norm(self, v) -> float:
        """Scaled norm of a vector (dx, dlam): ``sqrt(|dx|^2 / sigma_x^2 + dlam^2 / lam_scale^2)``.

        Parameters
        ----------
        v : (n+1,) array
            A difference of points or a tangent.

        Returns
        -------
        float
        """
        return math.sqrt(float(np.dot(self._w * v, v)))

    def _tangent(self, Jx, Jl, c):
        n = Jx.shape[0]
        A = np.empty((n + 1, n + 1))
        A[:n, :n] = Jx
        A[:n, n] = Jl
        A[n] = self._weights(n) * c
        rhs = np.zeros(n + 1)
        rhs[n] = 1.0
        self.counters["solves"] += 1
        try:
            t = _solve(A, rhs)
        except np.linalg.LinAlgError:
            raise StepFailure("the tangent system is singular (a branch point or an isolated solution)") from None
        t /= self.norm(t)
        if np.dot(self._weights(n) * t, c) < 0:
            t = -t
        return t

    # ------------------------------------------------------------ one step
    def step(self):
        """Advance by one accepted step.

        A rejected attempt (corrector not converged, contraction above
        ``max_contraction``, tangent turned by more than ``max_angle``) multiplies
        ``ds`` by ``step_shrink`` and tries again; after an accepted step ``ds`` grows
        or shrinks by ``target_iter / iterations`` (between ``step_shrink`` and
        ``step_growth``, at most ``ds_max``).

        Returns
        -------
        (n+1,) array
            The previous point (x, lam).

        Raises
        ------
        StepFailure
            When ``ds`` falls below ``ds_min``.
        """
        o = self.opts
        while True:
            ok, info = self._attempt(self.ds)
            if ok:
                break
            self.counters["rejected"] += 1
            self.ds *= o.step_shrink
            if self.ds < o.ds_min:
                raise StepFailure(f"step size {self.ds:.3g} fell below ds_min = {o.ds_min:g} at lam = "
                                  f"{self.lam:.10g} ({info})")
        y_old = np.empty(self.x.size + 1)
        y_old[:-1] = self.x
        y_old[-1] = self.lam
        x, lam, t, nit = info
        self._prev = (y_old, self.t)
        self.x, self.lam = x, lam
        self.sigma = self._sigma(x)
        self.t = t / self.norm(t)  # unit length in the metric of the new point
        self.counters["steps"] += 1
        factor = o.target_iter / max(nit, 1)
        self.ds = min(o.ds_max, self.ds * min(o.step_growth, max(o.step_shrink, factor)))
        return y_old

    def _attempt(self, ds):
        """One predictor–corrector attempt with step ``ds``.

        The corrector is converged when the last scaled update is below xtol,
        or when the quadratic-convergence estimate of the next update,
        |dy_k|^2 / |dy_{k-1}|, is below ``quadratic_factor * xtol`` (the Jacobian there is
        needed for the tangent anyway, so this saves one evaluation per step).
        """
        o = self.opts
        n = self.x.size
        w = self._w
        y0 = np.empty(n + 1)
        y0[:n] = self.x
        y0[n] = self.lam
        if o.predictor == "secant" and self._prev is not None:
            sec = y0 - self._prev[0]
            direction = sec / self.norm(sec)
        else:
            direction = self.t
        y_pred = y0 + ds * direction
        y = y_pred.copy()
        t_cur = direction
        wdir = w * direction
        last = prev = None
        A = np.empty((n + 1, n + 1))
        rhs = np.zeros(n + 1)
        for it in range(o.max_iter + 1):
            r, Jx, Jl = self._lin(y[:n], y[n])
            rmax = float(np.abs(r).max())
            if not math.isfinite(rmax):
                return False, "non-finite residual"
            A[:n, :n] = Jx
            A[:n, n] = Jl
            if last is not None and (last <= o.xtol or rmax <= o.ftol
                                     or (prev is not None and last * last <= o.quadratic_factor * o.xtol * prev)):
                try:
                    t_new = self._tangent(Jx, Jl, self.t)
                except StepFailure as exc:
                    return False, str(exc)
                cosang = float(np.dot(w * t_new, self.t)) / self.norm(self.t)
                if cosang < np.cos(np.radians(o.max_angle)):
                    return False, f"tangent turned by {np.degrees(np.arccos(min(1.0, cosang))):.1f} deg"
                return True, (y[:n], float(y[n]), t_new, it)
            rhs[:n] = -r
            try:
                if o.corrector == "moore-penrose":
                    A[n] = w * t_cur
                    rhs[n] = 0.0
                    sol = _solve(A, np.column_stack([rhs, np.eye(n + 1)[n]]))
                    dy = sol[:, 0]
                    t_cur = sol[:, 1] / self.norm(sol[:, 1])
                else:
                    A[n] = wdir
                    rhs[n] = -np.dot(wdir, y - y_pred)
                    dy = _solve(A, rhs)
            except np.linalg.LinAlgError:
                return False, "singular corrector matrix"
            self.counters["solves"] += 1
            size = self.norm(dy)
            if not math.isfinite(size):
                return False, "non-finite corrector update"
            if last is not None and it >= 2 and size > o.max_contraction * last:
                return False, f"corrector contraction {size / last:.2f} > {o.max_contraction}"
            y += dy
            prev, last = last, size
        return False, f"corrector did not converge in {o.max_iter} iterations"


def _solve_at(system, x0, lam, opts: ContinuationOptions):
    return newton(lambda z: system.linearize(z, lam, False)[:2], x0,
                  NewtonOptions(xtol=opts.xtol, ftol=opts.ftol, max_iter=opts.end_max_iter))


def _insert_fold(system, st, points, window, options):
    """Locate the fold between the last stored point and the stepper's new one; insert it if in the window."""
    lams, xs, ts, folds = points
    fold = locate_fold(system, (xs[-1], lams[-1], ts[-1]), (st.x, st.lam, st.t), options)
    st.counters["linearize"] += fold.evaluations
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
                    lam_name: str = "lam", closed: bool = False, stop_when=None) -> ContinuationResult:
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
            _insert_fold(system, st, (lams, xs, ts, folds), (lo, hi), options)
        if st.lam > hi or st.lam < lo:
            term, msg = _end_at_edge(system, st, (lams, xs, ts), (lo, hi), direction, options, lam_name)
            break
        lams.append(st.lam)
        xs.append(st.x)
        ts.append(st.t)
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
    counters = dict(st.counters)
    counters["points"] = len(lams)
    counters["last_ds"] = st.ds
    return ContinuationResult(np.array(lams), np.array(xs), np.array(ts), folds, term, msg, counters)


__all__ = ["PALCStepper", "continue_branch", "ContinuationResult", "StepFailure", "FoldPoint"]
