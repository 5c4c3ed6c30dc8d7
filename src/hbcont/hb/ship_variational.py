"""The ship's variational system: the linearised equations of motion about a harmonic-balance orbit.

Used by Hill's method and the monodromy (:mod:`hbcont.stability`).
``mode_cutoff`` keeps only the hull modes with
``Xi_n <= mode_cutoff * max((H + 1) Omega, 1)`` (and always heave and
pitch): modes far above every frequency of the orbit and of the isolator
respond quasi-statically, cannot change the stability and would make
the stability problem grow with the mode count.

State ``s = [Delta, q_0..q_{N-1}, Delta', q_0'..q_{N-1}']`` in time T.
The equipment row reads ``Delta'' + sum_n W_n q_n'' + f = 0`` and the
modal rows ``q_n'' + 2 xi_n Xi_n q_n' + Xi_n^2 q_n - gamma_n W_n f = gQ_n``,
so the mass matrix is ``[[1, W^T], [0, I]]``; the isolator force
linearises to ``k(t) dDelta + c(t) dDelta'`` with ``k = f_q'(Delta)``,
``c = f_p'(Delta')`` (eq. 11).
"""
from __future__ import annotations

import numpy as np

from ..models.nonlinear import PowerLaw
from ..options import HBOptions
from .aft import make_quadrature
from .basis import HarmonicBasis
from .condensed_hull import GROUP_RTOL, CondensedHull
from .variational import PeriodicLinearSystem


class ShipVariational:
    """Builds :class:`PeriodicLinearSystem` of the ship for orbits of one discretisation.

    Parameters
    ----------
    model : ShipModel
    basis : HarmonicBasis
        The basis of the orbits' coefficients (their H).
    spring, damper : quadratures
        Of the isolator's spring law on Delta and damper law on Delta' (:mod:`hbcont.hb.aft`).
    period : int
        n of period-n orbits: the coefficients are harmonics of Omega / n, and so is the
        returned system (its period is n 2 pi / Omega).
    """

    def __init__(self, model, basis, spring, damper, period: int = 1):
        self.model, self.basis, self.spring, self.damper = model, basis, spring, damper
        self.harmonics = basis.H
        self.period = period
        self.hull = CondensedHull.from_modes(model.Xi, model.two_zeta_Xi, model.gamma * model.Wc ** 2)

    @classmethod
    def at_first_harmonic(cls, model) -> "ShipVariational":
        """The builder for one-harmonic orbits with the default discretisation (the paper's closed form's).

        Parameters
        ----------
        model : ShipModel

        Returns
        -------
        ShipVariational
        """
        opts = HBOptions()
        basis = HarmonicBasis(1, opts.samples(1))
        return cls(model, basis, make_quadrature(basis, PowerLaw(1.0, model.q), opts),
                   make_quadrature(basis, PowerLaw(2.0 * model.eta, model.p), opts))

    def system(self, x, Omega, m_max: int | None = None, mode_cutoff: float | None = None) -> PeriodicLinearSystem:
        """The variational system about the orbit with coefficients x of Delta at Omega.

        Parameters
        ----------
        x : (2H+1,) array
            Real coefficients of Delta (the residual's unknowns).
        Omega : float
            Nondimensional encounter frequency.
        m_max : int, optional
            Highest Fourier coefficient of k(t), c(t) kept (default 2H).
        mode_cutoff : float, optional
            Keep the hull modes with ``Xi_n <= mode_cutoff * max((H + 1) Omega, 1)``
            (heave and pitch always); None keeps all.

        Returns
        -------
        PeriodicLinearSystem
            State ``[Delta, q_kept, Delta', q_kept']``; two terms, the spring slope
            k(t) = f_q'(Delta) on Delta and the damper slope c(t) = f_p'(Delta') on
            Delta'; ``exact`` is set when both slopes are bounded (p, q >= 1); ``hull`` is the hull at
            the isolator with every mode, ``hull_groups`` its groups among the kept modes.
        """
        m = self.model
        x = np.asarray(x, dtype=float)
        wb = Omega / self.period
        m_max = 2 * self.harmonics if m_max is None else m_max
        keep = np.ones(m.n_modes, dtype=bool)
        if mode_cutoff is not None:
            keep = m.Xi <= mode_cutoff * max((self.harmonics + 1) * wb, 1.0)
            keep[:2] = True
        Xi, zx, Wc, gam = m.Xi[keep], m.two_zeta_Xi[keep], m.Wc[keep], m.gamma[keep]
        nm = int(keep.sum())
        nd = nm + 1
        Minv = np.eye(nd)
        Minv[0, 1:] = -Wc
        K = np.diag(np.concatenate([[0.0], Xi ** 2]))
        C = np.diag(np.concatenate([[0.0], zx]))
        A0 = np.zeros((2 * nd, 2 * nd))
        A0[:nd, nd:] = np.eye(nd)
        A0[nd:, :nd] = -Minv @ K
        A0[nd:, nd:] = -Minv @ C
        fvec = np.concatenate([[1.0], -gam * Wc])
        Bcol = np.zeros(2 * nd)
        Bcol[nd:] = -Minv @ fvec
        R_disp = np.zeros(2 * nd)
        R_disp[0] = 1.0
        R_vel = np.zeros(2 * nd)
        R_vel[nd] = 1.0
        hk = self.spring.derivative_harmonics(x, m_max)
        hc = self.damper.derivative_harmonics(wb * (self.basis.D @ x), m_max)
        groups = self.hull.below(float(np.max(Xi)) * (1.0 + 2.0 * GROUP_RTOL))
        return PeriodicLinearSystem(A0, np.array([Bcol, Bcol]), np.array([R_disp, R_vel]), np.array([hk, hc]),
                                    float(wb), self._exact_coefficients(x, wb), self.hull, groups)

    def _exact_coefficients(self, x, Omega):
        """theta -> (k(theta), c(theta)) = (f_q'(Delta), f_p'(Delta')) along the orbit, for bounded slopes
        (``Omega``: the base frequency of the coefficients)."""
        if not (self.spring.finite_slope and self.damper.finite_slope):
            return None
        b, spring, damper = self.basis, self.spring, self.damper
        xd = np.column_stack([np.asarray(x, dtype=float), Omega * (b.D @ np.asarray(x, dtype=float))])

        def exact(theta):
            uv = b.synthesis(theta) @ xd
            return np.stack([spring.pointwise_derivative(uv[..., 0]), damper.pointwise_derivative(uv[..., 1])],
                            axis=-1)
        return exact
