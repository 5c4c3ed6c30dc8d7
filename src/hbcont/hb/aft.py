"""Fourier coefficients of a nonlinear force and their Jacobian.

For a signal ``u(theta)`` with real coefficients ``x`` (see
:mod:`hbcont.hb.basis`) and a law ``f``, these classes return the coefficients
``F`` of ``f(u(theta))``,

    F_0 = (1/2pi) int f dtheta,  F_ak = (1/pi) int f cos k theta,  F_bk = (1/pi) int f sin k theta,

and ``dF/dx`` (the integrals of ``f'(u) phi_i phi_j``).

* :class:`UniformAFT` is the classical alternating frequency–time scheme on N
  equidistant samples with ``numpy.fft.rfft``.  It is exact for polynomial
  laws when N > (degree + 1) H, and converges only algebraically for kinked
  laws: for ``u|u|^(e-1)`` the error falls like N^-(e+1).
* :class:`ZeroCrossingQuadrature` integrates power laws piecewise between the
  zero crossings of ``u``.  Between two simple zeros t0 < t1,
  ``|u|^(e-1) = h(theta) (1 - tau^2)^(e-1)`` with h smooth and
  ``theta = mid + half * tau``, so Gauss–Jacobi quadrature with weight
  ``(1 - tau^2)^(e-1)`` integrates both ``f(u) phi`` and ``f'(u) phi_i phi_j``
  with spectral accuracy, and the Jacobian stays finite for e < 1.  The zero
  crossings move with x, but f vanishes there, so no boundary terms enter
  dF/dx.
"""
from __future__ import annotations

import numpy as np
from scipy.special import roots_jacobi

from .basis import HarmonicBasis


def _projection_scale(H: int) -> np.ndarray:
    s = np.full(2 * H + 1, 1.0 / np.pi)
    s[0] = 0.5 / np.pi
    return s


class UniformAFT:
    """AFT on an N-point grid.

    For a polynomial law of degree d (``law.degree``) the grid has the smallest
    N that makes the force, the Jacobian and the derivative harmonics up to 2H
    exact: N = (d + 1) H + 1 (the integrands are trigonometric polynomials of
    degree (d + 1) H).  Other laws use the basis' grid (``minimal=False``).
    """

    def __init__(self, basis: HarmonicBasis, law, minimal: bool = True):
        degree = getattr(law, "degree", 0)
        if minimal and degree:
            basis = HarmonicBasis(basis.H, max((degree + 1) * basis.H + 1, 2 * basis.H + 1))
        self.basis = basis
        self.law = law
        self._exact_to = (basis.N - 1 - (degree - 1) * basis.H) if degree else None

    def evaluate(self, x, jacobian: bool = True):
        b = self.basis
        u = b.E @ x
        F = b.P @ self.law.force(u)
        if not jacobian:
            return F, None
        J = b.P @ (self.law.derivative(u)[:, None] * b.E)
        return F, J

    def derivative_harmonics(self, x, m_max: int) -> np.ndarray:
        """Complex Fourier coefficients h_m = (1/2pi) int f'(u) e^{-i m theta}, m = 0..m_max."""
        b = self.basis
        top = self._exact_to if self._exact_to is not None else b.N // 2
        if m_max > top:
            raise ValueError(f"time_samples: N = {b.N} resolves derivative harmonics up to {top}, not {m_max}")
        return np.fft.rfft(self.law.derivative(b.E @ x))[:m_max + 1] / b.N

    def derivative_harmonics_many(self, X, m_max: int) -> np.ndarray:
        """:meth:`derivative_harmonics` of every column of X (2H+1, P) at once: shape (P, m_max + 1)."""
        b = self.basis
        top = self._exact_to if self._exact_to is not None else b.N // 2
        if m_max > top:
            raise ValueError(f"time_samples: N = {b.N} resolves derivative harmonics up to {top}, not {m_max}")
        return (np.fft.rfft(self.law.derivative(b.E @ X), axis=0)[:m_max + 1] / b.N).T


def derivative_harmonics_many(quad, X, m_max: int) -> np.ndarray:
    """``quad.derivative_harmonics`` of every column of X (2H+1, P): shape (P, m_max + 1).

    Vectorised where the quadrature provides it (uniform AFT, linear law), column by column otherwise.
    """
    many = getattr(quad, "derivative_harmonics_many", None)
    if many is not None:
        return many(X, m_max)
    return np.array([quad.derivative_harmonics(X[:, j], m_max) for j in range(X.shape[1])]).reshape(-1, m_max + 1)


class ZeroCrossingQuadrature:
    """Piecewise Gauss–Jacobi quadrature of a power law between zero crossings.

    Parameters
    ----------
    basis : HarmonicBasis
        Supplies H and the sample grid used to bracket the zero crossings.
    law : PowerLaw
    nodes : int
        Gauss–Jacobi nodes per interval between zero crossings (default
        ``max(32, 4 H)``: at H = 41, 32 nodes left errors of 1e-4).
    """

    newton_iterations = 40  # zero refinement (safeguarded Newton): quadratic inside the bracket, bisection outside

    def __init__(self, basis: HarmonicBasis, law, nodes: int | None = None):
        self.basis = basis
        self.law = law
        nodes = nodes or max(32, 4 * basis.H)
        e = law.exponent
        tau, w = roots_jacobi(nodes, e - 1.0, e - 1.0)
        # weights for integrating g(u) phi directly: w (1 - tau^2)^(1 - e)
        self._tau = tau
        self._w = w * (1.0 - tau * tau) ** (1.0 - e)
        self._scale = _projection_scale(basis.H)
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
        # so a step below 1e-8 / sqrt(H) leaves an error near 1e-16
        tol = 1e-8 / max(1.0, b.H) ** 0.5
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
        """Sorted zero crossings of u in [0, 2pi).

        Simple zeros are bracketed by sign changes on the grid.  A pair of zeros
        inside one grid cell (u dips through zero between two samples of equal
        sign, as when a pair is born at a tangency) is found from the extremum
        of u inside the cell: a cell where u' changes sign and |u| at its ends
        is within the bound max|u''| h^2 / 2 of zero has its extremum located
        (root of u'), and if u there has the other sign, the cell holds two
        brackets.  Missing such a pair would integrate |u|^(e-1) across its
        singularities and make the residual jump as the pair appears.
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
        """Complex Fourier coefficients h_m = (1/2pi) int f'(u) e^{-i m theta}, m = 0..m_max.

        Integrable at the zero crossings for e < 1, so finite.
        """
        x = np.asarray(x, dtype=float)
        t = self.zeros(x)
        m = np.arange(m_max + 1)
        if t.size < 2:
            b = self.basis
            u = b.E @ x
            umax = np.max(np.abs(u))
            floor = 1e-12 * umax if umax > 0 else 1e-300
            g = self.law.derivative(np.maximum(np.abs(u), floor))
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
        umax = np.max(np.abs(u))
        floor = 1e-12 * umax if umax > 0 else 1e-300  # documented regularisation at u = 0
        J = b.P @ (self.law.derivative(np.maximum(np.abs(u), floor))[:, None] * b.E)
        return F, J


class LinearLaw:
    """``f(u) = c u``: exact in coefficient space, no sampling (F = c x, J = c I)."""

    def __init__(self, basis: HarmonicBasis, coefficient: float):
        self.coefficient = float(coefficient)
        self._J = self.coefficient * np.eye(basis.size)

    def evaluate(self, x, jacobian: bool = True):
        return self.coefficient * np.asarray(x, dtype=float), (self._J if jacobian else None)

    def derivative_harmonics(self, x, m_max: int) -> np.ndarray:
        h = np.zeros(m_max + 1, dtype=complex)
        h[0] = self.coefficient
        return h

    def derivative_harmonics_many(self, X, m_max: int) -> np.ndarray:
        h = np.zeros((np.shape(X)[1], m_max + 1), dtype=complex)
        h[:, 0] = self.coefficient
        return h


def finite_slope(quad) -> bool:
    """True when the quadrature's law has a bounded derivative (linear, polynomial, exponent >= 1)."""
    if isinstance(quad, LinearLaw):
        return True
    return getattr(quad.law, "exponent", 3.0) >= 1.0


def pointwise_derivative(quad, u) -> np.ndarray:
    """f'(u) of the quadrature's law at the values u (the linear law's constant slope broadcast)."""
    if isinstance(quad, LinearLaw):
        return np.full(np.shape(u), quad.coefficient)
    return quad.law.derivative(np.asarray(u, dtype=float))


def grazing_margin(basis: HarmonicBasis, x, samples: int = 8192) -> float:
    """Smallest |local extremum| of u(theta) = S(theta) x relative to max |u| (inf without extrema).

    Near zero the orbit grazes u = 0: a zero pair is about to be born or to
    vanish.  For a power law with exponent e < 1 the residual is not
    differentiable there (the Jacobian diverges like log(1/margin)), which is
    where Newton-based continuation can stall.  A diagnostic (fine sampling), not a hot-path routine.
    """
    th = 2.0 * np.pi * np.arange(samples) / samples
    u = basis.synthesis(th) @ np.asarray(x, dtype=float)
    top = float(np.max(np.abs(u)))
    if top == 0.0:
        return np.inf
    du = np.roll(u, -1) - u
    ext = np.flatnonzero(np.sign(du) != np.sign(np.roll(du, 1)))
    return float(np.min(np.abs(u[ext])) / top) if ext.size else np.inf


def make_quadrature(basis: HarmonicBasis, law, method: str = "auto", nodes: int | None = None):
    """The quadrature for ``law``: exact for linear laws, uniform AFT for other
    polynomial laws, zero-crossing Gauss–Jacobi otherwise.

    ``method`` is ``"auto"``, ``"uniform"`` (force the N-point AFT) or
    ``"zero-crossing"``.
    """
    if method == "auto" and getattr(law, "exponent", None) == 1.0:
        return LinearLaw(basis, law.coefficient)
    if method == "uniform":
        return UniformAFT(basis, law, minimal=False)
    if method == "auto" and law.smooth:
        return UniformAFT(basis, law)
    if method in ("auto", "zero-crossing"):
        return ZeroCrossingQuadrature(basis, law, nodes)
    from ..errors import InputError
    raise InputError("quadrature", method, "use 'auto', 'uniform' or 'zero-crossing'")
