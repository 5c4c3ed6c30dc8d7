"""Reading a landing: which side of a special point to start on, orbits equal up to a time shift,
and whether a response that never repeats is quasi-periodic.

Pure numpy on a branch's arrays, coefficient vectors and sampled signals; the runs themselves are
made by :mod:`hbcont.analyses.landings`.
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..options import LandingOptions
from .attractors import amplitude_spectrum


def landing_side(omega, stable, i: int, kind: str) -> tuple:
    """Where to start the run that leaves special point ``i`` of a branch.

    Beyond a fold the branch no longer exists: the run is on the side of ``Omega_i`` away from
    both neighbours.  At a Neimark–Sacker or period-doubling point the run starts on the orbit of
    the unstable side, the neighbour whose label is unstable.

    Parameters
    ----------
    omega : (n,) array
        The branch's frequencies.
    stable : (n,) bool array or None
        Its labels (needed for NS and PD points).
    i : int
        The special point's index (0 < i < n - 1).
    kind : {"fold", "neimark-sacker", "period-doubling"}

    Returns
    -------
    (sign, step) : (float, int)
        ``sign`` +1 when the run is at ``Omega > Omega_i``, -1 below; ``step`` the index direction of
        the unstable neighbour (0 for a fold: the run starts on the fold's own orbit).

    Raises
    ------
    InputError
        When ``i`` has no neighbour on each side, or (NS, PD) neither neighbour is unstable.

    Examples
    --------
    >>> landing_side([1.0, 1.2, 1.1], None, 1, "fold")         # the branch turns back at 1.2
    (1.0, 0)
    >>> landing_side([1.0, 1.1, 1.2], [True, True, False], 1, "period-doubling")
    (1.0, 1)
    """
    w = np.asarray(omega, dtype=float)
    if not 0 < i < w.size - 1:
        raise InputError("index", i, f"a special point needs a neighbour on each side (0 < index < {w.size - 1})")
    if kind == "fold":
        below = (w[i - 1] <= w[i]) + (w[i + 1] <= w[i])
        return (1.0 if below >= 1 else -1.0), 0
    if stable is None:
        raise InputError("stable", None, f"a {kind} point needs the branch's stability labels")
    for step in (1, -1):
        if not bool(stable[i + step]):
            return float(np.sign(w[i + step] - w[i]) or 1.0), step
    raise InputError("index", i, f"neither neighbour of the {kind} point is unstable; recompute the stability")


def time_shifts(x, H: int, period: int) -> np.ndarray:
    """The ``period`` copies of a period-n orbit shifted in time by 0, T, ..., (n - 1) T.

    Harmonic j of Omega / n turns by ``j 2 pi k / n`` under a shift by k forcing periods:
    ``(a_j, b_j) -> (a_j cos phi + b_j sin phi, b_j cos phi - a_j sin phi)``, ``phi = 2 pi j k / n``.

    Parameters
    ----------
    x : (m (2H+1),) array
        Real coefficients ``[a0, a1, b1, ..., aH, bH]`` per coordinate.
    H : int
        Harmonics of Omega / n per coordinate.
    period : int
        n.

    Returns
    -------
    (n, m (2H+1)) array
        Row k: the orbit shifted by k T (row 0 is ``x``).

    Examples
    --------
    >>> import numpy as np
    >>> time_shifts(np.array([0.5, 1.0, 0.0]), 1, 2).round(12) + 0.0    # cos(theta/2) shifted by T: -cos
    array([[ 0.5,  1. ,  0. ],
           [ 0.5, -1. ,  0. ]])
    """
    blocks = np.asarray(x, dtype=float).reshape(-1, 2 * H + 1)
    a, b = blocks[:, 1::2], blocks[:, 2::2]
    j = np.arange(1, H + 1)
    out = []
    for k in range(int(period)):
        phi = 2.0 * np.pi * j * k / period
        c, s = np.cos(phi), np.sin(phi)
        shifted = blocks.copy()
        shifted[:, 1::2], shifted[:, 2::2] = a * c + b * s, b * c - a * s
        out.append(shifted.ravel())
    return np.array(out)


def shift_distance(x, y, H: int, period: int) -> float:
    """``min_k max |shift_k(x) - y| / max |y|``: how far two period-n orbits are, up to a time shift.

    Parameters
    ----------
    x, y : arrays
        Coefficient vectors of equal size (see :func:`time_shifts`).
    H, period : int

    Returns
    -------
    float
    """
    y = np.asarray(y, dtype=float)
    scale = max(float(np.max(np.abs(y))), np.finfo(float).tiny)
    return float(np.min(np.max(np.abs(time_shifts(x, H, period) - y), axis=1)) / scale)


def is_quasi_periodic(signal, dt: float, omega: float, options: LandingOptions = LandingOptions()) -> bool:
    """Is a sampled response that repeats after no m <= max_order periods quasi-periodic?

    Quasi-periodic (a torus, after a Neimark–Sacker point): ``options.line_fraction`` of the
    power of the Hann-windowed spectrum lies within one bin of its ``options.lines`` largest
    lines, and one of those lines is farther than two bins from every multiple of Omega / m,
    m <= ``options.max_order`` (an incommensurate frequency).  A broadband spectrum (chaos) or a
    spectrum of multiples of Omega / m only (a slow approach to a periodic orbit) is not.

    Parameters
    ----------
    signal : (N,) array
        One coordinate sampled at spacing ``dt``.
    dt : float
        Sample spacing (time of the equations).
    omega : float
        Forcing frequency.
    options : LandingOptions

    Returns
    -------
    bool
    """
    freq, spec = amplitude_spectrum(signal, dt, omega)
    power = spec ** 2
    total = float(np.sum(power))
    if total <= 0.0:
        return False
    interior = np.nonzero((spec[1:-1] > spec[:-2]) & (spec[1:-1] >= spec[2:]))[0] + 1
    top = interior[np.argsort(-spec[interior])[:options.lines]]
    near = np.zeros(spec.size, dtype=bool)
    for k in top:
        near[max(k - 1, 0):k + 2] = True
    if float(np.sum(power[near])) < options.line_fraction * total:
        return False
    bin_width = float(freq[1] - freq[0])
    strong = top[spec[top] >= np.sqrt(1.0 - options.line_fraction) * spec[top].max()]
    for f in freq[strong]:
        m = np.arange(1, options.max_order + 1)
        if np.min(np.abs(f * m - np.rint(f * m)) / m) > 2.0 * bin_width:
            return True
    return False


__all__ = ["landing_side", "time_shifts", "shift_distance", "is_quasi_periodic"]
