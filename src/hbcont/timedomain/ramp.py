"""Slow linear frequency ramps: the physical jumps of a forced response.

The forcing frequency changes linearly in time,

    Omega(T) = Omega_a + r T,   r = +-rate,   0 <= T <= T_total = |Omega_b - Omega_a| / rate,

and the forcing phase is its integral,

    theta(T) = Omega_a T + r T^2 / 2,

so the load is ``Re(A(Omega(T)) e^{i theta(T)})`` (for the ship A = gQ_n,
:meth:`hbcont.models.ShipModel.wave_force`).  The ramp starts from the steady
state at Omega_a (:func:`hbcont.timedomain.steady_state.steady_state`) unless
an initial state is given.

The response is recorded in *windows*, one per forcing cycle
``theta in [2 pi j, 2 pi (j+1)]``, sampled at equidistant phases: per window
the first harmonic of the analysed coordinate (the projection onto 1,
cos theta, sin theta, i.e. a one-window DFT), its amplitude, the peak, and
the instantaneous Omega at the window's centre.  The window spans
``|r| 2 pi / Omega`` in frequency: the resolution of the envelope.

A jump shows as a run of windows where the envelope changes far faster with
Omega than anywhere else: ``|d ln A / d Omega|`` above
``max(jump_slope, jump_contrast * median)`` with a net change
``|ln(A_after / A_before)| >= jump_min_change``.  Off the jumps the envelope
follows the steady response (its slope does not depend on the rate); during
a jump it relaxes at the rate of the free transient, so its slope in Omega
grows like 1 / rate.

Slower ramps converge to the folds of the frequency response (located by
continuation), from beyond: the solution stays on the vanishing branch a
little past the fold (slow passage through a saddle-node: the delay shrinks
like rate^(2/3)), then takes a few decay times to settle on the other
branch.  A ramp up therefore jumps slightly above the upper fold frequency
and a ramp down slightly below the lower one.  For the rigid ship with
q = 2 (folds 0.6139 and 0.3322 by continuation) the steepest point of the
drop is at 0.6297, 0.6267, 0.6210, 0.6175 for rates 3e-4, 1e-4, 3e-5,
1e-5, and of the rise at 0.3217, 0.3283 for 1e-4, 3e-5.

What the response settles on after a jump need not be the other branch
of the harmonic balance: the rigid q = 2 ship, dropping from the upper
branch near 0.62, ends on a 1/3-subharmonic orbit (period 3 P), whose
one-window envelope alternates from window to window.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..branch import Branch
from ..checks import check
from ..errors import InputError, RampStatus, SteadyStateStatus
from ..limits import MAX_RAMP_WINDOWS
from ..options import RampOptions
from ..progress import report
from ..table import Table
from .equations import as_ode, fourier_coefficients
from .integrate import integrate, ivp_settings
from .ramp_jumps import detect_jumps
from .steady_state import SteadyStateResult, steady_state





@dataclass
class RampResult:
    """Envelope of a frequency ramp and the jumps found in it.

    Attributes
    ----------
    status : RampStatus
    message : str
    direction : {"up", "down"}
    omega_start, omega_end, rate : float
        Omega_a, Omega_b and |dOmega/dT|.
    omega : (w,) array
        Instantaneous Omega at the centre of each window.
    T : (w,) array
        Time of each window centre.
    resolution : (w,) array
        Omega change across each window, ``rate * 2 pi / Omega``.
    coefficients : (w, 3 m) array
        ``[a0, a1, b1]`` of each analysed coordinate per window (theta-based).
    amplitude, peak : (w,) arrays
        First-harmonic amplitude and max |u| of the first analysed coordinate.
    jumps : Table
        Columns ``omega`` (steepest point), ``resolution``, ``kind`` ("drop" or
        "rise"), ``omega_before``, ``omega_after``, ``amplitude_before``,
        ``amplitude_after``, ``slope`` (max |d ln A / d Omega|), ``index``
        (window after the steepest point).
    start : SteadyStateResult or None
        The settled start (None when an initial state was given).
    state : (size,) array
        State at the end of the ramp (or where it failed).
    nfev : int
    options : RampOptions
    """

    status: RampStatus
    message: str
    direction: str
    omega_start: float
    omega_end: float
    rate: float
    omega: np.ndarray
    T: np.ndarray = field(repr=False)
    resolution: np.ndarray = field(repr=False)
    coefficients: np.ndarray = field(repr=False)
    amplitude: np.ndarray = field(repr=False)
    peak: np.ndarray = field(repr=False)
    jumps: Table
    start: SteadyStateResult | None = field(repr=False)
    state: np.ndarray = field(repr=False)
    nfev: int
    options: RampOptions = field(repr=False)

    @property
    def success(self) -> bool:
        """The status is ``completed``."""
        return self.status.success

    def to_branch(self, name: str | None = None, attrs: dict | None = None) -> Branch:
        """The envelope as a :class:`hbcont.branch.Branch` of kind ``"ramp-up"``/``"ramp-down"``.

        ``coefficients`` are the per-window ``[a0, a1, b1]``; arrays
        ``amplitude`` and ``peak``; the jumps table uses the sweep columns
        (``omega_before``, ``omega_after``, ``amplitude_before``,
        ``amplitude_after``, ``index``, ``cause`` = "ramp-drop"/"ramp-rise")
        plus ``omega`` and ``resolution``.  The termination is ``reached-end``
        for a completed ramp (so ``Branch.success`` holds), else the one of the
        :class:`RampStatus` (:attr:`RampStatus.termination`).

        Parameters
        ----------
        name : str, optional
            Branch name (default the kind).
        attrs : dict, optional
            Extra attributes, e.g. the model's scales (``p``, ``q``, ``Omega0``,
            ``power_scale``) and ``config``; they override the ramp's own.

        Returns
        -------
        Branch
        """
        kind = f"ramp-{self.direction}"
        j = self.jumps
        jumps = Table(omega_before=j.omega_before, omega_after=j.omega_after,
                      amplitude_before=j.amplitude_before, amplitude_after=j.amplitude_after,
                      index=j.index, cause=np.array([f"ramp-{k}" for k in j.kind], dtype=object),
                      omega=j.omega, resolution=j.resolution)
        all_attrs = {"harmonics": 1, "message": self.message,
                     "ramp_rate": self.rate, "omega_start": self.omega_start, "omega_end": self.omega_end}
        all_attrs.update({f"ramp_{k}": v for k, v in self.options.to_dict().items() if k != "rate"})
        all_attrs.update(attrs or {})
        return Branch(name=name or kind, kind=kind, omega=self.omega, coefficients=self.coefficients,
                      arrays={"amplitude": self.amplitude, "peak": self.peak}, jumps=jumps, attrs=all_attrs,
                      termination=self.status.termination)


# ---------------------------------------------------------------- schedule

@dataclass(frozen=True)
class RampSchedule:
    """Omega(T) = Omega_a + r T and theta(T) = Omega_a T + r T^2 / 2 on [0, T_total].

    Attributes
    ----------
    omega_start, omega_end : float
        Omega_a and Omega_b.
    rate : float
        |dOmega/dT| > 0.

    Examples
    --------
    >>> from hbcont.timedomain.ramp import RampSchedule
    >>> s = RampSchedule(1.0, 2.0, 1e-3)
    >>> s.duration, s.windows, float(s.omega(500.0))
    (1000.0, 238, 1.5)
    """

    omega_start: float
    omega_end: float
    rate: float

    @property
    def signed_rate(self) -> float:
        """r = +-rate, positive for a ramp up."""
        return float(np.sign(self.omega_end - self.omega_start) * self.rate)

    @property
    def duration(self) -> float:
        """T_total = |Omega_b - Omega_a| / rate (time units of the model)."""
        return abs(self.omega_end - self.omega_start) / self.rate

    def omega(self, T):
        """The instantaneous frequency Omega(T) = Omega_a + r T.

        Parameters
        ----------
        T : float or array
            Time since the start of the ramp.
        """
        return self.omega_start + self.signed_rate * T

    def phase(self, T):
        """The forcing phase theta(T) = Omega_a T + r T^2 / 2 [rad].

        Parameters
        ----------
        T : float or array
            Time since the start of the ramp.
        """
        return (self.omega_start + 0.5 * self.signed_rate * T) * T

    def time_at_phase(self, theta):
        """Inverse of :meth:`phase` (Omega stays positive, so theta(T) is increasing).

        Parameters
        ----------
        theta : float or array
            Phases [rad].
        """
        theta = np.asarray(theta, dtype=float)
        Wa, r = self.omega_start, self.signed_rate
        return 2.0 * theta / (Wa + np.sqrt(Wa * Wa + 2.0 * r * theta))

    @property
    def windows(self) -> int:
        """Complete forcing cycles in the ramp."""
        return int(np.floor(self.phase(self.duration) / (2.0 * np.pi)))


def ramp_field(ode, schedule: RampSchedule):
    """``fun(T, s)`` with the load ``Re(A(Omega(T)) e^{i theta(T)})``.

    Parameters
    ----------
    ode : ShipODE or MDOFODE
    schedule : RampSchedule

    Returns
    -------
    callable
        ``fun(T, s) -> ds/dT`` for solve_ivp.
    """
    def fun(T, s):
        return ode.rhs(s, ode.load(ode.forcing(schedule.omega(T)), schedule.phase(T)))

    return fun


# ---------------------------------------------------------------- driver

#: restart budget of a ramp split at kinks: a few zero crossings per forcing cycle
_CROSSINGS_PER_CYCLE = 8
_MIN_SEGMENTS = 1000


def _reporting(fun, schedule: RampSchedule, progress):
    """``fun`` that reports every forcing cycle the integration reaches (the integrator's own steps, untouched)."""
    if progress is None:
        return fun
    last = [0]
    total = schedule.windows
    window = tuple(sorted((schedule.omega_start, schedule.omega_end)))

    def watched(T, s):
        cycles = int(schedule.phase(T) // (2.0 * np.pi))
        if cycles > last[0]:
            last[0] = cycles
            report(progress, "ramp", min(cycles, total), total=total, omega=float(schedule.omega(T)), window=window)
        return fun(T, s)

    return watched


def ramp(system, omega_start: float, omega_end: float, *, initial_state=None,
         options: RampOptions = RampOptions(), should_stop=None, progress=None) -> RampResult:
    """Integrate through a slow linear frequency ramp and record the envelope.

    Parameters
    ----------
    system : ShipModel, MDOFModel, ShipODE or MDOFODE
    omega_start, omega_end : float
        Omega_a and Omega_b (> 0, different); up when Omega_b > Omega_a.
    initial_state : (size,) array, optional
        State at T = 0 (phase 0).  Default: the steady state at Omega_a
        from rest (``options.settle_*``).
    options : RampOptions
    should_stop : callable, optional
        Polled at every integrator step; True ends the ramp with status ``interrupted``,
        keeping the windows recorded so far.
    progress : callable, optional
        ``progress(Progress)``: the settling start as ``"steady-state"``, then every forcing cycle
        integrated (task ``"ramp"``, cycles of all, Omega reached; :mod:`hbcont.progress`).

    Returns
    -------
    RampResult
        Numerical failures are reported in ``status``/``message``, never
        raised; invalid input raises :class:`hbcont.errors.InputError`.
    """
    ode = as_ode(system)
    schedule = _validate(omega_start, omega_end, options)
    direction = "up" if omega_end > omega_start else "down"
    start, s0 = None, None
    if initial_state is None:
        start = steady_state(ode, schedule.omega_start, harmonics=1, options=options.settle_options(),
                             should_stop=should_stop, progress=progress)
        if start.status is SteadyStateStatus.INTERRUPTED:
            return _empty(ode, RampStatus.INTERRUPTED, f"interrupted while settling at Omega = {schedule.omega_start:g}",
                          direction, schedule, start, options)
        if not start.success:
            return _empty(ode, RampStatus.SETTLE_FAILED, f"{start.message}; {RampStatus.SETTLE_FAILED.advice}",
                          direction, schedule, start, options)
        s0 = start.state
    else:
        s0 = np.array(initial_state, dtype=float).ravel()
        check("initial_state", s0.shape, s0.shape == (ode.size,) and np.all(np.isfinite(s0)),
               f"use a finite state vector of length {ode.size}")
    nfev0 = start.nfev if start is not None else 0
    Nw, W = options.samples_per_window, schedule.windows
    theta = 2.0 * np.pi * np.arange(W * Nw) / Nw
    grid = np.append(schedule.time_at_phase(theta), schedule.duration)
    kw = ivp_settings(ode, options.method, options.rtol, options.atol, options.max_step)
    run = integrate(_reporting(ramp_field(ode, schedule), schedule, progress), (0.0, schedule.duration), s0, kw,
                    kinks=ode.kinks if options.split_at_kinks else None, t_eval=grid,
                    max_segments=max(_MIN_SEGMENTS, _CROSSINGS_PER_CYCLE * (W + 1)), should_stop=should_stop,
                    kink_offsets=ode.kink_offsets if options.split_at_kinks else None)
    if run.success:
        status = RampStatus.COMPLETED
        done = W
    else:
        status = RampStatus.INTERRUPTED if run.stopped else RampStatus.INTEGRATION_FAILED
        done = 0 if run.samples is None else run.samples.shape[1] // Nw
    env = _envelope(ode, run.samples, done, schedule, options)
    if run.success:
        msg = (f"ramp {direction} from Omega = {schedule.omega_start:g} to {schedule.omega_end:g} at rate "
               f"{options.rate:g}: {W} windows, {len(env['jumps'])} jump(s)")
    elif run.stopped:
        msg = (f"ramp {direction} interrupted at T = {run.t:.6g} (Omega = {schedule.omega(run.t):.6g}) after {done} "
               f"of {W} windows")
    else:
        msg = (f"the ramp integration failed at T = {run.t:.6g} (Omega = {schedule.omega(run.t):.6g}) after "
               f"{done} of {W} windows: {run.message}; {status.advice}")
    return RampResult(status=status, message=msg, direction=direction, omega_start=schedule.omega_start,
                      omega_end=schedule.omega_end, rate=options.rate, start=start, state=run.state,
                      nfev=nfev0 + run.nfev, options=options, **env)


def _envelope(ode, samples, W, schedule, options) -> dict:
    """Per-window first harmonic, amplitude, peak and jumps of the first W windows."""
    Nw = options.samples_per_window
    m = ode.n_outputs
    if W == 0:
        z = np.zeros(0)
        return {"omega": z, "T": z, "resolution": z, "coefficients": np.zeros((0, 3 * m)), "amplitude": z,
                "peak": z, "jumps": detect_jumps(z, z)}
    out = ode.output(samples[:, :W * Nw]).reshape(m, W, Nw)
    coeffs = fourier_coefficients(out, 1)                          # (m, W, 3)
    amp = np.hypot(coeffs[0, :, 1], coeffs[0, :, 2])
    Tc = schedule.time_at_phase(2.0 * np.pi * (np.arange(W) + 0.5))
    om = schedule.omega(Tc)
    resolution = options.rate * 2.0 * np.pi / om
    jumps = detect_jumps(om, amp, slope=options.jump_slope, contrast=options.jump_contrast,
                         min_change=options.jump_min_change, merge=options.jump_merge,
                         baseline=options.jump_baseline, resolution=resolution)
    return {"omega": om, "T": Tc, "resolution": resolution, "coefficients": np.moveaxis(coeffs, 0, 1).reshape(W, -1),
            "amplitude": amp, "peak": np.max(np.abs(out[0]), axis=1), "jumps": jumps}


def _validate(omega_start, omega_end, options) -> RampSchedule:
    for name, w in (("omega_start", omega_start), ("omega_end", omega_end)):
        check(name, w, isinstance(w, (int, float, np.floating)) and not isinstance(w, bool)
               and np.isfinite(w) and w > 0, "use a finite frequency > 0")
    if omega_start == omega_end:
        raise InputError("omega_end", omega_end, f"use a frequency different from omega_start = {omega_start}")
    schedule = RampSchedule(float(omega_start), float(omega_end), float(options.rate))
    cycles = schedule.phase(schedule.duration) / (2.0 * np.pi)
    check("rate", options.rate, cycles <= MAX_RAMP_WINDOWS,
          f"the ramp from {omega_start} to {omega_end} at this rate spans {cycles:.3g} forcing cycles; at most "
          f"{MAX_RAMP_WINDOWS} (raise the rate or narrow the range)")
    check("omega_end", omega_end, schedule.windows >= 3,
           f"the ramp from {omega_start} at rate {options.rate} spans fewer than 3 forcing cycles; "
           "lower the rate or widen the range")
    return schedule


def _empty(ode, status, message, direction, schedule, start, options) -> RampResult:
    """A ramp that did not start: no windows."""
    return RampResult(status=status, message=message, direction=direction, omega_start=schedule.omega_start,
                      omega_end=schedule.omega_end, rate=options.rate, start=start, state=np.asarray(start.state),
                      nfev=start.nfev, options=options, **_envelope(ode, None, 0, schedule, options))
