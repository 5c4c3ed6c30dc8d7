"""Fold (limit point) localisation by a minimally augmented system.

At a fold of ``R(x, lam) = 0`` the Jacobian R_x is singular.  With bordering
vectors b, c (the x-part of the tangent near the fold) the bordered systems

    [R_x  b] [v]   [0]        [R_x^T  c] [w]   [0]
    [c^T  0] [g] = [1],       [b^T    0] [g] = [1]

define a scalar g(x, lam) that vanishes exactly where R_x is singular
(Govaerts 2000, ch. 4).  Newton on ``R = 0, g = 0`` in (x, lam) needs

    g_x = -w^T (R_x v)_x,   g_lam = -w^T (R_x v)_lam,

obtained here from two extra linearisations at ``x +- eps v``:
``w^T R_x(x +- eps v)`` gives g_x and ``w^T R_lam(x +- eps v)`` gives g_lam
(central differences of the analytic Jacobian, error O(eps^2)).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..solvers.bracket import falsi_point, illinois_update

TINY = np.finfo(float).tiny


@dataclass
class FoldPoint:
    """A located (or only bracketed) fold.

    Attributes
    ----------
    x : (n,) array
        The unknowns at the fold.
    lam : float
        Its parameter value.
    null_vector : (n,) array
        Unit null vector of R_x there, oriented along the branch's tangent.
    precision : float
        The last |d lam| of the Newton iteration (or the bracket width).
    status : str
        ``"located"`` or ``"bracketed"``.
    evaluations : int
        Linearisations spent.
    """

    x: np.ndarray
    lam: float
    null_vector: np.ndarray
    precision: float        # last |d lam| of the Newton iteration (or bracket width)
    status: str             # "located" | "bracketed"
    evaluations: int = 0


def _bordered(Jx, b, c):
    n = Jx.shape[0]
    M = np.zeros((n + 1, n + 1))
    M[:n, :n] = Jx
    M[:n, n] = b
    M[n, :n] = c
    e = np.zeros(n + 1)
    e[n] = 1.0
    vg = np.linalg.solve(M, e)
    wg = np.linalg.solve(M.T, e)
    return vg[:n], wg[:n], vg[n]


def locate_fold(system, left, right, options) -> FoldPoint:
    """Locate the fold between two branch points by Newton on the minimally augmented system.

    The start is the point where the interpolated d lam / ds vanishes.
    Converged when the update satisfies ``|d lam| <= fold_tol max(1, |lam|)`` and
    ``|dx| <= fold_xtol max(|x|, x_floor)``.  If Newton fails (a singular
    system, more than ``fold_max_iter`` iterations, or an update beyond
    ``fold_wander`` times the bracket), the fold is located by regula falsi on
    d lam / ds along the chord instead; that returns status ``"bracketed"``
    with the bracket width as its precision if it does not converge either.  So does a
    converged fold whose chord parameter between the two points lies outside
    ``[-fold_step_margin, 1 + fold_step_margin]`` (another fold: next to a grazing point the
    finite differences of the Jacobian are meaningless).

    Parameters
    ----------
    system : Residual
        ``linearize(x, lam, True) -> (R, R_x, R_lam)``.
    left, right : tuple
        ``(x, lam, tangent)`` of the points on both sides of the fold: x (n,),
        tangent (n+1,) with d lam / ds of opposite signs.
    options : ContinuationOptions
        ``fold_max_iter``, ``fold_fd_step``, ``fold_tol``, ``fold_xtol``,
        ``fold_wander``, ``x_floor`` and the ``fold_chord_*`` settings.

    Returns
    -------
    FoldPoint
    """
    (x0, l0, t0), (x1, l1, t1) = left, right
    s = t0[-1] / (t0[-1] - t1[-1])
    x = x0 + s * (x1 - x0)
    lam = l0 + s * (l1 - l0)
    tx = t0[:-1] + s * (t1[:-1] - t0[:-1])
    b = c = tx / np.linalg.norm(tx)
    evals = 0
    scale = max(np.linalg.norm(x), options.x_floor)
    bracket = abs(l1 - l0)
    span = np.linalg.norm(x1 - x0) + abs(l1 - l0)
    dlam = np.inf
    v = b
    for _ in range(options.fold_max_iter):
        r, Jx, Jl = system.linearize(x, lam, True)
        evals += 1
        try:
            v, w, g = _bordered(Jx, b, c)
        except np.linalg.LinAlgError:
            break
        eps = options.fold_fd_step * scale / max(np.linalg.norm(v), TINY)
        _, Jp, Jlp = system.linearize(x + eps * v, lam, True)
        _, Jm, Jlm = system.linearize(x - eps * v, lam, True)
        evals += 2
        gx = -(w @ Jp - w @ Jm) / (2 * eps)
        gl = -(w @ Jlp - w @ Jlm) / (2 * eps)
        n = x.size
        A = np.zeros((n + 1, n + 1))
        A[:n, :n] = Jx
        A[:n, n] = Jl
        A[n, :n] = gx
        A[n, n] = gl
        try:
            d = np.linalg.solve(A, -np.append(r, g))
        except np.linalg.LinAlgError:
            break
        if not np.all(np.isfinite(d)):
            break
        x = x + d[:n]
        lam = lam + d[n]
        dlam = abs(d[n])
        if np.linalg.norm(d) > options.fold_wander * span:
            break  # wandered off the bracket
        if dlam <= options.fold_tol * max(1.0, abs(lam)) and np.linalg.norm(d[:n]) <= options.fold_xtol * scale:
            if not _inside_step(x, lam, left, right, options):
                break      # converged to another fold (e.g. across a grazing point): the chord method
            nv = v / np.linalg.norm(v)
            if np.dot(nv, tx) < 0:
                nv = -nv
            return FoldPoint(x, float(lam), nv, float(dlam), "located", evals)
    return _locate_by_chord(system, left, right, options, evals)


def _inside_step(x, lam, left, right, options) -> bool:
    """Is the point's parameter along the chord from ``left`` to ``right`` within [-margin, 1 + margin]
    (``fold_step_margin``), measured in the continuation's scaled metric at ``left``?"""
    sigma = max(float(np.linalg.norm(left[0])), options.x_floor) if options.scaling == "relative" else 1.0
    w = np.full(np.size(x) + 1, 1.0 / sigma ** 2)
    w[-1] = 1.0 / options.lam_scale ** 2
    ya = np.append(left[0], left[1])
    d = np.append(right[0], right[1]) - ya
    tau = float(np.dot(w * (np.append(x, lam) - ya), d)) / max(float(np.dot(w * d, d)), TINY)
    return -options.fold_step_margin <= tau <= 1.0 + options.fold_step_margin


def correct_on_chord(system, ya, d, s: float, *, tol: float, x_floor: float, max_iter: int):
    """The branch point on the hyperplane through ya + s d orthogonal to the chord d.

    Newton on the bordered system ``[R_x R_lam; d^T] dy = -(R, <d, y - y_p>)``,
    y_p = ya + s d.

    Parameters
    ----------
    system : Residual
        ``linearize(x, lam, True) -> (R, R_x, R_lam)``.
    ya : (n+1,) array
        The chord's start (x, lam).
    d : (n+1,) array
        The chord (end minus start).
    s : float
        Position along the chord (0 at ya, 1 at ya + d).
    tol : float
        Converged when the update is below ``tol (|y| + x_floor)``.
    x_floor : float
        Absolute floor of that test.
    max_iter : int
        Newton iterations at most.

    Returns
    -------
    (y, converged, evaluations)
        The last iterate (n+1,), whether it converged, and the iterations used.

    Raises
    ------
    numpy.linalg.LinAlgError
        When the bordered matrix is singular.
    """
    n = ya.size - 1
    yp = ya + s * d
    y = yp.copy()
    A = np.empty((n + 1, n + 1))
    for k in range(1, max_iter + 1):
        r, Jx, Jl = system.linearize(y[:n], y[n], True)
        A[:n, :n] = Jx
        A[:n, n] = Jl
        A[n] = d
        dy = np.linalg.solve(A, -np.append(r, np.dot(d, y - yp)))
        y = y + dy
        if np.linalg.norm(dy) <= tol * (np.linalg.norm(y) + x_floor):
            return y, True, k
    return y, False, max_iter


def _locate_by_chord(system, left, right, options, evals):
    """Fallback: regula falsi (Illinois) on d lam / ds along the chord between the two points.

    Each trial point is corrected onto the branch on the hyperplane orthogonal
    to the chord; its tangent's lam-component is the test function.  Slower
    than the augmented Newton iteration but needs no second derivatives, so it
    also works when those are noisy (e.g. a fold of a fold curve).
    """
    (x0, l0, t0), (x1, l1, t1) = left, right
    ya = np.append(x0, l0)
    d = np.append(x1, l1) - ya
    n = x0.size

    def corrected(s):
        nonlocal evals
        y, _, k = correct_on_chord(system, ya, d, s, tol=options.fold_chord_tol, x_floor=options.x_floor,
                                   max_iter=options.fold_chord_corrector_iter)
        r, Jx, Jl = system.linearize(y[:n], y[n], True)
        evals += k + 1
        A = np.empty((n + 1, n + 1))
        A[:n, :n] = Jx
        A[:n, n] = Jl
        A[n] = d
        t = np.linalg.solve(A, np.eye(n + 1)[n])
        return y, t[-1] / np.linalg.norm(t), t

    a, b = 0.0, 1.0
    fa = t0[-1] / np.linalg.norm(t0)
    fb = t1[-1] / np.linalg.norm(t1)
    side = 0
    y, t = ya, t0
    prev = None
    for _ in range(options.fold_chord_max_iter):
        s = falsi_point(a, fa, b, fb)
        y, fs, t = corrected(s)
        # converge on the test function itself: near a turning point lam varies only
        # quadratically with the chord parameter, the other unknowns linearly
        tol = options.fold_chord_tol
        if abs(fs) <= tol or (prev is not None and abs(b - a) <= tol):
            nv = t[:n] / np.linalg.norm(t[:n])
            return FoldPoint(y[:n], float(y[n]), nv, float(abs(y[n] - prev)) if prev is not None else 0.0,
                             "located", evals)
        prev = y[n]
        a, fa, b, fb, side = illinois_update(a, fa, b, fb, s, fs, side)
    nv = t[:n] / np.linalg.norm(t[:n])
    return FoldPoint(y[:n], float(y[n]), nv, float(abs(l1 - l0)), "bracketed", evals)
