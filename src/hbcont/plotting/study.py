"""Figures of many branches at once: a parameter study (one curve per case) and fold curves in (Omega, parameter)."""
from __future__ import annotations

import numpy as np

from .figures import plot_branches
from .labels import frequency_label

#: the colour map of study cases (ordered cases get ordered colours)
CASE_CMAP = "viridis"
CUSP_MARKER = "*"


def plot_study(cases: dict, quantity="amplitude", *, db: bool = False, zoom: bool = False, title=None):
    """One curve per case of a study, a legend of the cases and one of the marks.

    Parameters
    ----------
    cases : dict
        Case name -> Branch (its first branch), in study order; or a
        :class:`~hbcont.parametric.result.StudyResult`.
    quantity : str or list of str
        One panel per quantity.
    db : bool
    zoom : bool
        Zoom panels on the jump regions.
    title : str, optional

    Returns
    -------
    (fig, axes)
    """
    import matplotlib

    from ..parametric.result import StudyResult
    if isinstance(cases, StudyResult):   # its cases' first branches
        cases = {n: c.branches[0] for n, c in cases.cases.items() if c.branches}
    names = list(cases)
    cmap = matplotlib.colormaps[CASE_CMAP]
    colors = [cmap(x) for x in np.linspace(0.0, 0.9, max(len(names), 1))]
    return plot_branches(list(cases.values()), quantity, db=db, zoom=zoom, title=title, colors=colors,
                         labels=names)


def plot_fold_curves(curves, *, ax=None, title=None):
    """Fold curves in the (Omega, parameter) plane, their cusps marked: where a jump region opens or closes.

    Between the two fold curves that meet in a cusp the response has several solutions (a jump
    region); beyond the cusp it has one.

    Parameters
    ----------
    curves : list or dict of Branch
        Branches of kind ``"fold-curve"`` (:func:`hbcont.fold_curves`).
    ax : matplotlib Axes, optional
    title : str, optional

    Returns
    -------
    (fig, ax)

    Raises
    ------
    ValueError
        When a branch is not a fold curve.
    """
    import matplotlib.pyplot as plt

    items = list(curves.values()) if isinstance(curves, dict) else list(curves)
    bad = [b.name for b in items if b.kind != "fold-curve"]
    if bad or not items:
        raise ValueError(f"not fold curves: {bad or 'none given'} (hbcont folds writes them)")
    fig, ax = (plt.subplots(figsize=(7.5, 4.8)) if ax is None else (ax.figure, ax))
    cusp_label = "cusp (the jump region closes)"
    for b in items:
        line, = ax.plot(b.omega, b.arrays["param_value"], lw=1.4, label=b.name)
        if len(b.cusps):
            ax.plot(b.cusps.omega, b.cusps.param_value, CUSP_MARKER, ms=11, color=line.get_color(), mec="k",
                    label=cusp_label)
            cusp_label = None
            for w, v in zip(b.cusps.omega, b.cusps.param_value):
                ax.annotate(f"{v:.4g}", (w, v), textcoords="offset points", xytext=(6, 4), fontsize=7)
    param = items[0].attrs.get("param", "parameter")
    if items[0].attrs.get("log_param"):
        ax.set_yscale("log")
    ax.set_xlabel(frequency_label(items[0]))
    ax.set_ylabel(f"{param} (config units)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, title="fold curves", title_fontsize=7)
    ax.set_title(title or f"Folds in (Omega, {param}): several solutions between the curves of a pair", fontsize=9)
    return fig, ax


__all__ = ["plot_study", "plot_fold_curves"]
