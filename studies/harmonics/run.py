"""Accuracy of the multi-harmonic balance against the time-domain steady state.

Run from the repository root:

    python3 studies/harmonics/run.py            # uses the cached time-domain references
    python3 studies/harmonics/run.py --fresh    # recomputes them (5-8 min on 2 shared cores)
    python3 studies/harmonics/run.py --q05-off  # only the failed off-resonance attempts of (1, 0.5)

For the paper's ship (studies/paper/paper.toml: flexible hull, 3 elastic modes, lambda = L) with
the isolator exponents (p, q) in {(1, 2), (1, 0.5), (2, 1), (2, 2), (0.5, 1)}, plus the smooth cubic
spring (1, 3) as a control, at frequencies on and off resonance (POINTS), it measures the relative
error of the harmonic balance with H = 1, 3, 5, 7, 9 (and 11, 15, 21, 31 for the convergence fits)
against a time-domain steady state in

    Delta_1 (``amplitude``), peak |Delta| (``peak``), E_k, <P_in>, <P_a>,

fits log(error) against H (exponential convergence) and against log H (algebraic convergence), and
finds the H needed for 1 %, 0.1 % and 0.01 % accuracy.

Per point:

* HB, H = 1..9: ``hbcont.solve(cfg, Omega, harmonics=H, stability=False)`` (all solutions from the
  standard starts; the point is used only if there is exactly one), default quadrature.
  H = 11..31 and the reference start H = 41: ``ShipHarmonicBalance(model, H, options=HBOptions(nodes=128))`` and
  ``hbcont.solvers.newton.newton`` started from the solution at the previous H (128 Gauss-Jacobi
  nodes per interval: the default 32 are not enough beyond H ~ 15, see docs/accuracy.md).
* Reference, run 1: ``steady_state`` from ``state_from_hb`` of the H = 41 solution, DOP853,
  rtol = 1e-11, atol = 1e-13 min(1, |Delta_1|), tol = 1e-10 (1e-8 for q < 1, 1e-6 for p < 1, where
  the period-to-period change levels off), 2^14 samples of the analysed period (2^16 for
  (1, 0.5) at Omega = 0.15, see SAMPLES), at most 3000 periods.
* Reference, run 2 (the one used): from the end state of run 1, rtol = 1e-12, atol / 10, tol / 10,
  twice the samples, at most 60 periods.  |run 1 - run 2| is the reference's own error estimate; errors
  below ten times it (or 1e-11) count as unresolved ("floor") and are left out of the fits, as are
  H = 1 (pre-asymptotic) and errors smaller than the error at some larger H (the signed error
  crosses zero there: an accidental cancellation, not convergence).
* Also stored: the power balance of the reference, and its distance to the HB solution at H = 41.
  Where that distance exceeds 1e-4 (p = 1, q = 0.5 at Omega = 0.452 only), the HB is continued to
  H = 61, 81, 121, 161 (256 nodes, up to 100 Newton iterations) to show where it meets the reference.

<P_a> of the reference is taken as the damper's mean power 2 eta <|Delta'|^(p+1)>: the spring part
of <f Delta'> is a total derivative and averages to exactly zero, but its sample mean (included in
the library's time-domain ``P_a``) converges slowly for kinked springs and loses digits to rounding
when <P_a> is much smaller than the spring's power amplitude (both values are stored; see
docs/accuracy.md).

Time-domain references are cached in results/harmonics/*.json (results/ is git-ignored): a rerun
takes 20-40 s.  Writes studies/harmonics/summary.json, docs/figures/accuracy_errors.png,
docs/figures/accuracy_rates.png and results/harmonics/tables.md (the tables of docs/accuracy.md).

Only wiring lives here: library calls, numpy (errors, least-squares fits) and matplotlib.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hbcont  # noqa: E402
from hbcont.hb.ship_residual import ShipHarmonicBalance  # noqa: E402
from hbcont.options import HBOptions, NewtonOptions  # noqa: E402
from hbcont.postprocess.power import ship_observables  # noqa: E402
from hbcont.solvers.newton import newton  # noqa: E402
from hbcont.timedomain import (ShipODE, SteadyStateOptions, fourier_coefficients, state_from_hb,  # noqa: E402
                               steady_state)

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / "studies" / "paper" / "paper.toml"
CACHE = ROOT / "results" / "harmonics"
SUMMARY = Path(__file__).resolve().parent / "summary.json"
FIGURES = ROOT / "docs" / "figures"

H_TABLE = (1, 3, 5, 7, 9)              # the study's harmonics (solved with hbcont.solve)
H_EXTRA = (11, 15, 21, 31)             # for the fits only (nodes = 128)
H_START = 41                           # HB solution the time domain starts from
NODES_HIGH = 128
H_CHECK = (61, 81, 121, 161)           # where the reference and H = 41 disagree by more than CHECK_GAP
NODES_CHECK = 256
CHECK_GAP = 1e-4
QUANTITIES = ("amplitude", "peak", "E_k", "P_in", "P_a")
LABELS = {"amplitude": r"$\Delta_1$", "peak": r"peak $|\Delta|$", "E_k": r"$E_k$",
          "P_in": r"$\langle P_{in}\rangle$", "P_a": r"$\langle P_a\rangle$"}
TARGETS = (1e-2, 1e-3, 1e-4)
FLOOR_FACTOR = 10.0
FLOOR_MIN = 1e-11                      # double-precision sample means of the reference
FIT_HMIN = 3                           # fits use H >= 3 (H = 1 is pre-asymptotic)

# (p, q): frequencies and why.  Hull peaks: Xi = 0.452, 1.229, 2.405; Omega = 1 is the isolator's
# linear resonance (a resonance only for q = 1: for q != 1 the isolator's frequency depends on the
# stroke).  Every point has exactly one solution for H = 1..9 (checked below).
POINTS = {
    (1.0, 2.0): [(0.3, "off"), (0.7, "off"), (1.229, "on: hull mode 2")],
    (1.0, 0.5): [(0.15, "off"), (0.452, "on: hull mode 1"), (1.229, "on: hull mode 2"), (2.405, "on: hull mode 3")],
    (2.0, 1.0): [(0.7, "off"), (1.0, "on: isolator"), (1.229, "on: hull mode 2")],
    (2.0, 2.0): [(0.3, "off"), (0.7, "off"), (1.229, "on: hull mode 2")],
    (0.5, 1.0): [(0.3, "off"), (0.7, "off"), (1.0, "on: isolator")],
    (1.0, 3.0): [(0.7, "off"), (1.229, "on: hull mode 2")],
}
CONTROL = (1.0, 3.0)                   # smooth (cubic) control, not one of the five cases
# q = 0.5 off resonance: the stroke is ~1e-5 (the spring is stiff at small strokes); at 0.7 and 1.0
# the time domain started on the HB orbit does not settle on a period-1 orbit, at 0.15 and 0.3 it
# fails with 2^10 samples (``--q05-off`` repeats the attempts).  At 0.15, Delta crosses zero three
# times in quick succession, twice a period, and the analysed period needs 2^16 samples (SAMPLES).
Q05_OFF = (0.15, 0.3, 0.7, 1.0)
SAMPLES = {(1.0, 0.5, 0.15): 2 ** 16}  # samples of run 1 (run 2: twice as many); default 2^14
RATE_POINT = {(0.5, 1.0): 1.0}         # the point of accuracy_rates.png (default: Omega = 1.229)


def case_name(p, q) -> str:
    return f"p={p:g},q={q:g}"


def config(p, q):
    return hbcont.load_config(CONFIG).set_value("isolator.p", p).set_value("isolator.q", q)


# ------------------------------------------------------------------ harmonic balance
def hb_observables(hb, x, Omega) -> dict:
    return {k: float(v[0]) for k, v in ship_observables(hb, [Omega], np.asarray(x)[None]).items()}


def hb_newton(model, H, Omega, x_prev, nodes=NODES_HIGH, options=NewtonOptions()):
    """Newton at H harmonics from the solution at a lower H (padded with zeros)."""
    hb = ShipHarmonicBalance(model, H, options=HBOptions(nodes=nodes))
    x0 = np.zeros(hb.n_unknowns)
    x0[:len(x_prev)] = x_prev
    r = newton(lambda z: hb.linearize(z, Omega, False)[:2], x0, options, residual=lambda z: hb.residual(z, Omega))
    return hb, r


def hb_check(model, Omega, x41) -> dict:
    """HB at H = 61..161 (256 nodes, up to 100 Newton iterations), each from the previous H."""
    out, x = {}, x41
    for H in H_CHECK:
        hb, r = hb_newton(model, H, Omega, x, nodes=NODES_CHECK, options=NewtonOptions(max_iter=100))
        if not r.converged:
            raise RuntimeError(f"H = {H}: {r.message}")
        x = r.x
        out[H] = {"n_solutions": 1, "observables": [hb_observables(hb, r.x, Omega)], "newton_iterations": r.nit,
                  "zeros": zero_count(hb, r.x)}
    return out


def hb_series(cfg, model, Omega):
    """HB at every H: observables, solution counts and the H = 41 start."""
    out = {}
    x_last = None
    for H in H_TABLE:
        b = hbcont.solve(cfg, Omega, harmonics=H, stability=False)
        out[H] = {"n_solutions": len(b), "all_amplitudes": [float(a) for a in b.amplitude],
                  "coefficients": [np.asarray(c, dtype=float) for c in b.coefficients],
                  "observables": [{k: float(b.arrays[k][i]) for k in QUANTITIES + ("balance",)}
                                  for i in range(len(b))]}
        if len(b) == 1:
            x_last = out[H]["coefficients"][0]
    if x_last is None:
        raise RuntimeError("no unique solution")
    # quadrature check: the H = 9 solution with 256 instead of 32 nodes per interval
    hb256 = ShipHarmonicBalance(model, H_TABLE[-1], options=HBOptions(nodes=256))
    quad_check = float(np.max(np.abs(hb256.residual(x_last, Omega))))
    for H in H_EXTRA + (H_START,):
        hb, r = hb_newton(model, H, Omega, x_last)
        if not r.converged:
            raise RuntimeError(f"H = {H}: {r.message}")
        x_last = r.x
        out[H] = {"n_solutions": 1, "coefficients": [r.x], "observables": [hb_observables(hb, r.x, Omega)],
                  "newton_iterations": r.nit, "zeros": zero_count(hb, r.x)}
    # the default 32 nodes at H = 41: distance of that solution from the 128-node one
    _, r32 = hb_newton(model, H_START, Omega, x_last, nodes=32)
    quad41 = float(np.max(np.abs(r32.x - x_last)) / np.max(np.abs(x_last))) if r32.converged else float("nan")
    return out, hb, x_last, {"H9_256_nodes_residual": quad_check, "H41_32_vs_128_nodes": quad41}


def zero_count(hb, x):
    """Zero crossings of Delta per period found by the spring's quadrature (None if it does not look)."""
    return len(hb.spring.zeros(x)) if hasattr(hb.spring, "zeros") else None


# ------------------------------------------------------------------ time domain
def td_quantities(model, res) -> dict:
    """Reference quantities from a steady state (library observables + the damper's power)."""
    o = dict(res.observables)
    S = res.states
    dd = S[1]
    P_a_damper = float(np.mean(2.0 * model.eta * np.abs(dd) ** (model.p + 1.0)))
    z = ShipODE(model).equipment_displacement(S)
    Z = fourier_coefficients(z, 1)
    return {
        "amplitude": o["amplitude"], "peak": o["peak"], "E_k": o["E_k"], "P_in": o["P_in"],
        "P_a": P_a_damper, "P_fluid": o["P_fluid"],
        "P_a_library": o["P_a"], "balance_library": o["balance"],
        "balance": (o["P_in"] - P_a_damper - o["P_fluid"]) / abs(o["P_in"]),
        "E_k_from_z": float(0.5 * res.omega ** 2 * (Z[1] ** 2 + Z[2] ** 2)),
    }


def td_tolerance(p, q) -> float:
    if p < 1.0:
        return 1e-6        # the period-end state scatters near 1e-7 (infinite slope of the damper)
    if q < 1.0:
        return 1e-8        # the same for the spring, near 1e-9
    return 1e-10


def time_domain(model, Omega, hb, x, amp, p, q) -> dict:
    samples = SAMPLES.get((p, q, Omega), 2 ** 14)
    s0 = state_from_hb(hb, x, Omega)
    atol = 1e-13 * min(1.0, amp)
    scale_floor = 1e-3     # the default; a smaller floor makes tiny components (heave) scatter above tol
    tol = td_tolerance(p, q)
    opt1 = SteadyStateOptions(rtol=1e-11, atol=atol, tol=tol, samples=samples, scale_floor=scale_floor,
                              max_periods=3000)
    t0 = time.perf_counter()
    r1 = steady_state(model, Omega, harmonics=H_TABLE[-1], initial_state=s0, options=opt1)
    t1 = time.perf_counter() - t0
    opt2 = SteadyStateOptions(rtol=1e-12, atol=atol / 10, tol=tol / 10, samples=2 * samples, scale_floor=scale_floor,
                              max_periods=60)
    r2 = steady_state(model, Omega, harmonics=H_TABLE[-1], initial_state=r1.state, options=opt2)
    t2 = time.perf_counter() - t0 - t1
    runs = []
    for r, opt, t in ((r1, opt1, t1), (r2, opt2, t2)):
        if r.status.value == "integration-failed":
            raise RuntimeError(r.message)
        runs.append({"status": r.status.value, "message": r.message, "periods": r.periods,
                     "last_change": r.change, "contraction": r.contraction, "nfev": r.nfev, "seconds": t,
                     "options": {"rtol": opt.rtol, "atol": opt.atol, "tol": opt.tol, "samples": opt.samples,
                                 "scale_floor": opt.scale_floor, "max_periods": opt.max_periods},
                     "quantities": td_quantities(model, r)})
    return {"run1": runs[0], "run2": runs[1]}


def cache_key(p, q, Omega) -> dict:
    key = {"p": p, "q": q, "omega": Omega, "start_H": H_START, "start_nodes": NODES_HIGH,
           "tol": td_tolerance(p, q), "version": 1}
    if (p, q, Omega) in SAMPLES:
        key["samples"] = SAMPLES[(p, q, Omega)]
    return key


def reference(model, Omega, hb, x, amp, p, q, fresh: bool) -> dict:
    CACHE.mkdir(parents=True, exist_ok=True)
    path = CACHE / f"td_p{p:g}_q{q:g}_W{Omega:g}.json"
    key = cache_key(p, q, Omega)
    if path.exists() and not fresh:
        data = json.loads(path.read_text())
        if data.get("key") == key:
            data["cached"] = True
            return data
    data = {"key": key, **time_domain(model, Omega, hb, x, amp, p, q)}
    path.write_text(json.dumps(data, indent=1))
    data["cached"] = False
    return data


# ------------------------------------------------------------------ analysis
def rel(a, b) -> float:
    return abs(a - b) / abs(b)


def fit(H, e) -> dict:
    """Least squares of log e against H (exponential) and against log H (algebraic)."""
    H = np.asarray(H, dtype=float)
    y = np.log(np.asarray(e, dtype=float))
    out = {"H": H.astype(int).tolist(), "n": int(H.size)}
    if H.size < 3:
        return out
    A = np.vstack([np.ones_like(H), H]).T
    c_exp, *_ = np.linalg.lstsq(A, y, rcond=None)
    B = np.vstack([np.ones_like(H), np.log(H)]).T
    c_alg, *_ = np.linalg.lstsq(B, y, rcond=None)
    rms = lambda M, c: float(np.sqrt(np.mean((M @ c - y) ** 2)) / np.log(10.0))  # noqa: E731
    out.update(exp_rate=float(-c_exp[1]), exp_rms_log10=rms(A, c_exp), exp_coef=c_exp.tolist(),
               alg_order=float(-c_alg[1]), alg_rms_log10=rms(B, c_alg), alg_coef=c_alg.tolist())
    out["better"] = "exponential" if out["exp_rms_log10"] < out["alg_rms_log10"] else "algebraic"
    # local slopes between the last two points: constant for algebraic, growing for exponential
    out["local_order"] = float(-(y[-1] - y[-2]) / np.log(H[-1] / H[-2]))
    out["local_rate"] = float(-(y[-1] - y[-2]) / (H[-1] - H[-2]))
    return out


def h_needed(H, e, target):
    """Smallest H with error <= target at it and at every larger H computed (None if never)."""
    for i, h in enumerate(H):
        if all(v <= target for v in e[i:]):
            return int(h)
    return None


def analyse_point(hbs, ref) -> dict:
    q2 = ref["run2"]["quantities"]
    q1 = ref["run1"]["quantities"]
    floor = {k: max(FLOOR_FACTOR * rel(q1[k], q2[k]), FLOOR_MIN) for k in QUANTITIES}
    Hs = sorted(hbs)
    Hs = [h for h in Hs if h != H_START]
    errors = {}
    for k in QUANTITIES:
        ek = []
        for H in Hs:
            obs = hbs[H]["observables"]
            # the solution on the reference's branch (unique at every point used)
            i = int(np.argmin([abs(o["amplitude"] - q2["amplitude"]) for o in obs]))
            ek.append(rel(obs[i][k], q2[k]))
        errors[k] = ek
    fits, fits9, need = {}, {}, {}
    for k in QUANTITIES:
        e = np.array(errors[k])
        # resolved (above the floor), asymptotic (H >= 3), and not an accidental cancellation (an
        # error below the error at some larger H: the signed error crosses zero nearby)
        # where the high-H check ran, H <= 41 are not on the reference's orbit: fit H >= 61 only
        hmin = H_CHECK[0] if max(Hs) > H_START else FIT_HMIN
        ok = [(h, v) for i, (h, v) in enumerate(zip(Hs, e))
              if h >= hmin and v > floor[k] and v >= np.max(np.append(e[i + 1:][e[i + 1:] > floor[k]], 0.0))]
        fits[k] = fit([h for h, _ in ok], [v for _, v in ok])
        ok9 = [(h, v) for h, v in ok if h <= H_TABLE[-1]]
        fits9[k] = fit([h for h, _ in ok9], [v for _, v in ok9])
        need[k] = {f"{t:g}": h_needed(Hs, list(e), t) for t in TARGETS}
    start = hbs[H_START]["observables"][0]
    return {"H": Hs, "errors": errors, "floor": floor, "fits": fits, "fits_H_le_9": fits9, "H_needed": need,
            "reference_vs_run1": {k: rel(q1[k], q2[k]) for k in QUANTITIES},
            "reference_vs_HB41": {k: rel(start[k], q2[k]) for k in QUANTITIES},
            "n_solutions": {str(h): hbs[h]["n_solutions"] for h in H_TABLE}}


# ------------------------------------------------------------------ output
def fmt(v, floor=None) -> str:
    if v is None:
        return "-"
    if floor is not None and v <= floor:
        return f"({v:.0e})"
    return f"{v:.1e}"


def tables(summary) -> str:
    lines = ["## Worst of the five quantities (relative error; parentheses: all five at or below their floors)", "",
             "| case | Omega | label | " + " | ".join(f"H={h}" for h in H_TABLE) + " | H=15 | H=31 | worst at H=9 |",
             "|---|---|---|" + "---|" * (len(H_TABLE) + 3)]
    for c in summary["cases"]:
        for pt in c["points"]:
            a = pt["analysis"]
            cells = []
            for h in H_TABLE + (15, 31):
                i = a["H"].index(h)
                res = [(a["errors"][k][i], k) for k in QUANTITIES if a["errors"][k][i] > a["floor"][k]]
                cells.append(f"{max(res)[0]:.1e}" if res else f"({max(a['errors'][k][i] for k in QUANTITIES):.0e})")
            i9 = a["H"].index(H_TABLE[-1])
            worst9 = max(QUANTITIES, key=lambda k: a["errors"][k][i9])
            lines.append(f"| {c['name']} | {pt['omega']:g} | {pt['label']} | " + " | ".join(cells) + f" | {worst9} |")
    lines += ["", "## Errors (relative, vs the time-domain reference; parentheses: at or below the reference floor)",
              "",
              "| case | Omega | quantity | " + " | ".join(f"H={h}" for h in H_TABLE)
              + " | H=15 | H=31 | floor |",
              "|---|---|---|" + "---|" * (len(H_TABLE) + 3)]
    for c in summary["cases"]:
        for pt in c["points"]:
            a = pt["analysis"]
            for k in QUANTITIES:
                e = dict(zip(a["H"], a["errors"][k]))
                f = a["floor"][k]
                cells = [fmt(e[h], f) for h in H_TABLE + (15, 31)]
                lines.append(f"| {c['name']} | {pt['omega']:g} | {k} | " + " | ".join(cells) + f" | {f:.0e} |")
    checks = [(c, pt) for c in summary["cases"] for pt in c["points"] if max(pt["analysis"]["H"]) > H_START]
    if checks:
        lines += ["", "## High-H check (where the H = 41 solution and the reference differ by more than "
                  f"{CHECK_GAP:g})", "", "| case | Omega | quantity | " +
                  " | ".join(f"H={h}" for h in (21, 31) + H_CHECK) + " |",
                  "|---|---|---|" + "---|" * (2 + len(H_CHECK))]
        for c, pt in checks:
            a = pt["analysis"]
            for k in QUANTITIES:
                e = dict(zip(a["H"], a["errors"][k]))
                lines.append(f"| {c['name']} | {pt['omega']:g} | {k} | " +
                             " | ".join(fmt(e[h], a["floor"][k]) for h in (21, 31) + H_CHECK) + " |")
    lines += ["", "## Fits (H >= 3, errors above the floor, no accidental cancellations; all H computed)", "",
              "| case | Omega | quantity | points | exp rate r (e ~ exp(-rH)) | rms | alg order s (e ~ H^-s) | rms | "
              "better | s (H <= 9) | r (H <= 9) | local s (last two H) |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for c in summary["cases"]:
        for pt in c["points"]:
            a = pt["analysis"]
            for k in QUANTITIES:
                f = a["fits"][k]
                f9 = a["fits_H_le_9"][k]
                if f["n"] < 3:
                    lines.append(f"| {c['name']} | {pt['omega']:g} | {k} | {f['n']} | - | - | - | - | - | - | - | - |")
                    continue
                s9 = f"{f9['alg_order']:.2f}" if f9["n"] >= 3 else "-"
                r9 = f"{f9['exp_rate']:.2f}" if f9["n"] >= 3 else "-"
                lines.append(f"| {c['name']} | {pt['omega']:g} | {k} | {f['n']} ({min(f['H'])}-{max(f['H'])}) | "
                             f"{f['exp_rate']:.3f} | {f['exp_rms_log10']:.2f} | {f['alg_order']:.2f} | "
                             f"{f['alg_rms_log10']:.2f} | {f['better']} | {s9} | {r9} | {f['local_order']:.1f} |")
    lines += ["", "## Algebraic order s (e ~ H^-s) / exponential rate r (e ~ exp(-r H)); the better fit in bold", "",
              "| case | Omega | " + " | ".join(QUANTITIES) + " |", "|---|---|" + "---|" * len(QUANTITIES)]
    for c in summary["cases"]:
        for pt in c["points"]:
            cells = []
            for k in QUANTITIES:
                f = pt["analysis"]["fits"][k]
                if f["n"] < 3:
                    cells.append("-")
                    continue
                sa, re_ = f"{f['alg_order']:.1f}", f"{f['exp_rate']:.2f}"
                cells.append(f"**{sa}** / {re_}" if f["better"] == "algebraic" else f"{sa} / **{re_}**")
            lines.append(f"| {c['name']} | {pt['omega']:g} | " + " | ".join(cells) + " |")
    lines += ["", "## H needed (smallest H with the error at or below the target there and at every larger H)", "",
              "| case | Omega | " + " | ".join(f"{k} 1%/0.1%/0.01%" for k in QUANTITIES) + " |",
              "|---|---|" + "---|" * len(QUANTITIES)]
    for c in summary["cases"]:
        for pt in c["points"]:
            n = pt["analysis"]["H_needed"]
            top = f">{max(pt['analysis']['H'])}"
            cells = ["/".join(str(n[k][f"{t:g}"]) if n[k][f"{t:g}"] is not None else top for t in TARGETS)
                     for k in QUANTITIES]
            lines.append(f"| {c['name']} | {pt['omega']:g} | " + " | ".join(cells) + " |")
    lines += ["", "## Worst case over the points and the five quantities", "",
              "| case | 1 % | 0.1 % | 0.01 % |", "|---|---|---|---|"]
    for c in summary["cases"]:
        w = c["H_needed_worst"]
        lines.append(f"| {c['name']} | " + " | ".join(str(w[f'{t:g}']) for t in TARGETS) + " |")
    lines += ["", "## References", "",
              "| case | Omega | label | n sol. (H=1..9) | run 1: status, periods, last change, s | "
              "run 2: status, periods, last change | run1 vs run2, max | ref vs HB41, max | balance | "
              "balance (library P_a) | P_a: library vs damper | E_k: from f vs from z | H=41: 32 vs 128 nodes |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for c in summary["cases"]:
        for pt in c["points"]:
            r1, r2 = pt["reference"]["run1"], pt["reference"]["run2"]
            a = pt["analysis"]
            q2 = r2["quantities"]
            ns = ",".join(str(v) for v in a["n_solutions"].values())
            lines.append(
                f"| {c['name']} | {pt['omega']:g} | {pt['label']} | {ns} | {r1['status']}, {r1['periods']}, "
                f"{r1['last_change']:.0e}, {r1['seconds']:.1f} | {r2['status']}, {r2['periods']}, "
                f"{r2['last_change']:.0e} | {max(a['reference_vs_run1'].values()):.0e} | "
                f"{max(a['reference_vs_HB41'].values()):.0e} | {q2['balance']:.0e} | {q2['balance_library']:.0e} | "
                f"{rel(q2['P_a_library'], q2['P_a']):.0e} | {rel(q2['E_k'], q2['E_k_from_z']):.0e} | "
                f"{pt['quadrature_checks']['H41_32_vs_128_nodes']:.0e} |")
    return "\n".join(lines) + "\n"


def figures(summary):
    plt.rcParams.update({"font.size": 8, "savefig.dpi": 160})
    cases = summary["cases"]
    fig, axes = plt.subplots(len(cases), len(QUANTITIES), figsize=(12, 2.1 * len(cases)), sharex=True)
    for i, c in enumerate(cases):
        for j, k in enumerate(QUANTITIES):
            ax = axes[i, j]
            for pt in c["points"]:
                a = pt["analysis"]
                H = np.array(a["H"])
                e = np.maximum(np.array(a["errors"][k]), 1e-16)
                f = a["floor"][k]
                good = e > f
                line, = ax.loglog(H[good], e[good], "o-", ms=3, label=f"$\\Omega$={pt['omega']:g}")
                ax.loglog(H[~good], e[~good], "o", ms=3, mfc="none", color=line.get_color())
                ax.axhline(f, color=line.get_color(), lw=0.6, ls=":")
            ax.axvspan(H_TABLE[-1] + 0.5, 200, color="0.93", lw=0)
            ax.set_xlim(0.8, 200)
            ax.set_ylim(1e-13, 1)
            if i == 0:
                ax.set_title(LABELS[k])
            if j == 0:
                ax.set_ylabel(f"{c['name']}\nrelative error")
                ax.legend(fontsize=6, loc="lower left")
            if i == len(cases) - 1:
                ax.set_xlabel("H")
            ax.set_xticks([1, 3, 9, 31, 161])
            ax.set_xticklabels(["1", "3", "9", "31", "161"])
            ax.grid(True, which="major", lw=0.3)
    fig.suptitle("Harmonic-balance error vs H against the time-domain steady state (open: at or below the "
                 "reference floor, dotted; shaded: H > 9, beyond the study's table)", fontsize=9)
    fig.tight_layout()
    fig.savefig(FIGURES / "accuracy_errors.png")
    plt.close(fig)

    # the worst of the five quantities at one resonant point per case, on semilog and log-log axes:
    # exponential convergence is straight on the left, algebraic on the right
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for c in cases:
        pt = next(p_ for p_ in c["points"] if p_["omega"] == RATE_POINT.get((c["p"], c["q"]), 1.229))
        a = pt["analysis"]
        H = np.array(a["H"])
        e = np.max([np.where(np.array(a["errors"][k]) > a["floor"][k], a["errors"][k], 0.0) for k in QUANTITIES],
                   axis=0)              # the worst resolved error
        good = e > 0
        for ax in axes:
            ax.plot(H[good], e[good], "o-", ms=3, label=f"{c['name']}, $\\Omega$={pt['omega']:g}")
    axes[0].set_yscale("log")
    axes[0].set_title("worst of the five quantities vs H (semilog: exponential is straight)", fontsize=9)
    axes[1].set_xscale("log")
    axes[1].set_yscale("log")
    axes[1].set_title("the same, log-log (algebraic is straight)", fontsize=9)
    for ax in axes:
        ax.set_xlabel("H")
        ax.set_ylabel("relative error")
        ax.grid(True, lw=0.3)
        ax.axhline(1e-2, color="0.5", lw=0.6, ls="--")
        ax.axhline(1e-3, color="0.5", lw=0.6, ls="--")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(FIGURES / "accuracy_rates.png")
    plt.close(fig)


def q05_off_resonance():
    """The attempted off-resonance references for p = 1, q = 0.5 (several minutes)."""
    p, q = 1.0, 0.5
    cfg = config(p, q)
    model = hbcont.build_model(cfg)
    rows = []
    for Omega in Q05_OFF:
        hbs, hb, x, _ = hb_series(cfg, model, Omega)   # noqa: F841
        amp = hbs[H_TABLE[-1]]["observables"][0]["amplitude"]
        s0 = state_from_hb(hb, x, Omega)
        opt = SteadyStateOptions(rtol=1e-11, atol=1e-13 * min(1.0, amp), tol=td_tolerance(p, q), max_periods=200)
        t0 = time.perf_counter()
        try:
            r = steady_state(model, Omega, harmonics=H_TABLE[-1], initial_state=s0, options=opt)
            row = {"status": r.status.value, "periods": r.periods, "order": r.order, "message": r.message,
                   "first_changes": r.changes[:6].tolist(), "last_change": r.change}
        except Exception as exc:   # noqa: BLE001  (a library failure is the finding)
            row = {"status": "exception", "message": f"{type(exc).__name__}: {exc}"}
        row.update(omega=Omega, amplitude_H9=amp, seconds=time.perf_counter() - t0,
                   n_solutions=[hbs[h]["n_solutions"] for h in H_TABLE])
        print(json.dumps(row), flush=True)
        rows.append(row)
    CACHE.mkdir(parents=True, exist_ok=True)
    (CACHE / "q05_off_resonance.json").write_text(json.dumps(rows, indent=1))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fresh", action="store_true", help="recompute the cached time-domain references")
    ap.add_argument("--q05-off", action="store_true",
                    help="only repeat the failed off-resonance references of p = 1, q = 0.5 (several minutes)")
    args = ap.parse_args()
    if args.q05_off:
        q05_off_resonance()
        return
    t_start = time.perf_counter()
    cases = []
    for (p, q), pts in POINTS.items():
        cfg = config(p, q)
        model = hbcont.build_model(cfg)
        case = {"name": case_name(p, q), "p": p, "q": q, "control": (p, q) == CONTROL, "points": []}
        for Omega, label in pts:
            t0 = time.perf_counter()
            hbs, hb_start, x_start, quad = hb_series(cfg, model, Omega)
            t_hb = time.perf_counter() - t0
            counts = [hbs[h]["n_solutions"] for h in H_TABLE]
            if any(n != 1 for n in counts):
                raise RuntimeError(f"{case['name']} Omega = {Omega}: solution counts {counts}, not unique")
            amp = hbs[H_TABLE[-1]]["observables"][0]["amplitude"]
            ref = reference(model, Omega, hb_start, x_start, amp, p, q, args.fresh)
            t_td = time.perf_counter() - t0 - t_hb
            gap = max(rel(hbs[H_START]["observables"][0][k], ref["run2"]["quantities"][k]) for k in QUANTITIES)
            if gap > CHECK_GAP:      # the H = 41 solution is not the reference's orbit: go higher
                hbs.update(hb_check(model, Omega, x_start))
            t_hb += time.perf_counter() - t0 - t_hb - t_td
            a = analyse_point(hbs, ref)
            case["points"].append({"omega": Omega, "label": label, "quadrature_checks": quad,
                                   "reference": ref, "analysis": a,
                                   "hb": {str(h): hbs[h]["observables"][0] for h in sorted(hbs)},
                                   "newton_iterations": {str(h): hbs[h].get("newton_iterations")
                                                         for h in sorted(hbs) if h > H_TABLE[-1]},
                                   "zero_crossings": {str(h): hbs[h].get("zeros") for h in sorted(hbs)
                                                      if h > H_TABLE[-1]},
                                   "seconds": {"hb": t_hb, "td": t_td}})
            worst = max(max(v) for v in a["errors"].values())
            print(f"{case['name']:>12} Omega={Omega:<6g} HB {t_hb:5.1f}s  TD {t_td:6.1f}s"
                  f"{' (cached)' if ref['cached'] else ''}  run1 {ref['run1']['status']} "
                  f"{ref['run1']['periods']}  H=1 worst {worst:.1e}", flush=True)
        worst = {}
        for t in TARGETS:
            hs = [pt["analysis"]["H_needed"][k][f"{t:g}"] for pt in case["points"] for k in QUANTITIES]
            tops = [max(pt["analysis"]["H"]) for pt in case["points"] for k in QUANTITIES
                    if pt["analysis"]["H_needed"][k][f"{t:g}"] is None]
            worst[f"{t:g}"] = f">{min(tops)}" if tops else max(hs)
        case["H_needed_worst"] = worst
        cases.append(case)
    summary = {"config": str(CONFIG.relative_to(ROOT)), "H_table": list(H_TABLE), "H_extra": list(H_EXTRA),
               "H_start": H_START, "quantities": list(QUANTITIES), "targets": list(TARGETS),
               "floor_factor": FLOOR_FACTOR, "floor_min": FLOOR_MIN, "fit_H_min": FIT_HMIN, "cases": cases}
    summary["seconds"] = time.perf_counter() - t_start
    SUMMARY.write_text(json.dumps(summary, indent=1, default=float))
    CACHE.mkdir(parents=True, exist_ok=True)
    (CACHE / "tables.md").write_text(tables(summary))
    figures(summary)
    print(f"wrote {SUMMARY.relative_to(ROOT)}, {(CACHE / 'tables.md').relative_to(ROOT)}, "
          f"docs/figures/accuracy_errors.png, docs/figures/accuracy_rates.png in {summary['seconds']:.0f} s")


if __name__ == "__main__":
    main()
