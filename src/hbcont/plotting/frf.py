"""Response and power-flow spectra of one branch against Omega.

:func:`plot_branch` takes a branch (and an optional ``ax``), never opens files, and returns
``(fig, ax)``.  The style follows the branch's kind and the marks of :mod:`hbcont.plotting.marks`:
a continuation (or any branch of solutions) is drawn stable solid and unstable dashed (without
stability information the segments between folds alternate), its folds and bifurcations
marked; a sweep as its points with arrows at its jumps; a ramp as a thin dotted envelope; a
time-domain steady state as a star.  Labels and units come from the model
(:mod:`hbcont.plotting.labels`).
"""
from __future__ import annotations

import numpy as np

from .labels import DB_REF_W, QUANTITIES, frequency_label, values  # noqa: F401  (DB_REF_W, QUANTITIES re-exported)
from .marks import BIFURCATION_MARKERS, FOLD_MARKER, RAMP_STYLES, SWEEP_STYLES, TIMESIM_MARKER


def values_at_folds(branch, quantity, db):
    """The values of ``quantity`` at the located folds (the stored fold amplitudes for ``"amplitude"``).

    Parameters
    ----------
    branch : Branch
    quantity : str
    db : bool

    Returns
    -------
    array
    """
    if quantity == "amplitude":
        y = np.asarray(branch.folds.amplitude, dtype=float)
        return 20.0 * np.log10(y) if db else y
    y, _ = values(branch, quantity, db)
    return y[np.clip(np.asarray(branch.folds.index, dtype=int), 0, len(y) - 1)]


def _segments(branch):
    """(start, stop, stable) index ranges: by stability, else split at folds; never across pieces."""
    out = []
    starts = sorted(set(branch.piece_starts()) | {0}) + [len(branch)]
    for a, b in zip(starts[:-1], starts[1:]):
        out.extend((a + s, a + e, st) for s, e, st in _piece_segments(branch, a, b))
    return out


def _piece_segments(branch, lo, hi):
    """Segments of points lo..hi-1 of one connected piece, indices relative to lo."""
    n = hi - lo
    if branch.stable is not None:
        st = np.asarray(branch.stable, dtype=bool)[lo:hi]
        cuts = np.nonzero(st[1:] != st[:-1])[0] + 1
        edges = np.concatenate([[0], cuts, [n]])
        # overlap by one point so the line is continuous
        return [(max(a - 1, 0), b, bool(st[a])) for a, b in zip(edges[:-1], edges[1:])]
    idx = np.sort(np.asarray(branch.folds.index, dtype=int)) if len(branch.folds) else np.array([], int)
    idx = idx[(idx > lo) & (idx < hi)] - lo
    edges = np.concatenate([[0], idx, [n]])
    return [(max(a - 1, 0), b, i % 2 == 0) for i, (a, b) in enumerate(zip(edges[:-1], edges[1:]))]



def _solution_lines(ax, branch, w, y, color, label, line_kw):
    """Stable segments solid, unstable dashed (one legend entry for the branch)."""
    styles = (line_kw.pop("linestyle", line_kw.pop("ls", "-")), line_kw.pop("unstable_linestyle", "--"))
    first = True
    for a, b, solid in _segments(branch):
        ax.plot(w[a:b], y[a:b], linestyle=styles[0] if solid else styles[1], color=color,
                label=label if first else None, **line_kw)
        first = False


def _special_points(ax, branch, quantity, db, w, y, color, mark_folds):
    """Folds (open circles) and the other bifurcations (their markers) at their points."""
    if mark_folds and len(branch.folds):
        ax.plot(branch.folds.omega, values_at_folds(branch, quantity, db), FOLD_MARKER, color=color, ms=5,
                mfc="white", mew=1.2, zorder=3)
    for kind, marker in BIFURCATION_MARKERS.items():
        rows = [r for r in branch.bifurcations.rows() if r["kind"] == kind]
        if rows:
            bi = np.clip(np.array([int(r["index"]) for r in rows]), 0, len(w) - 1)
            ax.plot(w[bi], y[bi], marker, color=color, ms=6, mfc="none", mew=1.5, zorder=3)


def _jump_arrows(ax, branch, w, y, color):
    for row in branch.jumps.rows():
        i = int(row["index"])
        if 0 < i < len(w):
            ax.annotate("", xy=(w[i], y[i]), xytext=(w[i - 1], y[i - 1]),
                        arrowprops=dict(arrowstyle="-|>", color=color, lw=1.2, mutation_scale=10))


def plot_branch(branch, quantity: str = "amplitude", *, db: bool = False, ax=None, label=None, color=None,
                log=None, mark_folds: bool = True, label_bifurcations: bool = False, **line_kw):
    """Plot one branch against Omega, in the style of its kind (see the module docstring).

    Parameters
    ----------
    branch : Branch
    quantity : str
        ``"amplitude"``, ``"peak"``, ``"E_k"``, ``"P_in"`` or ``"P_a"`` (:data:`QUANTITIES`).
    db : bool
        Decibels: the ship's powers in dB re 1e-12 W, amplitude and peak 20 log10, E_k 10 log10
        (:func:`~hbcont.plotting.labels.values`).
    ax : matplotlib Axes, optional
        Draw into it (default: a new figure).
    label : str, optional
        Legend label of the branch (default the branch name).
    color : optional
        Colour (default the next colour of the axes; sweeps and ramps have their own).
    log : bool, optional
        Logarithmic y axis (default: for positive non-dB values).
    mark_folds : bool
        Draw the folds (default True).
    label_bifurcations : bool
        Kept for compatibility: the marks are explained by :func:`hbcont.plotting.marks.mark_legend`.
    **line_kw
        ``linestyle`` (default solid), ``unstable_linestyle`` (default dashed)
        and further keywords of ``Axes.plot``.

    Returns
    -------
    (fig, ax)
    """
    import matplotlib.pyplot as plt

    fig, ax = (plt.subplots(figsize=(7, 4.2)) if ax is None else (ax.figure, ax))
    y, ylabel = values(branch, quantity, db)
    w = np.asarray(branch.omega)
    label = label or branch.name
    if branch.kind in SWEEP_STYLES:
        marker, default, _ = SWEEP_STYLES[branch.kind]
        color = color or default
        ax.plot(w, y, marker, ms=2.5, color=color, alpha=0.55, lw=0, label=label, zorder=1.5)
    elif branch.kind in RAMP_STYLES:
        color = color or RAMP_STYLES[branch.kind][0]
        ax.plot(w, y, ":", color=color, lw=line_kw.get("lw", 1.0), label=label)
    elif branch.kind == "timesim":
        color = color or ax._get_lines.get_next_color()
        ax.plot(w, y, TIMESIM_MARKER, color=color, ms=9, label=label)
    else:
        color = color or ax._get_lines.get_next_color()
        _solution_lines(ax, branch, w, y, color, label, dict(line_kw))
        _special_points(ax, branch, quantity, db, w, y, color, mark_folds)
    _jump_arrows(ax, branch, w, y, color)
    if log is None:
        log = not db
    finite = np.asarray(y)[np.isfinite(y)]
    if log and finite.size and np.all(finite > 0):
        ax.set_yscale("log")
    ax.set_xlabel(frequency_label(branch))
    ax.set_ylabel(ylabel)
    ax.grid(True, which="major", alpha=0.3)
    return fig, ax


__all__ = ["plot_branch", "values", "values_at_folds", "BIFURCATION_MARKERS", "QUANTITIES", "DB_REF_W"]
