"""The AFT of a law with memory (the Jenkins element): the force marched over the sampled period until periodic.

For a displacement ``u(theta) = S(theta) x`` sampled at N equidistant phases and at its local
extrema (located by Newton on u' = 0, so that u is monotone between consecutive points and
the sampled play operator is the exact one), the law's ``march``
(:meth:`hbcont.models.laws.Jenkins.march`) returns the periodic force f_i and, per point, the
anchor a_i: the last point where the slider moved (a reversal of u).  While stuck,
``f_i = +-F_s + k (u_i - u_{a_i})``; while slipping f_i = +-F_s.  So

    F = P f,    dF/dx = P [k (E_i - S(theta_a)) on stuck samples, 0 on slipping ones],

(du_a/dx = S(theta_a) at an extremum, where u' = 0; an element that never slips keeps its
slider at the centre of the range of u).  The force at the samples is exact and continuous in
x; the stick-slip switches fall between samples, so the trapezoidal F converges like N^-2:
the grid has ``HBOptions.hysteresis_samples_for(H)`` samples (1024 at least by default).
"""
from __future__ import annotations

import numpy as np

from ..options import HBOptions
from .basis import HarmonicBasis


#: Newton steps on u' = 0 refining each extremum of the displacement from its interpolated start
EXTREMUM_NEWTON = 2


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
    >>> F.round(12), J.round(12) + 0.0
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
        self._synthesis = basis.synthesis
        self._D = basis.D

    def _extrema(self, x):
        """Cells, phases and values of the local extrema of u(theta) (sign changes of u' on the grid).

        Each phase starts from the linear interpolation of u' in its cell and takes
        ``EXTREMUM_NEWTON`` Newton steps on u' = 0 (kept inside the cell): the start is within
        O(h^2) of the root, so the phase ends at round-off and the value u(theta_e), flat there,
        exact.
        """
        b = self.basis
        dx = self._D @ x
        v = b.E @ dx
        vn = np.roll(v, -1)
        cells = np.flatnonzero((v > 0) != (vn > 0))
        if cells.size == 0:
            return cells, np.zeros(0), np.zeros(0)
        h = 2.0 * np.pi / b.N
        lo = b.theta[cells]
        t = lo + h * v[cells] / (v[cells] - vn[cells])
        cd = np.column_stack([dx, self._D @ dx])
        for _ in range(EXTREMUM_NEWTON):
            g = self._synthesis(t) @ cd
            with np.errstate(divide="ignore", invalid="ignore"):
                t = np.clip(t - g[:, 0] / g[:, 1], lo, lo + h)
        t = np.where(np.isfinite(t), t, lo)
        return cells, t, self._synthesis(t) @ x

    def _march(self, x):
        """The law marched over the samples and the exact extrema of u (u is monotone between them).

        Returns the merged values, the merged positions of the samples, the force at the samples,
        their anchors (merged positions) and the extrema (cells, phases).
        """
        b = self.basis
        x = np.asarray(x, dtype=float)
        cells, te, ue = self._extrema(x)
        values = np.insert(b.E @ x, cells + 1, ue)
        sample = np.ones(values.size, dtype=bool)
        sample[cells + 1 + np.arange(cells.size)] = False
        at = np.flatnonzero(sample)
        f, anchor = self.law.march(values)
        return values, sample, at, f[at], anchor[at], te

    def _slope_rows(self, values, sample, at, anchor, te):
        """k (E_i - row of the anchor) on stuck samples, zero on slipping ones (rows of extrema: S(theta_e))."""
        E = self.basis.E
        k = self.law.stiffness

        def row(pos):
            pos = np.atleast_1d(pos)
            ext = np.cumsum(~sample) - 1                 # index of each merged extremum among the extrema
            out = np.empty((pos.size, E.shape[1]))
            is_sample = sample[pos]
            out[is_sample] = E[np.cumsum(sample)[pos[is_sample]] - 1]
            if (~is_sample).any():
                out[~is_sample] = self._synthesis(te[ext[pos[~is_sample]]])
            return out

        if anchor[0] < 0:                                  # never slips: the slider sits at the centre of the range
            return k * (E - 0.5 * row([int(np.argmax(values)), int(np.argmin(values))]).sum(axis=0))
        used, inverse = np.unique(anchor, return_inverse=True)
        stuck = anchor != at
        return np.where(stuck[:, None], k * (E - row(used)[inverse]), 0.0)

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
        values, sample, at, f, anchor, te = self._march(x)
        F = self.basis.P @ f
        if not jacobian:
            return F, None
        return F, self.basis.P @ self._slope_rows(values, sample, at, anchor, te)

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
        _, _, at, f, anchor, _ = self._march(x)
        return self.basis.theta, f, anchor == at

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
