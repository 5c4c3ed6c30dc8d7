"""Which force laws graze zero at an orbit: the diagnostic of a stalled continuation.

A law ``u|u|^(e-1)`` with e < 1 has an unbounded slope at u = 0; where a local extremum of its
signal u(theta) passes through zero (a pair of zero crossings is born or dies) the harmonic-balance
residual is not differentiable (``docs/continuation.md``, "Grazing points").
"""
from __future__ import annotations

from ..options import HBOptions
from .signals import grazing_margin


def grazing_notes(basis, options: HBOptions, laws) -> list:
    """One sentence fragment per law whose signal grazes zero.

    Parameters
    ----------
    basis : HarmonicBasis
    options : HBOptions
        ``grazing_threshold`` (smallest |local extremum| / max |u| that counts as grazing) and
        ``grazing_samples``.
    laws : iterable of (str, bool, array)
        ``(description, bounded_slope, signal coefficients)``; laws with a bounded slope are skipped.

    Returns
    -------
    list of str
        ``"<description> grazes zero (an extremum at <margin> of its maximum)"``.
    """
    out = []
    for what, bounded, signal in laws:
        if bounded:
            continue
        m = grazing_margin(basis, signal, options.grazing_samples)
        if m < options.grazing_threshold:
            out.append(f"{what} grazes zero (an extremum at {m:.1e} of its maximum)")
    return out
