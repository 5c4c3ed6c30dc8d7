"""The linear part of the condensed MDOF harmonic balance: receptances onto the element coordinates.

For :class:`hbcont.models.mdof.MDOFModel` with element coordinates ``u = Cd y``,
harmonic k of the linear equations gives ``y_k = H_k (f delta_k1 - Cd^T F_k)`` with
``H_k = (K - (k Omega)^2 M + i k Omega C)^-1``, so on the element coordinates

    U_k = delta_k1 Cd H_1 f - G_k F_k,    G_k = Cd H_k Cd^T  (m x m).

:class:`CondensedReceptance` keeps G_k, dG_k/dOmega and the forcing response per
Omega (cached), and for one element coordinate the real (2H+1) x (2H+1) matrices of
``x -> G x`` (:meth:`CondensedReceptance.operator`).
"""
from __future__ import annotations

import numpy as np

from ..models.mdof import MDOFModel
from .basis import HarmonicBasis


def apply_harmonic(G: np.ndarray, V: np.ndarray, m: int, nb: int) -> np.ndarray:
    """Multiply harmonic k of real coefficient rows V by the complex m x m matrices G[k].

    V has m * nb rows (coordinate-major, nb = 2H+1) and any number of columns.
    With U_k = a_k - i b_k, the product W_k = G_k U_k gives
    (a, b) -> (Re G a + Im G b, -Im G a + Re G b) row-blockwise.

    Parameters
    ----------
    G : (H+1, m, m) complex array
        One matrix per harmonic (e.g. G_k = Cd H_k Cd^T).
    V : (m nb,) or (m nb, P) array
        Real coefficient rows.
    m : int
        Number of coordinates.
    nb : int
        Coefficients per coordinate, 2H+1.

    Returns
    -------
    array, the shape of ``V``
    """
    if m == 1:
        g = G[:, 0, 0]
        out = np.empty_like(V)
        gr, gi = g[1:].real, g[1:].imag
        if V.ndim == 2:
            gr = gr[:, None]
            gi = gi[:, None]
        a, b = V[1::2], V[2::2]
        out[0] = g[0].real * V[0]
        out[1::2] = gr * a + gi * b
        out[2::2] = -gi * a + gr * b
        return out
    Vb = V.reshape((m, nb, -1))                                  # (m, 2H+1, P)
    out = np.empty_like(Vb)
    Gr, Gi = G.real, G.imag
    a, b = Vb[:, 1::2], Vb[:, 2::2]                              # (m, H, P)
    out[:, 0] = Gr[0] @ Vb[:, 0]
    out[:, 1::2] = np.einsum("kij,jkp->ikp", Gr[1:], a) + np.einsum("kij,jkp->ikp", Gi[1:], b)
    out[:, 2::2] = np.einsum("kij,jkp->ikp", Gr[1:], b) - np.einsum("kij,jkp->ikp", Gi[1:], a)
    return out.reshape(V.shape)



class CondensedReceptance:
    """Receptances of an MDOF model condensed onto its element directions ``Cd``, per Omega.

    Parameters
    ----------
    model : MDOFModel
    basis : HarmonicBasis
    Cd : (m, ndof) array
        The distinct element directions (:meth:`MDOFModel.coordinates`).
    period : int
        n of period-n orbits: harmonic k is the frequency k Omega / n, the force acts at k = n.
    """

    #: one DOF: up to this H the receptances are computed harmonic by harmonic in Python complex
    #: arithmetic, which is cheaper than numpy calls on arrays of H + 1 numbers
    SCALAR_LOOP_MAX_H = 4

    def __init__(self, model: MDOFModel, basis: HarmonicBasis, Cd: np.ndarray, period: int = 1):
        b = basis
        self.model = model
        self.harmonics = b.H
        self.period = period
        self.Cd = Cd
        self.m = Cd.shape[0]
        self.nb = b.size
        self.n_unknowns = self.m * b.size
        # one element coordinate: harmonic k of G acts on (a_k, b_k) as  gr * V + gi * V[swap]
        kk = b.k
        swap = np.arange(b.size)
        swap[1::2] += 1
        swap[2::2] -= 1
        sign = np.zeros(b.size)
        sign[1::2] = 1.0
        sign[2::2] = -1.0
        self._kh = np.arange(b.H + 1, dtype=float) / period
        self._scalar = model.ndof == 1
        if self._scalar:
            self._mck = (float(model.M[0, 0]), float(model.C[0, 0]), float(model.K[0, 0]))
            self._c2 = (self.Cd[:, 0][:, None] * self.Cd[:, 0][None, :])[None]
            if self.Cd.shape[0] == 1:  # per-harmonic receptance constants (see operator)
                m0, c0, k0 = self._mck
                kh = self._kh
                self._c2s = float(self.Cd[0, 0] ** 2)
                self._fc = complex(model.force[0]) / float(self.Cd[0, 0])   # c h f = (c^2 h) f / c
                self._zk = (k0, m0 * kh * kh, 1j * c0 * kh)
        self._cache_omega = None
        self._op_omega = None
        # S maps [Re G_0, Im G_0, ..., Re G_H, Im G_H] to the flattened real matrix of x -> G x (m = 1)
        self._S = np.zeros((b.size * b.size, 2 * (b.H + 1)))
        for i in range(b.size):
            self._S[i * b.size + i, 2 * kk[i]] = 1.0
            self._S[i * b.size + swap[i], 2 * kk[i] + 1] += sign[i]

    def receptance(self, w):
        """Receptance matrices (K - w^2 M + i w C)^-1 for an array of frequencies.

        Parameters
        ----------
        w : float or (len,) array_like
            Frequencies (the model's units).

        Returns
        -------
        (len, ndof, ndof) complex array
        """
        md = self.model
        w = np.atleast_1d(np.asarray(w, dtype=float))
        Z = md.K[None] - (w * w)[:, None, None] * md.M[None] + 1j * w[:, None, None] * md.C[None]
        if self._scalar:
            return 1.0 / Z
        return np.linalg.inv(Z)

    def at(self, Omega):
        """Per-Omega pieces of the linear part (cached for the last Omega).

        Parameters
        ----------
        Omega : float
            Forcing frequency.

        Returns
        -------
        (G, dG, e, de, Hk)
            G_k = Cd H_k Cd^T and dG_k/dOmega, (H+1, m, m) complex; the forcing
            response e = Cd H_1 f on the element coordinates and de/dOmega, as real
            coefficient vectors (m (2H+1),); the receptances H_k, (H+1, ndof, ndof).
        """
        if self._cache_omega == Omega:
            return self._cache
        md, Cd = self.model, self.Cd
        kh = self._kh
        w = kh * Omega
        if self._scalar:  # one DOF: scalar receptance, no matrix algebra
            m0, c0, k0 = self._mck
            with np.errstate(divide="ignore", invalid="ignore"):  # undamped resonance: inf, caught by the solver
                h = 1.0 / (k0 - m0 * w * w + 1j * c0 * w)
                dh = -h * h * (-2.0 * m0 * kh * w + 1j * c0 * kh)
            Hk = h.reshape(-1, 1, 1)
            dH = dh.reshape(-1, 1, 1)
            G = Hk * self._c2
            dG = dH * self._c2
        else:
            Hk = self.receptance(w)                                                # (H+1, n, n)
            dZ = -2.0 * (kh * kh * Omega)[:, None, None] * md.M[None] + 1j * kh[:, None, None] * md.C[None]
            dH = -Hk @ dZ @ Hk
            G = Cd @ Hk @ Cd.T
            dG = Cd @ dH @ Cd.T
        e = np.zeros(self.n_unknowns)
        de = np.zeros(self.n_unknowns)
        n = self.period
        if self.harmonics >= n:
            with np.errstate(invalid="ignore"):
                uf = Cd @ (Hk[n] @ md.force)
                duf = Cd @ (dH[n] @ md.force)
            idx = np.arange(self.m) * self.nb
            e[idx + 2 * n - 1], e[idx + 2 * n] = uf.real, -uf.imag
            de[idx + 2 * n - 1], de[idx + 2 * n] = duf.real, -duf.imag
        self._cache = (G, dG, e, de, Hk)
        self._cache_omega = Omega
        return self._cache

    # ------------------------------------------------------------ nonlinear part
    def operator(self, Omega):
        """One element coordinate (m = 1): the real (2H+1) x (2H+1) matrices of x -> G x and d/dOmega.

        G_k = c^T H_k c acts on (a_k, b_k) as the complex multiplication by G_k,
        i.e. ``Gm = S [Re G_0, Im G_0, Re G_1, ...]`` with a constant 0/+-1 matrix S.
        For one DOF, ``G_k = c^2 / (K - (k Omega)^2 M + i k Omega C)`` is computed
        harmonic by harmonic in Python complex arithmetic up to H = SCALAR_LOOP_MAX_H (cheaper than
        numpy calls on arrays of H + 1 numbers), with numpy beyond.  Cached per Omega.

        Parameters
        ----------
        Omega : float
            Forcing frequency.

        Returns
        -------
        (Gm, dGm, e, de)
            The two real matrices (2H+1, 2H+1) and the forcing response e with its
            Omega-derivative (2H+1,).  An undamped resonance gives non-finite entries
            (left to the solver to reject).
        """
        if self._op_omega == Omega:
            return self._op
        nb = self.nb
        if self._scalar:
            m0, c0, k0 = self._mck
            c2 = self._c2s
            finite = True
            if self.harmonics <= self.SCALAR_LOOP_MAX_H:
                g_parts, dg_parts = [], []
                for k in range(self.harmonics + 1):
                    k = k / self.period                      # harmonic k is k Omega / n
                    w = k * Omega
                    z = complex(k0 - m0 * w * w, c0 * w)
                    dz = complex(-2.0 * m0 * k * w, c0 * k)
                    if z == 0:  # undamped resonance: non-finite, caught by the solver
                        g = dg = complex(np.inf, np.nan)
                        finite = False
                    else:
                        g = c2 / z
                        dg = -(g * g) * dz / c2
                    g_parts += (g.real, g.imag)
                    dg_parts += (dg.real, dg.imag)
                V = np.array((g_parts, dg_parts))
            else:
                _, mk2, ick = self._zk
                z = k0 - mk2 * (Omega * Omega) + ick * Omega
                with np.errstate(divide="ignore", invalid="ignore"):
                    gk = c2 / z
                    dgk = (gk * gk) * ((-1.0 / c2) * (ick - (2.0 * Omega) * mk2))
                V = np.stack((gk, dgk)).view(float)
                finite = bool(np.isfinite(V).all())
            e = np.zeros(nb)
            de = np.zeros(nb)
            n = self.period
            if self.harmonics >= n:
                g1, dg1 = complex(V[0, 2 * n], V[0, 2 * n + 1]), complex(V[1, 2 * n], V[1, 2 * n + 1])
                uf, duf = g1 * self._fc, dg1 * self._fc
                e[2 * n - 1], e[2 * n], de[2 * n - 1], de[2 * n] = uf.real, -uf.imag, duf.real, -duf.imag
        else:
            G, dG, e, de, _ = self.at(Omega)
            V = np.stack((G[:, 0, 0], dG[:, 0, 0])).view(float)
            finite = bool(np.isfinite(V).all())
        if finite:
            GG = V @ self._S.T
        else:
            with np.errstate(invalid="ignore"):
                GG = V @ self._S.T
        self._op = (GG[0].reshape(nb, nb), GG[1].reshape(nb, nb), e, de)
        self._op_omega = Omega
        return self._op
