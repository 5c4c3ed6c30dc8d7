"""``period_branches``: every period-n branch that can be reached in the window, and how each was seeded.

Three kinds of seed, each deduplicated against the period-n branches already traced (an orbit
and its shifts by whole forcing periods are one orbit, :func:`hbcont.postprocess.landing.shift_distance`):

1. for n = 2, the period doublings of the period-1 branch (:func:`hbcont.switch`, one half);
2. the landings of the period-1 branch that end on a period-n orbit (:func:`hbcont.landings`);
3. a start scan: the equations of motion integrated at ``SeedOptions.scan_points`` frequencies
   spread over the window, from rest and from multiples of the period-1 orbit there; every
   run that settles on a period-n orbit is corrected onto the period-n harmonic balance.

Each seed is traced both ways to the window's edges, or round to itself (an isola).
"""
from __future__ import annotations

import numpy as np

from ..checks import check, integer
from ..config import load_config
from ..limits import MAX_PERIOD
from ..options import ContinuationOptions, LandingOptions, SeedOptions, StabilityOptions
from ..timedomain import SteadyStateStatus, state_from_hb, steady_state
from ._common import check_option_types
from ._orbits import corrected, on_branch, sampled_orbit, trace_through
from .landings import _context, _settings, landings
from .switch import switch
from .trace import trace


def period_branches(config, period: int | None = None, *, seed_options: SeedOptions | None = None,
                    landing_options: LandingOptions | None = None, continuation: ContinuationOptions | None = None,
                    stability_options: StabilityOptions | None = None, should_stop=None, **overrides) -> list:
    """The period-1 branch and every period-n branch found from its seeds.

    Parameters
    ----------
    config : path, dict or Config
        Its ``analysis.period`` n (or ``period``) and ``harmonics`` H_n (harmonics of Omega / n,
        as for any period-n config) set the period-n branches; the period-1 branch has
        ``ceil(H_n / n)`` harmonics, the same highest frequency.
    period : int, optional
        n, from 2 to ``MAX_PERIOD`` (default ``analysis.period``).
    seed_options : SeedOptions, optional
    landing_options : LandingOptions, optional
    continuation, stability_options : optional option sets of the traced branches
    should_stop : callable, optional
        Polled between seeds; the branches found so far are returned.
    **overrides
        ``[analysis]`` keys for the config (``harmonics``, ``omega_min``, ...).

    Returns
    -------
    list of Branch
        The period-1 branch (with its landings when ``seed_options.landings``), then the period-n
        branches named ``"period-<n>-<k>"``, each with ``attrs["seeds"]``: how it was found, one
        sentence per seed that lies on it.

    Raises
    ------
    InputError
        For a period that is not an integer from 2 to ``MAX_PERIOD``, harmonics below the period.

    Examples
    --------
    >>> import hbcont
    >>> out = hbcont.period_branches("studies/examples/duffing.toml", 2, harmonics=6,
    ...                             seed_options=hbcont.options.SeedOptions(scan_points=0, landings=False))
    >>> [b.name for b in out], out[0].attrs["harmonics"]    # no period doubling: no period-2 branch to reach
    (['continuation'], 3)
    """
    check_option_types(seed_options=(seed_options, SeedOptions), landing_options=(landing_options, LandingOptions),
                       continuation=(continuation, ContinuationOptions),
                       stability_options=(stability_options, StabilityOptions))
    if period is not None:
        integer("period", period, f"use an integer from 2 to {MAX_PERIOD}")
        overrides["period"] = period
    cfg = load_config(config).with_overrides(**overrides)
    n, H_n = int(cfg.analysis["period"]), int(cfg.analysis["harmonics"])
    check("period", n, 2 <= n <= MAX_PERIOD, f"use an integer from 2 to {MAX_PERIOD}")
    seeds = seed_options or SeedOptions()
    primary = trace(cfg.with_overrides(period=1, harmonics=-(-H_n // n)), stability=True, raise_on_failure=False,
                    options=continuation, stability_options=stability_options, should_stop=should_stop)
    ctx = _context(primary, landing_options, continuation, stability_options, should_stop)
    ctx.period_harmonics[n] = H_n
    found = []
    if n == 2:
        _from_period_doublings(ctx, primary, found)
    if seeds.landings and not ctx.stopped():
        landed = landings(branch=primary, seed={n}, options=ctx.options, continuation=continuation,
                          stability_options=stability_options, should_stop=should_stop, context=ctx)
        _adopt(found, [b for b in landed[1:] if int(b.attrs.get("period", 1)) == n], n)
    if (seeds.scan_points or seeds.scan_frequencies) and not ctx.stopped():
        _start_scan(ctx, primary, n, seeds, found)
    return [primary] + found


def _adopt(found: list, new, n: int):
    """Append branches under the names period-n-k, k counting on."""
    for b in new:
        b.name = f"period-{n}-{len(found) + 1}"
        found.append(b)


def _from_period_doublings(ctx, primary, found: list):
    for row in primary.bifurcations.rows():
        if row["kind"] != "period-doubling" or ctx.stopped():
            continue
        note = f"period doubling at Omega = {row['omega']:.10g} of {primary.name}"
        if _known(ctx, found, 2, primary.coefficients[row["index"]], row["omega"], note, lift=True):
            continue
        b = switch(primary, int(row["index"]), options=ctx.continuation, stability_options=ctx.stability,
                   should_stop=ctx.should_stop)
        b.attrs["seeds"] = [note]
        _adopt(found, [b], 2)


def _known(ctx, found, n, coefficients, omega, note, lift=False) -> bool:
    """Does an already traced period-n branch hold this orbit (a period-1 one lifted, for a PD)?  Notes the seed."""
    system = ctx.period_system(n)
    c = np.asarray(coefficients, dtype=float)
    if lift:                                      # harmonic k of Omega is harmonic n k of Omega / n
        H = ctx.harmonics
        blocks = c.reshape(-1, 2 * H + 1)
        out = np.zeros((blocks.shape[0], 2 * n * H + 1))
        out[:, 0] = blocks[:, 0]
        k = np.arange(1, H + 1)
        out[:, 2 * n * k - 1], out[:, 2 * n * k] = blocks[:, 1::2], blocks[:, 2::2]
        c = out.ravel()
    x = corrected(ctx, system, c, omega)
    if x is None:
        return False
    name, _ = on_branch(ctx, found, system, x, omega, n)
    for b in found:
        if b.name == name:
            b.attrs.setdefault("seeds", []).append(note)
    return bool(name)


def _start_scan(ctx, primary, n: int, seeds: SeedOptions, found: list):
    lo, hi = ctx.window
    settings = _settings(ctx.options)
    grid = lo + (hi - lo) * (np.arange(seeds.scan_points) + 0.5) / seeds.scan_points
    extra = [w for w in seeds.scan_frequencies if lo <= w <= hi]
    for omega in np.concatenate([grid, extra]):
        for scale in seeds.scan_scales:
            if ctx.stopped():
                return
            start = _scan_state(ctx, primary, float(omega), scale)
            if start is None:
                continue
            r = steady_state(ctx.model, float(omega), harmonics=ctx.harmonics, initial_state=start, options=settings)
            if r.status is not SteadyStateStatus.SUBHARMONIC or r.order != n:
                continue
            got = sampled_orbit(ctx, r.state, float(omega), n, settings.samples, settings)
            x = None if got is None else corrected(ctx, ctx.period_system(n), got[0], float(omega))
            if x is None:
                continue
            note = f"start scan at Omega = {omega:.6g} from {scale:g} x the period-1 orbit's state"
            if _known(ctx, found, n, ctx.period_system(n).coefficients(x), float(omega), note):
                continue
            _adopt(found, [trace_through(ctx, n, x, float(omega), "seed", note)], n)


def _scan_state(ctx, primary, omega: float, scale: float):
    """The start of a scan run: rest (scale 0) or ``scale`` times the state of the period-1 orbit at omega."""
    size = np.size(state_from_hb(ctx.system.res, ctx.system.from_coefficients(primary.coefficients[0]),
                                 float(primary.omega[0])))
    if scale == 0.0:
        return np.zeros(size)
    at = primary.at(omega)
    if not len(at):
        return None
    return scale * state_from_hb(ctx.system.res, ctx.system.from_coefficients(at[0]), omega)


__all__ = ["period_branches"]
