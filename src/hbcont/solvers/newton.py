"""Newton–Raphson with a bounded, reported iteration (optionally backtracking)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..options import NewtonOptions


@dataclass
class NewtonResult:
    """Outcome of one Newton solve.

    ``converged`` is False on an iteration budget overrun, a singular
    Jacobian or a non-finite residual; ``message`` says which.

    Attributes
    ----------
    x : (n,) array
        The last iterate (the solution when converged).
    converged : bool
    nit : int
        Newton steps taken.
    residual_norm : float
        ``|R(x)|_inf`` at the last iterate.
    message : str
        Why the iteration stopped ("residual below ftol", "step below xtol", ...).
    jacobian : (n, n) array or None
        dR/dx at the last iterate.
    """

    x: np.ndarray
    converged: bool
    nit: int
    residual_norm: float
    message: str
    jacobian: np.ndarray | None = None


def newton(fun: Callable, x0, options: NewtonOptions = NewtonOptions(), residual: Callable | None = None) -> NewtonResult:
    """Solve ``R(x) = 0`` by Newton–Raphson, optionally backtracking.

    Each step solves ``J dx = -R``; when ``options.backtrack > 0`` and the full
    step does not decrease ``|R|_inf`` enough (Armijo test with
    ``options.armijo``), the step is halved up to ``options.backtrack`` times
    (the last halving is taken even if it fails the test).
    Converged when ``|R|_inf <= ftol``, or when a full step satisfies
    ``|dx|_inf <= xtol (|x|_inf + xabs)``.  With ``backtrack=0`` this is the
    paper's iteration (eq. 33).

    Parameters
    ----------
    fun : callable
        ``fun(x) -> (R, dR/dx)``: the residual (n,) and its Jacobian (n, n).
    x0 : (n,) array_like
        Start value.
    options : NewtonOptions
        Tolerances and limits (default ``NewtonOptions()``).
    residual : callable, optional
        ``residual(x) -> R`` used for backtracking; defaults to ``fun(x)[0]``.

    Returns
    -------
    NewtonResult
        With the last iterate and the Jacobian evaluated there; a failure is
        reported in ``converged``/``message``, never raised.

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.solvers.newton import newton
    >>> r = newton(lambda x: (x * x - 2.0, np.diag(2.0 * x)), [1.0])
    >>> r.converged, round(float(r.x[0]), 12)
    (True, 1.414213562373)
    """
    res = residual or (lambda z: fun(z)[0])
    x = np.array(x0, dtype=float)
    r, J = fun(x)
    rn = _norm(r)
    for it in range(1, options.max_iter + 1):
        if not np.isfinite(rn):
            return NewtonResult(x, False, it - 1, rn, "the residual is not finite", J)
        if rn <= options.ftol:
            return NewtonResult(x, True, it - 1, rn, "residual below ftol", J)
        try:
            dx = -np.linalg.solve(J, r)
        except np.linalg.LinAlgError:
            return NewtonResult(x, False, it - 1, rn, "singular Jacobian", J)
        if not np.all(np.isfinite(dx)):
            return NewtonResult(x, False, it - 1, rn, "singular Jacobian (non-finite step)", J)
        t = 1.0
        x_new = x + dx
        for _ in range(options.backtrack):
            r_try = res(x_new)
            if np.isfinite(_norm(r_try)) and _norm(r_try) <= rn * (1.0 - options.armijo * t) + options.ftol:
                break
            t *= 0.5
            x_new = x + t * dx
        step = t * _norm(dx)
        x = x_new
        r, J = fun(x)
        rn = _norm(r)
        if t == 1.0 and step <= options.xtol * (_norm(x) + options.xabs) and np.isfinite(rn):
            return NewtonResult(x, True, it, rn, "step below xtol", J)
    return NewtonResult(x, False, options.max_iter, rn, f"no convergence in {options.max_iter} iterations", J)


def _norm(v) -> float:
    return float(np.max(np.abs(v))) if np.size(v) else 0.0
