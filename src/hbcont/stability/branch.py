"""Stability along a branch: labels, located bifurcations, and the branch with them inserted.

Every point gets its Floquet multipliers (:mod:`hbcont.stability.multipliers`) and a
label (stable when all |mu| <= 1 + tol).  Where the number of unstable multipliers
changes between neighbouring points the change is classified by the multiplier that
crossed the unit circle (:mod:`hbcont.stability.classify`):

* a real multiplier through +1 at a located fold: ``"fold"`` (the fold point itself,
  already located to the continuation's fold tolerance);
* a real multiplier through +1 away from a fold: ``"branch-point"``;
* a real multiplier through -1: ``"period-doubling"``;
* a complex pair: ``"neimark-sacker"``.

Period-doubling, Neimark–Sacker and branch points are located on the chord between the
two points (:func:`hbcont.stability.locate.locate_on_chord`) and inserted into the
branch as points of their own, so that stable and unstable segments meet exactly there.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from ..branch import Branch
from ..errors import Termination
from ..options import ContinuationOptions, StabilityOptions
from ..table import Table
from .classify import change_kind, n_unstable
from .locate import locate_on_chord
from .multipliers import point_multipliers, points_multipliers

log = logging.getLogger(__name__)


@dataclass
class StabilityResult:
    """Labels, multipliers (n, k) and the located bifurcations (dicts: index, lam, x, kind, status, precision)."""

    stable: np.ndarray
    multipliers: np.ndarray
    bifurcations: list = field(default_factory=list)


def branch_stability(system, lam, xs, fold_indices=(), options: StabilityOptions = StabilityOptions(),
                     continuation_options: ContinuationOptions = ContinuationOptions(),
                     should_stop=None, breaks=(), progress=None) -> StabilityResult | None:
    """Multipliers, labels and located bifurcations for the points of a branch.

    Every located fold is a ``"fold"`` bifurcation, and a label change within
    ``options.fold_reach`` points of a located fold is attributed to that fold (with a
    reduced Hill truncation the multiplier crossing +1 can sit a point or two
    away from the exact harmonic-balance fold; at the fold itself the
    multiplier is 1 and the label is taken from the unstable side).  A
    period-doubling or Neimark–Sacker point closer than that to a fold is
    therefore not reported separately.  Other label changes are located by
    :func:`~hbcont.stability.locate.locate_on_chord`.

    Parameters
    ----------
    system : System
        The harmonic-balance system (:func:`hbcont.build_system`) whose solutions are analysed.
    lam : (k,) array_like
        Frequencies of the points.
    xs : sequence of arrays
        The solutions (the system's unknowns).
    fold_indices : sequence of int
        Indices of the located folds among the points.
    options : StabilityOptions
    continuation_options : ContinuationOptions
        The corrector settings of the location on the chord.
    should_stop : callable, optional
        ``should_stop() -> bool``, polled at every point.
    breaks : sequence of int
        Indices where a new, disconnected piece of the curve starts (no label
        change is located across them).
    progress : callable, optional
        ``progress(Progress)`` as the multipliers are computed (:mod:`hbcont.progress`).

    Returns
    -------
    StabilityResult or None
        None when ``should_stop()`` became true.
    """
    lam = np.asarray(lam, dtype=float)
    mus = points_multipliers(system, xs, lam, options, should_stop=should_stop, progress=progress)
    if mus is None:
        return None
    k = max((m.size for m in mus), default=0)
    M = np.full((len(mus), k), np.nan, dtype=complex)
    for i, m in enumerate(mus):
        M[i, :m.size] = m
    nun = np.array([n_unstable(m, options.tol) for m in mus], dtype=int)
    folds = set(int(i) for i in fold_indices)
    for i in folds:  # a fold point is marginal: label it with the unstable side
        if 0 < i < len(nun) - 1:
            nun[i] = max(nun[i - 1], nun[i + 1])
    stable = nun == 0
    bifs = [{"index": j, "lam": float(lam[j]), "x": np.asarray(xs[j]), "kind": "fold", "status": "located",
             "precision": 0.0} for j in sorted(folds)]
    breaks = set(int(b) for b in breaks)
    for i in np.nonzero(nun[1:] != nun[:-1])[0]:
        i = int(i)
        if i + 1 in breaks:
            continue  # points i and i+1 lie on different pieces of the curve
        if any(min(abs(j - i), abs(j - i - 1)) <= options.fold_reach for j in folds):
            continue  # the located fold (its record is already in the list)
        kind = change_kind(mus[i], mus[i + 1], options)
        if kind == "fold":           # a real multiplier through +1 away from every located fold
            kind = "branch-point"
        ya = np.append(xs[i], lam[i])
        yb = np.append(xs[i + 1], lam[i + 1])
        y, status, prec = locate_on_chord(system, ya, yb, kind, options, continuation_options, mus[i], mus[i + 1])
        log.info("%s %s at Omega = %.10g (between points %d and %d)", kind, status, y[-1], i, i + 1)
        bifs.append({"index": i + 1, "lam": float(y[-1]), "x": y[:-1], "kind": kind, "status": status,
                     "precision": float(prec * abs(lam[i + 1] - lam[i]))})
    # de-duplicate: a fold point changes the count on one side only
    seen, unique = set(), []
    for b in bifs:
        key = (b["kind"], b["index"])
        if key not in seen:
            seen.add(key)
            unique.append(b)
    return StabilityResult(stable, M, unique)


def insert_bifurcations(system, lam, xs, stab, fold_idx, options: StabilityOptions):
    """Insert the located non-fold bifurcation points into the point list (segments split there).

    Each inserted point is labelled unstable and gets its own multipliers.

    Parameters
    ----------
    system : System
        The harmonic-balance system (:func:`hbcont.build_system`) whose solutions are analysed.
    lam : sequence of float
        Frequencies of the points.
    xs : sequence of arrays
        The solutions.
    stab : StabilityResult
        From :func:`branch_stability`.
    fold_idx : sequence of int
        Indices of the located folds.
    options : StabilityOptions

    Returns
    -------
    (lam, xs, stability, fold_indices, bifurcation_rows)
        The new point lists, a StabilityResult for them, and the fold indices
        and bifurcation records with every index shifted.
    """
    inserts = sorted((b for b in stab.bifurcations if b["kind"] != "fold"), key=lambda b: b["index"])
    n_ins = np.zeros(len(lam) + 1, dtype=int)
    for b in inserts:
        n_ins[b["index"]:] += 1
    new_lam, new_x, new_stable, new_mu = [], [], [], []
    rows = []
    k = 0
    mu_cols = stab.multipliers.shape[1]
    for i in range(len(lam)):
        while k < len(inserts) and inserts[k]["index"] == i:
            b = inserts[k]
            rows.append(dict(b, index=len(new_lam)))
            new_lam.append(b["lam"])
            new_x.append(b["x"])
            new_stable.append(False)
            mu = point_multipliers(system, b["x"], b["lam"], options)
            new_mu.append(np.pad(mu, (0, max(mu_cols - mu.size, 0)), constant_values=np.nan)[:mu_cols])
            k += 1
        new_lam.append(lam[i])
        new_x.append(xs[i])
        new_stable.append(bool(stab.stable[i]))
        new_mu.append(stab.multipliers[i])
    new_folds = [int(i + n_ins[i]) for i in fold_idx]
    for b in stab.bifurcations:
        if b["kind"] == "fold":
            rows.append(dict(b, index=int(b["index"] + n_ins[b["index"]])))
    rows.sort(key=lambda r: r["index"])
    out = StabilityResult(np.array(new_stable), np.array(new_mu).reshape(len(new_lam), mu_cols), rows)
    return new_lam, new_x, out, new_folds, rows


def stability_of_points(system, lam, xs, fold_idx, options, copts, should_stop, breaks, progress=None):
    """Labels, multipliers and inserted bifurcation points; None when interrupted.

    :func:`branch_stability` followed by :func:`insert_bifurcations`.

    Parameters
    ----------
    system : System
        The harmonic-balance system (:func:`hbcont.build_system`) whose solutions are analysed.
    lam : sequence of float
    xs : sequence of arrays
    fold_idx : sequence of int
        As for :func:`branch_stability`.
    options : StabilityOptions or None
        None: the defaults.
    copts : ContinuationOptions
        The corrector settings of the location on the chord.
    should_stop : callable or None
    breaks : sequence of int
        Indices where disconnected pieces start.
    progress : callable, optional
        As for :func:`branch_stability`.

    Returns
    -------
    tuple or None
        What :func:`insert_bifurcations` returns.
    """
    sopts = options or StabilityOptions()
    stab = branch_stability(system, lam, xs, fold_idx, sopts, copts, should_stop=should_stop, breaks=breaks,
                            progress=progress)
    if stab is None:
        return None
    return insert_bifurcations(system, lam, xs, stab, fold_idx, sopts)


def attach_stability(branch: Branch, stab: StabilityResult, bif_rows) -> Branch:
    """Store the labels, multipliers and bifurcation table on ``branch`` (in place).

    Parameters
    ----------
    branch : Branch
    stab : StabilityResult
        Labels (k,) and multipliers (k, n) for the branch's points.
    bif_rows : list of dict
        Bifurcation records (index, lam, kind, status, precision).

    Returns
    -------
    Branch
        ``branch`` itself, with ``stable``, ``multipliers`` and ``bifurcations``.
    """
    branch.arrays["stable"] = np.asarray(stab.stable, dtype=bool)
    branch.arrays["multipliers"] = stab.multipliers
    if bif_rows:
        idx = np.array([b["index"] for b in bif_rows], dtype=int)
        branch.bifurcations = Table(omega=np.array([b["lam"] for b in bif_rows]), amplitude=branch.amplitude[idx],
                                    index=idx, kind=np.array([b["kind"] for b in bif_rows], dtype=object),
                                    status=np.array([b["status"] for b in bif_rows], dtype=object),
                                    precision=np.array([b["precision"] for b in bif_rows]))
    return branch


def add_stability(system, branch: Branch, options: StabilityOptions | None = None,
                  continuation_options: ContinuationOptions | None = None, should_stop=None,
                  progress=None) -> Branch:
    """Floquet multipliers and labels at every point of ``branch``, bifurcations located and inserted.

    If ``should_stop()`` turns true during the computation the branch is
    returned without stability (``attrs["stability"]`` stays True so that a
    resumed run computes it) and a ``reached-end`` termination becomes ``user-stop``.

    Parameters
    ----------
    system : System
        The harmonic-balance system (:func:`hbcont.build_system`) whose solutions are analysed.
    branch : Branch
        A branch of solutions of ``system`` (its ``coefficients`` and ``folds``).
    options : StabilityOptions, optional
    continuation_options : ContinuationOptions, optional
        The corrector settings of the location on the chord.
    should_stop : callable, optional
    progress : callable, optional
        ``progress(Progress)`` as the multipliers are computed (:mod:`hbcont.progress`).

    Returns
    -------
    Branch
        ``branch`` updated in place, or a new branch when bifurcation points were inserted.
    """
    xs = [system.from_coefficients(c) for c in branch.coefficients]
    fold_idx = [int(i) for i in branch.folds.index]
    got = stability_of_points(system, list(branch.omega), xs, fold_idx, options,
                              continuation_options or ContinuationOptions(), should_stop,
                              branch.piece_starts()[1:], progress)
    if got is None:
        branch.attrs["message"] = branch.attrs.get("message", "") + "; stability not computed (interrupted)"
        if branch.termination is Termination.REACHED_END:
            branch.termination = Termination.USER_STOP
        return branch
    lam, xs, stab, new_folds, bif_rows = got
    if len(lam) != len(branch):
        folds = branch.folds.columns
        branch = Branch.from_solutions(system, lam, xs, name=branch.name, kind=branch.kind, attrs=branch.attrs,
                                       termination=branch.termination)
        if len(folds.get("omega", [])):
            folds["index"] = np.array(new_folds, dtype=int)
            folds["amplitude"] = branch.amplitude[folds["index"]]
            branch.folds = Table(**folds)
        branch.attrs["counters"] = dict(branch.attrs.get("counters", {}), points=len(lam))
    return attach_stability(branch, stab, bif_rows)


__all__ = ["StabilityResult", "branch_stability", "insert_bifurcations", "stability_of_points", "attach_stability",
           "add_stability"]
