"""Zero crossings of a trigonometric polynomial for the closed-form power-law force.

:class:`CrossingSearch` finds the sign changes t_i of ``u(theta) = S(theta) x`` in the
brackets of :meth:`hbcont.hb.zero_crossing.ZeroCrossingQuadrature.zeros` (the sign
changes of u on the same grid, and zero pairs hidden inside one grid cell), so the
zero set is the same; only the way each zero is refined differs:

* one matrix product ``y = B x`` per call gives the complex coefficients of u, the
  coefficient rows of u and u' against ``[cos n t; sin n t]``, and u, u' on the grid;
* the start in each cell is the root of the cubic Hermite interpolant of (u, u') at the
  cell's ends (two Halley steps, in Python floats: there are few zeros);
* the cosine matrix ``C = cos(n t + offset)`` that the closed form of sign(u) needs
  anyway also gives u(t) and u'(t), hence the Newton step ``s = u / u'`` for free; t is
  accepted when every ``|s| <= HBOptions.closed_form_zero_tol`` and t stays in its cell,
  otherwise ``t -= s`` (at most ``closed_form_polish`` times), then the library's
  safeguarded Newton takes over in the same brackets.  A zero error delta changes the
  force coefficients by O(delta^3) and their Jacobian by O(delta^2): f and f' vanish there;
* a hidden pair is excluded cheaply: the Hermite interpolant of a cell differs from u by at
  most ``h^4 max|u''''| / 384``, so a cell whose interpolant keeps its sign by more than
  that holds no pair; otherwise the library's pair search runs unchanged.

The instance keeps work buffers: it is not re-entrant (one instance per law and signal).
"""
from __future__ import annotations

import math

import numpy as np

from ..options import HBOptions
from .basis import HarmonicBasis
from .zero_crossing import ZeroCrossingQuadrature

TWO_PI = 2.0 * math.pi
#: the error of the cubic Hermite interpolant on a cell of width h is at most h^4 max|u''''| / 384
HERMITE_ERROR_DENOMINATOR = 384.0
#: a start may round to just outside its cell by this fraction of the cell width
BRACKET_SLACK = 1e-12
#: relative rounding allowance of the hidden-pair certificate
CERTIFICATE_ROUNDING = 1e-13


def complex_coefficients(H: int) -> np.ndarray:
    """Q: real coefficients ``[a0, a1, b1, ...]`` -> two-sided complex c_j, j = -H..H (row j + H).

    ``u = sum_j c_j e^{i j theta}`` with ``c_0 = a0``, ``c_k = (a_k - i b_k) / 2``, ``c_{-k} = conj c_k``.

    Parameters
    ----------
    H : int
        Highest harmonic.

    Returns
    -------
    (2H+1, 2H+1) complex array
    """
    n = 2 * H + 1
    Q = np.zeros((n, n), dtype=complex)
    Q[H, 0] = 1.0
    for k in range(1, H + 1):
        Q[H + k, 2 * k - 1], Q[H + k, 2 * k] = 0.5, -0.5j
        Q[H - k, 2 * k - 1], Q[H - k, 2 * k] = 0.5, 0.5j
    return Q


class CrossingSearch(ZeroCrossingQuadrature):
    """The zero search of :class:`hbcont.hb.polynomial_force.PiecewisePolynomialForce` (module docstring).

    Subclasses :class:`~hbcont.hb.zero_crossing.ZeroCrossingQuadrature` for its safeguarded
    Newton (the fallback) and its pair search, and for the protocol methods.

    Parameters
    ----------
    basis : HarmonicBasis
        H and the grid that brackets the zeros (as for the Gauss–Jacobi quadrature).
    law : PowerLaw
    options : HBOptions
        ``closed_form_zero_tol``, ``closed_form_polish`` and the fallback's ``zero_iterations``, ``zero_step``.
    L : int
        Highest n of ``cos n t, sin n t`` in the cosine matrix the closed form needs.
    """

    def __init__(self, basis: HarmonicBasis, law, options: HBOptions, L: int):
        self.basis, self.law, self.options = basis, law, options
        self.newton_iterations = options.zero_iterations
        H, n, N = basis.H, basis.size, basis.N
        self._L = L
        self._grid = basis.theta
        self._h = h = TWO_PI / N
        self._hh2 = 0.5 * h * h
        self._next = (np.arange(N) + 1) % N
        self._k2 = (basis.k * basis.k).astype(float)
        self._k4 = self._k2 * self._k2
        Q = complex_coefficients(H)
        Qri = np.empty((2 * n, n))
        Qri[0::2], Qri[1::2] = Q.real, Q.imag
        Xc = np.zeros((2, 2 * L, n))
        for k in range(1, H + 1):
            Xc[0, k - 1, 2 * k - 1] = 1.0            # u = a0 + sum a_k cos + b_k sin
            Xc[0, L + k - 1, 2 * k] = 1.0
            Xc[1, k - 1, 2 * k] = k                  # u' = sum k b_k cos - k a_k sin
            Xc[1, L + k - 1, 2 * k - 1] = -k
        Eext = basis.synthesis(TWO_PI * np.arange(N + 1) / N)
        Eext[N] = Eext[0]
        UV = np.empty((2 * (N + 1), n))
        UV[0::2], UV[1::2] = Eext, Eext @ basis.D
        # y = B x: [Re c_j, Im c_j interleaved | Xc (2 x 2L) | x | u_j, u'_j interleaved, j = 0..N]
        self._B = np.ascontiguousarray(np.vstack([Qri, Xc.reshape(4 * L, n), np.eye(n), UV]))
        self._y = y = np.empty(self._B.shape[0])
        self._n = n
        o = 2 * n
        self._cfull = y[:o].view(complex)
        self._Xc = y[o:o + 4 * L].reshape(2, 2 * L)
        o += 4 * L
        self._xuv = y[o:]
        uv = y[o + n:]
        self._uext, self._vext = uv[0::2], uv[1::2]
        self._W4 = np.lib.stride_tricks.as_strided(uv, shape=(N, 4), strides=(2 * y.itemsize, y.itemsize))
        nn = np.arange(1, L + 1, dtype=float)
        self._rows = np.concatenate([nn, nn])[:, None]                       # [cos n t ; sin n t]
        self._offs = np.concatenate([np.zeros(L), np.full(L, -0.5 * np.pi)])[:, None]
        self._RO = np.hstack([self._rows, self._offs])                       # arg = RO @ [t; 1]

    def cosines(self, t, L: int | None = None) -> np.ndarray:
        """``[cos n t ; sin n t]``, n = 1..L, as one (2L, Z) matrix (``sin = cos(. - pi/2)``).

        Parameters
        ----------
        t : (Z,) array
            Phases [rad].
        L : int, optional
            Highest n (default: the search's own L).

        Returns
        -------
        (2L, Z) array
        """
        if L is None or L == self._L:
            return np.cos(self._rows * t + self._offs)
        nn = np.arange(1, L + 1, dtype=float)
        offs = np.concatenate([np.zeros(L), np.full(L, -0.5 * np.pi)])[:, None]
        return np.cos(np.concatenate([nn, nn])[:, None] * t + offs)

    def crossings(self, x):
        """Zero crossings of u = S(theta) x, and what the closed form of sign(u) needs.

        Fills the buffer ``y = B x`` (complex coefficients of u for the caller).

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients of u.

        Returns
        -------
        (t, d, sigma0, C, s)
            t the crossings (unsorted, each inside its grid cell; None when u is one-signed),
            d the jumps of sign(u) there (+-2), ``sigma0 = s(0) - sum d t / (2 pi)`` with
            s(0) = sign u(0) (the mean of sign u), C = :meth:`cosines` of t, s the pending
            Newton correction (list, or None).
        """
        y = self._y
        np.dot(self._B, x, out=y)
        P = self._uext > 0
        cells = (P[1:] != P[:-1]).nonzero()[0]
        s0 = 1.0 if P[0] else -1.0
        A = np.abs(self._xuv)                                   # |x|, |u_j|, |u'_j|
        M2 = float(self._k2 @ A[:self._n])                      # max |u''| <= sum k^2 |x_k|
        if float(A[self._n::2].min()) <= self._hh2 * M2 and self._may_hide_pair(A, M2):
            out = self._crossings_hidden(x, cells, s0)
            if out is not None:
                return out
        if cells.size == 0:
            return None, None, s0, None, None
        T, D, LO = self._starts(cells)
        out = self._polish(x, T, D, LO, s0)
        if out is not None:
            return out
        lo, d = np.array(LO), np.array(D)                       # fallback: safeguarded Newton, same brackets
        h = self._h
        ua = self._uext[cells]
        t0 = lo - h * ua / (self._uext[cells + 1] - ua)
        t = self._refine(x, self.basis.D @ x, lo, lo + h, d < 0, t0)
        return t, d, s0 - float(d @ t) / TWO_PI, self.cosines(t), None

    def _starts(self, cells):
        """Root of the cubic Hermite interpolant of (u, u') in each sign-change cell (two Halley steps)."""
        h = self._h
        T, D, LO = [], [], []
        for j, (ua, va, ub, vb) in zip(cells.tolist(), self._W4[cells].tolist()):
            va *= h
            vb *= h
            tau = tl = ua / (ua - ub)
            c2 = 3.0 * (ub - ua) - 2.0 * va - vb
            c3 = 2.0 * (ua - ub) + va + vb
            for _ in range(2):
                p = ua + tau * (va + tau * (c2 + tau * c3))
                dp = va + tau * (2.0 * c2 + 3.0 * tau * c3)
                den = 2.0 * dp * dp - 2.0 * p * (c2 + 3.0 * tau * c3)
                if den == 0.0:
                    break
                tau -= 2.0 * p * dp / den
            if not 0.0 <= tau <= 1.0:
                tau = tl
            lo = j * h
            LO.append(lo)
            T.append(lo + h * tau)
            D.append(-2.0 if ua > 0 else 2.0)
        return T, D, LO

    def _polish(self, x, T, D, LO, s0):
        """Newton steps from the cosine matrix until every step is below the tolerance; None on failure."""
        RO, Xc, h = self._RO, self._Xc, self._h
        a0 = float(x[0])
        tol = self.options.closed_form_zero_tol
        slack = BRACKET_SLACK * h
        ones = [1.0] * len(T)
        for _ in range(self.options.closed_form_polish):
            t1 = np.array((T, ones))
            C = np.cos(RO @ t1)
            r0, r1 = (Xc @ C).tolist()                          # u - a0, u' at t
            if 0.0 in r1:
                return None
            S = [(u0 + a0) / du for u0, du in zip(r0, r1)]
            if not all(lo - slack <= ti <= lo + h + slack for lo, ti in zip(LO, T)):
                return None
            if max(abs(s) for s in S) <= tol:
                sig0 = s0 - sum(di * ti for di, ti in zip(D, T)) / TWO_PI
                return t1[0], np.array(D), sig0, C, S
            T = [ti - s for ti, s in zip(T, S)]
        return None

    def _may_hide_pair(self, A, M2):
        """Can a grid cell hide a zero pair?  False only when that is certain (module docstring).

        The library examines every cell where u' changes sign, u does not and
        min(|u_j|, |u_j+1|) <= h^2 max|u''| / 2; for those cells the extremum of the cubic
        Hermite interpolant decides when it keeps its sign by more than its error bound.
        """
        n, h = self._n, self._h
        bound = self._hh2 * M2
        small = (A[n::2] <= bound).nonzero()[0]
        U, V = self._uext.tolist(), self._vext.tolist()
        N = len(U) - 1
        eps = None
        seen = set()
        for j in small.tolist():
            for cell in ((j - 1) % N, j % N):
                if cell in seen:
                    continue
                seen.add(cell)
                ua, ub, va, vb = U[cell], U[cell + 1], V[cell], V[cell + 1]
                if (ua > 0) != (ub > 0) or (va > 0) == (vb > 0) or min(abs(ua), abs(ub)) > bound:
                    continue
                if eps is None:
                    eps = float(self._k4 @ A[:n]) * h ** 4 / HERMITE_ERROR_DENOMINATOR
                if _cubic_minimum(ua, ub, va * h, vb * h) <= eps + CERTIFICATE_ROUNDING * (
                        abs(ua) + abs(ub) + abs(va) + abs(vb)):
                    return True
        return False

    def _crossings_hidden(self, x, cells, s0):
        """The library's pair search (u close to zero between samples); None when no cell hides a pair."""
        b, h, nxt = self.basis, self._h, self._next
        uext, vext = self._uext, self._vext
        u, v = uext[:-1].copy(), vext[:-1].copy()
        pos = u > 0
        vpos = v > 0
        hidden = np.flatnonzero((pos == pos[nxt]) & (vpos != vpos[nxt]))
        if hidden.size:
            bound = 0.5 * float(self._k2 @ np.abs(x)) * h * h
            hidden = hidden[np.minimum(np.abs(u[hidden]), np.abs(u[nxt][hidden])) <= bound]
        if hidden.size == 0:
            return None
        dx = b.D @ x
        hlo = self._grid[hidden]
        te = self._refine(dx, b.D @ dx, hlo, hlo + h, v[hidden] > 0, hlo + 0.5 * h)
        split = (b.synthesis(te) @ x) * u[hidden] < 0
        if not split.any():
            return None
        hlo, te, hpos = hlo[split], te[split], pos[hidden][split]
        lo = self._grid[cells]
        ua, ub = uext[cells], uext[cells + 1]
        a = np.concatenate([lo, hlo, te])
        c = np.concatenate([lo + h, te, hlo + h])
        pos_a = np.concatenate([ua > 0, hpos, ~hpos])
        t0 = np.concatenate([lo + h * ua / (ua - ub), 0.5 * (hlo + te), 0.5 * (te + hlo + h)])
        t = self._refine(x, dx, a, c, pos_a, t0)
        d = np.where(pos_a, -2.0, 2.0)
        return t, d, s0 - float(d @ t) / TWO_PI, self.cosines(t), None

    def zeros(self, x) -> np.ndarray:
        """Sorted zero crossings of u(theta) = S(theta) x in [0, 2 pi), to rounding.

        The set :meth:`hbcont.hb.zero_crossing.ZeroCrossingQuadrature.zeros` finds.

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients of u.

        Returns
        -------
        (z,) array
            The crossing phases [rad], increasing (empty for a one-signed u).
        """
        x = np.asarray(x, dtype=float)
        t, _, _, _, s = self.crossings(x)
        if t is None:
            return np.empty(0)
        if s is not None:
            t = t - np.array(s)
        return np.sort(np.mod(t, TWO_PI))


def _cubic_minimum(ua, ub, va, vb) -> float:
    """Smallest value of s p(tau) on [0, 1], p the cubic Hermite interpolant of (ua, va h), (ub, vb h), s = sign ua."""
    s = 1.0 if ua > 0 else -1.0
    c2 = 3.0 * (ub - ua) - 2.0 * va - vb
    c3 = 2.0 * (ua - ub) + va + vb
    if c3 != 0.0:                                               # extrema: roots of p'(tau)
        disc = c2 * c2 - 3.0 * c3 * va
        r = math.sqrt(disc) if disc > 0.0 else 0.0
        taus = ((-c2 + r) / (3.0 * c3), (-c2 - r) / (3.0 * c3))
    else:
        taus = (-va / (2.0 * c2),) if c2 != 0.0 else ()
    m = min(s * ua, s * ub)
    for tau in taus:
        if 0.0 <= tau <= 1.0:
            m = min(m, s * (ua + tau * (va + tau * (c2 + tau * c3))))
    return m
