"""Jumps in the amplitude envelope of a frequency ramp.

Off the jumps the envelope follows the steady response (its slope in Omega does not
depend on the ramp rate); during a jump it relaxes at the rate of the free transient,
so its slope grows like 1 / rate.  A jump is therefore a run of windows where
``|d ln A / d Omega|`` is far above anywhere else (:func:`detect_jumps`).
"""
from __future__ import annotations

import numpy as np

from ..table import Table


def detect_jumps(omega, amplitude, *, slope: float = 20.0, contrast: float = 10.0, min_change: float = 0.3,
                 merge: int = 10, baseline: int = 20, resolution=None) -> Table:
    """Jumps of an amplitude envelope A(Omega) recorded along a ramp.

    The record is scanned in ramp order with g_i = |d ln A / d Omega| of
    window pair (i, i+1):

    1. An event starts at the first pair with ``g_i > max(slope, contrast * b_i)``,
       b_i the median of g over the preceding ``baseline`` pairs (the slope
       of the branch being followed: "far above its neighbours").
    2. It goes on while further pairs above that threshold follow within
       ``merge`` windows: after a jump the free transient beats with the
       forced response (or the response settles on a subharmonic orbit), and
       the one-window envelope oscillates.
    3. The response leaves its branch where, walking back from the first
       steep pair, the slope falls to the baseline (``omega_before``); the
       envelope after the event is taken one window past its last steep pair
       (``omega_after``).  The event is a jump when
       ``|ln(A_after / A_before)| >= min_change`` (a resonance passed too
       fast to be followed rises and falls back, and is dropped); its sign
       makes it a ``"drop"`` or a ``"rise"``.
    4. The jump itself is the first monotone stretch of ln A in that
       direction after the departure; its steepest pair gives ``omega``.

    Parameters
    ----------
    omega, amplitude : (w,) arrays
        Window frequencies (in ramp order) and amplitudes (> 0).
    slope, contrast, min_change : float
    merge : int
        Largest gap, in windows, inside one event (default 10).
    baseline : int
        Pairs in the running median of the slope (default 20).
    resolution : (w,) array, optional
        Omega change across each window (default: the spacing of ``omega``).

    Returns
    -------
    Table with ``omega``, ``resolution``, ``kind`` ("drop"/"rise"),
    ``omega_before``, ``omega_after``, ``amplitude_before``,
    ``amplitude_after``, ``slope`` (steepest |d ln A / d Omega| of the jump)
    and ``index`` (the window after the steepest pair).

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.timedomain.ramp_jumps import detect_jumps
    >>> omega = np.linspace(1.0, 2.0, 201)                 # an envelope that drops at Omega = 1.5
    >>> jumps = detect_jumps(omega, np.where(omega < 1.5025, 1.0 + 0.2 * omega, 0.1))
    >>> jumps.kind.tolist(), jumps.omega.round(6).tolist(), jumps.amplitude_after.tolist()
    (['drop'], [1.5025], [0.1])
    """
    omega = np.asarray(omega, dtype=float)
    A = np.asarray(amplitude, dtype=float)
    names = ("omega", "resolution", "kind", "omega_before", "omega_after", "amplitude_before",
             "amplitude_after", "slope", "index")
    rows = {k: [] for k in names}
    if omega.size >= 3:
        lnA = np.log(np.maximum(A, np.finfo(float).tiny))
        d = np.diff(lnA)
        g = np.abs(d / np.diff(omega))
        res = np.abs(np.diff(omega)) if resolution is None else np.asarray(resolution, dtype=float)
        for first, last, base in _events(g, slope, contrast, merge, baseline):
            b = first
            while b > 0 and g[b - 1] > base:
                b -= 1
            after = min(last + 1, A.size - 1)
            net = lnA[after] - lnA[b]
            if abs(net) < min_change:
                continue
            i0, i1 = _stretch(d, b, last, np.sign(net))
            i = i0 + int(np.argmax(g[i0:i1 + 1]))
            for k, v in (("omega", 0.5 * (omega[i] + omega[i + 1])), ("resolution", float(res[min(i, res.size - 1)])),
                         ("kind", "drop" if net < 0 else "rise"), ("omega_before", omega[b]),
                         ("omega_after", omega[after]), ("amplitude_before", A[b]),
                         ("amplitude_after", A[after]), ("slope", g[i]), ("index", i + 1)):
                rows[k].append(v)
    dtypes = {"kind": object, "index": int}
    return Table(**{k: np.array(v, dtype=dtypes.get(k, float)) for k, v in rows.items()})


def _stretch(d, b, last, sign):
    """First run of pairs i >= b with sign(d_i) == sign (d = diff ln A), as (first, last)."""
    i0 = b
    while i0 < last and np.sign(d[i0]) != sign:
        i0 += 1
    i1 = i0
    while i1 + 1 < d.size and np.sign(d[i1 + 1]) == sign:
        i1 += 1
    return i0, i1


def _events(g, slope, contrast, merge, baseline):
    """(first, last, baseline slope) of each group of steep pairs, scanning in ramp order."""
    events, i = [], 0
    while i < g.size:
        base = float(np.median(g[max(0, i - baseline):i])) if i else 0.0
        threshold = max(slope, contrast * base)
        if g[i] <= threshold:
            i += 1
            continue
        last, j = i, i + 1
        while j < g.size and j - last <= merge:
            if g[j] > threshold:
                last = j
            j += 1
        events.append((i, last, base))
        i = j
    return events
