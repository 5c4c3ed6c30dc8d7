"""Branch switching: following the branch that crosses a traced one at a simple branch point.

At a simple branch point y* = (x*, lam*) of ``R(x, lam) = 0`` the n x (n+1) matrix
``[R_x R_lam]`` has rank n - 1: its null space is two-dimensional and holds the tangents of
both branches through y* (Keller 1977; Seydel 2010, sec. 5.6; AUTO and BifurcationKit do
the same).  With the traced (primary) branch's tangent t1 known, the bifurcating direction
is the null vector orthogonal to it,

    d = N [-c_1, c_0]^T / |.|,   c = N^T t1,   N = the two smallest right singular vectors,

which is the exact tangent of the bifurcating branch at a pitchfork — symmetry breaking of a
symmetric orbit, or a period doubling written in the doubled (period-2) formulation, where the
new branch leaves perpendicular to the old one in the symmetry-breaking or subharmonic
subspace.  The first point of the new branch is corrected on the hyperplane orthogonal to d
through ``y* + h d`` (``SwitchOptions.step``), and the new branch is then continued away from
y* by :func:`~hbcont.continuation.palc.continue_branch`, once for +d and once for -d.

Generic over the residual protocol: never imports ``hb``.
"""
from __future__ import annotations

import numpy as np

from ..errors import Termination
from ..options import ContinuationOptions, SwitchOptions
from .folds import correct_on_chord
from .palc import ContinuationResult, continue_branch


def bifurcating_direction(system, x, lam, primary_tangent) -> np.ndarray:
    """The unit direction (dx, dlam) of the branch that crosses the primary one at (x, lam).

    Parameters
    ----------
    system : Residual
        ``linearize(x, lam, True) -> (R, R_x, R_lam)``.
    x : (n,) array
        The branch point.
    lam : float
    primary_tangent : (n+1,) array
        The traced branch's tangent there (e.g. the chord between its neighbouring points).

    Returns
    -------
    (n+1,) array
        The null vector of ``[R_x R_lam]`` orthogonal to the primary tangent, unit length.
    """
    _, Jx, Jl = system.linearize(np.asarray(x, dtype=float), float(lam), True)
    A = np.column_stack([Jx, Jl])
    _, _, Vt = np.linalg.svd(A)
    N = Vt[-2:].T                                  # (n+1, 2): the two-dimensional null space
    t = np.asarray(primary_tangent, dtype=float)
    c = N.T @ (t / np.linalg.norm(t))
    d = N @ np.array([-c[1], c[0]])
    return d / np.linalg.norm(d)


def switch_branch(system, x, lam, primary_tangent, window, *, options: ContinuationOptions = ContinuationOptions(),
                  switch_options: SwitchOptions = SwitchOptions(), stop_when=None, should_stop=None,
                  lam_name: str = "Omega", sign: float | None = None) -> list:
    """Both halves of the branch that bifurcates from (x, lam), each continued away from the point.

    Parameters
    ----------
    system : Residual
    x : (n,) array
    lam : float
        The branch point.
    primary_tangent : (n+1,) array
        The traced branch's tangent there.
    window : (lo, hi)
        The parameter window the new branch is followed in.
    options : ContinuationOptions
    switch_options : SwitchOptions
    stop_when : callable, optional
        ``stop_when(x, lam) -> str or None``: ends a half with ``Termination.EVENT`` (e.g. when it
        has rejoined the primary branch).
    should_stop : callable, optional
    lam_name : str
        The parameter's name in messages.
    sign : {+1, -1}, optional
        Only the half along ``sign * d`` (default: both).

    Returns
    -------
    list of ContinuationResult
        For +d and -d (or the one half asked for); each starts with the branch point itself.  A half whose first point does
        not converge comes back with ``Termination.START_FAILED`` and no points.
    """
    x = np.asarray(x, dtype=float)
    y0 = np.append(x, float(lam))
    d = bifurcating_direction(system, x, lam, primary_tangent)
    dx = np.linalg.norm(d[:-1])
    h = switch_options.step * max(np.linalg.norm(x), switch_options.floor) / max(dx, np.finfo(float).tiny)
    lo, hi = window
    out = []
    for sign in ((1.0, -1.0) if sign is None else (float(sign),)):
        y1, ok, _ = correct_on_chord(system, y0, sign * h * d, 1.0, tol=options.xtol, x_floor=options.x_floor,
                                     max_iter=switch_options.corrector_iter)
        if not ok or not np.all(np.isfinite(y1)):
            out.append(_failed(x, f"the first point of the bifurcating branch at {lam_name} = {lam:.10g} did not "
                                  f"converge; try a smaller SwitchOptions.step"))
            continue
        hint = y1 - y0
        end = hi if hint[-1] >= 0 else lo
        res = continue_branch(system, y1[:-1], float(y1[-1]), end, options=options, window=(lo, hi),
                              tangent_hint=hint, should_stop=should_stop, lam_name=lam_name, stop_when=stop_when)
        out.append(_prepend(res, y0, d * sign))
    return out


def _failed(x, message) -> ContinuationResult:
    n = np.size(x)
    return ContinuationResult(np.zeros(0), np.zeros((0, n)), np.zeros((0, n + 1)), [], Termination.START_FAILED,
                              message, {})


def _prepend(res: ContinuationResult, y0, d) -> ContinuationResult:
    """The branch point as the first point of a switched half (its fold indices shifted by one)."""
    n = y0.size - 1
    lam = np.concatenate([[y0[-1]], res.lam])
    x = np.vstack([y0[:-1][None], res.x.reshape(-1, n)])
    t = np.vstack([d[None], res.tangent.reshape(-1, n + 1)])
    folds = [(i + 1, f) for i, f in res.folds]
    counters = dict(res.counters, points=len(lam))
    return ContinuationResult(lam, x, t, folds, res.termination, res.message, counters)


__all__ = ["bifurcating_direction", "switch_branch"]
