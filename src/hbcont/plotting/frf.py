"""Response and power-flow spectra of branches.

Every function takes branches (and an optional ``ax``), never opens files,
and returns ``(fig, ax)``.  Stable parts are drawn solid and unstable parts
dashed when a branch carries ``stable``; without stability information the
segments between folds alternate solid/dashed.  Folds are marked with
triangles, sweep jumps with arrows.
"""
from __future__ import annotations

import numpy as np

DB_REF_W = 1e-12  # the paper's dB reference for power, 1e-12 W

QUANTITIES = {
    "amplitude": ("amplitude", r"$\Delta_1 = |\delta_1| / a$"),
    "peak": ("peak", r"max $|\delta| / a$"),
    "E_k": ("E_k", r"$E_k$ (eq. 53b)"),
    "P_in": ("P_in", r"$\langle P_{in} \rangle$"),
    "P_a": ("P_a", r"$\langle P_a \rangle$"),
    "P_e_peak": ("P_e_peak", r"max $|P_e|$ over the period (eq. 50)"),
    "P_a_peak": ("P_a_peak", r"max $P_a$ over the period (eq. 54)"),
    "e_k_peak": ("e_k_peak", r"max $e_k$ over the period (eq. 53a)"),
    "force_peak": ("force_peak", r"max $|f_c|$ over the period"),
}
_POWER = ("P_in", "P_a", "P_e_peak", "P_a_peak")
#: quantities drawn as 20 log10 with ``db`` (amplitudes of field quantities); the others 10 log10
_FIELD = ("amplitude", "peak", "force_peak")
_PER_DOF = ("amplitude_", "peak_")
_MDOF_LABELS = {"amplitude": "first-harmonic amplitude of the element coordinate",
                "peak": "max |element coordinate|", "P_a_peak": "max over the period of the elements' power",
                "force_peak": "max |force| of the first element coordinate"}


def values(branch, quantity: str, db: bool = False) -> tuple[np.ndarray, str]:
    """The plotted values and axis label of ``quantity``.

    Parameters
    ----------
    branch : Branch
    quantity : str
        ``"amplitude"``, ``"peak"``, ``"E_k"``, ``"P_in"``, ``"P_a"`` or a per-point peak
        ``"P_e_peak"``, ``"P_a_peak"``, ``"e_k_peak"``, ``"force_peak"`` (:data:`QUANTITIES`)., or
        ``"amplitude_<name>"`` / ``"peak_<name>"`` stored per DOF of an MDOF branch.
    db : bool
        Decibels: powers in dB re 1e-12 W (scaled by ``attrs["power_scale"]``),
        amplitude, peak and force_peak 20 log10, E_k and e_k_peak 10 log10.

    Returns
    -------
    (y, label)
        The values (n,) and the axis label.

    Raises
    ------
    ValueError
        For an unknown quantity, or one the branch does not store.
    """
    if quantity.startswith(_PER_DOF):   # MDOF models: amplitude_<name>, peak_<name> (analysis.outputs)
        stored = sorted(k for k in branch.arrays if k.startswith(_PER_DOF))
        if quantity not in stored:
            raise ValueError(f"quantity: {quantity!r} is not stored in branch {branch.name!r}; stored: {stored}")
        y, label = branch.arrays[quantity], quantity.replace("_", " of ", 1)
    elif quantity not in QUANTITIES:
        raise ValueError(f"quantity: {quantity!r} is not allowed; use one of {list(QUANTITIES)}, or "
                         "amplitude_<name> / peak_<name> of an MDOF branch")
    else:
        key, label = QUANTITIES[quantity]
        if branch.attrs.get("model", "ship") != "ship" and quantity in _MDOF_LABELS:
            label = _MDOF_LABELS[quantity]   # Duffing, 2-DOF: the element coordinate itself, not delta / a
        y = getattr(branch, key)
    if y is None:
        raise ValueError(f"quantity: {quantity!r} is not stored in branch {branch.name!r}")
    y = np.asarray(y, dtype=float)
    if db:
        if quantity in _POWER:
            scale = float(branch.attrs.get("power_scale", 1.0))
            with np.errstate(divide="ignore", invalid="ignore"):
                y = 10.0 * np.log10(np.abs(y) * scale / DB_REF_W)
            label = label + r" [dB re $10^{-12}$ W]"
        else:
            with np.errstate(divide="ignore"):
                y = 20.0 * np.log10(np.abs(y)) if quantity in _FIELD or quantity.startswith(_PER_DOF) \
                    else 10.0 * np.log10(np.abs(y))
            label = label + " [dB]"
    return y, label


def values_at_folds(branch, quantity, db):
    """The amplitudes of the located folds (20 log10 of them with ``db``).

    Parameters
    ----------
    branch : Branch
    quantity : str
        Unused: the fold table stores amplitudes only.
    db : bool

    Returns
    -------
    array
    """
    y = np.asarray(branch.folds.amplitude, dtype=float)
    return 20.0 * np.log10(y) if db else y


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


#: markers of the stability changes other than folds (folds are open triangles)
BIFURCATION_MARKERS = {"period-doubling": "s", "neimark-sacker": "D", "branch-point": "o"}


def plot_branch(branch, quantity: str = "amplitude", *, db: bool = False, ax=None, label=None, color=None,
                log=None, mark_folds: bool = True, label_bifurcations: bool = True, **line_kw):
    """Plot one branch against Omega.

    Stable segments (or, without stability, every other segment between folds)
    are drawn with ``linestyle``, the others with ``unstable_linestyle``; folds
    are open triangles, other bifurcations the markers of
    :data:`BIFURCATION_MARKERS`, sweep jumps arrows.

    Parameters
    ----------
    branch : Branch
    quantity : str
        ``"amplitude"``, ``"peak"``, ``"E_k"``, ``"P_in"`` or ``"P_a"`` (:data:`QUANTITIES`).
    db : bool
        Decibels: powers in dB re 1e-12 W (scaled by ``attrs["power_scale"]``),
        amplitude and peak 20 log10, E_k 10 log10.
    ax : matplotlib Axes, optional
        Draw into it (default: a new figure).
    label : str, optional
        Legend label (default the branch name).
    color : optional
        Line colour (default the next colour of the axes).
    log : bool, optional
        Logarithmic y axis (default: for positive non-dB values).
    mark_folds : bool
        Draw the folds (default True).
    label_bifurcations : bool
        Put the bifurcation kinds in the legend (default True).
    **line_kw
        ``linestyle`` (default solid), ``unstable_linestyle`` (default dashed)
        and further keywords of ``Axes.plot``.

    Returns
    -------
    (fig, ax)
    """
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(7, 4.2))
    else:
        fig = ax.figure
    y, ylabel = values(branch, quantity, db)
    w = np.asarray(branch.omega)
    color = color or ax._get_lines.get_next_color()
    styles = (line_kw.pop("linestyle", line_kw.pop("ls", "-")), line_kw.pop("unstable_linestyle", "--"))
    first = True
    for a, b, solid in _segments(branch):
        ax.plot(w[a:b], y[a:b], linestyle=styles[0] if solid else styles[1], color=color,
                label=(label or branch.name) if first else None, **line_kw)
        first = False
    if mark_folds and len(branch.folds):
        fi = np.clip(np.asarray(branch.folds.index, dtype=int), 0, len(w) - 1)
        fy = values_at_folds(branch, quantity, db) if quantity == "amplitude" else y[fi]
        ax.plot(branch.folds.omega, fy, "v", color=color, ms=6, mfc="white", label=None)
    for kind, marker in BIFURCATION_MARKERS.items():
        rows = [r for r in branch.bifurcations.rows() if r["kind"] == kind]
        if rows:
            bi = np.clip(np.array([int(r["index"]) for r in rows]), 0, len(w) - 1)
            ax.plot(w[bi], y[bi], marker, color=color, ms=7, mfc="none", mew=1.5,
                    label=f"{kind}" if label_bifurcations else None)
    for row in branch.jumps.rows():
        i = int(row["index"])
        ax.annotate("", xy=(w[i], y[i]), xytext=(w[i - 1], y[i - 1]),
                    arrowprops=dict(arrowstyle="->", color=color, lw=1.2))
    if log is None:
        log = not db and quantity in QUANTITIES
    if log and np.all(np.asarray(y)[np.isfinite(y)] > 0):
        ax.set_yscale("log")
    ax.set_xlabel(r"$\Omega = \omega_e / \Omega_0$")
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)
    return fig, ax


def plot_branches(branches, quantity: str = "amplitude", *, db: bool = False, ax=None, title=None, **kw):
    """Overlay several branches (a legend when there are two or more).

    Parameters
    ----------
    branches : list or dict of Branch
    quantity : str
        ``"amplitude"``, ``"peak"``, ``"E_k"``, ``"P_in"`` or ``"P_a"`` (:data:`QUANTITIES`).
    db : bool
        Decibels: powers in dB re 1e-12 W (scaled by ``attrs["power_scale"]``),
        amplitude and peak 20 log10, E_k 10 log10.
    ax : matplotlib Axes, optional
        Draw into it (default: a new figure).
    title : str, optional
    **kw
        Keywords of :func:`plot_branch`.

    Returns
    -------
    (fig, ax)
    """
    items = list(branches.values()) if isinstance(branches, dict) else list(branches)
    fig = None
    for b in items:
        fig, ax = plot_branch(b, quantity, db=db, ax=ax, **kw)
    if title:
        ax.set_title(title)
    if len(items) > 1:
        ax.legend(fontsize=8)
    return fig, ax


def plot_overview(branches, *, db: bool = True, title=None):
    """2x2 panel of amplitude, E_k, <P_in> and <P_a> against Omega.

    Parameters
    ----------
    branches : list or dict of Branch
    db : bool
        Powers in dB re 1e-12 W (default True).
    title : str, optional

    Returns
    -------
    (fig, axes)
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), sharex=True)
    items = list(branches.values()) if isinstance(branches, dict) else list(branches)
    for ax, q in zip(axes.flat, ("amplitude", "E_k", "P_in", "P_a")):
        for b in items:
            if getattr(b, q) is not None:
                plot_branch(b, q, db=db and q in _POWER, ax=ax)
        ax.set_title(q, fontsize=9)
    axes.flat[0].legend(fontsize=8)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig, axes
