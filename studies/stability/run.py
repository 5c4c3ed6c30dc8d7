"""Stability of the paper's ship: Hill's method against shooting, and a search for PD / NS bifurcations.

Run from the repository root:

    python3 studies/stability/run.py [--workers 2]

What it computes is set in ``studies/stability/study.toml`` (README.md explains it):

* ``[main]``: the paper's q = 2 ship, rigid and flexible, at H = 7 (``hbcont.trace``
  with the default ``StabilityOptions``: Hill's method).  At evenly spread points
  of each branch: ``hbcont.stability.shooting`` (exact orbit, monodromy,
  multipliers, HB error) against Hill (the branch's labels and multipliers, and
  Hill with the full truncation H_s = H), with the cost of each.  Every
  Neimark-Sacker / period-doubling point is located again by shooting alone.
* ``[grid]``: the p, q grid on the flexible ship (H = 3), shooting at a few points.
* ``[search]``: q = 2, lower isolator damping C and larger wave amplitude a (H = 3
  traces); every PD / NS found is checked by shooting at H = 7 just inside and
  just outside its unstable interval, and by a time-domain simulation just inside
  it (Poincare section and spectrum: period-m, quasi-periodic, or back on the orbit).
* ``[subharmonic]``: the rigid ship just above its up-sweep fold: period-1
  multipliers by shooting and the time-domain attractor reached from the fold state.

Writes ``results/stability/{main,grid,search}.h5`` (branches with stability and the
shooting results as extra per-point arrays, NaN where not computed),
``results/stability/timedomain.h5`` (Poincare sections, spectra),
``docs/figures/stability_*.png`` and ``studies/stability/summary.json`` (every
number quoted in ``docs/stability.md``).  Only wiring lives here: library calls,
counts and comparisons of their results, and matplotlib.
"""
from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    # one dense eigenproblem per point: a multithreaded BLAS is slower on a busy 2-core machine
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402
import tomllib  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402
from pathlib import Path  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hbcont  # noqa: E402
from hbcont import build_system  # noqa: E402
from hbcont.options import AttractorOptions, StabilityOptions  # noqa: E402
from hbcont.plotting import plot_branch  # noqa: E402
from hbcont.postprocess.attractors import (amplitude_spectrum, classify_attractor, growth_rate,  # noqa: E402
                                           spectrum_peaks)
from hbcont.solvers.newton import newton  # noqa: E402
from hbcont.stability import (ShootingOptions, crossing_kind, locate_stability_change,  # noqa: E402
                              multiplier_distance, shooting)
from hbcont.stability.multipliers import choose_method, hill_harmonics, is_stable, point_multipliers  # noqa: E402
from hbcont.timedomain import SteadyStateOptions, as_ode, state_from_hb, steady_state  # noqa: E402
from hbcont.timedomain.integrate import frequency_field, integrate, ivp_settings  # noqa: E402

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
RESULTS = ROOT / "results" / "stability"
FIGURES = ROOT / "docs" / "figures"
SUMMARY = HERE / "summary.json"
STUDY = tomllib.loads((HERE / "study.toml").read_text())

#: the stability methods compared with shooting: the library default ("auto": Hill where its truncated
#: spectrum resolves the system, else the monodromy of the HB orbit's variational equations), Hill alone
#: at the default truncation, Hill alone with H_s = H whatever the state size, and that monodromy alone
METHODS = {"default": StabilityOptions(), "hill": StabilityOptions(method="hill"),
           "hill_full": StabilityOptions(method="hill", max_size=10 ** 6),
           "hb_monodromy": StabilityOptions(method="monodromy")}
HILL_FULL = METHODS["hill_full"]
TD_RTOL, TD_ATOL = 1e-10, 1e-12                   # time-domain runs (DOP853, restarted at the kinks)
#: what the period-end states settle on (hbcont.postprocess.attractors; the defaults: back on the orbit
#: within 1e-3, still growing below 1e-1, period-m when repeating to 1e-5, approaching it below 1e-3 and
#: halving per classify_points periods, m <= 12; growth rate fitted from period 50 until the distance is 1e-1)
ATTRACTOR = AttractorOptions()
SUB_SAMPLES = 64           # samples per period of the subharmonic figure

plt.rcParams.update({"font.size": 9, "axes.labelsize": 10, "legend.fontsize": 8, "lines.linewidth": 1.2,
                     "savefig.dpi": 160, "figure.dpi": 100})
OMEGA_LABEL = r"$\Omega = \omega_e / \Omega_0$"


# ------------------------------------------------------------------ small helpers
def config(path, **values):
    cfg = hbcont.load_config(HERE / path)
    for key, v in values.items():
        cfg = cfg.set_value(key.replace("__", "."), v)
    return cfg


def marks(branch):
    """Omegas of every located fold and stability change of a branch."""
    return np.concatenate([np.asarray(branch.folds.omega, float), np.asarray(branch.bifurcations.omega, float)])


def distance_to_marks(branch, omega):
    m = marks(branch)
    return float(np.min(np.abs(m - omega))) if m.size else float("inf")


def modulus_difference(a, b):
    return float(np.max(np.abs(np.sort(np.abs(a)) - np.sort(np.abs(b)))))


def lift(x, H_from, H_to):
    """HB coefficients [a0, a1, b1, ...] of one coordinate from H_from to H_to harmonics (zeros appended)."""
    out = np.zeros(2 * H_to + 1)
    out[:2 * H_from + 1] = x
    return out


def timed(fn, *args, **kw):
    t = time.perf_counter()
    out = fn(*args, **kw)
    return out, time.perf_counter() - t


def jsonable(v):
    if isinstance(v, dict):
        return {str(k): jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [jsonable(x) for x in v]
    if isinstance(v, np.ndarray):
        return jsonable(v.tolist())
    if isinstance(v, (complex, np.complexfloating)):
        return [float(v.real), float(v.imag)]
    if isinstance(v, (np.floating, float)):
        return None if not np.isfinite(v) else float(v)
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, np.bool_):
        return bool(v)
    return v


# ------------------------------------------------------------------ Hill vs shooting at one point
def auto_choice(system, x, W):
    """Which route ``StabilityOptions()`` (method "auto") takes at this point: "hill" or "monodromy"
    (the library's own rule, ``choose_method``, on the variational system ``point_multipliers`` uses)."""
    opts = StabilityOptions()
    psys = system.variational_system(x, W, 2 * system.harmonics, mode_cutoff=opts.mode_cutoff)
    return choose_method(system, psys, hill_harmonics(system, opts, psys.n), opts)


def compare_point(system, branch, i, shoot_options=ShootingOptions(), methods=tuple(METHODS)):
    """Shooting against the stability methods of ``methods`` (keys of METHODS) at branch point i.

    "default" is the branch's own label (hbcont.trace, fold points labelled from their unstable side)
    with the multipliers of ``StabilityOptions()``; the others are labelled from their multipliers.
    """
    W = float(branch.omega[i])
    x = system.from_coefficients(branch.coefficients[i])
    res = shooting(system, x, W, options=shoot_options)
    row = {"index": int(i), "omega": W, "distance": distance_to_marks(branch, W), "status": res.status.value,
           "converged": res.converged, "iterations": res.iterations, "monodromy": res.monodromy_method,
           "hb_error_relative": res.hb_error_relative, "state_error": res.state_error,
           "stable_shooting": res.is_stable() if res.converged else None, "max_modulus_shooting": res.max_modulus,
           "t_shooting": res.runtime, "multipliers": res.multipliers, "auto": auto_choice(system, x, W)}
    for m in methods:
        mu, t = timed(point_multipliers, system, x, W, METHODS[m])
        row[f"stable_{m}"] = bool(branch.stable[i]) if m == "default" else is_stable(mu, METHODS["default"])
        row[f"max_modulus_{m}"] = float(np.max(np.abs(mu)))
        row[f"t_{m}"] = t
        ok = res.converged
        row[f"d_{m}"] = multiplier_distance(res.multipliers, mu) if ok else float("nan")
        row[f"dmod_{m}"] = modulus_difference(res.multipliers, mu) if ok else float("nan")
        row[f"dmax_{m}"] = abs(row[f"max_modulus_{m}"] - res.max_modulus) if ok else float("nan")
    return row


def agreement(rows, *, omega_min=-np.inf, omega_max=np.inf, distance=0.0):
    """Agreement figures over the converged rows in an Omega range, farther than ``distance`` from marks.

    Per stability method m: ``agreement_m`` (fraction of equal labels), ``max_dmax_m`` (largest difference
    of the largest |mu|), ``max_dmod_m`` (of the sorted moduli), ``max_d_m`` (of the multipliers paired
    in the complex plane), ``ms_m`` (median cost per point); and the same cost for shooting.
    """
    sel = [r for r in rows if r["converged"] and omega_min <= r["omega"] < omega_max and r["distance"] > distance]
    out = {"compared": len(sel), "not_converged": sum(1 for r in rows if not r["converged"]
                                                      and omega_min <= r["omega"] < omega_max
                                                      and r["distance"] > distance)}
    if not sel:
        return out
    out.update(max_hb_error_relative=float(np.nanmax([r["hb_error_relative"] for r in sel])),
               ms_shooting=1e3 * float(np.median([r["t_shooting"] for r in sel])),
               mean_ms_shooting=1e3 * float(np.mean([r["t_shooting"] for r in sel])),
               auto_monodromy=sum(1 for r in sel if r["auto"] == "monodromy"))
    for m in METHODS:
        if f"stable_{m}" not in sel[0]:
            continue
        agree = [r["stable_shooting"] == r[f"stable_{m}"] for r in sel]
        out.update({f"agree_{m}": int(sum(agree)), f"agreement_{m}": float(np.mean(agree)),
                    f"disagree_{m}": [round(r["omega"], 5) for r, a in zip(sel, agree) if not a],
                    f"ms_{m}": 1e3 * float(np.median([r[f"t_{m}"] for r in sel]))})
        for key in ("d", "dmod", "dmax"):
            out[f"max_{key}_{m}"] = float(np.nanmax([r[f"{key}_{m}"] for r in sel]))
    return out


def attach(branch, rows):
    """Store the shooting results as per-point arrays of the branch (NaN where not computed)."""
    n = len(branch)
    k = branch.multipliers.shape[1]
    mu = np.full((n, k), np.nan, dtype=complex)
    arrays = {name: np.full(n, np.nan) for name in ("shooting_max_modulus", "shooting_stable",
                                                     "shooting_hb_error_relative", "shooting_runtime")}
    for r in rows:
        i = r["index"]
        arrays["shooting_runtime"][i] = r["t_shooting"]
        if r["converged"]:
            mu[i, :len(r["multipliers"])] = r["multipliers"]
            arrays["shooting_max_modulus"][i] = r["max_modulus_shooting"]
            arrays["shooting_stable"][i] = float(r["stable_shooting"])
            arrays["shooting_hb_error_relative"][i] = r["hb_error_relative"]
    branch.arrays.update(arrays, shooting_multipliers=mu)
    return branch


def bracket(branch, i, distance):
    """Branch points before and after point i at least ``distance`` away in Omega (None at the ends)."""
    a, b = i - 1, i + 1
    while a > 0 and abs(branch.omega[a] - branch.omega[i]) < distance:
        a -= 1
    while b < len(branch) - 1 and abs(branch.omega[b] - branch.omega[i]) < distance:
        b += 1
    return (a if a >= 0 else None), (b if b < len(branch) else None)


def strip(rows):
    return [{k: v for k, v in r.items() if k != "multipliers"} for r in rows]


# ------------------------------------------------------------------ tasks (run in worker processes)
def _cpu(fn):
    """Add the task's CPU seconds to its summary (the machine may be shared: wall time overstates cost)."""
    import functools

    @functools.wraps(fn)
    def run(*args):
        t = time.process_time()
        out, branches = fn(*args)
        out["cpu_seconds"] = time.process_time() - t
        return out, branches
    return run


@_cpu
def task_main(path):
    m = STUDY["main"]
    cfg = config(path)
    name = Path(path).stem
    system = build_system(cfg)
    branch, t_trace = timed(hbcont.trace, cfg, name=name)
    idx = []
    for sel, count in ((branch.omega >= m["omega_converged"], m["shoot_points"]),
                       (branch.omega < m["omega_converged"], m["shoot_points_low"])):
        pts = np.flatnonzero(sel)
        if pts.size:
            idx.extend(pts[np.unique(np.linspace(0, pts.size - 1, count).round().astype(int))])
    rows = [compare_point(system, branch, int(i)) for i in sorted(idx)]
    located = []
    for r in branch.bifurcations.rows():
        if r["kind"] not in ("neimark-sacker", "period-doubling") or r["omega"] < m["omega_converged"]:
            continue
        a, b = bracket(branch, int(r["index"]), 0.5 * m["bifurcation_distance"])
        loc = locate_stability_change(system, branch.omega[a], system.from_coefficients(branch.coefficients[a]),
                                      branch.omega[b], system.from_coefficients(branch.coefficients[b]),
                                      omega_tol=1e-7)
        located.append({"kind_hill": r["kind"], "omega_hill": float(r["omega"]), "omega_shooting": loc["omega"],
                        "status": loc["status"], "kind_shooting": loc["kind"], "evaluations": loc["evaluations"],
                        "runtime": loc["runtime"], "critical_multipliers": loc["multipliers"][:2]
                        if loc["multipliers"] is not None else None})
    out = {"name": name, "config": path, "points": len(branch), "trace_seconds": t_trace,
           "bifurcations": [{k: r[k] for k in ("kind", "omega", "status")} for r in branch.bifurcations.rows()],
           "folds": [float(w) for w in branch.folds.omega], "rows": strip(rows), "located": located,
           "agreement": {
               "converged_region": agreement(rows, omega_min=m["omega_converged"],
                                             distance=m["bifurcation_distance"]),
               "converged_region_all": agreement(rows, omega_min=m["omega_converged"]),
               "low_omega": agreement(rows, omega_max=m["omega_converged"]),
               "all": agreement(rows)}}
    branches = [attach(branch, rows)]
    if system.res.model.n_modes > 2:   # the default Hill truncation is capped here: trace once more with H_s = H
        full, t_full = timed(hbcont.trace, cfg, name=f"{name}_hill_full", stability_options=HILL_FULL)
        # ... and with the default truncation but Hill everywhere (no monodromy route)
        pure, t_pure = timed(hbcont.trace, cfg, name=f"{name}_hill", stability_options=METHODS["hill"])
        out["hill_default_truncation"] = {"trace_seconds": t_pure,
                                          "bifurcations": [{k: r[k] for k in ("kind", "omega", "status")}
                                                           for r in pure.bifurcations.rows()]}
        branches.append(pure)
        out["hill_full"] = {"trace_seconds": t_full,
                            "bifurcations": [{k: r[k] for k in ("kind", "omega", "status")}
                                             for r in full.bifurcations.rows()]}
        branches.append(full)
    return out, branches


@_cpu
def task_grid(p, q):
    g = STUDY["grid"]
    cfg = config(g["base"], isolator__p=p, isolator__q=q).with_overrides(harmonics=g["harmonics"],
                                                                         omega_min=g["omega_min"])
    name = f"p{p:g}_q{q:g}"
    system = build_system(cfg)
    branch, t_trace = timed(hbcont.trace, cfg, name=name, raise_on_failure=False)
    ok = [i for i in range(len(branch)) if distance_to_marks(branch, branch.omega[i])
          > STUDY["main"]["bifurcation_distance"]]
    pick = [ok[k] for k in np.unique(np.linspace(0, len(ok) - 1, g["shoot_points"]).round().astype(int))] if ok else []
    rows, spent = [], 0.0
    opts = ShootingOptions(max_iter=g["max_iter"])
    for i in pick:
        if spent > g["shoot_budget"]:
            break
        r = compare_point(system, branch, int(i), opts, methods=("default", "hill"))
        spent += r["t_shooting"]
        rows.append(r)
    out = {"name": name, "p": p, "q": q, "harmonics": g["harmonics"], "points": len(branch),
           "termination": branch.termination, "omega_end": float(branch.omega[-1]), "trace_seconds": t_trace,
           "bifurcations": [{k: r[k] for k in ("kind", "omega", "status")} for r in branch.bifurcations.rows()],
           "rows": strip(rows), "shot": len(rows), "planned": len(pick), "agreement": agreement(rows)}
    return out, [attach(branch, rows)]


def _intervals(branch):
    """Unstable intervals that start or end at a PD / NS point: (bifurcation row, index inside, other end Omega)."""
    out = []
    st = np.asarray(branch.stable, dtype=bool)
    for r in branch.bifurcations.rows():
        if r["kind"] not in ("neimark-sacker", "period-doubling"):
            continue
        i = int(r["index"])
        step = 1 if (i + 1 < len(branch) and not st[i + 1]) else -1
        j = i + step
        while 0 <= j < len(branch) and not st[j]:
            j += step
        end = float(branch.omega[min(max(j, 0), len(branch) - 1)])
        out.append((r, i, step, end))
    return out


@_cpu
def task_search(base, C, a):
    s = STUDY["search"]
    cfg = config(base, isolator__damping=C, wave__amplitude=a).with_overrides(
        harmonics=s["harmonics"], omega_min=s["omega_min"], omega_max=s["omega_max"])
    name = f"{Path(base).stem}_C{C:g}_a{a:g}"
    branch, t_trace = timed(hbcont.trace, cfg, name=name, raise_on_failure=False)
    found = []
    H, H7 = s["harmonics"], s["confirm_harmonics"]
    cfg7 = cfg.with_overrides(harmonics=H7)
    sys7 = build_system(cfg7)
    td = STUDY["timedomain"]
    for r, i, step, end in _intervals(branch):
        item = {"kind_hill": r["kind"], "omega_hill": float(r["omega"]), "other_end": end,
                "side": "above" if branch.omega[i + step] > branch.omega[i] else "below"}
        # just inside and just outside: Omega_bif +- min(inside * width, max_inside), each HB solution found
        # at H = 7 by Newton from the H = 3 branch interpolated there (walking from the bifurcation point)
        width = abs(end - float(r["omega"]))
        d = min(td["inside"] * width, td["max_inside"])
        checks = {}
        for tag, direction in (("inside", step), ("outside", -step)):
            got = branch.walk(i, d, direction)
            if got is None:
                continue
            W, c = got
            x7 = _solve7(sys7, c, H, H7, W)
            if x7 is None:
                checks[tag] = {"omega": W, "status": "newton-failed"}
                continue
            res = shooting(sys7, x7, W)
            mu7 = point_multipliers(sys7, x7, W, StabilityOptions())
            mu7h = point_multipliers(sys7, x7, W, METHODS["hill"])
            checks[tag] = {"omega": W, "status": res.status.value, "stable": res.is_stable(),
                           "hill7_stable": is_stable(mu7, METHODS["default"]),
                           "hill7_max_modulus": float(np.max(np.abs(mu7))),
                           "hill7_pure_stable": is_stable(mu7h, METHODS["default"]),
                           "hill7_pure_max_modulus": float(np.max(np.abs(mu7h))),
                           "max_modulus": res.max_modulus, "kind": crossing_kind(res.multipliers),
                           "critical": res.multipliers[:2], "hb_error_relative": res.hb_error_relative,
                           "state": res.initial_state}
        item["checks"] = checks
        found.append(item)
    others = [{k: r[k] for k in ("kind", "omega", "status")} for r in branch.bifurcations.rows()
              if r["kind"] not in ("fold",)]
    out = {"name": name, "base": base, "C": C, "a": a, "Omega0": float(branch.attrs.get("Omega0", np.nan)),
           "points": len(branch), "termination": branch.termination, "trace_seconds": t_trace,
           "bifurcations": others, "intervals": found}
    return out, [branch]


def _solve7(sys7, c, H, H7, W):
    x0 = sys7.from_coefficients(lift(c, H, H7))
    r = newton(lambda z: sys7.linearize(z, W, False)[:2], x0, residual=lambda z: sys7.residual(z, W))
    return r.x if r.converged else None


def task_timedomain(key, base, C, a, omega, state, multipliers):
    """Period-end states and the spectrum of Delta from the exact orbit at omega, perturbed."""
    cpu = time.process_time()
    td = STUDY["timedomain"]
    cfg = config(base, isolator__damping=C, wave__amplitude=a)
    ode = as_ode(hbcont.build_model(cfg))
    s_star = np.asarray(state, dtype=float)
    scale = float(np.max(np.abs(s_star)))
    mod = float(np.max(np.abs(multipliers)))
    grow = int(np.ceil(np.log(1.0 / td["perturbation"]) / np.log(mod))) if mod > 1.0 else td["max_periods"]
    periods = int(min(td["max_periods"], grow + td["extra_periods"]))
    direction = np.ones_like(s_star) / np.sqrt(s_star.size)
    fun = frequency_field(ode, omega)
    kw = ivp_settings(ode, "DOP853", TD_RTOL, TD_ATOL, np.inf)
    P = 2.0 * np.pi / omega
    s = s_star + td["perturbation"] * scale * direction
    ends, t0 = [s], time.perf_counter()
    for k in range(periods):
        run = integrate(fun, (k * P, (k + 1) * P), s, kw, kinks=ode.kinks)
        if not run.success:
            break
        s = run.state
        ends.append(s)
    ends = np.array(ends)
    n_sub = td["samples_per_period"]
    delta, t = [], periods * P
    for _ in range(td["spectrum_periods"] * n_sub):          # samples of Delta over the last periods
        run = integrate(fun, (t, t + P / n_sub), s, kw, kinks=ode.kinks)
        s, t = run.state, t + P / n_sub
        delta.append(s[0])
    seconds = time.perf_counter() - t0
    verdict = classify_attractor(ends, s_star, scale, td["classify_points"], ATTRACTOR)
    verdict["growth_per_period"] = growth_rate(ends, s_star, scale, ATTRACTOR)
    freq, spec = amplitude_spectrum(delta, P / n_sub, omega)      # freq in units of Omega
    peaks = spectrum_peaks(freq, spec)
    return {"key": key, "omega": omega, "periods": periods, "seconds": seconds, "verdict": verdict,
            "cpu_seconds": time.process_time() - cpu,
            "max_modulus": mod, "spectrum_peaks": peaks}, {"ends": ends[:, :2], "freq": freq, "spectrum": spec,
                                                           "orbit": s_star[:2]}


@_cpu
def task_ns_prepare():
    """Exact orbits (H = 7 HB solution, then shooting) across the paper's NS interval, for the time domain."""
    ns = STUDY["ns_scan"]
    cfg = config(ns["case"]).with_overrides(harmonics=ns["harmonics"], omega_min=ns["omega_min"],
                                            omega_max=ns["omega_max"])
    H, H7 = ns["harmonics"], STUDY["search"]["confirm_harmonics"]
    branch = hbcont.trace(cfg, name="ns-scan")
    sys7 = build_system(cfg.with_overrides(harmonics=H7))
    rows = [r for r in branch.bifurcations.rows() if r["kind"] == "neimark-sacker"]
    i, j = sorted(int(r["index"]) for r in rows[:2])
    out = []
    for W in ns["omegas"]:
        inside = [n for n, (k, t) in enumerate(zip(*branch.crossings(W))) if i <= k + t <= j]
        if not inside:
            out.append({"omega": W, "status": "outside the interval"})
            continue
        x7 = _solve7(sys7, branch.at(W)[inside[0]], H, H7, W)
        res = shooting(sys7, x7, W) if x7 is not None else None
        out.append({"omega": W, "status": res.status.value if res else "newton-failed",
                    "stable": res.is_stable() if res else None, "max_modulus": res.max_modulus if res else None,
                    "critical": res.multipliers[:2] if res else None, "state": res.initial_state if res else None,
                    "ns_angle_over_2pi": float(abs(np.angle(res.multipliers[0])) / (2 * np.pi)) if res else None})
    return {"ns_hill_h3": [float(r["omega"]) for r in rows], "rows": out}, []


def _three_periods(model, W, s0):
    """Delta over three forcing periods from the state s0 at phase 0, SUB_SAMPLES per period."""
    ode = as_ode(model)
    fun = frequency_field(ode, W)
    kw = ivp_settings(ode, "DOP853", TD_RTOL, TD_ATOL, np.inf)
    h = 2.0 * np.pi / W / SUB_SAMPLES
    s, out = np.array(s0, dtype=float), []
    for k in range(3 * SUB_SAMPLES):
        out.append(s[0])
        s = integrate(fun, (k * h, (k + 1) * h), s, kw, kinks=ode.kinks).state
    return np.array(out)


@_cpu
def task_subharmonic():
    sh = STUDY["subharmonic"]
    cfg = config(sh["case"])
    system = build_system(cfg)
    up = hbcont.trace(cfg.with_overrides(omega_min=0.3, omega_max=1.0), stability=False, name="fold-window")
    fold = int(np.argmax(up.folds.omega))                      # the up-sweep (upper) fold
    fi = int(up.folds.index[fold])
    s_fold = state_from_hb(system.res, system.from_coefficients(up.coefficients[fi]), float(up.folds.omega[fold]))
    rows, s_sub = [], None
    for W in sh["omegas"]:
        sol = hbcont.solve(cfg, W)
        shots = [shooting(system, system.from_coefficients(c), W) for c in sol.coefficients]
        opts = SteadyStateOptions(max_periods=sh["max_periods"], tol=1e-8)
        from_fold = steady_state(system.model, W, initial_state=s_fold, options=opts)
        from_hb = steady_state(system.model, W, initial_state=shots[0].initial_state, options=opts)
        from_rest = steady_state(system.model, W, options=opts)
        # the 1/3-subharmonic orbit followed in Omega: start from the last period-3 state found
        if from_fold.order == 3:
            s_sub = from_fold.state
        from_sub = steady_state(system.model, W, initial_state=s_sub, options=opts) if s_sub is not None else None
        if from_sub is not None and from_sub.order == 3:
            s_sub = from_sub.state
        rows.append({"omega": W, "solutions": len(sol), "amplitude": [float(v) for v in sol.amplitude],
                     "hill_stable": [bool(v) for v in sol.stable],
                     "shooting_stable": [r.is_stable() for r in shots],
                     "moduli": [np.abs(r.multipliers) for r in shots],
                     "angles_over_2pi": [np.angle(r.multipliers) / (2 * np.pi) for r in shots],
                     "from_fold": {"status": from_fold.status.value, "order": from_fold.order,
                                   "periods": from_fold.periods,
                                   "amplitude": from_fold.observables.get("amplitude", float("nan"))},
                     "from_orbit": {"status": from_hb.status.value, "order": from_hb.order,
                                    "periods": from_hb.periods},
                     "from_subharmonic": None if from_sub is None else {
                         "status": from_sub.status.value, "order": from_sub.order, "periods": from_sub.periods,
                         "amplitude": from_sub.observables.get("amplitude", float("nan"))},
                     "from_rest": {"status": from_rest.status.value, "order": from_rest.order,
                                   "periods": from_rest.periods,
                                   "amplitude": from_rest.observables.get("amplitude", float("nan"))},
                     "delta_fold": _three_periods(system.model, W, from_fold.state),
                     "delta_orbit": _three_periods(system.model, W, from_hb.state),
                     "T": 3.0 * (2.0 * np.pi / W) * np.arange(3 * SUB_SAMPLES) / (3 * SUB_SAMPLES)})
    return {"fold_omega": float(up.folds.omega[fold]), "rows": rows}, []


# ------------------------------------------------------------------ figures
def fig_branches(mains, branches):
    zoom = (1.1, 1.4)
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 10.0))
    panels = [(m, False) for m in mains] + [(mains[-1], True)]
    for ax, (m, zoomed) in zip(axes, panels):
        b = branches[m["name"]]
        plot_branch(b, ax=ax, color="0.3", label="H = 7 (Hill labels: solid stable, dashed unstable)")
        for r in m["rows"]:
            y = b.amplitude[r["index"]]
            if not r["converged"]:
                ax.plot(r["omega"], y, "s", color="0.6", ms=5, mfc="none")
            elif r["stable_shooting"] == r["stable_default"]:
                ax.plot(r["omega"], y, "o", color="tab:green", ms=3)
            else:
                ax.plot(r["omega"], y, "x", color="tab:red", ms=7, mew=1.5)
        if zoomed:
            ax.set_xlim(*zoom)
            ax.set_yscale("linear")
            for loc in m["located"]:
                ax.axvline(loc["omega_shooting"], color="tab:purple", lw=0.8, ls="--")
            ax.set_title(f"{m['name']}, zoom: NS points by shooting (purple dashed)")
        else:
            ax.axvline(STUDY["main"]["omega_converged"], color="0.5", ls=":", lw=1)
            ax.set_xscale("log")
            ax.set_title(f"{m['name']}: shooting agrees (green), disagrees (red x), not converged (grey)")
        ax.legend(loc="lower left", fontsize=7)
    fig.tight_layout()
    fig.savefig(FIGURES / "stability_branches.png")
    plt.close(fig)


def fig_agreement(mains):
    fig, axes = plt.subplots(2, 2, figsize=(9.5, 6.5), sharex=True)
    for col, m in enumerate(mains):
        rows = [r for r in m["rows"] if r["converged"]]
        w = np.array([r["omega"] for r in rows])
        ax = axes[0, col]
        ax.semilogy(w, [max(r["hb_error_relative"], 1e-16) for r in rows], "k.", ms=4)
        ax.axvline(STUDY["main"]["omega_converged"], color="0.5", ls=":", lw=1)
        ax.set_title(f"{m['name']}: HB error (shooting orbit - HB, relative)")
        ax = axes[1, col]
        styles = {"default": ("o", "library default (auto)"), "hill": ("+", "Hill, default H_s"),
                  "hill_full": (".", "Hill, H_s = H"), "hb_monodromy": ("x", "monodromy of the HB orbit")}
        for key, (marker, text) in styles.items():
            ax.semilogy(w, [max(r[f"dmax_{key}"], 1e-16) for r in rows], marker, ms=3.5, mfc="none", label=text)
        for f in marks_of(m):
            ax.axvline(f, color="tab:red", lw=0.4, alpha=0.5)
        ax.axvline(STUDY["main"]["omega_converged"], color="0.5", ls=":", lw=1)
        ax.set_title("| max|mu| - max|mu|_shooting | (red: folds / bifurcations)")
        ax.set_xlabel(OMEGA_LABEL)
        ax.set_xscale("log")
        ax.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(FIGURES / "stability_agreement.png")
    plt.close(fig)


def marks_of(m):
    return list(m["folds"]) + [b["omega"] for b in m["bifurcations"]]


def fig_search(searches, branches):
    cases = [s for s in searches if s["intervals"] or any(b["kind"] == "branch-point" for b in s["bifurcations"])]
    n = max(len(cases), 1)
    cols = 3
    rows = int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(10, 2.8 * rows), squeeze=False)
    for ax, s in zip(axes.ravel(), cases):
        plot_branch(branches[s["name"]], ax=ax, color="tab:blue", label="H = 3")
        ax.set_title(f"{s['name']} (Omega0 = {s['Omega0']:.2f} rad/s)", fontsize=8)
        ax.legend(fontsize=6, loc="lower left")
    for ax in axes.ravel()[len(cases):]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(FIGURES / "stability_search.png")
    plt.close(fig)


def _section(ax, r, d, last):
    e = d["ends"]
    ax.plot(e[:-last, 0], e[:-last, 1], ".", color="0.75", ms=1.2)
    ax.plot(e[-last:, 0], e[-last:, 1], ".", color="tab:blue", ms=2.0)
    ax.plot(d["orbit"][0], d["orbit"][1], "r+", ms=9, mew=1.8)
    ax.set_xlabel(r"$\Delta(kP)$", fontsize=7)
    ax.set_ylabel(r"$\Delta'(kP)$", fontsize=7)
    ax.tick_params(labelsize=6)
    g = r["verdict"].get("growth_per_period")
    g = float("nan") if g is None else g
    ax.set_title(f"{r['key']}\nOmega = {r['omega']:.4f}, |mu| = {r['max_modulus']:.4f}, growth {g:.4f}/period",
                 fontsize=6)


def fig_timedomain(runs, data, filename, spectra=True):
    """Stroboscopic sections (grey: transient, blue: last periods, red +: the period-1 orbit) and spectra."""
    n = len(runs)
    if not n:
        return
    last = STUDY["timedomain"]["section_points"]
    per_row = 2 if spectra else 4
    rows = int(np.ceil(n / per_row))
    cols = per_row * (2 if spectra else 1)
    fig, axes = plt.subplots(rows, cols, figsize=(10 if spectra else 12.5, 2.3 * rows), squeeze=False)
    flat = axes.ravel()
    for k, r in enumerate(runs):
        d = data[r["key"]]
        ax = flat[k * (2 if spectra else 1)]
        _section(ax, r, d, last)
        if spectra:
            ax2 = flat[2 * k + 1]
            ax2.semilogy(d["freq"], np.maximum(d["spectrum"], 1e-14), lw=0.7)
            ax2.set_xlim(0, 4)
            ax2.tick_params(labelsize=6)
            ax2.set_xlabel(r"frequency / $\Omega$", fontsize=7)
            ax2.set_title(r["verdict"]["attractor"], fontsize=6)
        else:
            ax.set_title(ax.get_title() + "\n" + r["verdict"]["attractor"], fontsize=6)
    for ax in flat[n * (2 if spectra else 1):]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(FIGURES / filename)
    plt.close(fig)


def fig_subharmonic(sub):
    fig, axes = plt.subplots(1, 2, figsize=(9.5, 3.2))
    for r in sub["rows"]:
        if r["from_fold"]["order"] == 3:
            T = np.asarray(r["T"])
            axes[0].plot(T, r["delta_fold"], label=f"1/3-subharmonic (from the fold state), Omega = {r['omega']}")
            axes[0].plot(T, r["delta_orbit"], "--", label="the stable period-1 orbit (shooting)")
            P = 2.0 * np.pi / r["omega"]
            for k in range(1, 3):
                axes[0].axvline(k * P, color="0.7", lw=0.6)
            break
    axes[0].set_xlabel("T (three forcing periods from phase 0)")
    axes[0].set_ylabel(r"$\Delta$")
    axes[0].legend(fontsize=7)
    for r in sub["rows"]:
        ang = np.abs(np.asarray(r["angles_over_2pi"][0]))
        axes[1].plot(np.full(ang.size, r["omega"]), ang, "o", ms=4, mfc="none", color="k")
    axes[1].axhline(1 / 3, color="tab:red", ls="--", label="1/3 (a 1:3 resonance of the multipliers)")
    axes[1].set_xlabel(OMEGA_LABEL)
    axes[1].set_ylabel(r"|arg $\mu$| / 2$\pi$ (period-1 orbit, shooting)")
    axes[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(FIGURES / "stability_subharmonic.png")
    plt.close(fig)


# ------------------------------------------------------------------ driver
def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--figures-only", action="store_true", help="redraw the figures from the stored results")
    parser.add_argument("--quick", action="store_true",
                        help="smoke run: few shooting points, one search case per base (not for the docs)")
    args = parser.parse_args()
    if args.figures_only:
        draw()
        return
    if args.quick:
        STUDY["main"]["shoot_points"], STUDY["main"]["shoot_points_low"] = 6, 2
        STUDY["search"]["damping"] = STUDY["search"]["damping"][:1]
        STUDY["search"]["amplitude"] = STUDY["search"]["amplitude"][:1]
        STUDY["grid"]["p"], STUDY["grid"]["q"] = [1.0], [2.0, 0.5]
        STUDY["subharmonic"]["omegas"] = STUDY["subharmonic"]["omegas"][:1]
        STUDY["timedomain"]["max_periods"] = 300
        STUDY["timedomain"]["cases"] = STUDY["timedomain"]["cases"][:1]
        STUDY["ns_scan"]["omegas"] = STUDY["ns_scan"]["omegas"][:2]
    RESULTS.mkdir(parents=True, exist_ok=True)
    FIGURES.mkdir(parents=True, exist_ok=True)
    t_start = time.perf_counter()
    branches, summary = {}, {"study": STUDY}
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        futures = {("main", c): pool.submit(task_main, c) for c in reversed(STUDY["main"]["cases"])}
        for base in STUDY["search"]["bases"]:
            for C in STUDY["search"]["damping"]:
                for a in STUDY["search"]["amplitude"]:
                    futures[("search", base, C, a)] = pool.submit(task_search, base, C, a)
        futures[("subharmonic",)] = pool.submit(task_subharmonic)
        futures[("ns_scan",)] = pool.submit(task_ns_prepare)
        for p in STUDY["grid"]["p"]:
            for q in STUDY["grid"]["q"]:
                futures[("grid", p, q)] = pool.submit(task_grid, p, q)
        searches = [f.result()[0] for k, f in futures.items() if k[0] == "search"]
        td_jobs, td_alias = {}, {}     # submitted as soon as the searches are done; one run per inside point
        td_cases = {(str(b), float(C), float(a)) for b, C, a in STUDY["timedomain"]["cases"]}
        for s in searches:
            if (Path(s["base"]).stem, float(s["C"]), float(s["a"])) not in td_cases:
                continue
            for n, item in enumerate(s["intervals"]):
                ins = item["checks"].get("inside")
                if ins and ins.get("status") == "converged" and not ins["stable"]:
                    key = f"{s['name']}#{n}"
                    same = [k for k, w in td_alias.items() if k.split("#")[0] == s["name"] and w == ins["omega"]]
                    td_alias[key] = ins["omega"]
                    if same:
                        td_alias[key] = same[0]
                        continue
                    td_jobs[key] = pool.submit(task_timedomain, key, s["base"], s["C"], s["a"], ins["omega"],
                                               ins["state"], ins["critical"])
        ns_scan = futures[("ns_scan",)].result()[0]
        paper = STUDY["ns_scan"]
        for r in ns_scan["rows"]:
            if r.get("status") == "converged" and not r["stable"]:
                key = f"ns-scan@{r['omega']:.4f}"
                r["key"] = key
                td_jobs[key] = pool.submit(task_timedomain, key, paper["case"], paper["damping"], paper["amplitude"],
                                           r["omega"], r["state"], r["critical"])
        results = {k: f.result() for k, f in futures.items()}
        for out, bs in results.values():
            for b in bs:
                branches[b.name] = b
        mains = [results[("main", c)][0] for c in STUDY["main"]["cases"]]
        grids = [v[0] for k, v in results.items() if k[0] == "grid"]
        sub = results[("subharmonic",)][0]
        td = {k: f.result() for k, f in td_jobs.items()}
    for s in searches:
        for n, item in enumerate(s["intervals"]):
            key = f"{s['name']}#{n}"
            if isinstance(td_alias.get(key), str):     # the same inside point as another end of the interval
                item["timedomain"] = {"same_run_as": td_alias[key]}
            else:
                item["timedomain"] = td[key][0] if key in td else None
            for c in item["checks"].values():
                c.pop("state", None)
    for r in ns_scan["rows"]:
        r["timedomain"] = td[r["key"]][0] if r.get("key") in td else None
        r.pop("state", None)
    extra = [branches[f"{m['name']}{suffix}"] for m in mains if "hill_full" in m for suffix in ("_hill_full", "_hill")]
    hbcont.save([branches[m["name"]] for m in mains] + extra, RESULTS / "main.h5")
    hbcont.save([branches[g["name"]] for g in grids], RESULTS / "grid.h5")
    hbcont.save([branches[s["name"]] for s in searches], RESULTS / "search.h5")
    with h5py.File(RESULTS / "timedomain.h5", "w") as f:
        f.attrs["description"] = "period-end states (Delta, Delta') and spectra of Delta from studies/stability/run.py"
        for key, (info, data) in td.items():
            g = f.create_group("runs/" + key.replace("#", "_interval"))
            for k, v in data.items():
                g.create_dataset(k, data=np.asarray(v))
            g.attrs.update(key=key, omega=info["omega"], attractor=info["verdict"]["attractor"])
        for r in sub["rows"]:
            g = f.create_group(f"subharmonic/Omega_{r['omega']:.4f}")
            for k in ("delta_fold", "delta_orbit", "T"):
                g.create_dataset(k, data=np.asarray(r.pop(k)))
            g.attrs["omega"] = r["omega"]
    runs = [v[0] for v in td.values()]
    cpu = sum(x.get("cpu_seconds", 0.0) for x in mains + grids + searches + [sub, ns_scan] + runs)
    ns_scan["cpu_seconds"] = results[("ns_scan",)][0].get("cpu_seconds", 0.0)
    summary.update(main=mains, grid=grids, search=searches, subharmonic=sub, timedomain_runs=runs, ns_scan=ns_scan,
                   runtime_seconds=time.perf_counter() - t_start, cpu_seconds=cpu, workers=args.workers,
                   hbcont_version=hbcont.__version__)
    SUMMARY.write_text(json.dumps(jsonable(summary), indent=1))
    draw()
    print(f"done in {summary['runtime_seconds']:.0f} s ({cpu:.0f} CPU s in the workers); "
          f"wrote {SUMMARY.relative_to(ROOT)}")


def draw():
    """All figures from the stored results (``--figures-only`` runs only this)."""
    summary = json.loads(SUMMARY.read_text())
    branches = {**hbcont.load_all(RESULTS / "main.h5"), **hbcont.load_all(RESULTS / "search.h5")}
    with h5py.File(RESULTS / "timedomain.h5", "r") as f:
        data = {g.attrs["key"]: {k: g[k][()] for k in g} for g in f["runs"].values()} if "runs" in f else {}
        series = {float(g.attrs["omega"]): {k: g[k][()] for k in g} for g in f["subharmonic"].values()} \
            if "subharmonic" in f else {}
    sub = summary["subharmonic"]
    for r in sub["rows"]:
        r.update(series.get(float(r["omega"]), {}))
    fig_branches(summary["main"], branches)
    fig_agreement(summary["main"])
    fig_search(summary["search"], branches)
    runs = summary.get("timedomain_runs", [])
    fig_timedomain([r for r in runs if not r["key"].startswith("ns-scan")], data, "stability_timedomain.png")
    fig_timedomain([r for r in runs if r["key"].startswith("ns-scan")], data, "stability_ns_scan.png", spectra=False)
    fig_subharmonic(sub)


if __name__ == "__main__":
    main()
