"""A smaller state for the variational system of a large MDOF model: its fast interior modes dropped.

The stability problem of an MDOF model has every DOF in its state, and a finite-element model
(even one reduced by Craig–Bampton, :mod:`hbcont.models.reduction`) keeps modes far above the
response: they cost the monodromy (its step resolves the fastest frequency) and the Hill
matrix (its size) without changing the multipliers that decide stability.  Following the
ship's ``mode_cutoff``, the variational system is written in Craig–Bampton coordinates of the
model onto its element DOFs (the DOFs the element directions touch, kept physical) and the
fixed-interface modes faster than ``mode_cutoff (H + 1) Omega_b`` are dropped.  The constraint
modes keep the static flexibility at the elements exact; the error of a dropped mode of
frequency w is O((Omega / w)^2).  When no mode is dropped the model's own coordinates are used.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg


class InteriorModes:
    """Constraint modes and fixed-interface modes of a model's DOFs off its element directions.

    Parameters
    ----------
    model : MDOFModel
    Cd : (m, n) array
        The element directions.

    Attributes
    ----------
    frequencies : (k,) array
        The fixed-interface natural frequencies, increasing (empty when every DOF is an element DOF).
    """

    def __init__(self, model, Cd):
        self.model = model
        n = model.ndof
        self.boundary = np.flatnonzero(np.any(np.asarray(Cd) != 0.0, axis=0))
        self.interior = np.setdiff1d(np.arange(n), self.boundary)
        self.frequencies = np.zeros(0)
        if self.interior.size:
            i, b = self.interior, self.boundary
            K, M = model.K, model.M
            self._psi = -np.linalg.solve(K[np.ix_(i, i)], K[np.ix_(i, b)])
            w2, self._phi = scipy.linalg.eigh(K[np.ix_(i, i)], M[np.ix_(i, i)])
            self.frequencies = np.sqrt(np.maximum(w2, 0.0))

    def kept(self, cutoff: float) -> int:
        """Number of fixed-interface modes at or below ``cutoff`` [rad per unit time].

        Parameters
        ----------
        cutoff : float

        Returns
        -------
        int
        """
        return int(np.count_nonzero(self.frequencies <= cutoff))

    def basis(self, kept: int) -> np.ndarray:
        """``y = T z``: the element DOFs, then ``kept`` fixed-interface modes.

        Parameters
        ----------
        kept : int
            Modes kept (< the number of interior DOFs).

        Returns
        -------
        (n, b + kept) array
        """
        n, b, i = self.model.ndof, self.boundary, self.interior
        T = np.zeros((n, b.size + kept))
        T[b, np.arange(b.size)] = 1.0
        T[np.ix_(i, np.arange(b.size))] = self._psi
        T[np.ix_(i, b.size + np.arange(kept))] = self._phi[:, :kept]
        return T

    def reduced(self, kept: int):
        """(M, C, K, T) of the model in the coordinates of :meth:`basis`.

        Parameters
        ----------
        kept : int

        Returns
        -------
        tuple of arrays
        """
        T = self.basis(kept)
        md = self.model
        return T.T @ md.M @ T, T.T @ md.C @ T, T.T @ md.K @ T, T
