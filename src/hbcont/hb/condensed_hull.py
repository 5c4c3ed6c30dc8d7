"""The linear hull as the isolator sees it: its point receptance continued to complex frequency.

With the modal equations ``q_n'' + z_n q_n' + Xi_n^2 q_n = gamma_n W_n f`` (eq. 10b, z_n = 2 xi_n Xi_n)
a perturbation ``e^{lam T}`` of the isolator force f moves the hull at the isolator by
``lam^2 G(lam) f / lam^2``, where

    G(lam) = sum_n a_n / p_n(lam),   p_n(lam) = lam^2 + z_n lam + Xi_n^2,   a_n = gamma_n W_n(x_c)^2,

(the residual's receptance sum at lam = i w).  Stability through the hull's receptance
(:mod:`hbcont.stability.condensed`) needs G and G' at complex lam for any number of modes:
modes with equal (Xi, z) are grouped (only the sum of their a_n couples; the other
``multiplicity - 1`` exponent pairs of a group sit exactly at its poles), and groups far above a
frequency band enter through a power series ``G_far(lam) = sum_m A_m lam^m`` whose moments are
suffix sums precomputed once, so a point costs O(groups below the band), never O(modes).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: terms of the far-field power series of G (groups above four times the largest |lam| of a window: 4^-20)
FAR_TERMS = 20
#: modes whose Xi and z agree to this relative tolerance form one group
GROUP_RTOL = 1e-10
#: explicit groups reach up to this multiple of the largest |lam| of a window
FAR_FACTOR = 4.0


@dataclass(frozen=True)
class CondensedHull:
    """Grouped modal poles of the hull at the isolator and the far-field moments of G (module docstring).

    Attributes
    ----------
    Xi, z, a : (g,) arrays
        Natural frequency, damping 2 xi Xi and coupling sum of a_n = gamma_n W_n(x_c)^2 of each group,
        increasing in Xi.
    multiplicity : (g,) int array
        Modes in each group.
    r_plus, r_minus : (g,) complex arrays
        The roots of p_g (Im r_plus >= 0).
    """

    Xi: np.ndarray
    z: np.ndarray
    a: np.ndarray
    multiplicity: np.ndarray
    r_plus: np.ndarray = field(init=False, repr=False)
    r_minus: np.ndarray = field(init=False, repr=False)
    _suffix: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        disc = np.sqrt((0.5 * self.z) ** 2 - self.Xi ** 2 + 0j)
        disc = np.where(disc.imag >= 0, disc, -disc)
        object.__setattr__(self, "r_plus", -0.5 * self.z + disc)
        object.__setattr__(self, "r_minus", -0.5 * self.z - disc)
        g = self.Xi.size
        c = np.zeros((FAR_TERMS, g))          # 1 / p(lam) = sum_m c_m lam^m
        if g:
            X2 = self.Xi ** 2
            c[0] = 1.0 / X2
            c[1] = -self.z * c[0] / X2
            for m in range(2, FAR_TERMS):
                c[m] = -(self.z * c[m - 1] + c[m - 2]) / X2
        suffix = np.zeros((FAR_TERMS, g + 1))
        suffix[:, :g] = np.cumsum((self.a * c)[:, ::-1], axis=1)[:, ::-1]
        object.__setattr__(self, "_suffix", suffix)

    @classmethod
    def from_modes(cls, Xi, z, a) -> "CondensedHull":
        """Group modes with equal (Xi, z) (to ``GROUP_RTOL``).

        Parameters
        ----------
        Xi, z, a : (n,) arrays
            Per mode: Xi_n, z_n = 2 xi_n Xi_n and a_n = gamma_n W_n(x_c)^2.

        Returns
        -------
        CondensedHull
        """
        Xi, z, a = (np.asarray(v, dtype=float) for v in (Xi, z, a))
        order = np.lexsort((z, Xi))
        Xi, z, a = Xi[order], z[order], a[order]
        new = np.ones(Xi.size, dtype=bool)
        new[1:] = ~((np.abs(np.diff(Xi)) <= GROUP_RTOL * Xi[1:])
                    & (np.abs(np.diff(z)) <= GROUP_RTOL * np.maximum(z[1:], np.finfo(float).tiny)))
        gid = np.cumsum(new) - 1
        ng = int(gid[-1]) + 1 if Xi.size else 0
        return cls(Xi[new], z[new], np.bincount(gid, weights=a, minlength=ng),
                   np.bincount(gid, minlength=ng))

    @property
    def groups(self) -> int:
        """Number of groups."""
        return int(self.Xi.size)

    def below(self, omega: float) -> int:
        """Number of groups with Xi <= omega.

        Parameters
        ----------
        omega : float

        Returns
        -------
        int
        """
        return int(np.searchsorted(self.Xi, omega, side="right"))

    def explicit(self, lam_max: float) -> int:
        """Groups treated explicitly when |lam| <= lam_max: those with Xi <= FAR_FACTOR lam_max.

        Parameters
        ----------
        lam_max : float
            The largest |lam| of the window.

        Returns
        -------
        int
        """
        return self.below(FAR_FACTOR * lam_max)

    def far_moments(self, n_explicit: int) -> np.ndarray:
        """A_m = sum over groups g >= n_explicit of a_g c_m(g), m = 0..FAR_TERMS-1 (G_far = sum A_m lam^m).

        Parameters
        ----------
        n_explicit : int

        Returns
        -------
        (FAR_TERMS,) array
        """
        return self._suffix[:, n_explicit]

    def uncoupled(self, n_groups: int) -> np.ndarray:
        """The exponents that sit exactly at the poles of the first ``n_groups`` groups.

        A group of m modes couples through one combination (none when a_g = 0); the other
        pairs are its poles.

        Parameters
        ----------
        n_groups : int

        Returns
        -------
        complex array
        """
        g = slice(0, n_groups)
        free = self.multiplicity[g] - (self.a[g] != 0)
        return np.concatenate([np.repeat(self.r_plus[g], free), np.repeat(self.r_minus[g], free)])

    def coupled(self, n_groups: int) -> np.ndarray:
        """Indices of the coupled groups (a_g != 0) among the first ``n_groups``.

        Parameters
        ----------
        n_groups : int

        Returns
        -------
        int array
        """
        return np.flatnonzero(self.a[:n_groups] != 0)
