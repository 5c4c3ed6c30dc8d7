"""Error types and termination statuses shared by every part of hbcont.

Two failure channels (see ``docs/errors.md``):

* invalid input raises :class:`InputError` (a ``ValueError``) at once, with a
  one-line message naming the field, the value and what is allowed;
* a numerical failure is recorded in the result object (a :class:`Termination`
  status plus a message saying what to change); the top-level calls raise
  :class:`ConvergenceError`, which carries the partial result, unless told not to.
"""
from __future__ import annotations

import enum


class InputError(ValueError):
    """Bad user input: a config key, an argument or a file with a wrong value.

    The message is one line: ``<field>: <value> is not allowed; <what is>``.
    """

    def __init__(self, field: str, value, allowed: str):
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(f"{field}: {value!r} is not allowed; {allowed}")


def as_real(field: str, value, allowed: str) -> float:
    """``value`` as a finite float (numpy scalars welcome, bools not), else :class:`InputError`."""
    import numbers
    import math

    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputError(field, value, f"expected a number; {allowed}")
    try:
        v = float(value)
    except (OverflowError, ValueError):
        raise InputError(field, value, allowed) from None
    if not math.isfinite(v):
        raise InputError(field, value, allowed)
    return v


def as_int(field: str, value, allowed: str) -> int:
    """``value`` as an int (numpy integers welcome, bools and floats not), else :class:`InputError`."""
    import numbers

    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise InputError(field, value, f"expected an integer; {allowed}")
    return int(value)


class FileFormatError(InputError):
    """An HDF5 file that is not an hbcont file, or has a wrong schema."""


class ConvergenceError(RuntimeError):
    """A numerical failure; ``partial`` holds what was computed before it."""

    def __init__(self, message: str, partial=None):
        super().__init__(message)
        self.partial = partial


class Termination(enum.Enum):
    """Why a branch computation (sweep, continuation, ...) stopped."""

    REACHED_END = "reached-end"
    LEFT_WINDOW = "left-window"
    MAX_STEPS = "max-steps"
    DS_BELOW_MIN = "ds-below-min"
    START_FAILED = "start-failed"
    NEWTON_FAILED = "newton-failed"
    UNBOUNDED = "unbounded"
    USER_STOP = "user-stop"
    EVENT = "event"

    @property
    def success(self) -> bool:
        return self in (Termination.REACHED_END, Termination.LEFT_WINDOW, Termination.EVENT)

    @property
    def advice(self) -> str:
        return _ADVICE[self]


_ADVICE = {
    Termination.REACHED_END: "the end of the parameter range was reached",
    Termination.LEFT_WINDOW: (
        "the branch turned back and left the window on the side it started from; the rest of the "
        "window lies on another piece of the curve: trace from the other end (--direction) or widen the window"
    ),
    Termination.MAX_STEPS: "the step budget ran out; increase analysis.max_steps or analysis.ds_max",
    Termination.DS_BELOW_MIN: (
        "the step size fell below ds_min; decrease ContinuationOptions.ds_min, loosen the corrector "
        "tolerance (xtol), or raise the harmonic count if the residual is noisy"
    ),
    Termination.START_FAILED: (
        "Newton did not converge at the first point; give a better initial guess "
        "or start at a frequency away from resonance"
    ),
    Termination.NEWTON_FAILED: (
        "Newton did not converge and no fallback start recovered; reduce the step "
        "or increase NewtonOptions.max_iter"
    ),
    Termination.UNBOUNDED: (
        "the solution grows without bound (an undamped resonance or a softening law without limit); "
        "add damping, check the model, or raise ContinuationOptions.x_max"
    ),
    Termination.USER_STOP: "stopped by the user (interrupt or callback); resume from the saved file",
    Termination.EVENT: "stopped at a requested event",
}
