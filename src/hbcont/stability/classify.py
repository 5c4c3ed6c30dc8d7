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
    """How many multipliers lie outside the unit circle (|mu| > 1 + tol)."""
    return int(np.count_nonzero(np.abs(mu) > 1.0 + tol))


def multiplier_kind(c, real_tol: float) -> str:
    """``"neimark-sacker"``, ``"period-doubling"`` or ``"fold"`` for one critical multiplier c (see module)."""
    if abs(c.imag) > real_tol * max(1.0, abs(c)):
        return "neimark-sacker"
    return "period-doubling" if c.real < 0 else "fold"


def crossing_kind(multipliers, tol: float | None = None) -> str:
    """Kind of the largest-modulus multiplier of a set (:func:`multiplier_kind`).

    ``tol`` (default: ``StabilityOptions().real_tol``) is the imaginary part, relative
    to max(1, |mu|), below which the multiplier counts as real.
    """
    tol = StabilityOptions().real_tol if tol is None else tol
    mu = np.asarray(multipliers, dtype=complex)
    return multiplier_kind(mu[int(np.argmax(np.abs(mu)))], tol)


def change_kind(mu_a, mu_b, options: StabilityOptions) -> str:
    """Kind of the multiplier that crossed the unit circle between two points with multipliers mu_a, mu_b.

    The crossing one is, on the side with more unstable multipliers, the unstable
    multiplier nearest to the unit circle.
    """
    tol = options.tol
    unstable_b = n_unstable(mu_b, tol) > n_unstable(mu_a, tol)
    mu = mu_b if unstable_b else mu_a
    out = mu[np.abs(mu) > 1.0 + tol]
    if out.size == 0:
        out = mu[:1]
    return multiplier_kind(out[np.argmin(np.abs(np.abs(out) - 1.0))], options.real_tol)


def test_value(mu, kind: str, real_tol: float) -> float:
    """max |mu| - 1 over the multipliers of ``kind`` (complex ones for Neimark–Sacker, real negative for
    period doubling, real positive otherwise); -1 when there is none."""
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
