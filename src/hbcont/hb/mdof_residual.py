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
from ..options import HBOptions
from ..solvers.scan import scan_roots
from .aft import make_quadrature
from .basis import HarmonicBasis, check_period
from .mdof_linear import CondensedReceptance, apply_harmonic
from .signals import grazing_margin
from .variational import PeriodicLinearSystem


class MDOFHarmonicBalance:
    """Residual ``R(x, Omega)`` of an MDOF model condensed onto its element coordinates (see the module docstring).

    Analytic ``dR/dx`` and ``dR/dOmega``; implements :class:`hbcont._typing.HarmonicBalance`.

    Parameters
    ----------
    model : MDOFModel
    harmonics : int
        H >= 1.
    options : HBOptions
        Sample grid, quadratures, amplitude scan of the fresh starts, grazing diagnostic.
    period : int
        n >= 1: orbits of period n 2 pi / Omega in harmonics of Omega / n (the force acts at
        harmonic n; H >= n).

    Attributes
    ----------
    Cd : (m, ndof) array
        The distinct element directions (:meth:`MDOFModel.coordinates`).
    m, nb : int
        Number of element coordinates and 2H+1.
    n_unknowns : int
        m (2H+1).
    linear : CondensedReceptance
        The linear part.
    nfev : int
        Residual and linearisation calls so far.

    Examples
    --------
    >>> from hbcont.hb.mdof_residual import MDOFHarmonicBalance
    >>> from hbcont.models.mdof import duffing
    >>> from hbcont.solvers.newton import newton
    >>> hb = MDOFHarmonicBalance(duffing(), 3)
    >>> x = newton(lambda z: hb.linearize(z, 1.5, False)[:2], hb.initial_guess(1.5)).x
    >>> hb.n_unknowns, round(float(abs(hb.to_harmonics(x, 1.5)[0][0, 1])), 6)
    (7, 0.248969)
    """

    def __init__(self, model: MDOFModel, harmonics: int, *, options: HBOptions = HBOptions(), period: int = 1):
        self.model = model
        self.harmonics = int(harmonics)
        self.period = check_period(period, self.harmonics)
        self.options = options
        self.basis = b = HarmonicBasis(self.harmonics, options.samples(self.harmonics))
        self.Cd, groups = model.coordinates()
        self.m = self.Cd.shape[0]
        self.nb = b.size
        self.n_unknowns = self.m * b.size
        self._elements = [
            ([make_quadrature(b, e.law, options) for e in g if e.on == "displacement"],
             [make_quadrature(b, e.law, options) for e in g if e.on == "velocity"])
            for g in groups]
        self._single = self.m == 1 and sum(len(d) + len(v) for d, v in self._elements) == 1
        self._has_velocity = any(len(v) for _, v in self._elements)
        self._I = np.eye(self.n_unknowns)
        self.linear = CondensedReceptance(model, b, self.Cd, self.period)
        self._var = self._variational_constants()
        self.nfev = 0

    def receptance(self, w):
        """Receptance matrices (K - w^2 M + i w C)^-1 for an array of frequencies.

        Parameters
        ----------
        w : float or (len,) array_like
            Frequencies (the model's units; k Omega for harmonic k).

        Returns
        -------
        (len, ndof, ndof) complex array
        """
        return self.linear.receptance(w)

    def _linear(self, Omega):
        return self.linear.at(Omega)

    def _operator(self, Omega):
        return self.linear.operator(Omega)

    def force(self, x, Omega, jacobian: bool = True):
        """Coefficients of the element forces F(u) and their derivatives.

        Parameters
        ----------
        x : (m (2H+1),) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of each element coordinate, coordinate after coordinate.
        Omega : float
            Forcing frequency Omega [rad per unit of the model's time].  Velocity elements act on Omega du/dtheta.
        jacobian : bool
            Also return the derivatives (default True).

        Returns
        -------
        (F, J, dF)
            F (m (2H+1),) the summed force coefficients per coordinate, J = dF/dx
            (block diagonal, one (2H+1) block per coordinate) and dF = dF/dOmega; J
            and dF are None when ``jacobian`` is False.
        """
        b = self.basis
        nb = self.nb
        wb = Omega / self.period                    # the velocity of x is (Omega / n) D x
        x = np.asarray(x, dtype=float)
        if self._single:
            disp, vel = self._elements[0]
            if disp:
                F, J = disp[0].evaluate(x, jacobian)
                return F, J, (np.zeros(nb) if jacobian else None)
            Dx = b.D @ x
            F, Jq = vel[0].evaluate(wb * Dx, jacobian)
            if not jacobian:
                return F, None, None
            return F, wb * (Jq @ b.D), Jq @ Dx / self.period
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
                f, Jq = q.evaluate(wb * Dx, jacobian)
                F[j] += f
                if jacobian:
                    J[sl, sl] += wb * (Jq @ b.D)
                    dF[j] += Jq @ Dx / self.period
        return F.ravel(), J, (dF.ravel() if jacobian else None)

    # ------------------------------------------------------------ protocol
    def residual(self, x, Omega):
        """The harmonic-balance residual R(x, Omega), ``R_k = U_k - delta_k1 Cd H_1 f + G_k F_k(U)``.

        Parameters
        ----------
        x : (m (2H+1),) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of each element coordinate, coordinate after coordinate.
        Omega : float
            Forcing frequency Omega [rad per unit of the model's time].

        Returns
        -------
        array, the shape of ``x``
        """
        self.nfev += 1
        F, _, _ = self.force(x, Omega, jacobian=False)
        if self.m == 1:
            Gm, _, e, _ = self._operator(Omega)
            return np.asarray(x, dtype=float) - e + Gm @ F
        G, _, e, _, _ = self._linear(Omega)
        return np.asarray(x, dtype=float) - e + apply_harmonic(G, F, self.m, self.nb)

    def linearize(self, x, Omega, need_lambda: bool = True):
        """``(R, dR/dx, dR/dOmega)`` at (x, Omega), all analytic.

        For one element coordinate (m = 1) the linear part is two small real matrices per Omega.

        Parameters
        ----------
        x : (m (2H+1),) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of each element coordinate, coordinate after coordinate.
        Omega : float
            Forcing frequency Omega [rad per unit of the model's time].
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
        """The response of the linear part alone (nonlinear elements removed).

        Parameters
        ----------
        Omega : float
            Forcing frequency Omega [rad per unit of the model's time].

        Returns
        -------
        (m (2H+1),) array
            ``Cd H_1 f`` in the first harmonic of each coordinate, zero elsewhere.
        """
        return self._linear(Omega)[2].copy()

    def candidate_starts(self, Omega):
        """Start values: the linear response, then (one element coordinate only) every
        first-harmonic solution found by an amplitude scan.

        For a trial amplitude A the first harmonic of the element force is
        N(A) A (a describing function, computed by the quadrature), so the
        condensed first-harmonic equation is linear in U: U = u_f / (1 + G_1 N(A));
        the solutions are the roots of |U(A)| - A on a log grid of A
        (:func:`~hbcont.solvers.scan.scan_roots`).  A generator: the scan runs only if
        the linear start is not enough.  The grid has ``options.scan_per_decade``
        points per decade over ``options.scan_decades`` decades, a third of them
        below the linear response.

        Parameters
        ----------
        Omega : float
            Forcing frequency Omega [rad per unit of the model's time].

        Yields
        ------
        (m (2H+1),) array
        """
        yield self.initial_guess(Omega)
        if self.m != 1 or self.harmonics < 1:
            return
        G, _, e, _, _ = self._linear(Omega)
        n = self.period
        uf = complex(e[2 * n - 1], -e[2 * n])
        if uf == 0:
            return
        per_decade, decades = self.options.scan_per_decade, self.options.scan_decades
        amps = abs(uf) * np.logspace(-decades / 3, 2 * decades / 3, int(per_decade * decades) + 1)
        g1 = G[n, 0, 0]
        b = self.basis

        def responses(A):
            """U(A) for an array of amplitudes: the force of x = A cos(theta), all at once where possible."""
            A = np.atleast_1d(np.asarray(A, dtype=float))
            X = np.zeros((self.nb, A.size))
            X[2 * n - 1] = A
            F = np.zeros((self.nb, A.size))
            disp, vel = self._elements[0]
            for q in disp:
                F += q.evaluate_columns(X)
            for q in vel:
                F += q.evaluate_columns(Omega / n * (b.D @ X))
            with np.errstate(divide="ignore", invalid="ignore"):
                N = (F[2 * n - 1] - 1j * F[2 * n]) / A
                return uf / (1.0 + g1 * N)

        values = np.abs(responses(amps)) - amps
        for A in scan_roots(lambda A: float(abs(responses(A)[0]) - A), amps, values):
            U = responses(A)[0]
            x = np.zeros(self.n_unknowns)
            x[2 * n - 1], x[2 * n] = U.real, -U.imag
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

    def variational_system(self, x, Omega, m_max: int | None = None, mode_cutoff: float | None = None):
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
            disp, vel = self._elements[j]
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
        quads = [self._elements[j][0 if kind == "d" else 1][i] for j, kind, i in which]
        if not all(q.finite_slope for q in quads):
            return None
        b = self.basis
        signals = [xs[j] if kind == "d" else Omega * (b.D @ xs[j]) for j, kind, _ in which]
        X = np.array(signals).T if signals else np.zeros((self.nb, 0))

        def exact(theta):
            U = b.synthesis(theta) @ X                                    # theta.shape + (terms,)
            return np.stack([q.pointwise_derivative(U[..., k]) for k, q in enumerate(quads)], axis=-1)
        return exact

    def variational_systems(self, xs, Omegas, m_max: int | None = None, mode_cutoff: float | None = None) -> list:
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
            disp, vel = self._elements[j]
            Xj = X[:, j, :].T                                                   # (nb, P)
            if kind == "d":
                hs.append(disp[i].derivative_harmonics_many(Xj, m_max))
            else:
                hs.append(vel[i].derivative_harmonics_many((b.D @ Xj) * Om, m_max))
        h = np.stack(hs, axis=1) if hs else np.zeros((len(Om), 0, m_max + 1), dtype=complex)
        return [PeriodicLinearSystem(A0, B, R, h[p], float(Om[p]), self._exact_coefficients(X[p], float(Om[p])))
                for p in range(len(Om))]

    def grazing(self, x, Omega) -> list:
        """Descriptions of the elements with an unbounded slope (exponent < 1) whose signal grazes zero at x.

        The margin is :func:`~hbcont.hb.signals.grazing_margin`, compared with ``options.grazing_threshold``.

        Parameters
        ----------
        x : (m (2H+1),) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of each element coordinate, coordinate after coordinate.
        Omega : float
            Forcing frequency Omega [rad per unit of the model's time].

        Returns
        -------
        list of str
            One sentence fragment per grazing element; empty when none grazes.
        """
        b = self.basis
        threshold = self.options.grazing_threshold
        xs = np.asarray(x, dtype=float).reshape(self.m, self.nb)
        out = []
        for j, (disp, vel) in enumerate(self._elements):
            velocity = Omega / self.period * (b.D @ xs[j])
            for kind, quads, signal in (("displacement", disp, xs[j]), ("velocity", vel, velocity)):
                for q in quads:
                    if not q.finite_slope:
                        e = q.law.exponent
                        m = grazing_margin(b, signal, self.options.grazing_samples)
                        if m < threshold:
                            out.append(f"the power law (exponent {e:g}) on element coordinate {j} ({kind}) grazes "
                                       f"zero (an extremum at {m:.1e} of its maximum)")
        return out

    # ------------------------------------------------------------ results
    def to_harmonics(self, x, Omega):
        """Complex harmonics of the element coordinates and of their forces.

        Parameters
        ----------
        x : (m (2H+1),) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of each element coordinate, coordinate after coordinate.
        Omega : float
            Forcing frequency Omega [rad per unit of the model's time].

        Returns
        -------
        (U, F)
            Two (m, H+1) complex arrays.
        """
        F, _, _ = self.force(x, Omega, jacobian=False)
        nb = self.nb
        U = HarmonicBasis.to_complex(np.asarray(x).reshape(self.m, nb).T).T
        Fc = HarmonicBasis.to_complex(F.reshape(self.m, nb).T).T
        return U, Fc

    def linear_response(self, x, Omega):
        """Complex harmonics of every DOF, ``y_k = H_k (delta_kn f - Cd^T F_k)`` (harmonic k at k Omega / n).

        Parameters
        ----------
        x : (m (2H+1),) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of each element coordinate, coordinate after coordinate.
        Omega : float
            Forcing frequency Omega [rad per unit of the model's time].

        Returns
        -------
        (H+1, ndof) complex array
        """
        _, _, _, _, Hk = self._linear(Omega)
        _, Fc = self.to_harmonics(x, Omega)
        load = -(self.Cd.T @ Fc).T                                   # (H+1, n)
        if self.harmonics >= self.period:
            load[self.period] += self.model.force
        return np.einsum("kij,kj->ki", Hk, load)

    def coefficients(self, x):
        """The stored coefficients of a solution: x itself.

        Parameters
        ----------
        x : (m (2H+1),) array
            Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of each element coordinate, coordinate after coordinate.

        Returns
        -------
        (m (2H+1),) array
        """
        return np.asarray(x, dtype=float)

    def from_coefficients(self, c):
        """Inverse of :meth:`coefficients` (the identity).

        Parameters
        ----------
        c : (m (2H+1),) array
            Stored coefficients.

        Returns
        -------
        (m (2H+1),) array
        """
        return np.asarray(c, dtype=float)
