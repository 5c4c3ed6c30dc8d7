"""Sampled periodic signals: power-law helpers, Fourier coefficients and peaks of equidistant samples."""
from __future__ import annotations

import numpy as np

from ..hb.basis import HarmonicBasis

#: the vertex of the parabola through three equidistant samples lies (y2 - y0)^2 / (8 curvature) above the middle one
PARABOLA_VERTEX = 0.125


def power(v, e):
    """``sign(v) |v|^e``, with the linear case kept exact.

    Parameters
    ----------
    v : array_like
        Samples of the argument.
    e : float
        The exponent, > 0.

    Returns
    -------
    array, the shape of ``v``
    """
    if e == 1.0:
        return v
    return np.sign(v) * np.abs(v) ** e


def power_slope(v, e):
    """``d/dv sign(v)|v|^e = e |v|^(e-1)`` (finite for e >= 1).

    Parameters
    ----------
    v : array_like
        Samples of the argument.
    e : float
        The exponent.

    Returns
    -------
    array, the shape of ``v``
        Infinite at v = 0 for e < 1; ones for e = 1.
    """
    if e == 1.0:
        return np.ones_like(v)
    return e * np.abs(v) ** (e - 1.0)


def odd_integer(e) -> bool:
    """u|u|^(e-1) is the polynomial u^e (smooth) exactly for odd integers e.

    Parameters
    ----------
    e : float
        An exponent.

    Returns
    -------
    bool
    """
    return float(e).is_integer() and int(e) % 2 == 1


def time_mean(u) -> float:
    """Mean over equidistant samples of one period (the periodic trapezoidal rule).

    Parameters
    ----------
    u : array_like
        Samples of one period (without the repeated end point).

    Returns
    -------
    float
    """
    return float(np.mean(u))


def fourier_coefficients(u, harmonics: int) -> np.ndarray:
    """Real Fourier coefficients of equidistant samples of one period.

    Parameters
    ----------
    u : (N,) or (m, N) array
        Samples ``u(theta_j)``, ``theta_j = theta_0 + 2 pi j / N``.
    harmonics : int
        H, with 2H + 1 <= N.

    Returns
    -------
    (2H+1,) or (m, 2H+1) array ``[a0, a1, b1, ..., aH, bH]`` relative to theta_0
    (hbcont ordering, :mod:`hbcont.hb.basis`), by ``numpy.fft.rfft``.
    """
    u = np.asarray(u, dtype=float)
    N = u.shape[-1]
    c = np.fft.rfft(u, axis=-1)[..., :harmonics + 1] / N
    c[..., 1:] *= 2.0
    return np.moveaxis(HarmonicBasis.from_complex(np.moveaxis(c, -1, 0)), 0, -1)


def periodic_peak(u) -> float:
    """max |u| of periodic equidistant samples, refined by a parabola through the top three.

    Parameters
    ----------
    u : (N,) array_like
        Samples of one period.

    Returns
    -------
    float

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.timedomain.signals import periodic_peak
    >>> theta = 2 * np.pi * np.arange(16) / 16
    >>> round(periodic_peak(np.cos(theta + 0.1)), 4)      # the largest sample alone gives 0.995
    0.9998
    """
    a = np.abs(np.asarray(u, dtype=float))
    j = int(np.argmax(a))
    y0, y1, y2 = a[j - 1], a[j], a[(j + 1) % a.size]
    curv = y0 - 2.0 * y1 + y2
    if curv >= 0.0:
        return float(y1)
    return float(y1 - PARABOLA_VERTEX * (y2 - y0) ** 2 / curv)
