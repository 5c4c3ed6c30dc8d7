"""The paper's cases with jumps (Xiong, Xing & Price 2004, section 7.2, Figs. 11-16).

Run from the repository root:

    python3 studies/jumps/run.py [--workers 2] [--figures-only] [--quick]

For every case in ``studies/jumps/cases/*.toml`` (first harmonic, H = 1, the paper's order):

* ``hbcont.compare``: the continuation branch from Omega = 0.05 (with the pieces of the response
  curve that enter the window at either end) with stability by Hill's method, and the naive up
  and down sweeps (step 0.005, the paper's method), each sweep jump matched to a fold;
* an independent count of all first-harmonic solutions at the midpoints of the sweep grid
  (``PaperFirstHarmonic.all_solutions``, the paper's closed form).  Where it finds solutions
  that no traced curve crosses (``Branch.at``: the traced curves' crossings, Newton-corrected), the
  curve through one of them is traced (``hbcont.continuation.pieces.continue_through``, both ways):
  this finds the isolas from the independent count, not from the fresh starts that
  ``hbcont.trace(..., isolas=N)`` searches (the traced branch is the default ``trace``, without isolas);
* which stable solutions neither sweep visits, and which unstable ones a sweep does visit.

For cases 1, 3 and 6 (rigid and flexible q = 2, and p = q = 2 with C, 40C, 100C), also
``hbcont.trace`` at H = 7 (Hill with H_s = 7, checked with H_s = 14) and the H = 1 isolas at H = 7.
For p = q = 2: traces at intermediate C with the solution count, and ``hbcont.fold_curves`` in C
for the cusps, the values of C at which a fold pair disappears.

Writes ``results/jumps/*.h5``, ``docs/figures/jumps_*.png`` and ``studies/jumps/summary.json``
(every number quoted in ``docs/jumps.md``).  Only wiring lives here: library calls, counts and
comparisons of their results, and matplotlib.
"""
from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    # Hill's method is one dense eigenproblem per point; on a busy 2-core machine a
    # multithreaded BLAS makes it about 10x slower (see README.md).
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import subprocess  # noqa: E402
import time  # noqa: E402
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait  # noqa: E402
from pathlib import Path  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hbcont  # noqa: E402
from hbcont.analyses.trace import continuation_branch  # noqa: E402
from hbcont.continuation.pieces import continue_through, is_closed  # noqa: E402
from hbcont.options import ContinuationOptions, StabilityOptions  # noqa: E402
from hbcont.postprocess.jumps import match_jumps  # noqa: E402
from hbcont.stability.branch import add_stability  # noqa: E402
from hbcont.stability.multipliers import point_multipliers  # noqa: E402
from hbcont.plotting import plot_branch, plot_comparison  # noqa: E402

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
CASES_DIR = HERE / "cases"
RESULTS = ROOT / "results" / "jumps"
FIGURES = ROOT / "docs" / "figures"
SUMMARY = HERE / "summary.json"

STEP = 0.005                 # sweep step in Omega
PER_DECADE = 1000            # amplitude grid of the independent solution count (per decade of Delta_1)
C0 = 2.0e3                   # the paper's C, N (s/m)^p
C_SCAN = (2, 5, 10, 15, 20, 30)   # multiples of C0 between the paper's C and 40C (p = q = 2)
SCAN_COUNT_GRID = np.arange(0.2525, 0.75, 0.005)   # where the C scan also counts all first-harmonic solutions
E_K_AT = (0.3, 0.38, 0.7, 1.0, 1.3, 1.5, 2.0, 2.5)   # Omegas at which E_k (sweep and all solutions) is quoted
MAX_EXTRA_BRANCHES = 3      # continuations started from solutions that no traced branch reaches
PER_DECADE_EDGES = 10000     # finer amplitude grid for the count at the window edges
REFERENCES = ("rigid_p1_q1", "flexible_p1_q1")          # linear isolators: trace only
CASES = (
    "rigid_p1_q2", "rigid_p1_q0.5",                      # Fig. 11
    "flexible_p1_q2", "flexible_p1_q0.5",                # Fig. 12
    "flexible_p0.5_q0.5", "flexible_p2_q0.5",            # Fig. 13
    "flexible_p0.5_q2", "flexible_p2_q2",                # Fig. 14
    "rigid_p2_q2", "rigid_p2_q2_40C", "rigid_p2_q2_100C",            # Fig. 16, rigid
    "flexible_p2_q2_40C", "flexible_p2_q2_100C",         # Fig. 16, flexible (C: flexible_p2_q2)
)
H7_CASES = ("flexible_p1_q2", "flexible_p2_q2", "flexible_p2_q2_40C", "flexible_p2_q2_100C",
            "rigid_p1_q2", "rigid_p2_q2", "rigid_p2_q2_40C", "rigid_p2_q2_100C")
MAIN_KEYS = ("continuation", "sweep-up", "sweep-down")
SHIPS = ("flexible", "rigid")                              # of the p = q = 2 C scan and fold curves
#: ``--quick``: a smoke run of every task on one case with an isola (and its H = 7 continuation), its linear
#: reference and the rigid ship's C scan and fold curves; writes results/jumps/quick/ (summary and one
#: figure), never the committed summary.json and docs/figures
QUICK = {"cases": ("flexible_p1_q2",), "references": ("flexible_p1_q1",), "h7": ("flexible_p1_q2",),
         "ships": ("rigid",)}
# Hill's method at H = 7 uses H_s = 7 harmonics (a 180 x 180 matrix for the flexible ship).  hbcont's
# default StabilityOptions.max_size = 96 caps H_s at 3 for the flexible ship, which mislabels the
# low-frequency (superharmonic) region; see docs/jumps.md.
H7_STABILITY = StabilityOptions(harmonics=7, max_size=10_000)
HILL_CHECK = 14    # H_s of the check of the H = 7 labels at the middle of every stability segment

plt.rcParams.update({"font.size": 9, "axes.labelsize": 10, "legend.fontsize": 7, "lines.linewidth": 1.2,
                     "savefig.dpi": 150, "figure.dpi": 100})


# ------------------------------------------------------------------ small helpers
def config(name):
    return hbcont.load_config(CASES_DIR / f"{name}.toml")


def plain(o):
    """numpy scalars/arrays -> JSON types (NaN -> None)."""
    if isinstance(o, dict):
        return {str(k): plain(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [plain(v) for v in o]
    if isinstance(o, np.ndarray):
        return plain(o.tolist())
    if isinstance(o, (np.bool_, bool)):
        return bool(o)
    if isinstance(o, (np.integer, int)):
        return int(o)
    if isinstance(o, (np.floating, float)):
        return None if not np.isfinite(o) else float(o)
    return o


def ranges(values, keep, step):
    """[first, last] of the runs of consecutive grid values where ``keep`` is True."""
    out = []
    for v, k in zip(values, keep):
        if not k:
            continue
        if out and v - out[-1][1] <= 1.5 * step:
            out[-1][1] = v
        else:
            out.append([v, v])
    return [[round(float(a), 6), round(float(b), 6)] for a, b in out]


def segments(b):
    """Stability segments along the branch (in arclength order)."""
    st = np.asarray(b.stable, dtype=bool)
    cuts = np.flatnonzero(st[1:] != st[:-1]) + 1
    edges = np.concatenate([[0], cuts, [len(st)]])
    return [{"stable": bool(st[a]), "omega_from": b.omega[a], "omega_to": b.omega[e - 1], "points": int(e - a),
             "amplitude_from": b.amplitude[a], "amplitude_to": b.amplitude[e - 1]}
            for a, e in zip(edges[:-1], edges[1:])]


def hill_check(cfg, b):
    """Stability label of the middle point of every segment, recomputed with a larger Hill truncation."""
    H = b.attrs.get("harmonics", 1)
    system = hbcont.build_system(cfg.with_overrides(harmonics=H))
    opts = StabilityOptions(harmonics=HILL_CHECK, max_size=10_000)
    st = np.asarray(b.stable, dtype=bool)
    cuts = np.flatnonzero(st[1:] != st[:-1]) + 1
    rows = []
    for a, e in zip(np.concatenate([[0], cuts]), np.concatenate([cuts, [len(st)]])):
        i = int((a + e - 1) // 2)
        mu = point_multipliers(system, system.from_coefficients(b.coefficients[i]), float(b.omega[i]), opts)
        mu_max = float(np.max(np.abs(mu)))
        rows.append({"omega": b.omega[i], "amplitude": b.amplitude[i], "stable_label": bool(st[i]),
                     "max_abs_multiplier": float(np.nanmax(np.abs(b.multipliers[i]))),
                     "max_abs_multiplier_check": mu_max, "agrees": bool((mu_max <= 1.0 + opts.tol) == st[i])})
    return {"check_harmonics": HILL_CHECK, "segments": len(rows),
            "disagreements": sum(not r["agrees"] for r in rows), "points": rows}


def harmonic_content(b, i):
    """|Delta_k| / |Delta_1|, k = 2..H, at point i (coefficients [a0, a1, b1, ..., aH, bH])."""
    c = b.coefficients[i]
    amp = np.hypot(c[1::2], c[2::2])
    return [round(float(a / amp[0]), 5) for a in amp[1:]]


def describe(b):
    """Folds, bifurcations, jump regions, stability segments and counters of a continuation branch."""
    d = {"points": len(b), "termination": b.termination, "counters": b.attrs.get("counters", {}),
         "harmonics": b.attrs.get("harmonics"),
         "folds": [{"omega": r["omega"], "amplitude": r["amplitude"], "E_k": b.E_k[int(r["index"])],
                    "status": r["status"], "precision": r["precision"]} for r in b.folds.rows()],
         "bifurcations": [{"omega": r["omega"], "kind": r["kind"], "amplitude": r["amplitude"],
                           "E_k": b.E_k[int(r["index"])], "status": r["status"]}
                          for r in b.bifurcations.rows() if r["kind"] != "fold"],
         "jump_regions": b.jump_regions(),
         "max_amplitude": {"omega": b.omega[np.argmax(b.amplitude)], "value": np.max(b.amplitude)},
         "max_E_k": {"omega": b.omega[np.argmax(b.E_k)], "value": np.max(b.E_k)},
         "max_power_balance_error": np.max(np.abs(b.balance))}
    if b.stable is not None:
        d["stability_segments"] = segments(b)
        d["unstable_points"] = int(np.count_nonzero(~np.asarray(b.stable, dtype=bool)))
    if b.attrs.get("harmonics", 1) > 1:
        for row, r in zip(d["folds"], b.folds.rows()):
            row["harmonic_content"] = harmonic_content(b, int(r["index"]))
        for row, r in zip(d["bifurcations"], [r for r in b.bifurcations.rows() if r["kind"] != "fold"]):
            row["harmonic_content"] = harmonic_content(b, int(r["index"]))
    return d


def describe_sweep(s, folds):
    """Jumps of a sweep (matched to all located folds), its unstable points and failed attempts."""
    jumps = match_jumps(s.jumps, folds)
    rows = []
    for r in jumps.rows():
        i = int(r["index"])
        rows.append({"omega_before": r["omega_before"], "omega_after": r["omega_after"],
                     "amplitude_before": r["amplitude_before"], "amplitude_after": r["amplitude_after"],
                     "E_k_before": s.E_k[i - 1], "E_k_after": s.E_k[i],
                     "E_k_change_dB": 10.0 * np.log10(s.E_k[i] / s.E_k[i - 1]),
                     "cause": r["cause"], "nearest_fold": r["nearest_fold"], "fold_distance": r["fold_distance"],
                     "fold_within_step": r["within_step"]})
    st = np.asarray(s.stable, dtype=bool)
    order = np.argsort(s.omega)
    return {"points": len(s), "termination": s.termination, "failed_attempts": s.attrs.get("failed_attempts", 0),
            "jumps": rows, "unstable_points": int(np.count_nonzero(~st)),
            "unstable_omega_ranges": ranges(s.omega[order], ~st[order], STEP),
            "max_E_k": {"omega": s.omega[np.argmax(s.E_k)], "value": np.max(s.E_k)},
            "max_amplitude": {"omega": s.omega[np.argmax(s.amplitude)], "value": np.max(s.amplitude)}}


def sweep_solutions(sweeps):
    """grid index -> list of (coefficients, stable) of the distinct sweep solutions there."""
    out = {}
    for s in sweeps:
        for w, c, st in zip(s.omega, s.coefficients, s.stable):
            sols = out.setdefault(int(round(w / STEP)), [])
            if not any(np.linalg.norm(c - c2) <= 1e-6 * np.linalg.norm(c) for c2, _ in sols):
                sols.append((c, bool(st)))
    return out


def continuation_from(cfg, coeffs, omega, name, stability_options=None):
    """The curve through the solution ``coeffs`` at ``omega`` (``pieces.continue_through``), as one or two
    branches with stability: one run across the window from an edge, the two halves from inside.

    hbcont.trace starts only at the window edges and from its own start guesses; these starts come
    from the independent closed-form count.
    """
    system = hbcont.build_system(cfg)
    a = cfg.analysis
    opts = ContinuationOptions()   # the config's ds_max, as hbcont.trace uses it
    if a.get("ds_max") is not None:
        opts = opts.replace(ds_max=a["ds_max"], ds0=min(opts.ds0, a["ds_max"]))
    runs = continue_through(system, system.from_coefficients(np.asarray(coeffs, dtype=float)), omega,
                            (a["omega_min"], a["omega_max"]), opts)
    out = []
    for tag, res in runs:
        b = continuation_branch(system, cfg, res, name=f"{name}-{tag}" if len(runs) > 1 else name, direction=tag,
                                opts=opts, stability=False)
        b = add_stability(system, b, stability_options)
        b.attrs.update(started_at=omega, stability=True)
        out.append(b)
    return out, is_closed(runs)


def known_coefficients(cfg, branches, w):
    """The solutions of the given branches at Omega = w, Newton-corrected from their crossings (``Branch.at``)."""
    system = hbcont.build_system(cfg)
    out = []
    for b in branches:
        for c in b.at(w):
            try:
                sol = hbcont.solve(cfg, w, x0=system.from_coefficients(c), stability=False)
                out.append(sol.coefficients[0])
            except hbcont.ConvergenceError:   # keep the interpolated point (counted, not exact)
                out.append(c)
    return out


def count(branches, grid):
    return np.array([sum(b.solution_count(w) for b in branches) for w in grid])


# ------------------------------------------------------------------ tasks (run in worker processes)
def task_h1(name):
    """H = 1: continuation + sweeps (compare), the independent solution count, the branches it misses."""
    cfg = config(name)
    a = cfg.analysis
    iso, ship = cfg.sections["isolator"], cfg.sections["ship"]
    out = {"config": f"studies/jumps/cases/{name}.toml", "elastic_modes": ship["elastic_modes"],
           "p": iso["p"], "q": iso["q"], "C": iso["damping"], "C_over_paper_C": iso["damping"] / C0,
           "runtime_s": {}}
    t0 = time.perf_counter()
    if name in REFERENCES:
        branches = {"continuation": hbcont.trace(cfg)}
    else:
        branches = hbcont.compare(cfg, step=STEP)
    out["runtime_s"]["compare" if name not in REFERENCES else "trace"] = time.perf_counter() - t0
    cont = branches["continuation"]

    if name in REFERENCES:   # a linear isolator: one solution at every Omega
        out["continuation"] = describe(cont)
        out["E_k_at"] = {f"{x:g}": float(np.interp(x, cont.omega, cont.E_k)) for x in E_K_AT}
        hbcont.save(list(branches.values()), RESULTS / f"{name}_H1.h5")
        out["runtime_s"]["total"] = time.perf_counter() - t0
        return out

    # independent count of the first-harmonic solutions (the paper's closed form)
    t1 = time.perf_counter()
    exact = hbcont.build_system(cfg, method="paper").res
    grid = np.arange(a["omega_min"] + 0.5 * STEP, a["omega_max"], STEP)
    n_exact = np.array([len(exact.all_solutions(w, per_decade=PER_DECADE)) for w in grid])
    curves = [cont]
    n_branch = count(curves, grid)
    out["runtime_s"]["solution_count"] = time.perf_counter() - t1
    out["count_after_continuation_from_omega_min"] = mismatch(grid, n_exact, n_branch)

    # solutions that no traced branch reaches: first at the window edges (a branch that leaves and
    # re-enters the window on one side), then inside (an isola); continue from one of them
    extra = []
    t2 = time.perf_counter()

    def missing(w, per_decade):
        known = known_coefficients(cfg, curves, w)
        sols = [exact.coefficients(X) for X in exact.all_solutions(w, per_decade=per_decade)]
        return [c for c in sols if not any(np.linalg.norm(c - k) <= 1e-6 * np.linalg.norm(k) for k in known)]

    for attempt in range(MAX_EXTRA_BRANCHES):
        seeds = [(w, missing(w, PER_DECADE_EDGES)) for w in (a["omega_max"], a["omega_min"])]
        w, new = next(((w, m) for w, m in seeds if m), (None, []))
        if not new:
            miss = ranges(grid, n_exact > n_branch, STEP)
            if not miss:
                break
            # a quarter step off the count grid, so that the start point is not counted twice
            w = float(grid[np.argmin(np.abs(grid - 0.5 * (miss[0][0] + miss[0][1])))] + 0.25 * STEP)
            new = missing(w, PER_DECADE)
            if not new:
                break
        found, closed = continuation_from(cfg, new[0], w, f"extra-{attempt + 1}")
        kind = "isola" if closed else ("detached" if len(found) == 1 else "extra")
        for h in found:
            h.name = h.name.replace("extra", kind)
            extra.append((h, f"continuation from a solution missing at Omega = {w:.4f}"))
            curves.append(h)
        out.setdefault("extra_seeds", []).append({"omega": w, "coefficients": new[0], "kind": kind})
        n_branch = count(curves, grid)
    out["runtime_s"]["extra_branches"] = time.perf_counter() - t2
    for b, _ in extra:
        branches[b.name] = b
    listed = [(pc, "hbcont.trace (a piece of the continuation branch)") for pc in cont.pieces()] + extra
    out["curves"] = [dict(describe(b), name=b.name, found_by=how, omega_range=[np.min(b.omega), np.max(b.omega)],
                          starts_and_ends_at=[b.omega[0], b.omega[-1]]) for b, how in listed]
    out["continuation_pieces"] = len(cont.piece_starts())
    out["solution_count"] = dict(mismatch(grid, n_exact, n_branch),
                                 grid=f"{len(grid)} midpoints of the sweep grid, {grid[0]:.4f} to {grid[-1]:.4f}",
                                 omega_ranges_by_count={int(k): ranges(grid, n_exact == k, STEP)
                                                        for k in np.unique(n_exact)})
    out["continuation"] = describe(cont)

    if name not in REFERENCES:
        folds_all = hbcont.Table(omega=np.concatenate([b.folds.omega for b in curves]))
        out["sweeps"] = {k: describe_sweep(branches[k], folds_all) for k in ("sweep-up", "sweep-down")}
        # stable solutions that neither sweep visits; unstable ones a sweep does visit
        seen = sweep_solutions([branches["sweep-up"], branches["sweep-down"]])
        keys = sorted(k for k in seen if a["omega_min"] + 1e-9 < k * STEP < a["omega_max"] - 1e-9)
        w = np.array([k * STEP for k in keys])
        n_st = np.array([sum(b.solution_count(x, stable=True) for b in curves) for x in w])
        n_seen = np.array([sum(st for _, st in seen[k]) for k in keys])
        out["stable_solutions_missed_by_both_sweeps"] = ranges(w, n_st > n_seen, STEP)
        out["unstable_solutions_visited_by_a_sweep"] = ranges(
            w, np.array([any(not st for _, st in seen[k]) for k in keys]), STEP)
        up = branches["sweep-up"]
        out["E_k_up_sweep_at"] = {f"{x:g}": up.E_k[int(np.argmin(np.abs(up.omega - x)))] for x in E_K_AT}
        # every solution at those Omegas (Newton-corrected from the traced curves), with its stability
        out["solutions_at"] = {}
        for x in E_K_AT:
            rows = []
            for c in known_coefficients(cfg, curves, x):
                sol = hbcont.solve(cfg, x, x0=hbcont.build_system(cfg).from_coefficients(c))
                rows.append({"amplitude": sol.amplitude[0], "E_k": sol.E_k[0], "stable": bool(sol.stable[0])})
            out["solutions_at"][f"{x:g}"] = sorted(rows, key=lambda r: r["amplitude"])
    hbcont.save(list(branches.values()), RESULTS / f"{name}_H1.h5")
    out["runtime_s"]["total"] = time.perf_counter() - t0
    return out


def mismatch(grid, n_exact, n_branch):
    """Where the independent count and the traced branches disagree, grouped by the two counts."""
    rows = []
    for e, b in sorted(set(zip(n_exact[n_exact != n_branch].tolist(), n_branch[n_exact != n_branch].tolist()))):
        k = (n_exact == e) & (n_branch == b)
        rows.append({"exact": e, "branches": b, "omega_ranges": ranges(grid, k, STEP), "points": int(k.sum())})
    return {"mismatches": rows}


def task_h7_isola(name, seeds):
    """The isolas found at H = 1, continued at H = 7 from the H = 1 seed (higher harmonics zero)."""
    t0 = time.perf_counter()
    cfg = config(name).with_overrides(harmonics=7)
    out, branches = [], []
    for k, seed in enumerate(seeds):
        c = np.zeros(15)
        c[:3] = seed["coefficients"]
        halves, _ = continuation_from(cfg, c, seed["omega"], f"isola-{k + 1}", stability_options=H7_STABILITY)
        branches += halves
        out += [dict(describe(b), name=b.name, omega_range=[np.min(b.omega), np.max(b.omega)],
                     starts_and_ends_at=[b.omega[0], b.omega[-1]]) for b in halves]
    if branches:
        hbcont.save(branches, RESULTS / f"{name}_H7_isolas.h5")
    return {"branches": out, "runtime_s": time.perf_counter() - t0}


def task_h7(name):
    t0 = time.perf_counter()
    cfg = config(name)
    b = hbcont.trace(cfg, harmonics=7, name="continuation", stability_options=H7_STABILITY)
    t_trace = time.perf_counter() - t0
    hbcont.save([b], RESULTS / f"{name}_H7.h5")
    out = describe(b)
    out["hill_harmonics"] = H7_STABILITY.harmonics
    out["hill_check"] = hill_check(cfg, b)
    out["runtime_s"] = time.perf_counter() - t0
    out["runtime_trace_s"] = t_trace
    return out


def task_cscan(ship):
    """p = q = 2: the branch at C between the paper's C and 40C (no stability: only folds are needed), and
    the independent solution count in SCAN_COUNT_GRID (isolas are not on the traced branch)."""
    t0 = time.perf_counter()
    base = config(f"{ship}_p2_q2")
    rows, branches = [], []
    for m in C_SCAN:
        b = hbcont.trace(base.set_value("isolator.damping", m * C0), stability=False, name=f"C_x{m:g}",
                         raise_on_failure=False)
        branches.append(b)
        exact = hbcont.build_system(base.set_value("isolator.damping", m * C0), method="paper").res
        n = np.array([len(exact.all_solutions(w, per_decade=PER_DECADE)) for w in SCAN_COUNT_GRID])
        rows.append({"C_over_paper_C": m, "C": m * C0, "termination": b.termination, "points": len(b),
                     "pieces": len(b.piece_starts()),
                     "folds": [r["omega"] for r in b.folds.rows()], "jump_regions": b.jump_regions(),
                     "count_in": [SCAN_COUNT_GRID[0], SCAN_COUNT_GRID[-1]],
                     "max_count": int(n.max()), "count_above_one": ranges(SCAN_COUNT_GRID, n > 1, STEP),
                     "branch_count_mismatch": ranges(SCAN_COUNT_GRID, n != count([b], SCAN_COUNT_GRID), STEP)})
    hbcont.save(branches, RESULTS / f"cscan_{ship}_H1.h5")
    return {"runs": rows, "runtime_s": time.perf_counter() - t0}


def task_fold_curves(ship):
    """Fold curves in (Omega, C) from the folds at the paper's C; their cusps (if hbcont has fold_curves)."""
    fn = getattr(hbcont, "fold_curves", None)
    if fn is None:
        return {"available": False}
    t0 = time.perf_counter()
    try:
        curves = fn(config(f"{ship}_p2_q2"), "isolator.damping", (C0, 100 * C0))
    except Exception as exc:  # a new, still changing API: record the failure, keep the study running
        return {"available": True, "error": f"{type(exc).__name__}: {exc}", "runtime_s": time.perf_counter() - t0}
    cusps = {}
    for c in curves:
        for r in c.cusps.rows():
            key = f"{r['param_value']:.6e}"
            cusps.setdefault(key, {"C": r["param_value"], "C_over_paper_C": r["param_value"] / C0,
                                   "omega": r["omega"], "amplitude": r["amplitude"], "status": r["status"]})
    saved = "results/jumps/" + f"fold_curves_{ship}_H1.h5"
    try:
        hbcont.save(curves, RESULTS / f"fold_curves_{ship}_H1.h5")
    except Exception as exc:
        saved = f"not saved: {type(exc).__name__}: {exc}"
    return {"available": True, "curves": len(curves),
            "terminations": [c.termination for c in curves],
            "C_range_of_curves": [[np.min(c.param_value), np.max(c.param_value)] for c in curves],
            "cusps": sorted(cusps.values(), key=lambda r: r["C"]), "file": saved,
            "runtime_s": time.perf_counter() - t0}


def run_task(task):
    kind, name, *args = task
    fn = {"h1": task_h1, "h7": task_h7, "h7_isola": task_h7_isola, "cscan": task_cscan,
          "fold_curves": task_fold_curves}[kind]
    return (kind, name), fn(name, *args)


# ------------------------------------------------------------------ comparisons in the main process
def fold_shifts(h1, h7, tol=0.02):
    """Each H = 1 fold with the nearest H = 7 fold; the H = 7 folds matched by none are new."""
    w7 = np.array([f["omega"] for f in h7["folds"]])
    used, rows = set(), []
    for f in h1["folds"]:
        if not len(w7):
            rows.append({"H1": f["omega"], "H7": None, "shift": None})
            continue
        j = int(np.argmin(np.abs(w7 - f["omega"])))
        if abs(w7[j] - f["omega"]) <= tol:
            used.add(j)
            rows.append({"H1": f["omega"], "H7": w7[j], "shift": w7[j] - f["omega"]})
        else:
            rows.append({"H1": f["omega"], "H7": None, "shift": None})
    new = [h7["folds"][j] for j in range(len(w7)) if j not in used]
    return {"matched": rows, "new_at_H7": new}


# ------------------------------------------------------------------ figures
def load(name, H=1):
    return hbcont.load_all(RESULTS / f"{name}_H{H}.h5")


def curves(name, H=1):
    """The continuation branch and the extra branches (detached, isolas) of a case."""
    br = load(name, H)
    out = br["continuation"].pieces() + [b for k, b in br.items() if k.startswith(("detached", "isola", "extra"))]
    return out + (load_isolas_h7(name) if H == 7 else [])


def load_isolas_h7(name):
    path = RESULTS / f"{name}_H7_isolas.h5"
    return list(hbcont.load_all(path).values()) if path.exists() else []


def tidy_legend(ax, **kw):
    """One legend entry per label (every plotted branch labels its own fold and bifurcation markers)."""
    handles, labels = ax.get_legend_handles_labels()
    keep = {}
    for h, lab in zip(handles, labels):
        keep.setdefault(lab, h)
    ax.legend(list(keep.values()), list(keep.keys()), fontsize=6.5, **kw)


def panel(ax, name, quantity, title, *, reference=None, xlim=None, h7=False, legend=True):
    """One case: linear reference (grey), continuation, sweeps with jump arrows, detached branch, H = 7."""
    br = load(name)
    if reference:
        plot_branch(load(reference)["continuation"], quantity, ax=ax, color="0.65", lw=0.9,
                    label="linear isolator (p = q = 1)", mark_folds=False)
    plot_comparison({k: br[k] for k in MAIN_KEYS if k in br}, quantity, ax=ax)
    labelled = set()
    extra = [(f"detached-{k}", pc) for k, pc in enumerate(br["continuation"].pieces()[1:])]
    for key, b in extra + list(br.items()):
        if key.startswith(("detached", "isola", "extra")):
            color = "tab:purple" if key.startswith("detached") else "tab:pink"
            lab = {"detached": "detached branch", "isola": "isola",
                   "extra": "branch traced from a missing solution"}[key.split("-")[0]]
            plot_branch(b, quantity, ax=ax, color=color, lw=1.4, label="_nolegend_" if lab in labelled else lab)
            labelled.add(lab)
    if h7:
        plot_branch(load(name, 7)["continuation"], quantity, ax=ax, color="tab:olive", lw=1.0,
                    label="continuation, H = 7")
        for b in load_isolas_h7(name):
            plot_branch(b, quantity, ax=ax, color="tab:olive", lw=1.0, label="_nolegend_")
    ax.set_yscale("log")
    if xlim:
        ax.set_xlim(*xlim)
        visible_ylim(ax, xlim)
    ax.set_title(title, fontsize=9)
    if legend:
        tidy_legend(ax, loc="best")
    else:
        ax.get_legend().remove()


def visible_ylim(ax, xlim):
    """Fit the log y-axis to the data inside xlim."""
    ys = []
    for line in ax.get_lines():
        x, y = np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)
        k = (x >= xlim[0]) & (x <= xlim[1]) & np.isfinite(y) & (y > 0)
        ys.extend(y[k])
    if ys:
        ax.set_ylim(min(ys) / 1.6, max(ys) * 1.6)


def figure_pair(cases, titles, path, *, reference, xlim=None, h7=False, suptitle=None):
    """Columns = cases; rows = E_k and amplitude."""
    fig, axes = plt.subplots(2, len(cases), figsize=(6.2 * len(cases), 8.2), squeeze=False)
    for j, (name, title) in enumerate(zip(cases, titles)):
        panel(axes[0, j], name, "E_k", title, reference=reference, xlim=xlim, h7=h7)
        panel(axes[1, j], name, "amplitude", title, reference=reference, xlim=xlim, h7=h7, legend=False)
    if suptitle:
        fig.suptitle(suptitle, fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def figure_fig16(path):
    """p = q = 2: C (with sweeps), 40C and 100C; rows rigid / flexible, columns E_k / amplitude."""
    fig, axes = plt.subplots(2, 2, figsize=(12.4, 8.2))
    for i, ship in enumerate(("rigid", "flexible")):
        for j, q in enumerate(("E_k", "amplitude")):
            ax = axes[i, j]
            panel(ax, f"{ship}_p2_q2", q, f"{ship} ship, p = q = 2: C (with sweeps), 40C, 100C",
                  reference=f"{ship}_p1_q1", legend=False)
            for suffix, color in (("_40C", "tab:green"), ("_100C", "tab:brown")):
                plot_branch(load(f"{ship}_p2_q2{suffix}")["continuation"], q, ax=ax, color=color, lw=1.2,
                            label=f"{suffix[1:]}, continuation")
            tidy_legend(ax)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


H_STYLE = {1: dict(lw=3.5, alpha=0.35), 7: dict(lw=1.0)}   # H = 1 broad and pale under H = 7


def figure_harmonics(path):
    """H = 1 against H = 7 for the q = 2 cases and p = q = 2."""
    fig, axes = plt.subplots(2, 3, figsize=(17, 8.4))
    spec = [("rigid_p1_q2", "E_k", None, "rigid, p = 1, q = 2"),
            ("flexible_p1_q2", "E_k", None, "flexible, p = 1, q = 2"),
            ("flexible_p1_q2", "amplitude", (1.05, 1.45), "flexible, p = 1, q = 2 (zoom)"),
            ("rigid_p1_q2", "amplitude", (0.05, 0.2), "rigid, p = 1, q = 2 (low-frequency zoom)"),
            ("flexible_p1_q2", "amplitude", (0.05, 0.2), "flexible, p = 1, q = 2 (low-frequency zoom)"),
            (None, "E_k", None, "flexible, p = q = 2: C, 40C, 100C")]
    for ax, (name, q, xlim, title) in zip(axes.flat, spec):
        if name is None:
            for suffix, color in (("", "k"), ("_40C", "tab:green"), ("_100C", "tab:brown")):
                for H in (1, 7):
                    for j, b in enumerate(curves(f"flexible_p2_q2{suffix}", H)):
                        plot_branch(b, q, ax=ax, color=color, **H_STYLE[H],
                                    label=f"{suffix[1:] or 'C'}, H = {H}" if j == 0 else "_nolegend_")
            ax.set_yscale("log")
            ax.set_title(title, fontsize=9)
            tidy_legend(ax)
            continue
        for H, color in ((1, "tab:blue"), (7, "k")):
            for j, b in enumerate(curves(name, H)):
                plot_branch(b, q, ax=ax, color=color, **H_STYLE[H],
                            label=f"continuation, H = {H}" if j == 0 else "_nolegend_")
        ax.set_yscale("log")
        if xlim:
            ax.set_xlim(*xlim)
            visible_ylim(ax, xlim)
        ax.set_title(title, fontsize=9)
        tidy_legend(ax)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def figures():
    FIGURES.mkdir(parents=True, exist_ok=True)
    figure_pair(["rigid_p1_q2", "rigid_p1_q0.5"], ["rigid ship, p = 1, q = 2", "rigid ship, p = 1, q = 0.5"],
                FIGURES / "jumps_fig11.png", reference="rigid_p1_q1",
                suptitle="Paper Fig. 11 (rigid ship, $\\lambda$ = L, p = 1), H = 1")
    figure_pair(["flexible_p1_q2", "flexible_p1_q0.5"],
                ["flexible ship, p = 1, q = 2", "flexible ship, p = 1, q = 0.5"],
                FIGURES / "jumps_fig12.png", reference="flexible_p1_q1",
                suptitle="Paper Fig. 12 (flexible ship, $\\lambda$ = L, p = 1), H = 1")
    figure_pair(["flexible_p1_q2"], ["flexible ship, p = 1, q = 2, H = 1 and H = 7"],
                FIGURES / "jumps_fig12_zoom.png", reference="flexible_p1_q1", xlim=(1.05, 1.45), h7=True)
    figure_pair(["flexible_p0.5_q0.5", "flexible_p2_q0.5"],
                ["flexible ship, p = 0.5, q = 0.5", "flexible ship, p = 2, q = 0.5"],
                FIGURES / "jumps_fig13.png", reference="flexible_p1_q1",
                suptitle="Paper Fig. 13 (flexible ship, $\\lambda$ = L, q = 0.5), H = 1")
    figure_pair(["flexible_p0.5_q2", "flexible_p2_q2"],
                ["flexible ship, p = 0.5, q = 2", "flexible ship, p = 2, q = 2"],
                FIGURES / "jumps_fig14.png", reference="flexible_p1_q1",
                suptitle="Paper Fig. 14 (flexible ship, $\\lambda$ = L, q = 2), H = 1")
    figure_fig16(FIGURES / "jumps_fig16.png")
    figure_harmonics(FIGURES / "jumps_harmonics.png")


# ------------------------------------------------------------------ main
def library_state():
    """The hbcont commit and the files of src/ that differ from it (the library was being edited)."""
    def git(*args):
        try:
            return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, timeout=20).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return ""
    return {"commit": git("rev-parse", "HEAD"),
            "modified_src": [ln.split(None, 1)[1] for ln in git("status", "--porcelain", "src").splitlines() if ln]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--workers", type=int, default=2, help="worker processes (default 2)")
    ap.add_argument("--figures-only", action="store_true", help="redraw the figures from results/jumps/*.h5")
    ap.add_argument("--quick", action="store_true", help="smoke run of every task on a few cases (see QUICK; "
                                                        "writes results/jumps/quick/, not the docs)")
    args = ap.parse_args(argv)
    if args.figures_only:
        figures()
        return
    sel = QUICK if args.quick else {"cases": CASES, "references": REFERENCES, "h7": H7_CASES, "ships": SHIPS}
    summary_path = RESULTS / "quick" / "summary.json" if args.quick else SUMMARY
    summary_path.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    results = compute(sel, args.workers)
    t_compute = time.perf_counter() - t0
    h1 = sel["cases"] + sel["references"]
    summary = {
        "description": "studies/jumps/run.py: the paper's cases with jumps (Figs. 11-16); see docs/jumps.md",
        "hbcont_version": hbcont.__version__, "sweep_step": STEP, "solution_count_per_decade": PER_DECADE,
        "cases": {n: results[("h1", n)] for n in h1},
        "H7": {n: results[("h7", n)] for n in sel["h7"]},
        "H7_isolas": {n: r for (k, n), r in results.items() if k == "h7_isola"},
        "fold_shift_H1_to_H7": {n: fold_shifts(results[("h1", n)]["continuation"], results[("h7", n)])
                                for n in sel["h7"]},
        "C_scan_p2_q2": {s: results[("cscan", s)] for s in reversed(sel["ships"])},
        "fold_curves_in_C_p2_q2": {s: results[("fold_curves", s)] for s in reversed(sel["ships"])},
        "library_state": library_state(),
    }
    summary_path.write_text(json.dumps(plain(summary), indent=1) + "\n")
    if args.quick:
        figure_pair(["flexible_p1_q2"], ["flexible ship, p = 1, q = 2, H = 1 and H = 7 (--quick)"],
                    summary_path.parent / "jumps_fig12_zoom.png", reference="flexible_p1_q1", xlim=(1.05, 1.45),
                    h7=True)
    else:
        figures()
    summary["runtime_s"] = {"compute": t_compute, "figures": time.perf_counter() - t0 - t_compute,
                            "total": time.perf_counter() - t0, "workers": args.workers}
    summary_path.write_text(json.dumps(plain(summary), indent=1) + "\n")
    print(f"total {summary['runtime_s']['total']:.0f} s; wrote {summary_path.relative_to(ROOT)}, "
          f"results/jumps/*.h5 and {'results/jumps/quick/' if args.quick else 'docs/figures/jumps_'}*.png")


def compute(sel, workers):
    """Run the tasks of the selected cases in a process pool (the H = 7 isolas once their H = 1 seeds are known)."""
    RESULTS.mkdir(parents=True, exist_ok=True)
    # longest first, so that the two workers finish together
    tasks = ([("h7", n) for n in sel["h7"]] + [("fold_curves", s) for s in sel["ships"]]
             + [("h1", n) for n in sel["cases"] + sel["references"]] + [("cscan", s) for s in sel["ships"]])
    results = {}
    with ProcessPoolExecutor(max_workers=workers) as pool:
        pending = {pool.submit(run_task, t) for t in tasks}
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for fut in done:
                (kind, name), res = fut.result()
                results[(kind, name)] = res
                rt = res["runtime_s"]["total"] if kind == "h1" else res.get("runtime_s", 0.0)
                print(f"{kind:11s} {name:22s} {rt:6.1f} s", flush=True)
                seeds = [sd for sd in res.get("extra_seeds", []) if sd["kind"] == "isola"] if kind == "h1" else []
                if name in sel["h7"] and seeds:
                    pending.add(pool.submit(run_task, ("h7_isola", name, seeds)))
    return results


if __name__ == "__main__":
    main()
