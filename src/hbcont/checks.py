"""The validators every part of hbcont uses: one set, one message style.

Each raises :class:`hbcont.errors.InputError` with a one-line message that
names the field, quotes the value and says what is allowed
(``<field>: <value> is not allowed; <what is>``).  Config keys, option
classes, command-line arguments and the Python API all go through these.
"""
from __future__ import annotations

import math
import numbers

from .errors import InputError
from .limits import MAX_FREQUENCY, MIN_FREQUENCY


def check(name: str, value, ok: bool, allowed: str) -> None:
    """Raise :class:`InputError` (``name``, ``value``, ``allowed``) unless ``ok``.

    Parameters
    ----------
    name : str
        The field named in the message.
    value : object
        The value quoted in the message.
    ok : bool
        The outcome of the caller's test.
    allowed : str
        What the field accepts, for the message.

    Raises
    ------
    InputError
        When ``ok`` is false.
    """
    if not ok:
        raise InputError(name, value, allowed)


def real(name: str, value, allowed: str) -> float:
    """``value`` as a finite float (numpy scalars welcome, bools not).

    Parameters
    ----------
    name : str
        The field named in the message.
    value : object
    allowed : str
        What the field accepts, for the message.

    Returns
    -------
    float

    Raises
    ------
    InputError
        For a non-number, a bool, an infinity or a NaN.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputError(name, value, f"expected a number; {allowed}")
    try:
        v = float(value)
    except (OverflowError, ValueError):
        raise InputError(name, value, allowed) from None
    if not math.isfinite(v):
        raise InputError(name, value, allowed)
    return v


def integer(name: str, value, allowed: str) -> int:
    """``value`` as an int (numpy integers welcome, bools and floats not).

    Parameters
    ----------
    name : str
        The field named in the message (a config key or an argument).
    value : object
        The value to check.
    allowed : str
        What the field accepts, for the message.

    Returns
    -------
    int

    Raises
    ------
    InputError
        For a bool or anything that is not an integral number.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise InputError(name, value, f"expected an integer; {allowed}")
    return int(value)


def positive(name: str, value) -> float:
    """``value`` as a finite float > 0.

    Parameters
    ----------
    name : str
        The field named in the message (a config key or an argument).
    value : object
        The value to check.

    Returns
    -------
    float

    Raises
    ------
    InputError
        For a non-number, a bool, an infinity, a NaN or a value <= 0.
    """
    allowed = "use a finite number > 0"
    v = real(name, value, allowed)
    check(name, value, v > 0, allowed)
    return v


def nonnegative(name: str, value) -> float:
    """``value`` as a finite float >= 0.

    Parameters
    ----------
    name : str
        The field named in the message (a config key or an argument).
    value : object
        The value to check.

    Returns
    -------
    float

    Raises
    ------
    InputError
        For a non-number, a bool, an infinity, a NaN or a value < 0.
    """
    allowed = "use a finite number >= 0"
    v = real(name, value, allowed)
    check(name, value, v >= 0, allowed)
    return v


def positive_or_inf(name: str, value) -> float:
    """``value`` as a float > 0, infinity allowed (a step limit that may be off).

    Parameters
    ----------
    name : str
        The field named in the message (a config key or an argument).
    value : object
        The value to check.

    Returns
    -------
    float

    Raises
    ------
    InputError
        For a non-number, a bool, a NaN or a value <= 0.
    """
    allowed = "use a number > 0 (inf for no limit)"
    check(name, value, isinstance(value, numbers.Real) and not isinstance(value, bool) and value > 0, allowed)
    return float(value)


def count(name: str, value, minimum: int) -> int:
    """``value`` as an int >= ``minimum``.

    Parameters
    ----------
    name : str
        The field named in the message (a config key or an argument).
    value : object
        The value to check.
    minimum : int
        The smallest value allowed.

    Returns
    -------
    int

    Raises
    ------
    InputError
        For a non-integer, a bool or a value below ``minimum``.
    """
    allowed = f"use an integer >= {minimum}"
    v = integer(name, value, allowed)
    check(name, value, v >= minimum, allowed)
    return v


def flag(name: str, value) -> bool:
    """``value`` if it is True or False (0 and 1 are rejected).

    Parameters
    ----------
    name : str
        The field named in the message (a config key or an argument).
    value : object
        The value to check.

    Returns
    -------
    bool

    Raises
    ------
    InputError
        For anything but a bool.
    """
    check(name, value, isinstance(value, bool), "use True or False")
    return value


def choice(name: str, value, options) -> object:
    """``value`` if it is one of ``options``.

    Parameters
    ----------
    name : str
        The field named in the message (a config key or an argument).
    value : object
        The value to check.
    options : iterable
        The allowed values (listed in the message).

    Returns
    -------
    object
        ``value`` unchanged.

    Raises
    ------
    InputError
        For a value not in ``options``.
    """
    check(name, value, value in tuple(options), f"use one of {list(options)}")
    return value


def fraction(name: str, value, low_open: bool = True) -> float:
    """``value`` as a float in (0, 1), or in [0, 1) with ``low_open=False``.

    Parameters
    ----------
    name : str
        The field named in the message (a config key or an argument).
    value : object
        The value to check.
    low_open : bool
        Exclude 0 (default True).

    Returns
    -------
    float

    Raises
    ------
    InputError
        For a non-number, a bool, or a value outside the interval.
    """
    allowed = "use a number with 0 < value < 1" if low_open else "use a number with 0 <= value < 1"
    v = real(name, value, allowed)
    check(name, value, (0.0 < v if low_open else 0.0 <= v) and v < 1.0, allowed)
    return v





def frequency(name: str, value) -> float:
    """``value`` as a frequency in the accepted window [MIN_FREQUENCY, MAX_FREQUENCY] (:mod:`hbcont.limits`).

    Parameters
    ----------
    name : str
        The field named in the message (a config key or an argument).
    value : object
        The value to check.

    Returns
    -------
    float

    Raises
    ------
    InputError
        For a non-number, a bool, a non-finite value or one outside the window.
    """
    allowed = f"use a frequency from {MIN_FREQUENCY:g} to {MAX_FREQUENCY:g}"
    v = real(name, value, allowed)
    check(name, value, MIN_FREQUENCY <= v <= MAX_FREQUENCY, allowed)
    return v


def callback(name: str, value):
    """``value`` if it is None or callable (``should_stop``, ``on_case``).

    Parameters
    ----------
    name : str
        The argument named in the message.
    value : object

    Returns
    -------
    callable or None

    Raises
    ------
    InputError
        For anything else.
    """
    check(name, type(value).__name__, value is None or callable(value), "pass a function (or None)")
    return value


def path_like(name: str, value):
    """``value`` as a :class:`pathlib.Path` (a non-empty ``str`` or ``os.PathLike`` without NUL characters).

    Parameters
    ----------
    name : str
        The argument named in the message.
    value : object

    Returns
    -------
    pathlib.Path

    Raises
    ------
    InputError
        For another type, an empty path or one with a NUL character.
    """
    import os
    from pathlib import Path

    ok = isinstance(value, (str, os.PathLike))
    text = os.fspath(value) if ok else ""
    check(name, value if ok else type(value).__name__, ok and isinstance(text, str) and bool(text) and "\0" not in text,
          "give a file path (a non-empty str or Path)")
    return Path(text)


def nesting(name: str, value, max_depth: int) -> None:
    """Check that the dicts and lists in ``value`` nest at most ``max_depth`` levels (``value`` itself is level 1).

    Iterative, so that a 50 000-deep TOML array is refused instead of exhausting the stack.

    Parameters
    ----------
    name : str
        The field named in the message.
    value : object
    max_depth : int

    Raises
    ------
    InputError
        When the nesting is deeper.
    """
    stack = [(value, 1)]
    while stack:
        v, depth = stack.pop()
        if isinstance(v, dict):
            items = list(v.values())
        elif isinstance(v, (list, tuple)):
            items = list(v)
        else:
            continue
        check(name, f"nested {depth} levels deep", depth <= max_depth,
              f"tables and arrays may nest at most {max_depth} levels")
        stack.extend((x, depth + 1) for x in items)


__all__ = ["check", "real", "integer", "positive", "nonnegative", "positive_or_inf", "count", "flag", "choice",
           "fraction", "frequency", "callback", "path_like", "nesting"]
