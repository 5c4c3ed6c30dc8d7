"""``landings``: where the response goes from each fold, Neimark–Sacker and period-doubling point.

From every such point of a period-1 branch the equations of motion are integrated, at a frequency
just past it (beyond a fold, on the unstable side of a NS or PD point), from the orbit there to
the attractor the response reaches (:func:`hbcont.timedomain.steady_state`).  The attractor is
classified (``kind`` of the ``landings`` table):

* ``"period-1"``: a periodic orbit of the forcing period, found on a traced branch (``branch``,
  ``branch_index``) or on a new one traced through it;
* ``"period-n"``: an orbit repeating after n > 1 forcing periods (``period`` = n); its harmonic
  balance in harmonics of Omega / n (n H of them) seeds a period-n branch traced through the window;
* ``"quasi-periodic"``: no repetition within ``max_order`` periods, a spectrum of sharp lines with
  an incommensurate one (a torus);
* ``"not-settled"``: none of these within ``max_periods`` (chaos, escape, or a slow transient).

The amplitude, peak, E_k and P_in of a periodic landing are its harmonic balance's (averaged over
its n periods); of the others, the last sampled forcing period's.
"""
from __future__ import annotations

import numpy as np

from ..branch import Branch
from ..config import config_from_text
from ..errors import InputError
from ..options import ContinuationOptions, LandingOptions, StabilityOptions, SteadyStateOptions
from ..postprocess.landing import is_quasi_periodic, landing_side
from ..problem import build_model, build_system
from ..table import Table
from ..timedomain import SteadyStateStatus, state_from_hb, steady_state
from ._common import check_option_types, continuation_options
from ._orbits import OrbitContext, corrected, minimal_period, on_branch, sampled_orbit, trace_through
from .trace import trace


def landings(config=None, *, branch: Branch | None = None, seed=True, options: LandingOptions | None = None,
             continuation: ContinuationOptions | None = None, stability_options: StabilityOptions | None = None,
             should_stop=None, context: OrbitContext | None = None, **overrides) -> list:
    """The period-1 branch with its ``landings`` table, and the branches its landings seeded.

    Parameters
    ----------
    config : path, dict or Config, optional
        Traced first (with stability) unless ``branch`` is given.
    branch : Branch, optional
        A traced period-1 branch with stability (its stored config is used).
    seed : bool or collection of int
        Trace the branch through every landed orbit that lies on no traced branch (default True),
        or through those of the given periods only.
    options : LandingOptions, optional
    continuation, stability_options : optional option sets of the traced branches
    should_stop : callable, optional
        Polled between landings; the landings done so far are kept.
    context : OrbitContext, optional
        The run's context when called by :func:`~hbcont.analyses.period_branches.period_branches`.
    **overrides
        ``[analysis]`` keys (e.g. ``harmonics``, ``omega_min``) for the traced config.

    Returns
    -------
    list of Branch
        The period-1 branch first (``landings`` filled in, ``attrs["landings"]`` a sentence per
        landing), then the seeded branches named ``"period-<n>-<k>"`` with ``attrs["seeds"]``.

    Raises
    ------
    InputError
        Neither or both of ``config`` and ``branch``; a branch without stability.

    Examples
    --------
    >>> import hbcont
    >>> out = hbcont.landings("studies/examples/duffing.toml", harmonics=3)
    >>> [(r["from_kind"], r["kind"], r["branch"]) for r in out[0].landings.rows()]
    [('fold', 'period-1', 'continuation'), ('fold', 'period-1', 'continuation')]
    """
    check_option_types(options=(options, LandingOptions), continuation=(continuation, ContinuationOptions),
                       stability_options=(stability_options, StabilityOptions))
    if (config is None) == (branch is None):
        raise InputError("config", "branch" if branch is not None else None, "give a config or a traced branch")
    if branch is None:
        branch = trace(config, stability=True, raise_on_failure=False, options=continuation,
                       stability_options=stability_options, should_stop=should_stop, **overrides)
    elif branch.stable is None:
        raise InputError("branch", branch.name, "the branch has no stability; trace it with stability")
    ctx = context or _context(branch, options, continuation, stability_options, should_stop)
    traced = [branch]
    rows = []
    for row in _special_points(branch, ctx.options.kinds):
        if ctx.stopped():
            break
        rows.append(land(ctx, branch, row, traced, seed))
    branch.landings = Table(**{k: np.array([r[k] for r in rows], dtype=v.dtype)
                               for k, v in branch.landings.columns.items()})
    branch.attrs["landings"] = [describe(r) for r in rows]
    return traced


def _context(branch, options, continuation, stability_options, should_stop) -> OrbitContext:
    cfg = config_from_text(branch.attrs.get("config", ""), source=f"the stored config of branch {branch.name!r}")
    if int(cfg.analysis["period"]) != 1:
        raise InputError("analysis.period", cfg.analysis["period"], "land from a period-1 branch")
    a = cfg.analysis
    return OrbitContext(cfg=cfg, model=build_model(cfg), system=build_system(cfg),
                        window=(a["omega_min"], a["omega_max"]), options=options or LandingOptions(),
                        continuation=continuation_options(continuation, a), stability=stability_options,
                        should_stop=should_stop)


def _special_points(branch: Branch, kinds) -> list:
    """The rows of the branch's bifurcation table of the ``kinds`` with a neighbour on each side."""
    return [r for r in branch.bifurcations.rows() if r["kind"] in kinds and 0 < r["index"] < len(branch) - 1]


def _start(ctx: OrbitContext, branch: Branch, row) -> tuple:
    """(Omega, state) where the run from the special point starts (see :func:`landing_side`)."""
    i, opts = int(row["index"]), ctx.options
    w_b = float(branch.omega[i])
    sign, step = landing_side(branch.omega, branch.stable, i, row["kind"])
    omega, coeffs = w_b * (1.0 + sign * opts.offset), branch.coefficients[i]
    if step:
        walked = branch.walk(i, opts.offset * w_b, step)
        if walked is not None:
            omega, coeffs = walked
        x = corrected(ctx, ctx.system, coeffs, omega)
        coeffs = coeffs if x is None else ctx.system.coefficients(x)
    state = state_from_hb(ctx.system.res, ctx.system.from_coefficients(coeffs), omega)
    if step:                                     # off the unstable orbit
        state = state.copy()
        state[0] += opts.kick * float(np.max(np.abs(state)))
    return omega, state


def _settings(opts: LandingOptions) -> SteadyStateOptions:
    return SteadyStateOptions(max_periods=opts.max_periods, tol=opts.tol, rtol=opts.rtol, atol=opts.atol,
                              max_subharmonic=opts.max_order)


def land(ctx: OrbitContext, branch: Branch, row: dict, traced: list, seed=True) -> dict:
    """The landing from one special point: a row of the ``landings`` table.

    Parameters
    ----------
    ctx : OrbitContext
    branch : Branch
        The period-1 branch.
    row : dict
        Its bifurcation row (``index``, ``kind``, ``omega``).
    traced : list of Branch
        The branches traced so far; a seeded branch is appended.
    seed : bool or collection of int
        Trace a branch through a landed orbit that lies on none of them (of these periods).

    Returns
    -------
    dict
        The columns of :class:`~hbcont.branch.Branch` ``landings``.
    """
    omega, state = _start(ctx, branch, row)
    settings = _settings(ctx.options)
    r = steady_state(ctx.model, omega, harmonics=ctx.harmonics, initial_state=state, options=settings)
    out = {"omega": float(row["omega"]), "from_kind": row["kind"], "index": int(row["index"]), "omega_landed": omega,
           "branch": "", "branch_index": -1}
    period = 1 if r.status is SteadyStateStatus.CONVERGED else r.order if r.status is \
        SteadyStateStatus.SUBHARMONIC else 0
    if period == 0:
        out.update(_observables(r.observables), period=0, kind=_aperiodic_kind(ctx, r, omega, settings))
        return out
    period, x = minimal_period(ctx, r.state, omega, period, settings)
    out.update(period=period, kind="period-1" if period == 1 else "period-n")
    system = ctx.period_system(period)
    if x is None:                                # keep what the time domain says
        out.update(_observables(r.observables))
        return out
    point = Branch.from_solutions(system, [omega], [x], name="landing", kind="points")
    out.update(_observables({k: point.arrays[k][0] for k in ("amplitude", "peak", "E_k", "P_in") if k in point.arrays}))
    name, index = on_branch(ctx, traced, system, x, omega, period)
    wanted = seed if isinstance(seed, bool) else period in set(seed)
    if not name and wanted and not ctx.stopped():
        count = 1 + sum(int(b.attrs.get("period", 1)) == period for b in traced[1:])
        new = trace_through(ctx, period, x, omega, f"period-{period}-{count}",
                            f"landing from the {row['kind']} at Omega = {row['omega']:.10g} of {branch.name}")
        traced.append(new)
        name, index = on_branch(ctx, [new], system, x, omega, period)
    out.update(branch=name, branch_index=index)
    return out


def _aperiodic_kind(ctx, r, omega, settings) -> str:
    if r.status is SteadyStateStatus.INTEGRATION_FAILED:
        return "not-settled"
    got = sampled_orbit(ctx, r.state, omega, ctx.options.window_periods, ctx.options.window_samples, settings,
                        harmonics=0)
    if got is None:
        return "not-settled"
    dt = 2.0 * np.pi / omega / ctx.options.window_samples
    return "quasi-periodic" if is_quasi_periodic(got[1][0], dt, omega, ctx.options) else "not-settled"


def _observables(obs: dict) -> dict:
    return {k: float(obs.get(k, np.nan)) for k in ("amplitude", "peak", "E_k", "P_in")}


def describe(row: dict) -> str:
    """The landing as one sentence: ``"jump at Omega = ... (fold) lands on a period-3 orbit, peak ..."``.

    Parameters
    ----------
    row : dict
        A row of a ``landings`` table.

    Returns
    -------
    str
    """
    what = {"period-1": "a period-1 orbit", "period-n": f"a period-{row['period']} orbit",
            "quasi-periodic": "a quasi-periodic response", "not-settled": "no steady response"}[row["kind"]]
    where = f" of {row['branch']} (point {row['branch_index']})" if row.get("branch") else \
        " on no traced branch" if row["period"] else ""
    head = "jump" if row["from_kind"] == "fold" else "departure"
    return (f"{head} at Omega = {row['omega']:.6g} ({row['from_kind']}) lands on {what}{where}, "
            f"peak {row['peak']:.4g}, P_in {row['P_in']:.4g} (run at Omega = {row['omega_landed']:.6g})")


__all__ = ["landings", "land", "describe"]
