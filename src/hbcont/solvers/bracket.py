"""The Illinois variant of regula falsi: the bracket update shared by the fold and bifurcation locators.

Regula falsi takes s = (a f(b) - b f(a)) / (f(b) - f(a)); when the same end is kept twice in a
row its function value is halved (Dowell & Jarratt 1971), which restores superlinear convergence.
"""
from __future__ import annotations


def falsi_point(a: float, fa: float, b: float, fb: float) -> float:
    """The regula falsi point of the bracket [a, b] with values fa, fb of opposite sign.

    Parameters
    ----------
    a, b : float
        The bracket ends (any order).
    fa, fb : float
        The function values there (possibly scaled by the Illinois rule), fa fb < 0.

    Returns
    -------
    float
        ``(a fb - b fa) / (fb - fa)``, the root of the secant through both ends.
    """
    return (a * fb - b * fa) / (fb - fa)


def illinois_update(a, fa, b, fb, s, fs, side):
    """The new bracket after evaluating f(s) = fs: ``(a, fa, b, fb, side)``.

    The end on the side of ``s`` is replaced by (s, fs); the end kept twice in a row
    has its value halved (Dowell & Jarratt 1971).

    Parameters
    ----------
    a, fa, b, fb : float
        The current bracket and its (possibly halved) function values.
    s, fs : float
        The new point (usually :func:`falsi_point`) and f there.
    side : int
        Which end moved last: -1 for b, +1 for a, 0 before the first update.

    Returns
    -------
    tuple
        ``(a, fa, b, fb, side)`` for the next iteration.

    Examples
    --------
    >>> from hbcont.solvers.bracket import falsi_point, illinois_update
    >>> f = lambda t: t * t - 2.0
    >>> a, fa, b, fb, side = 1.0, f(1.0), 2.0, f(2.0), 0
    >>> for _ in range(8):
    ...     s = falsi_point(a, fa, b, fb)
    ...     a, fa, b, fb, side = illinois_update(a, fa, b, fb, s, f(s), side)
    >>> round(s, 12)
    1.414213562373
    """
    if fs * fb > 0:
        b, fb = s, fs
        if side == -1:
            fa *= 0.5
        side = -1
    else:
        a, fa = s, fs
        if side == 1:
            fb *= 0.5
        side = 1
    return a, fa, b, fb, side
