"""Dry modes of a uniform free–free Euler–Bernoulli beam (paper section 3.1).

The modes are ``W0 = 1`` (heave), ``W1 = 2x/L - 1`` (pitch) and, for n >= 2,

    W_n(x) = cosh(b x) + cos(b x) + alpha_n (sinh(b x) + sin(b x)),
    alpha_n = -(cosh(bL) - cos(bL)) / (sinh(bL) - sin(bL)),

with ``b = beta_n`` the roots of ``cos(bL) cosh(bL) = 1``.  This is the
corrected form of the paper's eqs. (7b,c): as printed, (7b) has
``sinh - sin`` and (7c) ``sinh + sin``, which violates ``W'''(0) = 0``
(see ``docs/theory.md``).

For large ``bL`` (hundreds of modes) ``cosh(bL)`` overflows, so every
expression is evaluated in the equivalent stable form

    W_n(x) = A e^{-b(L-x)} + B e^{-b x} + cos(b x) + alpha_n sin(b x),
    A = (1 + alpha_n) e^{bL} / 2,   B = (1 - alpha_n) / 2,

in which every exponential is at most one.  Lengths are in metres; ``W`` is
dimensionless with ``int_0^L W_n^2 dx = L`` for the elastic modes.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq


#: Brent tolerances of the roots of cos x cosh x = 1 (machine precision)
ROOT_XTOL = 1e-15
ROOT_RTOL = 4 * np.finfo(float).eps
#: below this |theta| the pitch-moment integral is taken from its Taylor series ...
SERIES_BELOW = 1e-3
#: ... i theta / 6 - i theta^3 / 240 + i theta^5 / 26880 (times e^{i theta/2}): (power, denominator)
PITCH_SERIES = ((1, 6.0), (3, -240.0), (5, 26880.0))

def free_free_roots(count: int) -> np.ndarray:
    """First ``count`` positive roots ``x = beta_n L`` of ``cos x cosh x = 1`` (eq. 7a).

    Root ``j`` (j = 1, 2, ...) lies in ``(j pi, (j+1) pi)``; it is found by
    Brent's method on the overflow-free form ``cos x - 1/cosh x`` to full
    double precision.

    Parameters
    ----------
    count : int
        Number of roots (elastic modes), >= 0.

    Returns
    -------
    (count,) array
        The dimensionless roots beta_n L, increasing (4.7300, 7.8532, 10.9956, ...).

    Raises
    ------
    ValueError
        For ``count < 0``.

    Examples
    --------
    >>> from hbcont.models.beam import free_free_roots
    >>> free_free_roots(3).round(4)
    array([ 4.73  ,  7.8532, 10.9956])
    """
    if count < 0:
        raise ValueError(f"count: {count!r} is not allowed; use an integer >= 0")
    roots = np.empty(count)
    for j in range(1, count + 1):
        roots[j - 1] = brentq(
            lambda x: np.cos(x) - 2.0 * np.exp(-x) / (1.0 + np.exp(-2.0 * x)),
            j * np.pi,
            (j + 1) * np.pi,
            xtol=ROOT_XTOL,
            rtol=ROOT_RTOL,
        )
    return roots


def _sinc_exp(theta: np.ndarray) -> np.ndarray:
    """``(exp(i theta) - 1) / (i theta)``, finite (= 1) at ``theta = 0``."""
    return np.exp(0.5j * theta) * np.sinc(theta / (2.0 * np.pi))


@dataclass(frozen=True)
class FreeFreeBeamModes:
    """Heave, pitch and ``n_elastic`` elastic dry modes of a uniform free–free beam of length L.

    Parameters
    ----------
    length : float
        Beam length L [m], > 0.
    n_elastic : int
        Elastic modes besides heave and pitch, >= 0.

    Attributes
    ----------
    n_modes : int
        ``n_elastic + 2``; the mode order is heave, pitch, then the elastic modes.
    beta : (n_modes,) array
        Wave numbers beta_n [1/m]; zero for the two rigid modes.
    alpha : (n_modes,) array
        Mode coefficients alpha_n (eq. 7c, corrected); zero for rigid modes.

    Raises
    ------
    ValueError
        For ``length <= 0`` or ``n_elastic < 0``.

    Examples
    --------
    >>> from hbcont.models.beam import FreeFreeBeamModes
    >>> modes = FreeFreeBeamModes(143.0, 2)
    >>> modes.n_modes, modes.beta_L.round(4)
    (4, array([0.    , 0.    , 4.73  , 7.8532]))
    >>> modes.shape([0.0, 143.0]).round(6)          # W_n = +-2 at the free ends
    array([[ 1., -1.,  2.,  2.],
           [ 1.,  1.,  2., -2.]])
    """

    length: float
    n_elastic: int

    def __post_init__(self):
        if not self.length > 0:
            raise ValueError(f"length: {self.length!r} is not allowed; use a length > 0")
        if self.n_elastic < 0:
            raise ValueError(f"n_elastic: {self.n_elastic!r} is not allowed; use >= 0")
        bl = free_free_roots(self.n_elastic)
        e = np.exp(-bl)
        s, c = np.sin(bl), np.cos(bl)
        # alpha = -(cosh - cos)/(sinh - sin), both scaled by 2 e^{-bL}
        alpha = -(1.0 + e * e - 2.0 * c * e) / (1.0 - e * e - 2.0 * s * e)
        # A = (1 + alpha) e^{bL} / 2 written without e^{bL}
        amp = (c - s - e) / (1.0 - e * e - 2.0 * s * e)
        object.__setattr__(self, "_bl", bl)
        object.__setattr__(self, "_alpha", alpha)
        object.__setattr__(self, "_A", amp)
        object.__setattr__(self, "_B", 0.5 * (1.0 - alpha))

    @property
    def n_modes(self) -> int:
        """Number of modes, ``n_elastic + 2`` (heave and pitch first)."""
        return self.n_elastic + 2

    @property
    def beta_L(self) -> np.ndarray:
        """Dimensionless roots beta_n L, zero for the rigid modes."""
        return np.concatenate([[0.0, 0.0], self._bl])

    @property
    def beta(self) -> np.ndarray:
        """Wave numbers beta_n = (beta_n L) / L [1/m], zero for the rigid modes, shape (n_modes,)."""
        return self.beta_L / self.length

    @property
    def alpha(self) -> np.ndarray:
        """Mode coefficients alpha_n of the elastic modes (corrected eq. 7c), zero for the rigid modes."""
        return np.concatenate([[0.0, 0.0], self._alpha])

    @property
    def modal_mass_integral(self) -> np.ndarray:
        """``m_n = int_0^L W_n^2 dx`` [m]: L, L/3, then L for every elastic mode."""
        L = self.length
        return np.concatenate([[L, L / 3.0], np.full(self.n_elastic, L)])

    @property
    def curvature_integral(self) -> np.ndarray:
        """``k_n = int_0^L (W_n'')^2 dx = beta_n^4 m_n`` [1/m^3] (eq. 7e)."""
        return self.beta ** 4 * self.modal_mass_integral

    def shape(self, x, derivative: int = 0) -> np.ndarray:
        """Mode shapes W_n(x), or their x-derivatives, at positions ``x``.

        Parameters
        ----------
        x : float or array_like
            Positions along the beam [m], 0 <= x <= L.
        derivative : {0, 1, 2, 3}
            Order of the x-derivative (default 0: the shapes themselves).

        Returns
        -------
        array of shape ``x.shape + (n_modes,)``
            W_n (dimensionless; ``int_0^L W_n^2 dx = L`` for the elastic modes) or its
            derivative [m^-derivative], evaluated in the overflow-free form of the
            module docstring.

        Raises
        ------
        ValueError
            For a derivative order outside 0..3.
        """
        if derivative not in (0, 1, 2, 3):
            raise ValueError(f"derivative: {derivative!r} is not allowed; use 0, 1, 2 or 3")
        x = np.asarray(x, dtype=float)
        L = self.length
        out = np.zeros(x.shape + (self.n_modes,))
        if derivative == 0:
            out[..., 0] = 1.0
            out[..., 1] = 2.0 * x / L - 1.0
        elif derivative == 1:
            out[..., 1] = 2.0 / L
        if self.n_elastic == 0:
            return out
        b = self._bl / L
        bx = x[..., None] * b
        far = self._A * np.exp(-(self._bl - bx))
        near = self._B * np.exp(-bx)
        cs, sn = np.cos(bx), np.sin(bx)
        al = self._alpha
        # d^k/dx^k of [far, near, cos, sin] follows the pattern below
        trig = {0: cs + al * sn, 1: -sn + al * cs, 2: -cs - al * sn, 3: sn - al * cs}
        sign_near = -1.0 if derivative % 2 else 1.0
        out[..., 2:] = b ** derivative * (far + sign_near * near + trig[derivative])
        return out

    def wave_integrals(self, wavenumber: float) -> np.ndarray:
        """``int_0^L W_n(x) exp(-i k x) dx`` [m] in closed form.

        The real part is ``S2_n = int W_n cos(kx) dx`` and minus the imaginary
        part ``S4_n = int W_n sin(kx) dx`` (paper eq. 13b, dimensional).

        Parameters
        ----------
        wavenumber : float
            Wave number k = 2 pi / lambda [1/m].

        Returns
        -------
        (n_modes,) complex array
            ``S2_n - i S4_n`` [m] for every mode.
        """
        k = float(wavenumber)
        L = self.length
        out = np.empty(self.n_modes, dtype=complex)
        th = -k * L
        out[0] = L * _sinc_exp(np.array(th))
        # int (2x/L - 1) e^{i th x/L} dx, from int_0^1 (2u-1) e^{i th u} du
        out[1] = L * _pitch_moment(th)
        if self.n_elastic:
            bl = self._bl
            ik = -1j * k * L  # exponent factor of e^{-ikx}, in units of 1/L
            far = self._A * (np.exp(ik) - np.exp(-bl)) / (bl + ik)
            near = self._B * (1.0 - np.exp(-bl + ik)) / (bl - ik)
            # cos + alpha sin = Re/Im combination of e^{+-i b x}
            ep = _sinc_exp(th + bl)  # int_0^1 e^{i (th + bl) u} du
            em = _sinc_exp(th - bl)
            trig = 0.5 * (ep + em) + self._alpha * (ep - em) / 2j
            out[2:] = L * (far + near + trig)
        return out


def _pitch_moment(theta: float) -> complex:
    """``int_0^1 (2u - 1) exp(i theta u) du``, series-safe near theta = 0."""
    if abs(theta) < SERIES_BELOW:
        # (2u-1) is odd about u = 1/2: the integral is i theta/6 + O(theta^2)
        # e^{i th u} = e^{i th/2} e^{i th (u - 1/2)}; int (2v) e^{i th v} dv on [-1/2, 1/2]
        t = theta
        series = sum(1j * t ** power / denominator for power, denominator in PITCH_SERIES)
        return complex(np.exp(0.5j * t) * series)
    e = np.exp(1j * theta)
    # integrate by parts: int_0^1 (2u-1) e^{i th u} du
    return complex((e + 1.0) / (1j * theta) + 2.0 * (e - 1.0) / theta ** 2)
