"""What the drivers share: option-type checks, the continuation options of a config, the failure rule."""
from __future__ import annotations

from ..checks import check, frequency  # noqa: F401  (re-exported: the drivers' frequency check)
from ..errors import ConvergenceError, InputError
from ..options import ContinuationOptions


def check_option_types(**pairs):
    """Check that each option argument is None or an instance of its class.

    Parameters
    ----------
    **pairs
        ``name=(value, cls)``: the argument's name, its value and the option class it must be.

    Raises
    ------
    InputError
        For the first value of another type (the message names the class to pass).
    """
    for name, (value, cls) in pairs.items():
        if value is not None and not isinstance(value, cls):
            raise InputError(name, type(value).__name__, f"pass a hbcont.options.{cls.__name__} (or None)")


def choice(name: str, value, options) -> str:
    """``value`` if it is one of the strings ``options`` (for ``direction``, ``start``).

    Parameters
    ----------
    name : str
        The argument named in the message.
    value : object
    options : sequence of str

    Returns
    -------
    str

    Raises
    ------
    InputError
        For another value.
    """
    check(name, value, value in options, "use " + " or ".join(f'"{o}"' for o in options))
    return value


def continuation_options(options, analysis) -> ContinuationOptions:
    """The continuation options of a run: explicit options win, else the config's on top of the defaults.

    The config contributes ``analysis.max_steps``, ``analysis.ds_max`` and ``analysis.max_angle``;
    a ``ds_max`` below the default ``ds0`` also lowers ``ds0`` to it.

    Parameters
    ----------
    options : ContinuationOptions or None
        Explicit options (returned unchanged).
    analysis : dict
        The config's validated ``[analysis]`` section.

    Returns
    -------
    ContinuationOptions

    Raises
    ------
    InputError
        When ``options`` is not a ContinuationOptions.
    """
    if options is not None:
        if not isinstance(options, ContinuationOptions):
            raise InputError("options", type(options).__name__, "pass a hbcont.options.ContinuationOptions")
        return options
    base = ContinuationOptions()
    changes = {k: analysis[k] for k in ("max_steps", "ds_max", "max_angle") if k in analysis}
    if "ds_max" in changes and changes["ds_max"] < base.ds0:
        changes["ds0"] = changes["ds_max"]
    return base.replace(**changes) if changes else base


def check_result(branch, raise_on_failure: bool):
    """Raise :class:`ConvergenceError` (carrying the branch) when it failed and the caller asked for that.

    A branch fails when its termination is neither a success nor a user stop
    (:attr:`hbcont.errors.Termination.failed`), or when something failed after the
    points were computed (``attrs["failure"]``: stability, a bifurcation location, the
    observables); the branch is complete as far as it goes and carried by the error.

    Parameters
    ----------
    branch : Branch
    raise_on_failure : bool

    Returns
    -------
    Branch
        ``branch`` itself, when it did not fail or ``raise_on_failure`` is False.

    Raises
    ------
    ConvergenceError
        With ``partial = branch``.
    """
    if raise_on_failure and branch.termination is not None and branch.termination.failed:
        raise ConvergenceError(branch.message, partial=branch)
    if raise_on_failure and branch.attrs.get("failure"):
        raise ConvergenceError(str(branch.attrs["failure"]), partial=branch)
    return branch
