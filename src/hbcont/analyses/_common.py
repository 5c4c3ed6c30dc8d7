"""What the drivers share: option-type checks, the continuation options of a config, the failure rule."""
from __future__ import annotations

from ..checks import check, real
from ..errors import ConvergenceError, InputError
from ..options import ContinuationOptions


def check_option_types(**pairs):
    """Each ``name=(value, cls)``: value is None or a ``cls`` instance, else :class:`InputError`."""
    for name, (value, cls) in pairs.items():
        if value is not None and not isinstance(value, cls):
            raise InputError(name, type(value).__name__, f"pass a hbcont.options.{cls.__name__} (or None)")


def frequency(name: str, value) -> float:
    """A finite frequency > 0."""
    allowed = "use a frequency > 0"
    v = real(name, value, allowed)
    check(name, value, v > 0, allowed)
    return v


def choice(name: str, value, options) -> str:
    """One of the strings ``options`` (for ``direction``, ``start``)."""
    check(name, value, value in options, "use " + " or ".join(f'"{o}"' for o in options))
    return value


def continuation_options(options, analysis) -> ContinuationOptions:
    """Explicit options win; otherwise the config's analysis.max_steps / analysis.ds_max on top of the defaults."""
    if options is not None:
        if not isinstance(options, ContinuationOptions):
            raise InputError("options", type(options).__name__, "pass a hbcont.options.ContinuationOptions")
        return options
    base = ContinuationOptions()
    changes = {k: analysis[k] for k in ("max_steps", "ds_max") if k in analysis}
    if "ds_max" in changes and changes["ds_max"] < base.ds0:
        changes["ds0"] = changes["ds_max"]
    return base.replace(**changes) if changes else base


def check_result(branch, raise_on_failure: bool):
    """Raise :class:`ConvergenceError` (carrying the branch) when it failed and the caller asked for that.

    A branch fails when its termination is neither a success nor a user stop
    (:attr:`hbcont.errors.Termination.failed`).
    """
    if raise_on_failure and branch.termination is not None and branch.termination.failed:
        raise ConvergenceError(branch.message, partial=branch)
    return branch
