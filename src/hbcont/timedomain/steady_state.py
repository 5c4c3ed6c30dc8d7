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

import enum
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from ..errors import InputError
from ..options import _Options
from .equations import as_ode, fourier_coefficients

#: solve_ivp methods; the implicit ones get the analytic Jacobian when it exists
METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")
IMPLICIT = ("Radau", "BDF", "LSODA")


def _check(name, value, ok, allowed):
    if not ok:
        raise InputError(name, value, allowed)


def _positive(name, value):
    _check(name, value, isinstance(value, (int, float)) and not isinstance(value, bool) and value > 0,
           "use a number > 0")


def _count(name, value, minimum):
    _check(name, value, isinstance(value, int) and not isinstance(value, bool) and value >= minimum,
           f"use an integer >= {minimum}")


def check_integrator(prefix: str, method, rtol, atol, max_step):
    """Validate the solve_ivp settings shared by steady states and ramps."""
    _check(f"{prefix}.method", method, method in METHODS, f"use one of {list(METHODS)}")
    _positive(f"{prefix}.rtol", rtol)
    _positive(f"{prefix}.atol", atol)
    _positive(f"{prefix}.max_step", max_step)


def ivp_settings(ode, method, rtol, atol, max_step) -> dict:
    """Keyword arguments for solve_ivp: tolerances, and the Jacobian for implicit methods."""
    kw = {"method": method, "rtol": rtol, "atol": atol}
    if np.isfinite(max_step):
        kw["max_step"] = max_step
    if method in IMPLICIT:
        if ode.has_jacobian:
            kw["jac"] = lambda T, s: ode.jacobian(s)
        else:
            kw["vectorized"] = True   # finite-difference Jacobian in one call
    return kw


class _Crossing:
    """Terminal solve_ivp event ``g @ y = 0`` in one direction."""

    terminal = True

    def __init__(self, g: np.ndarray, direction: float):
        self.g = g
        self.direction = float(direction)

    def __call__(self, t, y):
        return float(self.g @ y)


@dataclass
class Integration:
    """Outcome of :func:`integrate` over one time span.

    ``state`` is the state at the end of the span (or where it failed),
    ``samples`` the states at ``t_eval`` (None without t_eval; on failure
    those reached before it), ``amplitude``
    the largest |s_i| at the start and the integrator's steps (only without
    t_eval), ``last_step`` a step size to start the next span with.
    """

    success: bool
    message: str
    t: float
    state: np.ndarray
    samples: np.ndarray | None
    amplitude: np.ndarray
    nfev: int
    segments: int
    last_step: float | None


def _kink_events(G, fun, t, s, fired, skip):
    """One event per kink, looking for its next zero crossing (away from its current side)."""
    if not len(G):
        return [], []
    g0 = G @ s
    dg0 = G @ fun(t, s)
    events, index = [], []
    for j in range(len(G)):
        if j in skip:
            continue
        # right after a crossing (or exactly at zero) the side is where the argument is heading
        side = np.sign(dg0[j]) if (j == fired or g0[j] == 0.0) else np.sign(g0[j])
        if side != 0.0:
            events.append(_Crossing(G[j], -side))
            index.append(j)
    return events, index


def integrate(fun, t_span, s0, settings: dict, *, kinks=None, t_eval=None, first_step=None,
              max_segments: int = 1000) -> Integration:
    """solve_ivp over ``t_span``, restarted at every zero crossing of ``kinks @ s``.

    The vector field is not smooth where a power-law argument (Delta,
    Delta') crosses zero; a Runge–Kutta step across that point breaks the
    error estimate, and the step sequence then varies from period to period
    (period-end states that scatter at ~1e-7 relative for q = 2 with
    rtol = 1e-10).  Stopping at the crossings (terminal events located on the
    dense output) keeps every step inside a smooth piece.

    Parameters
    ----------
    fun : callable ``fun(T, s)``
    t_span : (t0, t1)
    s0 : (size,) array
    settings : dict
        solve_ivp keyword arguments (:func:`ivp_settings`).
    kinks : (k, size) array, optional
        Rows g of the non-smooth arguments (``ode.kinks``); none: one plain call.
    t_eval : array, optional
        Increasing times in [t0, t1] whose last entry is t1; their states are returned.
    first_step : float, optional
    max_segments : int
        Bound on the restarts (default 1000).
    """
    t, t_end = float(t_span[0]), float(t_span[1])
    s = np.array(s0, dtype=float)
    G = np.zeros((0, s.size)) if kinks is None else np.asarray(kinks, dtype=float)
    te = None if t_eval is None else np.asarray(t_eval, dtype=float)
    tiny = 64.0 * np.finfo(float).eps * max(1.0, abs(t_end))
    amp, pieces, nfev, fired, skip, last = np.abs(s), [], 0, None, set(), first_step
    for seg in range(1, max_segments + 1):
        events, index = _kink_events(G, fun, t, s, fired, skip)
        nfev += 1 if len(G) else 0
        opts = dict(settings)
        if last is not None:
            opts["first_step"] = min(last, t_end - t)
        if te is not None:
            opts["t_eval"] = te[te >= t] if seg == 1 else te[te > t]
        sol = solve_ivp(fun, (t, t_end), s, events=events or None, **opts)
        nfev += sol.nfev
        if te is not None:
            pieces.append(np.asarray(sol.y, dtype=float).reshape(s.size, -1))  # a span may hold no sample
        else:
            amp = np.maximum(amp, np.max(np.abs(sol.y), axis=1))
            if sol.t.size >= 3:
                last = float(sol.t[-2] - sol.t[-3])
        if sol.status == -1:
            partial = np.hstack(pieces) if te is not None else None
            return Integration(False, sol.message, float(sol.t[-1]) if sol.t.size else t, s, partial, amp, nfev, seg,
                               last)
        if sol.status == 1:
            hit = [(ev[0], j) for j, ev in enumerate(sol.t_events) if ev.size]
            t_new, i = min(hit)
            skip = {index[i]} if t_new - t <= tiny else set()
            s = np.array(sol.y_events[i][0], dtype=float)
            fired, t = index[i], float(t_new)
            if t_end - t > tiny:
                continue
        else:
            s = np.array(sol.y[:, -1], dtype=float)
        samples = None
        if te is not None:
            samples = np.hstack(pieces)
            if samples.shape[1] < te.size:       # a crossing within rounding of t1 ended the span
                samples = np.hstack([samples, np.repeat(s[:, None], te.size - samples.shape[1], axis=1)])
        return Integration(True, "reached the end of the span", t_end, s, samples, amp, nfev, seg, last)
    return Integration(False, f"more than {max_segments} zero crossings of a non-smooth argument in one span "
                       "(chattering near zero); set split_at_kinks=False", t, s, None, amp, nfev, max_segments, last)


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
        _positive("steady_state.tol", self.tol)
        _positive("steady_state.scale_floor", self.scale_floor)
        _count("steady_state.consecutive", self.consecutive, 1)
        _count("steady_state.max_periods", self.max_periods, 1)
        _count("steady_state.samples", self.samples, 3)
        _count("steady_state.max_subharmonic", self.max_subharmonic, 1)
        _positive("steady_state.subharmonic_gap", self.subharmonic_gap)
        _check("steady_state.split_at_kinks", self.split_at_kinks, isinstance(self.split_at_kinks, bool),
               "use true or false")


class SteadyStateStatus(enum.Enum):
    """Outcome of :func:`steady_state`."""

    CONVERGED = "converged"
    SUBHARMONIC = "subharmonic"
    MAX_PERIODS = "max-periods"
    INTEGRATION_FAILED = "integration-failed"

    @property
    def success(self) -> bool:
        return self is SteadyStateStatus.CONVERGED

    @property
    def advice(self) -> str:
        return _ADVICE[self]


_ADVICE = {
    SteadyStateStatus.CONVERGED: "the period-end state stopped changing",
    SteadyStateStatus.SUBHARMONIC: (
        "the response is periodic with a multiple of the forcing period (a subharmonic orbit, which "
        "the harmonic balance in multiples of Omega cannot represent); the analysed period is one of "
        "several different ones, start elsewhere (e.g. state_from_hb) to reach the primary response"
    ),
    SteadyStateStatus.MAX_PERIODS: (
        "increase max_periods, start from a harmonic-balance solution (state_from_hb), or loosen tol; "
        "a contraction near 1 means a lightly damped transient, a change that does not shrink means "
        "the response is not periodic with the forcing period (subharmonic, quasi-periodic or chaotic)"
    ),
    SteadyStateStatus.INTEGRATION_FAILED: "tighten rtol/atol, set max_step, or use method='Radau'",
}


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

def frequency_field(ode, Omega: float):
    """``fun(T, s)`` for solve_ivp with the load ``Re(A(Omega) e^{i Omega T})`` at fixed Omega."""
    A = np.array(ode.forcing(Omega), dtype=complex)
    Ar, Ai = A.real.copy(), A.imag.copy()

    def fun(T, s):
        th = Omega * T
        return ode.rhs(s, Ar * np.cos(th) - Ai * np.sin(th))

    return fun


def relative_change(s_new, s_old, amplitude, scale_floor: float, atol: float) -> float:
    """``max_i |s_new - s_old|_i / max(a_i, scale_floor max_j a_j, atol)``."""
    scale = np.maximum(amplitude, max(scale_floor * float(np.max(amplitude)), atol))
    return float(np.max(np.abs(s_new - s_old) / scale))


def state_from_hb(residual, x, Omega: float) -> np.ndarray:
    """Initial state (T = 0) on the harmonic-balance orbit x of ``residual`` at Omega.

    ``residual`` is a :class:`hbcont.hb.ship_residual.ShipHarmonicBalance`
    (or the paper's first-harmonic form) or an
    :class:`hbcont.hb.mdof_residual.MDOFHarmonicBalance`; its ``model``
    selects the equations.
    """
    return as_ode(residual.model).state_from_hb(residual, x, Omega)


def _validate(ode, Omega, harmonics, initial_state, options):
    _check("omega", Omega, isinstance(Omega, (int, float, np.floating)) and np.isfinite(Omega) and Omega > 0,
           "use a finite frequency > 0")
    _count("harmonics", harmonics, 0)
    _check("harmonics", harmonics, 2 * harmonics + 1 <= options.samples,
           f"use 2H+1 <= samples = {options.samples}")
    if initial_state is None:
        return np.zeros(ode.size)
    s0 = np.array(initial_state, dtype=float).ravel()
    _check("initial_state", s0.shape, s0.shape == (ode.size,) and np.all(np.isfinite(s0)),
           f"use a finite state vector of length {ode.size}")
    return s0


# ---------------------------------------------------------------- driver

def steady_state(system, Omega: float, *, harmonics: int = 7, initial_state=None,
                 options: SteadyStateOptions = SteadyStateOptions()) -> SteadyStateResult:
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
    M = options.max_subharmonic
    changes, nfev, first, k = [], 0, None, 0
    history = [s]                       # period-end states, newest last (up to M + 1)
    streak = np.zeros(M + 1, dtype=int)  # consecutive periods with |s_k - s_(k-m)| <= tol, m = 1..M
    status, order = SteadyStateStatus.MAX_PERIODS, 1
    while k < options.max_periods:
        run = integrate(fun, (k * P, (k + 1) * P), s, kw, kinks=kinks, first_step=first)
        nfev += run.nfev
        if not run.success:
            return _failed(run, k, P, s, changes, nfev, Omega, harmonics, options)
        k += 1
        s, first = run.state, run.last_step
        change = [relative_change(s, history[-m], run.amplitude, options.scale_floor, options.atol)
                  for m in range(1, min(M, len(history)) + 1)]
        changes.append(change[0])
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
                    options)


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


def _sampled(ode, fun, kw, kinks, s, k, P, Omega, H, changes, nfev, status, order, options) -> SteadyStateResult:
    """Sample period k+1 at N equidistant times and analyse it."""
    N = options.samples
    grid = (k + np.arange(N + 1) / N) * P          # N samples plus the period end
    run = integrate(fun, (grid[0], grid[-1]), s, kw, kinks=kinks, t_eval=grid)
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
    status = SteadyStateStatus.INTEGRATION_FAILED
    changes = np.asarray(changes, dtype=float)
    msg = f"the integration failed in period {k + 1} (T = {run.t:.6g}): {run.message}; {status.advice}"
    empty = np.zeros((0,))
    return SteadyStateResult(
        status=status, message=msg, omega=Omega, period=P, periods=k, changes=changes,
        contraction=_contraction(changes), state=np.asarray(s), T=empty, states=np.zeros((s.size, 0)),
        output=np.zeros((0, 0)), harmonics=H, coefficients=empty, observables={}, nfev=nfev, options=options)
