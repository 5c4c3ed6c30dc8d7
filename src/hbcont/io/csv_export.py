"""CSV export of branches (``hbcont export OUT.h5 --csv DIR``) for spreadsheets and MATLAB.

One CSV per branch: a header line, then one row per point with ``omega``, every stored
per-point quantity (``amplitude``, ``peak``, ``E_k``, ``P_in``, ``P_a``, ..., in the
branch's own nondimensional scaling, as in the HDF5 file), ``stable`` (1/0, empty where
stability was not computed), ``max_abs_multiplier`` where multipliers are stored, and the
harmonic coefficients ``x0, x1, ...`` (their ordering is in docs/hdf5.md).  The special-point
tables (folds, bifurcations, jumps, cusps) go beside it as ``<branch>.<table>.csv``.
The HDF5 file stays the source of truth: attributes (config, options, scales) are not exported.
Each file is written to a temporary name and renamed, so a reader never sees half a file.
"""
from __future__ import annotations

import csv
import os
import re
from pathlib import Path

import numpy as np

from ..branch import Branch

#: characters kept in file names; others (spaces, commas of study case names) become "_"
_UNSAFE = re.compile(r"[^A-Za-z0-9._=+-]")
#: the quantities a reader looks for first, in this order; other stored arrays follow alphabetically
FIRST_COLUMNS = ("amplitude", "peak", "E_k", "P_in", "P_a", "P_fluid", "balance", "P_e_peak", "P_a_peak",
                 "e_k_peak", "force_peak", "param_value", "subharmonic_amplitude")
#: digits written for floats (round trip of a double)
FLOAT_FORMAT = "{:.17g}"


def safe_stem(name: str) -> str:
    """A file-name stem for a branch (or ``"<case> <branch>"``) name.

    Parameters
    ----------
    name : str

    Returns
    -------
    str
        ``name`` with every character outside ``[A-Za-z0-9._=+-]`` replaced by ``_``.
    """
    return _UNSAFE.sub("_", name) or "branch"


def _cell(v) -> str:
    if isinstance(v, (bool, np.bool_)):
        return "1" if v else "0"
    if isinstance(v, (float, np.floating)):
        return "" if np.isnan(v) else FLOAT_FORMAT.format(float(v))
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    return str(v)


def _write_csv(path: Path, header, rows) -> Path:
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    with open(tmp, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for row in rows:
            w.writerow([_cell(v) for v in row])
    os.replace(tmp, path)
    return path


def branch_columns(branch: Branch) -> dict:
    """The per-point columns of a branch, in export order.

    Parameters
    ----------
    branch : Branch

    Returns
    -------
    dict
        Column name -> (n,) array: ``omega``, every 1-D per-point array but ``stable``,
        ``stable``, ``max_abs_multiplier``, then ``x0, x1, ...``.
    """
    n = len(branch)
    cols = {"omega": np.asarray(branch.omega, dtype=float)}
    order = [k for k in FIRST_COLUMNS if k in branch.arrays] + sorted(k for k in branch.arrays
                                                                      if k not in FIRST_COLUMNS)
    for key in order:
        v = branch.arrays[key]
        if key in ("stable", "multipliers") or v is None:
            continue
        v = np.asarray(v)
        if v.ndim == 1 and len(v) == n and v.dtype.kind in "fiub":
            cols[key] = v
    if branch.stable is not None:
        cols["stable"] = np.asarray(branch.stable, dtype=bool)
    mu = branch.arrays.get("multipliers")
    if mu is not None and np.ndim(mu) == 2 and len(mu) == n and np.shape(mu)[1]:
        with np.errstate(invalid="ignore"):
            cols["max_abs_multiplier"] = np.nanmax(np.abs(mu), axis=1) if np.isfinite(np.abs(mu)).any() \
                else np.full(n, np.nan)
    coeffs = np.asarray(branch.coefficients, dtype=float).reshape(n, -1)
    for k in range(coeffs.shape[1]):
        cols[f"x{k}"] = coeffs[:, k]
    return cols


def export_branch(branch: Branch, folder, stem: str | None = None) -> list:
    """Write one branch (and its non-empty special-point tables) as CSV files in ``folder``.

    Parameters
    ----------
    branch : Branch
    folder : str or Path
        Created if missing.
    stem : str, optional
        File-name stem (default :func:`safe_stem` of the branch name).

    Returns
    -------
    list of Path
        The files written, the point table first.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    stem = stem or safe_stem(branch.name)
    cols = branch_columns(branch)
    written = [_write_csv(folder / f"{stem}.csv", list(cols), zip(*cols.values()))]
    for tname in ("folds", "bifurcations", "jumps", "cusps"):
        table = getattr(branch, tname)
        if len(table):
            c = table.columns
            written.append(_write_csv(folder / f"{stem}.{tname}.csv", list(c), zip(*c.values())))
    return written


def export_csv(branches: dict, folder) -> list:
    """Write every branch of ``branches`` (name -> Branch) as CSV into ``folder``.

    Parameters
    ----------
    branches : dict
        Name -> Branch (a study file's as ``"<case> <branch>"``).
    folder : str or Path

    Returns
    -------
    list of Path
        Every file written.

    Raises
    ------
    ValueError
        When two names map to the same file name.
    """
    stems = {name: safe_stem(name) for name in branches}
    if len(set(stems.values())) != len(stems):
        raise ValueError(f"branch names collide as file names: {sorted(stems.values())}")
    out = []
    for name, b in branches.items():
        out.extend(export_branch(b, folder, stems[name]))
    return out


__all__ = ["export_csv", "export_branch", "branch_columns", "safe_stem"]
