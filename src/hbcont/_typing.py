"""The protocols the algorithms are written against, declared once, and array aliases.

* :class:`Residual` — what pseudo-arclength continuation, fold location and fold
  curves need: ``R(x, lam)`` and its derivatives (a circle ``x^2 + lam^2 - 1`` is one).
* :class:`StartingResidual` — plus start values, for sweeps and for the search of
  disconnected pieces and isolated branches.
* :class:`HarmonicBalance` — what every harmonic-balance residual of :mod:`hbcont.hb`
  offers (the ship's multi-harmonic balance, the paper's closed form, MDOF models):
  the unknowns' Fourier coefficients, harmonics of the orbit, variational systems
  for stability, grazing diagnostics.
* :class:`System` — a harmonic-balance residual together with what a branch stores
  about each solution (:class:`hbcont.problem.System` implements it).
* :class:`Quadrature` and :class:`ForceLaw` — the pieces of the AFT.

A residual that lacks a capability does not leave the method out: it implements it
with the documented degenerate answer (the closed form has no grazing points: an
empty list; an MDOF model ignores the hull-mode cutoff), so no algorithm probes
for attributes.
"""
from __future__ import annotations

from typing import Iterable, Protocol, runtime_checkable

import numpy as np

#: a real vector or matrix (numpy array of floats)
Array = np.ndarray
#: complex harmonics U_k, k = 0..H
ComplexArray = np.ndarray


@runtime_checkable
class Residual(Protocol):
    """``R(x, lam) = 0`` with n equations in n unknowns x and a parameter lam."""

    n_unknowns: int

    def residual(self, x: Array, lam: float) -> Array:
        """R(x, lam), shape (n,)."""

    def linearize(self, x: Array, lam: float, need_lambda: bool = True) -> tuple:
        """``(R, dR/dx, dR/dlam)``; the last is None when ``need_lambda`` is False."""


@runtime_checkable
class StartingResidual(Residual, Protocol):
    """A residual that also proposes start values at a parameter value."""

    def initial_guess(self, lam: float) -> Array:
        """One start value (for harmonic balance: the linear response)."""

    def candidate_starts(self, lam: float) -> Iterable[Array]:
        """Start values, best first; may be a generator (computed only as far as it is used)."""

    def stall_note(self, x: Array, lam: float) -> str:
        """Why a continuation may have stalled at (x, lam), as a sentence fragment, or ""."""

    def grazing_monitors(self) -> list:
        """One :class:`GrazingMonitor` per force law with an unbounded slope (empty when there is none)."""


@runtime_checkable
class HarmonicBalance(Protocol):
    """A harmonic-balance residual of :mod:`hbcont.hb` (unknowns and Fourier coefficients of an orbit)."""

    model: object
    harmonics: int
    n_unknowns: int

    def residual(self, x: Array, Omega: float) -> Array:
        """R(x, Omega) of the harmonic balance, shape (n_unknowns,)."""
        ...

    def linearize(self, x: Array, Omega: float, need_lambda: bool = True) -> tuple:
        """``(R, dR/dx, dR/dOmega)`` at (x, Omega); the last is None when ``need_lambda`` is False."""
        ...

    def initial_guess(self, Omega: float) -> Array:
        """One start value at Omega: the response of the linear part (or linearised model)."""
        ...

    def candidate_starts(self, Omega: float) -> Iterable[Array]:
        """Start values at Omega, best first; may be a generator (computed only as far as it is used)."""
        ...

    def coefficients(self, x: Array) -> Array:
        """The analysed coordinates' real coefficients ``[a0, a1, b1, ...]`` (the stored ``coefficients``)."""

    def from_coefficients(self, c: Array) -> Array:
        """Inverse of :meth:`coefficients`."""

    def to_harmonics(self, x: Array, Omega: float) -> tuple:
        """Complex harmonics ``(U_k, F_k)`` of the analysed coordinates and their nonlinear forces."""

    def linear_response(self, x: Array, Omega: float) -> ComplexArray:
        """Complex harmonics of the linear structure's coordinates (hull modes, or every DOF), (H+1, n)."""

    def variational_system(self, x: Array, Omega: float, m_max: int | None = None,
                           mode_cutoff: float | None = None):
        """The linearised equations of motion about the orbit (:class:`hbcont.hb.variational.PeriodicLinearSystem`)."""

    def variational_systems(self, xs, Omegas, m_max: int | None = None, mode_cutoff: float | None = None) -> list:
        """:meth:`variational_system` of many orbits."""

    def grazing(self, x: Array, Omega: float) -> list:
        """One description per law with an unbounded slope whose signal grazes zero at x (else empty)."""

    def grazing_monitors(self) -> list:
        """One :class:`GrazingMonitor` per law with an unbounded slope (empty for smooth models)."""


@runtime_checkable
class GrazingMonitor(Protocol):
    """The grazing geometry of one non-smooth law along a branch (:class:`hbcont.hb.grazing.LawMonitor`).

    What :mod:`hbcont.continuation.grazing` needs to cross and locate grazing points.
    """

    name: str

    def count(self, x: Array, lam: float) -> int:
        """Number of zero crossings of the law's signal (changes by two at a grazing point)."""

    def margin(self, x: Array, lam: float, near: float | None = None) -> tuple:
        """``(s, theta)``: signed margin of the extremum closest to zero (or nearest the phase ``near``)."""

    def pair_phase(self, x: Array, lam: float) -> float:
        """Phase of the shortest interval between zero crossings (where a newborn pair sits)."""


@runtime_checkable
class System(HarmonicBalance, StartingResidual, Protocol):
    """A harmonic-balance residual plus what a branch stores about its solutions."""

    res: HarmonicBalance

    def observables_batch(self, lams: Array, X: Array) -> dict:
        """Per-point arrays (amplitude, peak, E_k, P_in, P_a, P_fluid, balance) of many solutions."""

    def attrs(self) -> dict:
        """Scalars that describe the model (harmonics, exponents, scales, version)."""


@runtime_checkable
class ForceLaw(Protocol):
    """A scalar force law f(u) of a displacement or a velocity (:mod:`hbcont.models.nonlinear`)."""

    coefficient: float
    smooth: bool          # a polynomial: a uniform AFT grid is exact
    degree: int           # its degree (0 when not a polynomial)
    bounded_slope: bool   # f' finite everywhere
    quadrature: str       # "power", "breakpoints", "uniform" or "hysteretic" (hbcont.hb.aft.make_quadrature)
    breakpoints: tuple    # values of u where the law has a kink (where the time integrator restarts)

    def force(self, u: Array) -> Array:
        """f(u) at the samples u (same shape)."""
        ...

    def derivative(self, u: Array) -> Array:
        """f'(u) at the samples u (same shape; may be infinite at u = 0 when the slope is unbounded)."""
        ...


@runtime_checkable
class Quadrature(Protocol):
    """Fourier coefficients of ``f(u(theta))`` and their Jacobian (:mod:`hbcont.hb.aft`)."""

    law: ForceLaw
    finite_slope: bool

    def evaluate(self, x: Array, jacobian: bool = True) -> tuple:
        """``(F, dF/dx)`` of f(u(theta)) for the signal u = S(theta) x.

        F are the real coefficients (2H+1,), dF/dx their (2H+1, 2H+1) Jacobian (None
        when ``jacobian`` is False).
        """
        ...

    def evaluate_columns(self, X: Array) -> Array:
        """Force coefficients of every column of X (2H+1, P), shape (2H+1, P)."""
        ...

    def derivative_harmonics(self, x: Array, m_max: int) -> ComplexArray:
        """Complex h_m = (1/2pi) int f'(u(theta)) e^{-i m theta} dtheta, m = 0..m_max: (m_max+1,)."""
        ...

    def derivative_harmonics_many(self, X: Array, m_max: int) -> ComplexArray:
        """:meth:`derivative_harmonics` of every column of X (2H+1, P), shape (P, m_max+1)."""
        ...

    def pointwise_derivative(self, u: Array) -> Array:
        """f'(u) at the values u (same shape)."""
        ...


__all__ = ["Array", "ComplexArray", "Residual", "StartingResidual", "HarmonicBalance", "GrazingMonitor", "System",
           "ForceLaw", "Quadrature"]
