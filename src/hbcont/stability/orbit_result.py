"""The result of shooting: the exact periodic orbit, its monodromy and its distance to the HB solution."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ShootingStatus
from ..options import ShootingOptions, StabilityOptions


@dataclass
class ShootingResult:
    """An exact periodic orbit, its monodromy matrix and its distance to the HB solution.

    Attributes
    ----------
    status : ShootingStatus
    message : str
    omega, period : float
        Forcing frequency Omega and the orbit's period P = n 2 pi / Omega (n = the residual's
        ``period``: 1 for period-1 orbits).
    initial_state : (n,) array
        State of the exact orbit at T = 0 (the last Newton iterate).
    hb_state : (n,) array
        The harmonic-balance start state (:func:`~hbcont.timedomain.state_from_hb`).
    coefficients : (m (2H+1),) array
        Real Fourier coefficients of the exact orbit's analysed coordinates
        (Delta for the ship), ordered like the harmonic-balance vector.
    hb_coefficients : (m (2H+1),) array
        The harmonic-balance coefficients in the same ordering.
    hb_error, hb_error_relative : float
        ``max |coefficients - hb_coefficients|`` and that divided by
        ``max |hb_coefficients|``.
    state_error : float
        ``|initial_state - hb_state|_inf / |initial_state|_inf``.
    monodromy : (n, n) array
        M at ``initial_state`` (state ordering of the ODE class).
    multipliers : (n,) complex array
        Eigenvalues of M, largest modulus first.
    monodromy_method : str
        ``"variational"`` or ``"finite-difference"``.
    iterations : int
        Period maps with monodromy evaluated (Newton iterations).
    residuals : (iterations,) array
        ``|Phi_P(s0) - s0|_inf / |s0|_inf`` at each iterate.
    nfev : int
        Vector-field evaluations, per trajectory (the augmented variational
        system counts once per call; k finite-difference copies count k).
    runtime : float
        Wall-clock seconds.
    options : ShootingOptions
    """

    status: ShootingStatus
    message: str
    omega: float
    period: float
    initial_state: np.ndarray
    hb_state: np.ndarray
    coefficients: np.ndarray = field(repr=False)
    hb_coefficients: np.ndarray = field(repr=False)
    hb_error: float
    hb_error_relative: float
    state_error: float
    monodromy: np.ndarray = field(repr=False)
    multipliers: np.ndarray
    monodromy_method: str
    iterations: int
    residuals: np.ndarray = field(repr=False)
    nfev: int
    runtime: float
    options: ShootingOptions = field(repr=False)

    @property
    def converged(self) -> bool:
        """Newton on the period map converged (the same as :attr:`success`)."""
        return self.status.success

    @property
    def success(self) -> bool:
        """The status is ``converged``."""
        return self.status.success

    @property
    def max_modulus(self) -> float:
        """Largest |mu| (nan when the monodromy is unknown)."""
        mu = self.multipliers
        return float(np.max(np.abs(mu))) if mu.size and np.all(np.isfinite(mu)) else float("nan")

    def is_stable(self, tol: float | None = None) -> bool:
        """All |mu| <= 1 + tol.

        Parameters
        ----------
        tol : float, optional
            Margin of the unit circle (default: ``StabilityOptions().tol``).

        Returns
        -------
        bool
            False when the multipliers are unknown (nan).
        """
        tol = StabilityOptions().tol if tol is None else tol
        return bool(self.max_modulus <= 1.0 + tol)
