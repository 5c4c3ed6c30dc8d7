"""The curve through one given solution, both ways, and whether it closes (an isola).

Generic over :class:`hbcont._typing.Residual`; :mod:`hbcont.continuation.pieces` re-exports both functions.
"""
from __future__ import annotations

from ..errors import Termination
from ..options import ContinuationOptions
from .palc import continue_branch


def continue_through(system, x0, lam: float, window, opts: ContinuationOptions, should_stop=None) -> list:
    """The curve through the solution ``(x0, lam)`` inside ``window = (lo, hi)``, as one or two runs.

    From a window end, one run across the whole window (a detached piece comes back to the end
    it started from).  From inside, one half in ``[lam, hi]`` and one in ``[lo, lam]``, each
    stopping where it leaves its half: both halves of a closed curve (an isola) come back to
    ``lam`` and end with ``LEFT_WINDOW``, a curve that reaches the window ends with ``REACHED_END``.
    Unlike :func:`add_isolas` the start may come from anywhere (e.g. an independent solver).

    Parameters
    ----------
    system : Residual
        :class:`hbcont._typing.Residual`.
    x0 : (n,) array
        A solution (or a good start) at ``lam``.
    lam : float
    window : (lo, hi)
    opts : ContinuationOptions
    should_stop : callable, optional
        Polled at every step.

    Returns
    -------
    list of (direction, ContinuationResult)
        direction ``"up"`` (towards hi) or ``"down"``.
    """
    lo, hi = window
    if lam >= hi:
        runs = [("down", lo, (lo, hi))]
    elif lam <= lo:
        runs = [("up", hi, (lo, hi))]
    else:
        runs = [("up", hi, (lam, hi)), ("down", lo, (lo, lam))]
    return [(tag, continue_branch(system, x0, lam, end, options=opts, should_stop=should_stop, window=part,
                                  lam_name="Omega")) for tag, end, part in runs]


def is_closed(runs) -> bool:
    """Do the two halves of :func:`continue_through` from inside the window form a closed curve (an isola)?

    True when there are two runs and both ended with ``LEFT_WINDOW`` (each came back to the start
    frequency instead of reaching an end of the window).

    Parameters
    ----------
    runs : list of (str, ContinuationResult)

    Returns
    -------
    bool
    """
    return len(runs) == 2 and all(r.termination is Termination.LEFT_WINDOW for _, r in runs)


__all__ = ["continue_through", "is_closed"]
