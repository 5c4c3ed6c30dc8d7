"""Whole figures of branches: one panel per quantity, the 2x2 overview, zoom panels on the jump regions.

Every panel has its tick labels, a title and an axis label with units from the model
(:mod:`hbcont.plotting.labels`); the first panel carries a legend of every mark shown
(:mod:`hbcont.plotting.marks`) and, with several branches, a legend of the branches.  A power
that is zero to round-off gets a note instead of a curve of noise; a quantity the model does
not have is not given a panel.
"""
from __future__ import annotations

import numpy as np

from .frf import plot_branch
from .labels import QUANTITIES, describe, frequency_label, is_ship, noise_note, values
from .marks import mark_legend

#: at most this many zoom panels (the widest jump regions first)
MAX_ZOOMS = 4
#: a zoom panel shows its jump region widened by this fraction of its width on each side
ZOOM_MARGIN = 0.6
#: a jump region narrower than this fraction of the frequency window is widened to it
ZOOM_MIN_WIDTH = 0.01
#: a zoom wider than this fraction of the window shows nothing the main panel does not: none is drawn
ZOOM_MAX_WIDTH = 0.5


def _items(branches) -> list:
    return list(branches.values()) if isinstance(branches, dict) else list(branches)


def draw_panel(ax, branches, quantity: str, *, db: bool = False, colors=None, labels=None, title: bool = True):
    """Draw ``quantity`` of every branch into ``ax`` (or a note when it is round-off), titled and labelled.

    Parameters
    ----------
    ax : matplotlib Axes
    branches : list of Branch
    quantity : str
        One of :data:`~hbcont.plotting.labels.QUANTITIES`.
    db : bool
    colors, labels : list, optional
        Per branch (default: the axes' colour cycle and the branch names).
    title : bool
        Set the panel title (default True).

    Returns
    -------
    list of Branch
        The branches drawn (those that store ``quantity`` and are not round-off there).
    """
    drawn, notes = [], []
    for k, b in enumerate(branches):
        if getattr(b, quantity) is None:
            continue
        note = noise_note(b, quantity)
        if note:
            notes.append(note)
            continue
        plot_branch(b, quantity, db=db, ax=ax, color=colors[k] if colors else None,
                    label=labels[k] if labels else None)
        drawn.append(b)
    ref = branches[0]
    if notes and not drawn:
        ax.text(0.5, 0.5, notes[0], transform=ax.transAxes, ha="center", va="center", fontsize=8, wrap=True)
        ax.set_yticks([])
        ax.set_xlim(float(np.min(ref.omega)), float(np.max(ref.omega)))
        ax.set_ylabel(describe(ref, quantity, db)[1])
        ax.set_xlabel(frequency_label(ref))
    if title:
        ax.set_title(describe(ref, quantity, db)[0], fontsize=9)
    ax.tick_params(labelbottom=True)
    return drawn


def zoom_regions(branches, limit: int = MAX_ZOOMS) -> list:
    """Frequency intervals worth a zoom: the jump regions of the branches and their sweep/ramp jumps, merged.

    Parameters
    ----------
    branches : list of Branch
    limit : int
        At most this many (the widest first, returned in frequency order).

    Returns
    -------
    list of (float, float)
        Each region widened by :data:`ZOOM_MARGIN` of its width on each side (at least
        :data:`ZOOM_MIN_WIDTH` of the window); regions wider than :data:`ZOOM_MAX_WIDTH` of the
        window are left out.
    """
    spans = []
    for b in branches:
        spans += [(float(a), float(c)) for a, c in b.jump_regions()]
        spans += [tuple(sorted((float(r["omega_before"]), float(r["omega_after"])))) for r in b.jumps.rows()]
    if not spans:
        return []
    lo = min(float(np.min(b.omega)) for b in branches if len(b))
    hi = max(float(np.max(b.omega)) for b in branches if len(b))
    merged = []
    for a, c in sorted(spans):
        half = max(c - a, ZOOM_MIN_WIDTH * (hi - lo)) * (0.5 + ZOOM_MARGIN)
        mid = 0.5 * (a + c)
        a, c = max(lo, mid - half), min(hi, mid + half)
        if merged and a <= merged[-1][1]:
            merged[-1] = (merged[-1][0], max(merged[-1][1], c))
        else:
            merged.append((a, c))
    useful = [r for r in merged if r[1] - r[0] <= ZOOM_MAX_WIDTH * (hi - lo)]
    widest = sorted(useful, key=lambda r: r[1] - r[0], reverse=True)[:limit]
    return sorted(widest)


def _fit_y(ax, branches, quantity, db, region):
    """Limit the y axis of a zoom panel to what the curves show inside ``region``."""
    ys = []
    for b in branches:
        if getattr(b, quantity) is None:
            continue
        y, _ = values(b, quantity, db)
        inside = (np.asarray(b.omega) >= region[0]) & (np.asarray(b.omega) <= region[1]) & np.isfinite(y)
        ys.append(y[inside])
    ys = np.concatenate(ys) if ys else np.zeros(0)
    if not ys.size:
        return
    lo, hi = float(ys.min()), float(ys.max())
    if ax.get_yscale() == "log" and lo > 0:
        ax.set_ylim(lo / 1.3, hi * 1.3)
    elif hi > lo:
        pad = 0.08 * (hi - lo)
        ax.set_ylim(lo - pad, hi + pad)


def plot_branches(branches, quantity="amplitude", *, db: bool = False, zoom: bool = False, title=None,
                  colors=None, labels=None, ax=None, **kw):
    """Overlay branches: one panel per quantity, optionally a row of zoom panels under each.

    Parameters
    ----------
    branches : list or dict of Branch
    quantity : str or list of str
        One panel per quantity (``"amplitude"``, ``"peak"``, ``"E_k"``, ``"P_in"``, ``"P_a"``).
    db : bool
        Decibels (:func:`~hbcont.plotting.labels.values`).
    zoom : bool
        Under each panel, one panel per jump region (:func:`zoom_regions`), marked on the main panel.
    title : str, optional
        Figure title.
    colors, labels : list, optional
        Per branch.
    ax : matplotlib Axes, optional
        Draw a single quantity into it (no zoom panels).
    **kw
        Ignored (kept for compatibility).

    Returns
    -------
    (fig, axes)
        ``axes`` is one Axes for one quantity without zoom, else the list of the main panels.

    Raises
    ------
    ValueError
        A quantity no branch stores.
    """
    import matplotlib.pyplot as plt

    items = _items(branches)
    quantities = [quantity] if isinstance(quantity, str) else list(quantity)
    for q in quantities:
        if q not in QUANTITIES or all(getattr(b, q) is None for b in items):
            values(items[0], q)              # raises the ValueError that names the quantity
    regions = zoom_regions(items) if zoom and ax is None else []
    if ax is not None:
        fig, mains, zooms = ax.figure, [ax], [[]]
    else:
        fig, mains, zooms = _layout(plt, len(quantities), len(regions))
    for q, main, row in zip(quantities, mains, zooms):
        draw_panel(main, items, q, db=db, colors=colors, labels=labels, title=len(quantities) > 1 or bool(row))
        for k, (z, region) in enumerate(zip(row, regions)):
            draw_panel(z, items, q, db=db, colors=colors, labels=labels, title=False)
            z.set_xlim(*region)
            _fit_y(z, items, q, db, region)
            z.set_title(f"zoom {chr(65 + k)}: Omega {region[0]:.4g}..{region[1]:.4g}", fontsize=8)
            z.set_ylabel("")
            main.axvspan(*region, color="0.85", zorder=0)
            main.text(0.5 * sum(region), 0.98, chr(65 + k), transform=main.get_xaxis_transform(), ha="center",
                      va="top", fontsize=8, fontweight="bold")
    _legends(mains[0], items, labels)
    if title:
        (fig.suptitle if ax is None and (len(quantities) > 1 or regions) else mains[0].set_title)(title)
    if ax is None:
        fig.tight_layout()
    return fig, (mains[0] if len(quantities) == 1 and not regions else mains)


def _layout(plt, nq, nz):
    """A figure with nq main panels, each followed by a row of nz zoom panels."""
    rows = nq * (2 if nz else 1)
    fig = plt.figure(figsize=(9, (3.6 if nz else 4.4) * rows * (0.85 if nq > 1 else 1.0) + 0.6))
    gs = fig.add_gridspec(rows, max(nz, 1), height_ratios=[3, 2] * nq if nz else [1] * nq)
    mains, zooms = [], []
    for i in range(nq):
        r = i * (2 if nz else 1)
        mains.append(fig.add_subplot(gs[r, :]))
        zooms.append([fig.add_subplot(gs[r + 1, j]) for j in range(nz)] if nz else [])
    return fig, mains, zooms


def _legends(ax, items, labels=None):
    """A legend of the marks and, with several line branches, a second legend of the branches."""
    marks = mark_legend(ax, items, loc="upper right")
    named = [b for b in items if b.kind not in ("sweep-up", "sweep-down", "ramp-up", "ramp-down")]
    if len(named) > 1 or labels:
        ax.legend(fontsize=7, loc="upper left", title="branches" if not labels else None, title_fontsize=7)
        if marks is not None:
            ax.add_artist(marks)


def overview_quantities(branch) -> tuple:
    """The four panels of :func:`plot_overview`: the ship's amplitude, E_k, <P_in>, <P_a>; others swap E_k for the peak.

    Parameters
    ----------
    branch : Branch

    Returns
    -------
    tuple of str
    """
    return ("amplitude", "E_k", "P_in", "P_a") if is_ship(branch) and branch.E_k is not None else \
        ("amplitude", "peak", "P_in", "P_a")


def plot_overview(branches, *, db: bool = True, title=None):
    """2x2 panels of the response and the power flow against Omega (the quantities of :func:`overview_quantities`).

    Parameters
    ----------
    branches : list or dict of Branch
    db : bool
        Powers in dB (the ship's re 1e-12 W; default True).
    title : str, optional

    Returns
    -------
    (fig, axes)
    """
    import matplotlib.pyplot as plt

    items = _items(branches)
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    for ax, q in zip(axes.flat, overview_quantities(items[0])):
        draw_panel(ax, items, q, db=db and q in ("P_in", "P_a"))
    _legends(axes.flat[0], items)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig, axes


__all__ = ["plot_branches", "plot_overview", "draw_panel", "zoom_regions", "overview_quantities", "MAX_ZOOMS"]
