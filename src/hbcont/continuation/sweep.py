"""Natural-parameter continuation: the naive frequency sweep of the paper.

The sweep visits a fixed grid lambda_0, lambda_0 +- step, ... and starts Newton
at each point from the previous solution, exactly as the paper's section 7.2.2
does with increasing and decreasing frequency.  It cannot pass a fold: past a
fold it lands on another branch (a *jump*) or fails.  Jumps are recorded (see
:class:`hbcont.options.SweepOptions` for the test), so that they can be
compared with the folds found by arclength continuation.

The sweep is generic: ``system`` is a :class:`hbcont._typing.StartingResidual`
(``residual``, ``linearize``, ``initial_guess``, ``candidate_starts``).
"""
from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from ..errors import Termination
from ..options import NewtonOptions, SweepOptions
from ..progress import report
from ..solvers.newton import newton

log = logging.getLogger(__name__)


@dataclass
class SweepJump:
    """One jump of a natural-parameter sweep.

    Attributes
    ----------
    index : int
        The first point after the jump.
    lam_before, lam_after : float
        Parameter values of the two points of the jump step.
    cause : str
        ``"discontinuity"`` (Newton converged onto another branch) or
        ``"newton-failure"`` (Newton from the previous point failed and a fresh
        start found another branch).
    """
    index: int            # first point after the jump
    lam_before: float
    lam_after: float
    cause: str            # "discontinuity" | "newton-failure"


@dataclass
class SweepResult:
    """Points of a natural-parameter sweep and its jumps.

    Attributes
    ----------
    lam : (k,) array
        Parameter of each solved grid point (in sweep order).
    x : (k, n) array
        The solutions.
    newton_iterations : (k,) int array
        Newton iterations of each point.
    jumps : list of SweepJump
    termination : Termination
        ``REACHED_END``, ``START_FAILED``, ``NEWTON_FAILED`` or ``USER_STOP``.
    message : str
    failed_attempts : int
        Points where Newton from the previous solution failed (and a fresh
        start was tried).
    """
    lam: np.ndarray
    x: np.ndarray
    newton_iterations: np.ndarray
    jumps: list = field(default_factory=list)
    termination: Termination = Termination.REACHED_END
    message: str = ""
    failed_attempts: int = 0


def sweep_grid(lam_start: float, lam_end: float, step: float, rtol: float = SweepOptions().grid_rtol) -> np.ndarray:
    """Grid from ``lam_start`` towards ``lam_end`` (inclusive) with spacing ``step``.

    Parameters
    ----------
    lam_start, lam_end : float
        First and last grid value (either order).
    step : float
        Spacing, > 0.
    rtol : float
        A last grid point within this fraction of a step of the end is the end
        (default ``SweepOptions.grid_rtol``); otherwise the end is appended.

    Returns
    -------
    (k,) array

    Examples
    --------
    >>> from hbcont.continuation.sweep import sweep_grid
    >>> sweep_grid(0.5, 0.6, 0.03)
    array([0.5 , 0.53, 0.56, 0.59, 0.6 ])
    """
    n = int(np.floor(abs(lam_end - lam_start) / step + rtol))
    grid = lam_start + np.sign(lam_end - lam_start) * step * np.arange(n + 1)
    if abs(grid[-1] - lam_end) > rtol * max(1.0, abs(lam_end)):
        grid = np.append(grid, lam_end)
    return grid


def _same(a, b, rtol):
    return np.max(np.abs(a - b)) <= rtol * max(np.max(np.abs(a)), np.max(np.abs(b)), np.finfo(float).tiny)


def natural_sweep(system, lam_start: float, lam_end: float, *, options: SweepOptions = SweepOptions(),
                  newton_options: NewtonOptions = NewtonOptions(), x0=None, should_stop=None,
                  progress=None) -> SweepResult:
    """Sweep ``lam`` from ``lam_start`` to ``lam_end`` on a fixed grid; see the module docstring.

    Each grid point starts Newton from the previous solution; when that fails,
    the system's :meth:`candidate_starts` are tried and the converged solution
    nearest the previous one is kept.  A step is a jump when the two solutions
    are not on one branch (:class:`hbcont.options.SweepOptions`).

    Parameters
    ----------
    system : StartingResidual
        ``residual``, ``linearize``, ``initial_guess``, ``candidate_starts``
        (:class:`hbcont._typing.StartingResidual`).
    lam_start, lam_end : float
        The sweep's first and last parameter value (down when ``lam_end < lam_start``).
    options : SweepOptions
        Step and jump test (default ``SweepOptions()``).
    newton_options : NewtonOptions
        Newton at each point (default ``NewtonOptions()``).
    x0 : (n,) array, optional
        Start at ``lam_start`` (default ``system.initial_guess(lam_start)``).
    should_stop : callable, optional
        ``should_stop() -> bool``, polled after every point; True ends the sweep
        with ``Termination.USER_STOP`` and keeps what it has.
    progress : callable, optional
        ``progress(Progress)`` after every point (task ``"sweep"``: points of the grid, Omega,
        jumps so far; :mod:`hbcont.progress`).

    Returns
    -------
    SweepResult
        A failure to converge is reported in ``termination``/``message``, never raised.
    """
    grid = sweep_grid(lam_start, lam_end, options.step, options.grid_rtol)

    def solve(x_start, lam):
        return newton(lambda z: system.linearize(z, lam, need_lambda=False)[:2], x_start, newton_options,
                      residual=lambda z: system.residual(z, lam))

    lams, xs, nits, jumps = [], [], [], []
    failed = 0
    x_prev = np.asarray(x0, dtype=float) if x0 is not None else system.initial_guess(grid[0])
    for i, lam in enumerate(grid):
        res = solve(x_prev, lam)
        cause = None
        if not res.converged:
            failed += 1
            fresh, tried = _fresh_start(system, solve, lam, x_prev)
            log.info("sweep: Newton from the previous point failed at Omega = %.6g (%s); fresh start from %d "
                     "candidates: %s", lam, res.message, tried, "converged" if fresh.converged else "failed")
            if not fresh.converged:
                term = Termination.START_FAILED if i == 0 else Termination.NEWTON_FAILED
                what = "the linear start" if tried == 1 else f"{tried} fresh starts (the linear response and " \
                                                             f"the first-harmonic amplitude scan)"
                msg = (f"Newton failed at Omega = {lam:.6g} from the previous point ({res.message}) "
                       f"and from {what} ({fresh.message}); {term.advice}")
                if i > 0:
                    msg += (f". The previous point (Omega = {lams[-1]:.6g}) may be next to a fold whose other "
                            f"side has no periodic solution within reach (a subharmonic or quasi-periodic "
                            f"attractor, or a solution far from every start): trace the branch by continuation, "
                            f"or run a time-domain ramp to see where the physical jump goes")
                width = np.size(x_prev)
                return SweepResult(np.array(lams), np.array(xs).reshape(len(xs), width), np.array(nits, int),
                                   jumps, term, msg, failed)
            res = fresh
            # a fresh start that is still on the previous point's branch was only a convergence hiccup
            if i > 0 and _is_jump(solve, res.x, float(lam), xs[-1], lams[-1], options):
                cause = "newton-failure"
        elif i > 0 and _is_jump(solve, res.x, float(lam), xs[-1], lams[-1], options):
            cause = "discontinuity"
        if cause is not None:
            jumps.append(SweepJump(i, float(lams[-1]), float(lam), cause))
            log.info("sweep: jump between Omega = %.6g and %.6g (%s)", lams[-1], lam, cause)
        lams.append(float(lam))
        xs.append(res.x)
        nits.append(res.nit)
        x_prev = res.x
        report(progress, "sweep", i + 1, total=len(grid), omega=float(lam), window=(min(grid[0], grid[-1]),
               max(grid[0], grid[-1])), found=len(jumps))
        if should_stop is not None and should_stop():
            return SweepResult(np.array(lams), np.array(xs), np.array(nits, int), jumps, Termination.USER_STOP,
                               f"stopped by the user at Omega = {lam:.6g}", failed)
    return SweepResult(np.array(lams), np.array(xs), np.array(nits, int), jumps, Termination.REACHED_END,
                       "reached the end of the sweep", failed)


def _fresh_start(system, solve, lam, x_prev):
    """Solve from the system's candidate starts; keep the solution nearest ``x_prev``.

    Returns the Newton result and the number of starts tried.

    ``system.candidate_starts(lam)`` lists the starts (:class:`hbcont._typing.StartingResidual`).
    """
    starts = system.candidate_starts(lam)
    best = None
    tried = 0
    for x0 in starts:
        tried += 1
        r = solve(x0, lam)
        if r.converged and (best is None or np.linalg.norm(r.x - x_prev) < np.linalg.norm(best.x - x_prev)):
            best = r
        elif best is None:
            last_failure = r
    return (best if best is not None else last_failure), tried


def _is_jump(solve, x_new, lam_new, x_old, lam_old, options) -> bool:
    """True when solution ``x_new`` is not on the branch of ``x_old``.

    Connected when Newton at ``lam_old`` started from ``x_new`` returns to
    ``x_old``.  When it does not (two limbs close to each other near a fold,
    or a steep single-valued flank where the reverse Newton diverges), the
    step is halved and each half tested the same way, ``options.jump_depth`` times, the
    midpoints reached from the left: only a step with a real change of branch
    stays disconnected.
    """
    return not _connected(solve, x_old, lam_old, x_new, lam_new, options, options.jump_depth)


def _connected(solve, xa, la, xb, lb, options, depth) -> bool:
    if _same(xa, xb, options.same_rtol):
        return True
    back = solve(xb, la)
    if back.converged and _same(back.x, xa, options.same_rtol):
        return True
    if depth == 0:
        if back.converged:
            return False
        a_b, a_a = np.linalg.norm(xb), np.linalg.norm(xa)
        return abs(a_b - a_a) <= options.jump_rtol * max(a_a, a_b)
    lm = 0.5 * (la + lb)
    mid = solve(xa, lm)
    if not mid.converged:
        mid = solve(xb, lm)
        if not mid.converged:
            return False
    return (_connected(solve, xa, la, mid.x, lm, options, depth - 1)
            and _connected(solve, mid.x, lm, xb, lb, options, depth - 1))
