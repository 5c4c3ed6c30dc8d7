"""Markdown tables of studies/benchmarks/results.json (the tables of docs/performance.md).

    python studies/benchmarks/report.py [results.json]
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def ms(x):
    return "-" if x is None else (f"{x * 1e3:.1f} ms" if x < 1 else f"{x:.2f} s")


def e(x):
    if x is None:
        return "-"
    if isinstance(x, str):
        return x
    return f"{x:.1e}"


def table(head, rows):
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def main(path=None):
    d = json.loads(Path(path or HERE / "results.json").read_text())
    S = d["scripts"]
    lines = [f"Generated {d['generated']}, OPENBLAS_NUM_THREADS={d['OPENBLAS_NUM_THREADS']}, {d['cpus']} CPUs, "
             f"load average (1/5/15 min) {d['loadavg_start']} at the start and {d['loadavg_end']} at the end; "
             f"total {d['total_wall_s']:.0f} s." + (" QUICK RUN (few repeats)." if d.get("quick") else "")]
    m = ((S.get("duffing") or {}).get("result") or {}).get("machine", {})
    if m:
        src = m.get("source", {})
        if "snapshot_of_commit" in src:
            what = f"commit {src['snapshot_of_commit']} (snapshot of its src/)"
        else:
            g = src.get("working_tree", {})
            what = (f"the working tree at commit {g.get('commit')}"
                    + (f" with uncommitted changes in {', '.join(g['src_uncommitted'])}" if g.get("src_uncommitted") else ""))
        lines.append(f"hbcont {m.get('hbcont')}: {what}; Python {m.get('python')}, numpy {m.get('numpy')}, "
                     f"scipy {m.get('scipy')}.")
    lines.append("")

    duff = (S.get("duffing") or {}).get("result")
    if duff:
        lines.append("**(a) Duffing, full curve w in [0.5, 3] through both folds (hbcont.trace defaults)**\n")
        rows = []
        for c in duff["cases"]:
            a = c["accuracy"]
            err = a.get("max_rel_distance", a.get("max_rel_error_A_vs_H15"))
            tgt = "-" if "target_s" in c and False else (
                f"< {c['target_s'] * 1e3:.0f} ms: {'met' if c['target_met'] else 'missed'}" if "target_s" in c else "-")
            rows.append([f"H={c['H']}", "yes" if c["stability"] else "no", c["points"], c["linearize_evaluations"],
                         ms(c["wall_s_median"]), ms(c.get("cpu_s_median")), f"{c['points_per_s']:.0f}",
                         e(err), e(a.get("max_rel_error_A")), e(max(a["fold_omega_errors"])), e(a["peak_rel_error"]),
                         e(a["max_force_residual_rel"]), f"{c['loadavg_1min_during'][-1]}", tgt])
        lines.append(table(["H", "stability", "points", "R+J evals", "wall (median)", "CPU", "points/s",
                            "max error vs ref.", "max rel. error A (H=1)", "fold w error", "peak A error",
                            "max abs(R)/F", "load 1 min", "target"], rows))
        lines.append("\nmax error vs ref.: H = 1, relative distance to the exact frequency-amplitude curve; "
                     "H = 5, max relative amplitude difference from the H = 15 solution (truncation).\n")

    ship = (S.get("ship") or {}).get("result")
    if ship:
        lines.append("**(b) the paper's ship, q = 2, 3 elastic modes, Omega in [0.05, 3], stability + folds**\n")
        rows = []
        for c in ship["b"]:
            a = c["accuracy"]
            tgt = f"< {c['target_s']} s: {'met' if c['target_met'] else 'missed'}" if "target_s" in c else "-"
            rows.append([f"H={c['H']}", c["points"], c["linearize_evaluations"], len(c["folds_omega"]),
                         ", ".join(f"{k} {v}" for k, v in c.get("bifurcations", {}).items()),
                         ms(c["wall_s_median"]), ms(c.get("cpu_s_median")), f"{c['points_per_s']:.0f}",
                         e(a["max_rel_error_A"]), a["reference"].split(" (")[0].split(" at ")[0],
                         c["loadavg_1min_during"][-1], tgt])
        lines.append(table(["H", "points", "R+J evals", "folds", "bifurcations", "wall (median)", "CPU", "points/s",
                            "max rel. error A", "reference", "load 1 min", "target"], rows))
        lines.append("")
        if "c" in ship:
            lines.append("**(c) 300 elastic modes against 3 (traces without stability, and full traces with "
                         "stability where measured; otherwise the per-point stability cost extrapolated)**\n")
            rows = []
            for c in ship["c"]:
                m3, m300 = c["modes_3_without_stability"], c["modes_300_without_stability"]
                rows.append([f"H={c['H']}", f"{m3['points']} / {m300['points']}",
                             f"{m3['linearize_evaluations']} / {m300['linearize_evaluations']}",
                             f"{ms(m3['wall_s_median'])} / {ms(m300['wall_s_median'])}",
                             f"{c['ratio_300_over_3_without_stability']:.2f} (CPU {c['cpu_ratio_300_over_3_without_stability']:.2f}, "
                             f"per point {c['per_point_ratio_300_over_3_without_stability']:.2f})",
                             f"{ms(m3['stability_sample']['stability_s_per_point_median'])} / "
                             f"{ms(m300['stability_sample']['stability_s_per_point_median'])}",
                             (f"{ms(m3['full_with_stability']['wall_s_median'])} / "
                              f"{ms(m300['full_with_stability']['wall_s_median'])}" if "full_with_stability" in m300
                              else ms(m300.get("estimated_wall_s_with_stability")) + " (est.)"),
                             (f"{c['ratio_300_over_3_with_stability']:.2f} ({c['ratio_with_stability_is'].split(' ')[0]})"
                              if c["ratio_300_over_3_with_stability"] is not None else c["ratio_with_stability_is"]),
                             e(m300["accuracy"]["max_rel_error_A"]),
                             f"{'met' if c['target_met_without_stability'] else 'missed'} without stability, "
                             + {True: "met", False: "missed", None: "failed"}[c["target_met_with_stability"]] + " with"])
            lines.append(table(["H", "points 3 / 300", "R+J evals 3 / 300", "trace w/o stability 3 / 300",
                                "ratio", "stability per point 3 / 300", "with stability 3 / 300",
                                "ratio with stability", "max rel. error A (300)", "target 1.5x"], rows))
            lines.append("")
        if "d" in ship:
            lines.append("**(d) naive up + down sweeps of (b), step 1e-3, stability on**\n")
            rows = []
            for c in ship["d"]:
                for dr in ("up", "down"):
                    x = c[dr]
                    rows.append([f"H={c['H']}", dr, x["points"], x["termination"], x["linearize_evaluations"],
                                 x["residual_evaluations"], ms(x["wall_s_median"]), f"{x['points_per_s']:.0f}",
                                 len(x["jumps"]), x["spurious_jumps"], e(x["max_jump_error"]),
                                 e((x.get("accuracy") or {}).get("max_rel_error_A"))])
                rows.append([f"H={c['H']}", "up+down", c["up_plus_down_points"], "", "", "", ms(c["up_plus_down_wall_s"]),
                             "", f"{c['folds_found_by_sweep_jumps']} of {c['folds_of_trace']} folds", "",
                             f"{c['ratio_sweeps_over_trace']:.1f}x the trace", ""])
            lines.append(table(["H", "direction", "points", "termination", "linearize", "residual", "wall",
                                "points/s", "jumps", "jumps with no fold in the step", "max jump error",
                                "max rel. error A"], rows))
            lines.append("")

    peers = (S.get("peers") or {}).get("result")
    if peers:
        ph = peers.get("pyharm", {})
        lines.append("**Peers on the Duffing curve, same run** (pyHarm "
                     + (f"{ph.get('version')} in `{ph.get('venv')}`" if ph.get("available") else ph.get("reason", "?"))
                     + ")\n")
        rows = []
        for case in peers["cases"]:
            for r in case["rows"]:
                a = r.get("accuracy", {})
                rows.append([f"H={case['H']}", r["label"], r.get("points", "-"),
                             ", ".join(f"{k} {v}" for k, v in (r.get("evaluations") or {}).items()),
                             ms(r.get("wall_s_median")), ms(r.get("cpu_s_median")),
                             f"{r.get('time_ratio_vs_hbcont_folds_no_stability', float('nan')):.2f}",
                             f"{r.get('cpu_ratio_vs_hbcont_folds_no_stability', float('nan')):.2f}",
                             e(a.get("max_force_residual_rel")), e(max(a.get("fold_omega_errors", [None]) or [None])),
                             e(a.get("peak_rel_error")), "yes" if a.get("resolved_to_1e-3") else "no"
                             + (f" ({r['failure']})" if r.get("failure") else "")])
            if case.get("pyharm_error"):
                rows.append([f"H={case['H']}", "pyHarm", "-", "-", "-", "-", "-", "-", "-", "-", "-", case["pyharm_error"]])
        lines.append(table(["H", "tool / settings", "points", "evaluations", "wall (median)", "CPU",
                            "wall / hbcont", "CPU / hbcont", "max abs(R)/F", "fold w error", "peak A error",
                            "peak and folds to 1e-3"], rows))
        lines.append("")
        for case in peers["cases"]:
            if case.get("pyharm_ladder"):
                lines.append(f"pyHarm ds_max ladder, H = {case['H']} (NewtonRaphson 1e-10, one run each): "
                             + "; ".join(f"{x['ds_max']:g}: {x['points']} pts, {ms(x['wall_s'])}, peak {e(x['peak_rel_error'])}, "
                                         f"fold {e(x['max_fold_omega_error'])}"
                                         + ("" if x.get("reached_end") else " (did not reach w = 3)")
                                         for x in case["pyharm_ladder"]))
                lines.append("")

    modes = (S.get("modes") or {}).get("result")
    if modes:
        lines.append(f"**modes.py: one Newton solve and one residual/linearize call, H = {modes['harmonics']}, "
                     f"Omega = {modes['omega']}**\n")
        rows = []
        for r in modes["results"]:
            rows.append([r["elastic_modes"], r["unknowns"], f"{r['residual_s'] * 1e6:.0f} us",
                         f"{r['linearize_s'] * 1e6:.0f} us", f"{r['linearize_new_omega_s'] * 1e6:.0f} us",
                         f"{r['receptance_sum_s'] * 1e6:.0f} us", f"{r['newton_s'] * 1e3:.2f} ms", r["newton_iterations"]])
        lines.append(table(["elastic modes", "unknowns", "residual", "linearize", "linearize (new Omega)",
                            "receptance sum", "Newton solve", "iterations"], rows))
        lines.append("\nratios: " + "; ".join(f"{k}: " + ", ".join(f"{n} {v:.2f}" for n, v in r.items())
                                              for k, r in modes["ratios"].items()))
        lines.append("")

    tg = d.get("targets", {})
    if tg:
        lines.append("**Targets (the team's), under the load above**\n")
        rows = []
        for k, v in tg.items():
            if isinstance(v, list):
                continue
            if "measured_s" in v:
                rows.append([k, ms(v["measured_s"]) + f" (CPU {ms(v.get('cpu_s'))})", "met" if v["met"] else "missed"])
            else:
                ws = (f"{v['ratio_with_stability']:.2f}x with stability ({v['ratio_with_stability_is'].split(' ')[0]})"
                      if v["ratio_with_stability"] is not None else "with stability: " + v["ratio_with_stability_is"])
                rows.append([k, f"{v['ratio_without_stability']:.2f}x without stability (CPU "
                                f"{v.get('cpu_ratio_without_stability') or float('nan'):.2f}x); " + ws,
                             f"{'met' if v['met_without_stability'] else 'missed'} / "
                             + {True: "met", False: "missed", None: "failed"}[v["met_with_stability"]]])
        lines.append(table(["target", "measured", "status"], rows))
    print("\n".join(lines))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
