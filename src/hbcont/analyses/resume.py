"""``resume``: continue a stored continuation branch from its last point, as the interrupted run would have."""
from __future__ import annotations

import numpy as np

from ..branch import Branch
from ..config import config_from_text
from ..continuation.palc import continue_branch
from ..errors import FileFormatError, InputError, Termination
from ..options import ContinuationOptions
from ..problem import build_system
from ..stability.branch import add_stability
from ._common import check_result
from .trace import continuation_branch


def resume(branch: Branch, *, options: ContinuationOptions | None = None, raise_on_failure: bool = True,
           should_stop=None, progress=None) -> Branch:
    """Continue a stored continuation branch from its last point.

    The step size and direction are those the interrupted run would have
    used next, so an interrupted and resumed run gives the same branch as one
    uninterrupted run.  A branch that already reached the end is returned as is.

    Parameters
    ----------
    branch : Branch
        A ``"continuation"`` branch with its stored ``config`` (e.g. from :func:`hbcont.load`).
    options : ContinuationOptions, optional
        Default: the options stored with the branch.
    raise_on_failure : bool
        Raise :class:`ConvergenceError` when the continued branch fails (default True).
    should_stop : callable, optional
        Polled at every step; True stops again with ``user-stop``.
    progress : callable, optional
        ``progress(Progress)`` as for :func:`hbcont.trace`.

    Returns
    -------
    Branch
        The stored points followed by the new ones (stability recomputed for the
        whole branch when the stored one had it).

    Raises
    ------
    InputError
        Not a continuation branch, or fewer than two points.
    FileFormatError
        The stored config, options or last points are unusable.
    ConvergenceError
        A numerical failure with ``raise_on_failure``.

    Examples
    --------
    >>> import itertools
    >>> import hbcont
    >>> polls = itertools.count()                # stop after 30 steps, as an interrupt would
    >>> part = hbcont.trace("studies/examples/duffing.toml", harmonics=1, stability=False,
    ...                     should_stop=lambda: next(polls) >= 30)
    >>> part.termination.value
    'user-stop'
    >>> whole = hbcont.resume(part)
    >>> whole.termination.value, len(whole.folds), len(whole) == len(hbcont.trace(
    ...     "studies/examples/duffing.toml", harmonics=1, stability=False))
    ('reached-end', 2, True)
    """
    if not isinstance(branch, Branch):
        raise InputError("branch", type(branch).__name__, "pass a Branch (e.g. hbcont.load(path))")
    if branch.kind != "continuation":
        raise InputError("branch", branch.name, f"only continuation branches can be resumed (kind is {branch.kind!r})")
    if branch.termination is Termination.REACHED_END:
        return branch
    if len(branch) < 2:
        raise InputError("branch", branch.name, "needs at least two points to resume; rerun the trace")
    cfg, system, opts = _restore(branch, options)
    a = cfg.analysis
    direction = branch.attrs.get("direction", "up")
    lam_end = a["omega_max"] if direction == "up" else a["omega_min"]
    x = [system.from_coefficients(c) for c in branch.coefficients[-2:]]
    lam = branch.omega[-2:]
    hint = np.append(x[1] - x[0], lam[1] - lam[0])
    counters = branch.attrs.get("counters", {})
    result = continue_branch(system, x[1], float(lam[1]), lam_end, options=opts, should_stop=should_stop,
                             window=(a["omega_min"], a["omega_max"]), tangent_hint=hint,
                             ds0=counters.get("last_ds"), lam_name="Omega", progress=progress)
    want_stability = bool(branch.attrs.get("stability", branch.stable is not None))
    new = continuation_branch(system, cfg, result, name=branch.name, direction=direction, opts=opts, stability=False)
    merged = branch.without_stability().concatenate(new)
    for key in ("steps", "rejected", "linearize", "solves"):
        merged.attrs["counters"][key] = counters.get(key, 0) + result.counters.get(key, 0)
    merged.attrs["counters"]["points"] = len(merged)
    if want_stability:
        merged = add_stability(system, merged, None, opts, should_stop, progress=progress)
    return check_result(merged, raise_on_failure)


def _restore(branch: Branch, options):
    """The stored config, its system and the continuation options of a branch to resume."""
    try:
        cfg = config_from_text(branch.attrs.get("config", ""), source=f"the stored config of branch {branch.name!r}")
    except InputError as exc:
        raise FileFormatError(f"branch {branch.name!r} config", "invalid", f"cannot resume: {exc}") from None
    system = build_system(cfg)
    if options is None:
        try:
            options = ContinuationOptions(**dict(branch.attrs.get("options", {})))
        except (TypeError, ValueError, InputError) as exc:
            raise FileFormatError(f"branch {branch.name!r} options", "invalid", f"cannot resume: {exc}") from None
    if branch.coefficients.shape[1] != np.size(system.coefficients(np.zeros(system.n_unknowns))) \
            or not np.all(np.isfinite(branch.coefficients[-2:])):
        raise FileFormatError(f"branch {branch.name!r} coefficients", f"shape {branch.coefficients.shape}",
                              "do not fit its stored config (or are not finite); cannot resume")
    if not np.all(np.isfinite(branch.omega[-2:])):
        raise FileFormatError(f"branch {branch.name!r} omega", branch.omega[-2:].tolist(),
                              "the last points are not finite; cannot resume")
    return cfg, system, options
