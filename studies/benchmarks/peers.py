"""Peers side by side on the forced Duffing curve (H = 1 and H = 5, w in [0.5, 3]).

Tools, all timed in this one run (so the ratios share the machine's load):

* hbcont ``trace`` (default options): folds located, without and with stability;
  also with ``detect_folds=False`` and no stability, which is what pyHarm's FRF does.
* pyHarm (PyPI ``pyharm-os``), installed by this script into its own virtual
  environment ``studies/benchmarks/.venv-pyharm`` (git-ignored; never a dependency
  of hbcont) and run there by ``_pyharm_runner.py`` in a subprocess that times
  ``Maestro(input) + operate()`` itself (import and one warm-up run excluded).
  Nonlinear FRF with tangent predictor, arc-length corrector, acceptance step rule.
  If pyHarm cannot be installed the output says "pyHarm unavailable" and the rest runs.
* a plain ``scipy.optimize.fsolve`` natural-parameter sweep (up and down, each
  point started from the previous one, no folds: it jumps) on the same
  harmonic-balance equations (``reference.HB``, numpy AFT, no Jacobian passed),
  with an Omega step of 1e-3 so that each jump - the sweep's only view of a
  fold - is placed within 1e-3 of the fold.

Matching the accuracy (how):

* Point accuracy: every tool converges its Newton iterations tightly - hbcont
  corrector xtol 1e-10 (scaled update) / ftol 1e-13 (its defaults), pyHarm
  NewtonRaphson tol_residual = tol_delta_x = 1e-10, fsolve xtol = 1e-12.  All points
  are then measured with the SAME ruler, the independent force-form residual
  ``|R|_inf / F`` of ``reference.HB`` (and, for H = 1, the closed-form
  frequency-amplitude equation): all stay below 1e-9.
* Curve resolution: the branch must resolve the resonance peak (largest amplitude)
  and both fold frequencies to 1e-3 (relative peak error, absolute Omega error of the
  branch's turning points, or for a sweep its last point before the jump).  For
  pyHarm the largest ``ds_max`` of a ladder (1 = its default, 0.5, 0.2, 0.1, 0.05,
  0.02) that meets this is selected ("pyHarm matched"); the whole ladder is reported.
  pyHarm with its out-of-the-box solver (scipy ``root`` hybr, xtol 1.5e-8) and
  default steps is reported too.
  The exact references: H = 1 closed form; H = 5 folds and peak solved independently
  from the numpy residual (``reference.hb_fold``, ``reference.hb_peak``).

AFT sampling: hbcont's default (exact for a cubic), pyHarm nti = 64, fsolve/reference
N = max(32, 4(2H+1)); all exact for the cubic at H <= 5, so the discretisations agree.

Prints JSON.  Run:  python studies/benchmarks/peers.py [--repeats 5] [--no-pyharm]
"""
from __future__ import annotations

import _common  # noqa: F401  (first: sets OPENBLAS_NUM_THREADS=1 before numpy is imported)
from _common import HERE, base_parser, duffing_config, emit, fold_errors, loadavg, machine, timed, timing_block
from _common import turning_points

import json
import os
import subprocess
import sys
import tempfile
import time
import warnings

import numpy as np
from scipy.optimize import fsolve

import hbcont
from hbcont.options import ContinuationOptions
import reference as ref

VENV = HERE / ".venv-pyharm"
RUNNER = HERE / "_pyharm_runner.py"
PYHARM_PACKAGE = "pyharm-os"
LADDER = (1.0, 0.5, 0.2, 0.1, 0.05, 0.02)
RESOLUTION = 1e-3          # peak and fold frequencies to this
POINT_TOL = 1e-9           # max |R|_inf / F accepted as "converged" for every tool
FSOLVE_STEP = 1e-3


# ------------------------------------------------------------------ exact references
def exact(H: int, seed_branch) -> dict:
    """Exact folds and peak of the H-harmonic Duffing curve (independent of every tool)."""
    if H == 1:
        folds = [w for w, _ in ref.closed_form_folds()]
        wp, ap = ref.closed_form_peak()
    else:
        folds = []
        for i in seed_branch.folds.index:
            c, w = ref.hb_fold(H, seed_branch.coefficients[int(i)], seed_branch.omega[int(i)])
            folds.append(w)
        i = int(np.argmax(seed_branch.amplitude))
        c, wp = ref.hb_peak(H, seed_branch.coefficients[i], seed_branch.omega[i])
        ap = ref.amplitude(c)
    return {"folds_omega": sorted(folds), "peak_omega": wp, "peak_amplitude": ap}


def measure(H: int, omega, coeffs, ex: dict, fold_estimates=None) -> dict:
    """The same accuracy measures for every tool's points."""
    W = np.asarray(omega, dtype=float)
    Cf = np.asarray(coeffs, dtype=float)
    A = np.hypot(Cf[:, 1], Cf[:, 2])
    hb = ref.HB(H)
    d = {"max_force_residual_rel": max(hb.relative_residual(c, w) for c, w in zip(Cf, W))}
    if H == 1:
        rel_a, rel_dist, _ = ref.closed_form_error(W, A)
        d["max_rel_error_A"] = float(rel_a.max())
        d["max_rel_distance"] = float(rel_dist.max())
    fe = fold_errors(turning_points(W) if fold_estimates is None else fold_estimates, ex["folds_omega"])
    d["fold_omega_errors"] = fe
    d["peak_rel_error"] = float(abs(A.max() / ex["peak_amplitude"] - 1.0))
    d["resolved_to_1e-3"] = bool(max(fe) <= RESOLUTION and d["peak_rel_error"] <= RESOLUTION
                                 and d["max_force_residual_rel"] <= POINT_TOL)
    return d


# ------------------------------------------------------------------ hbcont
def hbcont_rows(H: int, repeats: int):
    cfg = duffing_config(H)
    rows = []
    variants = [("hbcont trace (folds located, no stability)", dict(stability=False)),
                ("hbcont trace (no fold location, no stability; like pyHarm)",
                 dict(stability=False, options=ContinuationOptions(detect_folds=False))),
                ("hbcont trace (folds + stability)", dict(stability=True))]
    seed = None
    for label, kw in variants:
        b, times, loads = timed(lambda: hbcont.trace(cfg, **kw), repeats)
        seed = seed or b
        rows.append((label, b, times, loads))
    ex = exact(H, seed)
    out = []
    for label, b, times, loads in rows:
        fold_est = b.folds.omega if len(b.folds) else None
        d = {"tool": "hbcont", "label": label, "points": len(b),
             "evaluations": {"linearize (R + J)": b.attrs["counters"].get("linearize")},
             **timing_block(times, len(b), loads),
             "accuracy": measure(H, b.omega, b.coefficients, ex, fold_est),
             "tolerances": "corrector xtol 1e-10 (scaled), ftol 1e-13; fold_tol 1e-12 (defaults)"}
        out.append(d)
    return out, ex


# ------------------------------------------------------------------ pyHarm
def venv_python():
    return VENV / ("Scripts/python.exe" if os.name == "nt" else "bin/python")


def ensure_pyharm(allow_install: bool) -> dict:
    """Create the pyHarm venv and install pyharm-os unless it is there; returns a status dict."""
    py = venv_python()
    info = {"venv": str(VENV.relative_to(HERE.parents[1]))}

    def importable():
        if not py.exists():
            return None
        r = subprocess.run([str(py), "-c", "import importlib.metadata as m; print(m.version('pyHarm-os'))"],
                           capture_output=True, text=True, timeout=300)
        return r.stdout.strip() if r.returncode == 0 else None

    v = importable()
    if v:
        return dict(info, available=True, version=v, installed_now=False)
    if not allow_install:
        return dict(info, available=False, reason="pyHarm unavailable (not installed and --no-install given)")
    t0 = time.perf_counter()
    try:
        if not py.exists():
            subprocess.run([sys.executable, "-m", "venv", str(VENV)], check=True, capture_output=True, text=True,
                           timeout=600)
        r = subprocess.run([str(py), "-m", "pip", "install", "--quiet", PYHARM_PACKAGE], capture_output=True,
                           text=True, timeout=1800)
        if r.returncode != 0:
            tail = (r.stderr or r.stdout).strip().splitlines()[-3:]
            return dict(info, available=False, reason="pyHarm unavailable: pip install failed: " + " | ".join(tail))
    except (OSError, subprocess.SubprocessError) as exc:
        return dict(info, available=False, reason=f"pyHarm unavailable: {type(exc).__name__}: {exc}")
    v = importable()
    if not v:
        return dict(info, available=False, reason="pyHarm unavailable: installed but cannot be imported")
    return dict(info, available=True, version=v, installed_now=True, install_s=time.perf_counter() - t0)


def run_pyharm(settings: list) -> list:
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "pyharm.json")
        r = subprocess.run([str(venv_python()), str(RUNNER), json.dumps(settings), out], capture_output=True,
                           text=True, timeout=1800, cwd=tmp)
        if r.returncode != 0 or not os.path.exists(out):
            tail = (r.stderr or r.stdout).strip().splitlines()[-5:]
            raise RuntimeError("pyHarm run failed: " + " | ".join(tail))
        with open(out) as f:
            return json.load(f)


def pyharm_settings(H, ds_max, repeats, solver="NewtonRaphson", tol=1e-10, ds0=None, timeout_s=60):
    return {"H": H, "nti": 64, "ds0": ds0 if ds0 is not None else min(1e-2, ds_max), "ds_min": 1e-8,
            "ds_max": ds_max, "solver": solver, "tol": tol, "repeats": repeats, "corrector": "arc_length",
            "omega_min": 0.5, "omega_max": 3.0, "timeout_s": timeout_s}


def stall_message(W, timeout_s) -> str:
    tail = np.unique(np.round(W[-20:], 6))
    how = (f"it cycles between the points at omega = {', '.join(f'{w:.4g}' for w in tail)}" if tail.size <= 3
           else f"last omega {W[-1]:.4g}")
    return f"did not reach omega = 3: stopped by pyHarm's {timeout_s} s timer after {W.size} points; {how}"


def pyharm_row(label, r, H, ex) -> dict:
    if "error" in r:
        return {"tool": "pyHarm", "label": label, "error": r["error"], "settings": r["settings"]}
    W = np.asarray(r["omega"])
    acc = measure(H, r["omega"], r["coefficients"], ex)
    acc["resolved_to_1e-3"] = bool(acc["resolved_to_1e-3"] and r["reached_end"])
    return {"tool": "pyHarm", "label": label, "version": r.get("version"), "points": r["points"],
            "reached_end": r["reached_end"],
            **({"failure": stall_message(W, r["settings"]["timeout_s"])} if not r["reached_end"] else {}),
            "points_in_window": int(np.count_nonzero((W >= 0.5) & (W <= 3.0))),
            "evaluations": {"residual": r["residual_evaluations"], "jacobian": r["jacobian_evaluations"]},
            "wall_s_median": r["median_s"], "wall_s_min": min(r["times_s"]),
            "wall_s_all": [round(t, 6) for t in r["times_s"]], "runs": len(r["times_s"]),
            "cpu_s_median": r.get("cpu_median_s"), "points_per_s": r["points"] / r["median_s"],
            "loadavg_1min_during": [r["loadavg"][0]], "folds_reported_by_pyharm": r["folds_reported"],
            "settings": r["settings"], "accuracy": acc,
            "tolerances": (f"{r['settings']['solver']} " + ("pyHarm default tolerances" if r["settings"]["tol"] is None
                                                            else f"tol {r['settings']['tol']:g}")
                           + f", ds_max {r['settings']['ds_max']:g}, nti {r['settings']['nti']}")}


def pyharm_rows(H, repeats, ex) -> dict:
    ladder = run_pyharm([pyharm_settings(H, ds, 1, timeout_s=30) for ds in LADDER])
    lad = [pyharm_row(f"ladder ds_max={ds:g}", r, H, ex) for ds, r in zip(LADDER, ladder)]
    chosen = next((ds for ds, row in zip(LADDER, lad) if row.get("accuracy", {}).get("resolved_to_1e-3")), None)
    final = [pyharm_settings(H, 1.0, repeats, solver="scipyroot", tol=None, ds0=1.0)]
    if chosen is not None:
        final.append(pyharm_settings(H, chosen, repeats))
    res = run_pyharm(final)
    rows = [pyharm_row("pyHarm out of the box (scipyroot hybr, default steps ds0 = ds_max = 1)", res[0], H, ex)]
    if chosen is not None:
        rows.append(pyharm_row(f"pyHarm matched (NewtonRaphson 1e-10, ds_max = {chosen:g}: coarsest ladder step "
                               f"resolving peak and folds to 1e-3)", res[1], H, ex))
    ladder_summary = [{"ds_max": ds, "points": row.get("points"), "wall_s": row.get("wall_s_median"),
                       "reached_end": row.get("reached_end"),
                       "peak_rel_error": row.get("accuracy", {}).get("peak_rel_error"),
                       "max_fold_omega_error": max(row.get("accuracy", {}).get("fold_omega_errors", [np.inf])),
                       "max_force_residual_rel": row.get("accuracy", {}).get("max_force_residual_rel"),
                       "resolved_to_1e-3": row.get("accuracy", {}).get("resolved_to_1e-3"),
                       "error": row.get("error")} for ds, row in zip(LADDER, lad)]
    return {"rows": rows, "ladder": ladder_summary, "chosen_ds_max": chosen}


# ------------------------------------------------------------------ fsolve natural sweep
def fsolve_sweep(H: int, direction: str, step: float):
    """Natural-parameter sweep with scipy.optimize.fsolve (hybrd, forward-difference Jacobian).

    Each point starts from the previous solution.  A point counts as converged when
    |R|_inf / F <= 1e-10 (fsolve's own flag is not used: with xtol = 1e-12 it often
    reports "not making good progress" at a converged point); a point that is not
    gets a second fsolve call from fsolve's own result.  When the previous
    solution does not lead to a converged point - past a fold, where fsolve tends
    to stall at the ghost of the vanished solution - it is restarted from zero
    and then from first-harmonic guesses of amplitude 0.5, 1, 2, 4 at four phases.
    """
    hb = ref.HB(H)
    n = int(round((3.0 - 0.5) / step)) + 1
    W = np.linspace(0.5, 3.0, n)
    if direction == "down":
        W = W[::-1]
    restarts = [np.zeros(hb.nb)]
    for amp in (0.5, 1.0, 2.0, 4.0):
        for ph in (0.0, 0.5 * np.pi, np.pi, 1.5 * np.pi):
            s = np.zeros(hb.nb)
            s[1], s[2] = amp * np.cos(ph), amp * np.sin(ph)
            restarts.append(s)
    c = np.zeros(hb.nb)
    Cs, nfev, n_restarted, n_failed = [], 0, 0, 0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for w in W:
            best = None
            for k, start in enumerate([c] + restarts):
                sol = start
                for _ in range(2):  # a second call from fsolve's own result polishes a nearly converged point
                    sol, info, ier, _ = fsolve(hb.residual, sol, args=(w,), xtol=1e-12, full_output=True)
                    nfev += info["nfev"]
                    if hb.relative_residual(sol, w) <= 1e-10:
                        best = sol
                        break
                if best is not None:
                    n_restarted += k > 0
                    break
            if best is None:
                n_failed += 1
                best = sol
            c = best
            Cs.append(best.copy())
    Cs = np.array(Cs)
    A = np.hypot(Cs[:, 1], Cs[:, 2])
    jumps = [i for i in range(1, n) if abs(A[i] - A[i - 1]) > 0.1 * max(A[i], A[i - 1])]
    return W, Cs, nfev, (n_restarted, n_failed), [float(W[i - 1]) for i in jumps], [float(W[i]) for i in jumps]


def fsolve_row(H: int, repeats: int, ex: dict) -> dict:
    def both():
        return [fsolve_sweep(H, d, FSOLVE_STEP) for d in ("up", "down")]

    res, times, loads = timed(both, repeats)
    W = np.concatenate([r[0] for r in res])
    Cf = np.concatenate([r[1] for r in res])
    before = [w for r in res for w in r[4]]
    acc = measure(H, W, Cf, ex, fold_estimates=before)
    return {"tool": "scipy.optimize.fsolve", "label": f"fsolve natural sweep up + down, step {FSOLVE_STEP:g}",
            "points": int(W.size), "evaluations": {"residual (incl. finite-difference Jacobians)": int(sum(r[2] for r in res))},
            "restarted_points": int(sum(r[3][0] for r in res)), "failed_points": int(sum(r[3][1] for r in res)),
            "jumps": [{"direction": d, "omega_before": b, "omega_after": a}
                      for d, r in zip(("up", "down"), res) for b, a in zip(r[4], r[5])],
            **timing_block(times, int(W.size), loads), "accuracy": acc,
            "tolerances": f"fsolve xtol 1e-12, step {FSOLVE_STEP:g} (jumps to within the step of the folds)"}


def main(argv=None):
    p = base_parser(__doc__.splitlines()[0], repeats=5)
    p.add_argument("--no-pyharm", action="store_true", help="skip pyHarm")
    p.add_argument("--no-install", action="store_true", help="use the pyHarm venv only if it already exists")
    args = p.parse_args(argv)
    out = {"benchmark": "peers", "machine": machine(), "resolution": RESOLUTION, "point_tolerance": POINT_TOL}
    ph = {"available": False, "reason": "pyHarm skipped (--no-pyharm)"} if args.no_pyharm else ensure_pyharm(not args.no_install)
    out["pyharm"] = ph
    out["cases"] = []
    for H in (1, 5):
        case = {"H": H}
        rows, ex = hbcont_rows(H, args.repeats)
        case["exact"] = ex
        ph_rows = {}
        if ph.get("available"):
            try:
                ph_rows = pyharm_rows(H, args.repeats, ex)
                rows += ph_rows["rows"]
                case["pyharm_ladder"] = ph_rows["ladder"]
                case["pyharm_chosen_ds_max"] = ph_rows["chosen_ds_max"]
            except (RuntimeError, subprocess.SubprocessError, OSError, ValueError) as exc:
                case["pyharm_error"] = f"pyHarm unavailable for this case: {exc}"
        else:
            case["pyharm_error"] = ph.get("reason", "pyHarm unavailable")
        rows.append(fsolve_row(H, max(1, min(args.repeats, 3)), ex))
        base, base_cpu = rows[0]["wall_s_median"], rows[0].get("cpu_s_median")
        for r in rows:
            if "wall_s_median" in r:
                r["time_ratio_vs_hbcont_folds_no_stability"] = r["wall_s_median"] / base
                r["time_per_point_ratio_vs_hbcont"] = (r["wall_s_median"] / r["points"]) / (base / rows[0]["points"])
                if r.get("cpu_s_median") and base_cpu:
                    r["cpu_ratio_vs_hbcont_folds_no_stability"] = r["cpu_s_median"] / base_cpu
        case["rows"] = rows
        case["loadavg_after"] = loadavg()
        out["cases"].append(case)
    out["loadavg_end"] = loadavg()
    emit(out, args.out)


if __name__ == "__main__":
    main()
