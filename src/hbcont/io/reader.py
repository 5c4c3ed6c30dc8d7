"""Reading branches and study cases through the validating reader (:mod:`hbcont.io.validate`).

:func:`read_branch` checks a branch group against the schema (:mod:`hbcont.io.schema`)
and reads it; with ``need`` it opens only the datasets a command uses (``hbcont info``
reads neither the coefficients nor the multipliers).  :func:`read_case` does the same for
one case of a study file.
"""
from __future__ import annotations

import math

import numpy as np

from ..branch import Branch, Table
from ..errors import Termination, quote
from . import schema as S
from .validate import CheckedFile

#: the datasets ``hbcont info`` needs for a branch summary
SUMMARY_DATASETS = ("amplitude", "balance", "stable", "param_value")
#: the branch attributes a reader with ``need`` reads (not the config text, versions, options)
SUMMARY_ATTRS = ("termination", "message", "harmonics", "period", "p", "q", "Omega0", "power_scale", "json_attrs",
                 "model", "param", "param_range", "direction", "stability")
_TERMINATIONS = {t.value for t in Termination}
#: the counters the library reads back (``resume`` restarts with ``last_ds``)
_COUNTERS = ("steps", "rejected", "linearize", "solves", "points", "last_ds")


def _check_json_attrs(cf: CheckedFile, extra, n: int, where: str) -> dict:
    """The parts of ``json_attrs`` that the library uses, checked: counters, options, piece_starts."""
    here = f"attribute {where}/.json_attrs"
    if not isinstance(extra, dict):
        cf.fail(f"{here}: a JSON {type(extra).__name__}; expected an object of attributes")
    counters = extra.get("counters", {})
    if not isinstance(counters, dict):
        cf.fail(f"{here}: counters is a {type(counters).__name__}; expected an object")
    for key, v in counters.items():
        if key == "piece_starts":
            if not (isinstance(v, list) and v and all(isinstance(s, int) and not isinstance(s, bool) and 0 <= s <= n
                                                      for s in v)):
                cf.fail(f"{here}: counters.piece_starts must be a list of point indices from 0 to {n}")
        elif key in _COUNTERS and (isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v)):
            cf.fail(f"{here}: counters.{key} is {quote(v)}; expected a finite number")
    options = extra.get("options", {})
    if not isinstance(options, dict):
        cf.fail(f"{here}: options is a {type(options).__name__}; expected an object")
    return extra


def _attributes(cf: CheckedFile, g, where: str, n: int, only=None) -> dict:
    attrs = {}
    for name in cf.attr_names(g, where):
        if name in ("name", "kind") or (only is not None and name not in only):
            cf.attr_type(g, name, S.BRANCH_ATTRS.get(name, S.SCALAR), where)   # checked, not read
            continue
        v = cf.attr(g, name, S.BRANCH_ATTRS.get(name, S.SCALAR), where)
        if name == "json_attrs":
            attrs.update(_check_json_attrs(cf, v, n, where))
        elif name == "termination" and v not in _TERMINATIONS:
            cf.fail(f"attribute {where}/.termination: {quote(v)}; expected one of {sorted(_TERMINATIONS)}")
        elif name in S.CHOICES and v not in S.CHOICES[name]:
            cf.fail(f"attribute {where}/.{name}: {quote(v)}; expected one of {list(S.CHOICES[name])}")
        else:
            attrs[name] = v
    return attrs


def _table(cf: CheckedFile, g, t: str, n: int, where: str, lazy: bool = False):
    """The table ``t`` of a branch group (None when absent; with ``lazy``, also when its first column is empty)."""
    tg = cf.member(g, t, "group", f"{where}/{t}", required=False)
    if tg is None:
        return None
    cols, length = {}, None
    for col in cf.names(tg, f"{where}/{t}"):
        if lazy and length == 0:
            return None            # an empty table: the other columns are not needed
        here = f"{where}/{t}/{col}"
        classes = S.STRING_DATA if col in S.STRING_COLUMNS else S.INDEX_DATA if col in S.INDEX_COLUMNS + S.INT_COLUMNS \
            else S.OTHER_COLUMN_CLASSES
        ds = cf.dataset(tg, col, here, classes, 1, length)
        length = ds.shape[0]
        arr = cf.read(ds, here)
        if col in S.INDEX_COLUMNS:
            arr = arr.astype(np.int64)
            if arr.size and (arr.min() < 0 or arr.max() >= n):
                cf.fail(f"{here}: point indices outside 0..{n - 1}")
        elif col in S.INT_COLUMNS:
            arr = arr.astype(np.int64)
        elif arr.dtype.kind in "iuf":
            arr = arr.astype(float)
        cols[col] = arr
    if "self" in cols:
        cf.fail(f"{where}/{t}/self: a column name the reader does not accept")
    missing = [c for c in S.REQUIRED_COLUMNS[t] if c not in cols]
    if length and missing:
        cf.fail(f"{where}/{t}: {length} rows without the column(s) {missing}")
    return Table(**cols) if cols else None


def read_branch(cf: CheckedFile, g, where: str, need=None) -> Branch:
    """One branch group, checked against the schema and read.

    Parameters
    ----------
    cf : CheckedFile
        The open file.
    g : h5py.Group
        The branch group (``/branches/<name>``).
    where : str
        Its path, for messages.
    need : collection of str, optional
        The per-point datasets to read besides ``omega`` (default: all, and the coefficients).
        With ``need`` the coefficients are not read (an (n, 0) placeholder), only the attributes
        in :data:`SUMMARY_ATTRS` are, and an empty table is recognised by its first column.

    Returns
    -------
    Branch

    Raises
    ------
    InvalidFileError
        Anything that breaks the schema (``docs/hdf5.md``).
    """
    ds = cf.dataset(g, "omega", f"{where}/omega", S.REAL_DATA, 1)
    omega = cf.read(ds, f"{where}/omega").astype(float)
    n = omega.shape[0]
    if need is None:
        cds = cf.dataset(g, "coefficients", f"{where}/coefficients", S.REAL_DATA, 2, n)
        coeffs = cf.read(cds, f"{where}/coefficients").astype(float)
    else:   # checked (type, shape, declared size), not read
        cf.dataset(g, "coefficients", f"{where}/coefficients", S.REAL_DATA, 2, n)
        coeffs = np.zeros((n, 0))
    arrays = {}
    for k in cf.names(g, where):
        if k in ("omega", "coefficients") or k in S.TABLES:
            continue
        if not cf.is_dataset(g, k, f"{where}/{k}"):
            if k in S.POINT_DATASETS:
                cf.fail(f"{where}/{k}: a group; expected a dataset")
            continue                     # sub-groups other than the tables are not ours to read
        classes, rank = S.POINT_DATASETS.get(k, (S.OTHER_POINT_CLASSES, S.OTHER_POINT_RANKS))
        data = cf.dataset(g, k, f"{where}/{k}", classes, rank, n)
        if need is not None and k not in need:
            continue
        arr = cf.read(data, f"{where}/{k}")
        arrays[k] = arr.astype(float) if arr.dtype.kind in "iu" else arr
    attrs = _attributes(cf, g, where, n, None if need is None else SUMMARY_ATTRS)
    tables = {t: tab for t in S.TABLES if (tab := _table(cf, g, t, n, where, need is not None)) is not None}
    name = cf.attr(g, "name", S.TEXT, where, default=where.rpartition("/")[2])
    kind = cf.attr(g, "kind", S.STR, where, default="")
    return Branch(name=name, kind=kind, omega=omega, coefficients=coeffs, arrays=arrays, attrs=attrs, **tables)


def read_brief(cf: CheckedFile, g, where: str) -> dict:
    """A one-line description of a branch group: name, kind, points, Omega range, H, p, q, termination.

    Reads ``omega`` and five attributes only (``hbcont info`` of a file with many branches).

    Parameters
    ----------
    cf : CheckedFile
    g : h5py.h5g.GroupID
        The branch group.
    where : str
        Its path, for messages.

    Returns
    -------
    dict
        In the form of :meth:`hbcont.branch.Branch.summary` (without tables and segments).
    """
    omega = cf.read(cf.dataset(g, "omega", f"{where}/omega", S.REAL_DATA, 1), f"{where}/omega").astype(float)
    out = {"name": cf.attr(g, "name", S.TEXT, where, default=where.rpartition("/")[2]),
           "kind": cf.attr(g, "kind", S.STR, where, default=""), "points": int(omega.size),
           "omega_range": [float(np.min(omega)), float(np.max(omega))] if omega.size else None}
    for key in ("harmonics", "p", "q"):
        v = cf.attr(g, key, S.BRANCH_ATTRS[key], where, default=None)
        if v is not None:
            out[key] = v
    term = cf.attr(g, "termination", S.STR, where, default=None)
    if term is not None and term not in _TERMINATIONS:
        cf.fail(f"attribute {where}/.termination: {quote(term)}; expected one of {sorted(_TERMINATIONS)}")
    out["termination"] = term
    return out


def read_branches(cf: CheckedFile, group, where: str, root_config: str, need=None) -> dict:
    """Every branch group of ``group`` (``/branches`` or a case's ``branches``), in file order.

    Parameters
    ----------
    cf : CheckedFile
    group : h5py.Group
    where : str
        Its path, for messages.
    root_config : str
        The ``config`` of a branch that has none of its own.
    need : collection of str, optional
        As for :func:`read_branch`.

    Returns
    -------
    dict
        Name -> Branch.
    """
    out = {}
    for name in cf.names(group, where):
        here = f"{where}/{name}"
        b = read_branch(cf, cf.member(group, name, "group", here), here, need)
        b.attrs.setdefault("config", root_config)
        out[name] = b
    return out


def read_case(cf: CheckedFile, g, where: str, need=None) -> dict:
    """The attributes and branches of one study case group (``/cases/<name>``).

    Parameters
    ----------
    cf : CheckedFile
    g : h5py.Group
    where : str
        Its path, for messages.
    need : collection of str, optional
        As for :func:`read_branch`.

    Returns
    -------
    dict
        ``config``, ``status``, ``error``, ``overrides``, ``seconds`` and ``branches`` (a list).
    """
    out = {"config": cf.attr(g, "config", S.TEXT, where, default=""),
           "status": cf.attr(g, "status", S.STR, where),
           "error": cf.attr(g, "error", S.TEXT, where, default=""),
           "overrides": cf.attr(g, "overrides", S.JSON, where, default={}),
           "seconds": cf.attr(g, "seconds", S.REAL, where, default=0.0)}
    if out["status"] not in S.CHOICES["status"]:
        cf.fail(f"attribute {where}/.status: {quote(out['status'])}; expected one of {list(S.CHOICES['status'])}")
    if not isinstance(out["overrides"], dict):
        cf.fail(f"attribute {where}/.overrides: a JSON {type(out['overrides']).__name__}; expected an object")
    bg = cf.member(g, "branches", "group", f"{where}/branches", required=False)
    out["branches"] = [] if bg is None else list(read_branches(cf, bg, f"{where}/branches", out["config"],
                                                                need).values())
    return out


__all__ = ["read_branch", "read_brief", "read_branches", "read_case", "SUMMARY_DATASETS"]
