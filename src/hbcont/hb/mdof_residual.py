"""Harmonic balance of a generic MDOF system, condensed onto its element coordinates.

For :class:`hbcont.models.mdof.MDOFModel` with element coordinates
``u = Cd y`` (the distinct element directions, m of them) and the nonlinear
forces F(u) acting along ``Cd^T``, harmonic k of the equations of motion gives
``y_k = Hk (f delta_k1 - Cd^T F_k)`` with ``Hk = (K - (k Omega)^2 M + i k Omega C)^-1``;
projecting on the element directions,

    R_k = U_k - delta_k1 Cd H1 f + G_k F_k(U) = 0,    G_k = Cd Hk Cd^T  (m x m).

Unknowns are the 2H+1 real coefficients of each element coordinate (stored
coordinate after coordinate), so the Newton system has m (2H+1) rows however
many linear DOFs the model has.
"""
from __future__ import annotations

import numpy as np

from ..models.mdof import MDOFModel
from ..postprocess.power import time_average
from .aft import make_quadrature
from .basis import HarmonicBasis


class MDOFHarmonicBalance:
    """Residual ``R(x, Omega)`` with analytic ``dR/dx`` and ``dR/dOmega``."""

    def __init__(self, model: MDOFModel, harmonics: int, *, time_samples: int | None = None,
                 quadrature: str = "auto", nodes: int = 32):
        self.model = model
        self.harmonics = int(harmonics)
        self.basis = b = HarmonicBasis(self.harmonics, time_samples or 0)
        self.Cd, groups = model.coordinates()
        self.m = self.Cd.shape[0]
        self.n_unknowns = self.m * b.size
        self._elements = [
            ([make_quadrature(b, e.law, quadrature, nodes) for e in g if e.on == "displacement"],
             [make_quadrature(b, e.law, quadrature, nodes) for e in g if e.on == "velocity"])
            for g in groups]
        self._cache_omega = None
        self.nfev = 0

    # ------------------------------------------------------------ linear part
    def receptance(self, w):
        """Receptance matrices (K - w^2 M + i w C)^-1 for an array of frequencies, (len, n, n)."""
        md = self.model
        w = np.atleast_1d(np.asarray(w, dtype=float))
        Z = md.K[None] - (w * w)[:, None, None] * md.M[None] + 1j * w[:, None, None] * md.C[None]
        return np.linalg.inv(Z)

    def _linear(self, Omega):
        if self._cache_omega == Omega:
            return self._cache
        md, b, m, Cd = self.model, self.basis, self.m, self.Cd
        kh = np.arange(b.H + 1)
        w = kh * Omega
        Hk = self.receptance(w)                                     # (H+1, n, n)
        dZ = -2.0 * (kh * kh * Omega)[:, None, None] * md.M[None] + 1j * kh[:, None, None] * md.C[None]
        dH = -Hk @ dZ @ Hk
        G = Cd @ Hk @ Cd.T                                          # (H+1, m, m)
        dG = Cd @ dH @ Cd.T
        Greal = self._real_operator(G)
        dGreal = self._real_operator(dG)
        e = np.zeros(self.n_unknowns)
        de = np.zeros(self.n_unknowns)
        if b.H >= 1:
            uf = Cd @ Hk[1] @ md.force
            duf = Cd @ dH[1] @ md.force
            for j in range(m):
                e[j * b.size + 1], e[j * b.size + 2] = uf[j].real, -uf[j].imag
                de[j * b.size + 1], de[j * b.size + 2] = duf[j].real, -duf[j].imag
        self._cache = (Greal, dGreal, e, de, Hk)
        self._cache_omega = Omega
        return self._cache

    def _real_operator(self, G):
        nb = self.basis.size
        out = np.zeros((self.m * nb, self.m * nb))
        for i in range(self.m):
            for j in range(self.m):
                out[i * nb:(i + 1) * nb, j * nb:(j + 1) * nb] = HarmonicBasis.complex_operator(G[:, i, j])
        return out

    # ------------------------------------------------------------ nonlinear part
    def force(self, x, Omega, jacobian: bool = True):
        """Element-force coefficients F (m (2H+1)), block-diagonal dF/dx, dF/dOmega."""
        b = self.basis
        nb = b.size
        x = np.asarray(x, dtype=float).reshape(self.m, nb)
        F = np.zeros((self.m, nb))
        J = np.zeros((self.n_unknowns, self.n_unknowns)) if jacobian else None
        dF = np.zeros((self.m, nb)) if jacobian else None
        for j, (disp, vel) in enumerate(self._elements):
            xj = x[j]
            Dx = b.D @ xj
            sl = slice(j * nb, (j + 1) * nb)
            for q in disp:
                f, Jq = q.evaluate(xj, jacobian)
                F[j] += f
                if jacobian:
                    J[sl, sl] += Jq
            for q in vel:
                f, Jq = q.evaluate(Omega * Dx, jacobian)
                F[j] += f
                if jacobian:
                    J[sl, sl] += Omega * (Jq @ b.D)
                    dF[j] += Jq @ Dx
        return F.ravel(), J, (dF.ravel() if jacobian else None)

    # ------------------------------------------------------------ protocol
    def residual(self, x, Omega):
        self.nfev += 1
        Greal, _, e, _, _ = self._linear(Omega)
        F, _, _ = self.force(x, Omega, jacobian=False)
        return np.asarray(x, dtype=float) - e + Greal @ F

    def linearize(self, x, Omega, need_lambda: bool = True):
        self.nfev += 1
        x = np.asarray(x, dtype=float)
        Greal, dGreal, e, de, _ = self._linear(Omega)
        F, JF, dF = self.force(x, Omega)
        r = x - e + Greal @ F
        J = Greal @ JF
        J[np.diag_indices_from(J)] += 1.0
        dr = (dGreal @ F + Greal @ dF - de) if need_lambda else None
        return r, J, dr

    def initial_guess(self, Omega):
        """The response of the linear part alone (nonlinear elements removed)."""
        return self._linear(Omega)[2].copy()

    # ------------------------------------------------------------ stability
    def variational_system(self, x, Omega, m_max: int | None = None):
        """Linearised equations of motion about the orbit x; state ``[y, y']``."""
        from ..stability.periodic import PeriodicLinearSystem

        md, b = self.model, self.basis
        n = md.ndof
        m_max = 2 * self.harmonics if m_max is None else m_max
        Minv = np.linalg.inv(md.M)
        A0 = np.zeros((2 * n, 2 * n))
        A0[:n, n:] = np.eye(n)
        A0[n:, :n] = -Minv @ md.K
        A0[n:, n:] = -Minv @ md.C
        xs = np.asarray(x, dtype=float).reshape(self.m, b.size)
        Bs, Rs, hs = [], [], []
        for j, (disp, vel) in enumerate(self._elements):
            Bcol = np.concatenate([np.zeros(n), -Minv @ self.Cd[j]])
            for q in disp:
                Bs.append(Bcol)
                Rs.append(np.concatenate([self.Cd[j], np.zeros(n)]))
                hs.append(q.derivative_harmonics(xs[j], m_max))
            for q in vel:
                Bs.append(Bcol)
                Rs.append(np.concatenate([np.zeros(n), self.Cd[j]]))
                hs.append(q.derivative_harmonics(Omega * (b.D @ xs[j]), m_max))
        return PeriodicLinearSystem(A0, np.array(Bs).reshape(-1, 2 * n), np.array(Rs).reshape(-1, 2 * n),
                                    np.array(hs).reshape(-1, m_max + 1), float(Omega))

    # ------------------------------------------------------------ results
    def to_harmonics(self, x, Omega):
        """Complex harmonics of the element coordinates and forces, each (m, H+1)."""
        F, _, _ = self.force(x, Omega, jacobian=False)
        nb = self.basis.size
        U = HarmonicBasis.to_complex(np.asarray(x).reshape(self.m, nb).T).T
        Fc = HarmonicBasis.to_complex(F.reshape(self.m, nb).T).T
        return U, Fc

    def dof_response(self, x, Omega):
        """Complex harmonics of every DOF, (H+1, ndof)."""
        _, _, _, _, Hk = self._linear(Omega)
        _, Fc = self.to_harmonics(x, Omega)
        load = -(self.Cd.T @ Fc).T                                   # (H+1, n)
        if self.basis.H >= 1:
            load[1] += self.model.force
        return np.einsum("kij,kj->ki", Hk, load)

    def coefficients(self, x):
        return np.asarray(x, dtype=float)

    def from_coefficients(self, c):
        return np.asarray(c, dtype=float)

    def power_flow(self, x, Omega) -> dict:
        """<P_in> = <f . y'>, absorbed by the nonlinear elements <P_a>, by C <P_fluid>, balance."""
        md = self.model
        y = self.dof_response(x, Omega)
        k = np.arange(y.shape[0])
        v = 1j * (k * Omega)[:, None] * y
        P_in = 0.5 * float(np.real(np.sum(md.force * np.conj(v[1])))) if y.shape[0] > 1 else 0.0
        U, Fc = self.to_harmonics(x, Omega)
        P_a = sum(time_average(Fc[j], 1j * k * Omega * U[j]) for j in range(self.m))
        P_lin = 0.5 * float(np.real(np.einsum("ki,ij,kj->", np.conj(v), md.C, v)))
        scale = max(abs(P_in), np.finfo(float).tiny)
        return {"P_in": P_in, "P_a": P_a, "P_fluid": P_lin, "balance": (P_in - P_a - P_lin) / scale}
