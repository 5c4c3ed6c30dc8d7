"""What a time-domain run settles on: back on the orbit, period-m, or neither; growth rate; spectrum peaks.

A run started next to a periodic orbit (state ``orbit`` at phase 0) and sampled once per
forcing period gives the period-end states ``ends[k]`` (k = 0 the start): a stroboscopic
Poincaré section.  From them

* :func:`classify_attractor` says what the last states have settled on: the analysed
  orbit (an instability refuted), a still-growing perturbation, a period-m orbit (the
  states repeat every m periods) or the approach to one, or neither (a closed curve in
  the section is a torus: quasi-periodic motion);
* :func:`growth_rate` estimates the largest multiplier's modulus from the linear phase of
  the growth of the distance to the orbit;
* :func:`amplitude_spectrum` and :func:`spectrum_peaks` give the spectrum of a sampled
  signal in units of the forcing frequency and its largest local maxima.

Distances are max-norms relative to ``scale`` (by default the orbit's largest component).
Pure numpy on arrays: nothing here integrates, plots, prints or writes.
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..options import AttractorOptions


def _states(ends, orbit, scale):
    ends = np.atleast_2d(np.asarray(ends, dtype=float))
    orbit = np.asarray(orbit, dtype=float)
    if ends.shape[1] != orbit.size:
        raise InputError("ends", ends.shape, f"use period-end states of the orbit's size {orbit.size}")
    scale = float(np.max(np.abs(orbit))) if scale is None else float(scale)
    if not scale > 0.0:
        raise InputError("scale", scale, "use a positive scale (the orbit's size)")
    return ends, orbit, scale


def orbit_distance(ends, orbit, scale: float | None = None) -> np.ndarray:
    """``max_j |ends[k, j] - orbit[j]| / scale`` for every period-end state k.

    Parameters
    ----------
    ends : (K, n) array
        Period-end states.
    orbit : (n,) array
        The analysed orbit's state at the same phase.
    scale : float, optional
        Default ``max |orbit|``.

    Returns
    -------
    (K,) array

    Raises
    ------
    InputError
        When the states' size differs from the orbit's, or the scale is not positive.
    """
    ends, orbit, scale = _states(ends, orbit, scale)
    return np.max(np.abs(ends - orbit), axis=1) / scale


def classify_attractor(ends, orbit, scale: float | None = None, last: int = 100,
                       options: AttractorOptions = AttractorOptions()) -> dict:
    """What the period-end states settle on, judged from the last ``last`` of them (and the ``last`` before).

    In this order:

    * the last states within ``options.orbit_tol`` of the orbit: back on it (``order`` 1);
    * within ``options.saturation``: the perturbation grows but has not saturated (``order`` 0);
    * the last states repeating every m periods (m = 1 .. ``options.max_order``) to
      ``options.periodic_tol``: period-m; or "approaching period-m" when the mismatch is below
      ``options.approach_tol`` and at most ``options.approach_ratio`` times that of the
      ``last`` states before (``order`` m);
    * otherwise neither: quasi-periodic or chaotic (``order`` 0, with the section's ``spread``).

    Parameters
    ----------
    ends : (K, n) array
        Period-end states, ``ends[0]`` the start.
    orbit : (n,) array
        The analysed orbit's state at the same phase.
    scale : float, optional
        Distances are relative to it (default ``max |orbit|``).
    last : int
        How many of the last states are judged (at least 2).
    options : AttractorOptions

    Returns
    -------
    dict
        ``attractor`` (a sentence), ``order``, ``distance_to_orbit`` (largest relative distance of
        the last states to the orbit), ``left`` (whether any state went farther than
        ``orbit_tol``), and ``mismatch`` (period-m), ``mismatch_before`` (approaching) or
        ``spread`` (neither).

    Raises
    ------
    InputError
        As :func:`orbit_distance`, and when ``last`` is below 2.

    Examples
    --------
    >>> import numpy as np
    >>> ends = np.array([[1.0, 0.0], [0.0, 1.0]] * 100)     # a period-2 orbit, far from (1, 1)
    >>> classify_attractor(ends, np.array([1.0, 1.0]))["attractor"]
    'period-2'
    """
    ends, orbit, scale = _states(ends, orbit, scale)
    if int(last) < 2:
        raise InputError("last", last, "use at least 2 period-end states")
    tail, prev = ends[-last:], ends[-2 * last:-last]
    d_orbit = float(np.max(np.abs(tail - orbit)) / scale)
    out = {"distance_to_orbit": d_orbit, "left": bool(np.max(np.abs(ends - orbit)) / scale > options.orbit_tol)}
    if d_orbit < options.orbit_tol:
        return dict(out, attractor="period-1 (the analysed orbit)", order=1)
    if d_orbit < options.saturation:
        return dict(out, attractor=f"growing, not saturated after {len(ends) - 1} periods", order=0)
    for m in range(1, min(options.max_order, len(tail) - 1) + 1):
        d_now = float(np.max(np.abs(tail[m:] - tail[:-m])) / scale)
        d_before = float(np.max(np.abs(prev[m:] - prev[:-m])) / scale) if len(prev) > m else float("inf")
        name = f"period-{m}" + (" (another period-1 orbit)" if m == 1 else "")
        if d_now < options.periodic_tol:
            return dict(out, attractor=name, order=m, mismatch=d_now)
        if d_now < options.approach_tol and d_now <= options.approach_ratio * d_before:
            return dict(out, attractor=f"approaching {name}", order=m, mismatch=d_now, mismatch_before=d_before)
    spread = float(np.max(np.ptp(tail, axis=0)) / scale)
    return dict(out, attractor=f"not periodic up to period {options.max_order} (quasi-periodic or chaotic)",
                order=0, spread=spread)


def growth_rate(ends, orbit, scale: float | None = None, options: AttractorOptions = AttractorOptions()) -> float:
    """Growth per period of the distance to the orbit: ``exp(slope)`` of a least-squares fit of its log.

    The fit runs over the linear phase of the growth: from period ``min(options.growth_skip,
    end // 3)`` (after the decay of the stable components) to ``end``, the first period at which
    the distance reaches ``options.growth_cap`` (saturation; all periods if it never does).
    For a perturbation along the unstable direction this estimates the largest |multiplier|.

    Parameters
    ----------
    ends : (K, n) array
        Period-end states, ``ends[0]`` the start.
    orbit : (n,) array
    scale : float, optional
        Default ``max |orbit|``.
    options : AttractorOptions

    Returns
    -------
    float
        nan when the linear phase holds fewer than ``options.growth_min`` periods.

    Raises
    ------
    InputError
        As :func:`orbit_distance`.
    """
    dist = orbit_distance(ends, orbit, scale)
    cap = options.growth_cap
    end = int(np.argmax(dist >= cap)) if np.any(dist >= cap) else dist.size
    start = min(options.growth_skip, end // 3)
    if end - start < options.growth_min:
        return float("nan")
    k = np.arange(start, end)
    return float(np.exp(np.polyfit(k, np.log(dist[start:end]), 1)[0]))


def amplitude_spectrum(samples, dt: float, omega: float) -> tuple:
    """Hann-windowed amplitude spectrum of a uniformly sampled signal (its mean removed).

    Parameters
    ----------
    samples : (N,) array
        The signal at times ``t0 + j dt``.
    dt : float
        Sample spacing (in the time of the equations, T).
    omega : float
        Forcing frequency; the frequencies are returned in units of it.

    Returns
    -------
    freq, spectrum : (N // 2 + 1,) arrays
        ``freq`` in units of omega (1 = the forcing frequency), ``spectrum`` =
        ``|rfft((u - mean u) hann)| / N``.

    Raises
    ------
    InputError
        When ``samples`` is not 1-D or has fewer than 2 samples.
    """
    u = np.asarray(samples, dtype=float)
    if u.ndim != 1 or u.size < 2:
        raise InputError("samples", u.shape, "use a 1-D signal of at least 2 samples")
    spec = np.abs(np.fft.rfft((u - np.mean(u)) * np.hanning(u.size))) / u.size
    freq = np.fft.rfftfreq(u.size, d=dt) * 2.0 * np.pi / omega
    return freq, spec


def spectrum_peaks(freq, spec, count: int = 6) -> list:
    """The ``count`` largest local maxima of a spectrum as ``(frequency, amplitude)``, by frequency.

    A local maximum is an interior sample above its left neighbour and not below its right one.

    Parameters
    ----------
    freq : (N,) array
        Frequencies of the samples (from :func:`amplitude_spectrum`: in units of the forcing frequency).
    spec : (N,) array
        The spectrum at ``freq``.
    count : int
        How many maxima are kept at most: the largest (default 6).

    Returns
    -------
    list of (float, float)
        ``(frequency, amplitude)`` of each kept maximum, in sample order (increasing frequency for a
        spectrum of :func:`amplitude_spectrum`); fewer when the spectrum has fewer local maxima.
    """
    freq = np.asarray(freq, dtype=float)
    spec = np.asarray(spec, dtype=float)
    i = np.nonzero((spec[1:-1] > spec[:-2]) & (spec[1:-1] >= spec[2:]))[0] + 1
    top = i[np.argsort(-spec[i])[:count]]
    return [(float(freq[k]), float(spec[k])) for k in sorted(top)]


__all__ = ["orbit_distance", "classify_attractor", "growth_rate", "amplitude_spectrum", "spectrum_peaks"]
