"""``switch``: the branch born at a branch point or a period doubling of a traced branch.

* At a **branch point** (a real multiplier through +1 away from a fold) the new branch has the
  period of the old one; for the ship's half-wave symmetric orbits (odd harmonics only: odd
  isolator law, linear hull, sinusoidal wave) it is the symmetry-breaking pitchfork, whose
  orbits gain even harmonics and a mean offset.
* At a **period doubling** (a real multiplier through -1) the new branch has twice the period:
  the old orbit is written in the doubled formulation (harmonic k of Omega / n becomes harmonic
  2k of Omega / 2n), where the period doubling is a pitchfork into the subharmonic
  (odd) harmonics.

Both are switched onto by :func:`hbcont.continuation.switching.switch_branch` (the null space
of [R_x R_Omega]); both halves of a branch point are traced, one of a period doubling (the
other is the same orbit shifted in time by the old period), and each ends where it rejoins
the branch it left or at the window's edge.
"""
from __future__ import annotations

import numpy as np

from ..branch import Branch, validate_name
from ..checks import check, integer
from ..config import config_from_text
from ..continuation.pieces import join_pieces
from ..continuation.switching import switch_branch
from ..errors import FileFormatError, InputError
from ..options import ContinuationOptions, StabilityOptions, SwitchOptions
from ..problem import build_system
from ._common import check_option_types, check_result, continuation_options
from .trace import continuation_branch

SWITCHABLE = ("branch-point", "period-doubling")
#: an orbit is half-wave symmetric when its even harmonics are below this fraction of its largest coefficient
SYMMETRIC_RTOL = 1e-10


def switch(branch: Branch, at: int, *, name: str | None = None, stability: bool = True,
           options: ContinuationOptions | None = None, switch_options: SwitchOptions | None = None,
           stability_options: StabilityOptions | None = None, raise_on_failure: bool = False,
           should_stop=None) -> Branch:
    """The branch that bifurcates at point ``at`` of ``branch`` (a branch point or a period doubling).

    Parameters
    ----------
    branch : Branch
        A traced branch with its stability (``branch.bifurcations``) and stored config.
    at : int
        The point index of the bifurcation (``branch.bifurcations.index``).
    name : str, optional
        Default ``"<branch>-bp<at>"`` or ``"<branch>-pd<at>"``.
    stability : bool
        Multipliers and labels along the new branch (default True).
    options, switch_options, stability_options : optional option sets
    raise_on_failure : bool
        Raise :class:`ConvergenceError` when the new branch fails (default False: it is returned).
    should_stop : callable, optional

    Returns
    -------
    Branch of kind ``"continuation"``: at a branch point both halves of the new branch as two
    pieces (``piece_starts``), each starting at the bifurcation point; at a period doubling the
    one half (the other is the same orbit shifted in time by the old period); ``attrs["switched_from"]``
    names the branch, the index, the kind and Omega; a period-doubled branch has ``period``
    twice the old one and ``subharmonic_amplitude``.

    Raises
    ------
    InputError
        ``at`` is not the index of a branch point or period doubling of ``branch``.
    """
    if not isinstance(branch, Branch):
        raise InputError("branch", type(branch).__name__, "pass a Branch (e.g. hbcont.load(path, name))")
    check_option_types(options=(options, ContinuationOptions), switch_options=(switch_options, SwitchOptions),
                       stability_options=(stability_options, StabilityOptions))
    kind, i = _bifurcation(branch, at)
    cfg = _config(branch)
    sw = switch_options or SwitchOptions()
    n, H = cfg.analysis["period"], cfg.analysis["harmonics"]
    lift = 2 if kind == "period-doubling" else 1
    new_cfg = cfg.with_overrides(period=n * lift, harmonics=H * lift) if lift > 1 else cfg
    system = build_system(new_cfg)
    old = build_system(cfg)
    xs = [old.from_coefficients(branch.coefficients[j]) for j in (i - 1, i, i + 1)]
    a = new_cfg.analysis
    opts = continuation_options(options, a)
    result = switch_halves(system, xs, branch.omega[[i - 1, i, i + 1]], H, lift, (a["omega_min"], a["omega_max"]),
                           opts, sw, should_stop)
    label = name or f"{branch.name}-{'pd' if lift > 1 else 'bp'}{i}"
    validate_name(label)
    out = continuation_branch(system, new_cfg, result, name=label, direction="up", opts=opts, stability=stability,
                              stability_options=stability_options, should_stop=should_stop)
    out.attrs["switched_from"] = {"branch": branch.name, "index": i, "kind": kind, "omega": float(branch.omega[i])}
    return check_result(out, raise_on_failure)


def switch_halves(system, xs, omegas, H: int, lift: int, window, options: ContinuationOptions,
                  switch_options: SwitchOptions, should_stop=None):
    """Both halves of the branch born at the middle one of three consecutive points of a traced branch.

    Parameters
    ----------
    system : System
        The residual the new branch solves: the traced one's for a branch point, its doubled
        formulation (period 2n, 2H harmonics) for a period doubling.
    xs : three arrays
        The traced branch's unknowns at the point before, at and after the bifurcation (H harmonics).
    omegas : three floats
        Their frequencies.
    H : int
        The traced branch's harmonic count.
    lift : int
        1 at a branch point, 2 at a period doubling.
    window : (lo, hi)
    options : ContinuationOptions
    switch_options : SwitchOptions
    should_stop : callable, optional

    Returns
    -------
    ContinuationResult
        At a branch point the two halves joined as two pieces; at a period doubling one half
        (the other is the same orbit shifted by the old period).  Each ends where it rejoins
        a primary branch or at the window's edge.
    """
    xs = [_lift(x, H, lift) for x in xs]
    ws = np.asarray(omegas, dtype=float)
    tangent = np.append(xs[2] - xs[0], ws[2] - ws[0])
    halves = [switch_branch(system, xs[1], float(ws[1]), tangent, window, options=options,
                            switch_options=switch_options, should_stop=should_stop, sign=sign,
                            stop_when=_rejoin_test(xs[1], H * lift, lift))[0] for sign in _signs(lift)]
    return join_pieces(halves)


def _signs(lift: int) -> tuple:
    """The halves to trace: both at a branch point; one at a period doubling, whose two halves are one orbit
    shifted in time by the old period (the sign of the subharmonic harmonics flipped)."""
    return (1.0,) if lift > 1 else (1.0, -1.0)


def _bifurcation(branch: Branch, at) -> tuple:
    """(kind, index) of the switchable bifurcation at point ``at``."""
    i = integer("at", at, "use the point index of a branch point or period doubling")
    rows = [r for r in branch.bifurcations.rows() if r["kind"] in SWITCHABLE]
    allowed = ", ".join(f"{r['index']} ({r['kind']} at Omega = {r['omega']:.6g})" for r in rows) or "none"
    match = [r for r in rows if int(r["index"]) == i]
    check("at", at, bool(match), f"use the index of a branch point or period doubling of branch "
                                 f"{branch.name!r}: {allowed}")
    check("at", at, 0 < i < len(branch) - 1, "the bifurcation must have a neighbouring point on each side")
    return match[0]["kind"], i


def _config(branch: Branch):
    try:
        return config_from_text(branch.attrs.get("config", ""), source=f"the stored config of branch {branch.name!r}")
    except InputError as exc:
        raise FileFormatError(f"branch {branch.name!r} config", "invalid", f"cannot switch: {exc}") from None


def _lift(x, H: int, factor: int) -> np.ndarray:
    """Coefficients of harmonic k as those of harmonic factor k (an orbit written with a factor longer
    period), coordinate by coordinate (blocks of 2H+1)."""
    x = np.asarray(x, dtype=float)
    if factor == 1:
        return x
    blocks = x.reshape(-1, 2 * H + 1)
    out = np.zeros((blocks.shape[0], 2 * factor * H + 1))
    out[:, 0] = blocks[:, 0]
    k = np.arange(1, H + 1)
    out[:, 2 * factor * k - 1], out[:, 2 * factor * k] = blocks[:, 2 * k - 1], blocks[:, 2 * k]
    return out.ravel()


def _harmonic_numbers(size: int, H: int) -> np.ndarray:
    """The harmonic number of every unknown (coordinate blocks of 2H+1 coefficients)."""
    k = np.concatenate([[0], np.repeat(np.arange(1, H + 1), 2)])
    return np.tile(k, size // (2 * H + 1))


def _rejoin_test(x_star, H: int, lift: int):
    """stop_when for a switched half: it has rejoined a primary branch where the content that tells the
    two apart turns round between consecutive points (<a_k, a_k-1> < 0: the curve passed through an
    orbit without it, i.e. through a branch point of the primary branch).

    That content is, after a period doubling, every harmonic not a multiple of the lift factor, and at a
    branch point of a half-wave symmetric orbit (odd harmonics only) the even ones; otherwise there is no
    such test (None) and a half ends at the window's edge.
    """
    k = _harmonic_numbers(x_star.size, H)
    if lift > 1:
        mask = k % lift != 0
        what = "rejoined the branch it doubled from"
    elif np.max(np.abs(x_star[k % 2 == 0])) <= SYMMETRIC_RTOL * np.max(np.abs(x_star)):
        mask = k % 2 == 0
        what = "rejoined the symmetric branch"
    else:
        return None
    state = {"previous": None}

    def stop(x, lam):
        a = x[mask]
        previous, state["previous"] = state["previous"], a
        return what if previous is not None and float(previous @ a) < 0.0 else None
    return stop
