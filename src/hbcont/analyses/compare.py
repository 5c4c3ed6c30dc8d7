"""``compare``: continuation plus naive up and down sweeps, each sweep jump matched to a fold."""
from __future__ import annotations

from ..config import load_config
from ..options import ContinuationOptions, NewtonOptions, StabilityOptions, SweepOptions
from ..postprocess.jumps import match_jumps
from .sweep import sweep
from .trace import trace


def compare(config, *, step: float | None = None, name: str = "continuation", raise_on_failure: bool = True,
            should_stop=None, options: ContinuationOptions | None = None, sweep_options: SweepOptions | None = None,
            newton_options: NewtonOptions | None = None, stability_options: StabilityOptions | None = None,
            progress=None, **overrides) -> dict:
    """Continuation plus naive up and down sweeps, each sweep jump matched to a fold.

    Parameters
    ----------
    config : path, dict or Config
        The problem (:func:`hbcont.load_config`; a TOML file, a dict of sections or a Config).
    step : float, optional
        Sweep step (default ``analysis.sweep_step``).
    name : str
        Name of the continuation branch (default ``"continuation"``).
    raise_on_failure : bool
        As for :func:`hbcont.trace` and :func:`hbcont.sweep` (default True).
    should_stop : callable, optional
        Polled by all three computations.
    options : ContinuationOptions, optional
        Of the continuation.
    sweep_options : SweepOptions, optional
    newton_options : NewtonOptions, optional
        Of the sweeps.
    stability_options : StabilityOptions, optional
        Of all three.
    progress : callable, optional
        Passed to the trace and both sweeps (:mod:`hbcont.progress`).
    **overrides
        ``[analysis]`` keys.

    Returns
    -------
    dict
        Three branches (``continuation``, ``sweep-up``, ``sweep-down``).  The
        sweeps' ``jumps`` tables gain the columns ``nearest_fold`` (Omega of the
        nearest located fold), ``fold_distance`` (0 when the fold lies inside the
        jump step, else its distance from the step) and ``within_step`` (bool)
        (:func:`hbcont.postprocess.jumps.match_jumps`).

    Raises
    ------
    InputError
        Bad config or arguments.
    ConvergenceError
        A numerical failure with ``raise_on_failure``.

    Examples
    --------
    >>> import hbcont
    >>> res = hbcont.compare("studies/examples/duffing.toml", step=0.05, harmonics=1)
    >>> sorted(res)
    ['continuation', 'sweep-down', 'sweep-up']
    >>> [(round(float(res[k].jumps.nearest_fold[0]), 4), bool(res[k].jumps.within_step[0]))
    ...  for k in ("sweep-up", "sweep-down")]             # each jump step contains a fold
    [(2.6485, True), (1.3292, True)]
    """
    cfg = load_config(config).with_overrides(**overrides)
    branches = {"continuation": trace(cfg, name=name, raise_on_failure=raise_on_failure, should_stop=should_stop,
                                      options=options, stability_options=stability_options, progress=progress)}
    for direction in ("up", "down"):
        b = sweep(cfg, direction, step, raise_on_failure=raise_on_failure, should_stop=should_stop,
                  options=sweep_options, newton_options=newton_options, stability_options=stability_options,
                  progress=progress)
        b.jumps = match_jumps(b.jumps, branches["continuation"].folds)
        branches[b.name] = b
    return branches
