"""Time-domain validation: direct integration to steady state and slow frequency ramps.

* :mod:`~hbcont.timedomain.equations` — first-order equations of motion of
  the ship model (:class:`ShipODE`, paper eqs. 10–11) and of a generic MDOF
  model (:class:`MDOFODE`), vectorised, with Jacobians for smooth laws.
* :mod:`~hbcont.timedomain.integrate` — :func:`integrate`: the one integrator for
  orbits with kinks (solve_ivp restarted at the zero crossings of non-smooth arguments).
* :mod:`~hbcont.timedomain.steady_state` — :func:`steady_state`: integrate
  period by period until the period-end state stops changing, then Fourier
  coefficients and power flow of the last period (the harmonic-balance keys).
* :mod:`~hbcont.timedomain.ramp` — :func:`ramp`: a slow linear frequency
  ramp, its first-harmonic envelope and the jumps in it.

Nothing here prints, plots or writes files; failures to converge are
reported in the result objects' ``status`` and ``message``.
"""
from ..errors import RampStatus, SteadyStateStatus
from ..options import RampOptions, SteadyStateOptions
from .equations import MDOFODE, ShipODE, as_ode, fourier_coefficients, periodic_peak
from .integrate import Integration, frequency_field, integrate, ivp_settings
from .ramp import RampResult, RampSchedule, ramp
from .ramp_jumps import detect_jumps
from .steady_state import SteadyStateResult, state_from_hb, steady_state

__all__ = [
    "ShipODE", "MDOFODE", "as_ode", "fourier_coefficients", "periodic_peak",
    "SteadyStateOptions", "SteadyStateResult", "SteadyStateStatus", "steady_state", "state_from_hb", "integrate",
    "Integration", "frequency_field", "ivp_settings",
    "RampOptions", "RampResult", "RampSchedule", "RampStatus", "ramp", "detect_jumps",
]
