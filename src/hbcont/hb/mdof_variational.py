"""The variational system of an MDOF model about a harmonic-balance orbit (for Hill's method and the monodromy).

State ``s = [y, y']`` of every DOF; each nonlinear element contributes one rank-one term
``B_j h_j(t) R_j^T`` with ``h_j = f_j'(u_j(t))`` (:class:`hbcont.hb.variational.PeriodicLinearSystem`).

A Jenkins element (a law with memory, :mod:`hbcont.hb.hysteresis`) adds its force f as a
state, as in the time domain (:mod:`hbcont.timedomain.mdof_elements`): ``s = [y, y', f]``,
``y''`` gets ``-M^-1 c f`` and ``f' = k c^T y'`` while it sticks.  When it starts to slip the
perturbation of f is reset to zero (the saltation of the switch ``f = +-F_s``); a linear
periodic system cannot jump, so the reset is a decay ``f' = -gamma f`` while it slips, with
``gamma = HBOptions.hysteresis_reset m_max Omega_b`` (m_max the highest harmonic of the
coefficients, Omega_b the base frequency: the monodromy's RK4 step resolves m_max Omega_b, so
h gamma stays near 1).  The multiplier of a slipping interval of length tau is
``exp(-gamma tau)``: the reset is exact but for slips much shorter than 1 / gamma, i.e. right
at the onset of slip.  Hill's truncated series cannot carry such a jump, so these systems
say ``hill_resolves = False`` and the monodromy is used.
"""
from __future__ import annotations

import numpy as np

from .mdof_interior import InteriorModes
from .variational import PeriodicLinearSystem


class MDOFVariational:
    """Builds the variational systems of the orbits of one :class:`~hbcont.hb.mdof_residual.MDOFHarmonicBalance`.

    Parameters
    ----------
    residual : MDOFHarmonicBalance
        Supplies the model, the basis, the element quadratures and the period.
    """

    def __init__(self, residual):
        for name in ("model", "basis", "harmonics", "period", "m", "nb", "Cd", "elements", "options"):
            setattr(self, name, getattr(residual, name))
        laws = [e.law for e in self.model.elements if e.law.quadrature == "hysteretic"]
        self._jenkins = {id(law): k for k, law in enumerate(laws)}
        md = self.model
        self._var = self._variational_constants(md.M, md.C, md.K, self.Cd)
        self._interior = None
        self._cut = {}

    def _constants(self, wb, mode_cutoff):
        """The variational constants for the base frequency wb: the model's, or those with the interior
        modes above ``mode_cutoff (H + 1) wb`` dropped (:mod:`hbcont.hb.mdof_interior`)."""
        if mode_cutoff is None:
            return self._var
        if self._interior is None:
            self._interior = InteriorModes(self.model, self.Cd)
        modes = self._interior
        kept = modes.kept(mode_cutoff * (self.harmonics + 1) * wb)
        if kept == modes.frequencies.size:
            return self._var
        if kept not in self._cut:
            M, C, K, T = modes.reduced(kept)
            self._cut[kept] = self._variational_constants(M, C, K, self.Cd @ T)
        return self._cut[kept]

    # ------------------------------------------------------------ stability
    def _variational_constants(self, M, C, K, Cd):
        n = M.shape[0]
        size = 2 * n + len(self._jenkins)
        Minv = np.linalg.inv(M)
        A0 = np.zeros((size, size))
        A0[:n, n:2 * n] = np.eye(n)
        A0[n:2 * n, :n] = -Minv @ K
        A0[n:2 * n, n:2 * n] = -Minv @ C
        Bs, Rs, which = [], [], []
        zero = np.zeros(size - 2 * n)
        for j, (disp, vel) in enumerate(self.elements):
            Bcol = np.concatenate([np.zeros(n), -Minv @ Cd[j], zero])
            for i, q in enumerate(disp):
                if id(q.law) in self._jenkins:
                    self._jenkins_terms(A0, Bs, Rs, which, (j, i, q, Bcol, Cd[j]))
                    continue
                Bs.append(Bcol)
                Rs.append(np.concatenate([Cd[j], np.zeros(n), zero]))
                which.append((j, "d", i))
            for i in range(len(vel)):
                Bs.append(Bcol)
                Rs.append(np.concatenate([np.zeros(n), Cd[j], zero]))
                which.append((j, "v", i))
        return A0, np.array(Bs).reshape(-1, size), np.array(Rs).reshape(-1, size), which

    def _jenkins_terms(self, A0, Bs, Rs, which, term):
        """The force state of a Jenkins element: its coupling in A0, the stick and the reset terms."""
        j, i, q, Bcol, c = term
        n = c.size
        e = np.zeros(A0.shape[0])
        e[2 * n + self._jenkins[id(q.law)]] = 1.0
        A0[:, e > 0] += Bcol[:, None]                        # y'' = ... - M^-1 c f
        Bs += [e, e]
        Rs += [np.concatenate([np.zeros(n), c, np.zeros(A0.shape[0] - 2 * n)]), e]
        which += [(j, "stick", i), (j, "reset", i)]

    def _hysteretic(self, q, x, wb, m_max):
        """Harmonics (stick, reset) and grid values of the two terms of a Jenkins element along x."""
        _, _, slipping = q.state(x)
        gamma = self.options.hysteresis_reset * max(m_max, 1) * wb
        values = (np.where(slipping, 0.0, float(q.law.stiffness)), np.where(slipping, -gamma, 0.0))
        N = slipping.size
        if m_max > N // 2:
            raise ValueError(f"hysteresis_samples: N = {N} resolves derivative harmonics up to {N // 2}")
        return [np.fft.rfft(v)[:m_max + 1] / N for v in values], values

    def system(self, x, Omega, m_max: int | None = None, mode_cutoff: float | None = None):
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
            Drop the fixed-interface modes off the element DOFs faster than
            ``mode_cutoff (H + 1) Omega / n`` (:mod:`hbcont.hb.mdof_interior`); None keeps every DOF.

        Returns
        -------
        PeriodicLinearSystem
            ``s' = A(t) s`` with state ``[y, y']`` (every DOF of the model, or the element DOFs and
            the kept interior modes), plus a force per Jenkins element; period 2 pi / Omega.
        """
        b = self.basis
        wb = Omega / self.period
        m_max = 2 * self.harmonics if m_max is None else m_max
        A0, B, R, which = self._constants(wb, mode_cutoff)
        xs = np.asarray(x, dtype=float).reshape(self.m, self.nb)
        hs, grids = [], {}
        for j, kind, i in which:
            disp, vel = self.elements[j]
            if kind == "d":
                hs.append(disp[i].derivative_harmonics(xs[j], m_max))
            elif kind == "v":
                hs.append(vel[i].derivative_harmonics(wb * (b.D @ xs[j]), m_max))
            else:
                if (j, i) not in grids:
                    grids[(j, i)] = self._hysteretic(disp[i], xs[j], wb, m_max)
                hs.append(grids[(j, i)][0][0 if kind == "stick" else 1])
        return PeriodicLinearSystem(A0, B, R, np.array(hs).reshape(-1, m_max + 1), float(wb),
                                    self._exact_coefficients(xs, wb, grids), hill_resolves=not grids)

    def _exact_coefficients(self, xs, Omega, grids=None):
        """theta -> f'(u_j(theta)) per variational term along the orbit (None if a slope is unbounded);
        ``Omega`` is the base frequency of the coefficients; a Jenkins term is piecewise constant on its grid."""
        _, _, _, which = self._var
        quads = [self.elements[j][0 if kind != "v" else 1][i] for j, kind, i in which]
        if not all(q.finite_slope or kind in ("stick", "reset") for q, (_, kind, _) in zip(quads, which)):
            return None
        if grids:
            return self._piecewise(xs, Omega, grids)
        b = self.basis
        signals = [xs[j] if kind == "d" else Omega * (b.D @ xs[j]) for j, kind, _ in which]
        X = np.array(signals).T if signals else np.zeros((self.nb, 0))

        def exact(theta):
            U = b.synthesis(theta) @ X                                    # theta.shape + (terms,)
            return np.stack([q.pointwise_derivative(U[..., k]) for k, q in enumerate(quads)], axis=-1)
        return exact

    def _piecewise(self, xs, Omega, grids):
        """The exact coefficients of a model with Jenkins elements (their terms looked up on their grids)."""
        _, _, _, which = self._var
        b = self.basis
        smooth = [(k, self.elements[j][0 if kind == "d" else 1][i], xs[j] if kind == "d" else Omega * (b.D @ xs[j]))
                  for k, (j, kind, i) in enumerate(which) if kind in ("d", "v")]
        table = [(k, grids[(j, i)][1][0 if kind == "stick" else 1]) for k, (j, kind, i) in enumerate(which)
                 if kind in ("stick", "reset")]

        def exact(theta):
            theta = np.asarray(theta, dtype=float)
            out = np.empty(theta.shape + (len(which),))
            for k, q, x in smooth:
                out[..., k] = q.pointwise_derivative(b.synthesis(theta) @ x)
            for k, values in table:
                idx = np.floor(np.mod(theta, 2.0 * np.pi) / (2.0 * np.pi) * values.size).astype(int) % values.size
                out[..., k] = values[idx]
            return out
        return exact

    def systems(self, xs, Omegas, m_max: int | None = None, mode_cutoff: float | None = None) -> list:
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
        Om = np.asarray(Omegas, dtype=float) / self.period            # base frequencies
        if self._jenkins or (mode_cutoff is not None and len({id(self._constants(w, mode_cutoff)) for w in Om}) > 1):
            return [self.system(x, w, m_max, mode_cutoff) for x, w in zip(xs, Omegas)]
        b = self.basis
        m_max = 2 * self.harmonics if m_max is None else m_max
        A0, B, R, which = self._constants(Om[0], mode_cutoff) if Om.size else self._var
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
