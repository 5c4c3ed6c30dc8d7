"""All roots of a scalar function on an interval: grid scan, pair detection, refinement.

Used for the amplitude scans that find every first-harmonic solution at one
frequency (``g(A) = |response(A)| - A``).  Near a sharp resonance two roots
can fall between neighbouring grid points, where ``g`` dips below zero and
comes back without a sign change on the grid; every interior local minimum
of ``g`` on the grid that does not change sign (a positive minimum or a
negative maximum) is therefore refined by golden section and, if the
refined extremum has the other sign, split into two bracketed roots.
Every bracketed root is refined by Brent's method (scipy.optimize.brentq).
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

GOLDEN = 0.5 * (3.0 - np.sqrt(5.0))
#: Brent's method to machine precision, and its iteration budget
BRENT_RTOL = 4.0 * np.finfo(float).eps
BRENT_MAX_ITER = 200
#: bisection steps of the fallback (a bracket of any width down to rounding)
BISECTION_STEPS = 60


def _refine(f, a, fa, b, fb):
    """The root of f in the bracket [a, b] (f(a) f(b) < 0) by Brent's method to machine precision."""
    if fa == 0.0:
        return a
    if fb == 0.0:
        return b
    try:
        return brentq(f, a, b, xtol=np.finfo(float).tiny, rtol=BRENT_RTOL, maxiter=BRENT_MAX_ITER)
    except ValueError:  # f re-evaluated at an end has lost the sign change (rounding): bisect on the known signs
        for _ in range(BISECTION_STEPS):
            m = np.sqrt(a * b) if a > 0 and b > 0 else 0.5 * (a + b)
            if np.sign(f(m)) == np.sign(fa):
                a = m
            else:
                b = m
        return 0.5 * (a + b)


def _golden_min(f, a, b, iterations):
    """Minimum of f on [a, b] by golden-section search (in log space for positive a, b)."""
    la, lb = (np.log(a), np.log(b)) if a > 0 else (a, b)
    g = (lambda t: f(np.exp(t))) if a > 0 else f
    c = lb - (1 - GOLDEN) * (lb - la)
    d = la + (1 - GOLDEN) * (lb - la)
    fc, fd = g(c), g(d)
    for _ in range(iterations):
        if fc < fd:
            lb, d, fd = d, c, fc
            c = lb - (1 - GOLDEN) * (lb - la)
            fc = g(c)
        else:
            la, c, fc = c, d, fd
            d = la + (1 - GOLDEN) * (lb - la)
            fd = g(d)
    t = c if fc < fd else d
    return (np.exp(t) if a > 0 else t), min(fc, fd)


def scan_roots(f, grid, values=None, *, golden_iterations: int = 40) -> list:
    """Roots of ``f`` on the sorted ``grid``, each refined by Brent's method inside its grid cell.

    Sign changes between neighbouring grid values bracket one root each; an
    interior grid minimum that stays positive (or maximum that stays negative)
    is refined by golden-section search and, when the refined extremum has the
    other sign, splits into two bracketed roots (a pair between two grid points).
    The search runs in log space when the grid is positive.

    Parameters
    ----------
    f : callable
        ``f(t) -> float``, a scalar function.
    grid : (n,) array_like
        Sorted sample points (e.g. a log grid of amplitudes).
    values : (n,) array_like, optional
        f on the grid, if already known (saves n evaluations).
    golden_iterations : int
        Golden-section iterations per suspected hidden pair (default 40).

    Returns
    -------
    list of float
        The roots, sorted.

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.solvers.scan import scan_roots
    >>> [round(r, 12) for r in scan_roots(np.cos, np.linspace(0.0, 5.0, 6))]
    [1.570796326795, 4.712388980385]
    """
    grid = np.asarray(grid, dtype=float)
    v = np.array([f(t) for t in grid]) if values is None else np.asarray(values, dtype=float)
    roots = []
    for i in np.nonzero(np.sign(v[:-1]) * np.sign(v[1:]) < 0)[0]:
        roots.append(_refine(f, grid[i], v[i], grid[i + 1], v[i + 1]))
    # a positive local minimum (or a negative local maximum) on the grid may hide a pair of roots
    inner = v[1:-1]
    minima = (inner <= v[:-2]) & (inner <= v[2:]) & (inner > 0)
    maxima = (inner >= v[:-2]) & (inner >= v[2:]) & (inner < 0)
    for i in np.nonzero(minima | maxima)[0] + 1:
        sign = 1.0 if v[i] > 0 else -1.0
        t_ext, g_ext = _golden_min(lambda t: sign * f(t), grid[i - 1], grid[i + 1], golden_iterations)
        if g_ext < 0:
            f_ext = sign * g_ext
            roots.append(_refine(f, grid[i - 1], v[i - 1], t_ext, f_ext))
            roots.append(_refine(f, t_ext, f_ext, grid[i + 1], v[i + 1]))
    return sorted(roots)
