"""The pseudo-arclength stepper: one predictor–corrector step at a time (Keller; Moore–Penrose option).

:class:`PALCStepper` holds the current point, tangent and step size and advances by
:meth:`PALCStepper.step`; :func:`hbcont.continuation.palc.continue_branch` is the driver that loops
over it (see the module docstring of :mod:`hbcont.continuation.palc` for the method).
"""
from __future__ import annotations

import logging
import math

import numpy as np
from scipy.linalg.lapack import dgesv

from ..options import ContinuationOptions, NewtonOptions
from ..solvers.newton import newton

log = logging.getLogger(__name__)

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
            log.debug("step rejected at lam = %.10g with ds = %.3g (%s); ds *= %g", self.lam, self.ds, info,
                      o.step_shrink)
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
        ds_new = min(o.ds_max, self.ds * min(o.step_growth, max(o.step_shrink, factor)))
        if log.isEnabledFor(logging.DEBUG):
            log.debug("step to lam = %.10g: %d corrector iterations, ds %.3g -> %.3g", lam, nit, self.ds, ds_new)
        self.ds = ds_new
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
