"""Sweep jumps: the table of a naive sweep's jumps, and each jump matched to the nearest located fold."""
from __future__ import annotations

import numpy as np

from ..table import Table


def jump_table(jumps, branch_amp) -> Table:
    """The jumps of a natural-parameter sweep as a Table.

    Parameters
    ----------
    jumps : list of SweepJump
        The records of :func:`hbcont.continuation.sweep.natural_sweep`.
    branch_amp : (n,) array
        The sweep branch's amplitudes (one per point).

    Returns
    -------
    Table
        Columns ``omega_before``, ``omega_after``, ``amplitude_before``,
        ``amplitude_after`` (from ``branch_amp``), ``index`` (first point after
        the jump) and ``cause``; empty columns when there is no jump.
    """
    if not jumps:
        return Table.empty("omega_before", "omega_after", "amplitude_before", "amplitude_after", "index", "cause",
                           dtypes={"index": int, "cause": object})
    idx = np.array([j.index for j in jumps], dtype=int)
    return Table(omega_before=np.array([j.lam_before for j in jumps]),
                 omega_after=np.array([j.lam_after for j in jumps]),
                 amplitude_before=branch_amp[idx - 1], amplitude_after=branch_amp[idx], index=idx,
                 cause=np.array([j.cause for j in jumps], dtype=object))


def match_jumps(jumps: Table, folds: Table) -> Table:
    """Add the nearest located fold to each sweep jump.

    Ties in distance go to the fold nearest the step's middle.

    Parameters
    ----------
    jumps : Table
        A sweep's jump table (``omega_before``, ``omega_after``, ...).
    folds : Table
        A continuation branch's folds (``omega``).

    Returns
    -------
    Table
        The jump columns plus ``nearest_fold`` (Omega of the nearest located
        fold; nan without folds), ``fold_distance`` (0 when the fold lies inside
        the jump step, else its distance from the step) and ``within_step`` (bool).
    """
    cols = jumps.columns
    n = len(jumps)
    nearest = np.full(n, np.nan)
    dist = np.full(n, np.nan)
    for i in range(n):
        a, b = sorted((cols["omega_before"][i], cols["omega_after"][i]))
        if len(folds):
            d = np.maximum(0.0, np.maximum(a - folds.omega, folds.omega - b))
            mid = np.abs(folds.omega - 0.5 * (a + b))
            j = int(np.lexsort((mid, d))[0])
            nearest[i] = folds.omega[j]
            dist[i] = d[j]
    cols.update(nearest_fold=nearest, fold_distance=dist, within_step=(dist == 0))
    return Table(**cols)


__all__ = ["jump_table", "match_jumps"]
