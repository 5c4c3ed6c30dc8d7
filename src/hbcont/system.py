"""The one System type: a harmonic-balance residual plus what a branch stores about each solution.

Implements :class:`hbcont._typing.System`; :func:`hbcont.problem.build_system` builds it.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ._version import __version__


#: per-point arrays of a branch with no points (what an empty observables call returns)
EMPTY_OBSERVABLES = ("amplitude", "peak", "E_k", "P_in", "P_a", "P_fluid", "balance")


@dataclass(eq=False)
class System:
    """A harmonic-balance residual plus what a branch stores about each of its solutions.

    Implements :class:`hbcont._typing.System`: the residual protocol (delegated to
    ``res``), ``observables_batch`` (power flow and peak by the model's observer)
    and ``attrs`` (the model's scales, for the stored branch).

    Attributes
    ----------
    res : HarmonicBalance
        The residual (:class:`~hbcont.hb.ship_residual.ShipHarmonicBalance`,
        :class:`~hbcont.hb.first_harmonic.PaperFirstHarmonic` or
        :class:`~hbcont.hb.mdof_residual.MDOFHarmonicBalance`).
    observer : callable
        ``observer(res, lams, X) -> dict`` of per-point arrays (:mod:`hbcont.postprocess.power`).
    describe : callable
        ``describe(model) -> dict`` of scalars for the branch attributes.
    orbiter : OrbitBuilder, optional
        How one solution is synthesised over its period (:class:`~hbcont.postprocess.orbit.OrbitBuilder`:
        :mod:`hbcont.postprocess.ship_orbit`, :mod:`hbcont.postprocess.mdof_orbit`).
    """

    res: object
    observer: Callable
    describe: Callable
    orbiter: object = None

    # ------------------------------------------------------------ residual protocol
    @property
    def model(self):
        """The model of the residual (ShipModel or MDOFModel)."""
        return self.res.model

    @property
    def harmonics(self) -> int:
        """H of the harmonic balance."""
        return self.res.harmonics

    @property
    def n_unknowns(self) -> int:
        """Length of the unknown vector x."""
        return self.res.n_unknowns

    @property
    def period(self) -> int:
        """n of period-n orbits (1: the forcing period)."""
        return self.res.period

    def residual(self, x, lam):
        """R(x, Omega) of the residual.

        Parameters
        ----------
        x : array
            The residual's unknowns (n_unknowns,).
        lam : float
            The frequency Omega (nondimensional encounter frequency for the ship).

        Returns
        -------
        (n_unknowns,) array
        """
        return self.res.residual(x, lam)

    def linearize(self, x, lam, need_lambda=True):
        """``(R, dR/dx, dR/dOmega)``; the last is None when ``need_lambda`` is False.

        Parameters
        ----------
        x : array
            The residual's unknowns (n_unknowns,).
        lam : float
            The frequency Omega (nondimensional encounter frequency for the ship).
        need_lambda : bool
            Also compute dR/dOmega (default True).

        Returns
        -------
        tuple
        """
        return self.res.linearize(x, lam, need_lambda)

    def initial_guess(self, lam):
        """One start value at Omega (the linear response).

        Parameters
        ----------
        lam : float
            The frequency Omega (nondimensional encounter frequency for the ship).

        Returns
        -------
        (n_unknowns,) array
        """
        return self.res.initial_guess(lam)

    def candidate_starts(self, lam):
        """Start values at Omega, best first (an iterable; computed lazily where expensive).

        Parameters
        ----------
        lam : float
            The frequency Omega (nondimensional encounter frequency for the ship).

        Returns
        -------
        iterable of (n_unknowns,) arrays
        """
        return self.res.candidate_starts(lam)

    def coefficients(self, x):
        """The stored real coefficients ``[a0, a1, b1, ...]`` of a solution's analysed coordinates.

        Parameters
        ----------
        x : array
            The residual's unknowns (n_unknowns,).

        Returns
        -------
        array
            One row of ``Branch.coefficients``.
        """
        return self.res.coefficients(x)

    def from_coefficients(self, c):
        """Inverse of :meth:`coefficients`: the unknowns of stored coefficients.

        Parameters
        ----------
        c : array
            One row of ``Branch.coefficients``.

        Returns
        -------
        (n_unknowns,) array
        """
        return self.res.from_coefficients(c)

    def to_harmonics(self, x, Omega):
        """Complex harmonics ``(U_k, F_k)`` of the analysed coordinates and of their nonlinear forces.

        Parameters
        ----------
        x : array
            The residual's unknowns (n_unknowns,).
        Omega : float
            The frequency.

        Returns
        -------
        tuple of complex arrays
        """
        return self.res.to_harmonics(x, Omega)

    def linear_response(self, x, Omega):
        """Complex harmonics of the linear structure's coordinates: hull modes (H+1, n_modes) or every DOF (H+1, ndof).

        Parameters
        ----------
        x : array
            The residual's unknowns (n_unknowns,).
        Omega : float
            The frequency.

        Returns
        -------
        complex array
        """
        return self.res.linear_response(x, Omega)

    def variational_system(self, x, lam, m_max=None, mode_cutoff=None):
        """Linearised equations of motion about solution x (for Hill's method and the monodromy).

        Parameters
        ----------
        x : array
            The residual's unknowns (n_unknowns,).
        lam : float
            The frequency Omega (nondimensional encounter frequency for the ship).
        m_max : int, optional
            Highest Fourier coefficient of the periodic coefficients (default 2H).
        mode_cutoff : float, optional
            Ship only: keep the hull modes with ``Xi_n <= mode_cutoff max((H + 1) Omega, 1)``.

        Returns
        -------
        PeriodicLinearSystem
        """
        return self.res.variational_system(x, lam, m_max, mode_cutoff)

    def variational_systems(self, xs, lams, m_max=None, mode_cutoff=None) -> list:
        """:meth:`variational_system` for many solutions (vectorised where the residual can).

        Parameters
        ----------
        xs : sequence of arrays
            The solutions.
        lams : sequence of float
            Their frequencies.
        m_max : int, optional
        mode_cutoff : float, optional
            As for :meth:`variational_system`.

        Returns
        -------
        list of PeriodicLinearSystem
        """
        return self.res.variational_systems(xs, lams, m_max, mode_cutoff)

    def grazing(self, x, lam) -> list:
        """Descriptions of the force laws with an unbounded slope whose signal grazes zero at x.

        Parameters
        ----------
        x : array
            The residual's unknowns (n_unknowns,).
        lam : float
            The frequency Omega (nondimensional encounter frequency for the ship).

        Returns
        -------
        list of str
            Empty when none grazes (always for the paper's closed form).
        """
        return self.res.grazing(x, lam)

    def stall_note(self, x, lam) -> str:
        """Why a step size collapsed at (x, lam), when the residual knows.

        Parameters
        ----------
        x : array
            The residual's unknowns (n_unknowns,).
        lam : float
            The frequency Omega (nondimensional encounter frequency for the ship).

        Returns
        -------
        str
            A sentence fragment naming a law with exponent below 1 grazing zero there
            (Newton cannot cross such a point), or "".
        """
        found = self.grazing(x, lam)
        if not found:
            return ""
        return (f"at the last point (Omega = {lam:.10g}) {'; '.join(found)}: a force law with exponent below 1 is "
                f"not differentiable where a zero pair is born, so Newton cannot cross this grazing point (a "
                f"property of the model, not of the step size; `trace` goes on from the other end of the window).")

    # ------------------------------------------------------------ what a branch stores
    def observables_batch(self, lams, X) -> dict:
        """Per-point arrays of the solutions X at lams (amplitude, peak, power flow, balance).

        Parameters
        ----------
        lams : (k,) array_like
            Frequencies.
        X : (k, n_unknowns) array_like
            The solutions.

        Returns
        -------
        dict of (k,) arrays
            ``amplitude``, ``peak``, ``P_in``, ``P_a``, ``P_fluid``, ``balance`` and,
            for the ship, ``E_k`` (:mod:`hbcont.postprocess.power`; ship powers in
            units of M a^2 Omega0^3).
        """
        lams = np.asarray(lams, dtype=float)
        if not lams.size:
            return {k: np.zeros(0) for k in EMPTY_OBSERVABLES}
        return {k: np.asarray(v, dtype=float) for k, v in self.observer(self.res, lams, np.asarray(X)).items()}

    def orbit(self, x, Omega, **kw):
        """One solution over its (n-fold) period: time histories, instantaneous powers, spectra.

        Parameters
        ----------
        x : array
            The solution (the residual's unknowns).
        Omega : float
            Its frequency.
        **kw
            ``stations``, ``options`` (OrbitOptions), ``name``, ``attrs`` of the model's orbit builder.

        Returns
        -------
        Orbit
        """
        return self._orbiter().build(self, x, Omega, **kw)

    def check_stations(self, stations=None):
        """The validated hull stations x / L of this model (None for models without a hull).

        Parameters
        ----------
        stations : sequence of float or str, optional
            As for :func:`hbcont.postprocess.ship_orbit.hull_stations`.

        Returns
        -------
        array or None

        Raises
        ------
        InputError
            An unknown station, or stations for a model without a hull.
        """
        return self._orbiter().stations(self.model, stations)

    def _orbiter(self):
        if self.orbiter is None:
            from .errors import InputError
            raise InputError("system", type(self.res).__name__, "has no orbit builder; build it with build_system")
        return self.orbiter

    def attrs(self) -> dict:
        """Branch attributes describing the model: harmonics, exponents, scales, hbcont version.

        Returns
        -------
        dict
            ``harmonics``, ``period``, ``model``, ``Omega0``, ``power_scale``, ``hbcont_version``
            and, for the ship, ``p`` and ``q``.
        """
        out = {"harmonics": self.harmonics, "period": self.period}
        out.update(self.describe(self.model))
        out["hbcont_version"] = __version__
        return out
