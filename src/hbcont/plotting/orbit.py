"""Figures of orbits: time histories, phase portrait, force–deflection loop, spectra, <p_in> along the hull.

:func:`plot_orbit` draws one or several orbits (e.g. every solution at one frequency, in a
jump region) into one figure, one colour per orbit, in SI units through the model's scales
(:meth:`hbcont.postprocess.orbit.Orbit.scaled`) or, with ``nondimensional=True``, in the
paper's nondimensional values.  Never opens files; returns ``(fig, axes)``.
"""
from __future__ import annotations

import numpy as np

#: smallest harmonic amplitude drawn, relative to the largest (log axes)
SPECTRUM_FLOOR = 1e-12


def _label(o) -> str:
    st = o.attrs.get("stable")
    return o.name + ("" if st is None else (" (stable)" if st else " (unstable)"))


def _axis(o, name, text, nondim, symbol=None):
    """Axis label: ``text [unit]`` in SI, or the paper's symbol (or ``text``) when nondimensional."""
    if not o.ship:
        return text
    if nondim:
        return f"{text} ({symbol}, nondimensional)" if symbol else f"{text} (nondimensional)"
    unit = o.scale(_kind(name))[1]
    return f"{text} [{unit}]" if unit else text


def _closed(v):
    """A periodic sample array with its first sample repeated at the end (closed curves)."""
    v = np.asarray(v)
    return np.concatenate([v, v[..., :1]], axis=-1)


def _time(o, nondim):
    """Sample times with the period's end appended (closed curves), in s or nondimensional."""
    factor = 1.0 if nondim else o.scale("time")[0]
    return np.append(o.T, o.duration) * factor


def _spectrum(ax, orbits, name, text, nondim):
    """Stems of the harmonic amplitudes of ``name``, one colour per orbit, log scale."""
    width = 0.6 / max(len(orbits), 1)
    top = 0.0
    for j, o in enumerate(orbits):
        amp = np.asarray(o.spectra[name], dtype=float) * (1.0 if nondim else o.scale(_kind(name))[0])
        top = max(top, float(np.max(amp)) if amp.size else 0.0)
    for j, o in enumerate(orbits):
        amp = np.asarray(o.spectra[name], dtype=float) * (1.0 if nondim else o.scale(_kind(name))[0])
        k = np.arange(amp.size) + (j - (len(orbits) - 1) / 2) * width
        keep = amp > SPECTRUM_FLOOR * top
        ax.vlines(k[keep], SPECTRUM_FLOOR * top, amp[keep], color=f"C{j}", lw=1.5)
        ax.plot(k[keep], amp[keep], "o", color=f"C{j}", ms=4)
    if top > 0:
        from matplotlib.ticker import LogLocator, NullFormatter
        ax.set_yscale("log")
        ax.set_ylim(max(SPECTRUM_FLOOR * top, top * 1e-9), top * 3)
        ax.yaxis.set_major_locator(LogLocator(numticks=6))
        ax.yaxis.set_minor_formatter(NullFormatter())
    from matplotlib.ticker import MaxNLocator
    o = orbits[0]
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel(f"harmonic k (frequency k Ω/{o.period})" if o.period > 1 else "harmonic k (frequency k Ω)")
    ax.set_ylabel(_axis(o, name, f"amplitude of {text}", nondim))


def _kind(name):
    from ..postprocess.orbit import KINDS
    return KINDS[name]


def _ship_curves(axes, j, o, nondim):
    """The curves of orbit j in the ship's panels."""
    c = f"C{j}"
    t = _time(o, nondim)
    d, dd, f, fl = (o.scaled(k, nondim)[0] for k in ("delta", "delta_dot", "force", "force_law"))
    axes[0, 0].plot(t, _closed(d), color=c, label=f"δ  {_label(o)}")
    axes[0, 0].plot(t, _closed(o.scaled("z", nondim)[0]), color=c, ls="--", label="z" if j == 0 else None)
    for s, w in zip(o.arrays["stations"], o.scaled("hull", nondim)[0]):
        axes[0, 0].plot(t, _closed(w), color=c, ls=":", lw=0.8, label=f"w at x/L = {s:.3g}" if j == 0 else None)
    axes[0, 1].plot(t, _closed(f), color=c, label=_label(o))
    axes[0, 1].plot(t, _closed(fl), color=c, ls=":", label="the law on the orbit" if j == 0 else None)
    axes[0, 2].plot(_closed(d), _closed(dd), color=c, label=_label(o))
    axes[0, 3].plot(_closed(d), _closed(f), color=c, label=_label(o))
    axes[0, 3].plot(_closed(d), _closed(fl), color=c, ls=":", lw=0.8)
    axes[1, 0].plot(t, _closed(o.scaled("P_e", nondim)[0]), color=c, label="$P_e$" if j == 0 else None)
    axes[1, 0].plot(t, _closed(o.scaled("P_a", nondim)[0]), color=c, ls="--", label="$P_a$" if j == 0 else None)
    axes[1, 1].plot(t, _closed(o.scaled("P_in", nondim)[0]), color=c, label=_label(o))
    axes[1, 2].plot(t, _closed(o.scaled("e_k", nondim)[0]), color=c, label=_label(o))
    axes[2, 3].plot(o.scaled("x", nondim)[0], o.scaled("p_in_mean", nondim)[0], color=c, label=_label(o))


def _density_map(fig, ax, o, nondim):
    """p_in(x, T) of one orbit as a colour map over (t, x)."""
    p, _ = o.scaled("p_in", nondim)
    top = float(np.max(np.abs(p))) or 1.0
    mesh = ax.pcolormesh(_time(o, nondim)[:-1], o.scaled("x", nondim)[0], p, cmap="RdBu_r", vmin=-top, vmax=top,
                         shading="auto")
    fig.colorbar(mesh, ax=ax, label=_axis(o, "p_in", "$p_{in}$", nondim))
    ax.set_title(f"$p_{{in}}(x, t)$ (eq. 45) of {o.name}", fontsize=9)


def _ship_panels(fig, axes, orbits, nondim):
    o0 = orbits[0]
    for j, o in enumerate(orbits):
        _ship_curves(axes, j, o, nondim)
    _density_map(fig, axes[1, 3], o0, nondim)
    xc = o0.attrs["equipment_position"] * (1.0 if nondim else o0.attrs["hull_length"])
    axes[2, 3].axvline(xc, color="0.5", ls=":", lw=1, label="equipment")
    tl = "T = Ω0 t" if nondim else "t [s]"
    for (r, c), text, name, sym in (((0, 0), "displacement", "delta", "Δ, z̄, w̄"),
                                    ((0, 1), "isolator force", "force", "$\\bar f_c$"),
                                    ((1, 0), "power", "P_e", "$P_e$, $P_a$"), ((1, 1), "input power", "P_in", "$P_{in}$"),
                                    ((1, 2), "equipment kinetic energy", "e_k", "$e_k$")):
        axes[r, c].set_xlabel(tl)
        axes[r, c].set_ylabel(_axis(o0, name, text, nondim, sym))
    axes[1, 3].set_xlabel(tl)
    axes[1, 3].set_ylabel("x / L" if nondim else "x [m]")
    for c in (2, 3):
        axes[0, c].set_xlabel(_axis(o0, "delta", "δ", nondim, "Δ"))
    axes[0, 2].set_ylabel(_axis(o0, "delta_dot", "δ̇", nondim, "Δ'"))
    axes[0, 3].set_ylabel(_axis(o0, "force", "$f_c$", nondim))
    axes[2, 3].set_xlabel("x / L" if nondim else "x [m]")
    axes[2, 3].set_ylabel(_axis(o0, "p_in_mean", "⟨$p_{in}$⟩", nondim))
    for c, (name, text) in enumerate((("delta", "δ"), ("force", "$f_c$"), ("P_e", "$P_e$"))):
        _spectrum(axes[2, c], orbits, name, text, nondim)
    titles = ["time histories (dotted: the hull at the stations)", "isolator force (dotted: the law on the orbit)",
              "phase portrait", "force–deflection loop (dotted: the law)",
              "power to the equipment $P_e$ (eq. 50), absorbed by the isolator $P_a$ (eq. 54)",
              "input power $P_{in}$ (eq. 48)", "$e_k = \\dot z^2/2$ (eq. 53a)", None,
              "harmonics of δ", "harmonics of $f_c$", "harmonics of $P_e$", "⟨$p_{in}$⟩ along the hull (eq. 47)"]
    for ax, text in zip(axes.flat, titles):
        if text:
            ax.set_title(text, fontsize=9)


def _mdof_panels(axes, orbits, nondim):
    o0 = orbits[0]
    names = o0.attrs.get("dof_names", [])
    elabels = o0.attrs.get("element_labels", [])
    for j, o in enumerate(orbits):
        c = f"C{j}"
        t = _time(o, True)
        for i, y in enumerate(o.arrays["y"]):
            axes[0, 0].plot(t, _closed(y), color=c, ls=["-", "--", ":", "-."][i % 4],
                            label=(names[i] if i < len(names) else f"y{i}") + (f"  {_label(o)}" if i == 0 else ""))
        axes[0, 1].plot(_closed(o.delta), _closed(o.delta_dot), color=c, label=_label(o))
        for e, (ue, fe, pe) in enumerate(zip(o.arrays["element_argument"], o.arrays["element_force"],
                                             o.arrays["element_power"])):
            axes[0, 2].plot(_closed(ue), _closed(fe), color=c, ls=["-", "--", ":"][e % 3],
                            label=(elabels[e] if e < len(elabels) else f"element {e}") if j == 0 else None)
            axes[1, 0].plot(t, _closed(pe), color=c, ls=":", lw=0.8)
        for name, ls in (("P_in", "-"), ("P_a", "--"), ("P_fluid", "-.")):
            axes[1, 0].plot(t, _closed(o.arrays[name]), color=c, ls=ls, label=name if j == 0 else None)
    axes[0, 0].set_xlabel("t")
    axes[0, 0].set_ylabel("displacement")
    axes[0, 1].set_xlabel("u (first element coordinate)")
    axes[0, 1].set_ylabel("u'")
    axes[0, 2].set_xlabel("the element's argument c·y (c·y' for a damper)")
    axes[0, 2].set_ylabel("element force")
    axes[1, 0].set_xlabel("t")
    axes[1, 0].set_ylabel("power (dotted: each element)")
    _spectrum(axes[1, 1], orbits, "delta", "u", True)
    _spectrum(axes[1, 2], orbits, "P_a", "$P_a$", True)
    for ax, text in zip(axes.flat, ["every DOF", "phase portrait", "force–deflection", "instantaneous power",
                                    "harmonics of u", "harmonics of P_a"]):
        ax.set_title(text, fontsize=9)


def plot_orbit(orbits, *, nondimensional: bool = False, title=None):
    """One figure of one or several orbits (same model): 3 x 4 panels for the ship, 2 x 3 for MDOF models.

    Ship: displacements δ, z and the hull at the stations; the isolator force f_c (and the law
    evaluated on the orbit, dotted); the phase portrait (δ, δ̇); the force–deflection loop f_c(δ);
    P_e and P_a; P_in; e_k; p_in(x, t) of the first orbit as a colour map; the harmonic amplitudes
    of δ, f_c and P_e; <p_in>(x) along the hull with the equipment's position marked.  MDOF: every DOF, the phase portrait and the elements'
    force–deflection curves of the first element coordinate, the powers, the spectra of u and P_a.

    Parameters
    ----------
    orbits : Orbit or list of Orbit
    nondimensional : bool
        The paper's nondimensional values (default: SI units, W, J, m, N, s).
    title : str, optional
        Default: the frequency (and, for the ship, ω_e in rad/s and Hz) and H.

    Returns
    -------
    (fig, axes)
    """
    import matplotlib.pyplot as plt

    items = [orbits] if not isinstance(orbits, (list, tuple)) else list(orbits)
    if not items:
        raise ValueError("orbits: give at least one orbit to plot")
    o = items[0]
    if o.ship:
        fig, axes = plt.subplots(3, 4, figsize=(21, 12.5))
        _ship_panels(fig, axes, items, nondimensional)
        w = o.omega * o.attrs["Omega0"]
        default = (f"Ω = {o.omega:.5g} (ω_e = {w:.4g} rad/s, {w / (2 * np.pi):.4g} Hz), H = {o.harmonics}"
                   + (f", period {o.period}" if o.period > 1 else "")
                   + (", nondimensional (paper eqs. 10–12)" if nondimensional else ""))
    else:
        fig, axes = plt.subplots(2, 3, figsize=(15, 8))
        _mdof_panels(axes, items, nondimensional)
        default = f"{o.attrs.get('model', '')}: Ω = {o.omega:.5g}, H = {o.harmonics}" + (
            f", period {o.period}" if o.period > 1 else "")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    fig.suptitle(title or default)
    fig.subplots_adjust(left=0.05, right=0.97, bottom=0.06, top=0.93, wspace=0.32, hspace=0.38)
    return fig, axes
