"""Linear time-periodic systems: the variational equations of a periodic orbit.

The linearisation of the equations of motion about a periodic solution is

    s' = A(t) s,   A(t) = A0 + sum_j B_j h_j(t) R_j^T,

with a constant part A0 (the linear structure in first-order form) and one
rank-one term per nonlinear force coefficient: ``h_j(t) = f'(u(t))`` is the
derivative of an element law along the orbit (a stiffness for a spring, a
damping for a damper), ``R_j`` picks the element coordinate (or its velocity)
from the state and ``B_j`` spreads the force over the state derivatives.
The coefficients are stored as complex Fourier coefficients
``h_j(theta) = sum_{|m| <= 2H} h_jm e^{i m theta}``, theta = Omega t.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class PeriodicLinearSystem:
    """``A(t) = A0 + sum_j B_j h_j(Omega t) R_j^T`` with period ``2 pi / Omega``.

    Attributes
    ----------
    A0 : (n, n) array
    B, R : (n_terms, n) arrays
    h : (n_terms, m_max + 1) complex array, the coefficients h_m for m >= 0
        (h_{-m} = conj(h_m))
    Omega : float
    exact : callable, optional
        ``exact(theta)`` -> h_j(theta) of shape theta.shape + (n_terms,): the
        coefficients themselves (f'(u(theta)) along the orbit), used by
        :meth:`matrix` instead of the truncated Fourier series.  A kinked law
        (q = 2: f' = 2|u|) has a slowly converging series, and a monodromy
        integrated through its truncation can be far off; Hill's method uses
        ``h`` (the truncation consistent with the harmonic balance).
    hill_resolves : bool
        False when the coefficients jump by amounts that a truncated Fourier series cannot
        represent (the reset of a slipping Jenkins element, :mod:`hbcont.hb.mdof_variational`):
        ``StabilityOptions.method = "auto"`` then takes the monodromy (default True).
    hull : CondensedHull, optional
        For a system whose nonlinear forces act on one coordinate of a linear structure (the
        ship's isolator): the structure's receptance at that coordinate
        (:class:`hbcont.hb.condensed_hull.CondensedHull`), so that stability can be computed
        through it with every mode (:mod:`hbcont.stability.condensed`).  Then term 0 of
        ``h`` is the stiffness on the coordinate and term 1 the damping on its velocity.
    hull_groups : int
        The first ``hull_groups`` groups of ``hull`` are reported (the modes of the state, as
        kept by the mode cutoff).
    """

    A0: np.ndarray
    B: np.ndarray
    R: np.ndarray
    h: np.ndarray
    Omega: float
    exact: object = field(default=None, compare=False, repr=False)
    hull: object = field(default=None, compare=False, repr=False)
    hull_groups: int = 0
    hill_resolves: bool = field(default=True, compare=False)

    @property
    def n(self) -> int:
        """State size n."""
        return self.A0.shape[0]

    @property
    def period(self) -> float:
        """The period 2 pi / Omega (time units of the model)."""
        return 2.0 * np.pi / self.Omega

    def matrix(self, t) -> np.ndarray:
        """A(t) at times t.

        Uses ``exact`` (the coefficients along the orbit) when given, else the
        truncated Fourier series of ``h``.

        Parameters
        ----------
        t : float or array_like
            Times (units of the model: T for the ship, t for MDOF models).

        Returns
        -------
        array of shape ``t.shape + (n, n)``
        """
        t = np.asarray(t, dtype=float)
        if self.exact is not None:
            c = self.exact(t * self.Omega)
            return self.A0 + np.einsum("...j,ja,jb->...ab", c, self.B, self.R)
        m = np.arange(self.h.shape[1])
        ph = np.exp(1j * np.multiply.outer(t * self.Omega, m))           # (..., M)
        c = 2.0 * np.real(ph @ self.h.T) - np.real(self.h[:, 0])        # (..., terms): h0 counted once
        return self.A0 + np.einsum("...j,ja,jb->...ab", c, self.B, self.R)
