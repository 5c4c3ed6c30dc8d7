"""Quantities of periodic signals given by their harmonics: time averages, peaks, grazing margins.

A signal is ``u(theta) = Re sum_k U_k e^{i k theta}`` (complex harmonics, k = 0..H) or
``u = S(theta) x`` (real coefficients, :mod:`hbcont.hb.basis`).  The time average of a
product is ``<u v> = Re(U_0 conj V_0) + 1/2 sum_{k>=1} Re(U_k conj V_k)`` (Parseval).
"""
from __future__ import annotations

import numpy as np


def time_average(U: np.ndarray, V: np.ndarray) -> float:
    """``<u v>`` over one period for complex harmonics U_k, V_k, k = 0..H (Parseval).

    ``<u v> = Re(U_0 conj V_0) + 1/2 sum_{k>=1} Re(U_k conj V_k)``.

    Parameters
    ----------
    U, V : (H+1,) complex arrays
        Harmonics with ``u = Re sum_k U_k e^{i k theta}``.

    Returns
    -------
    float
    """
    U = np.asarray(U)
    V = np.asarray(V)
    return float(np.real(U[0] * np.conj(V[0])) + 0.5 * np.real(np.sum(U[1:] * np.conj(V[1:]))))


def time_average_batch(U: np.ndarray, V: np.ndarray) -> np.ndarray:
    """:func:`time_average` for stacks of harmonics.

    Parameters
    ----------
    U, V : (..., H+1) complex arrays
        Broadcast against each other.

    Returns
    -------
    array of shape ``(...)``
    """
    return np.real(U[..., 0] * np.conj(V[..., 0])) + 0.5 * np.real(np.sum(U[..., 1:] * np.conj(V[..., 1:]), axis=-1))


def peak_value(delta: np.ndarray, samples_per_harmonic: int = 64, newton_steps: int = 4) -> float:
    """max_T |u(T)| of one signal from its complex harmonics (grid search refined by Newton).

    Parameters
    ----------
    delta : (H+1,) complex array
        Harmonics of u (``u = Re sum_k U_k e^{i k theta}``).
    samples_per_harmonic : int
        Grid points per harmonic of the search (default 64, ``HBOptions.peak_samples_per_harmonic``).
    newton_steps : int
        Newton steps on du/dtheta = 0 from the best grid point (default 4).

    Returns
    -------
    float
        |U_1| exactly for a zero-mean first-harmonic signal.

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.hb.signals import peak_value
    >>> round(peak_value(np.array([0.0, 1.0, 0.5j])), 12)      # cos t - 0.5 sin 2t
    1.299038105677
    """
    delta = np.asarray(delta, dtype=complex)
    H = delta.size - 1
    if H == 1 and delta[0] == 0:
        return float(abs(delta[1]))
    n = samples_per_harmonic * (H + 1)
    t = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    k = np.arange(H + 1)
    E = np.exp(1j * np.outer(t, k))
    u = (E @ delta).real
    j = int(np.argmax(np.abs(u)))
    s = t[j]
    for _ in range(newton_steps):  # Newton on du/dt = 0
        e = np.exp(1j * k * s)
        d1 = np.real(np.sum(1j * k * delta * e))
        d2 = np.real(np.sum(-(k ** 2) * delta * e))
        if d2 == 0:
            break
        s -= d1 / d2
    val = abs(float(np.real(np.sum(delta * np.exp(1j * k * s)))))
    return max(val, float(abs(u[j])))


def peak_values(delta: np.ndarray, samples_per_harmonic: int = 64, newton_steps: int = 4) -> np.ndarray:
    """max_T |u(T)| for many signals given by complex harmonics (vectorised :func:`peak_value`).

    Parameters
    ----------
    delta : (npts, H+1) complex array
        One signal per row.
    samples_per_harmonic : int
        Grid points per harmonic of the search (default 64).
    newton_steps : int
        Newton steps on du/dtheta = 0 (default 4).

    Returns
    -------
    (npts,) array
    """
    delta = np.asarray(delta, dtype=complex)
    npts, h1 = delta.shape
    if h1 == 2 and np.all(delta[:, 0] == 0):
        return np.abs(delta[:, 1])
    k = np.arange(h1)
    t = np.linspace(0.0, 2 * np.pi, samples_per_harmonic * h1, endpoint=False)
    u = np.real(np.exp(1j * np.outer(t, k)) @ delta.T)                   # (nt, npts)
    j = np.argmax(np.abs(u), axis=0)
    s = t[j]
    best = np.abs(u[j, np.arange(npts)])
    for _ in range(newton_steps):  # Newton on du/dt = 0, all points at once
        e = np.exp(1j * np.outer(s, k))                                  # (npts, H+1)
        d1 = np.real(np.sum(1j * k * delta * e, axis=1))
        d2 = np.real(np.sum(-(k ** 2) * delta * e, axis=1))
        s = s - np.where(d2 != 0, d1 / np.where(d2 != 0, d2, 1.0), 0.0)
    val = np.abs(np.real(np.sum(delta * np.exp(1j * np.outer(s, k)), axis=1)))
    return np.maximum(val, best)


def grazing_margin(basis: HarmonicBasis, x, samples: int = 8192) -> float:
    """Smallest |local extremum| of u(theta) = S(theta) x relative to max |u| (inf without extrema).

    Near zero the orbit grazes u = 0: a zero pair is about to be born or to
    vanish.  For a power law with exponent e < 1 the residual is not
    differentiable there (the Jacobian diverges like log(1/margin)), which is
    where Newton-based continuation can stall.  A diagnostic (fine sampling), not a hot-path routine.

    Parameters
    ----------
    basis : HarmonicBasis
        The basis of x (its H).
    x : (2H+1,) array
        Real coefficients of u.
    samples : int
        Samples per period (default 8192, ``HBOptions.grazing_samples``).

    Returns
    -------
    float
        In [0, 1]; inf when u has no extremum or vanishes identically.
    """
    th = 2.0 * np.pi * np.arange(samples) / samples
    u = basis.synthesis(th) @ np.asarray(x, dtype=float)
    top = float(np.max(np.abs(u)))
    if top == 0.0:
        return np.inf
    du = np.roll(u, -1) - u
    ext = np.flatnonzero(np.sign(du) != np.sign(np.roll(du, 1)))
    return float(np.min(np.abs(u[ext])) / top) if ext.size else np.inf
