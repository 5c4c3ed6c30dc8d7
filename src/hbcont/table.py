"""A table of special points: named columns of equal length (``branch.folds.omega``).

:class:`Table` holds the special-point tables of a :class:`~hbcont.branch.Branch`
(folds, bifurcations, jumps, cusps, landings) and the jump tables of sweeps and ramps; the
empty tables here give each kind its columns (``docs/hdf5.md`` section 6).
"""
from __future__ import annotations

import numpy as np


class Table:
    """Columns of equal length with attribute access (``folds.omega``).

    Parameters
    ----------
    **columns : array_like
        One 1-D column per name, all of the same length (a scalar is a column of one row);
        stored with ``np.asarray`` (an array is not copied).

    Raises
    ------
    ValueError
        When the columns differ in length.
    """

    def __init__(self, **columns):
        lengths = {len(np.atleast_1d(v)) for v in columns.values()}
        if len(lengths) > 1:
            raise ValueError(f"table columns differ in length: { {k: len(v) for k, v in columns.items()} }")
        self._columns = {k: np.atleast_1d(np.asarray(v)) for k, v in columns.items()}

    @classmethod
    def empty(cls, *names, dtypes=None):
        """A table of no rows with the columns ``names``.

        Parameters
        ----------
        *names : str
            Column names, in order.
        dtypes : dict, optional
            ``{name: dtype}`` for the columns that are not float (e.g. ``{"index": int}``).

        Returns
        -------
        Table
        """
        dtypes = dtypes or {}
        return cls(**{n: np.zeros(0, dtype=dtypes.get(n, float)) for n in names})

    def __getattr__(self, name):
        cols = self.__dict__.get("_columns", {})
        if name in cols:
            return cols[name]
        raise AttributeError(name)

    def __len__(self):
        return len(next(iter(self._columns.values()))) if self._columns else 0

    @property
    def columns(self) -> dict:
        """``{name: (n,) array}``: a new dict of the column arrays themselves (not copies)."""
        return dict(self._columns)

    def rows(self):
        """The rows in order, each as ``{name: value}``.

        Yields
        ------
        dict
            One row; numpy scalars converted to Python scalars (``.item()``).
        """
        names = list(self._columns)
        for i in range(len(self)):
            yield {n: self._columns[n][i].item() if hasattr(self._columns[n][i], "item")
                   else self._columns[n][i] for n in names}

    def __repr__(self):
        return f"Table({', '.join(self._columns)}; {len(self)} rows)"


def _folds_empty():
    """No folds: the columns of ``Branch.folds``."""
    return Table.empty("omega", "amplitude", "index", "precision", "status", dtypes={"index": int, "status": object})


def _bif_empty():
    """No bifurcations: the columns of ``Branch.bifurcations``."""
    return Table.empty("omega", "amplitude", "index", "kind", "status", "precision",
                       dtypes={"index": int, "kind": object, "status": object})


def _cusps_empty():
    """No cusps: the columns of ``Branch.cusps`` (fold curves)."""
    return Table.empty("param_value", "omega", "amplitude", "index", "precision", "status",
                       dtypes={"index": int, "status": object})


def _jumps_empty():
    """No jumps: the columns of ``Branch.jumps`` (sweeps)."""
    return Table.empty("omega_before", "omega_after", "amplitude_before", "amplitude_after",
                       "index", "cause", dtypes={"index": int, "cause": object})


def _landings_empty():
    """No landings: the columns of ``Branch.landings`` (:mod:`hbcont.analyses.landings`)."""
    return Table.empty("omega", "from_kind", "period", "kind", "amplitude", "peak", "E_k", "P_in", "branch",
                       "index", "branch_index", "omega_landed",
                       dtypes={"from_kind": object, "period": int, "kind": object, "branch": object, "index": int,
                               "branch_index": int})


#: the special-point tables of a branch, in storage order
TABLES = ("folds", "bifurcations", "jumps", "cusps", "landings")


def _cat(t1, t2, shift):
    """The rows of ``t2`` after those of ``t1`` (the columns of ``t1``; ``t2``'s ``index`` shifted by ``shift``)."""
    cols = {}
    for c, v in t1.columns.items():
        w = t2.columns.get(c, np.zeros(0, v.dtype))
        cols[c] = np.concatenate([v, w + shift if c == "index" else w])
    return Table(**cols)


def _rows_between(table: Table, lo: int, hi: int) -> Table:
    """The rows of a special-point table with lo <= index < hi, indices shifted by -lo."""
    cols = table.columns
    if "index" not in cols:
        return table
    idx = np.asarray(cols["index"], dtype=int)
    keep = (idx >= lo) & (idx < hi)
    return Table(**{c: (v[keep] - lo if c == "index" else v[keep]) for c, v in cols.items()})
