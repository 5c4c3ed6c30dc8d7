"""Reading TOML text and text files for configs and study files: every failure one :class:`InputError` line."""
from __future__ import annotations

import tomllib
from pathlib import Path

from .errors import InputError
from .limits import MAX_NESTING


def read_toml(text: str, field: str, source: str) -> dict:
    """Parse TOML text; every failure is an :class:`InputError` naming ``field`` (one line).

    Parameters
    ----------
    text : str
        The TOML text.
    field : str
        The field named in messages (``"config"``, ``"study"``).
    source : str
        Where the text came from (quoted in messages).

    Returns
    -------
    dict

    Raises
    ------
    InputError
        Not a string, a TOML syntax error, or arrays and tables nested too deeply to parse.
    """
    if not isinstance(text, str):
        raise InputError(field, type(text).__name__, "expected TOML text (a str)")
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(field, source, f"TOML syntax error: {exc}") from None
    except RecursionError:
        raise InputError(field, source, f"arrays or tables nested too deeply; they may nest at most {MAX_NESTING} "
                         "levels") from None


def read_text_file(path: Path, field: str, what: str) -> str:
    """The UTF-8 text of ``path``; a missing, unreadable or non-UTF-8 file is an :class:`InputError`.

    Parameters
    ----------
    path : Path
    field : str
        The field named in messages (``"config"``, ``"study"``).
    what : str
        The kind of file, for the hint (``"TOML config"``).

    Returns
    -------
    str

    Raises
    ------
    InputError
        No such file (or not a regular file), a read error (permissions), or not UTF-8.
    """
    if not path.is_file():
        raise InputError(field, str(path), f"no such file; give the path of a {what}")
    try:
        return path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise InputError(field, str(path), f"not a UTF-8 text file; give a {what}") from None
    except OSError as exc:
        raise InputError(field, str(path), f"cannot be read ({exc.strerror or exc}); give a readable {what}") from None


__all__ = ["read_toml", "read_text_file"]
