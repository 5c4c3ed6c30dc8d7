"""The paper's first-harmonic balance in closed form (eqs. 14–40), misprints corrected.

With ``Delta = Delta1 cos(Omega T + phi)`` the first harmonic of the isolator force (eqs. 16–18) is

    R1 = lambda_q Delta1^q,   R2 = -2 eta Omega^p lambda_p Delta1^p,
    lambda_e = (2 / sqrt(pi)) Gamma(e/2 + 1) / Gamma(e/2 + 3/2),

the same expression for both exponents (the paper prints ``(p/2 + 1)`` instead of
``Gamma(p/2 + 1)`` in lambda_p, which would not give lambda_p = 1 at p = 1).  Eliminating the
modal coordinates (eqs. 21–26) leaves the 2x2 system ``f(Delta1, Omega) X = F(Omega)`` in
``X = (Delta1 cos phi, Delta1 sin phi)``.  :class:`PaperFirstHarmonic` implements it literally
with the paper's 2x2 matrices A_n, B_n, G, I1, I2, so that it is an independent cross-check of
the general harmonic-balance residual; its Newton matrix is eq. (33).
"""
from __future__ import annotations

import numpy as np

from ..models.nonlinear import power_law_lambda
from ..models.ship import ShipModel
from .first_harmonic_scan import I1, I2, all_solutions, consistency
from .ship_variational import ShipVariational


class PaperFirstHarmonic:
    """Residual ``R(X, Omega) = f(Delta1, Omega) X - F(Omega)`` of eq. (25).

    Unknowns ``X = (X1, X2) = (Delta1 cos phi, Delta1 sin phi)`` (eq. 23f); in hbcont's real
    harmonic coefficients (``Delta = a1 cos + b1 sin``) this is ``a1 = X1, b1 = -X2``.  Implements
    :class:`hbcont._typing.HarmonicBalance` with the paper's 2x2 matrices, so that it is an
    independent cross-check of :class:`~hbcont.hb.ship_residual.ShipHarmonicBalance` at H = 1.

    Parameters
    ----------
    model : ShipModel

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.hb.first_harmonic import PaperFirstHarmonic
    >>> from hbcont.models.ship import IsolatorParameters, ShipModel
    >>> paper = PaperFirstHarmonic(ShipModel.from_parameters(isolator=IsolatorParameters(q=2.0)))
    >>> [round(float(np.hypot(*X)), 4) for X in paper.all_solutions(0.5)]   # three coexisting amplitudes Delta1
    [0.0299, 0.2659, 0.3176]
    """

    n_unknowns = 2
    harmonics = 1
    period = 1

    def __init__(self, model: ShipModel):
        self.model = model
        self.lam_q = power_law_lambda(model.q)
        self.lam_p = power_law_lambda(model.p)
        self._gW = model.gamma * model.Wc  # alpha_n / lambda_q
        self.nfev = 0
        self._hb = None

    # ------------------------------------------------------------ pieces
    def _A_inv(self, Omega):
        """A_n^{-1} (eq. 23a) and its Omega-derivative, shape (n, 2, 2)."""
        m = self.model
        a = m.Xi ** 2 - Omega ** 2
        c = m.two_zeta_Xi * Omega
        det = a * a + c * c
        Ainv = np.empty((a.size, 2, 2))
        Ainv[:, 0, 0] = a / det
        Ainv[:, 0, 1] = -c / det
        Ainv[:, 1, 0] = c / det
        Ainv[:, 1, 1] = a / det
        dA = np.zeros_like(Ainv)
        dA[:, 0, 0] = dA[:, 1, 1] = -2.0 * Omega
        dA[:, 0, 1] = m.two_zeta_Xi
        dA[:, 1, 0] = -m.two_zeta_Xi
        dAinv = -Ainv @ dA @ Ainv
        return Ainv, dAinv

    def _F_n(self, Omega):
        """F_n = (F_n1, F_n2) of eq. (20) (corrected) and d/dOmega, shape (n, 2)."""
        g = self.model.wave_force(Omega)
        dg = self.model.wave_force_derivative(Omega)
        return np.stack([g.real, -g.imag], axis=1), np.stack([dg.real, -dg.imag], axis=1)

    def _parts(self, X, Omega):
        m, lq, lp = self.model, self.lam_q, self.lam_p
        p, q, eta = m.p, m.q, m.eta
        D = float(np.hypot(X[0], X[1]))
        Ainv, dAinv = self._A_inv(Omega)
        alpha = self._gW * lq
        beta = 2.0 * eta * Omega ** p * self._gW * lp
        WA = np.einsum("n,nij->ij", m.Wc, Ainv)
        Sa = np.einsum("n,nij->ij", m.Wc * alpha, Ainv)     # sum W alpha A^-1
        Sb = np.einsum("n,nij->ij", m.Wc * beta, Ainv)      # sum W beta A^-1
        dSa = np.einsum("n,nij->ij", m.Wc * alpha, dAinv)
        dSb = np.einsum("n,nij->ij", m.Wc * beta, dAinv)
        kq = D ** (q - 1.0)
        kp = D ** (p - 1.0)
        G = -I1 + lq * kq * Omega ** -2 * I1 + 2 * eta * Omega ** (p - 2) * lp * kp * I2      # eq. 24b
        f = Sa @ I1 * kq + Sb @ I2 * kp - G                                                  # eq. 26a
        dB_coef = ((q - 1.0) * D ** (q - 2.0), (p - 1.0) * D ** (p - 2.0))
        dG = (q - 1.0) * lq * D ** (q - 2.0) * Omega ** -2 * I1 \
            + 2.0 * (p - 1.0) * eta * Omega ** (p - 2.0) * lp * D ** (p - 2.0) * I2          # eq. 36
        df_dD = Sa @ I1 * dB_coef[0] + Sb @ I2 * dB_coef[1] - dG                             # eq. 34-35
        Fn, dFn = self._F_n(Omega)
        F = np.einsum("n,nij,nj->i", m.Wc, Ainv, Fn)                                         # eq. 26b
        dF = np.einsum("n,nij,nj->i", m.Wc, dAinv, Fn) + np.einsum("n,nij,nj->i", m.Wc, Ainv, dFn)
        # d f / d Omega at fixed X
        dG_dW = -2.0 * lq * kq * Omega ** -3 * I1 + 2 * eta * (p - 2.0) * Omega ** (p - 3.0) * lp * kp * I2
        df_dW = dSa @ I1 * kq + (dSb + Sb * (p / Omega)) @ I2 * kp - dG_dW
        return D, f, df_dD, F, dF, df_dW, WA

    # ------------------------------------------------------------ protocol
    def residual(self, X, Omega):
        """The residual ``f(Delta1, Omega) X - F(Omega)`` of eq. (25).

        Parameters
        ----------
        X : (2,) array
            ``X = (Delta1 cos phi, Delta1 sin phi)`` (eq. 23f), in units of the wave amplitude a.
        Omega : float
            Nondimensional encounter frequency omega_e / Omega0.

        Returns
        -------
        (2,) array
        """
        X = np.asarray(X, dtype=float)
        self.nfev += 1
        D, f, _, F, _, _, _ = self._parts(X, Omega)
        return f @ X - F

    def linearize(self, X, Omega, need_lambda: bool = True):
        """Residual, Newton matrix of eq. (33), and dR/dOmega.

        Parameters
        ----------
        X : (2,) array
            ``X = (Delta1 cos phi, Delta1 sin phi)`` (eq. 23f), in units of the wave amplitude a.
        Omega : float
            Nondimensional encounter frequency omega_e / Omega0.
        need_lambda : bool
            Also compute dR/dOmega (default True).

        Returns
        -------
        (R, J, dR)
            R (2,), ``J = f + (df/dDelta1 X) X^T / Delta1`` (2, 2) and dR/dOmega (2,)
            (None when ``need_lambda`` is False).
        """
        X = np.asarray(X, dtype=float)
        self.nfev += 1
        D, f, df_dD, F, dF, df_dW, _ = self._parts(X, Omega)
        r = f @ X - F
        J = f + np.outer(df_dD @ X, X) / D
        dW = (df_dW @ X - dF) if need_lambda else None
        return r, J, dW

    def initial_guess(self, Omega):
        """Start value: the response with the isolator linearised to unit stiffness.

        The paper's eq. (40) starts from Delta1 = 0, where Delta1^(q-1), Delta1^(p-1) (q, p < 1) and
        the 1/Delta1 of eq. (33) are undefined; the linear solution (p = q = 1, same eta) is finite.

        Parameters
        ----------
        Omega : float
            Nondimensional encounter frequency omega_e / Omega0.

        Returns
        -------
        (2,) array X of the linear model
        """
        m = self.model
        Ainv, _ = self._A_inv(Omega)
        Fn, _ = self._F_n(Omega)
        Sa = np.einsum("n,nij->ij", m.Wc * self._gW, Ainv)
        Sb = np.einsum("n,nij->ij", m.Wc * self._gW * 2.0 * m.eta * Omega, Ainv)
        G = -I1 + Omega ** -2 * I1 + 2 * m.eta * Omega ** -1 * I2
        f = Sa @ I1 + Sb @ I2 - G
        F = np.einsum("n,nij,nj->i", m.Wc, Ainv, Fn)
        return np.linalg.solve(f, F)

    def consistency(self, D, Omega):
        """``g(D) = |f(D, Omega)^{-1} F(Omega)| - D`` and the X of each D (:func:`~hbcont.hb.first_harmonic_scan.consistency`).

        Parameters
        ----------
        D : (nd,) array_like
            Trial amplitudes Delta1 > 0.
        Omega : float
            Nondimensional encounter frequency.

        Returns
        -------
        (g, X)
        """
        return consistency(self, D, Omega)

    def all_solutions(self, Omega, d_min: float = 1e-10, d_max: float = 1e3, per_decade: int = 100):
        """Every first-harmonic solution at Omega (:func:`~hbcont.hb.first_harmonic_scan.all_solutions`).

        Parameters
        ----------
        Omega : float
            Nondimensional encounter frequency.
        d_min, d_max : float
            The amplitude window (defaults 1e-10 and 1e3, in units of a).
        per_decade : int
            Grid points per decade of amplitude (default 100).

        Returns
        -------
        list of (2,) arrays
            The solutions X, sorted by amplitude.
        """
        return all_solutions(self, Omega, d_min, d_max, per_decade)

    def candidate_starts(self, Omega):
        """Start values for a fresh solve: the linear response and every exact solution.

        Parameters
        ----------
        Omega : float
            Nondimensional encounter frequency omega_e / Omega0.

        Yields
        ------
        (2,) array
        """
        yield self.initial_guess(Omega)
        yield from self.all_solutions(Omega)

    # ------------------------------------------------------------ results
    def to_harmonics(self, X, Omega):
        """Complex first harmonics (Delta_1, F_1) of relative displacement and force.

        ``Delta_1 = X1 + i X2``, ``F_1 = (lambda_q D^(q-1) + 2 i eta lambda_p Omega^p D^(p-1)) Delta_1`` (eqs. 16–18).

        Parameters
        ----------
        X : (2,) array
            ``X = (Delta1 cos phi, Delta1 sin phi)`` (eq. 23f), in units of the wave amplitude a.
        Omega : float
            Nondimensional encounter frequency omega_e / Omega0.

        Returns
        -------
        (delta, force) : two (2,) complex arrays over k = 0, 1 (zero at k = 0, eq. 18a)
        """
        m = self.model
        D = float(np.hypot(X[0], X[1]))
        d1 = complex(X[0], X[1])
        F1 = (self.lam_q * D ** (m.q - 1.0) + 2j * m.eta * self.lam_p * Omega ** m.p * D ** (m.p - 1.0)) * d1
        return np.array([0.0, d1]), np.array([0.0, F1])

    def from_coefficients(self, c):
        """Inverse of :meth:`coefficients`: ``X = (a1, -b1)``.

        Parameters
        ----------
        c : (3,) array

        Returns
        -------
        (2,) array
        """
        return np.array([c[1], -c[2]], dtype=float)

    def coefficients(self, X):
        """hbcont ordering ``[a0, a1, b1]`` of the relative displacement Delta.

        Parameters
        ----------
        X : (2,) array
            ``X = (Delta1 cos phi, Delta1 sin phi)`` (eq. 23f), in units of the wave amplitude a.

        Returns
        -------
        (3,) array ``[0, X1, -X2]``
        """
        return np.array([0.0, X[0], -X[1]])

    def modal_coordinates(self, X, Omega):
        """(q_n1, q_n2) of eq. (39): ``Q_n = A_n^{-1} (F_n - B_n X)``.

        Parameters
        ----------
        X : (2,) array
            ``X = (Delta1 cos phi, Delta1 sin phi)`` (eq. 23f), in units of the wave amplitude a.
        Omega : float
            Nondimensional encounter frequency omega_e / Omega0.

        Returns
        -------
        (n_modes, 2) array
        """
        m = self.model
        D = float(np.hypot(X[0], X[1]))
        Ainv, _ = self._A_inv(Omega)
        Fn, _ = self._F_n(Omega)
        alpha = self._gW * self.lam_q
        beta = 2.0 * m.eta * Omega ** m.p * self._gW * self.lam_p
        B = alpha[:, None, None] * D ** (m.q - 1) * I1 + beta[:, None, None] * D ** (m.p - 1) * I2
        return np.einsum("nij,nj->ni", Ainv, Fn - B @ X)

    def linear_response(self, X, Omega):
        """Complex harmonics of the hull's modal coordinates (k = 0, 1).

        Parameters
        ----------
        X : (2,) array
            ``X = (Delta1 cos phi, Delta1 sin phi)`` (eq. 23f), in units of the wave amplitude a.
        Omega : float
            Nondimensional encounter frequency omega_e / Omega0.

        Returns
        -------
        (2, n_modes) complex array
        """
        _, force = self.to_harmonics(X, Omega)
        return self.model.modal_response(Omega, force)

    # ------------------------------------------------------------ stability
    def variational_system(self, X, Omega, m_max: int | None = None, mode_cutoff: float | None = None):
        """The variational system about the orbit X: that of the general residual at H = 1 (the same orbit).

        Parameters
        ----------
        X : (2,) array
            ``X = (Delta1 cos phi, Delta1 sin phi)`` (eq. 23f), in units of the wave amplitude a.
        Omega : float
            Nondimensional encounter frequency omega_e / Omega0.
        m_max : int, optional
            Highest Fourier coefficient kept (default 2).
        mode_cutoff : float, optional
            As for :meth:`hbcont.hb.ship_residual.ShipHarmonicBalance.variational_system`.

        Returns
        -------
        PeriodicLinearSystem
        """
        return self._general().system(self.coefficients(X), Omega, m_max, mode_cutoff)

    def variational_systems(self, Xs, Omegas, m_max: int | None = None, mode_cutoff: float | None = None) -> list:
        """:meth:`variational_system` of many orbits.

        Parameters
        ----------
        Xs : sequence of (2,) arrays
        Omegas : sequence of float
        m_max : int, optional
        mode_cutoff : float, optional
            As for :meth:`variational_system`.

        Returns
        -------
        list of PeriodicLinearSystem
        """
        return [self.variational_system(X, w, m_max, mode_cutoff) for X, w in zip(Xs, Omegas)]

    def _general(self) -> ShipVariational:
        """The variational builder of the multi-harmonic residual at H = 1 (built once)."""
        if self._hb is None:
            self._hb = ShipVariational.at_first_harmonic(self.model)
        return self._hb

    def grazing(self, X, Omega) -> list:
        """The closed form integrates the laws exactly (eq. 18): no grazing points.

        Parameters
        ----------
        X, Omega : (2,) array and float

        Returns
        -------
        list (always empty)
        """
        return []

    def grazing_monitors(self):
        """No grazing monitors (an empty list): the closed form has no grazing points."""
        return []

    def absorbed_power(self, X, Omega):
        """The power absorbed by the isolator, ``<P_a> = eta lambda_p (Delta1 Omega)^(p+1)`` (eq. 57).

        Parameters
        ----------
        X : (2,) array
            ``X = (Delta1 cos phi, Delta1 sin phi)`` (eq. 23f), in units of the wave amplitude a.
        Omega : float
            Nondimensional encounter frequency omega_e / Omega0.

        Returns
        -------
        float
            In units of M a^2 Omega0^3 (:attr:`~hbcont.models.ship.ShipModel.power_scale`).
        """
        D = float(np.hypot(X[0], X[1]))
        return self.model.eta * self.lam_p * (D * Omega) ** (self.model.p + 1.0)
