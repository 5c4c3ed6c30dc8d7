"""Harmonic balance of a generic MDOF system, condensed onto its element coordinates.

For :class:`hbcont.models.mdof.MDOFModel` with element coordinates
``u = Cd y`` (the distinct element directions, m of them) and the nonlinear
forces F(u) acting along ``Cd^T``, harmonic k of the equations of motion gives
``y_k = Hk (f delta_k1 - Cd^T F_k)`` with ``Hk = (K - (k Omega)^2 M + i k Omega C)^-1``;
projecting on the element directions,

    R_k = U_k - delta_k1 Cd H1 f + G_k F_k(U) = 0,    G_k = Cd Hk Cd^T  (m x m).

Unknowns are the 2H+1 real coefficients of each element coordinate (stored
coordinate after coordinate), so the Newton system has m (2H+1) rows however
many linear DOFs the model has.  The linear part is kept as complex m x m
matrices per harmonic and applied to real coefficient rows without forming
the real (m (2H+1))^2 operator.
"""
from __future__ import annotations

import numpy as np

from ..models.mdof import MDOFModel
from ..postprocess.power import peak_values, time_average, time_average_batch
from .aft import make_quadrature
from .basis import HarmonicBasis


def apply_harmonic(G: np.ndarray, V: np.ndarray, m: int, nb: int) -> np.ndarray:
    """Multiply harmonic k of real coefficient rows V by the complex m x m matrices G[k].

    V has m * nb rows (coordinate-major, nb = 2H+1) and any number of columns.
    With U_k = a_k - i b_k, the product W_k = G_k U_k gives
    (a, b) -> (Re G a + Im G b, -Im G a + Re G b) row-blockwise.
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
    Vb = V.reshape((m, nb) + V.shape[1:])
    out = np.zeros_like(Vb)
    for i in range(m):
        for j in range(m):
            out[i] += apply_harmonic(G[:, i:i + 1, j:j + 1], Vb[j], 1, nb)
    return out.reshape(V.shape)


def _evaluate_columns(quad, X):
    """Force coefficients for each column of X (vectorised for the uniform and linear laws)."""
    from .aft import LinearLaw, UniformAFT

    if isinstance(quad, (UniformAFT, LinearLaw)):
        return quad.evaluate(X, jacobian=False)[0]
    return np.column_stack([quad.evaluate(X[:, j], jacobian=False)[0] for j in range(X.shape[1])])


class MDOFHarmonicBalance:
    """Residual ``R(x, Omega)`` with analytic ``dR/dx`` and ``dR/dOmega``."""

    def __init__(self, model: MDOFModel, harmonics: int, *, time_samples: int | None = None,
                 quadrature: str = "auto", nodes: int | None = None):
        self.model = model
        self.harmonics = int(harmonics)
        self.basis = b = HarmonicBasis(self.harmonics, time_samples or 0)
        self.Cd, groups = model.coordinates()
        self.m = self.Cd.shape[0]
        self.nb = b.size
        self.n_unknowns = self.m * b.size
        self._elements = [
            ([make_quadrature(b, e.law, quadrature, nodes) for e in g if e.on == "displacement"],
             [make_quadrature(b, e.law, quadrature, nodes) for e in g if e.on == "velocity"])
            for g in groups]
        self._single = self.m == 1 and sum(len(d) + len(v) for d, v in self._elements) == 1
        # one element coordinate: harmonic k of G acts on (a_k, b_k) as  gr * V + gi * V[swap]
        kk = b.k
        self._kidx = kk
        self._swap = np.arange(b.size)
        self._swap[1::2] += 1
        self._swap[2::2] -= 1
        self._sign = np.zeros(b.size)
        self._sign[1::2] = 1.0
        self._sign[2::2] = -1.0
        self._has_velocity = any(len(v) for _, v in self._elements)
        self._kh = np.arange(b.H + 1, dtype=float)
        self._I = np.eye(self.n_unknowns)
        self._scalar = model.ndof == 1
        if self._scalar:
            self._mck = (float(model.M[0, 0]), float(model.C[0, 0]), float(model.K[0, 0]))
            self._c2 = (self.Cd[:, 0][:, None] * self.Cd[:, 0][None, :])[None]
            if self.Cd.shape[0] == 1:  # per-harmonic receptance constants (see _operator)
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
            self._S[i * b.size + self._swap[i], 2 * kk[i] + 1] += self._sign[i]
        self._var = self._variational_constants()
        self.nfev = 0

    # ------------------------------------------------------------ linear part
    def receptance(self, w):
        """Receptance matrices (K - w^2 M + i w C)^-1 for an array of frequencies, (len, n, n)."""
        md = self.model
        w = np.atleast_1d(np.asarray(w, dtype=float))
        Z = md.K[None] - (w * w)[:, None, None] * md.M[None] + 1j * w[:, None, None] * md.C[None]
        if self._scalar:
            return 1.0 / Z
        return np.linalg.inv(Z)

    def _linear(self, Omega):
        """Per-Omega pieces: G_k, dG_k/dOmega (complex (H+1, m, m)), forcing response e, de/dOmega."""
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
        if self.harmonics >= 1:
            with np.errstate(invalid="ignore"):
                uf = Cd @ (Hk[1] @ md.force)
                duf = Cd @ (dH[1] @ md.force)
            idx = np.arange(self.m) * self.nb
            e[idx + 1], e[idx + 2] = uf.real, -uf.imag
            de[idx + 1], de[idx + 2] = duf.real, -duf.imag
        if self.m == 1:  # per-coefficient real factors of the complex harmonic multiplication
            g, dg = G[:, 0, 0], dG[:, 0, 0]
            kidx, sign = self._kidx, self._sign
            self._fast = (g.real[kidx], sign * g.imag[kidx], dg.real[kidx], sign * dg.imag[kidx])
        self._cache = (G, dG, e, de, Hk)
        self._cache_omega = Omega
        return self._cache

    # ------------------------------------------------------------ nonlinear part
    def _operator(self, Omega):
        """One element coordinate (m = 1): the real (2H+1) x (2H+1) matrices of x -> G x and d/dOmega.

        G_k = c^T H_k c acts on (a_k, b_k) as the complex multiplication by G_k,
        i.e. ``Gm = S [Re G_0, Im G_0, Re G_1, ...]`` with a constant 0/+-1 matrix S;
        returns ``(Gm, dGm, e, de)`` with the forcing response e (cached per Omega).
        For one DOF, ``G_k = c^2 / (K - (k Omega)^2 M + i k Omega C)`` is computed
        harmonic by harmonic in Python complex arithmetic up to H = 4 (cheaper than
        numpy calls on arrays of H + 1 numbers), with numpy beyond.
        """
        if self._op_omega == Omega:
            return self._op
        nb = self.nb
        if self._scalar:
            m0, c0, k0 = self._mck
            c2 = self._c2s
            finite = True
            if self.harmonics <= 4:
                g_parts, dg_parts = [], []
                for k in range(self.harmonics + 1):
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
            if self.harmonics >= 1:
                g1, dg1 = complex(V[0, 2], V[0, 3]), complex(V[1, 2], V[1, 3])
                uf, duf = g1 * self._fc, dg1 * self._fc
                e[1], e[2], de[1], de[2] = uf.real, -uf.imag, duf.real, -duf.imag
        else:
            G, dG, e, de, _ = self._linear(Omega)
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

    def force(self, x, Omega, jacobian: bool = True):
        """Element-force coefficients F (m (2H+1)), block-diagonal dF/dx, dF/dOmega."""
        b = self.basis
        nb = self.nb
        x = np.asarray(x, dtype=float)
        if self._single:
            disp, vel = self._elements[0]
            if disp:
                F, J = disp[0].evaluate(x, jacobian)
                return F, J, (np.zeros(nb) if jacobian else None)
            Dx = b.D @ x
            F, Jq = vel[0].evaluate(Omega * Dx, jacobian)
            if not jacobian:
                return F, None, None
            return F, Omega * (Jq @ b.D), Jq @ Dx
        xs = x.reshape(self.m, nb)
        F = np.zeros((self.m, nb))
        J = np.zeros((self.n_unknowns, self.n_unknowns)) if jacobian else None
        dF = np.zeros((self.m, nb)) if jacobian else None
        for j, (disp, vel) in enumerate(self._elements):
            xj = xs[j]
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
        F, _, _ = self.force(x, Omega, jacobian=False)
        if self.m == 1:
            Gm, _, e, _ = self._operator(Omega)
            return np.asarray(x, dtype=float) - e + Gm @ F
        G, _, e, _, _ = self._linear(Omega)
        return np.asarray(x, dtype=float) - e + apply_harmonic(G, F, self.m, self.nb)

    def linearize(self, x, Omega, need_lambda: bool = True):
        self.nfev += 1
        x = np.asarray(x, dtype=float)
        F, JF, dF = self.force(x, Omega)
        m, nb = self.m, self.nb
        if m == 1:  # the cheap path: two small real matrices per Omega
            Gm, dGm, e, de = self._operator(Omega)
            r = x - e + Gm @ F
            J = Gm @ JF
            J += self._I
            if not need_lambda:
                return r, J, None
            dr = dGm @ F - de
            if self._has_velocity:
                dr += Gm @ dF
            return r, J, dr
        G, dG, e, de, _ = self._linear(Omega)
        r = x - e + apply_harmonic(G, F, m, nb)
        J = apply_harmonic(G, JF, m, nb)
        J += self._I
        dr = (apply_harmonic(dG, F, m, nb) + apply_harmonic(G, dF, m, nb) - de) if need_lambda else None
        return r, J, dr

    def initial_guess(self, Omega):
        """The response of the linear part alone (nonlinear elements removed)."""
        return self._linear(Omega)[2].copy()

    def candidate_starts(self, Omega, per_decade: int = 40, decades: float = 9.0):
        """Start values: the linear response, then (one element coordinate only) every
        first-harmonic solution found by an amplitude scan.

        For a trial amplitude A the first harmonic of the element force is
        N(A) A (a describing function, computed by the quadrature), so the
        condensed first-harmonic equation is linear in U: U = u_f / (1 + G_1 N(A));
        the solutions are the roots of |U(A)| - A on a log grid of A.  A generator:
        the scan runs only if the linear start is not enough.
        """
        yield self.initial_guess(Omega)
        if self.m != 1 or self.harmonics < 1:
            return
        G, _, e, _, _ = self._linear(Omega)
        uf = complex(e[1], -e[2])
        if uf == 0:
            return
        amps = abs(uf) * np.logspace(-decades / 3, 2 * decades / 3, int(per_decade * decades) + 1)
        g1 = G[1, 0, 0]
        b = self.basis

        def responses(A):
            """U(A) for an array of amplitudes: the force of x = A cos(theta), all at once where possible."""
            A = np.atleast_1d(np.asarray(A, dtype=float))
            X = np.zeros((self.nb, A.size))
            X[1] = A
            F = np.zeros((self.nb, A.size))
            disp, vel = self._elements[0]
            for q in disp:
                F += _evaluate_columns(q, X)
            for q in vel:
                F += _evaluate_columns(q, Omega * (b.D @ X))
            with np.errstate(divide="ignore", invalid="ignore"):
                N = (F[1] - 1j * F[2]) / A
                return uf / (1.0 + g1 * N)

        from ..solvers.scan import scan_roots

        values = np.abs(responses(amps)) - amps
        for A in scan_roots(lambda A: float(abs(responses(A)[0]) - A), amps, values):
            U = responses(A)[0]
            x = np.zeros(self.n_unknowns)
            x[1], x[2] = U.real, -U.imag
            yield x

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
        for j, (disp, vel) in enumerate(self._elements):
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

    def variational_system(self, x, Omega, m_max: int | None = None):
        """Linearised equations of motion about the orbit x; state ``[y, y']``."""
        from ..stability.periodic import PeriodicLinearSystem

        b = self.basis
        m_max = 2 * self.harmonics if m_max is None else m_max
        A0, B, R, which = self._var
        xs = np.asarray(x, dtype=float).reshape(self.m, self.nb)
        hs = []
        for j, kind, i in which:
            disp, vel = self._elements[j]
            if kind == "d":
                hs.append(disp[i].derivative_harmonics(xs[j], m_max))
            else:
                hs.append(vel[i].derivative_harmonics(Omega * (b.D @ xs[j]), m_max))
        return PeriodicLinearSystem(A0, B, R, np.array(hs).reshape(-1, m_max + 1), float(Omega),
                                    self._exact_coefficients(xs, Omega))

    def _exact_coefficients(self, xs, Omega):
        """theta -> f'(u_j(theta)) per variational term along the orbit (None if a slope is unbounded)."""
        from .aft import finite_slope, pointwise_derivative

        _, _, _, which = self._var
        quads = [self._elements[j][0 if kind == "d" else 1][i] for j, kind, i in which]
        if not all(finite_slope(q) for q in quads):
            return None
        b = self.basis
        signals = [xs[j] if kind == "d" else Omega * (b.D @ xs[j]) for j, kind, _ in which]
        X = np.array(signals).T if signals else np.zeros((self.nb, 0))

        def exact(theta):
            U = b.synthesis(theta) @ X                                    # theta.shape + (terms,)
            return np.stack([pointwise_derivative(q, U[..., k]) for k, q in enumerate(quads)], axis=-1)
        return exact

    def variational_systems(self, xs, Omegas, m_max: int | None = None) -> list:
        """:meth:`variational_system` of many orbits, the derivative harmonics computed for all at once."""
        from ..stability.periodic import PeriodicLinearSystem
        from .aft import derivative_harmonics_many

        b = self.basis
        m_max = 2 * self.harmonics if m_max is None else m_max
        A0, B, R, which = self._var
        Om = np.asarray(Omegas, dtype=float)
        X = np.asarray(xs, dtype=float).reshape(len(Om), self.m, self.nb)
        hs = []
        for j, kind, i in which:
            disp, vel = self._elements[j]
            Xj = X[:, j, :].T                                                   # (nb, P)
            if kind == "d":
                hs.append(derivative_harmonics_many(disp[i], Xj, m_max))
            else:
                hs.append(derivative_harmonics_many(vel[i], (b.D @ Xj) * Om, m_max))
        h = np.stack(hs, axis=1) if hs else np.zeros((len(Om), 0, m_max + 1), dtype=complex)
        return [PeriodicLinearSystem(A0, B, R, h[p], float(Om[p]), self._exact_coefficients(X[p], float(Om[p])))
                for p in range(len(Om))]

    def grazing(self, x, Omega, threshold: float = 1e-4) -> list:
        """Descriptions of the non-smooth elements (power laws, exponent < 1) whose signal grazes zero at x."""
        from .aft import grazing_margin

        b = self.basis
        xs = np.asarray(x, dtype=float).reshape(self.m, self.nb)
        out = []
        for j, (disp, vel) in enumerate(self._elements):
            for kind, quads, signal in (("displacement", disp, xs[j]), ("velocity", vel, Omega * (b.D @ xs[j]))):
                for q in quads:
                    e = getattr(q.law, "exponent", 1.0)
                    if e < 1.0:
                        m = grazing_margin(b, signal)
                        if m < threshold:
                            out.append(f"the power law (exponent {e:g}) on element coordinate {j} ({kind}) grazes "
                                       f"zero (an extremum at {m:.1e} of its maximum)")
        return out

    # ------------------------------------------------------------ results
    def to_harmonics(self, x, Omega):
        """Complex harmonics of the element coordinates and forces, each (m, H+1)."""
        F, _, _ = self.force(x, Omega, jacobian=False)
        nb = self.nb
        U = HarmonicBasis.to_complex(np.asarray(x).reshape(self.m, nb).T).T
        Fc = HarmonicBasis.to_complex(F.reshape(self.m, nb).T).T
        return U, Fc

    def dof_response(self, x, Omega):
        """Complex harmonics of every DOF, (H+1, ndof)."""
        _, _, _, _, Hk = self._linear(Omega)
        _, Fc = self.to_harmonics(x, Omega)
        load = -(self.Cd.T @ Fc).T                                   # (H+1, n)
        if self.harmonics >= 1:
            load[1] += self.model.force
        return np.einsum("kij,kj->ki", Hk, load)

    def coefficients(self, x):
        return np.asarray(x, dtype=float)

    def from_coefficients(self, c):
        return np.asarray(c, dtype=float)

    def observables_batch(self, lams, X) -> dict:
        """Amplitude (|U_1| of the first coordinate), harmonics and power flow for many points."""
        lams = np.asarray(lams, dtype=float)
        X = np.asarray(X, dtype=float).reshape(lams.size, self.n_unknowns)
        nb, m, md = self.nb, self.m, self.model
        F = np.array([self.force(x, w, jacobian=False)[0] for x, w in zip(X, lams)]).reshape(lams.size, m, nb)
        Xc = X.reshape(lams.size, m, nb)
        U = np.concatenate([Xc[..., :1].astype(complex), Xc[..., 1::2] - 1j * Xc[..., 2::2]], axis=-1)
        Fc = np.concatenate([F[..., :1].astype(complex), F[..., 1::2] - 1j * F[..., 2::2]], axis=-1)
        k = np.arange(self.harmonics + 1)
        w = lams[:, None] * k                                                  # (npts, H+1)
        Hk = self.receptance(w.ravel()).reshape(lams.size, k.size, md.ndof, md.ndof)
        load = -np.einsum("jn,pjk->pkn", self.Cd, Fc)                          # (npts, H+1, n)
        if self.harmonics >= 1:
            load[:, 1, :] += md.force
        y = np.einsum("pkij,pkj->pki", Hk, load)
        v = 1j * w[:, :, None] * y
        P_in = 0.5 * np.real(np.sum(md.force * np.conj(v[:, 1, :]), axis=1)) if self.harmonics else np.zeros(lams.size)
        P_a = np.sum(time_average_batch(Fc, 1j * w[:, None, :] * U), axis=1)
        P_lin = 0.5 * np.real(np.einsum("pki,ij,pkj->p", np.conj(v), md.C, v))
        scale = np.maximum(np.abs(P_in), np.finfo(float).tiny)
        return {"amplitude": np.abs(U[:, 0, 1]) if self.harmonics else np.abs(U[:, 0, 0]),
                "peak": peak_values(U[:, 0, :]), "P_in": P_in, "P_a": P_a, "P_fluid": P_lin,
                "balance": (P_in - P_a - P_lin) / scale}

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
