"""HDF5 study files: one group per case under ``/cases/<name>/`` (design.md section 4.3).

The branches of each case use the layout of :mod:`hbcont.io.hdf5`; writes are atomic.
"""
from __future__ import annotations

import json
from pathlib import Path

import h5py

from ..branch import validate_name
from ..errors import FileFormatError
from ..parametric.result import CaseResult, StudyResult
from .hdf5 import _check_file, _json_default, _root_attrs, _write_atomically, read_branch, write_branch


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

    return _write_atomically(Path(path), fill)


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
    path = _check_file(path)
    with h5py.File(path, "r") as f:
        return "cases" in f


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
    path = _check_file(path)
    with h5py.File(path, "r") as f:
        if "cases" not in f or not isinstance(f["cases"], h5py.Group):
            raise FileFormatError("/cases", "missing", "not a study file (written by `hbcont study`)")
        cases = {}
        for name, g in f["cases"].items():
            where = f"/cases/{name}"
            if not isinstance(g, h5py.Group):
                raise FileFormatError(where, "a dataset", "must be a group holding one case")
            status = g.attrs.get("status")
            if status not in STUDY_STATUSES:
                raise FileFormatError(f"{where}.status", status, f"must be one of {list(STUDY_STATUSES)}")
            try:
                overrides = json.loads(g.attrs.get("overrides", "{}"))
            except (TypeError, ValueError):
                raise FileFormatError(f"{where}.overrides", "not JSON", "must be a JSON object") from None
            branches = []
            if "branches" in g:
                for bname, bg in g["branches"].items():
                    b = read_branch(bg, f"{where}/branches/{bname}")
                    b.attrs.setdefault("config", str(g.attrs.get("config", "")))
                    branches.append(b)
            cases[name] = CaseResult(name, str(g.attrs.get("config", "")), str(status), str(g.attrs.get("error", "")),
                                     branches, overrides if isinstance(overrides, dict) else {},
                                     float(g.attrs.get("seconds", 0.0)))
        return StudyResult(cases, str(f.attrs.get("config", "")))
