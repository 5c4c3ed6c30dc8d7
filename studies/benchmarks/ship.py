"""Benchmarks (b), (c), (d): the paper's ship (q = 2, flexible hull), Omega in [0.05, 3].

(b) ``hbcont.trace`` of ``studies/paper/paper.toml`` (3 elastic modes) with H = 1 and
    H = 7, Hill stability and fold location (the defaults).
(c) the same with 300 elastic modes.  The traces are timed without stability
    (folds located) for 300 and for 3 modes (alternately, run by run,
    ``--c-repeats`` times, so that load changes hit both alike), and the full
    traces with stability likewise ``--full-300`` times (default 2); the ratio
    with stability is that of the two full traces.  The stability cost per point
    is also sampled (public API: ``solve(..., stability=True)`` minus
    ``solve(..., stability=False)`` from the converged point), and with
    ``--full-300 0`` only the estimate ``trace without stability + points x
    per-point stability`` is given.
(d) naive up and down sweeps (``hbcont.sweep``, Newton from the previous point, the
    paper's method) of (b) with step 1e-3, the resolution needed to place each
    jump within 1e-3 of its fold; stability on, as in (b).  Evaluations are
    counted by wrapping the system's ``residual``/``linearize`` (benchmark-side
    instrumentation; the library is not modified).  Each jump is compared with
    the located folds of the (b) trace of the same H.

Reference solutions (``max_rel_error_A``, relative error of the first-harmonic
amplitude of delta/a at sample points of the branch):
H = 1 -> the paper's closed-form first-harmonic formulation (``method="paper"``,
eqs. 19-40; exact for H = 1, independent of the AFT residual), Newton from the
branch point;  H = 7 -> ``hbcont.solve`` with H = 15 from the branch point padded
with zeros (truncation error of H = 7).  Points where the reference Newton does
not converge (next to a fold whose position moves with H) are skipped and counted.

Prints JSON.  Run:  python studies/benchmarks/ship.py [--repeats 3] [--full-300 N]
"""
from __future__ import annotations

import _common  # noqa: F401  (first: sets OPENBLAS_NUM_THREADS=1 before numpy is imported)
from _common import REPO, base_parser, emit, loadavg, machine, timed, timing_block

import contextlib
import sys
import statistics
import time

import numpy as np

import hbcont

PAPER = REPO / "studies" / "paper" / "paper.toml"
OMEGA = (0.05, 3.0)
SWEEP_STEP = 1e-3
TARGETS = {"ship H=7 stability+folds": 0.5, "300 modes / 3 modes": 1.5}


def base_config(modes: int = 3):
    cfg = hbcont.load_config(PAPER)
    if modes != cfg.sections["ship"]["elastic_modes"]:
        cfg = cfg.set_value("ship.elastic_modes", modes)
    return cfg.with_overrides(omega_min=OMEGA[0], omega_max=OMEGA[1])


def branch_summary(b) -> dict:
    c = b.attrs.get("counters", {})
    d = {"points": len(b), "linearize_evaluations": c.get("linearize"), "steps": c.get("steps"),
         "rejected_steps": c.get("rejected"), "termination": b.termination,
         "folds_omega": [float(w) for w in b.folds.omega]}
    if b.stable is not None:
        kinds = [str(k) for k in b.bifurcations.columns.get("kind", [])]
        d["unstable_points"] = int(np.count_nonzero(~np.asarray(b.stable, dtype=bool)))
        d["bifurcations"] = {k: kinds.count(k) for k in sorted(set(kinds))}
    return d


def sample_indices(b, k: int, extra=()) -> list:
    idx = set(np.linspace(0, len(b) - 1, k).astype(int).tolist())
    idx.add(int(np.argmax(b.amplitude)))
    idx.update(int(i) for i in extra)
    return sorted(idx)


def reference_error(cfg, b, H: int, k: int = 8) -> dict:
    """Max relative amplitude error of branch points against the reference solution at the same Omega."""
    if H == 1:
        rcfg = cfg.with_overrides(method="paper", harmonics=1)
        rsys = hbcont.build_system(rcfg)
        idx = sample_indices(b, k, extra=b.folds.index)
        label = "paper closed form (method='paper', exact first harmonic) at the same Omega"
    else:
        Href = 15
        rcfg = cfg.with_overrides(harmonics=Href)
        rsys = hbcont.build_system(rcfg)
        idx = sample_indices(b, k)
        label = f"hbcont.solve with H = {Href} at the same Omega (H = {H} truncation error)"
    errs, skipped = [], 0
    for i in idx:
        c = np.asarray(b.coefficients[i], dtype=float)
        if H == 1:
            x0 = rsys.from_coefficients(c[:3])
        else:
            pad = np.zeros(2 * Href + 1)
            pad[: c.size] = c
            x0 = rsys.from_coefficients(pad)
        try:
            r = hbcont.solve(rcfg, float(b.omega[i]), x0=x0, stability=False)
        except hbcont.ConvergenceError:
            skipped += 1
            continue
        errs.append(abs(b.amplitude[i] / r.amplitude[0] - 1.0))
    return {"reference": label, "max_rel_error_A": max(errs) if errs else None, "points_checked": len(errs),
            "points_skipped": skipped}


# ------------------------------------------------------------------ (b)
def bench_b(repeats: int) -> tuple:
    out, traces = [], {}
    for H in (1, 7):
        cfg = base_config(3).with_overrides(harmonics=H)
        b, times, loads = timed(lambda: hbcont.trace(cfg, stability=True), repeats)
        d = {"case": f"ship q=2 flexible H={H} stability+folds", "H": H, "elastic_modes": 3, **branch_summary(b)}
        d.update(timing_block(times, len(b), loads))
        d["accuracy"] = reference_error(cfg, b, H)
        if H == 7:
            d["target_s"] = TARGETS["ship H=7 stability+folds"]
            d["target_met"] = bool(d["wall_s_median"] < d["target_s"])
        d["loadavg_after"] = loadavg()
        out.append(d)
        traces[H] = (b, d)
    return out, traces


# ------------------------------------------------------------------ (c)
def stability_cost_per_point(cfg, b, k: int) -> dict:
    """Wall time of Hill stability at k branch points: solve(stability=True) - solve(stability=False)."""
    idx = np.linspace(len(b) // 5, len(b) - 1 - len(b) // 5, k).astype(int)
    sysm = hbcont.build_system(cfg)
    per = []
    for i in idx:
        w = float(b.omega[i])
        x0 = sysm.from_coefficients(b.coefficients[i])
        t0 = time.perf_counter()
        hbcont.solve(cfg, w, x0=x0, stability=False)
        t1 = time.perf_counter()
        try:
            hbcont.solve(cfg, w, x0=x0, stability=True)
        except Exception as exc:  # a library failure is a result here: report it, go on
            return {"points_sampled": len(per), "stability_s_per_point": per, "stability_s_per_point_median": None,
                    "error": f"stability at Omega = {w:.6g} failed after {time.perf_counter() - t1:.1f} s: "
                             f"{type(exc).__name__}: {str(exc)[:300]}"}
        t2 = time.perf_counter()
        per.append(max((t2 - t1) - (t1 - t0), 0.0))
    return {"points_sampled": len(per), "stability_s_per_point": per,
            "stability_s_per_point_median": statistics.median(per)}


def timed_interleaved(fns: dict, repeats: int):
    """Time several callables alternately, run by run, so that a varying load hits them alike."""
    from _common import Times

    res = {k: f() for k, f in fns.items()}  # warm-up
    times = {k: Times() for k in fns}
    loads = []
    for _ in range(max(1, repeats)):
        for k, f in fns.items():
            c0, t0 = time.process_time(), time.perf_counter()
            res[k] = f()
            times[k].append(time.perf_counter() - t0)
            times[k].cpu.append(time.process_time() - c0)
        loads.append(loadavg()[:1])
    return res, times, loads


def bench_c(repeats: int, traces_b: dict, full: bool, stab_points: int) -> list:
    out = []
    for H in (1, 7):
        row = {"case": f"ship q=2 flexible H={H}: 300 vs 3 elastic modes", "H": H,
               "timing": "3- and 300-mode traces timed alternately, run by run"}
        cfgs = {m: base_config(m).with_overrides(harmonics=H) for m in (3, 300)}
        branches, times, loads = timed_interleaved(
            {m: (lambda c=c: hbcont.trace(c, stability=False)) for m, c in cfgs.items()}, repeats)
        for modes, cfg in cfgs.items():
            b = branches[modes]
            d = {**branch_summary(b), **timing_block(times[modes], len(b), loads)}
            d["accuracy"] = reference_error(cfg, b, H, k=5)
            d["stability_sample"] = stability_cost_per_point(cfg, b, stab_points)
            if modes == 300:
                per = d["stability_sample"]["stability_s_per_point_median"]
                d["estimated_wall_s_with_stability"] = None if per is None else d["wall_s_median"] + len(b) * per
            row[f"modes_{modes}_without_stability"] = d
        if full:  # the full traces with stability, 3 and 300 modes alternately
            bfs, tfs, lfs = timed_interleaved(
                {m: (lambda c=c: hbcont.trace(c, stability=True)) for m, c in cfgs.items()}, full)
            for modes in cfgs:
                row[f"modes_{modes}_without_stability"]["full_with_stability"] = {
                    **branch_summary(bfs[modes]), **timing_block(tfs[modes], len(bfs[modes]), lfs)}
        row["loadavg_after"] = loadavg()
        m3, m300 = row["modes_3_without_stability"], row["modes_300_without_stability"]
        with_stab_3 = traces_b[H][1]["wall_s_median"]
        row["ratio_300_over_3_without_stability"] = m300["wall_s_median"] / m3["wall_s_median"]
        row["cpu_ratio_300_over_3_without_stability"] = m300["cpu_s_median"] / m3["cpu_s_median"]
        row["per_point_ratio_300_over_3_without_stability"] = ((m300["wall_s_median"] / m300["points"])
                                                               / (m3["wall_s_median"] / m3["points"]))
        if "full_with_stability" in m300:
            row["ratio_300_over_3_with_stability"] = (m300["full_with_stability"]["wall_s_median"]
                                                      / m3["full_with_stability"]["wall_s_median"])
            row["ratio_with_stability_is"] = "measured (full traces with stability, 3 and 300 modes alternately)"
        elif m300["estimated_wall_s_with_stability"] is not None:
            row["ratio_300_over_3_with_stability"] = m300["estimated_wall_s_with_stability"] / with_stab_3
            row["ratio_with_stability_is"] = "estimated (300 modes extrapolated from the per-point stability cost)"
        else:
            row["ratio_300_over_3_with_stability"] = None
            row["ratio_with_stability_is"] = "not measurable: " + m300["stability_sample"].get("error", "?")
        p3 = m3["stability_sample"]["stability_s_per_point_median"]
        p300 = m300["stability_sample"]["stability_s_per_point_median"]
        row["stability_per_point_ratio_300_over_3"] = None if None in (p3, p300) else p300 / max(p3, 1e-9)
        row["target_ratio"] = TARGETS["300 modes / 3 modes"]
        row["target_met_without_stability"] = bool(row["ratio_300_over_3_without_stability"] < row["target_ratio"])
        r = row["ratio_300_over_3_with_stability"]
        row["target_met_with_stability"] = None if r is None else bool(r < row["target_ratio"])
        out.append(row)
    return out


# ------------------------------------------------------------------ (d)
@contextlib.contextmanager
def counting_systems():
    """Count residual and linearize calls of every system hbcont builds inside the block.

    ``build_system`` is replaced in every hbcont module that holds it (``hbcont.api`` before
    the architecture change of issue 12, ``hbcont.problem`` and the ``hbcont.analyses`` drivers
    after it), so the count works with ``run_all.py --rev`` on either layout.
    """
    counts = {"residual": 0, "linearize": 0}
    orig = hbcont.build_system

    def build(*a, **k):
        s = orig(*a, **k)
        res, lin = s.residual, s.linearize

        def residual(*a2, **k2):
            counts["residual"] += 1
            return res(*a2, **k2)

        def linearize(*a2, **k2):
            counts["linearize"] += 1
            return lin(*a2, **k2)

        s.residual, s.linearize = residual, linearize
        return s

    holders = [m for name, m in list(sys.modules.items())
               if name.startswith("hbcont") and getattr(m, "build_system", None) is orig]
    for m in holders:
        m.build_system = build
    try:
        yield counts
    finally:
        for m in holders:
            m.build_system = orig


def jump_report(sweep_branch, folds_omega) -> dict:
    """Each jump against the located folds; a jump's fold estimate is its last point before the jump.

    ``max_jump_error``: over the jumps whose step contains a fold, |omega_before - fold|
    (at most one step).  ``spurious_jumps``: jumps with no fold inside their step.
    """
    j = sweep_branch.jumps.columns
    rows, errs = [], []
    folds = np.asarray(folds_omega, dtype=float)
    for wb, wa, cause in zip(j.get("omega_before", []), j.get("omega_after", []), j.get("cause", [])):
        lo, hi = sorted((float(wb), float(wa)))
        row = {"omega_before": float(wb), "omega_after": float(wa), "cause": str(cause)}
        if folds.size:
            dist = np.maximum(0.0, np.maximum(lo - folds, folds - hi))
            k = int(np.lexsort((np.abs(folds - wb), dist))[0])
            row.update(nearest_fold=float(folds[k]), fold_inside_step=bool(dist[k] == 0.0),
                       error=abs(float(wb) - folds[k]))
            if row["fold_inside_step"]:
                errs.append(row["error"])
        rows.append(row)
    return {"jumps": rows, "max_jump_error": max(errs) if errs else None,
            "spurious_jumps": sum(1 for r in rows if r.get("fold_inside_step") is False)}


def bench_d(repeats: int, traces_b: dict) -> list:
    out = []
    for H in (1, 7):
        cfg = base_config(3).with_overrides(harmonics=H)
        trace_b, trace_d = traces_b[H]
        row = {"case": f"ship q=2 flexible H={H}: naive up+down sweeps, step {SWEEP_STEP}", "H": H, "step": SWEEP_STEP}
        total_med, total_points, matched = 0.0, 0, set()
        for direction in ("up", "down"):
            with counting_systems() as counts:
                b, times, loads = timed(lambda: hbcont.sweep(cfg, direction, step=SWEEP_STEP, stability=True,
                                                             raise_on_failure=False), repeats, warmup=0)
            per_run = {k: v // max(1, len(times)) for k, v in counts.items()}
            d = {"points": len(b), "termination": b.termination, "message": b.message,
                 "newton_iterations": int(np.nansum(b.arrays.get("newton_iterations", np.zeros(0)))),
                 "residual_evaluations": per_run["residual"], "linearize_evaluations": per_run["linearize"],
                 "failed_attempts": b.attrs.get("failed_attempts"), **timing_block(times, len(b), loads)}
            d.update(jump_report(b, trace_b.folds.omega))
            d["accuracy"] = reference_error(cfg, b, H) if len(b) > 2 else None
            matched.update(r["nearest_fold"] for r in d["jumps"] if r.get("fold_inside_step"))
            row[direction] = d
            total_med += d["wall_s_median"]
            total_points += len(b)
        row["up_plus_down_wall_s"] = total_med
        row["up_plus_down_points"] = total_points
        row["trace_b_wall_s"] = trace_d["wall_s_median"]
        row["ratio_sweeps_over_trace"] = total_med / trace_d["wall_s_median"]
        row["folds_of_trace"] = len(trace_b.folds)
        row["folds_found_by_sweep_jumps"] = len(matched)
        row["loadavg_after"] = loadavg()
        out.append(row)
    return out


def main(argv=None):
    p = base_parser(__doc__.splitlines()[0], repeats=3)
    p.add_argument("--c-repeats", type=int, default=5, help="timed runs of each (c) trace (default 5; ~1 s each)")
    p.add_argument("--sweep-repeats", type=int, default=1, help="timed runs of each sweep (default 1; ~10-20 s each)")
    p.add_argument("--stability-points", type=int, default=2,
                   help="points at which the per-point stability cost is measured for (c) (default 2)")
    p.add_argument("--full-300", type=int, default=2, metavar="N",
                   help="timed runs of the full 3- and 300-mode traces with stability, alternately (default 2; "
                        "about 1 s (H = 1) and 8 s (H = 7) per pair); 0 = only the per-point estimate")
    p.add_argument("--only", choices=("b", "c", "d"), action="append", help="run only these parts (repeatable)")
    args = p.parse_args(argv)
    parts = set(args.only or ("b", "c", "d"))
    out = {"benchmark": "ship", "config": str(PAPER.relative_to(REPO)), "omega_range": OMEGA, "machine": machine()}
    b_rows, traces = bench_b(args.repeats)
    out["b"] = b_rows
    if "c" in parts:
        out["c"] = bench_c(args.c_repeats, traces, args.full_300, args.stability_points)
    if "d" in parts:
        out["d"] = bench_d(args.sweep_repeats, traces)
    out["loadavg_end"] = loadavg()
    emit(out, args.out)


if __name__ == "__main__":
    main()
