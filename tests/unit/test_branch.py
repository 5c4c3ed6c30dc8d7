"""Branch.pieces, crossings, at, walk and solution_count against the study functions they replace.

The reference functions are copied verbatim from studies/jumps/run.py and studies/stability/run.py
(and Branch.solution_count) as of commit b3aa88d, before they moved to the library.  The sample
branches are the stored regression branches (ship and p, q grid: one, two and three pieces, with
folds, bifurcations, stability, a sweep with jumps) and small hand-made ones.  On one connected
piece the library equals the old functions; where the old ones interpolated between the last point
of one piece and the first of the next (unrelated solutions), the library leaves those crossings out
and the tests say so.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import hbcont
from hbcont.branch import Branch, Table
from hbcont.errors import Termination

DATA = Path(__file__).resolve().parents[1] / "regression" / "data"


# ------------------------------------------------------------------ the old study functions (reference)
def old_piece(b, k, name):
    starts = list(b.piece_starts()) + [len(b)]
    lo, hi = starts[k], starts[k + 1]
    n = len(b)
    arrays = {key: v[lo:hi] for key, v in b.arrays.items() if v is not None and np.ndim(v) and len(v) == n}

    def rows(t):
        idx = np.asarray(t.index, dtype=int)
        keep = (idx >= lo) & (idx < hi)
        return hbcont.Table(**{c: (v[keep] - lo if c == "index" else v[keep]) for c, v in t.columns.items()})

    attrs = dict(b.attrs)
    attrs["counters"] = {c: v for c, v in b.attrs.get("counters", {}).items() if c != "piece_starts"}
    return hbcont.Branch(name=name, kind=b.kind, omega=b.omega[lo:hi], coefficients=b.coefficients[lo:hi],
                         arrays=arrays, folds=rows(b.folds), bifurcations=rows(b.bifurcations), attrs=attrs)


def old_pieces(b):
    return [old_piece(b, k, f"{b.name}-piece-{k + 1}") for k in range(len(b.piece_starts()))]


def old_stable_crossings(b, w):
    d = np.asarray(b.omega) - w
    st = np.asarray(b.stable, dtype=bool)
    return int(np.count_nonzero((d[:-1] * d[1:] < 0) & st[:-1] & st[1:]) + np.count_nonzero((d == 0) & st))


def old_known_interpolated(b, w):
    """known_coefficients of studies/jumps/run.py before the Newton correction (with the segment index)."""
    d = np.asarray(b.omega) - w
    out = [(int(i), c) for i, c in zip(np.flatnonzero(d == 0), b.coefficients[d == 0])]
    for i in np.flatnonzero(d[:-1] * d[1:] < 0):
        c = b.coefficients[i] + (b.coefficients[i + 1] - b.coefficients[i]) * d[i] / (d[i] - d[i + 1])
        out.append((int(i), c))
    return out


def old_branch_at(branch, i, direction, d):
    w0 = float(branch.omega[i])
    j = i
    sign = 0.0
    while 0 <= j + direction < len(branch):
        k = j + direction
        step = float(branch.omega[k] - branch.omega[j])
        if sign == 0.0:
            sign = np.sign(step)
        elif np.sign(step) != sign:                  # Omega turns back: a fold between j and k
            d = 0.5 * abs(float(branch.omega[j]) - w0)
            return old_branch_at(branch, i, direction, d) if d > 0 else None
        if abs(float(branch.omega[k]) - w0) >= d:
            W = w0 + sign * d
            t = (W - float(branch.omega[j])) / step
            return W, (1.0 - t) * branch.coefficients[j] + t * branch.coefficients[k]
        j = k
    return None


def old_ns_interpolation(branch, i, j, W):
    """The interpolation of task_ns_prepare in studies/stability/run.py (None: outside)."""
    k = next((k for k in range(i, j) if (branch.omega[k] - W) * (branch.omega[k + 1] - W) <= 0), None)
    if k is None:
        return None
    t = (W - branch.omega[k]) / (branch.omega[k + 1] - branch.omega[k])
    return (1 - t) * branch.coefficients[k] + t * branch.coefficients[k + 1]


def old_solution_count(b, omega):
    d = np.asarray(b.omega) - omega
    cross = (np.sign(d[:-1]) * np.sign(d[1:]) < 0) & b._links()
    return int(np.count_nonzero(cross) + np.count_nonzero(d == 0))


# ------------------------------------------------------------------ sample branches
def stored(file, name="continuation"):
    return hbcont.load(DATA / file, name)


BRANCHES = {
    "ship H=7 (one piece)": ("ship_q2_h7.h5", "continuation"),
    "ship H=1 sweep (jumps)": ("ship_q2_h1.h5", "sweep-up"),
    "p=1 q=0.5 (two pieces)": ("pq_p1_q0.5.h5", "continuation"),
    "p=2 q=0.5 (three pieces)": ("pq_p2_q0.5.h5", "continuation"),
}


@pytest.fixture(scope="module", params=sorted(BRANCHES))
def branch(request):
    return stored(*BRANCHES[request.param])


def probe_omegas(b, count=60):
    """Frequencies across the branch, some exactly at branch points, some between two pieces' ends."""
    w = np.asarray(b.omega)
    grid = np.linspace(w.min(), w.max(), count)
    gaps = [0.5 * (w[s - 1] + w[s]) for s in b.piece_starts()[1:] if w[s - 1] != w[s]]
    return np.concatenate([grid, w[:: max(1, len(w) // 15)], gaps])


def cross_piece_segments(b):
    return {s - 1 for s in b.piece_starts()[1:]}


# ------------------------------------------------------------------ pieces
def test_pieces_equal_the_study_function(branch):
    new, old = branch.pieces(), old_pieces(branch)
    assert len(new) == len(old) == len(branch.piece_starts())
    assert sum(len(p) for p in new) == len(branch)
    for a, b in zip(new, old):
        assert (a.name, a.kind) == (b.name, b.kind)
        assert np.array_equal(a.omega, b.omega) and np.array_equal(a.coefficients, b.coefficients)
        assert a.arrays.keys() == b.arrays.keys()
        for k in a.arrays:
            assert np.array_equal(a.arrays[k], b.arrays[k], equal_nan=True), k
        for t in ("folds", "bifurcations"):
            ca, cb = getattr(a, t).columns, getattr(b, t).columns
            assert ca.keys() == cb.keys()
            for c in ca:
                assert np.array_equal(ca[c], cb[c]), (t, c)
        assert a.attrs == b.attrs and a.piece_starts() == [0]
        # the old copy lost the termination (a field since issue 12); the pieces keep the whole run's
        assert a.termination is branch.termination and b.termination is None


def test_pieces_keep_jumps_and_cusps_of_their_range():
    up = stored("ship_q2_h1.h5", "sweep-up")
    assert len(up.jumps) > 0
    (only,) = up.pieces()
    assert np.array_equal(only.jumps.index, up.jumps.index) and np.array_equal(only.jumps.omega_before,
                                                                               up.jumps.omega_before)
    b = two_piece_branch()
    b.jumps = Table(omega_before=np.array([1.0, 2.0]), omega_after=np.array([1.1, 2.1]),
                    amplitude_before=np.ones(2), amplitude_after=np.ones(2), index=np.array([2, 6]),
                    cause=np.array(["fold", "fold"], dtype=object))
    first, second = b.pieces()
    assert list(first.jumps.index) == [2] and list(second.jumps.index) == [1]


# ------------------------------------------------------------------ crossings, at, solution_count
def test_solution_count_is_unchanged(branch):
    for w in probe_omegas(branch):
        assert branch.solution_count(w) == old_solution_count(branch, w)


def test_at_equals_the_old_interpolation_within_pieces(branch):
    skip = cross_piece_segments(branch)
    seen_skip = 0
    for w in probe_omegas(branch):
        old = old_known_interpolated(branch, w)
        kept = [(i, c) for i, c in old if not (i in skip and branch.omega[i] != w)]
        seen_skip += len(old) - len(kept)
        idx, frac = branch.crossings(w)
        got = branch.at(w)
        assert len(got) == len(kept) == branch.solution_count(w)
        order = np.argsort([i for i, _ in kept], kind="stable")
        ref = np.array([kept[k][1] for k in order]).reshape(got.shape)
        # the same points (the old formula c_i + dc d_i / (d_i - d_i+1) rounds differently)
        assert np.allclose(got, ref, rtol=1e-13, atol=1e-15 * np.max(np.abs(branch.coefficients)))
        assert np.all((frac >= 0) & (frac < 1)) and np.all(np.diff(idx) >= 0)
        assert np.allclose(branch.at(w, values="amplitude"),
                           [branch.amplitude[i] + t * (branch.amplitude[min(i + 1, len(branch) - 1)]
                                                       - branch.amplitude[i]) for i, t in zip(idx, frac)])
    # where two pieces' ends lie apart, the old interpolation joined them: those points are left out now
    assert (seen_skip > 0) == any(branch.omega[i] != branch.omega[i + 1] for i in skip)


def test_stable_solution_count_equals_the_study_function_within_pieces(branch):
    skip = cross_piece_segments(branch)
    st = np.asarray(branch.stable, dtype=bool)
    for w in probe_omegas(branch):
        d = np.asarray(branch.omega) - w
        across = sum(1 for i in skip if d[i] * d[i + 1] < 0 and st[i] and st[i + 1])
        assert branch.solution_count(w, stable=True) == old_stable_crossings(branch, w) - across
        assert branch.solution_count(w, stable=True) + branch.solution_count(w, stable=False) == \
            branch.solution_count(w)


def test_ns_interpolation_equals_the_study_function():
    b = stored("ship_q2_h7.h5")
    rows = [r for r in b.bifurcations.rows() if r["kind"] == "neimark-sacker"]
    i, j = sorted(int(r["index"]) for r in rows[:2])
    wi, wj = sorted((b.omega[i], b.omega[j]))
    for W in np.concatenate([np.linspace(wi - 0.01, wj + 0.01, 23), b.omega[i:j + 1]]):
        old = old_ns_interpolation(b, i, j, W)
        inside = [n for n, (k, t) in enumerate(zip(*b.crossings(W))) if i <= k + t <= j]
        assert (old is None) == (not inside)
        if inside:
            assert np.array_equal(b.at(W)[inside[0]], old)


# ------------------------------------------------------------------ walk
def test_walk_equals_the_study_function_on_one_piece():
    b = stored("ship_q2_h7.h5")
    marks = [int(r["index"]) for r in b.bifurcations.rows()] + [0, 5, len(b) // 2, len(b) - 1]
    checked = 0
    for i in marks:
        for direction in (1, -1):
            for d in (1e-4, 2.5e-3, 0.01, 0.3, 5.0):
                new, old = b.walk(i, d, direction), old_branch_at(b, i, direction, d)
                assert (new is None) == (old is None), (i, direction, d)
                if new is not None:
                    assert new[0] == old[0] and np.array_equal(new[1], old[1])
                    checked += 1
    assert checked > 40


def test_walk_stays_on_its_piece():
    b = stored("pq_p2_q0.5.h5")
    for s in b.piece_starts()[1:]:
        old = old_branch_at(b, s - 1, 1, 1e-6)       # the old walk went on to the next piece
        assert old is not None
        assert b.walk(s - 1, 1e-6, 1) is None and b.walk(s, 1e-6, -1) is None
    i = b.piece_starts()[1] + 3
    assert b.walk(i, 1e-4, 1) is not None and b.walk(i, 1e-4, 1)[0] == old_branch_at(b, i, 1, 1e-4)[0]


def two_piece_branch():
    """omega 0 1 2 1.5 0.5 | 3 2 (a fold at index 2; the second piece runs down)."""
    return Branch(name="b", kind="continuation", omega=np.array([0.0, 1.0, 2.0, 1.5, 0.5, 3.0, 2.0]),
                  coefficients=np.arange(14.0).reshape(7, 2), termination=Termination.REACHED_END,
                  attrs={"counters": {"piece_starts": [0, 5], "steps": 7}},
                  arrays={"stable": np.array([1, 1, 0, 0, 1, 1, 1], dtype=bool)},
                  folds=Table(omega=np.array([2.0]), amplitude=np.ones(1), index=np.array([2]),
                              precision=np.zeros(1), status=np.array(["located"], dtype=object)))


def test_small_branch_by_hand():
    b = two_piece_branch()
    idx, frac = b.crossings(1.0)
    assert list(idx) == [1, 3] and np.allclose(frac, [0.0, 0.5])
    assert np.allclose(b.at(1.0), [[2.0, 3.0], [7.0, 8.0]])
    assert b.solution_count(2.5) == 1          # 0.5 -> 3 joins two pieces: no crossing there
    assert b.solution_count(1.2, stable=True) == 0 and b.solution_count(1.2, stable=False) == 2
    assert b.walk(1, 0.4, 1) == (1.4, pytest.approx(np.array([2.8, 3.8])))
    assert b.walk(0, 5.0, 1)[0] == 1.0         # turns back at the fold (2): half of the 2 reached there
    assert b.walk(4, 1.0, 1) is None           # the end of the first piece
    first, second = b.pieces()
    assert [len(first), len(second)] == [5, 2] and list(first.folds.index) == [2] and len(second.folds) == 0
    assert first.attrs["counters"] == {"steps": 7} and second.termination is Termination.REACHED_END
    empty = Branch(name="e", kind="points", omega=np.zeros(0), coefficients=np.zeros((0, 3)))
    assert empty.solution_count(1.0) == 0 and empty.at(1.0).shape == (0, 3) and len(empty.pieces()) == 1
