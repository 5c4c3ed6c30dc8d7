"""The picture users come for: the full branch with the naive sweeps overlaid."""
from __future__ import annotations

import numpy as np

from .figures import plot_branches
from .labels import values


def plot_comparison(branches: dict, quantity: str = "amplitude", *, db: bool = False, zoom: bool = False, ax=None,
                    title=None):
    """The continuation branch with the naive sweeps overlaid (black line, red up / blue down sweep points).

    The continuation is drawn stable solid / unstable dashed with its folds and bifurcations
    marked; the sweeps as their points, with arrows at their jumps; a legend explains every mark.

    Parameters
    ----------
    branches : dict
        A ``"continuation"`` branch and any ``"sweep-..."`` branches (as :func:`hbcont.compare` returns).
    quantity : str
        ``"amplitude"``, ``"peak"``, ``"E_k"``, ``"P_in"`` or ``"P_a"``.
    db : bool
        Decibels (the ship's powers in dB re 1e-12 W).
    zoom : bool
        Add a panel per jump region (:func:`hbcont.plotting.figures.zoom_regions`).
    ax : matplotlib Axes, optional
        Draw into it (default: a new figure; no zoom panels then).
    title : str, optional

    Returns
    -------
    (fig, ax)
        ``ax`` the main panel (a list of panels with ``zoom``).
    """
    items = [branches[k] for k in branches if not k.startswith("sweep")] + \
            [branches[k] for k in branches if k.startswith("sweep")]
    colors = ["k" if not b.kind.startswith("sweep") and i == 0 else None for i, b in enumerate(items)]
    fig, axes = plot_branches(items, quantity, db=db, zoom=zoom, title=title, colors=colors, ax=ax)
    cont = branches.get("continuation")
    if cont is not None and len(cont.landings):
        main = axes[0] if isinstance(axes, (list, tuple)) else axes
        _plot_landings(main, cont, quantity, db)
    return fig, axes


def _plot_landings(ax, cont, quantity: str, db: bool):
    """Each landing as a dotted line from its fold / NS / PD point to the attractor it reached (a ring)."""
    from ..branch import Branch
    from .marks import LANDING_STYLE

    if getattr(cont, quantity, None) is None or quantity not in cont.landings.columns:
        return                                   # the table holds amplitude, peak, E_k and P_in
    color = LANDING_STYLE[0]
    rows = list(cont.landings.rows())
    landed = Branch(name="landings", kind="points", omega=np.array([r["omega_landed"] for r in rows]),
                    coefficients=np.zeros((len(rows), 1)), arrays={quantity: cont.landings.columns[quantity]},
                    attrs=cont.attrs)
    y, _ = values(cont, quantity, db)
    v, _ = values(landed, quantity, db)
    for row, yl in zip(rows, v):
        i = int(row["index"])
        ax.plot([row["omega"], row["omega_landed"]], [y[i], yl], ":", color=color, lw=1.0)
        ax.plot(row["omega_landed"], yl, "o", ms=5, mfc="none", color=color)
