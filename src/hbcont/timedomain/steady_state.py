"""Steady periodic response by direct time integration.

The equations of :mod:`hbcont.timedomain.equations` are integrated with
:func:`scipy.integrate.solve_ivp` one forcing period P = 2 pi / Omega at a
time, from rest or from a given state at T = 0 (for instance a
harmonic-balance solution, :func:`state_from_hb`), until the state at the
period ends stops changing.  With s_k the state at T = k P and a_i the
largest |s_i| at the integrator's steps during period k, the change is

    c_k = max_i |s_k,i - s_(k-1),i| / max(a_i, scale_floor * max_j a_j, atol)

and the response is steady when ``c_k <= tol`` for ``consecutive`` periods
in a row.  A transient that shrinks by the factor rho per period (rho is
the largest Floquet multiplier modulus, reported as ``contraction``) is
then still about ``c_k rho / (1 - rho)`` away from the orbit; lightly
damped hulls have rho close to 1, so a start from rest can need thousands
of periods while a start from a harmonic-balance solution needs a few.

The vector field is not smooth where Delta or Delta' cross zero (power
laws with non-odd exponents); the integrator is restarted at those
crossings (:func:`integrate`), which removes a period-to-period scatter of
~1e-7 that would otherwise hide convergence.  With p < 1 the law has an
infinite slope at the crossings and the scatter stays near 1e-7: use
``tol`` of about 1e-6 there.  A response that repeats only every m periods
(a subharmonic orbit) stops with status ``subharmonic``.

One more period is then sampled at N equidistant times (dense output) and
analysed: real Fourier coefficients of the analysed coordinates (Delta for
the ship, the element coordinates for an MDOF model) in hbcont's ordering
``[a0, a1, b1, ..., aH, bH]`` relative to theta = Omega T, the peak, and the
power-flow quantities as time averages over the samples.  Unlike the
harmonic balance the power balance closes here only to integration accuracy;
``balance`` reports how well.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..checks import check, count
from ..errors import SteadyStateStatus
from ..options import SteadyStateOptions
from ..progress import report
from .equations import as_ode, fourier_coefficients
from .integrate import frequency_field, integrate, ivp_settings




@dataclass
class SteadyStateResult:
    """A time-domain steady state and its analysis.

    Attributes
    ----------
    status : SteadyStateStatus
    message : str
        What happened and, on failure, what to change.
    omega, period : float
        Forcing frequency Omega and P = 2 pi / Omega.
    periods : int
        Periods integrated, including the sampled one.
    changes : (k,) array
        Relative period-to-period change c_k of every convergence period.
    contraction : float
        c_k / c_(k-1) of the last two periods (about the largest Floquet
        multiplier modulus while the transient dominates; nan if unknown).
    state : (size,) array
        State at the end of the sampled period, T = periods * P (phase 0).
    T : (N,) array
        Sample times of the analysed period.
    states : (size, N) array
        States at T.
    output : (m, N) array
        Analysed coordinates at T (Delta for the ship; element coordinates
        for an MDOF model); ``delta`` is ``output[0]``.
    harmonics : int
    coefficients : (m (2H+1),) array
        Real Fourier coefficients of the analysed coordinates, coordinate
        after coordinate, ``[a0, a1, b1, ..., aH, bH]`` in theta = Omega T:
        directly comparable with a harmonic-balance solution vector.
    observables : dict
        ``amplitude``, ``peak``, ``E_k`` (ship only), ``P_in``, ``P_a``,
        ``P_fluid``, ``balance`` (the harmonic-balance keys).
    nfev : int
        Vector-field evaluations.
    options : SteadyStateOptions
    order : int
        The response repeats every ``order`` forcing periods: 1 when
        converged, m for status ``subharmonic``, 0 when unknown.
    """

    status: SteadyStateStatus
    message: str
    omega: float
    period: float
    periods: int
    changes: np.ndarray
    contraction: float
    state: np.ndarray
    T: np.ndarray = field(repr=False)
    states: np.ndarray = field(repr=False)
    output: np.ndarray = field(repr=False)
    harmonics: int
    coefficients: np.ndarray = field(repr=False)
    observables: dict
    nfev: int
    options: SteadyStateOptions = field(repr=False)
    order: int = 0

    @property
    def success(self) -> bool:
        """The status is ``converged``."""
        return self.status.success

    @property
    def delta(self) -> np.ndarray:
        """Samples of the first analysed coordinate (Delta for the ship), (N,)."""
        return self.output[0]

    @property
    def change(self) -> float:
        """Last relative period-to-period change (nan before any period)."""
        return float(self.changes[-1]) if self.changes.size else float("nan")


# ---------------------------------------------------------------- helpers

def relative_change(s_new, s_old, amplitude, scale_floor: float, atol: float) -> float:
    """``max_i |s_new - s_old|_i / max(a_i, scale_floor max_j a_j, atol)``.

    Parameters
    ----------
    s_new, s_old : (size,) arrays
        Period-end states.
    amplitude : (size,) array
        Largest |s_i| during the period.
    scale_floor : float
        Components below this fraction of the largest are measured against it.
    atol : float
        Absolute floor of the scale.

    Returns
    -------
    float
    """
    scale = np.maximum(amplitude, max(scale_floor * float(np.max(amplitude)), atol))
    return float(np.max(np.abs(s_new - s_old) / scale))


def state_from_hb(residual, x, Omega: float) -> np.ndarray:
    """Initial state (T = 0) on the harmonic-balance orbit x of ``residual`` at Omega.

    Parameters
    ----------
    residual : ShipHarmonicBalance, PaperFirstHarmonic or MDOFHarmonicBalance
        Its ``model`` selects the equations (:func:`~hbcont.timedomain.equations.as_ode`).
    x : array
        The harmonic-balance solution (the residual's unknowns).
    Omega : float
        Forcing frequency (nondimensional encounter frequency for the ship).

    Returns
    -------
    (size,) array
        The state of :class:`ShipODE` or :class:`MDOFODE`.
    """
    return as_ode(residual.model).state_from_hb(residual, x, Omega)


def _validate(ode, Omega, harmonics, initial_state, options):
    check("omega", Omega, isinstance(Omega, (int, float, np.floating)) and np.isfinite(Omega) and Omega > 0,
           "use a finite frequency > 0")
    count("harmonics", harmonics, 0)
    check("harmonics", harmonics, 2 * harmonics + 1 <= options.samples,
           f"use 2H+1 <= samples = {options.samples}")
    if initial_state is None:
        return np.zeros(ode.size)
    s0 = np.array(initial_state, dtype=float).ravel()
    check("initial_state", s0.shape, s0.shape == (ode.size,) and np.all(np.isfinite(s0)),
           f"use a finite state vector of length {ode.size}")
    return s0


# ---------------------------------------------------------------- driver

def steady_state(system, Omega: float, *, harmonics: int = 7, initial_state=None,
                 options: SteadyStateOptions = SteadyStateOptions(), should_stop=None,
                 progress=None) -> SteadyStateResult:
    """Integrate to the steady periodic response at frequency Omega and analyse it.

    Parameters
    ----------
    system : ShipModel, MDOFModel, ShipODE or MDOFODE
        The model (see :func:`hbcont.timedomain.equations.as_ode`).
    Omega : float
        Forcing frequency (nondimensional encounter frequency for the ship).
    harmonics : int
        H of the returned Fourier coefficients (default 7).
    initial_state : (size,) array, optional
        State at T = 0 (default: rest).  :func:`state_from_hb` builds one
        from a harmonic-balance solution.
    options : SteadyStateOptions
    should_stop : callable, optional
        Polled at every integrator step; True ends the run with status ``interrupted``
        (the periods integrated so far are counted, nothing is analysed).
    progress : callable, optional
        ``progress(Progress)`` after every period (task ``"steady-state"``: periods of the
        ``max_periods`` budget, the period-to-period change; :mod:`hbcont.progress`).

    Returns
    -------
    SteadyStateResult
        Never raises on non-convergence: check ``status``/``success``.  When
        the budget runs out the last period is still sampled and analysed.
        Invalid input raises :class:`hbcont.errors.InputError`.

    Examples
    --------
    >>> from hbcont.models.mdof import duffing
    >>> res = steady_state(duffing(), 1.0, harmonics=3)
    >>> res.success, round(res.observables["amplitude"], 3)
    (True, 0.731)
    """
    ode = as_ode(system)
    s = _validate(ode, Omega, harmonics, initial_state, options)
    Omega = float(Omega)
    P = 2.0 * np.pi / Omega
    fun = frequency_field(ode, Omega)
    kw = ivp_settings(ode, options.method, options.rtol, options.atol, options.max_step)
    kinks = ode.kinks if options.split_at_kinks else None
    offsets = ode.kink_offsets if options.split_at_kinks else None
    M = options.max_subharmonic
    changes, nfev, first, k = [], 0, None, 0
    history = [s]                       # period-end states, newest last (up to M + 1)
    streak = np.zeros(M + 1, dtype=int)  # consecutive periods with |s_k - s_(k-m)| <= tol, m = 1..M
    status, order = SteadyStateStatus.MAX_PERIODS, 1
    while k < options.max_periods:
        run = integrate(fun, (k * P, (k + 1) * P), s, kw, kinks=kinks, first_step=first, should_stop=should_stop,
                        kink_offsets=offsets)
        nfev += run.nfev
        if not run.success:
            return _failed(run, k, P, s, changes, nfev, Omega, harmonics, options)
        k += 1
        s, first = run.state, run.last_step
        change = [relative_change(s, history[-m], run.amplitude, options.scale_floor, options.atol)
                  for m in range(1, min(M, len(history)) + 1)]
        changes.append(change[0])
        report(progress, "steady-state", k, total=options.max_periods, omega=Omega, detail=f"change {change[0]:.1e}")
        history = (history + [s])[-(M + 1):]
        ok = np.zeros(M + 1, dtype=bool)
        ok[1:len(change) + 1] = np.array(change) <= options.tol
        ok[2:] &= change[0] > options.subharmonic_gap   # not a transient that happens to return
        streak = np.where(ok, streak + 1, 0)
        if streak[1] >= options.consecutive:
            status = SteadyStateStatus.CONVERGED
            break
        if np.any(streak[2:] >= options.consecutive):
            status, order = SteadyStateStatus.SUBHARMONIC, 2 + int(np.argmax(streak[2:] >= options.consecutive))
            break
    return _sampled(ode, fun, kw, kinks, s, k, P, Omega, harmonics, np.array(changes), nfev, status, order,
                    options, should_stop)


def _contraction(changes) -> float:
    if changes.size < 2 or changes[-2] == 0.0:
        return float("nan")
    return float(changes[-1] / changes[-2])


def _message(status, k, changes, order, options) -> str:
    c = float(changes[-1]) if changes.size else float("nan")
    rho = _contraction(changes)
    if status is SteadyStateStatus.CONVERGED:
        return (f"steady after {k} periods: relative change {c:.2e} <= tol = {options.tol:.1e} "
                f"for {options.consecutive} periods")
    if status is SteadyStateStatus.SUBHARMONIC:
        return (f"after {k} periods the state repeats every {order} periods (change over {order} periods "
                f"<= tol = {options.tol:.1e}, over one period {c:.2e}); {status.advice}")
    return (f"not steady after {k} periods: relative change per period {c:.2e} > tol = {options.tol:.1e} "
            f"(contraction {rho:.4f} per period); {status.advice}")


def _sampled(ode, fun, kw, kinks, s, k, P, Omega, H, changes, nfev, status, order, options,
             should_stop=None) -> SteadyStateResult:
    """Sample period k+1 at N equidistant times and analyse it."""
    N = options.samples
    grid = (k + np.arange(N + 1) / N) * P          # N samples plus the period end
    run = integrate(fun, (grid[0], grid[-1]), s, kw, kinks=kinks, t_eval=grid, should_stop=should_stop,
                    kink_offsets=ode.kink_offsets if kinks is not None else None)
    nfev += run.nfev
    if not run.success:
        return _failed(run, k, P, s, changes, nfev, Omega, H, options)
    T, states = grid[:N], run.samples[:, :N]
    out = ode.output(states)
    coeffs = fourier_coefficients(out, H)
    return SteadyStateResult(
        status=status, message=_message(status, k, changes, order, options), omega=Omega, period=P, periods=k + 1,
        changes=changes, contraction=_contraction(changes), state=run.state, T=T, states=states, output=out,
        harmonics=H, coefficients=coeffs.ravel(), observables=ode.observables(T, states, Omega, coeffs),
        nfev=nfev, options=options, order=order if status is not SteadyStateStatus.MAX_PERIODS else 0)


def _failed(run, k, P, s, changes, nfev, Omega, H, options) -> SteadyStateResult:
    status = SteadyStateStatus.INTERRUPTED if run.stopped else SteadyStateStatus.INTEGRATION_FAILED
    changes = np.asarray(changes, dtype=float)
    msg = (f"interrupted in period {k + 1} (T = {run.t:.6g}) after {k} periods" if run.stopped else
           f"the integration failed in period {k + 1} (T = {run.t:.6g}): {run.message}; {status.advice}")
    empty = np.zeros((0,))
    return SteadyStateResult(
        status=status, message=msg, omega=Omega, period=P, periods=k, changes=changes,
        contraction=_contraction(changes), state=np.asarray(s), T=empty, states=np.zeros((s.size, 0)),
        output=np.zeros((0, 0)), harmonics=H, coefficients=empty, observables={}, nfev=nfev, options=options)
