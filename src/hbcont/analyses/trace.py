"""``trace``: the complete response curve in a window by pseudo-arclength continuation, with stability."""
from __future__ import annotations

import numpy as np

from ..branch import Branch, validate_name
from ..config import load_config
from ..continuation.pieces import trace_window
from ..errors import Termination
from ..options import ContinuationOptions, PieceOptions, StabilityOptions
from ..problem import build_system
from ..stability.branch import attach_stability, stability_of_points
from ..table import Table
from ._common import check_option_types, check_result, choice, continuation_options


def trace(config, *, harmonics: int | None = None, omega_min: float | None = None, omega_max: float | None = None,
          stability: bool = True, name: str | None = None, direction: str = "up",
          options: ContinuationOptions | None = None, stability_options: StabilityOptions | None = None,
          pieces: bool = True, isolas: int | bool = False, raise_on_failure: bool = True, should_stop=None,
          progress=None, **overrides) -> Branch:
    """The complete response curve from omega_min to omega_max by arclength continuation.

    Passes through folds and follows unstable segments; folds are located
    (``branch.folds``) and inserted as branch points.

    Parameters
    ----------
    config : path, dict or Config
    harmonics, omega_min, omega_max : overrides of the ``[analysis]`` keys
    stability : bool
        Floquet multipliers, labels and located bifurcations (default True).
    name : str, optional
        Branch name (default ``"continuation"``).
    direction : "up" (start at omega_min) or "down" (start at omega_max)
    options : ContinuationOptions, optional
        Default: the defaults with ``analysis.max_steps`` / ``analysis.ds_max``.
    stability_options : StabilityOptions, optional
    pieces : bool
        After the first branch, look for solutions at both window ends that
        it does not contain (by the same amplitude scans as the fresh starts)
        and trace each into the window: a response curve can enter the window
        in several disconnected pieces (e.g. past a fold that lies outside the
        window).  The pieces are kept in one branch (``Branch.piece_starts()``).
        Isolated closed branches that touch neither end: see ``isolas``.
    isolas : bool or int
        Also search for isolated closed branches: at ``isolas`` frequencies
        (``PieceOptions.isola_frequencies`` for True) spread over the window, count
        the solutions reachable from the fresh starts (the first-harmonic amplitude
        scans) and compare with the branch's; every solution the branch misses
        starts a new piece, followed until it closes.  Costs about one amplitude
        scan per frequency.
    raise_on_failure : bool
        Raise :class:`ConvergenceError` (with the partial branch) if the branch
        does not reach the end of the window.
    should_stop : callable, optional
        Polled at every step; True stops with ``user-stop`` (the partial branch is returned).
    progress : callable, optional
        ``progress(Progress)`` after every continuation step (task ``"continuation"``) and as the
        stability is computed (``"stability"``); see :mod:`hbcont.progress`.
    **overrides
        Other ``[analysis]`` keys.

    Returns
    -------
    Branch of kind ``"continuation"``.

    Examples
    --------
    >>> import hbcont
    >>> b = hbcont.trace("studies/examples/duffing.toml", harmonics=1)
    >>> len(b.folds), b.termination.value
    (2, 'reached-end')
    """
    choice("direction", direction, ("up", "down"))
    check_option_types(options=(options, ContinuationOptions), stability_options=(stability_options, StabilityOptions))
    if name is not None:
        validate_name(name)
    cfg = load_config(config).with_overrides(harmonics=harmonics, omega_min=omega_min, omega_max=omega_max,
                                             **overrides)
    a = cfg.analysis
    system = build_system(cfg)
    opts = continuation_options(options, a)
    lam0, lam1 = (a["omega_min"], a["omega_max"]) if direction == "up" else (a["omega_max"], a["omega_min"])
    piece_options = PieceOptions() if isinstance(isolas, bool) or isolas <= 1 else \
        PieceOptions(isola_frequencies=int(isolas))
    result = trace_window(system, lam0, lam1, opts, should_stop, pieces=pieces, isolas=bool(isolas),
                          piece_options=piece_options, progress=progress)
    branch = continuation_branch(system, cfg, result, name=name or "continuation", direction=direction, opts=opts,
                                 stability=stability, stability_options=stability_options, should_stop=should_stop,
                                 progress=progress)
    return check_result(branch, raise_on_failure)


def continuation_branch(system, cfg, result, *, name, direction, opts, stability=True,
                        stability_options: StabilityOptions | None = None, should_stop=None,
                        progress=None) -> Branch:
    """The Branch of a continuation result: points, located folds, and (``stability``) labels and bifurcations.

    Parameters
    ----------
    system : System
        The system the result was computed for.
    cfg : Config
        Its config (stored as the branch's ``config``).
    result : ContinuationResult
        What :func:`~hbcont.continuation.pieces.trace_window` or
        :func:`~hbcont.continuation.palc.continue_branch` returned.
    name : str
        Branch name.
    direction : {"up", "down"}
        Stored for :func:`hbcont.resume`.
    opts : ContinuationOptions
        The options used (stored).
    stability : bool
        Compute multipliers, labels and bifurcations (default True).
    stability_options : StabilityOptions, optional
    should_stop : callable, optional
        Polled during the stability computation; a stop leaves the branch
        without stability and turns ``reached-end`` into ``user-stop``.
    progress : callable, optional
        ``progress(Progress)`` as the stability is computed (:mod:`hbcont.progress`).

    Returns
    -------
    Branch
        Of kind ``"continuation"``.
    """
    counters = dict(result.counters, points=len(result.lam))
    attrs = {"message": result.message, "config": cfg.text, "direction": direction, "counters": counters,
             "options": opts.to_dict(), "stability": bool(stability)}
    termination = result.termination
    lam, xs = list(result.lam), list(result.x)
    fold_idx = [i for i, _ in result.folds]
    stab, bif_rows = None, []
    if stability and len(lam):
        got = stability_of_points(system, lam, xs, fold_idx, stability_options, opts, should_stop,
                                  counters.get("piece_starts", [0])[1:], progress)
        if got is None:
            attrs["message"] += "; stability not computed (interrupted)"
            if termination is Termination.REACHED_END:
                termination = Termination.USER_STOP
        else:
            n_before = len(lam)
            lam, xs, stab, fold_idx, bif_rows = got
            counters["points"] = len(lam)
            if "piece_starts" in counters and len(lam) != n_before:
                inserted = sorted(r["index"] for r in bif_rows if r["kind"] != "fold")
                counters["piece_starts"] = [int(s + sum(1 for k, j in enumerate(inserted) if j - k <= s))
                                            for s in counters["piece_starts"]]
    branch = Branch.from_solutions(system, lam, xs, name=name, kind="continuation", attrs=attrs,
                                   termination=termination)
    if result.folds:
        pts = [f for _, f in result.folds]
        idx = np.array(fold_idx, dtype=int)
        branch.folds = Table(omega=np.array([f.lam for f in pts]), amplitude=branch.amplitude[idx], index=idx,
                             precision=np.array([f.precision for f in pts]),
                             status=np.array([f.status for f in pts], dtype=object))
    if stab is not None:
        attach_stability(branch, stab, bif_rows)
    return branch
