"""The AFT of a law with memory (the Jenkins element): the force marched over the sampled period until periodic.

For a displacement ``u(theta) = S(theta) x`` sampled at N equidistant phases, the law's
``march`` (:meth:`hbcont.models.laws.Jenkins.march`) returns the periodic force f_i and, per
sample, the anchor a_i: the last sample where the slider slipped.  While stuck,
``f_i = +-F_s + k (u_i - u_{a_i})``; while slipping f_i = +-F_s.  So

    F = P f,    dF/dx = P [k (E_i - E_{a_i}) on stuck samples, 0 on slipping ones],

exact derivatives of the sampled scheme (an element that never slips keeps its slider at
the centre of the range of u: ``E_{a_i}`` is then the mean of the rows at the extremes).  The
stick-slip transitions fall between samples, so F converges like N^-2: the grid has
``HBOptions.hysteresis_samples_for(H)`` samples (1024 at least by default; error ~1e-5 relative).
"""
from __future__ import annotations

import numpy as np

from ..options import HBOptions
from .basis import HarmonicBasis


class _Grid:
    """Synthesis E (N, 2H+1) and trapezoidal analysis P (2H+1, N) on N equidistant phases.

    (The rows of :class:`HarmonicBasis` without its O(N^2) construction of P, for large N.)
    """

    def __init__(self, basis: HarmonicBasis, N: int):
        self.H, self.N = basis.H, int(N)
        self.theta = 2.0 * np.pi * np.arange(self.N) / self.N
        self.E = basis.synthesis(self.theta)
        self.P = self.E.T * (2.0 / self.N)
        self.P[0] *= 0.5


class HysteresisAFT:
    """Uniform AFT of a hysteretic law (the slider state marched around the period).

    Parameters
    ----------
    basis : HarmonicBasis
        Supplies H (the grid is its own: ``options.hysteresis_samples_for(H)`` samples).
    law : Jenkins
        A law with ``march(u) -> (f, anchor)`` and ``stiffness``.
    options : HBOptions

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.hb.basis import HarmonicBasis
    >>> from hbcont.hb.hysteresis import HysteresisAFT
    >>> from hbcont.models.laws import Jenkins
    >>> q = HysteresisAFT(HarmonicBasis(1), Jenkins(1.0, 10.0))     # never slips: a linear spring
    >>> F, J = q.evaluate(np.array([0.3, 1.0, 0.5]))
    >>> F.round(12), J.round(12)
    (array([0. , 1. , 0.5]), array([[0., 0., 0.],
           [0., 1., 0.],
           [0., 0., 1.]]))
    """

    #: the variational coefficient k on stuck samples is not a function of u alone: no pointwise slope
    finite_slope = False

    def __init__(self, basis: HarmonicBasis, law, options: HBOptions = HBOptions()):
        self.law = law
        self.options = options
        self.basis = _Grid(basis, options.hysteresis_samples_for(basis.H))
        self._idx = np.arange(self.basis.N)

    def _slope_rows(self, u, anchor):
        """dF/du-sample rows: k (E_i - E_a) on stuck samples, zero on slipping ones."""
        E = self.basis.E
        if anchor[0] < 0:                          # never slips: the slider sits at the centre of the range
            ref = 0.5 * (E[int(np.argmax(u))] + E[int(np.argmin(u))])
            return self.law.stiffness * (E - ref)
        stuck = anchor != self._idx
        return np.where(stuck[:, None], self.law.stiffness * (E - E[anchor]), 0.0)

    def evaluate(self, x, jacobian: bool = True):
        """Fourier coefficients of the periodic hysteretic force and their Jacobian.

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of the displacement u(theta).
        jacobian : bool
            Also return dF/dx (default True).

        Returns
        -------
        (F, J)
            F (2H+1,) and J (2H+1, 2H+1), or None when ``jacobian`` is False.
        """
        b = self.basis
        u = b.E @ np.asarray(x, dtype=float)
        f, anchor = self.law.march(u)
        F = b.P @ f
        if not jacobian:
            return F, None
        return F, b.P @ self._slope_rows(u, anchor)

    def state(self, x):
        """The periodic force on the grid and whether each sample slips.

        Parameters
        ----------
        x : (2H+1,) array
            Coefficients of the displacement.

        Returns
        -------
        (theta, f, slipping)
            The grid phases (N,), the force (N,) and a boolean (N,).
        """
        b = self.basis
        f, anchor = self.law.march(b.E @ np.asarray(x, dtype=float))
        return b.theta, f, anchor == self._idx

    def evaluate_columns(self, X) -> np.ndarray:
        """Force coefficients of every column of X (one march per column).

        Parameters
        ----------
        X : (2H+1, P) array
            P coefficient vectors of the displacement, one per column.

        Returns
        -------
        (2H+1, P) array
        """
        X = np.asarray(X, dtype=float)
        return np.column_stack([self.evaluate(X[:, j], False)[0] for j in range(X.shape[1])]).reshape(X.shape)

    def derivative_harmonics(self, x, m_max: int) -> np.ndarray:
        """Fourier coefficients of the local slope h(theta) = k while stuck, 0 while slipping.

        The variational equations use this slope (the memory of the stick anchor is
        neglected: an approximation of the linearised hysteresis, see ``docs/usage.md``).

        Parameters
        ----------
        x : (2H+1,) array
            Coefficients of the displacement.
        m_max : int
            Highest coefficient.

        Returns
        -------
        (m_max+1,) complex array

        Raises
        ------
        ValueError
            When the grid does not resolve ``m_max`` (N/2 < m_max).
        """
        b = self.basis
        if m_max > b.N // 2:
            raise ValueError(f"hysteresis_samples: N = {b.N} resolves derivative harmonics up to {b.N // 2}")
        _, _, slipping = self.state(x)
        return np.fft.rfft(np.where(slipping, 0.0, self.law.stiffness))[:m_max + 1] / b.N

    def derivative_harmonics_many(self, X, m_max: int) -> np.ndarray:
        """:meth:`derivative_harmonics` of every column of X.

        Parameters
        ----------
        X : (2H+1, P) array
            P coefficient vectors, one per column.
        m_max : int
            Highest coefficient.

        Returns
        -------
        (P, m_max+1) complex array
        """
        X = np.asarray(X, dtype=float)
        return np.array([self.derivative_harmonics(X[:, j], m_max) for j in range(X.shape[1])]).reshape(-1, m_max + 1)

    def pointwise_derivative(self, u) -> np.ndarray:
        """The stuck slope k at every value (the slope along an orbit needs its history: :meth:`state`).

        Parameters
        ----------
        u : array_like
            Values of the argument.

        Returns
        -------
        array, the shape of ``u``
        """
        return np.full(np.shape(u), float(self.law.stiffness))
