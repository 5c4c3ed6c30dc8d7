"""What landings and period-n seeding share: a run's context, the harmonic balance of an orbit a
time integration settled on, which traced branch an orbit lies on, and the branch traced through it."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..continuation.pieces import continue_through, join_pieces
from ..options import ContinuationOptions, LandingOptions, NewtonOptions, StabilityOptions
from ..postprocess.landing import shift_distance
from ..problem import build_system
from ..solvers.newton import newton
from ..timedomain import as_ode, fourier_coefficients, frequency_field, integrate, ivp_settings
from .trace import continuation_branch


@dataclass
class OrbitContext:
    """The period-1 problem a landing or seeding run works on, and its settings.

    Attributes
    ----------
    cfg : Config
        The period-1 config.
    model : ShipModel or MDOFModel
        Its model (time integration).
    system : System
        Its period-1 harmonic balance.
    window : (float, float)
        ``(omega_min, omega_max)``.
    options : LandingOptions
    continuation : ContinuationOptions
    stability : StabilityOptions or None
    should_stop : callable or None
    newton : NewtonOptions
        The correction of a time-domain orbit onto the harmonic balance.
    period_harmonics : dict
        ``{n: H_n}``: harmonics of Omega / n of the period-n branches where not n H.
    """

    cfg: object
    model: object
    system: object
    window: tuple
    options: LandingOptions
    continuation: ContinuationOptions
    stability: StabilityOptions | None = None
    should_stop: object = None
    newton: NewtonOptions = NewtonOptions()
    period_harmonics: dict = field(default_factory=dict)
    _systems: dict = field(default_factory=dict, repr=False)

    @property
    def harmonics(self) -> int:
        """H of the period-1 harmonic balance."""
        return int(self.cfg.analysis["harmonics"])

    def period_config(self, n: int):
        """The config of period-n orbits: n H harmonics of Omega / n (the period-1 resolution) unless set.

        Parameters
        ----------
        n : int

        Returns
        -------
        Config
        """
        if n == 1:
            return self.cfg
        return self.cfg.with_overrides(period=n, harmonics=self.period_harmonics.get(n, n * self.harmonics))

    def period_system(self, n: int):
        """The harmonic balance of :meth:`period_config` (built once per period).

        Parameters
        ----------
        n : int

        Returns
        -------
        System
        """
        if n == 1:
            return self.system
        if n not in self._systems:
            self._systems[n] = build_system(self.period_config(n))
        return self._systems[n]

    def stopped(self) -> bool:
        """Whether ``should_stop()`` asks the run to stop.

        Returns
        -------
        bool
        """
        return self.should_stop is not None and bool(self.should_stop())


def sampled_orbit(ctx: OrbitContext, state, omega: float, periods: int, samples: int, integrator,
                  harmonics: int | None = None):
    """Fourier coefficients (harmonics of Omega / m) of the orbit through ``state`` over m forcing periods.

    Parameters
    ----------
    ctx : OrbitContext
    state : (size,) array
        The state at a period end (time 0 of the sampled window).
    omega : float
    periods : int
        m.
    samples : int
        Samples per forcing period.
    integrator : SteadyStateOptions
        ``method``, ``rtol``, ``atol``, ``max_step`` of the integration.
    harmonics : int, optional
        Harmonics of Omega / m returned (default: the period-m branches', :meth:`OrbitContext.period_config`).

    Returns
    -------
    (coefficients, output, end) or None
        ``coefficients`` in ``m H`` harmonics of Omega / m (``None`` when the integration failed);
        ``output`` the sampled analysed coordinates, (k, m samples); ``end`` the state after the
        m periods.
    """
    ode = as_ode(ctx.model)
    P = 2.0 * np.pi / omega
    grid = np.arange(periods * samples + 1) / samples * P
    kw = ivp_settings(ode, integrator.method, integrator.rtol, integrator.atol, integrator.max_step)
    run = integrate(frequency_field(ode, omega), (grid[0], grid[-1]), state, kw,
                    kinks=ode.kinks if integrator.split_at_kinks else None, t_eval=grid)
    if not run.success:
        return None
    out = ode.output(run.samples[:, :-1])
    H = ctx.period_config(periods).analysis["harmonics"] if harmonics is None else harmonics
    return fourier_coefficients(out, H).ravel(), out, run.samples[:, -1]


def corrected(ctx: OrbitContext, system, coefficients, omega: float):
    """The harmonic-balance solution of ``system`` at ``omega`` nearest the coefficients (Newton), or None.

    Parameters
    ----------
    ctx : OrbitContext
        Supplies the Newton options.
    system : System
    coefficients : array
        Coefficients of the orbit (``system.coefficients`` layout).
    omega : float

    Returns
    -------
    array or None
        The solution (the system's unknowns), None when Newton does not converge.
    """
    res = newton(lambda z: system.linearize(z, omega, False)[:2], system.from_coefficients(coefficients), ctx.newton,
                 residual=lambda z: system.residual(z, omega))
    return res.x if res.converged else None


def minimal_period(ctx: OrbitContext, state, omega: float, order: int, integrator):
    """The true period of a time-domain orbit that repeats after ``order`` forcing periods, and its HB solution.

    The divisors d of ``order`` are tried from the smallest: the orbit through ``state`` is
    integrated over d periods (:func:`sampled_orbit`); the first d after which the state returns
    to within ``LandingOptions.period_rtol`` of its start (relative to its largest component) is
    the period, and its samples are corrected by Newton onto the period-d harmonic balance
    (:func:`corrected`).

    Parameters
    ----------
    ctx : OrbitContext
    state : array
        A period-end state on the orbit.
    omega : float
    order : int
        The repetition the time domain found (m >= 1).
    integrator : SteadyStateOptions
        Settings of the sampling integration.

    Returns
    -------
    (d, x)
        The period and the solution of ``ctx.period_system(d)`` (None when Newton does not converge
        from the samples); ``(order, None)`` when an integration fails or no divisor closes.
    """
    for d in [k for k in range(1, order + 1) if order % k == 0]:
        got = sampled_orbit(ctx, state, omega, d, integrator.samples, integrator)
        if got is None:
            return order, None
        scale = max(float(np.max(np.abs(state))), np.finfo(float).tiny)
        if np.max(np.abs(got[2] - state)) > ctx.options.period_rtol * scale:
            continue                               # the orbit does not close after d periods
        return d, corrected(ctx, ctx.period_system(d), got[0], omega)
    return order, None


def on_branch(ctx: OrbitContext, branches, system, x, omega: float, period: int) -> tuple:
    """Which traced branch of this period holds the orbit ``x`` at ``omega`` (up to a time shift).

    Every crossing of ``omega`` by a branch of the same period is Newton-corrected onto ``system``
    and compared with ``x`` by :func:`hbcont.postprocess.landing.shift_distance`.

    Parameters
    ----------
    ctx : OrbitContext
    branches : list of Branch
    system : System
        The period-n harmonic balance of ``x``.
    x : array
        The orbit (the system's unknowns).
    omega : float
    period : int

    Returns
    -------
    (name, index)
        The branch's name and its point nearest the crossing; ``("", -1)`` when none matches
        within ``LandingOptions.match_rtol``.
    """
    H = system.harmonics
    for b in branches:
        if int(b.attrs.get("period", 1)) != period or b.coefficients.shape[1] != np.size(system.coefficients(x)):
            continue
        idx, frac = b.crossings(omega)
        for c, i, t in zip(b.at(omega), idx, frac):
            y = corrected(ctx, system, c, omega)
            if y is not None and shift_distance(system.coefficients(y), system.coefficients(x), H, period) \
                    <= ctx.options.match_rtol:
                return b.name, int(i + (t > 0.5))
    return "", -1


def trace_through(ctx: OrbitContext, period: int, x, omega: float, name: str, seed: str):
    """The period-n branch through the orbit ``x`` at ``omega``, both ways to the window's edges (or closed).

    Parameters
    ----------
    ctx : OrbitContext
    period : int
    x : array
        A solution of the period-n harmonic balance (its unknowns).
    omega : float
    name : str
        The branch's name.
    seed : str
        How the orbit was found (stored in ``attrs["seeds"]``).

    Returns
    -------
    Branch
        Two pieces from the seed (up, then down), stability as ``ctx.stability``;
        ``attrs["seeds"] = [seed]``.
    """
    system, cfg = ctx.period_system(period), ctx.period_config(period)
    runs = continue_through(system, x, omega, ctx.window, ctx.continuation, ctx.should_stop)
    result = join_pieces([r for _, r in runs])
    b = continuation_branch(system, cfg, result, name=name, direction="up", opts=ctx.continuation,
                            stability=True, stability_options=ctx.stability, should_stop=ctx.should_stop)
    b.attrs["seeds"] = [seed]
    return b


__all__ = ["OrbitContext", "sampled_orbit", "corrected", "minimal_period", "on_branch", "trace_through"]
