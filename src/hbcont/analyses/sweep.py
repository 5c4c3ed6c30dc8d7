"""``sweep``: the paper's naive frequency sweep, up or down, with its jumps."""
from __future__ import annotations

import numpy as np

from ..branch import Branch
from ..checks import positive
from ..config import load_config
from ..continuation.sweep import natural_sweep
from ..errors import ConvergenceError
from ..options import NewtonOptions, StabilityOptions, SweepOptions
from ..postprocess.jumps import jump_table
from ..problem import build_system
from ..stability.multipliers import is_stable, points_multipliers, stack_multipliers
from ._common import check_option_types, choice


def sweep(config, direction: str = "up", step: float | None = None, *, name: str | None = None,
          options: SweepOptions | None = None, newton_options: NewtonOptions | None = None, stability: bool = True,
          stability_options: StabilityOptions | None = None, raise_on_failure: bool = True,
          should_stop=None, progress=None, **overrides) -> Branch:
    """Naive frequency sweep (the paper's method, section 7.2.2), up or down.

    Newton at each grid frequency starts from the previous solution; past a fold
    the sweep lands on another branch (a jump, recorded in ``jumps``) or fails.

    Parameters
    ----------
    config : path, dict or Config
        The problem (:func:`hbcont.load_config`; a TOML file, a dict of sections or a Config).
    direction : {"up", "down"}
        From ``omega_min`` up to ``omega_max``, or back.
    step : float, optional
        Frequency step; default ``options.step`` when ``options`` is given, else
        ``analysis.sweep_step``.
    name : str, optional
        Branch name (default the kind).
    options : SweepOptions, optional
        Step and jump test.
    newton_options : NewtonOptions, optional
    stability : bool
        Multipliers and labels at every point (default True).
    stability_options : StabilityOptions, optional
    raise_on_failure : bool
        Raise :class:`ConvergenceError` (carrying the partial branch) on a numerical failure (default True).
    should_stop : callable, optional
        Polled after every point; True ends the sweep with ``user-stop``.
    progress : callable, optional
        ``progress(Progress)`` after every point (task ``"sweep"``) and as the stability is
        computed (``"stability"``); see :mod:`hbcont.progress`.
    **overrides
        ``[analysis]`` keys (harmonics, omega_min, omega_max, method, ...).

    Returns
    -------
    Branch
        Of kind ``"sweep-up"`` or ``"sweep-down"``, with ``newton_iterations`` and its ``jumps``.

    Raises
    ------
    InputError
        Bad config or arguments.
    ConvergenceError
        A numerical failure with ``raise_on_failure``.

    Examples
    --------
    >>> import hbcont
    >>> up = hbcont.sweep("studies/examples/duffing.toml", "up", 0.01, harmonics=1, stability=False)
    >>> len(up), up.jumps.omega_before.round(3), up.jumps.omega_after.round(3)       # falls off the upper fold
    (251, array([2.64]), array([2.65]))
    """
    choice("direction", direction, ("up", "down"))
    if step is not None:
        positive("step", step)
    check_option_types(options=(options, SweepOptions), newton_options=(newton_options, NewtonOptions),
                       stability_options=(stability_options, StabilityOptions))
    cfg = load_config(config).with_overrides(**overrides)
    a = cfg.analysis
    opts = options or SweepOptions()
    opts = opts.replace(step=float(step if step is not None else (a["sweep_step"] if options is None else opts.step)))
    system = build_system(cfg)
    lo, hi = a["omega_min"], a["omega_max"]
    start, end = (lo, hi) if direction == "up" else (hi, lo)
    result = natural_sweep(system, start, end, options=opts, newton_options=newton_options or NewtonOptions(),
                           should_stop=should_stop, progress=progress)
    kind = f"sweep-{direction}"
    attrs = {"message": result.message, "failed_attempts": result.failed_attempts, "sweep_step": opts.step,
             "config": cfg.text}
    branch = Branch.from_solutions(system, result.lam, result.x, name=name or kind, kind=kind, attrs=attrs,
                                   termination=result.termination)
    branch.arrays["newton_iterations"] = result.newton_iterations.astype(float)
    if len(branch):
        branch.jumps = jump_table(result.jumps, branch.amplitude)
        if stability:
            sopts = stability_options or StabilityOptions()
            mus = points_multipliers(system, list(result.x), result.lam, sopts, progress=progress)
            branch.arrays["stable"] = np.array([is_stable(m, sopts) for m in mus])
            branch.arrays["multipliers"] = stack_multipliers(mus)
    if raise_on_failure and result.termination.failed:
        raise ConvergenceError(result.message, partial=branch)
    return branch
