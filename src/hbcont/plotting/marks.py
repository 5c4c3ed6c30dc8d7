"""The marks of a response figure and the legend that explains every one of them.

One style per meaning, the same in every figure: stable solid, unstable dashed, folds open
circles, period doubling squares, Neimark–Sacker diamonds, branch points filled plus signs,
sweep points up/down triangles (red up, blue down), jumps arrows, ramps thin dotted lines,
time-domain steady states stars.  (A fold used to be an open down-triangle, which a reader
could not tell from a sweep-down point.)  :func:`mark_legend` lists only the marks a figure
actually shows.
"""
from __future__ import annotations

#: fold points: open circles
FOLD_MARKER = "o"
#: markers of the stability changes other than folds
BIFURCATION_MARKERS = {"period-doubling": "s", "neimark-sacker": "D", "branch-point": "P"}
BIFURCATION_NAMES = {"period-doubling": "period doubling (multiplier -1)",
                     "neimark-sacker": "Neimark–Sacker (complex pair)", "branch-point": "branch point (multiplier +1)"}
#: sweep points: marker, colour, legend text
SWEEP_STYLES = {"sweep-up": ("^", "tab:red", "sweep up (Newton from the previous point)"),
                "sweep-down": ("v", "tab:blue", "sweep down (Newton from the previous point)")}
RAMP_STYLES = {"ramp-up": ("tab:orange", "ramp up (time domain)"), "ramp-down": ("tab:purple", "ramp down (time domain)")}
TIMESIM_MARKER = "*"
#: landings (where the response goes from a fold, NS or PD point, in the time domain): colour, legend text
LANDING_STYLE = ("tab:orange", "landing (time domain)")
#: the colour of the style entries of the legend (the branches have their own colours)
NEUTRAL = "0.25"


def shown_marks(branches) -> dict:
    """Which kinds of marks the branches put on a figure.

    Parameters
    ----------
    branches : iterable of Branch

    Returns
    -------
    dict
        ``stable``, ``unstable``, ``fold``, ``jump`` (bool), ``bifurcations``, ``sweeps`` and
        ``ramps`` (lists of kinds, in first-seen order), ``timesim`` and ``landing`` (bool).
    """
    out = {"stable": False, "unstable": False, "fold": False, "jump": False, "bifurcations": [], "sweeps": [],
           "ramps": [], "timesim": False, "landing": False}
    for b in branches:
        kind = b.kind
        if kind in SWEEP_STYLES:
            out["sweeps"] += [kind] if kind not in out["sweeps"] else []
        elif kind in RAMP_STYLES:
            out["ramps"] += [kind] if kind not in out["ramps"] else []
        elif kind == "timesim":
            out["timesim"] = True
        else:
            st = b.stable
            out["stable"] |= st is None or bool(st.any())
            out["unstable"] |= st is not None and not bool(st.all()) or (st is None and len(b.folds) > 0)
        out["fold"] |= len(b.folds) > 0 and kind not in SWEEP_STYLES
        out["jump"] |= len(b.jumps) > 0
        out["landing"] |= len(getattr(b, "landings", ())) > 0
        for k in b.bifurcations.kind if len(b.bifurcations) else []:
            if k in BIFURCATION_MARKERS and k not in out["bifurcations"]:
                out["bifurcations"].append(k)
    return out


def mark_legend(ax, branches, **legend_kw):
    """Add a legend that explains every mark the branches show (styles, not branch names).

    Parameters
    ----------
    ax : matplotlib Axes
    branches : iterable of Branch
    **legend_kw
        Keywords of ``Axes.legend`` (default small font, best location).

    Returns
    -------
    matplotlib Legend or None
        None when nothing is shown.
    """
    from matplotlib.lines import Line2D

    s = shown_marks(list(branches))
    handles = []
    if s["stable"]:
        handles.append(Line2D([], [], color=NEUTRAL, ls="-", label="stable"))
    if s["unstable"]:
        handles.append(Line2D([], [], color=NEUTRAL, ls="--", label="unstable"))
    if s["fold"]:
        handles.append(Line2D([], [], color=NEUTRAL, ls="", marker=FOLD_MARKER, mfc="white", label="fold (turning point, multiplier +1)"))
    for kind in s["bifurcations"]:
        handles.append(Line2D([], [], color=NEUTRAL, ls="", marker=BIFURCATION_MARKERS[kind], mfc="none", mew=1.5,
                              label=BIFURCATION_NAMES[kind]))
    for kind in s["sweeps"]:
        marker, color, text = SWEEP_STYLES[kind]
        handles.append(Line2D([], [], color=color, ls="", marker=marker, ms=4, label=text))
    for kind in s["ramps"]:
        color, text = RAMP_STYLES[kind]
        handles.append(Line2D([], [], color=color, ls=":", lw=1.0, label=text))
    if s["timesim"]:
        handles.append(Line2D([], [], color=NEUTRAL, ls="", marker=TIMESIM_MARKER, ms=8, label="time-domain steady state"))
    if s["jump"]:
        handles.append(Line2D([], [], color=NEUTRAL, ls="-", marker=">", ms=5, label="jump (arrow)"))
    if s["landing"]:
        handles.append(Line2D([], [], color=LANDING_STYLE[0], ls=":", marker="o", mfc="none", label=LANDING_STYLE[1]))
    if not handles:
        return None
    kw = {"fontsize": 7, "loc": "best", "framealpha": 0.85}
    kw.update(legend_kw)
    return ax.legend(handles=handles, **kw)


__all__ = ["FOLD_MARKER", "BIFURCATION_MARKERS", "SWEEP_STYLES", "RAMP_STYLES", "TIMESIM_MARKER", "LANDING_STYLE", "shown_marks",
           "mark_legend"]
