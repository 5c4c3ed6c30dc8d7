"""Picking one copy of every Floquet exponent from the Hill spectrum.

If (lambda, S_j) is an eigenpair of the Hill matrix, so is (lambda - i k Omega, S_{j-k}): the
spectrum holds each exponent with copies shifted by multiples of i Omega.  :func:`_pick_distinct`
takes n of them in order of a score (smallest |Im lambda|, or best-centred eigenvector), skipping
a candidate that is a shifted copy of one already picked (exponent shifted by i k Omega *and*
eigenvector shifted by k harmonics: :func:`_is_copy`).  See :mod:`hbcont.stability.hill`.
"""
from __future__ import annotations

import numpy as np



SAME_TOL = 1e-3      # relative tolerance for "exponents differ by i k Omega"


#: weight of the spread that breaks ties between equally centred eigenvectors (sorting="symmetry")
SPREAD_WEIGHT = 1e-3


OVERLAP_MIN = 0.9    # eigenvector overlap above which a shifted pair is a copy


def _centring(V, n, H):
    """|harmonic centroid| of each eigenvector's energy, ties broken by its spread."""
    energy = np.sum(np.abs(V.reshape(2 * H + 1, n, -1)) ** 2, axis=1)
    total = np.sum(energy, axis=0)
    j = np.arange(-H, H + 1)
    return np.abs(j @ energy) / total + SPREAD_WEIGHT * (np.abs(j) @ energy) / total


def _has_shifted_pair(lam, Omega, tol=SAME_TOL):
    """True when two picked exponents differ by a nonzero multiple of i Omega (possible copies).

    The shift of a pair is rounded from the *difference* of their imaginary parts: a real
    negative multiplier has the exponents sigma +- i Omega / 2, one shift apart, which rounding
    each to its own nearest multiple would call unshifted.  Truncated copies differ by the
    truncation error, so the tolerance is loose (``SAME_TOL``); a hit triggers the eigenvector
    test of :func:`_is_copy`.
    """
    return bool(_shifted_pairs(np.asarray(lam)[None, :], np.array([Omega], dtype=float), tol)[0])


def _is_copy(lam, Vb, i, p, Omega):
    """Is eigenpair i the eigenpair p shifted by k harmonics, (lam_p - i k Omega, S_{j-k})?"""
    k = int(np.rint((lam[p].imag - lam[i].imag) / Omega))
    if abs(lam[i] + 1j * k * Omega - lam[p]) > SAME_TOL * (abs(lam[p]) + Omega):
        return False
    nb = Vb.shape[0]
    if abs(k) >= nb:
        return False
    a = Vb[max(0, -k):nb - max(0, k), :, p]       # blocks j - k of the picked vector ...
    b = Vb[max(0, k):nb - max(0, -k), :, i]       # ... against blocks j of the candidate
    na, nbn = np.linalg.norm(a), np.linalg.norm(b)
    if na == 0 or nbn == 0:
        return False
    return abs(np.vdot(a.ravel(), b.ravel())) / (na * nbn) > OVERLAP_MIN


def _pick_distinct(lam, V, n, H, Omega, score):
    """n eigenvalues in order of ``score``, skipping shifted copies of those picked.

    Genuinely repeated exponents (such as the hull's equal heave and pitch
    frequencies) have different eigenvectors and are kept.  The eigenvalue
    half of the copy test (:func:`_is_copy`) is evaluated for all pairs at
    once; the eigenvector overlap only for the pairs that pass it.
    """
    Vb = V.reshape(2 * H + 1, n, -1)
    k = np.rint((lam.imag[None, :] - lam.imag[:, None]) / Omega)          # [i, p]
    close = np.abs(lam[:, None] + 1j * k * Omega - lam[None, :]) <= SAME_TOL * (np.abs(lam)[None, :] + Omega)
    order = np.argsort(score, kind="stable")
    picked = []
    for i in order:
        if len(picked) == n:
            break
        hits = [p for p in picked if close[i, p]]
        if not any(_is_copy(lam, Vb, i, p, Omega) for p in hits):
            picked.append(i)
    if len(picked) < n:  # (nearly) defective spectra: fill up in score order
        rest = [i for i in order if i not in picked]
        picked.extend(rest[:n - len(picked)])
    return np.array(picked, dtype=int)


def _shifted_pairs(lam, Omega, tol=SAME_TOL):
    """:func:`_has_shifted_pair` for each row of a (P, n) stack of picked exponents."""
    Om = np.asarray(Omega, dtype=float)[:, None, None]
    k = np.rint((lam.imag[:, :, None] - lam.imag[:, None, :]) / Om)       # shift from exponent j to i
    d = np.abs(lam[:, :, None] - 1j * Om * k - lam[:, None, :])
    d[k == 0] = np.inf  # equal shifts: repeated exponents (e.g. heave and pitch), not copies
    size = np.abs(lam)
    return np.any(d <= tol * (np.maximum(size[:, :, None], size[:, None, :]) + Om), axis=(1, 2))


def multipliers_of(ex, Omega):
    """Floquet multipliers ``mu = exp(lambda T)`` of one pick of exponents, real where they must be.

    The multipliers of a real system are real or come in conjugate pairs.  A picked exponent
    whose conjugate is (up to a shift by i k Omega) nearest to *itself* rather than to another
    pick has no partner: its multiplier is real, ``Im lambda`` a multiple of Omega / 2 (0 for a
    positive multiplier, Omega / 2 for a negative one, the period-doubling case).  Hill's
    truncated spectrum leaves such an exponent a truncation error off the line, which would give
    the multiplier an imaginary part of that relative size; the multiplier is taken real here.

    Parameters
    ----------
    ex : (n,) complex array
        The picked exponents lambda [1 / time unit].
    Omega : float
        The orbit's fundamental frequency (T = 2 pi / Omega).

    Returns
    -------
    (n,) complex array
        The multipliers, in the order of ``ex``.

    Examples
    --------
    >>> import numpy as np
    >>> mu = multipliers_of(np.array([-0.1 + 0.5j + 1e-9j, -0.3 + 0.5j]), 1.0)   # two negative multipliers
    >>> bool(np.all(mu.imag == 0.0)), np.round(mu.real, 6)
    (True, array([-0.533488, -0.151836]))
    """
    ex = np.asarray(ex, dtype=complex)
    T = 2.0 * np.pi / Omega
    mu = np.exp(ex * T)
    if ex.size == 0:
        return mu
    conj = ex.conj()
    k = np.rint((conj[:, None].imag - ex[None, :].imag) / Omega)
    d = np.abs(conj[:, None] - 1j * k * Omega - ex[None, :])          # [i, j]: conj(lambda_i) to the class of j
    alone = np.argmin(d, axis=1) == np.arange(ex.size)
    half = np.rint(2.0 * ex.imag / Omega)
    sign = np.where(half % 2 == 0, 1.0, -1.0)
    mu[alone] = sign[alone] * np.exp(ex.real[alone] * T)
    return mu
