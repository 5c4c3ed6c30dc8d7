"""TOML text of config values: scalars, lists, inline tables, small arrays (for :func:`hbcont.config.to_toml`)."""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp


#: matrices and vectors with at most this many entries are written inline by :func:`toml_value`
INLINE_ENTRIES = 40000


def toml_value(v) -> str:
    """One TOML value: bool, str, int, float, lists and tables (inline), small arrays inline.

    Complex numbers become strings ``"(a+bj)"`` (how ``[mdof] force`` takes them); a numpy or
    sparse array of at most :data:`INLINE_ENTRIES` entries is written as nested lists; a larger
    one, or any other object (a Python force law), as a string ``"<python ...>"`` that a
    config read back rejects with a message (save such matrices to files instead).

    Parameters
    ----------
    v : object

    Returns
    -------
    str
    """
    if isinstance(v, np.generic):
        return toml_value(v.item())
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, complex):
        return toml_value(str(v))
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{toml_key(k)} = {toml_value(x)}" for k, x in v.items()) + " }"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if (isinstance(v, np.ndarray) or sp.issparse(v)) and np.prod(v.shape) <= INLINE_ENTRIES:
        return toml_value((v.toarray() if sp.issparse(v) else v).tolist())
    return toml_value(f"<python {type(v).__name__}: not stored in the text>")


def toml_key(k) -> str:
    """A TOML key: bare when it is letters, digits, '-' and '_', else quoted.

    Parameters
    ----------
    k : object

    Returns
    -------
    str
    """
    k = str(k)
    return k if k and all(c.isalnum() or c in "-_" for c in k) else toml_value(k)


__all__ = ["toml_value", "toml_key", "INLINE_ENTRIES"]
