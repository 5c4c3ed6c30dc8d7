"""What a branch stores about grazing points: per-point margins and marks, and the table of grazing points.

For a system with force laws of exponent < 1 (``system.grazing_monitors()`` not empty) a
continuation branch gets

* ``grazing_margin`` (n, L): the signed margin of every monitored law at every point
  (s > 0: the law's signal has a valley of |u| at s of its maximum without crossing zero;
  s < 0: a peak of |u|; a grazing point is where s passes through zero);
* ``grazing`` (n,) bool: the point is next to a grazing point (|s| < ``GrazingOptions.flag``
  for some law, or it is one of the two points inserted next to a located grazing point, or one
  of the two points of a step across a grazing point that was only bracketed);
* ``attrs["grazing"]``: the table of grazing points crossed, a dict of equal-length columns
  (:func:`grazing_table` turns it into a :class:`~hbcont.branch.Table`; stored as JSON in HDF5):
  ``omega``, ``law``, ``status``, ``margin_before``, ``margin_after``, ``omega_before``,
  ``omega_after``, ``index`` (of the first of the two inserted points, -1 if none), ``solves``,
  ``pairs``, ``zeros_before``, ``zeros_after``;
* ``attrs["grazing_laws"]``: the names of the columns of ``grazing_margin``.
"""
from __future__ import annotations

import numpy as np

from ..branch import Table

#: the columns of the grazing table, in order
COLUMNS = ("omega", "law", "status", "margin_before", "margin_after", "omega_before", "omega_after", "index",
           "solves", "pairs", "zeros_before", "zeros_after")


def _index_of(lam, xs, point) -> int:
    """Index of the stored point equal to ``point = (x, lam, s)`` (-1 if absent)."""
    if point is None:
        return -1
    for i in np.flatnonzero(np.asarray(lam) == point[1]):
        if np.array_equal(np.asarray(xs[i]), np.asarray(point[0])):
            return int(i)
    return -1


def grazing_columns(events, lam, xs) -> dict:
    """The grazing table of a branch's events as a dict of lists (JSON-friendly).

    Parameters
    ----------
    events : list of GrazingEvent
        From :attr:`ContinuationResult.grazing`.
    lam : (n,) array
        The branch's parameters.
    xs : sequence of arrays
        Its points.

    Returns
    -------
    dict
        One list per name of :data:`COLUMNS`.
    """
    out = {c: [] for c in COLUMNS}
    for e in sorted(events, key=lambda e: e.omega):
        lo, hi = e.lo, e.hi
        row = {"omega": e.omega, "law": e.law, "status": e.status,
               "margin_before": lo[2] if lo else float("nan"), "margin_after": hi[2] if hi else float("nan"),
               "omega_before": lo[1] if lo else e.lam_before, "omega_after": hi[1] if hi else e.lam_after,
               "index": _index_of(lam, xs, lo) if e.status == "located" else -1, "solves": e.solves,
               "pairs": e.pairs, "zeros_before": e.count_before, "zeros_after": e.count_after}
        for c in COLUMNS:
            out[c].append(float(row[c]) if isinstance(row[c], (float, np.floating)) else row[c])
    return out


def grazing_arrays(monitors, lam, xs, events, flag: float) -> dict:
    """Per-point ``grazing_margin`` (n, L) and ``grazing`` (n,) of a branch.

    Parameters
    ----------
    monitors : list of GrazingMonitor
    lam : (n,) array
    xs : sequence of (n_unknowns,) arrays
    events : list of GrazingEvent
    flag : float
        ``GrazingOptions.flag``.

    Returns
    -------
    dict of arrays
    """
    lam = np.asarray(lam, dtype=float)
    margins = np.array([[m.margin(x, w)[0] for m in monitors] for x, w in zip(xs, lam)], dtype=float)
    margins = margins.reshape(len(lam), len(monitors))
    near = np.any(np.abs(margins) < flag, axis=1)
    for e in events:
        if e.status != "located":          # only bracketed: the two points of its step are marked
            near |= np.isin(lam, [e.lam_before, e.lam_after])
        for i in (_index_of(lam, xs, e.lo), _index_of(lam, xs, e.hi)) if e.status == "located" else ():
            if i >= 0:                     # the two inserted points (one may have no extremum: near-triple zero)
                near[i] = True
    return {"grazing_margin": margins, "grazing": near}


def grazing_table(branch) -> Table:
    """The grazing points crossed by a branch (``branch.attrs["grazing"]``) as a :class:`~hbcont.branch.Table`.

    Parameters
    ----------
    branch : Branch

    Returns
    -------
    Table
        Empty (no columns) when the branch has no grazing table.

    Examples
    --------
    >>> from hbcont.branch import Branch
    >>> from hbcont.postprocess.grazing import grazing_table
    >>> b = Branch("b", "continuation", [1.0], [[0.0]], attrs={"grazing": {"omega": [1.08], "law": ["spring"]}})
    >>> t = grazing_table(b)
    >>> len(t), t.law.tolist()
    (1, ['spring'])
    """
    cols = branch.attrs.get("grazing") or {}
    out = {}
    for c, v in cols.items():
        arr = np.asarray(v)
        out[c] = arr.astype(object) if arr.dtype.kind in "US" else arr
    return Table(**out)


__all__ = ["COLUMNS", "grazing_columns", "grazing_arrays", "grazing_table"]
