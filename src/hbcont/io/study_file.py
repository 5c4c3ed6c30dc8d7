"""HDF5 study files: one group per case under ``/cases/<name>/`` (design.md section 4.3).

The branches of each case use the layout of :mod:`hbcont.io.hdf5`; writes are atomic.
"""
from __future__ import annotations

import json
from pathlib import Path

from ..branch import validate_name
from ..checks import path_like
from ..errors import FileFormatError, InputError
from ..parametric.result import CaseResult, StudyResult
from .hdf5 import _json_default, _root_attrs, write_branch
from .reader import read_case
from .safe_write import locked, write_atomically
from .schema import ROOT_ATTRS
from .validate import CheckedFile


# ------------------------------------------------------------------ studies
STUDY_STATUSES = ("done", "failed")


def save_study(result, path) -> Path:
    """Write a :class:`hbcont.parametric.result.StudyResult` atomically: one group per case under ``/cases/<name>/``.

    Each case group has the attributes ``config`` (its TOML text), ``status`` ("done" or
    "failed"), ``error`` (the message), ``overrides`` (JSON: the study values of the case) and
    ``seconds``, and its branches under ``branches/`` in the usual layout.  The root has the
    usual attributes (``config`` holds the study file's text, ``kind = "study"``) and an
    empty ``/branches`` group.

    Parameters
    ----------
    result : StudyResult
    path : str or Path
        The file (replaced if it exists).

    Returns
    -------
    Path

    Raises
    ------
    InputError
        A case or branch name that is not a valid group name.
    """
    if not isinstance(result, StudyResult):
        raise InputError("result", type(result).__name__, "pass a StudyResult (what hbcont.study returns)")
    path = path_like("path", path)
    for name, case in result.cases.items():
        validate_name(name)
        for b in case.branches:
            validate_name(b.name)

    def fill(f):
        _root_attrs(f, result.text or "")
        f.attrs["kind"] = "study"
        f.create_group("branches", track_order=True)
        cases = f.create_group("cases", track_order=True)
        for name, case in result.cases.items():
            validate_name(name)
            g = cases.create_group(name, track_order=True)
            g.attrs["config"] = case.config_text
            g.attrs["status"] = case.status
            g.attrs["error"] = case.error or ""
            g.attrs["overrides"] = json.dumps(case.overrides, default=_json_default)
            g.attrs["seconds"] = float(case.seconds)
            bg = g.create_group("branches", track_order=True)
            for b in case.branches:
                validate_name(b.name)
                write_branch(bg.create_group(b.name), b)

    with locked(path):
        return write_atomically(path, fill)


def is_study_file(path) -> bool:
    """True when ``path`` is an hbcont file with a ``/cases`` group (written by :func:`save_study`).

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    bool

    Raises
    ------
    FileFormatError
        Not an hbcont file.
    """
    with CheckedFile(path) as cf:
        return cf.link_type(cf.root, "cases") is not None


def load_study(path):
    """Read a study file back into a :class:`hbcont.parametric.result.StudyResult` (cases in file order).

    Parameters
    ----------
    path : str or Path
        A file written by :func:`save_study`.

    Returns
    -------
    StudyResult

    Raises
    ------
    FileFormatError
        Not an hbcont file, not a study file, or a case with a bad status or
        malformed attributes.
    """
    return read_study(path)


def read_study(path, need=None):
    """:func:`load_study`, reading only the per-point datasets in ``need`` (default: all).

    Parameters
    ----------
    path : str or Path
    need : collection of str, optional
        See :func:`hbcont.io.reader.read_branch`.

    Returns
    -------
    StudyResult

    Raises
    ------
    FileFormatError
        Not an hbcont file, not a study file, or a file that breaks the schema.
    """
    with CheckedFile(path) as cf:
        if cf.link_type(cf.root, "cases") is None:
            raise FileFormatError("/cases", "missing", "not a study file (written by `hbcont study`)")
        group = cf.member(cf.root, "cases", "group", "/cases")
        cases = {}
        for name in cf.names(group, "/cases"):
            where = f"/cases/{name}"
            c = read_case(cf, cf.member(group, name, "group", where), where, need)
            cases[name] = CaseResult(name, c["config"], c["status"], c["error"], c["branches"], c["overrides"],
                                     c["seconds"])
        return StudyResult(cases, cf.attr(cf.root, "config", ROOT_ATTRS["config"], "/", default=""))
