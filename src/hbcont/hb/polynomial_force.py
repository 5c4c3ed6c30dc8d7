"""Closed-form Fourier coefficients of ``f(u) = c u|u|^(e-1)`` for even integer exponents e (no quadrature).

For even e, ``f = c sigma u^e`` and ``f' = c e sigma u^(e-1)`` with ``sigma = sign u``, a step
function that jumps by ``d_i = +-2`` at the zero crossings t_i of u.  Its two-sided Fourier
coefficients are exact in closed form (the t_i need no ordering),

    sigma_n = sum_i d_i e^{-i n t_i} / (2 pi i n)   (n != 0),     sigma_0 = s(0) - sum_i d_i t_i / (2 pi),

(t_i in [0, 2 pi], s(0) the sign of u at theta = 0), and u^e, u^(e-1) are trigonometric
polynomials whose coefficients g_j, g'_j are exact discrete convolutions of those of u.
The product of a step function and a trigonometric polynomial has the discrete convolution
of the two sequences as its coefficients, hence exactly

    F^_m = (1/2pi) int f e^{-i m theta} dtheta = c sum_j sigma_{m-j} g_j,        m = 0..H,
    h_m  = (1/2pi) int f' e^{-i m theta} dtheta = c e sum_j sigma_{m-j} g'_j,   m = 0..2H,

and ``J = dF/dx`` is a fixed map of Re h, Im h (no boundary terms: f vanishes at the moving
zeros).  Only |n| <= (e + 1) H of sigma is needed for F and for h up to 2H.  The zero crossings
come from :class:`hbcont.hb.crossings.CrossingSearch` (the zero set of the Gauss–Jacobi
quadrature); this is exact to rounding where the Gauss–Jacobi quadrature converges
spectrally.  Odd integer exponents are polynomials (the minimal uniform AFT is exact);
non-integer exponents need :class:`hbcont.hb.zero_crossing.ZeroCrossingQuadrature`.
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..options import HBOptions
from .basis import HarmonicBasis
from .crossings import TWO_PI, CrossingSearch

#: weights of the gathered Jacobian entries: J = w[a] hv[iA] + w[b] hv[iB] with w in {1, -1, 2, -2, 0}
JACOBIAN_WEIGHTS = (1.0, -1.0, 2.0, -2.0, 0.0)


def is_even_integer(e) -> bool:
    """True for an even integer exponent e >= 2 (where the closed form applies).

    Parameters
    ----------
    e : float

    Returns
    -------
    bool
    """
    e = float(e)
    return e.is_integer() and e >= 2 and int(e) % 2 == 0


def jacobian_map(H: int):
    """Index and weight maps with ``J[r, s] = cA hv[iA] + cB hv[iB]``, hv = [Re h0, Im h0, Re h1, Im h1, ...].

    From ``dF^_m / dc_l = h_{m-l}`` (h_{-m} = conj h_m): J[0,0] = Re h0, J[0,a_l] = Re h_l,
    J[0,b_l] = -Im h_l, J[a_k,0] = 2 Re h_k, J[a_k,a_l] = Re(h_{k-l} + h_{k+l}),
    J[a_k,b_l] = Im(h_{k-l} - h_{k+l}), J[b_k,0] = -2 Im h_k, J[b_k,a_l] = -Im(h_{k-l} + h_{k+l}),
    J[b_k,b_l] = Re(h_{k-l} - h_{k+l}).

    Parameters
    ----------
    H : int
        Highest harmonic.

    Returns
    -------
    (iA, cA, iB, cB)
        (2H+1, 2H+1) index arrays into hv and weights in {0, +-1, +-2}.
    """
    n = 2 * H + 1
    iA, iB = np.zeros((n, n), dtype=np.intp), np.zeros((n, n), dtype=np.intp)
    cA, cB = np.zeros((n, n)), np.zeros((n, n))

    def re(m):
        return 1.0, 2 * abs(m)

    def im(m):                                   # Im h_m = sign(m) Im h_|m|
        return float(np.sign(m)), 2 * abs(m) + 1

    for r in range(n):
        k, tr = (r + 1) // 2, "0" if r == 0 else ("a" if r % 2 else "b")
        for s in range(n):
            l, ts = (s + 1) // 2, "0" if s == 0 else ("a" if s % 2 else "b")
            if tr == "0":
                terms = {"0": [(1.0, re(0))], "a": [(1.0, re(l))], "b": [(-1.0, im(l))]}[ts]
            elif tr == "a":
                terms = {"0": [(2.0, re(k))], "a": [(1.0, re(k - l)), (1.0, re(k + l))],
                         "b": [(1.0, im(k - l)), (-1.0, im(k + l))]}[ts]
            else:
                terms = {"0": [(-2.0, im(k))], "a": [(-1.0, im(k - l)), (-1.0, im(k + l))],
                         "b": [(1.0, re(k - l)), (-1.0, re(k + l))]}[ts]
            w, (sg, i) = terms[0]
            cA[r, s], iA[r, s] = w * sg, i
            if len(terms) > 1:
                w, (sg, i) = terms[1]
                cB[r, s], iB[r, s] = w * sg, i
    return iA, cA, iB, cB


class PiecewisePolynomialForce(CrossingSearch):
    """Exact F, dF/dx and derivative harmonics of ``c u|u|^(e-1)`` for an even integer exponent e.

    Same methods as :class:`hbcont.hb.zero_crossing.ZeroCrossingQuadrature`
    (:class:`hbcont._typing.Quadrature`), chosen by :func:`hbcont.hb.aft.make_quadrature`
    for ``quadrature="auto"`` (or ``"closed-form"``).  Not re-entrant (work buffers).

    Parameters
    ----------
    basis : HarmonicBasis
        H, and the grid that brackets the zero crossings.
    law : PowerLaw
        With an even integer exponent (2, 4, ...).
    options : HBOptions
        The zero search (:class:`hbcont.hb.crossings.CrossingSearch`).

    Raises
    ------
    InputError
        For an exponent that is not an even integer.

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.hb.basis import HarmonicBasis
    >>> from hbcont.hb.polynomial_force import PiecewisePolynomialForce
    >>> from hbcont.hb.first_harmonic import power_law_lambda
    >>> from hbcont.models.nonlinear import PowerLaw
    >>> quad = PiecewisePolynomialForce(HarmonicBasis(3), PowerLaw(1.0, 2.0))
    >>> F, J = quad.evaluate(np.array([0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]))    # cos|cos|: 8 / (3 pi) cos + ...
    >>> bool(abs(F[1] - power_law_lambda(2.0)) < 1e-15), bool(abs(F[5] - 8.0 / (15.0 * np.pi)) < 1e-15)
    (True, True)
    """

    def __init__(self, basis: HarmonicBasis, law, options: HBOptions = HBOptions()):
        if not is_even_integer(law.exponent):
            raise InputError("quadrature", "closed-form",
                             f"the closed form needs an even integer exponent, not {law.exponent:g}; use "
                             "'zero-crossing'")
        e = int(law.exponent)
        H, n = basis.H, basis.size
        super().__init__(basis, law, options, (e + 1) * H)
        self.e, self.c, self.H = e, float(law.coefficient), H
        L = self._L
        jF = np.arange(-e * H, e * H + 1)
        self._idxF = (basis.k[:, None] - jF[None, :] + L).astype(np.intp)
        wF = np.full(n, 2.0 + 0j)
        wF[0] = 1.0
        wF[2::2] = 2.0j                          # Re(2i z) = -2 Im z
        self._wF = self.c * wF
        self._jJ = np.arange(-(e - 1) * H, (e - 1) * H + 1)
        self._idxJ = (np.arange(2 * H + 1)[:, None] - self._jJ[None, :] + L).astype(np.intp)
        iA, cA, iB, cB = jacobian_map(H)
        row = {w: i for i, w in enumerate(JACOBIAN_WEIGHTS)}
        nh = 2 * (2 * H + 1)
        self._w5 = (self.c * e) * np.array(JACOBIAN_WEIGHTS)
        self._jA = (np.vectorize(row.get)(cA) * nh + iA).astype(np.intp)
        self._jB = (np.vectorize(row.get)(cB) * nh + iB).astype(np.intp)
        self._sigma_maps = {}
        self._dh_maps = {}

    def _sigma_map(self, L):
        """Constants and buffers that turn (t, d, sigma_0) into sigma_n, n = -L..L (cached per L)."""
        mp = self._sigma_maps.get(L)
        if mp is None:
            m = np.arange(-L, L + 1)
            a = np.abs(m)
            inv = -1.0 / (TWO_PI * np.where(m == 0, 1, m))                 # -1 / (2 pi n)
            gidx = np.empty(2 * (2 * L + 1), dtype=np.intp)
            gcoef = np.empty(2 * (2 * L + 1))
            gidx[0::2] = np.where(m == 0, 2 * L, L + a - 1)                 # Re sigma_n = -S_|n| / (2 pi |n|)
            gcoef[0::2] = np.where(m == 0, 1.0, -np.abs(inv))
            gidx[1::2] = np.where(m == 0, 2 * L, a - 1)                     # Im sigma_n = -C_|n| / (2 pi n)
            gcoef[1::2] = np.where(m == 0, 0.0, inv)
            ext = np.empty(2 * L + 1)                                       # [C_1..C_L, S_1..S_L, sigma_0]
            Sr = np.empty(2 * (2 * L + 1))
            mp = (gidx, gcoef, ext, ext[:2 * L], Sr, Sr.view(complex))
            self._sigma_maps[L] = mp
        return mp

    def _sigma(self, x, L):
        """Two-sided coefficients sigma_n of sign(u), n = -L..L, as a buffer view (fills y = B x)."""
        gidx, gcoef, ext, ext_cs, Sr, S = self._sigma_map(L)
        t, d, sig0, C, _ = self.crossings(x)
        if t is None:                                           # one-signed: sigma = const
            Sr.fill(0.0)
            Sr[2 * L] = sig0
            return S
        if L != self._L:
            C = self.cosines(t, L)
        np.matmul(C, d, out=ext_cs)                             # [sum d cos n t ; sum d sin n t]
        ext[2 * L] = sig0
        np.multiply(ext[gidx], gcoef, out=Sr)
        return S

    def _powers(self):
        """Two-sided coefficients of u^e and u^(e-1), exact convolutions of the buffer's c_j."""
        c1 = self._cfull
        if self.e == 2:
            return np.convolve(c1, c1), c1
        p, prev = c1, c1
        for _ in range(self.e - 1):
            prev = p
            p = np.convolve(p, c1)
        return p, prev

    def evaluate(self, x, jacobian: bool = True):
        """Fourier coefficients of f(u(theta)) and their Jacobian, in closed form (module docstring).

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
        S = self._sigma(x, self._L)
        g, g1 = self._powers()
        F = np.ascontiguousarray((self._wF * (S[self._idxF] @ g)).real)
        if not jacobian:
            return F, None
        hv = (S[self._idxJ] @ g1).view(float)                  # h_m / (c e), m = 0..2H
        V = np.multiply.outer(self._w5, hv).ravel()
        return F, V[self._jA] + V[self._jB]

    def derivative_harmonics(self, x, m_max: int) -> np.ndarray:
        """Complex h_m = (1/2pi) int f'(u(theta)) e^{-i m theta} dtheta, m = 0..m_max, exact for every m_max.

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
        mp = self._dh_maps.get(m_max)
        if mp is None:
            L = max(self._L, m_max + (self.e - 1) * self.H)
            mp = (L, (np.arange(m_max + 1)[:, None] - self._jJ[None, :] + L).astype(np.intp))
            self._dh_maps[m_max] = mp
        L, idx = mp
        S = self._sigma(x, L)
        _, g1 = self._powers()
        return (self.c * self.e) * (S[idx] @ g1)
