"""Multi-harmonic balance of the ship model, condensed onto the isolator.

The hull is linear, so at harmonic k its response to the wave and to the
isolator force is given by the modal receptances H_n(k Omega) (see
:meth:`hbcont.models.ShipModel.receptance`).  With complex harmonics Delta_k of
the relative displacement and F_k of the nondimensional isolator force
``f = 2 eta Delta'|Delta'|^(p-1) + Delta|Delta|^(q-1)`` (eq. 11), the equipment
equation z'' = -f (eq. 10c) and the modal equations (10b) give, for k = 0..H,

    R_k = -(k Omega)^2 Delta_k + D_k(Omega) F_k - delta_k1 Omega^2 w_k = 0,
    D_k = 1 - (k Omega)^2 G(k Omega),   G(w) = sum_n gamma_n W_n(x_c)^2 H_n(w),
    w = sum_n W_n(x_c) H_n(Omega) gQ_n(Omega)     (hull motion at x_c due to the wave alone).

At k = 0 this is F_0 = 0 (no mean isolator force).  The unknowns are the
2H+1 real coefficients of Delta only, whatever the number of hull modes; the
receptance sums cost O(n_modes H) per frequency and are cached per Omega.
At H = 1 with the closed-form force this is eq. (25) of the paper written in
another (equivalent) combination of the same two equations.
"""
from __future__ import annotations

import numpy as np

from ..models.nonlinear import PowerLaw
from ..models.ship import ShipModel
from ..options import HBOptions
from .aft import make_quadrature
from .basis import HarmonicBasis
from .basis import check_period
from .grazing import grazing_notes, ship_monitors
from .first_harmonic import PaperFirstHarmonic
from .ship_variational import ShipVariational


class ShipHarmonicBalance:
    """Residual ``R(x, Omega)`` of the ship condensed onto the isolator, with analytic ``dR/dx`` and ``dR/dOmega``.

    The unknowns x are the 2H+1 real coefficients of Delta; R_k is the residual
    of the module docstring (eqs. 10–11 balanced harmonic by harmonic).
    Implements :class:`hbcont._typing.HarmonicBalance`.

    Parameters
    ----------
    model : ShipModel
    harmonics : int
        H >= 1.
    options : HBOptions
        The sample grid (``time_samples``: it brackets the zero crossings and
        carries the uniform AFT), the quadrature and its nodes, the grazing
        diagnostic.
    period : int
        n >= 1: orbits of period n 2 pi / Omega, expanded in harmonics of the base
        frequency Omega / n (the wave forces harmonic n; H >= n).  Coefficient k is the
        harmonic k Omega / n; with n = 1 the base is Omega itself.

    Attributes
    ----------
    basis : HarmonicBasis
    spring, damper : quadratures
        Of the laws ``Delta|Delta|^(q-1)`` and ``2 eta Delta'|Delta'|^(p-1)`` (eq. 11).
    n_unknowns : int
        2H+1.
    nfev : int
        Residual and linearisation calls so far.

    Examples
    --------
    >>> from hbcont.hb.first_harmonic import PaperFirstHarmonic
    >>> from hbcont.hb.ship_residual import ShipHarmonicBalance
    >>> from hbcont.models.ship import IsolatorParameters, ShipModel
    >>> model = ShipModel.from_parameters(isolator=IsolatorParameters(q=2.0))
    >>> hb = ShipHarmonicBalance(model, 1)
    >>> paper = PaperFirstHarmonic(model)        # at H = 1 the paper's closed form solves the same equations
    >>> [bool(abs(hb.residual(paper.coefficients(X), 0.5)).max() < 1e-12) for X in paper.all_solutions(0.5)]
    [True, True, True]
    """

    def __init__(self, model: ShipModel, harmonics: int, *, options: HBOptions = HBOptions(), period: int = 1):
        self.model = model
        self.harmonics = int(harmonics)
        self.period = check_period(period, self.harmonics)
        self.options = options
        self.basis = HarmonicBasis(self.harmonics, options.samples(self.harmonics))
        b = self.basis
        self.n_unknowns = b.size
        self.spring = make_quadrature(b, PowerLaw(1.0, model.q), options)
        self.damper = make_quadrature(b, PowerLaw(2.0 * model.eta, model.p), options)
        self._variational = ShipVariational(model, b, self.spring, self.damper, self.period)
        self._monitors = ship_monitors(model, b, self.spring, self.damper, self.period)
        self._kk = b.k.astype(float) / self.period          # frequency / Omega per coefficient
        self._kh = np.arange(b.H + 1, dtype=float) / self.period
        self._gW2 = model.gamma * model.Wc ** 2
        self._cache_omega = None
        self.nfev = 0

    # ------------------------------------------------------------ linear part
    def _linear(self, Omega):
        """Per-Omega pieces: s, D (complex per harmonic), wave vector, and their derivatives."""
        if self._cache_omega == Omega:
            return self._cache
        m = self.model
        kh = self._kh
        w = kh * Omega
        Hn = m.receptance(w)                              # (H+1, n)
        G = Hn @ self._gW2
        dH = Hn * Hn * (2.0 * w[:, None] - 1j * m.two_zeta_Xi)   # dH/dw
        dG = dH @ self._gW2
        D = 1.0 - w * w * G
        dD = -2.0 * kh * w * G - w * w * kh * dG             # d/dOmega
        gQ = m.wave_force(Omega)
        dgQ = m.wave_force_derivative(Omega)
        n = self.period                                     # the wave acts at harmonic n of Omega / n
        ww = np.sum(m.Wc * Hn[n] * gQ)
        dww = np.sum(m.Wc * (dH[n] * gQ + Hn[n] * dgQ))
        e = np.zeros(self.n_unknowns)
        de = np.zeros(self.n_unknowns)
        e1 = Omega ** 2 * ww
        de1 = 2.0 * Omega * ww + Omega ** 2 * dww
        e[2 * n - 1], e[2 * n] = e1.real, -e1.imag
        de[2 * n - 1], de[2 * n] = de1.real, -de1.imag
        s = -(self._kk * Omega) ** 2
        ds = -2.0 * self._kk ** 2 * Omega
        self._cache = (s, ds, D, dD, e, de)
        self._cache_omega = Omega
        return self._cache

    @staticmethod
    def _apply(D, F):
        """Multiply harmonic k of the real coefficient rows of F by the complex D_k."""
        out = np.empty_like(F)
        out[0] = D[0].real * F[0]
        Dr = D[1:].real
        Di = D[1:].imag
        if F.ndim == 2:
            Dr = Dr[:, None]
            Di = Di[:, None]
        a, b = F[1::2], F[2::2]
        out[1::2] = Dr * a + Di * b
        out[2::2] = -Di * a + Dr * b
        return out

    # ------------------------------------------------------------ nonlinear part
    def force(self, x, Omega, jacobian: bool = True):
        """Coefficients of the nondimensional isolator force f (eq. 11) and its derivatives.

        The velocity is Delta' = (Omega / n) dDelta/dtheta (harmonics of the base frequency Omega / n).

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of the relative displacement Delta / a.
        Omega : float
            Nondimensional encounter frequency omega_e / Omega0.
        jacobian : bool
            Also return the derivatives (default True).

        Returns
        -------
        (F, J, dF)
            F (2H+1,) the real coefficients of f, J = dF/dx (2H+1, 2H+1) and
            dF = dF/dOmega (2H+1,); J and dF are None when ``jacobian`` is False.
        """
        wb = Omega / self.period
        v = wb * (self.basis.D @ x)
        Fq, Jq = self.spring.evaluate(x, jacobian)
        Fp, Jp = self.damper.evaluate(v, jacobian)
        F = Fq + Fp
        if not jacobian:
            return F, None, None
        Dx = self.basis.D @ x
        J = Jq + wb * (Jp @ self.basis.D)
        dF = Jp @ Dx / self.period
        return F, J, dF

    # ------------------------------------------------------------ protocol
    def residual(self, x, Omega):
        """The harmonic-balance residual R(x, Omega) (module docstring, eqs. 10–11).

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of the relative displacement Delta / a.
        Omega : float
            Nondimensional encounter frequency omega_e / Omega0.

        Returns
        -------
        array, the shape of ``x``
        """
        self.nfev += 1
        x = np.asarray(x, dtype=float)
        s, _, D, _, e, _ = self._linear(Omega)
        F, _, _ = self.force(x, Omega, jacobian=False)
        return s * x + self._apply(D, F) - e

    def linearize(self, x, Omega, need_lambda: bool = True):
        """``(R, dR/dx, dR/dOmega)`` at (x, Omega), all analytic.

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of the relative displacement Delta / a.
        Omega : float
            Nondimensional encounter frequency omega_e / Omega0.
        need_lambda : bool
            Also compute dR/dOmega (default True).

        Returns
        -------
        (R, J, dR)
            R (n,), J = dR/dx (n, n) and dR = dR/dOmega (n,), or None when
            ``need_lambda`` is False; n = ``n_unknowns``.
        """
        self.nfev += 1
        x = np.asarray(x, dtype=float)
        s, ds, D, dD, e, de = self._linear(Omega)
        F, JF, dF = self.force(x, Omega)
        r = s * x + self._apply(D, F) - e
        J = self._apply(D, JF)
        J[np.diag_indices_from(J)] += s
        if not need_lambda:
            return r, J, None
        dr = ds * x + self._apply(dD, F) + self._apply(D, dF) - de
        return r, J, dr

    def initial_guess(self, Omega):
        """Linear response with the isolator replaced by unit stiffness and damping 2 eta.

        Parameters
        ----------
        Omega : float
            Nondimensional encounter frequency omega_e / Omega0.

        Returns
        -------
        (2H+1,) array
            Harmonic n (the forcing frequency) of Delta of the linearised (p = q = 1) model; the others zero.
        """
        s, _, D, _, e, _ = self._linear(Omega)
        n = self.period
        x = np.zeros(self.n_unknowns)
        Z = -Omega ** 2 + D[n] * (1.0 + 2j * self.model.eta * Omega)
        d1 = complex(e[2 * n - 1], -e[2 * n]) / Z
        x[2 * n - 1], x[2 * n] = d1.real, -d1.imag
        return x

    def candidate_starts(self, Omega):
        """Start values at Omega: the linear start, then every first-harmonic solution lifted to H harmonics.

        The first-harmonic solutions are those of the paper's closed form
        (:meth:`~hbcont.hb.first_harmonic.PaperFirstHarmonic.all_solutions`), computed
        only when the generator gets that far.  For period n they sit at harmonic n (they are
        period-1 orbits, from which Newton reaches a period-n one only where the two branches meet).

        Parameters
        ----------
        Omega : float
            Nondimensional encounter frequency omega_e / Omega0.

        Yields
        ------
        (2H+1,) array
        """
        n = self.period
        yield self.initial_guess(Omega)
        for X in PaperFirstHarmonic(self.model).all_solutions(Omega):
            x = np.zeros(self.n_unknowns)
            x[2 * n - 1], x[2 * n] = X[0], -X[1]
            yield x

    # ------------------------------------------------------------ stability
    def variational_system(self, x, Omega, m_max: int | None = None, mode_cutoff: float | None = None):
        """The linearised equations of motion about the orbit x (for Hill's method and the monodromy).

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of the relative displacement Delta / a.
        Omega : float
            Nondimensional encounter frequency omega_e / Omega0.
        m_max : int, optional
            Highest Fourier coefficient of the periodic coefficients kept (default 2H).
        mode_cutoff : float, optional
            Keep only the hull modes with ``Xi_n <= mode_cutoff * max((H + 1) Omega, 1)``
            (and always heave and pitch); None keeps every mode.

        Returns
        -------
        PeriodicLinearSystem
            ``s' = A(t) s`` with state ``[Delta, q_kept, Delta', q_kept']``
            (:mod:`hbcont.hb.ship_variational`); period 2 pi / Omega.
        """
        return self._variational.system(x, Omega, m_max, mode_cutoff)

    def variational_systems(self, xs, Omegas, m_max: int | None = None, mode_cutoff: float | None = None) -> list:
        """:meth:`variational_system` of many orbits (one after the other: the kept modes depend on Omega).

        Parameters
        ----------
        xs : sequence of (2H+1,) array
        Omegas : sequence of float
            Nondimensional encounter frequency omega_e / Omega0.
        m_max : int, optional
            Highest Fourier coefficient kept (default 2H).
        mode_cutoff : float, optional
            As for :meth:`variational_system`.

        Returns
        -------
        list of PeriodicLinearSystem
            One per orbit, in order.
        """
        return [self.variational_system(x, w, m_max, mode_cutoff) for x, w in zip(xs, Omegas)]

    def grazing(self, x, Omega) -> list:
        """Notes on the isolator laws with exponent < 1 grazing zero at x (:func:`~hbcont.hb.grazing.grazing_notes`).

        Parameters
        ----------
        x : (2H+1,) array
        Omega : float

        Returns
        -------
        list of str
        """
        return grazing_notes(self._monitors, x, Omega, self.options)

    def grazing_monitors(self):
        """The :class:`~hbcont.hb.grazing.LawMonitor` of the spring (q < 1) and the damper (p < 1) (a list)."""
        return list(self._monitors)

    # ------------------------------------------------------------ results
    def to_harmonics(self, x, Omega):
        """Complex harmonics (Delta_k, F_k), k = 0..H, of the relative displacement and the isolator force.

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of the relative displacement Delta / a.
        Omega : float
            Nondimensional encounter frequency omega_e / Omega0.

        Returns
        -------
        (delta, force)
            Two (H+1,) complex arrays (``u = Re sum_k U_k e^{i k Omega T}``).
        """
        F, _, _ = self.force(np.asarray(x, dtype=float), Omega, jacobian=False)
        return HarmonicBasis.to_complex(np.asarray(x)), HarmonicBasis.to_complex(F)

    def linear_response(self, x, Omega):
        """Complex harmonics of the hull's modal coordinates (the model's receptances).

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of the relative displacement Delta / a.
        Omega : float
            Nondimensional encounter frequency omega_e / Omega0.

        Returns
        -------
        (H+1, n_modes) complex array
            q_nk of :meth:`hbcont.models.ship.ShipModel.modal_response`.
        """
        _, force = self.to_harmonics(x, Omega)
        return self.model.modal_response(Omega, force, self.period)

    def coefficients(self, x):
        """The stored coefficients of a solution: x itself.

        Parameters
        ----------
        x : (2H+1,) array
            The unknowns (real coefficients ``[a0, a1, b1, ..., aH, bH]`` per coordinate).

        Returns
        -------
        (2H+1,) array
        """
        return np.asarray(x, dtype=float)

    def from_coefficients(self, c):
        """Inverse of :meth:`coefficients` (the identity).

        Parameters
        ----------
        c : (2H+1,) array

        Returns
        -------
        (2H+1,) array
        """
        return np.asarray(c, dtype=float)
