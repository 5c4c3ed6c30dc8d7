"""Hill's method: Floquet exponents from the harmonic-balance structure.

A perturbation ``s(t) = e^{lambda t} sum_{|j| <= H} S_j e^{i j Omega t}`` of the
variational equations ``s' = A(t) s`` (:class:`PeriodicLinearSystem`) gives
the Hill eigenproblem

    lambda S_j = sum_l A_{j-l} S_l - i j Omega S_j,     |j|, |l| <= H,

of size n (2H+1).  If (lambda, S_j) is an eigenpair, so is
(lambda - i k Omega, S_{j-k}): the spectrum holds each Floquet exponent of the
truncated problem with copies shifted by multiples of i Omega (plus spurious
eigenvalues of the truncation).  n exponents are picked, one copy per
exponent: in order of smallest |Im lambda| ("imaginary", the default), or of
eigenvectors centred on the central harmonic ("symmetry": smallest |energy-
weighted harmonic centroid|, ties broken by the spread); a candidate that is a
shifted copy of one already picked (exponent shifted by i k Omega, eigenvector
shifted by k harmonics) is skipped.  Without that test the plain
smallest-|Im| rule picks two copies of one exponent whenever a natural
frequency exceeds H Omega (the hull modes at low Omega).  At H = 1 with an odd
nonlinearity the central block decouples from the +-1 blocks and its
eigenvectors look perfectly centred though they are the worse-truncated
family, so "symmetry" is wrong there; hence the default.

The Floquet multipliers are ``mu = exp(lambda 2 pi / Omega)``.
References: Hill (1886); Lazarus & Thomas (2010), Comptes Rendus Mecanique 338;
Peletan et al. (2013), Nonlinear Dynamics 71.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..hb.variational import PeriodicLinearSystem
from .hill_sorting import _centring, _has_shifted_pair, _pick_distinct, _shifted_pairs, multipliers_of

#: odd harmonics below this fraction of the largest coefficient count as zero (half-wave symmetry)
SYMMETRY_TOL = 1e-12
TINY = np.finfo(float).tiny


@lru_cache(maxsize=64)
def _toeplitz_index(H: int):
    j = np.arange(-H, H + 1)
    d = j[:, None] - j[None, :]
    return np.abs(d), d < 0


def _toeplitz(h: np.ndarray, H: int) -> np.ndarray:
    idx, neg = _toeplitz_index(H)
    T = h[idx]
    return np.where(neg, np.conj(T), T)


def hill_matrix(psys: PeriodicLinearSystem, H: int) -> np.ndarray:
    """The complex Hill matrix of size n (2H+1), blocks ordered j = -H..H.

    ``lambda S_j = sum_l A_{j-l} S_l - i j Omega S_j`` (module docstring).

    Parameters
    ----------
    psys : PeriodicLinearSystem
        The variational system ``s' = A(t) s`` (:mod:`hbcont.hb.variational`).
    H : int
        Harmonics of the truncation; ``psys.h`` must hold coefficients up to 2H.

    Returns
    -------
    (n (2H+1), n (2H+1)) complex array

    Raises
    ------
    ValueError
        When ``psys`` has fewer than 2H+1 coefficients.
    """
    if psys.h.shape[1] < 2 * H + 1:
        raise ValueError(f"harmonics: {H} needs coefficients up to {2 * H}; the system has {psys.h.shape[1] - 1}")
    n = psys.n
    nb = 2 * H + 1
    M = np.zeros((nb, n, nb, n), dtype=complex)
    blocks = np.arange(nb)
    M[blocks, :, blocks, :] = psys.A0
    for B, R, h in zip(psys.B, psys.R, psys.h):
        T = _toeplitz(h, H)
        cols = np.flatnonzero(R)
        if cols.size == 1:  # the usual case: the term reads one state variable
            M[:, :, :, cols[0]] += (T[:, None, :] * (B * R[cols[0]])[None, :, None])
        else:
            M += T[:, None, :, None] * np.outer(B, R)[None, :, None, :]
    M = M.reshape(nb * n, nb * n)
    M.flat[::nb * n + 1] -= np.repeat(1j * np.arange(-H, H + 1) * psys.Omega, n)
    return M


@lru_cache(maxsize=64)
def _real_basis(H: int):
    """Q: real coefficients [a0, a1, b1, ...] -> two-sided complex u_j (j = -H..H), its inverse, and d/dtheta."""
    nb = 2 * H + 1
    Q = np.zeros((nb, nb), dtype=complex)
    Q[H, 0] = 1.0
    for k in range(1, H + 1):
        Q[H + k, 2 * k - 1] = 0.5
        Q[H + k, 2 * k] = -0.5j
        Q[H - k, 2 * k - 1] = 0.5
        Q[H - k, 2 * k] = 0.5j
    D = np.zeros((nb, nb))
    k = np.arange(1, H + 1)
    D[2 * k - 1, 2 * k] = k
    D[2 * k, 2 * k - 1] = -k
    return Q, np.linalg.inv(Q), D


def hill_matrix_real(psys: PeriodicLinearSystem, H: int) -> np.ndarray:
    """The Hill matrix in real Fourier coefficients (same spectrum as :func:`hill_matrix`).

    Perturbations ``e^{lambda t} p(t)`` with p in real coefficients give
    ``lambda P = (I x A0 + sum_j T(h_j) x B_j R_j^T - Omega D x I) P`` where
    T(h) is the real matrix of "multiply by h(theta) and project" and D the
    derivative; real arithmetic makes the eigen-solve about four times cheaper.

    Parameters
    ----------
    psys : PeriodicLinearSystem
        The variational system ``s' = A(t) s`` (:mod:`hbcont.hb.variational`).
    H : int
        Harmonics of the truncation (<= half the coefficients of ``psys.h``).

    Returns
    -------
    (n (2H+1), n (2H+1)) array
        Rows and columns ordered coefficient-major: ``[a0 block, a1 block, b1 block, ...]``, n states each.

    Raises
    ------
    ValueError
        When ``psys`` has fewer than 2H+1 coefficients.
    """
    if psys.h.shape[1] < 2 * H + 1:
        raise ValueError(f"harmonics: {H} needs coefficients up to {2 * H}; the system has {psys.h.shape[1] - 1}")
    n = psys.n
    nb = 2 * H + 1
    Q, Qi, D = _real_basis(H)
    M = np.zeros((nb, n, nb, n))
    blocks = np.arange(nb)
    M[blocks, :, blocks, :] = psys.A0
    M -= psys.Omega * D[:, None, :, None] * np.eye(n)[None, :, None, :]
    for B, R, h in zip(psys.B, psys.R, psys.h):
        T = (Qi @ _toeplitz(h, H) @ Q).real
        cols = np.flatnonzero(R)
        if cols.size == 1:
            M[:, :, :, cols[0]] += T[:, None, :] * (B * R[cols[0]])[None, :, None]
        else:
            M += T[:, None, :, None] * np.outer(B, R)[None, :, None, :]
    return M.reshape(nb * n, nb * n)


def hill_matrices_real(A0, B, R, h, Omega, H: int) -> np.ndarray:
    """:func:`hill_matrix_real` for a stack of P systems at once.

    The same matrix, element for element:
    ``I x A0 + sum_j T(h_j) x B_j R_j^T - Omega D x I`` (T as in
    :func:`hill_matrix_real`), built with batched products instead of a loop.

    Parameters
    ----------
    A0 : (P, n, n) array
        Constant parts.
    B, R : (P, terms, n) arrays
        The rank-one terms B_j h_j(t) R_j^T.
    h : (P, terms, >= 2H+1) complex array
        Their Fourier coefficients h_m, m >= 0.
    Omega : (P,) array
        Frequencies.
    H : int
        Harmonics of the truncation.

    Returns
    -------
    (P, n (2H+1), n (2H+1)) array

    Raises
    ------
    ValueError
        When ``h`` has fewer than 2H+1 coefficients.
    """
    A0, B, R = np.asarray(A0, float), np.asarray(B, float), np.asarray(R, float)
    h = np.asarray(h)
    Omega = np.asarray(Omega, dtype=float)
    if h.shape[-1] < 2 * H + 1:
        raise ValueError(f"harmonics: {H} needs coefficients up to {2 * H}; the system has {h.shape[-1] - 1}")
    P, n = A0.shape[0], A0.shape[1]
    nb = 2 * H + 1
    Q, Qi, D = _real_basis(H)
    idx, neg = _toeplitz_index(H)
    T = h[..., idx]                                                     # (P, terms, nb, nb)
    T = np.where(neg, np.conj(T), T)
    T = (Qi @ T @ Q).real
    M = np.einsum("ptjl,pta,ptc->pjalc", T, B, R)
    blocks = np.arange(nb)
    M[:, blocks, :, blocks, :] += A0[None]
    M -= Omega[:, None, None, None, None] * D[None, :, None, :, None] * np.eye(n)[None, None, :, None, :]
    return M.reshape(P, nb * n, nb * n)


def is_half_wave_symmetric(psys: PeriodicLinearSystem, tol: float = SYMMETRY_TOL) -> bool:
    """True when every periodic coefficient has even harmonics only (h_m = 0 for odd m).

    That is the case for an orbit with odd harmonics only under an odd force
    law (f' is even): the Hill matrix then decouples into the even- and the
    odd-harmonic subspaces, which hold copies of the same multipliers, and A(t)
    has period T/2.

    Parameters
    ----------
    psys : PeriodicLinearSystem
        The variational system ``s' = A(t) s`` (:mod:`hbcont.hb.variational`).
    tol : float
        Odd coefficients below this fraction of the largest |h_m| count as zero
        (default ``SYMMETRY_TOL`` = 1e-12).

    Returns
    -------
    bool
    """
    scale = np.max(np.abs(psys.h)) if psys.h.size else 0.0
    return psys.h.shape[1] > 1 and np.max(np.abs(psys.h[:, 1::2]), initial=0.0) <= tol * max(scale, TINY)


@lru_cache(maxsize=64)
def _odd_rows(H: int, n: int) -> np.ndarray:
    """Rows of the real Hill matrix that belong to odd harmonics (a_k, b_k with k odd)."""
    k = np.concatenate([[0], np.repeat(np.arange(1, H + 1), 2)])
    coef = np.flatnonzero(k % 2 == 1)
    return (coef[:, None] * n + np.arange(n)[None, :]).ravel()


def floquet_exponents(psys: PeriodicLinearSystem, H: int, sorting: str = "imaginary",
                      symmetric: bool | None = None) -> np.ndarray:
    """The n Floquet exponents by Hill's method, sorted by real part, largest first.

    Picks one copy per exponent from the Hill spectrum (module docstring).

    Parameters
    ----------
    psys : PeriodicLinearSystem
        The variational system ``s' = A(t) s`` (:mod:`hbcont.hb.variational`).
    H : int
        Harmonics of the Hill matrix (H_s <= the orbit's H).
    sorting : {"imaginary", "symmetry"}
        Pick by the smallest |Im lambda| (default) or by eigenvectors centred on
        the central harmonic.
    symmetric : bool, optional
        Solve only the odd-harmonic block (half the size, about an eighth of the
        eigen-solve's cost), which holds one copy of every exponent; default:
        detected by :func:`is_half_wave_symmetric`.

    Returns
    -------
    (n,) complex array
        Exponents lambda [1 / time unit of the model] (defined modulo i Omega).

    Raises
    ------
    ValueError
        For an unknown ``sorting``, or too few coefficients for H.
    """
    n = psys.n
    M = hill_matrix_real(psys, H)
    if symmetric is None:
        symmetric = H >= 1 and is_half_wave_symmetric(psys)
    rows = _odd_rows(H, n) if symmetric else None
    Ms = M[np.ix_(rows, rows)] if symmetric else M

    if sorting == "imaginary":
        lam = np.linalg.eigvals(Ms)
        pick = np.argsort(np.abs(lam.imag), kind="stable")[:n]
        if _has_shifted_pair(lam[pick], psys.Omega):
            return _exponents_by_eigenvectors(Ms, n, H, psys.Omega, rows)
        ex = lam[pick]
        return ex[np.argsort(-ex.real, kind="stable")]
    if sorting == "symmetry":
        return _exponents_by_eigenvectors(Ms, n, H, psys.Omega, rows, sorting="symmetry")
    raise ValueError(f"sorting: {sorting!r} is not allowed; use 'imaginary' or 'symmetry'")


def _exponents_by_eigenvectors(Ms, n, H, Omega, rows=None, sorting="imaginary"):
    """The n exponents of the (possibly odd-block, ``rows``) real Hill matrix Ms by the copy test on its
    eigenvectors, ordered by score (smallest |Im| or best centred), then sorted by real part."""
    lam, V = np.linalg.eig(Ms)
    if rows is not None:
        Vf = np.zeros((n * (2 * H + 1), V.shape[1]), dtype=complex)
        Vf[rows] = V
        V = Vf
    Vc = _to_complex_vectors(V, n, H)
    score = np.abs(lam.imag) if sorting == "imaginary" else _centring(Vc, n, H)
    ex = lam[_pick_distinct(lam, Vc, n, H, Omega, score)]
    return ex[np.argsort(-ex.real, kind="stable")]


def floquet_exponents_batch(systems, H: int, sorting: str = "imaginary") -> list:
    """:func:`floquet_exponents` for a list of systems with equal state size and term count.

    The Hill matrices are built and their eigenvalues computed as one stack
    (no Python loop per point); the picking rule is the same.  A system whose
    picked exponents contain a possible shifted copy (see
    :func:`_has_shifted_pair`) goes through the eigenvector test of
    :func:`floquet_exponents`, as does every system with ``sorting="symmetry"``.

    Parameters
    ----------
    systems : sequence of PeriodicLinearSystem
        All with the same n and number of terms.
    H : int
        Harmonics of the Hill matrices.
    sorting : {"imaginary", "symmetry"}
        As for :func:`floquet_exponents` (default ``"imaginary"``).

    Returns
    -------
    list of (n,) complex arrays
        One per system, in order.
    """
    systems = list(systems)
    if not systems:
        return []
    if sorting != "imaginary":
        return [floquet_exponents(ps, H, sorting) for ps in systems]
    n = systems[0].n
    A0 = np.array([ps.A0 for ps in systems])
    B = np.array([ps.B for ps in systems])
    R = np.array([ps.R for ps in systems])
    h = np.array([ps.h for ps in systems])
    Om = np.array([ps.Omega for ps in systems], dtype=float)
    M = hill_matrices_real(A0, B, R, h, Om, H)
    scale = np.max(np.abs(h), axis=(1, 2)) if h.size else np.zeros(len(systems))
    odd = np.max(np.abs(h[:, :, 1::2]), axis=(1, 2), initial=0.0)
    symmetric = (h.shape[2] > 1) & (odd <= SYMMETRY_TOL * np.maximum(scale, TINY)) & (H >= 1)
    out = [None] * len(systems)
    for flag in (True, False):
        sel = np.flatnonzero(symmetric == flag)
        if sel.size == 0:
            continue
        Ms = M[sel]
        if flag:
            rows = _odd_rows(H, n)
            Ms = Ms[:, rows[:, None], rows[None, :]]
        lam = np.linalg.eigvals(Ms)
        pick = np.argsort(np.abs(lam.imag), axis=1, kind="stable")[:, :n]
        lp = np.take_along_axis(lam, pick, axis=1)
        suspect = _shifted_pairs(lp, Om[sel])
        order = np.argsort(-lp.real, axis=1, kind="stable")
        ex = np.take_along_axis(lp, order, axis=1)
        rows_used = _odd_rows(H, n) if flag else None
        for j, i in enumerate(sel):
            out[i] = _exponents_by_eigenvectors(Ms[j], n, H, Om[i], rows_used) if suspect[j] else ex[j]
    return out


def floquet_multipliers(psys: PeriodicLinearSystem, H: int, sorting: str = "imaginary") -> np.ndarray:
    """Floquet multipliers ``mu = exp(lambda T)`` of the picked exponents, largest modulus first (T = 2 pi / Omega).

    Parameters
    ----------
    psys : PeriodicLinearSystem
        The variational system ``s' = A(t) s`` (:mod:`hbcont.hb.variational`).
    H : int
        Harmonics of the Hill matrix.
    sorting : {"imaginary", "symmetry"}
        As for :func:`floquet_exponents`.

    Returns
    -------
    (n,) complex array
        Stable when every |mu| <= 1 (up to ``StabilityOptions.tol``).

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.hb.mdof_residual import MDOFHarmonicBalance
    >>> from hbcont.models.mdof import duffing
    >>> from hbcont.solvers.newton import newton
    >>> from hbcont.stability.hill import floquet_multipliers
    >>> from hbcont.stability.monodromy import monodromy_multipliers
    >>> hb = MDOFHarmonicBalance(duffing(), 5)                  # c = 0.04, at Omega = 0.5
    >>> x = newton(lambda z: hb.linearize(z, 0.5, False)[:2], hb.initial_guess(0.5)).x
    >>> psys = hb.variational_system(x, 0.5)
    >>> mu = floquet_multipliers(psys, 5)
    >>> np.abs(mu).round(6)                                      # a complex pair, |mu| = exp(-c T / 2)
    array([0.777768, 0.777768])
    >>> bool(np.max(np.abs(np.sort_complex(mu) - np.sort_complex(monodromy_multipliers(psys)))) < 1e-4)
    True
    """
    return multipliers_of(floquet_exponents(psys, H, sorting), psys.Omega)


def _to_complex_vectors(V, n, H):
    """Eigenvectors of the real Hill matrix expressed in the complex (j = -H..H) blocks."""
    Q, _, _ = _real_basis(H)
    return np.einsum("jc,cin->jin", Q, V.reshape(2 * H + 1, n, -1)).reshape(V.shape)
