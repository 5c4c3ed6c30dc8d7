"""Where the paper's q = 2 ship goes after a jump: landings, period-n branches, branch points, ramps.

Run from the repository root:

    python3 studies/landing/run.py [--workers 2] [--figures-only] [--quick]

For the rigid and the flexible ship (p = 1, q = 2, H = 7; ``study.toml`` holds every setting):

* ``hbcont.landings``: from every fold, NS and PD point of the period-1 branch, the time-domain
  run to the attractor just past it, classified, with the branch traced through every landed
  orbit that no traced branch holds;
* ``hbcont.period_branches``: the period-2 and period-3 branches reachable in the windows of
  ``[[period]]`` (from period doublings, landings and a start scan), and, at stable points of
  each, a direct time integration from the harmonic-balance orbit (does it stay? equal Fourier
  coefficients up to a time shift?) and shooting's Floquet multipliers over the n periods;
* ``hbcont.switch`` at the flexible ship's branch points (H = 7; their persistence at H = 13),
  with the time domain started on the switched (asymmetric) orbit and, kicked, on the symmetric one;
* ``hbcont.ramp``: slow frequency ramps across the jump regions, for where a physical sweep lands.

Writes ``results/landing/*.h5``, ``docs/figures/landing_*.png`` and ``studies/landing/summary.json``
(every number ``docs/subharmonics.md`` quotes).  Only wiring lives here.
"""
from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")   # one BLAS thread per worker process

import argparse  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402
import tomllib  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402
from pathlib import Path  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hbcont  # noqa: E402
from hbcont.options import SeedOptions  # noqa: E402
from hbcont.postprocess.landing import shift_distance  # noqa: E402
from hbcont.stability.exact_orbit import shooting  # noqa: E402
from hbcont.timedomain import (SteadyStateOptions, as_ode, fourier_coefficients, frequency_field, integrate,  # noqa: E402
                               ivp_settings, state_from_hb, steady_state)

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
RESULTS = ROOT / "results" / "landing"
FIGURES = ROOT / "docs" / "figures"
SUMMARY = HERE / "summary.json"
SAMPLES = 512                        # samples per forcing period of the time-domain comparisons


def load_study():
    spec = tomllib.loads((HERE / "study.toml").read_text(encoding="utf-8"))
    spec["cases"] = {k: str((HERE / v).resolve()) for k, v in spec["cases"].items()}
    return spec


def segments(b):
    """Stable / unstable stretches of a branch: (stable, Omega from, Omega to, points)."""
    return [(s["stable"], round(s["omega_start"], 5), round(s["omega_end"], 5), s["points"]) for s in b.segments()]


def branch_summary(b):
    return {"name": b.name, "period": int(b.attrs.get("period", 1)), "points": len(b),
            "omega_range": [float(b.omega.min()), float(b.omega.max())] if len(b) else [], "termination": str(b.termination),
            "segments": segments(b) if b.stable is not None else [], "seeds": b.attrs.get("seeds", []),
            "bifurcations": [(r["kind"], round(r["omega"], 6)) for r in b.bifurcations.rows() if r["kind"] != "fold"]}


# ------------------------------------------------------------------ tasks

def task_landings(spec, case, quick):
    lo, hi = spec["landings"][case]
    t0 = time.perf_counter()
    out = hbcont.landings(spec["cases"][case], omega_min=lo, omega_max=hi)
    hbcont.save(out, RESULTS / f"{case}_landings.h5")
    rows = [{k: (v if not isinstance(v, float) else round(v, 8)) for k, v in r.items()} for r in out[0].landings.rows()]
    return {"task": f"landings-{case}", "seconds": time.perf_counter() - t0, "landings": rows,
            "lines": out[0].attrs["landings"], "branches": [branch_summary(b) for b in out]}


def td_check(cfg, b, i, spec):
    """Time integration from the orbit at point i of a period-n branch; shooting's multipliers there."""
    n, W = int(b.attrs.get("period", 1)), float(b.omega[i])
    system = hbcont.build_system(cfg.with_overrides(period=n, harmonics=b.attrs["harmonics"]))
    model = hbcont.build_model(cfg)
    x = system.from_coefficients(b.coefficients[i])
    td = spec["timedomain"]
    r = steady_state(model, W, harmonics=3, initial_state=state_from_hb(system.res, x, W),
                     options=SteadyStateOptions(max_periods=td["max_periods"], tol=td["tol"], max_subharmonic=12))
    ode, P = as_ode(model), 2 * np.pi / W
    grid = np.arange(n * SAMPLES + 1) / SAMPLES * P
    run = integrate(frequency_field(ode, W), (0.0, grid[-1]), r.state, ivp_settings(ode, "DOP853", 1e-11, 1e-13, np.inf),
                    kinks=ode.kinks, t_eval=grid)
    coeffs = fourier_coefficients(ode.output(run.samples[:, :-1]), system.harmonics).ravel()
    sh = shooting(system, x, W)
    mu_hb = b.multipliers[i][np.isfinite(b.multipliers[i])]
    return {"omega": W, "status": r.status.value, "order": int(r.order), "periods": int(r.periods),
            "coefficient_difference": shift_distance(coeffs, b.coefficients[i], system.harmonics, n),
            "hb_max_multiplier": float(np.max(np.abs(mu_hb))), "shooting_converged": bool(sh.converged),
            "shooting_max_multiplier": float(np.max(np.abs(sh.multipliers))) if sh.converged else None}


def task_period(spec, k, quick):
    p = spec["period"][k]
    cfg = hbcont.load_config(spec["cases"][p["case"]])
    n = p["period"]
    t0 = time.perf_counter()
    out = hbcont.period_branches(cfg, n, harmonics=n * cfg.analysis["harmonics"], omega_min=p["omega_min"],
                                 omega_max=p["omega_max"],
                                 seed_options=SeedOptions(scan_points=2 if quick else p["scan_points"],
                                                          scan_frequencies=tuple(p.get("scan_at", ()))))
    hbcont.save(out, RESULTS / f"{p['case']}_period{n}.h5")
    seconds = time.perf_counter() - t0
    checks = []
    for b in out[1:]:
        st = np.flatnonzero(np.asarray(b.stable, dtype=bool))
        for i in st[np.linspace(0, st.size - 1, min(st.size, spec["timedomain"]["points"])).astype(int)] if st.size \
                else []:
            checks.append({"branch": b.name, **td_check(cfg, b, int(i), spec)})
    return {"task": f"period{n}-{p['case']}", "seconds": seconds, "case": p["case"], "period": n,
            "window": [p["omega_min"], p["omega_max"]], "branches": [branch_summary(b) for b in out],
            "landings": out[0].attrs.get("landings", []), "timedomain": checks}


def task_ramp(spec, k, quick):
    r = spec["ramp"][k]
    t0 = time.perf_counter()
    b = hbcont.ramp(spec["cases"][r["case"]], r["direction"], omega_min=r["omega_min"], omega_max=r["omega_max"],
                    rate=1e-3 if quick else None, name=f"ramp-{r['direction']}")
    hbcont.save(b, RESULTS / f"{r['case']}_ramp_{r['direction']}.h5")
    return {"task": f"ramp-{r['direction']}-{r['case']}", "seconds": time.perf_counter() - t0, "case": r["case"],
            "jumps": [{k2: (round(v, 6) if isinstance(v, float) else v) for k2, v in j.items()} for j in b.jumps.rows()],
            "termination": str(b.termination), "message": b.message}


def _switch_td(cfg, s, primary, kick):
    """Time domain on the switched orbit (stable point of largest mean offset) and off the symmetric one there."""
    st = np.asarray(s.stable, dtype=bool)
    j = int(np.argmax(np.abs(s.coefficients[:, 0]) * st))
    W = float(s.omega[j])
    system, model = hbcont.build_system(cfg), hbcont.build_model(cfg)
    opts = SteadyStateOptions(tol=1e-9)
    on = steady_state(model, W, harmonics=cfg.analysis["harmonics"],
                      initial_state=state_from_hb(system.res, system.from_coefficients(s.coefficients[j]), W), options=opts)
    H = cfg.analysis["harmonics"]
    k = np.concatenate([[0], np.repeat(np.arange(1, H + 1), 2)])
    mirror = np.where(k % 2 == 0, -1.0, 1.0) * s.coefficients[j]       # x(t) -> -x(t + T/2)
    off = []
    for c in primary.at(W):
        s0 = state_from_hb(system.res, system.from_coefficients(c), W).copy()
        s0[0] += kick * np.max(np.abs(s0))
        r = steady_state(model, W, harmonics=H, initial_state=s0, options=opts)
        scale = np.max(np.abs(s.coefficients[j]))
        off.append({"status": r.status.value, "periods": int(r.periods),
                    "to_switched": float(min(np.max(np.abs(r.coefficients - s.coefficients[j])),
                                             np.max(np.abs(r.coefficients - mirror))) / scale),
                    "to_symmetric": float(np.max(np.abs(r.coefficients - c)) / scale)})
    return {"omega": W, "mean_offset": float(s.coefficients[j, 0]), "on_status": on.status.value,
            "on_difference": float(np.max(np.abs(on.coefficients - s.coefficients[j])) / np.max(np.abs(s.coefficients[j]))),
            "from_symmetric": off}


def task_switch(spec, quick):
    w = spec["switch"]
    cfg = hbcont.load_config(spec["cases"][w["case"]]).with_overrides(omega_min=w["omega_min"], omega_max=w["omega_max"])
    t0 = time.perf_counter()
    b7 = hbcont.trace(cfg)
    check = hbcont.trace(cfg, harmonics=w["check_harmonics"], raise_on_failure=False)
    check.name = f"H{w['check_harmonics']}"
    hbcont.save([b7, check], RESULTS / "flexible_branch_points.h5")
    bps = [r for r in b7.bifurcations.rows() if r["kind"] == "branch-point"]
    out = {"task": "switch", "bp_h7": [round(r["omega"], 6) for r in bps],
           "bp_check": [round(r["omega"], 6) for r in check.bifurcations.rows() if r["kind"] == "branch-point"],
           "folds_check": [round(r["omega"], 6) for r in check.folds.rows()], "switched": []}
    for target in w["at"][:1 if quick else None]:
        row = min(bps, key=lambda r: abs(r["omega"] - target))
        s = hbcont.switch(b7, int(row["index"]))
        hbcont.save(s, RESULTS / "flexible_branch_points.h5", append=True)
        if not len(s):
            out["switched"].append({"at": round(row["omega"], 6), **branch_summary(s), "message": s.message})
            continue
        out["switched"].append({"at": round(row["omega"], 6), **branch_summary(s), "message": s.message,
                                "max_mean_offset": float(np.max(np.abs(s.coefficients[:, 0]))),
                                "timedomain": _switch_td(cfg, s, b7, w["kick"])})
    out["seconds"] = time.perf_counter() - t0
    return out


def task_name(spec, task) -> str:
    """The name a task's result is stored under (``results/landing/<name>.json``)."""
    kind, key = task[0], task[1]
    if kind == "landings":
        return f"landings-{key}"
    if kind == "period":
        return f"period{spec['period'][key]['period']}-{spec['period'][key]['case']}"
    if kind == "ramp":
        return f"ramp-{spec['ramp'][key]['direction']}-{spec['ramp'][key]['case']}"
    return "switch"


def collected(results, only) -> dict:
    """This run's task results; with ``--only``, merged into the stored results of the other tasks."""
    stored = {p.stem: json.loads(p.read_text(encoding="utf-8")) for p in RESULTS.glob("*.json")} if only else {}
    return {**stored, **{r["task"]: r for r in results}}


def run_task(args):
    kind, key, spec, quick = args
    try:
        out = _run_task(kind, key, spec, quick)
    except Exception as exc:          # a failed task is reported, the others still run
        import traceback
        out = {"task": task_name(spec, args), "seconds": 0.0, "error": f"{type(exc).__name__}: {exc}",
               "traceback": traceback.format_exc()}
    (RESULTS / f"{out['task']}.json").write_text(json.dumps(out, indent=1, default=str) + "\n", encoding="utf-8")
    return out


def _run_task(kind, key, spec, quick):
    if kind == "landings":
        return task_landings(spec, key, quick)
    if kind == "period":
        return task_period(spec, key, quick)
    if kind == "ramp":
        return task_ramp(spec, key, quick)
    return task_switch(spec, quick)


# ------------------------------------------------------------------ figures

def _plot_branch(ax, b, color, label):
    y = np.asarray(b.peak, dtype=float)
    st = np.asarray(b.stable, dtype=bool) if b.stable is not None else np.ones(len(b), bool)
    starts = list(b.piece_starts()) + [len(b)]
    for lo, hi in zip(starts[:-1], starts[1:]):
        w, v, s = b.omega[lo:hi], y[lo:hi], st[lo:hi]
        ax.plot(w, np.where(s, v, np.nan), "-", color=color, lw=1.4, label=label if lo == 0 else None)
        ax.plot(w, np.where(s, np.nan, v), "--", color=color, lw=0.8)


def figures(spec):
    colors = {1: "k", 2: "tab:blue", 3: "tab:red", 6: "tab:green", 9: "tab:brown", 12: "tab:olive"}
    for case in spec["cases"]:
        fig, ax = plt.subplots(figsize=(8, 4.5))
        path = RESULTS / f"{case}_landings.h5"
        if not path.exists():
            continue
        files = [path] + sorted(RESULTS.glob(f"{case}_period*.h5"))
        for k, f in enumerate(files):
            for b in hbcont.load_all(f).values():
                n = int(b.attrs.get("period", 1))
                if n == 1 and k:
                    continue              # the period-1 branch once
                _plot_branch(ax, b, colors.get(n, "tab:purple"), f"period {n}" if n > 1 else "period 1")
        for f in sorted(RESULTS.glob(f"{case}_ramp_*.h5")):
            r = next(iter(hbcont.load_all(f).values()))
            ax.plot(r.omega, r.peak if r.peak is not None else r.amplitude, color="0.6", lw=0.5, zorder=0,
                    label=f"ramp {r.kind.split('-')[-1]}")
        main = hbcont.load(path, "continuation")
        lo, hi = spec["landings"][case]
        lo = min([lo] + [p["omega_min"] for p in spec["period"] if p["case"] == case])
        hi = max([hi] + [p["omega_max"] for p in spec["period"] if p["case"] == case])
        for row in main.landings.rows():
            ax.plot([row["omega"], row["omega_landed"]], [main.peak[row["index"]], row["peak"]], ":", color="tab:orange")
            ax.plot(row["omega_landed"], row["peak"], "o", ms=4, mfc="none", color="tab:orange")
        ax.plot([], [], "o:", mfc="none", color="tab:orange", label="landing (fold/NS/PD -> attractor)")
        ax.set_xlabel(r"$\Omega = \omega_e / \Omega_0$")
        ax.set_ylabel(r"peak $|\delta / a|$")
        ax.set_yscale("log")
        ax.set_xlim(lo, hi)
        ax.set_title(f"{case} ship, p = 1, q = 2, H = 7: solid stable, dashed unstable")
        handles, labels = ax.get_legend_handles_labels()
        seen = {}
        for h, lab in zip(handles, labels):
            seen.setdefault(lab, h)
        ax.legend(seen.values(), seen.keys(), fontsize=8)
        fig.tight_layout()
        fig.savefig(FIGURES / f"landing_{case}.png", dpi=120)
        plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--figures-only", action="store_true",
                    help="redraw the figures and rebuild summary.json from the stored task results")
    ap.add_argument("--quick", action="store_true", help="one small run of each kind (not written to summary.json)")
    ap.add_argument("--only", nargs="+", metavar="TASK",
                    help="rerun these tasks (e.g. period2-rigid), merged into summary.json with the stored others")
    args = ap.parse_args()
    spec = load_study()
    RESULTS.mkdir(parents=True, exist_ok=True)
    FIGURES.mkdir(parents=True, exist_ok=True)
    if not args.figures_only:
        tasks = [("landings", c, spec, args.quick) for c in spec["cases"]]
        tasks += [("period", k, spec, args.quick) for k in range(len(spec["period"]))]
        tasks += [("ramp", k, spec, args.quick) for k in range(len(spec["ramp"]))]
        tasks += [("switch", None, spec, args.quick)]
        if args.quick:
            tasks = [t for t in tasks if t[0] != "landings" or t[1] == "flexible"][:4]
        if args.only:
            tasks = [t for t in tasks if task_name(spec, t) in args.only]
        t0 = time.perf_counter()
        with ProcessPoolExecutor(max_workers=args.workers) as ex:
            results = list(ex.map(run_task, tasks))
        summary = {"wall_seconds": time.perf_counter() - t0, "hbcont_version": hbcont.__version__,
                   "tasks": collected(results, args.only)}
        if not args.quick:
            SUMMARY.write_text(json.dumps(summary, indent=1, default=str) + "\n", encoding="utf-8")
        print(json.dumps({k: round(v["seconds"], 1) for k, v in summary["tasks"].items()}))
    else:                                   # summary.json from the stored task results
        SUMMARY.write_text(json.dumps({"hbcont_version": hbcont.__version__, "tasks": collected([], True)}, indent=1,
                                      default=str) + "\n", encoding="utf-8")
    figures(spec)


if __name__ == "__main__":
    main()
