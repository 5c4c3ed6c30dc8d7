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
    others = [b for key, b in branches.items() if key != "continuation" and not key.startswith("sweep")]
    for b, color in zip(others, ("tab:purple", "tab:green", "tab:brown", "tab:cyan", "tab:olive", "tab:pink")):
        plot_branch(b, quantity, db=db, ax=ax, color=color, label=b.name, lw=1.0)
    if cont is not None and len(cont.landings):
        _plot_landings(ax, cont, quantity, db)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title)
    return fig, ax


def _plot_landings(ax, cont, quantity: str, db: bool):
    """Each landing as a dotted line from its fold / NS / PD point to the attractor it reached (a ring)."""
    from ..branch import Branch
    from .frf import QUANTITIES

    key = QUANTITIES[quantity][0]
    if key not in cont.landings.columns:
        return                                   # the table holds amplitude, peak, E_k and P_in
    rows = list(cont.landings.rows())
    landed = Branch(name="landings", kind="points", omega=np.array([r["omega_landed"] for r in rows]),
                    coefficients=np.zeros((len(rows), 1)), arrays={key: cont.landings.columns[key]},
                    attrs=cont.attrs)
    y, _ = values(cont, quantity, db)
    v, _ = values(landed, quantity, db)
    for row, yl in zip(rows, v):
        i = int(row["index"])
        ax.plot([row["omega"], row["omega_landed"]], [y[i], yl], ":", color="tab:orange", lw=1.0)
        ax.plot(row["omega_landed"], yl, "o", ms=5, mfc="none", color="tab:orange")
    ax.plot([], [], "o:", mfc="none", color="tab:orange", label="landing (time domain)")
