"""The picture users come for: the full branch with the naive sweeps overlaid."""
from __future__ import annotations

import numpy as np

from .frf import plot_branch, values


def plot_comparison(branches: dict, quantity: str = "amplitude", *, db: bool = False, ax=None, title=None):
    """The continuation branch with the naive sweeps overlaid.

    The continuation is drawn stable solid / unstable dashed with folds as
    triangles; the up and down sweeps as markers, with arrows at their jumps.

    Parameters
    ----------
    branches : dict
        A ``"continuation"`` branch and any ``"sweep-..."`` branches (as :func:`hbcont.compare` returns).
    quantity : str
        ``"amplitude"``, ``"peak"``, ``"E_k"``, ``"P_in"`` or ``"P_a"`` (:data:`QUANTITIES`).
    db : bool
        Decibels: powers in dB re 1e-12 W (scaled by ``attrs["power_scale"]``),
        amplitude and peak 20 log10, E_k 10 log10.
    ax : matplotlib Axes, optional
        Draw into it (default: a new figure).
    title : str, optional

    Returns
    -------
    (fig, ax)
    """
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(8, 4.8))
    else:
        fig = ax.figure
    cont = branches.get("continuation")
    if cont is not None:
        plot_branch(cont, quantity, db=db, ax=ax, color="k", label="continuation", lw=1.3)
    styles = {"sweep-up": ("tab:red", "^", "sweep up"), "sweep-down": ("tab:blue", "v", "sweep down")}
    for key, b in branches.items():
        if not key.startswith("sweep"):
            continue
        color, marker, label = styles.get(b.kind, ("tab:green", "o", b.name))
        y, _ = values(b, quantity, db)
        w = np.asarray(b.omega)
        ax.plot(w, y, marker, ms=2.5, color=color, alpha=0.6, label=label, lw=0)
        for row in b.jumps.rows():
            i = int(row["index"])
            ax.annotate("", xy=(w[i], y[i]), xytext=(w[i - 1], y[i - 1]),
                        arrowprops=dict(arrowstyle="-|>", color=color, lw=1.4, mutation_scale=12))
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title)
    return fig, ax
