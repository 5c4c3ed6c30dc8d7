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
from .aft import make_quadrature
from .basis import HarmonicBasis, check_period
from .mdof_linear import CondensedReceptance, apply_harmonic
from .mdof_starts import amplitude_scan_starts, force_ramp_starts, stiffened_start
from .grazing import element_monitors, grazing_notes
from .mdof_variational import MDOFVariational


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
        self.elements = [
            ([make_quadrature(b, e.law, options) for e in g if e.on == "displacement"],
             [make_quadrature(b, e.law, options) for e in g if e.on == "velocity"])
            for g in groups]
        self._single = self.m == 1 and sum(len(d) + len(v) for d, v in self.elements) == 1
        self._has_velocity = any(len(v) for _, v in self.elements)
        self._I = np.eye(self.n_unknowns)
        self.linear = CondensedReceptance(model, b, self.Cd, self.period)
        self._variational = MDOFVariational(self)
        self._monitors = element_monitors(b, self.elements, self.nb, self.period)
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
            disp, vel = self.elements[0]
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
        for j, (disp, vel) in enumerate(self.elements):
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
            Gm, _, e, _ = self.linear.operator(Omega)
            return np.asarray(x, dtype=float) - e + Gm @ F
        G, _, e, _, _ = self.linear.at(Omega)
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
            Gm, dGm, e, de = self.linear.operator(Omega)
            r = x - e + Gm @ F
            J = Gm @ JF
            J += self._I
            if not need_lambda:
                return r, J, None
            dr = dGm @ F - de
            if self._has_velocity:
                dr += Gm @ dF
            return r, J, dr
        G, dG, e, de, _ = self.linear.at(Omega)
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
        return self.linear.at(Omega)[2].copy()

    def candidate_starts(self, Omega):
        """Start values: the linear response, the stiffened linear response (every element replaced by
        its slope at zero, :func:`~hbcont.hb.mdof_starts.stiffened_start`, when one is nonzero), then
        (one element coordinate only) every first-harmonic solution found by an amplitude scan.

        The scan: for a trial amplitude A the first harmonic of the element force is N(A) A,
        so U = u_f / (1 + G_1 N(A)); the roots of |U(A)| - A on a log grid of A (``options.
        scan_per_decade`` per decade over ``options.scan_decades`` decades).  Last a force ramp
        (:func:`~hbcont.hb.mdof_starts.force_ramp_starts`).  Each runs only if those before fail.

        Parameters
        ----------
        Omega : float
            Forcing frequency Omega [rad per unit of the model's time].

        Yields
        ------
        (m (2H+1),) array
        """
        yield self.initial_guess(Omega)
        stiff = stiffened_start(self, Omega)
        if stiff is not None:
            yield stiff
        yield from amplitude_scan_starts(self, Omega)
        yield from force_ramp_starts(self, Omega)

    def variational_system(self, x, Omega, m_max: int | None = None, mode_cutoff: float | None = None):
        """Linearised equations of motion about the orbit x; state ``[y, y']`` (:mod:`hbcont.hb.mdof_variational`).

        Parameters
        ----------
        x : (m (2H+1),) array
            The orbit's coefficients.
        Omega : float
            Forcing frequency.
        m_max : int, optional
            Highest harmonic of the periodic coefficients (default 2H).
        mode_cutoff : float, optional
            Drop modes off the element DOFs above ``mode_cutoff (H + 1) Omega / n`` (:mod:`hbcont.hb.mdof_interior`).

        Returns
        -------
        PeriodicLinearSystem
        """
        return self._variational.system(x, Omega, m_max, mode_cutoff)

    def variational_systems(self, xs, Omegas, m_max: int | None = None, mode_cutoff: float | None = None) -> list:
        """:meth:`variational_system` of many orbits, the derivative harmonics computed for all at once.

        Parameters
        ----------
        xs : sequence of (m (2H+1),) arrays
        Omegas : sequence of float
        m_max : int, optional
        mode_cutoff : float, optional
            As for :meth:`variational_system`.

        Returns
        -------
        list of PeriodicLinearSystem
        """
        return self._variational.systems(xs, Omegas, m_max, mode_cutoff)

    def grazing(self, x, Omega) -> list:
        """Notes on the element laws with exponent < 1 grazing zero at x (:func:`~hbcont.hb.grazing.grazing_notes`).

        Parameters
        ----------
        x : (m (2H+1),) array
        Omega : float

        Returns
        -------
        list of str
        """
        return grazing_notes(self._monitors, x, Omega, self.options)

    def grazing_monitors(self):
        """The :class:`~hbcont.hb.grazing.LawMonitor` of every element law with exponent < 1 (a list)."""
        return list(self._monitors)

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
        _, _, _, _, Hk = self.linear.at(Omega)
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
            The unknowns (real coefficients ``[a0, a1, b1, ..., aH, bH]`` per coordinate).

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

        Returns
        -------
        (m (2H+1),) array
        """
        return np.asarray(c, dtype=float)
