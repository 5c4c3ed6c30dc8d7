"""Piecewise Gauss–Jacobi quadrature of a power law between the zero crossings of its argument.

Between two simple zeros t0 < t1 of u,
``|u|^(e-1) = h(theta) (1 - tau^2)^(e-1)`` with h smooth and
``theta = mid + half * tau``, so Gauss–Jacobi quadrature with weight
``(1 - tau^2)^(e-1)`` integrates both ``f(u) phi`` and ``f'(u) phi_i phi_j``
with spectral accuracy, and the Jacobian stays finite for e < 1.  The zero
crossings move with x, but f vanishes there, so no boundary terms enter dF/dx
(``docs/theory.md``, "Integrating power laws").
"""
from __future__ import annotations

import numpy as np
from scipy.special import roots_jacobi

from ..options import HBOptions
from .basis import HarmonicBasis

#: the smallest positive float, the floor of a slope evaluated at an orbit that is identically zero
TINY = np.finfo(float).tiny


def projection_scale(H: int) -> np.ndarray:
    """The factors of the Fourier projections: 1/(2 pi) for the mean, 1/pi for the cosine and sine coefficients.

    Parameters
    ----------
    H : int
        Highest harmonic.

    Returns
    -------
    (2H+1,) array
    """
    s = np.full(2 * H + 1, 1.0 / np.pi)
    s[0] = 0.5 / np.pi
    return s


class ZeroCrossingQuadrature:
    """Piecewise Gauss–Jacobi quadrature of a power law between zero crossings.

    Parameters
    ----------
    basis : HarmonicBasis
        Supplies H and the sample grid used to bracket the zero crossings.
    law : PowerLaw
    options : HBOptions
        ``nodes_for(H)`` Gauss–Jacobi nodes per interval between zero crossings,
        the zero refinement (``zero_iterations``, ``zero_step``) and the slope floor
        of one-signed orbits (``slope_floor``).
    """

    def __init__(self, basis: HarmonicBasis, law, options: HBOptions = HBOptions()):
        self.basis = basis
        self.law = law
        self.options = options
        self.newton_iterations = options.zero_iterations
        nodes = options.nodes_for(basis.H)
        e = law.exponent
        tau, w = roots_jacobi(nodes, e - 1.0, e - 1.0)
        # weights for integrating g(u) phi directly: w (1 - tau^2)^(1 - e)
        self._tau = tau
        self._w = w * (1.0 - tau * tau) ** (1.0 - e)
        self._scale = projection_scale(basis.H)
        self._grid = basis.theta
        self._h = 2.0 * np.pi / basis.N
        self._next = (np.arange(basis.N) + 1) % basis.N
        self._k2 = (basis.k * basis.k).astype(float)

    def _refine(self, coef, dcoef, a, c, pos_a, t):
        """Roots of g = S(theta) coef in the brackets [a, c] (g(a) > 0 where pos_a), derivative S dcoef.

        Newton while every step stays inside its bracket (the usual case: a simple
        root, a good start); from the first step that leaves it on, safeguarded
        Newton (the bracket shrinks with each iterate; a step outside it is
        replaced by bisection).
        """
        b = self.basis
        cd = np.column_stack([coef, dcoef])
        # quadratic convergence: the error after a Newton step s is about |g''/(2g')| s^2 <= H s^2,
        # so a step below zero_step / sqrt(H) leaves an error near zero_step^2
        tol = self.options.zero_step / max(1.0, b.H) ** 0.5
        guarded = False
        for _ in range(self.newton_iterations):
            g = b.synthesis(t) @ cd
            if guarded:
                same = (g[:, 0] > 0) == pos_a
                a = np.where(same, t, a)
                c = np.where(same, c, t)
            with np.errstate(divide="ignore", invalid="ignore"):
                t_new = t - g[:, 0] / g[:, 1]
            inside = (t_new >= a) & (t_new <= c)     # (false for nan steps too)
            if not inside.all():
                if not guarded:                      # bracket from here on
                    guarded = True
                    same = (g[:, 0] > 0) == pos_a
                    a = np.where(same, t, a)
                    c = np.where(same, c, t)
                    inside = (t_new >= a) & (t_new <= c)
                t_new = np.where(inside, t_new, 0.5 * (a + c))
            done = inside.all() and np.abs(t_new - t).max() < tol
            t = t_new
            if done:
                break
        return t

    def zeros(self, x) -> np.ndarray:
        """Sorted zero crossings of u(theta) = S(theta) x in [0, 2 pi).

        Simple zeros are bracketed by sign changes on the grid.  A pair of zeros
        inside one grid cell (u dips through zero between two samples of equal
        sign, as when a pair is born at a tangency) is found from the extremum
        of u inside the cell: a cell where u' changes sign and |u| at its ends
        is within the bound max|u''| h^2 / 2 of zero has its extremum located
        (root of u'), and if u there has the other sign, the cell holds two
        brackets.  Missing such a pair would integrate |u|^(e-1) across its
        singularities and make the residual jump as the pair appears.  Each zero
        is refined by safeguarded Newton (``options.zero_iterations``, ``zero_step``).

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of the argument u(theta) of the law.

        Returns
        -------
        (z,) array
            The crossing phases [rad], increasing (empty for a one-signed u).
        """
        b = self.basis
        h = self._h
        nxt = self._next
        u = b.E @ x
        pos = u > 0
        un = u[nxt]
        posn = pos[nxt]
        cells = np.flatnonzero(pos != posn)
        lo = self._grid[cells]
        a, c, pos_a = lo, lo + h, pos[cells]
        t0 = lo + h * u[cells] / (u[cells] - un[cells])
        dx = b.D @ x
        v = b.E @ dx                                     # u' on the grid
        vpos = v > 0
        hidden = np.flatnonzero((pos == posn) & (vpos != vpos[nxt]))
        if hidden.size:                                  # |u''| <= sum k^2 |x_k|: can u reach zero in the cell?
            bound = 0.5 * float(self._k2 @ np.abs(x)) * h * h
            hidden = hidden[np.minimum(np.abs(u[hidden]), np.abs(un[hidden])) <= bound]
        if hidden.size:
            hlo = self._grid[hidden]
            te = self._refine(dx, b.D @ dx, hlo, hlo + h, v[hidden] > 0, hlo + 0.5 * h)
            ue = b.synthesis(te) @ x
            split = ue * u[hidden] < 0
            if split.any():
                hlo, te, hpos = hlo[split], te[split], pos[hidden][split]
                a = np.concatenate([a, hlo, te])
                c = np.concatenate([c, te, hlo + h])
                pos_a = np.concatenate([pos_a, hpos, ~hpos])
                t0 = np.concatenate([t0, 0.5 * (hlo + te), 0.5 * (te + hlo + h)])
        if a.size == 0:
            return a.astype(float)
        return np.sort(self._refine(x, dx, a, c, pos_a, t0))

    def evaluate(self, x, jacobian: bool = True):
        """Fourier coefficients of f(u(theta)) and their Jacobian.

        Gauss–Jacobi quadrature with weight (1 - tau^2)^(e-1) on each interval between
        consecutive zero crossings (spectrally accurate, finite Jacobian for e < 1); a
        signal with fewer than two crossings is one-signed and smooth, and uses the
        trapezoidal rule on the grid (its slope floored at ``options.slope_floor`` max |u|).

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
        t = self.zeros(x)
        if t.size < 2:
            return self._one_signed(x, jacobian)
        ends = np.append(t[1:], t[0] + 2.0 * np.pi)
        mid = 0.5 * (t + ends)
        half = 0.5 * (ends - t)
        theta = (mid[:, None] + half[:, None] * self._tau).ravel()
        weight = (half[:, None] * self._w).ravel()
        S = self.basis.synthesis(theta)
        u = S @ x
        Phi = S * self._scale
        F = Phi.T @ (weight * self.law.force(u))
        if not jacobian:
            return F, None
        J = (Phi * (weight * self.law.derivative(u))[:, None]).T @ S
        return F, J

    def derivative_harmonics(self, x, m_max: int) -> np.ndarray:
        """Complex Fourier coefficients h_m = (1/2pi) int f'(u(theta)) e^{-i m theta} dtheta, m = 0..m_max.

        The periodic coefficients of the variational equations (:mod:`hbcont.hb.variational`).

        Integrable at the zero crossings for e < 1, so finite.

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of the argument u(theta) of the law.
        m_max : int
            Highest coefficient (2H for Hill's method).

        Returns
        -------
        (m_max+1,) complex array
        """
        x = np.asarray(x, dtype=float)
        t = self.zeros(x)
        m = np.arange(m_max + 1)
        if t.size < 2:
            b = self.basis
            u = b.E @ x
            g = self.law.derivative(np.maximum(np.abs(u), self._floor(u)))
            return (np.exp(-1j * np.outer(m, b.theta)) @ g) / b.N
        ends = np.append(t[1:], t[0] + 2.0 * np.pi)
        mid = 0.5 * (t + ends)
        half = 0.5 * (ends - t)
        theta = (mid[:, None] + half[:, None] * self._tau).ravel()
        weight = (half[:, None] * self._w).ravel()
        u = self.basis.synthesis(theta) @ x
        return (np.exp(-1j * np.outer(m, theta)) @ (weight * self.law.derivative(u))) / (2.0 * np.pi)

    def _one_signed(self, x, jacobian):
        """No zero crossing: the integrand is smooth; trapezoidal rule on the grid."""
        b = self.basis
        u = b.E @ x
        F = b.P @ self.law.force(u)
        if not jacobian:
            return F, None
        J = b.P @ (self.law.derivative(np.maximum(np.abs(u), self._floor(u)))[:, None] * b.E)
        return F, J

    def _floor(self, u) -> float:
        """Smallest |u| at which the slope of a one-signed orbit is evaluated (``options.slope_floor``)."""
        umax = np.max(np.abs(u))
        return self.options.slope_floor * umax if umax > 0 else TINY

    # ------------------------------------------------------------ protocol
    @property
    def finite_slope(self) -> bool:
        """The law's derivative is bounded (exponent >= 1)."""
        return self.law.bounded_slope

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

    def evaluate_columns(self, X) -> np.ndarray:
        """Force coefficients of every column of X at once (one :meth:`evaluate` per column).

        Parameters
        ----------
        X : (2H+1, P) array
            P coefficient vectors of the argument, one per column.

        Returns
        -------
        (2H+1, P) array
        """
        return np.column_stack([self.evaluate(X[:, j], jacobian=False)[0] for j in range(X.shape[1])])

    def derivative_harmonics_many(self, X, m_max: int) -> np.ndarray:
        """:meth:`derivative_harmonics` of every column of X at once (one :meth:`derivative_harmonics` per column).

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
        return np.array([self.derivative_harmonics(X[:, j], m_max) for j in range(X.shape[1])]).reshape(-1, m_max + 1)
