"""Hill's method: Floquet exponents from the harmonic-balance structure.

A perturbation ``s(t) = e^{lambda t} sum_{|j| <= H} S_j e^{i j Omega t}`` of the
variational equations ``s' = A(t) s`` (:class:`PeriodicLinearSystem`) gives
the Hill eigenproblem

    lambda S_j = sum_l A_{j-l} S_l - i j Omega S_j,     |j|, |l| <= H,

of size n (2H+1).  Its spectrum holds each Floquet exponent of the truncated
problem together with copies shifted by multiples of i Omega; n exponents are
picked (by the smallest |Im lambda|, or by the eigenvectors concentrated on the
central harmonic) and the Floquet multipliers are ``mu = exp(lambda 2 pi / Omega)``.
References: Hill (1886); Lazarus & Thomas (2010), Comptes Rendus Mecanique 338;
Peletan et al. (2013), Nonlinear Dynamics 71.
"""
from __future__ import annotations

import numpy as np

from .periodic import PeriodicLinearSystem


def _toeplitz(h: np.ndarray, H: int) -> np.ndarray:
    j = np.arange(-H, H + 1)
    d = j[:, None] - j[None, :]
    full = np.where(d >= 0, h[np.abs(d)], np.conj(h[np.abs(d)]))
    return full


def hill_matrix(psys: PeriodicLinearSystem, H: int) -> np.ndarray:
    """The Hill matrix of size n (2H+1) (blocks ordered j = -H..H)."""
    if psys.h.shape[1] < 2 * H + 1:
        raise ValueError(f"harmonics: {H} needs coefficients up to {2 * H}; the system has {psys.h.shape[1] - 1}")
    n = psys.n
    nb = 2 * H + 1
    j = np.arange(-H, H + 1)
    M = np.kron(np.eye(nb), psys.A0).astype(complex)
    M[np.diag_indices_from(M)] -= np.repeat(1j * j * psys.Omega, n)
    for B, R, h in zip(psys.B, psys.R, psys.h):
        M += np.kron(_toeplitz(h, H), np.outer(B, R))
    return M


def floquet_exponents(psys: PeriodicLinearSystem, H: int, sorting: str = "imaginary") -> np.ndarray:
    """The n Floquet exponents (time units of the model), sorted by real part, largest first."""
    n = psys.n
    M = hill_matrix(psys, H)
    if sorting == "imaginary":
        lam = np.linalg.eigvals(M)
        pick = np.argsort(np.abs(lam.imag), kind="stable")[:n]
    elif sorting == "symmetry":
        lam, V = np.linalg.eig(M)
        central = V[H * n:(H + 1) * n, :]
        weight = np.sum(np.abs(central) ** 2, axis=0) / np.sum(np.abs(V) ** 2, axis=0)
        pick = np.argsort(-weight, kind="stable")[:n]
    else:
        raise ValueError(f"sorting: {sorting!r} is not allowed; use 'imaginary' or 'symmetry'")
    ex = lam[pick]
    return ex[np.argsort(-ex.real, kind="stable")]


def floquet_multipliers(psys: PeriodicLinearSystem, H: int, sorting: str = "imaginary") -> np.ndarray:
    """``exp(lambda T)`` for the picked exponents, largest modulus first."""
    return np.exp(floquet_exponents(psys, H, sorting) * psys.period)
