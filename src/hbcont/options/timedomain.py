"""Options of the time domain: steady states and frequency ramps."""
from __future__ import annotations

from dataclasses import dataclass

from ..checks import check, count, positive
from .base import _Options, check_integrator


@dataclass(frozen=True)
class SteadyStateOptions(_Options):
    """Settings of :func:`steady_state`.

    Attributes
    ----------
    method : str
        solve_ivp method (default ``"DOP853"``).  Use ``"Radau"`` for many
        hull modes: the high elastic modes (Xi_n growing like n^2) make the
        system stiff.
    rtol, atol : float
        Integrator tolerances (defaults 1e-10, 1e-12).  The power laws with
        p or q < 1 are not smooth at zero; Runge–Kutta still converges with
        tight tolerances, at more steps near the zero crossings.
    max_step : float
        Largest integrator step in T (default inf).
    tol : float
        Steady when the relative change of the period-end state is below this
        (default 1e-9; see the module docstring for the scaling).
    consecutive : int
        ... for this many periods in a row (default 2).
    max_periods : int
        Period budget before giving up with status ``max-periods`` (default 5000).
    samples : int
        Equidistant samples of the analysed period (default 1024 = 2^10).
    scale_floor : float
        Components smaller than this fraction of the largest one are measured
        against it instead of their own size (default 1e-3).
    split_at_kinks : bool
        Restart the integrator at the zero crossings of the non-smooth
        arguments (:func:`integrate`; default True).  Without it the
        period-end states of a q = 2 isolator scatter at about 1e-7 and a
        tol of 1e-9 is never met.
    max_subharmonic : int
        Also compare the period-end state with the one m = 2 .. max_subharmonic
        periods back; a response repeating every m periods (and not every
        period) stops with status ``subharmonic`` (default 3; 1 disables).
    subharmonic_gap : float
        ... provided its one-period change stays above this (default 1e-3; an
        oscillating transient can return close to an earlier state while it
        decays, a subharmonic orbit differs from itself by O(1) after one period).
    """

    method: str = "DOP853"
    rtol: float = 1e-10
    atol: float = 1e-12
    max_step: float = float("inf")
    tol: float = 1e-9
    consecutive: int = 2
    max_periods: int = 5000
    samples: int = 1024
    scale_floor: float = 1e-3
    split_at_kinks: bool = True
    max_subharmonic: int = 3
    subharmonic_gap: float = 1e-3

    def __post_init__(self):
        check_integrator("steady_state", self.method, self.rtol, self.atol, self.max_step)
        positive("steady_state.tol", self.tol)
        positive("steady_state.scale_floor", self.scale_floor)
        count("steady_state.consecutive", self.consecutive, 1)
        count("steady_state.max_periods", self.max_periods, 1)
        count("steady_state.samples", self.samples, 3)
        count("steady_state.max_subharmonic", self.max_subharmonic, 1)
        positive("steady_state.subharmonic_gap", self.subharmonic_gap)
        check("steady_state.split_at_kinks", self.split_at_kinks, isinstance(self.split_at_kinks, bool),
               "use true or false")


@dataclass(frozen=True)
class RampOptions(_Options):
    """Settings of :func:`ramp`.

    Attributes
    ----------
    rate : float
        |dOmega/dT| (default 1e-4 per unit nondimensional time).
    method : str
        solve_ivp method (default ``"DOP853"``).
    rtol, atol : float
        Integrator tolerances (defaults 1e-9, 1e-12).
    max_step : float
        Largest step (default inf).
    samples_per_window : int
        Equidistant phase samples per forcing cycle (default 64).
    split_at_kinks : bool
        Restart at zero crossings of non-smooth arguments (default False: the
        envelope does not need the last digits, and a long ramp would restart
        twice per cycle).
    settle_tol : float
        ``tol`` of the steady state at Omega_a when no initial state is given
        (default 1e-7).
    settle_max_periods : int
        Period budget of that steady state (default 3000).
    jump_slope : float
        Smallest |d ln A / d Omega| counted as a jump (default 20).
    jump_contrast : float
        ... and at least this many times the median slope of the record (default 10).
    jump_min_change : float
        Smallest net |ln(A_after / A_before)| of a jump (default 0.3, a 35 % change).
    jump_merge : int
        Steep stretches closer than this many windows are one event (default 10);
        see :func:`detect_jumps`.
    jump_baseline : int
        Window pairs in the running median slope that a jump must exceed
        ``jump_contrast`` times (default 20).
    """

    rate: float = 1e-4
    method: str = "DOP853"
    rtol: float = 1e-9
    atol: float = 1e-12
    max_step: float = float("inf")
    samples_per_window: int = 64
    split_at_kinks: bool = False
    settle_tol: float = 1e-7
    settle_max_periods: int = 3000
    jump_slope: float = 20.0
    jump_contrast: float = 10.0
    jump_min_change: float = 0.3
    jump_merge: int = 10
    jump_baseline: int = 20

    def __post_init__(self):
        check_integrator("ramp", self.method, self.rtol, self.atol, self.max_step)
        for name in ("rate", "settle_tol", "jump_slope", "jump_contrast", "jump_min_change"):
            positive(f"ramp.{name}", getattr(self, name))
        count("ramp.samples_per_window", self.samples_per_window, 3)
        count("ramp.settle_max_periods", self.settle_max_periods, 1)
        count("ramp.jump_merge", self.jump_merge, 0)
        count("ramp.jump_baseline", self.jump_baseline, 1)
        check("ramp.split_at_kinks", self.split_at_kinks, isinstance(self.split_at_kinks, bool),
               "use true or false")

    def settle_options(self) -> SteadyStateOptions:
        """The steady-state options of the start at Omega_a.

        Returns
        -------
        SteadyStateOptions
            This ramp's integrator settings (method, rtol, atol, max_step,
            split_at_kinks) with ``tol = settle_tol`` and ``max_periods = settle_max_periods``.
        """
        return SteadyStateOptions(method=self.method, rtol=self.rtol, atol=self.atol, max_step=self.max_step,
                                  tol=self.settle_tol, max_periods=self.settle_max_periods,
                                  split_at_kinks=self.split_at_kinks)
