"""The variational system of an MDOF model about a harmonic-balance orbit (for Hill's method and the monodromy).

State ``s = [y, y']`` of every DOF; each nonlinear element contributes one rank-one term
``B_j h_j(t) R_j^T`` with ``h_j = f_j'(u_j(t))`` (:class:`hbcont.hb.variational.PeriodicLinearSystem`).
"""
from __future__ import annotations

import numpy as np

from .variational import PeriodicLinearSystem


class MDOFVariational:
    """Builds the variational systems of the orbits of one :class:`~hbcont.hb.mdof_residual.MDOFHarmonicBalance`.

    Parameters
    ----------
    residual : MDOFHarmonicBalance
        Supplies the model, the basis, the element quadratures and the period.
    """

    def __init__(self, residual):
        for name in ("model", "basis", "harmonics", "period", "m", "nb", "Cd", "elements"):
            setattr(self, name, getattr(residual, name))
        self._var = self._variational_constants()

    # ------------------------------------------------------------ stability
    def _variational_constants(self):
        md = self.model
        n = md.ndof
        Minv = np.linalg.inv(md.M)
        A0 = np.zeros((2 * n, 2 * n))
        A0[:n, n:] = np.eye(n)
        A0[n:, :n] = -Minv @ md.K
        A0[n:, n:] = -Minv @ md.C
        Bs, Rs, which = [], [], []
        for j, (disp, vel) in enumerate(self.elements):
            Bcol = np.concatenate([np.zeros(n), -Minv @ self.Cd[j]])
            for i in range(len(disp)):
                Bs.append(Bcol)
                Rs.append(np.concatenate([self.Cd[j], np.zeros(n)]))
                which.append((j, "d", i))
            for i in range(len(vel)):
                Bs.append(Bcol)
                Rs.append(np.concatenate([np.zeros(n), self.Cd[j]]))
                which.append((j, "v", i))
        return A0, np.array(Bs).reshape(-1, 2 * n), np.array(Rs).reshape(-1, 2 * n), which

    def system(self, x, Omega, m_max: int | None = None):
        """The linearised equations of motion about the orbit x (for Hill's method and the monodromy).

        Parameters
        ----------
        x : (m (2H+1),) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of each element coordinate, coordinate after coordinate.
        Omega : float
            Forcing frequency Omega [rad per unit of the model's time].
        m_max : int, optional
            Highest Fourier coefficient of the periodic coefficients kept (default 2H).
        mode_cutoff : float, optional
            Accepted for the common protocol and ignored: every DOF of the model is a
            state (reduce the model first to shrink the stability problem).

        Returns
        -------
        PeriodicLinearSystem
            ``s' = A(t) s`` with state ``[y, y']`` (every DOF of the model); period 2 pi / Omega.
        """
        b = self.basis
        wb = Omega / self.period
        m_max = 2 * self.harmonics if m_max is None else m_max
        A0, B, R, which = self._var
        xs = np.asarray(x, dtype=float).reshape(self.m, self.nb)
        hs = []
        for j, kind, i in which:
            disp, vel = self.elements[j]
            if kind == "d":
                hs.append(disp[i].derivative_harmonics(xs[j], m_max))
            else:
                hs.append(vel[i].derivative_harmonics(wb * (b.D @ xs[j]), m_max))
        return PeriodicLinearSystem(A0, B, R, np.array(hs).reshape(-1, m_max + 1), float(wb),
                                    self._exact_coefficients(xs, wb))

    def _exact_coefficients(self, xs, Omega):
        """theta -> f'(u_j(theta)) per variational term along the orbit (None if a slope is unbounded);
        ``Omega`` is the base frequency of the coefficients."""
        _, _, _, which = self._var
        quads = [self.elements[j][0 if kind == "d" else 1][i] for j, kind, i in which]
        if not all(q.finite_slope for q in quads):
            return None
        b = self.basis
        signals = [xs[j] if kind == "d" else Omega * (b.D @ xs[j]) for j, kind, _ in which]
        X = np.array(signals).T if signals else np.zeros((self.nb, 0))

        def exact(theta):
            U = b.synthesis(theta) @ X                                    # theta.shape + (terms,)
            return np.stack([q.pointwise_derivative(U[..., k]) for k, q in enumerate(quads)], axis=-1)
        return exact

    def systems(self, xs, Omegas, m_max: int | None = None) -> list:
        """:meth:`variational_system` of many orbits, the derivative harmonics computed for all at once.

        Parameters
        ----------
        xs : sequence of (m (2H+1),) array
        Omegas : sequence of float
            Forcing frequency Omega [rad per unit of the model's time].
        m_max : int, optional
            Highest Fourier coefficient kept (default 2H).
        mode_cutoff : float, optional
            As for :meth:`variational_system`.

        Returns
        -------
        list of PeriodicLinearSystem
            One per orbit, in order.
        """
        b = self.basis
        m_max = 2 * self.harmonics if m_max is None else m_max
        A0, B, R, which = self._var
        Om = np.asarray(Omegas, dtype=float) / self.period            # base frequencies
        X = np.asarray(xs, dtype=float).reshape(len(Om), self.m, self.nb)
        hs = []
        for j, kind, i in which:
            disp, vel = self.elements[j]
            Xj = X[:, j, :].T                                                   # (nb, P)
            if kind == "d":
                hs.append(disp[i].derivative_harmonics_many(Xj, m_max))
            else:
                hs.append(vel[i].derivative_harmonics_many((b.D @ Xj) * Om, m_max))
        h = np.stack(hs, axis=1) if hs else np.zeros((len(Om), 0, m_max + 1), dtype=complex)
        return [PeriodicLinearSystem(A0, B, R, h[p], float(Om[p]), self._exact_coefficients(X[p], float(Om[p])))
                for p in range(len(Om))]
