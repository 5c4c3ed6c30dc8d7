"""The picture users come for: the full branch with the naive sweeps overlaid."""
from __future__ import annotations

from .figures import plot_branches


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
    return plot_branches(items, quantity, db=db, zoom=zoom, title=title, colors=colors, ax=ax)
