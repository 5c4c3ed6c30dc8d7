"""How a stability change happens: the kind of the multiplier that crosses the unit circle, and test functions.

One classifier for the whole library.  The critical multiplier c of a set (the one that
crossed, or the largest) is

* complex (|Im c| > ``real_tol`` max(1, |c|)): ``"neimark-sacker"``;
* real negative: ``"period-doubling"``;
* real positive (through +1): ``"fold"`` — a turning point of the branch *or* a branch
  point; along a branch, :func:`hbcont.stability.branch.branch_stability` calls it a
  fold only at a located fold and ``"branch-point"`` elsewhere.

The test functions (:func:`test_value`) vanish where a multiplier of the given kind has
modulus 1; the location of :mod:`hbcont.stability.locate` brackets their sign change.
"""
from __future__ import annotations

import numpy as np

from ..options import StabilityOptions


def n_unstable(mu, tol: float) -> int:
    """How many multipliers lie outside the unit circle (|mu| > 1 + tol).

    Parameters
    ----------
    mu : array
        Floquet multipliers.
    tol : float
        Margin of the unit circle (``StabilityOptions.tol``).

    Returns
    -------
    int
    """
    return int(np.count_nonzero(np.abs(mu) > 1.0 + tol))


def multiplier_kind(c, real_tol: float) -> str:
    """``"neimark-sacker"``, ``"period-doubling"`` or ``"fold"`` for one critical multiplier c (see module).

    Parameters
    ----------
    c : complex
        The multiplier that crosses the unit circle.
    real_tol : float
        c is real when ``|Im c| <= real_tol max(1, |c|)``.

    Returns
    -------
    str
    """
    if abs(c.imag) > real_tol * max(1.0, abs(c)):
        return "neimark-sacker"
    return "period-doubling" if c.real < 0 else "fold"


def crossing_kind(multipliers, tol: float | None = None) -> str:
    """Kind of the largest-modulus multiplier of a set (:func:`multiplier_kind`).

    Parameters
    ----------
    multipliers : array_like
        Floquet multipliers of one point.
    tol : float, optional
        The imaginary part, relative to max(1, |mu|), below which the multiplier
        counts as real (default ``StabilityOptions().real_tol``).

    Returns
    -------
    str

    Examples
    --------
    >>> from hbcont.stability.classify import crossing_kind
    >>> crossing_kind([1.2, 0.3]), crossing_kind([-1.1, 0.2]), crossing_kind([0.6 + 0.9j, 0.6 - 0.9j])
    ('fold', 'period-doubling', 'neimark-sacker')
    """
    tol = StabilityOptions().real_tol if tol is None else tol
    mu = np.asarray(multipliers, dtype=complex)
    return multiplier_kind(mu[int(np.argmax(np.abs(mu)))], tol)


def change_kind(mu_a, mu_b, options: StabilityOptions) -> str:
    """Kind of the multiplier that crossed the unit circle between two points with multipliers mu_a, mu_b.

    The crossing one is, on the side with more unstable multipliers, the unstable
    multiplier nearest to the unit circle.

    Parameters
    ----------
    mu_a, mu_b : arrays
        Floquet multipliers at the two points.
    options : StabilityOptions
        ``tol`` (the unit circle's margin) and ``real_tol``.

    Returns
    -------
    str
        As :func:`multiplier_kind`.
    """
    tol = options.tol
    unstable_b = n_unstable(mu_b, tol) > n_unstable(mu_a, tol)
    mu = mu_b if unstable_b else mu_a
    out = mu[np.abs(mu) > 1.0 + tol]
    if out.size == 0:
        out = mu[:1]
    return multiplier_kind(out[np.argmin(np.abs(np.abs(out) - 1.0))], options.real_tol)


def test_value(mu, kind: str, real_tol: float) -> float:
    """max |mu| - 1 over the multipliers of ``kind``; -1 when there is none.

    Complex multipliers for ``"neimark-sacker"``, real negative ones for
    ``"period-doubling"``, real positive ones otherwise; it vanishes where such a
    multiplier has modulus 1.

    Parameters
    ----------
    mu : complex array
        Floquet multipliers of one point.
    kind : str
        ``"neimark-sacker"``, ``"period-doubling"``, ``"fold"`` or ``"branch-point"``.
    real_tol : float
        A multiplier is real when ``|Im mu| <= real_tol``.

    Returns
    -------
    float
    """
    if kind == "neimark-sacker":
        cpx = mu[np.abs(mu.imag) > real_tol]
        return float(np.max(np.abs(cpx)) - 1.0) if cpx.size else -1.0
    real = mu[np.abs(mu.imag) <= real_tol].real
    if kind == "period-doubling":
        neg = real[real < 0]
        return float(np.max(-neg) - 1.0) if neg.size else -1.0
    pos = real[real > 0]
    return float(np.max(pos) - 1.0) if pos.size else -1.0


__all__ = ["n_unstable", "multiplier_kind", "crossing_kind", "change_kind", "test_value"]
