"""Products of periodic signals and their maxima over one period: the per-point peaks of a branch.

A signal is given by its complex harmonics, ``u(theta) = Re sum_k U_k e^{i k theta}``, k = 0..K,
theta = (Omega / n) T the phase of the orbit's base frequency.  The instantaneous powers of the
paper's section 6 are products of two such signals (a force times a velocity): with K = H each,
the product has 2H harmonics, which :func:`product` computes exactly (sampled at 4 (H + 1)
points, multiplied and transformed back).  Maxima over the period are found on a grid and
refined by Newton on du/dtheta = 0 (:func:`signal_max`), vectorised over points.

The ship's peaks (:func:`ship_peaks`, stored with every branch, ``docs/hdf5.md``), from the
harmonics Delta_k of Delta and F_k of the isolator force (the harmonic-balance force f_c):

* ``z'' = -f_c`` (eq. 10c) gives the equipment velocity z'_k = i F_k / w_k, w_k = k Omega / n;
* ``P_e = f_c z'`` (eq. 50), ``P_a = f_c Delta'`` (eq. 54), ``e_k = z'^2 / 2`` (eq. 53a);
* ``P_e_peak = max |P_e|``, ``P_a_peak = max P_a``, ``e_k_peak = max e_k``,
  ``force_peak = max |f_c|`` over the orbit's period.
"""
from __future__ import annotations

import numpy as np

from ..options import OrbitOptions

_DEFAULT = OrbitOptions()


def samples(U: np.ndarray, N: int) -> np.ndarray:
    """u at the N phases theta_j = 2 pi j / N from complex harmonics (last axis k = 0..K, K < N / 2).

    Parameters
    ----------
    U : (..., K+1) complex array
        Harmonics with ``u = Re sum_k U_k e^{i k theta}``.
    N : int
        Number of samples, > 2K.

    Returns
    -------
    (..., N) array
    """
    U = np.asarray(U, dtype=complex)
    X = np.zeros(U.shape[:-1] + (N // 2 + 1,), dtype=complex)
    K = U.shape[-1] - 1
    X[..., 0] = N * U[..., 0].real
    X[..., 1:K + 1] = 0.5 * N * U[..., 1:]
    return np.fft.irfft(X, N, axis=-1)


def harmonics(u: np.ndarray, K: int) -> np.ndarray:
    """Complex harmonics k = 0..K of equidistant samples over one period (inverse of :func:`samples`).

    Parameters
    ----------
    u : (..., N) array
        Samples at theta_j = 2 pi j / N.
    K : int
        Highest harmonic returned, < N / 2.

    Returns
    -------
    (..., K+1) complex array
        Exact for a signal of at most K harmonics; aliased otherwise.
    """
    u = np.asarray(u, dtype=float)
    N = u.shape[-1]
    R = np.fft.rfft(u, axis=-1)[..., :K + 1] / N
    R[..., 1:] *= 2.0
    return R


def product(U: np.ndarray, V: np.ndarray) -> np.ndarray:
    """Complex harmonics of the product u v of two signals (exact: 2K harmonics from two of K).

    Parameters
    ----------
    U, V : (..., K+1) complex arrays
        Harmonics of u and v (broadcast against each other).

    Returns
    -------
    (..., 2K+1) complex array
    """
    K = max(np.shape(U)[-1], np.shape(V)[-1]) - 1
    N = 4 * (K + 1)
    return harmonics(samples(U, N) * samples(V, N), 2 * K)


def signal_max(U: np.ndarray, options: OrbitOptions = _DEFAULT) -> np.ndarray:
    """max over one period of u (signed), per row: grid search refined by Newton on du/dtheta = 0.

    Parameters
    ----------
    U : (npts, K+1) or (K+1,) complex array
        Harmonics of one signal per row.
    options : OrbitOptions
        ``peak_samples_per_harmonic`` and ``peak_newton_steps``.

    Returns
    -------
    (npts,) array, or a float for one signal
    """
    U = np.asarray(U, dtype=complex)
    one = U.ndim == 1
    U = np.atleast_2d(U)
    npts, h1 = U.shape
    k = np.arange(h1)
    t = 2.0 * np.pi * np.arange(options.peak_samples_per_harmonic * h1) / (options.peak_samples_per_harmonic * h1)
    u = np.real(np.exp(1j * np.outer(t, k)) @ U.T)                      # (nt, npts)
    j = np.argmax(u, axis=0)
    best = u[j, np.arange(npts)]
    s = t[j]
    for _ in range(options.peak_newton_steps):
        e = np.exp(1j * np.outer(s, k))
        d1 = np.real(np.sum(1j * k * U * e, axis=1))
        d2 = np.real(np.sum(-(k ** 2) * U * e, axis=1))
        s = s - np.where(d2 < 0, d1 / np.where(d2 < 0, d2, -1.0), 0.0)      # only towards a maximum
    val = np.real(np.sum(U * np.exp(1j * np.outer(s, k)), axis=1))
    out = np.maximum(val, best)
    return float(out[0]) if one else out


def abs_max(U: np.ndarray, options: OrbitOptions = _DEFAULT) -> np.ndarray:
    """max over one period of |u|, per row (:func:`signal_max` of u and of -u).

    Parameters
    ----------
    U : (npts, K+1) or (K+1,) complex array
    options : OrbitOptions

    Returns
    -------
    (npts,) array, or a float for one signal
    """
    U = np.asarray(U, dtype=complex)
    return np.maximum(signal_max(U, options), signal_max(-U, options))


def equipment_velocity(Omega, force: np.ndarray, period: int = 1) -> np.ndarray:
    """Harmonics of z' from z'' = -f_c (eq. 10c): ``z'_k = i F_k / w_k``, ``w_k = k Omega / n``; 0 at k = 0.

    Parameters
    ----------
    Omega : float or (npts,) array
        Nondimensional encounter frequency.
    force : (..., H+1) complex array
        Harmonics of the isolator force (one row per point).
    period : int
        n of period-n orbits.

    Returns
    -------
    complex array, the shape of ``force``
    """
    force = np.asarray(force, dtype=complex)
    w = np.asarray(Omega, dtype=float)[..., None] * np.arange(force.shape[-1]) / period
    out = np.zeros_like(force)
    out[..., 1:] = 1j * force[..., 1:] / w[..., 1:]
    return out


def ship_peaks(Omega, delta: np.ndarray, force: np.ndarray, period: int = 1,
               options: OrbitOptions = _DEFAULT) -> dict:
    """The ship's per-point peaks over the orbit's period (module docstring).

    Parameters
    ----------
    Omega : (npts,) array
        Nondimensional encounter frequencies.
    delta, force : (npts, H+1) complex arrays
        Harmonics of Delta and of the isolator force f_c (base frequency Omega / n).
    period : int
        n of period-n orbits.
    options : OrbitOptions

    Returns
    -------
    dict of (npts,) arrays
        ``P_e_peak`` (max |P_e|), ``P_a_peak`` (max P_a), ``e_k_peak`` (max e_k), ``force_peak``
        (max |f_c|); nondimensional like the branch (power M a^2 Omega0^3, energy per unit mass
        a^2 Omega0^2, force M a Omega0^2).
    """
    W = np.asarray(Omega, dtype=float)
    delta = np.asarray(delta, dtype=complex)
    force = np.asarray(force, dtype=complex)
    zdot = equipment_velocity(W, force, period)
    ddelta = 1j * W[:, None] * np.arange(delta.shape[1]) / period * delta
    return {"P_e_peak": abs_max(product(force, zdot), options),
            "P_a_peak": signal_max(product(force, ddelta), options),
            "e_k_peak": signal_max(0.5 * product(zdot, zdot), options),
            "force_peak": abs_max(force, options)}


def mdof_peaks(Omega, U: np.ndarray, F: np.ndarray, period: int = 1, options: OrbitOptions = _DEFAULT) -> dict:
    """Per-point peaks of an MDOF model: the nonlinear elements' total power and the first element's force.

    Parameters
    ----------
    Omega : (npts,) array
        Forcing frequencies.
    U, F : (npts, m, H+1) complex arrays
        Harmonics of the element coordinates and of the summed forces along them.
    period : int
        n of period-n orbits.
    options : OrbitOptions

    Returns
    -------
    dict of (npts,) arrays
        ``P_a_peak``: max over the period of sum_j F_j u_j' (power absorbed by the nonlinear
        elements); ``force_peak``: max |F_0| (the first element coordinate's force).
    """
    W = np.asarray(Omega, dtype=float)
    U = np.asarray(U, dtype=complex)
    F = np.asarray(F, dtype=complex)
    V = 1j * (W[:, None] * np.arange(U.shape[-1]) / period)[:, None, :] * U
    return {"P_a_peak": signal_max(np.sum(product(F, V), axis=1), options),
            "force_peak": abs_max(F[:, 0, :], options)}
