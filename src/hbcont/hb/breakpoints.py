"""Piecewise Gauss–Legendre quadrature of a law with breakpoints (a kink at u = b, e.g. a gap at u = g).

A piecewise-smooth law (:class:`hbcont.models.laws.Gap`: ``k (u - g)`` for u > g) is smooth
between the phases where its argument ``u(theta)`` crosses a breakpoint b.  The crossings
are found on the sample grid (sign changes of u - b, and pairs hidden inside one cell next
to an extremum of u) and refined by bracketed Newton; each interval between consecutive
crossings is integrated by Gauss–Legendre, so ``F`` and ``dF/dx`` converge spectrally
instead of like N^-2 on a uniform grid.  The force is continuous at the breakpoints, so the
moving crossings add no boundary terms to dF/dx.  An orbit that crosses no breakpoint is
integrated on the grid (the law is smooth along it).
"""
from __future__ import annotations

import numpy as np
from scipy.special import roots_legendre

from ..options import HBOptions
from .basis import HarmonicBasis


def _scale(H: int) -> np.ndarray:
    """1/(2 pi) for the mean, 1/pi for the cosine and sine coefficients."""
    s = np.full(2 * H + 1, 1.0 / np.pi)
    s[0] = 0.5 / np.pi
    return s


class BreakpointQuadrature:
    """Gauss–Legendre between the crossings of ``u = b`` for every breakpoint b of the law.

    Parameters
    ----------
    basis : HarmonicBasis
        H and the grid that brackets the crossings.
    law : ForceLaw
        With ``breakpoints`` (a tuple of values of u) and a force that is smooth between them.
    options : HBOptions
        ``nodes_for(H)`` nodes per interval; ``zero_iterations`` and ``zero_step`` refine the crossings.

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.hb.basis import HarmonicBasis
    >>> from hbcont.hb.breakpoints import BreakpointQuadrature
    >>> from hbcont.models.laws import Gap
    >>> q = BreakpointQuadrature(HarmonicBasis(3), Gap(1.0, 0.0))    # half-wave rectified cosine
    >>> F, J = q.evaluate(np.array([0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]))
    >>> bool(abs(F[0] - 1 / np.pi) < 1e-14), bool(abs(F[1] - 0.5) < 1e-14)
    (True, True)
    """

    finite_slope = True

    def __init__(self, basis: HarmonicBasis, law, options: HBOptions = HBOptions()):
        self.basis = basis
        self.law = law
        self.options = options
        self.points = np.asarray(law.breakpoints, dtype=float)
        self._tau, self._w = roots_legendre(options.nodes_for(basis.H))
        self._scale = _scale(basis.H)
        self._h = 2.0 * np.pi / basis.N
        self._next = (np.arange(basis.N) + 1) % basis.N
        self._k2 = (basis.k * basis.k).astype(float)

    # ------------------------------------------------------------ crossings
    def _refine(self, coef, dcoef, level, a, c, pos_a, t):
        """Roots of S(theta) coef = level in the brackets [a, c] (the a end above the level where pos_a)."""
        b = self.basis
        cd = np.column_stack([coef, dcoef])
        tol = self.options.zero_step / max(1.0, b.H) ** 0.5
        for _ in range(self.options.zero_iterations):
            g = b.synthesis(t) @ cd
            g[:, 0] -= level
            same = (g[:, 0] > 0) == pos_a
            a = np.where(same, t, a)
            c = np.where(same, c, t)
            with np.errstate(divide="ignore", invalid="ignore"):
                t_new = t - g[:, 0] / g[:, 1]
            inside = (t_new > a) & (t_new < c)
            t_new = np.where(inside, t_new, 0.5 * (a + c))
            done = np.abs(t_new - t).max() < tol
            t = t_new
            if done:
                break
        return t

    def crossings(self, x) -> np.ndarray:
        """Sorted phases in [0, 2 pi) where u(theta) crosses a breakpoint.

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of u(theta).

        Returns
        -------
        (z,) array
            Increasing phases [rad] (empty when u crosses none).
        """
        b = self.basis
        x = np.asarray(x, dtype=float)
        u0 = b.E @ x
        dx = b.D @ x
        v = b.E @ dx
        found = [self._level(x, dx, u0, v, level) for level in self.points]
        return np.sort(np.concatenate(found)) if found else np.zeros(0)

    def _level(self, x, dx, u0, v, level):
        b, h, nxt = self.basis, self._h, self._next
        u = u0 - level
        pos = u > 0
        posn = pos[nxt]
        cells = np.flatnonzero(pos != posn)
        lo = b.theta[cells]
        a, c, pos_a = lo, lo + h, pos[cells]
        t0 = lo + h * u[cells] / (u[cells] - u[nxt][cells])
        vpos = v > 0
        hidden = np.flatnonzero((pos == posn) & (vpos != vpos[nxt]))
        if hidden.size:               # |u''| <= sum k^2 |x_k|: can u reach the level inside the cell?
            bound = 0.5 * float(self._k2 @ np.abs(x)) * h * h
            hidden = hidden[np.minimum(np.abs(u[hidden]), np.abs(u[nxt][hidden])) <= bound]
        if hidden.size:
            hlo = b.theta[hidden]
            te = self._refine(dx, b.D @ dx, 0.0, hlo, hlo + h, v[hidden] > 0, hlo + 0.5 * h)
            split = (b.synthesis(te) @ x - level) * u[hidden] < 0
            if split.any():
                hlo, te, hpos = hlo[split], te[split], pos[hidden][split]
                a = np.concatenate([a, hlo, te])
                c = np.concatenate([c, te, hlo + h])
                pos_a = np.concatenate([pos_a, hpos, ~hpos])
                t0 = np.concatenate([t0, 0.5 * (hlo + te), 0.5 * (te + hlo + h)])
        if a.size == 0:
            return np.zeros(0)
        return self._refine(x, dx, level, a, c, pos_a, t0)

    def _nodes(self, x):
        """(theta, weight) of the piecewise rule, or None when u crosses no breakpoint."""
        t = self.crossings(x)
        if t.size == 0:
            return None
        ends = np.append(t[1:], t[0] + 2.0 * np.pi)
        half = 0.5 * (ends - t)
        theta = ((0.5 * (t + ends))[:, None] + half[:, None] * self._tau).ravel()
        return theta, (half[:, None] * self._w).ravel()

    # ------------------------------------------------------------ quadrature protocol
    def evaluate(self, x, jacobian: bool = True):
        """Fourier coefficients of f(u(theta)) and their Jacobian.

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of the argument u(theta) of the law.
        jacobian : bool
            Also return dF/dx (default True).

        Returns
        -------
        (F, J)
            F (2H+1,): ``F_0 = (1/2pi) int f``, ``F_ak, F_bk = (1/pi) int f (cos, sin) k theta``;
            J (2H+1, 2H+1): dF/dx, or None when ``jacobian`` is False.
        """
        x = np.asarray(x, dtype=float)
        rule = self._nodes(x)
        b = self.basis
        if rule is None:              # smooth along the orbit: the grid is exact for a linear piece
            u = b.E @ x
            F = b.P @ self.law.force(u)
            return F, ((b.P @ (self.law.derivative(u)[:, None] * b.E)) if jacobian else None)
        theta, weight = rule
        S = b.synthesis(theta)
        u = S @ x
        Phi = S * self._scale
        F = Phi.T @ (weight * self.law.force(u))
        if not jacobian:
            return F, None
        return F, (Phi * (weight * self.law.derivative(u))[:, None]).T @ S

    def evaluate_columns(self, X) -> np.ndarray:
        """Force coefficients of every column of X (one :meth:`evaluate` per column).

        Parameters
        ----------
        X : (2H+1, P) array
            P coefficient vectors of the argument, one per column.

        Returns
        -------
        (2H+1, P) array
        """
        X = np.asarray(X, dtype=float)
        return np.column_stack([self.evaluate(X[:, j], False)[0] for j in range(X.shape[1])]).reshape(X.shape)

    def derivative_harmonics(self, x, m_max: int) -> np.ndarray:
        """Complex Fourier coefficients h_m = (1/2pi) int f'(u(theta)) e^{-i m theta} dtheta, m = 0..m_max.

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients of the argument u(theta).
        m_max : int
            Highest coefficient (2H for Hill's method).

        Returns
        -------
        (m_max+1,) complex array
        """
        x = np.asarray(x, dtype=float)
        m = np.arange(m_max + 1)
        rule = self._nodes(x)
        b = self.basis
        if rule is None:
            return (np.exp(-1j * np.outer(m, b.theta)) @ self.law.derivative(b.E @ x)) / b.N
        theta, weight = rule
        g = weight * self.law.derivative(b.synthesis(theta) @ x)
        return (np.exp(-1j * np.outer(m, theta)) @ g) / (2.0 * np.pi)

    def derivative_harmonics_many(self, X, m_max: int) -> np.ndarray:
        """:meth:`derivative_harmonics` of every column of X.

        Parameters
        ----------
        X : (2H+1, P) array
            P coefficient vectors of the argument, one per column.
        m_max : int
            Highest coefficient.

        Returns
        -------
        (P, m_max+1) complex array
        """
        X = np.asarray(X, dtype=float)
        return np.array([self.derivative_harmonics(X[:, j], m_max) for j in range(X.shape[1])]).reshape(-1, m_max + 1)

    def pointwise_derivative(self, u) -> np.ndarray:
        """f'(u) at the values u.

        Parameters
        ----------
        u : array_like
            Values of the argument.

        Returns
        -------
        array, the shape of ``u``
        """
        return self.law.derivative(np.asarray(u, dtype=float))
