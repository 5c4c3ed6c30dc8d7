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


__all__ = ["check", "real", "integer", "positive", "nonnegative", "positive_or_inf", "count", "flag", "choice",
           "fraction"]
