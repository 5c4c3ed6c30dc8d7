"""What ``hbcont info`` shows: a file's root attributes and a summary of every branch and case, read in one pass.

Only what the description needs is read (:func:`hbcont.io.reader.read_branch` with
``need``): neither the coefficients nor the multipliers nor the config texts.  A file
with more than :data:`FULL_LIMIT` branches (counting those of the study cases) is
described one line per branch (:func:`hbcont.io.reader.read_brief`: ``omega`` and a few
attributes each), so that ``hbcont info`` on 2000 branches takes seconds; ``full=True``
asks for every summary anyway.
"""
from __future__ import annotations

from ..errors import quote
from . import schema as S
from .reader import SUMMARY_DATASETS, read_branch, read_brief
from .validate import CheckedFile

#: files with more branches than this are described one line per branch (unless ``full``)
FULL_LIMIT = 100


def _summaries(cf: CheckedFile, group, where: str, brief: bool) -> list:
    out = []
    for name in cf.names(group, where):
        here = f"{where}/{name}"
        g = cf.member(group, name, "group", here)
        out.append(read_brief(cf, g, here) if brief else read_branch(cf, g, here, SUMMARY_DATASETS).summary())
    return out


def _case_groups(cf: CheckedFile):
    cases = cf.member(cf.root, "cases", "group", "/cases", required=False)
    if cases is None:
        return []
    out = []
    for name in cf.names(cases, "/cases"):
        where = f"/cases/{name}"
        g = cf.member(cases, name, "group", where)
        out.append((name, where, g, cf.member(g, "branches", "group", f"{where}/branches", required=False)))
    return out


def describe(path, full: bool | None = None) -> dict:
    """Root attributes, branch summaries and (for a study file) case summaries of an hbcont file.

    Parameters
    ----------
    path : str or Path
    full : bool, optional
        True: every branch's full summary (:meth:`hbcont.branch.Branch.summary`); False: one
        line each; None (default): full up to :data:`FULL_LIMIT` branches.

    Returns
    -------
    dict
        ``file``, the root attributes (not ``config``), ``brief`` (bool), ``branches`` (list of
        summaries) and, for a study file, ``cases`` (name, status, error, overrides, seconds,
        branches).

    Raises
    ------
    FileFormatError
        Not an hbcont file, or one that breaks the schema.
    """
    with CheckedFile(path) as cf:
        info = {k: cf.attr(cf.root, k, S.ROOT_ATTRS.get(k, S.SCALAR), "/") for k in cf.attr_names(cf.root, "/")
                if k != "config"}
        cf.attr_type(cf.root, "config", S.TEXT, "/")
        cases = _case_groups(cf)
        total = len(cf.names(cf.branches, "/branches")) + sum(len(cf.names(bg, f"{w}/branches"))
                                                             for _, w, _, bg in cases if bg is not None)
        brief = total > FULL_LIMIT if full is None else not full
        data = {"file": str(path), **info, "brief": brief,
                "branches": _summaries(cf, cf.branches, "/branches", brief)}
        if cf.link_type(cf.root, "cases") is not None:
            data["cases"] = []
            for name, where, g, bg in cases:
                case = {"name": name, "status": cf.attr(g, "status", S.STR, where),
                        "error": cf.attr(g, "error", S.TEXT, where, default=""),
                        "overrides": cf.attr(g, "overrides", S.JSON, where, default={}),
                        "seconds": cf.attr(g, "seconds", S.REAL, where, default=0.0),
                        "branches": [] if bg is None else _summaries(cf, bg, f"{where}/branches", brief)}
                if not isinstance(case["overrides"], dict):
                    cf.fail(f"attribute {where}/.overrides: a JSON {type(case['overrides']).__name__}; expected an object")
                if case["status"] not in S.CHOICES["status"]:
                    cf.fail(f"attribute {where}/.status: {quote(case['status'])}; expected one of "
                            f"{list(S.CHOICES['status'])}")
                data["cases"].append(case)
    return data


__all__ = ["FULL_LIMIT", "describe"]
