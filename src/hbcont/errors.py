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

    A ``ValueError``, raised at once, before any computation.  The message is one
    line: ``<field>: <value> is not allowed; <what is>``.

    Parameters
    ----------
    field : str
        The config key, argument or file part at fault (e.g. ``"isolator.q"``).
    value : object
        The rejected value (quoted with ``repr`` in the message).
    allowed : str
        What is allowed instead, as a sentence fragment.

    Attributes
    ----------
    field, value, allowed
        The three parts of the message.

    Examples
    --------
    >>> from hbcont.errors import InputError
    >>> str(InputError("isolator.q", -1.0, "use an exponent with 0 < value <= 10"))
    'isolator.q: -1.0 is not allowed; use an exponent with 0 < value <= 10'
    """

    def __init__(self, field: str, value, allowed: str):
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(f"{one_line(str(field), 2 * QUOTE_LIMIT)}: {quote(value)} is not allowed; "
                         f"{one_line(str(allowed), ALLOWED_LIMIT)}")


#: characters of a rejected value quoted in a message; a longer quote is cut in the middle
QUOTE_LIMIT = 80
#: characters of the "what is allowed" part (it can list a file's branch names)
ALLOWED_LIMIT = 2000


def _clip(text: str, limit: int) -> str:
    if len(text) <= limit:
        return text
    half = max(limit // 2 - 2, 1)
    return f"{text[:half]} ... {text[-half:]}"


def one_line(text: str, limit: int = QUOTE_LIMIT) -> str:
    """``text`` made printable on one line (control characters escaped) and cut to about ``limit`` characters.

    Parameters
    ----------
    text : str
    limit : int
        Longest result (default :data:`QUOTE_LIMIT`); the middle of a longer text is replaced by `` ... ``.

    Returns
    -------
    str
    """
    span = 4 * limit
    text = text[:span] + text[-span:] if len(text) > 2 * span else text
    if not text.isprintable():
        text = "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)
    return _clip(text, limit)


def quote(value, limit: int = QUOTE_LIMIT) -> str:
    """``repr(value)`` on one line, at most about ``limit`` characters (a 5 MB value is not echoed).

    Parameters
    ----------
    value : object
    limit : int
        Longest quote (default :data:`QUOTE_LIMIT`).

    Returns
    -------
    str
    """
    span = 4 * limit
    if isinstance(value, (str, bytes)) and len(value) > 2 * span:
        value = value[:span] + value[-span:]
    try:
        text = repr(value)
    except (RecursionError, ValueError):
        text = f"<{type(value).__name__} nested too deeply>"
    return one_line(text, limit)


class FileFormatError(InputError):
    """An HDF5 file that is not an hbcont file, or has a wrong schema."""


class InvalidFileError(FileFormatError):
    """An hbcont HDF5 file whose content breaks the schema (``docs/hdf5.md``): refused before its data is read.

    The message is ``FILE: not a valid hbcont file: <what, where>``.

    Parameters
    ----------
    path : str or Path
        The file.
    what : str
        What is wrong and where (an object path in the file).
    """

    def __init__(self, path, what: str):
        self.field = str(path)
        self.value = what
        self.allowed = "not a valid hbcont file"
        ValueError.__init__(self, f"{one_line(str(path), 2 * QUOTE_LIMIT)}: not a valid hbcont file: "
                                  f"{one_line(what, ALLOWED_LIMIT)}")


class ConvergenceError(RuntimeError):
    """A numerical failure; ``partial`` holds what was computed before it.

    Raised by the top-level calls (``hbcont.trace``, ``sweep``, ``solve``, ...)
    when a computation does not converge and the caller did not ask for the
    result instead (``raise_on_failure=False``).

    Parameters
    ----------
    message : str
        What failed and what to change.
    partial : object, optional
        The partial result (usually a :class:`~hbcont.branch.Branch` with the
        points computed before the failure, or a
        :class:`~hbcont.stability.exact_orbit.ShootingResult`).
    """

    def __init__(self, message: str, partial=None):
        super().__init__(message)
        self.partial = partial


class Termination(enum.StrEnum):
    """Why a branch computation (sweep, continuation, ramp, time simulation, ...) stopped.

    A ``str`` enum: a member equals its value (``Termination.REACHED_END == "reached-end"``),
    which is what HDF5 files store.  :attr:`success` is the one definition of a
    successful run used everywhere (branches, the CLI, studies).
    """

    REACHED_END = "reached-end"
    LEFT_WINDOW = "left-window"
    MAX_STEPS = "max-steps"
    DS_BELOW_MIN = "ds-below-min"
    START_FAILED = "start-failed"
    NEWTON_FAILED = "newton-failed"
    UNBOUNDED = "unbounded"
    USER_STOP = "user-stop"
    EVENT = "event"
    INTEGRATION_FAILED = "integration-failed"
    SETTLE_FAILED = "settle-failed"
    MAX_PERIODS = "max-periods"
    SUBHARMONIC = "subharmonic"

    @property
    def success(self) -> bool:
        """The computation did what was asked: it reached the end of its range (or of the
        window, on the side it started from), or stopped at a requested event."""
        return self in _SUCCESS

    @property
    def failed(self) -> bool:
        """A numerical failure (not a success and not a stop the user asked for)."""
        return not self.success and self is not Termination.USER_STOP

    @property
    def advice(self) -> str:
        """What this termination means and what to change, as a sentence fragment."""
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
    Termination.INTEGRATION_FAILED: "the time integration failed; tighten rtol/atol, set max_step, or use method='Radau'",
    Termination.SETTLE_FAILED: (
        "the start did not reach a steady state; raise settle_max_periods or settle_tol, or start from a "
        "harmonic-balance solution"
    ),
    Termination.MAX_PERIODS: (
        "the time integration did not become periodic within max_periods; start from a harmonic-balance "
        "solution or raise max_periods"
    ),
    Termination.SUBHARMONIC: (
        "the response settled on an orbit whose period is a multiple of the forcing period (a subharmonic)"
    ),
}
_SUCCESS = frozenset({Termination.REACHED_END, Termination.LEFT_WINDOW, Termination.EVENT})


class SteadyStateStatus(enum.Enum):
    """Outcome of :func:`steady_state`."""

    CONVERGED = "converged"
    SUBHARMONIC = "subharmonic"
    MAX_PERIODS = "max-periods"
    INTEGRATION_FAILED = "integration-failed"
    INTERRUPTED = "interrupted"

    @property
    def success(self) -> bool:
        """The steady state converged (status ``converged``)."""
        return self is SteadyStateStatus.CONVERGED

    @property
    def termination(self) -> Termination:
        """The branch termination of this outcome (``converged`` is ``reached-end``, ``interrupted`` ``user-stop``)."""
        if self is SteadyStateStatus.INTERRUPTED:
            return Termination.USER_STOP
        return Termination.REACHED_END if self is SteadyStateStatus.CONVERGED else Termination(self.value)

    @property
    def advice(self) -> str:
        """What this outcome means and what to change, as a sentence fragment."""
        return _STEADY_STATE_STATUS_ADVICE[self]


_STEADY_STATE_STATUS_ADVICE = {
    SteadyStateStatus.CONVERGED: "the period-end state stopped changing",
    SteadyStateStatus.SUBHARMONIC: (
        "the response is periodic with a multiple of the forcing period (a subharmonic orbit, which "
        "the harmonic balance in multiples of Omega cannot represent); the analysed period is one of "
        "several different ones, start elsewhere (e.g. state_from_hb) to reach the primary response"
    ),
    SteadyStateStatus.MAX_PERIODS: (
        "increase max_periods, start from a harmonic-balance solution (state_from_hb), or loosen tol; "
        "a contraction near 1 means a lightly damped transient, a change that does not shrink means "
        "the response is not periodic with the forcing period (subharmonic, quasi-periodic or chaotic)"
    ),
    SteadyStateStatus.INTEGRATION_FAILED: "tighten rtol/atol, set max_step, or use method='Radau'",
    SteadyStateStatus.INTERRUPTED: "stopped by the user (interrupt or callback) before the response was steady",
}


class RampStatus(enum.Enum):
    """Outcome of :func:`ramp`."""

    COMPLETED = "completed"
    SETTLE_FAILED = "settle-failed"
    INTEGRATION_FAILED = "integration-failed"
    INTERRUPTED = "interrupted"

    @property
    def success(self) -> bool:
        """The ramp reached its end frequency (status ``completed``)."""
        return self is RampStatus.COMPLETED

    @property
    def termination(self) -> Termination:
        """The branch termination of this outcome (``completed`` is ``reached-end``, ``interrupted`` ``user-stop``)."""
        if self is RampStatus.INTERRUPTED:
            return Termination.USER_STOP
        return Termination.REACHED_END if self is RampStatus.COMPLETED else Termination(self.value)

    @property
    def advice(self) -> str:
        """What this outcome means and what to change, as a sentence fragment."""
        return _RAMP_STATUS_ADVICE[self]


_RAMP_STATUS_ADVICE = {
    RampStatus.COMPLETED: "the ramp reached its end frequency",
    RampStatus.SETTLE_FAILED: (
        "the start at Omega_a did not reach a steady state; raise settle_max_periods or settle_tol, "
        "or pass initial_state (e.g. state_from_hb of a harmonic-balance solution)"
    ),
    RampStatus.INTEGRATION_FAILED: "tighten rtol/atol, set max_step, or use method='Radau'",
    RampStatus.INTERRUPTED: "stopped by the user (interrupt or callback); the windows recorded so far are kept",
}


class ShootingStatus(enum.Enum):
    """Outcome of :func:`shooting`."""

    CONVERGED = "converged"
    MAX_ITER = "max-iterations"
    SINGULAR = "singular"
    DIVERGED = "diverged"
    INTEGRATION_FAILED = "integration-failed"

    @property
    def success(self) -> bool:
        """Newton on the period map converged (status ``converged``)."""
        return self is ShootingStatus.CONVERGED

    @property
    def advice(self) -> str:
        """What this outcome means and what to change, as a sentence fragment."""
        return _SHOOTING_STATUS_ADVICE[self]


_SHOOTING_STATUS_ADVICE = {
    ShootingStatus.CONVERGED: "the period map returns to the initial state",
    ShootingStatus.MAX_ITER: (
        "increase max_iter, start from a harmonic-balance solution with more harmonics, or loosen tol "
        "(a residual that stalls above tol means integration noise: tighten rtol/atol); near a fold "
        "M - I is nearly singular and Newton slows down"
    ),
    ShootingStatus.SINGULAR: (
        "M - I is singular: a multiplier equals +1 (the point is a fold or branch point); move away "
        "from it along the branch"
    ),
    ShootingStatus.DIVERGED: (
        "the Newton iterates left the basin (non-finite or growing residual); start from a better "
        "harmonic-balance solution (more harmonics) or from a point farther from a fold"
    ),
    ShootingStatus.INTEGRATION_FAILED: "tighten rtol/atol, set max_step, or use method='Radau'",
}
