"""Stability labels along a branch and the bifurcations between them.

Every point gets its Floquet multipliers (Hill's method) and a label
(stable when all |mu| <= 1 + tol).  Where the number of unstable
multipliers changes between neighbouring points the change is classified by
the multipliers that crossed the unit circle:

* a real multiplier through +1 at a located fold: ``"fold"`` (the fold point
  itself, already located to the continuation's fold tolerance);
* a real multiplier through +1 away from a fold: ``"branch-point"``;
* a real multiplier through -1: ``"period-doubling"``;
* a complex pair: ``"neimark-sacker"``.

Period-doubling, Neimark–Sacker and branch points are located by regula falsi
on a test function along the chord between the two points, each trial point
corrected onto the branch.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..continuation.folds import correct_on_chord
from ..options import ContinuationOptions, StabilityOptions
from ..solvers.bracket import falsi_point, illinois_update
from .hill import floquet_exponents_batch, floquet_multipliers
from .monodromy import fastest_frequency, mean_matrix, monodromy_multipliers


@dataclass
class StabilityResult:
    stable: np.ndarray
    multipliers: np.ndarray
    bifurcations: list = field(default_factory=list)   # dicts: index, lam, x, kind, status, precision


def hill_harmonics(system, options: StabilityOptions, n_states: int) -> int:
    """H_s of the Hill matrix: the requested (or the solution's) H, capped by ``options.max_size``."""
    H = system.harmonics if options.harmonics is None else options.harmonics
    cap = max(1, (options.max_size // max(n_states, 1) - 1) // 2)
    return int(min(H, cap))


def _check_options(options):
    if not isinstance(options, StabilityOptions):
        from ..errors import InputError
        raise InputError("stability_options", type(options).__name__, "pass a hbcont.options.StabilityOptions")


def _method(system, psys, Hs: int, options: StabilityOptions) -> str:
    """``options.method``, with "auto" resolved for this point (see :class:`StabilityOptions`)."""
    method = options.method
    if method != "auto":
        return method
    if system.harmonics < options.monodromy_min_harmonics:
        return "hill"
    limit = (Hs + 0.5) * psys.Omega / options.hill_margin
    # |eigenvalue| <= max row sum (Gershgorin): skip the eigen-solve when that already decides
    resolved = np.abs(mean_matrix(psys)).sum(axis=1).max() <= limit or fastest_frequency(psys) <= limit
    return "hill" if resolved else "monodromy"


def points_multipliers(system, xs, lams, options: StabilityOptions, should_stop=None, chunk: int = 128):
    """Floquet multipliers of many solutions ``(x_i, lam_i)``: a list of arrays, largest modulus first.

    The same numbers as :func:`point_multipliers` point by point; the points
    solved by Hill's method are grouped by problem size and their Hill matrices
    built and eigen-solved as stacks of up to ``chunk`` (the Python cost per
    point is what dominates small systems).  Returns None when ``should_stop()``
    becomes true (polled at every point).
    """
    _check_options(options)
    H = system.harmonics if options.harmonics is None else options.harmonics
    out = [None] * len(xs)
    groups = {}
    many = getattr(system, "variational_systems", None)
    systems = many(xs, lams, 2 * H, mode_cutoff=options.mode_cutoff) if many is not None and len(xs) else None
    for i, (x, w) in enumerate(zip(xs, lams)):
        if should_stop is not None and should_stop():
            return None
        psys = systems[i] if systems is not None else system.variational_system(x, w, 2 * H,
                                                                                mode_cutoff=options.mode_cutoff)
        Hs = hill_harmonics(system, options, psys.n)
        if _method(system, psys, Hs, options) == "monodromy":
            out[i] = monodromy_multipliers(psys)
        else:
            groups.setdefault((psys.n, psys.B.shape[0], Hs), []).append((i, psys))
    for (_, _, Hs), items in groups.items():
        for start in range(0, len(items), chunk):
            part = items[start:start + chunk]
            if should_stop is not None and should_stop():
                return None
            exps = floquet_exponents_batch([ps for _, ps in part], Hs, options.sorting)
            for (i, ps), ex in zip(part, exps):
                out[i] = np.exp(ex * ps.period)
    return out


def point_multipliers(system, x, lam, options: StabilityOptions):
    """Floquet multipliers of one solution (Hill's method or the monodromy matrix, ``options.method``)."""
    _check_options(options)
    H = system.harmonics if options.harmonics is None else options.harmonics
    psys = system.variational_system(x, lam, 2 * H, mode_cutoff=options.mode_cutoff)
    Hs = hill_harmonics(system, options, psys.n)
    if _method(system, psys, Hs, options) == "monodromy":
        return monodromy_multipliers(psys)
    return floquet_multipliers(psys, Hs, options.sorting)


def stack_multipliers(mus) -> np.ndarray:
    """Multipliers of several points as one (n, k) array, padded with nan (k may vary along a branch)."""
    k = max((np.size(m) for m in mus), default=0)
    out = np.full((len(mus), k), np.nan, dtype=complex)
    for i, m in enumerate(mus):
        out[i, :np.size(m)] = m
    return out


def _n_unstable(mu, tol):
    return int(np.count_nonzero(np.abs(mu) > 1.0 + tol))


def _crossing_kind(mu_a, mu_b, tol):
    """Type of the multiplier(s) that crossed between two points."""
    unstable_b = _n_unstable(mu_b, tol) > _n_unstable(mu_a, tol)
    mu = mu_b if unstable_b else mu_a
    out = mu[np.abs(mu) > 1.0 + tol]
    if out.size == 0:
        out = mu[:1]
    c = out[np.argmin(np.abs(np.abs(out) - 1.0))]
    if abs(c.imag) > 1e-6 * max(1.0, abs(c)):
        return "neimark-sacker"
    return "period-doubling" if c.real < 0 else "branch-point"


def _test_value(mu, kind):
    if kind == "neimark-sacker":
        cpx = mu[np.abs(mu.imag) > 1e-9]
        return float(np.max(np.abs(cpx)) - 1.0) if cpx.size else -1.0
    real = mu[np.abs(mu.imag) <= 1e-9].real
    if kind == "period-doubling":
        neg = real[real < 0]
        return float(np.max(-neg) - 1.0) if neg.size else -1.0
    pos = real[real > 0]
    return float(np.max(pos) - 1.0) if pos.size else -1.0


def _locate(system, ya, yb, kind, options, copts, mu_a, mu_b):
    """Regula falsi (Illinois variant) on the test function along the chord ya -> yb.

    ``mu_a``, ``mu_b``: the multipliers already known at the two branch points (the ends of the chord).
    """
    def test(s):
        y, _, _ = correct_on_chord(system, ya, yb - ya, s, tol=copts.xtol, x_floor=copts.x_floor,
                                   max_iter=2 * copts.max_iter)
        return _test_value(point_multipliers(system, y[:-1], y[-1], options), kind), y

    a, b = 0.0, 1.0
    fa, y_a = _test_value(mu_a, kind), ya
    fb, y_b = _test_value(mu_b, kind), yb
    if fa * fb > 0:
        return (y_a if abs(fa) < abs(fb) else y_b), "bracketed", 1.0
    side = 0
    y = y_a
    for _ in range(80):
        s = falsi_point(a, fa, b, fb)
        fs, y = test(s)
        if fs == 0.0:
            return y, "located", 0.0
        a, fa, b, fb, side = illinois_update(a, fa, b, fb, s, fs, side)
        if abs(b - a) <= options.locate_tol:
            return y, "located", abs(b - a)
    return y, "bracketed", abs(b - a)


def branch_stability(system, lam, xs, fold_indices=(), options: StabilityOptions = StabilityOptions(),
                     continuation_options: ContinuationOptions = ContinuationOptions(),
                     should_stop=None, fold_reach: int = 3, breaks=()) -> StabilityResult | None:
    """Multipliers, labels and located bifurcations for the points of a branch.

    Returns None when ``should_stop()`` becomes true (polled at every point).
    ``breaks`` lists indices where a new, disconnected piece of the curve starts.
    Every located fold is a ``"fold"`` bifurcation, and a label change within
    ``fold_reach`` points of a located fold is attributed to that fold (with a
    reduced Hill truncation the multiplier crossing +1 can sit a point or two
    away from the exact harmonic-balance fold; at the fold itself the
    multiplier is 1 and the label is taken from the unstable side).  A
    period-doubling or Neimark–Sacker point closer than that to a fold is
    therefore not reported separately.
    """
    lam = np.asarray(lam, dtype=float)
    mus = points_multipliers(system, xs, lam, options, should_stop=should_stop)
    if mus is None:
        return None
    k = max((m.size for m in mus), default=0)
    M = np.full((len(mus), k), np.nan, dtype=complex)
    for i, m in enumerate(mus):
        M[i, :m.size] = m
    nun = np.array([_n_unstable(m, options.tol) for m in mus], dtype=int)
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
        if any(min(abs(j - i), abs(j - i - 1)) <= fold_reach for j in folds):
            continue  # the located fold (its record is already in the list)
        kind = _crossing_kind(mus[i], mus[i + 1], options.tol)
        ya = np.append(xs[i], lam[i])
        yb = np.append(xs[i + 1], lam[i + 1])
        y, status, prec = _locate(system, ya, yb, kind, options, continuation_options, mus[i], mus[i + 1])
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
