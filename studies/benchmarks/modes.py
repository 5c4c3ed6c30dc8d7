"""Cost of the ship harmonic balance versus the number of hull modes.

Run from the repository root:

    python3 studies/benchmarks/modes.py

The multi-harmonic residual of the ship (:class:`hbcont.hb.ship_residual.ShipHarmonicBalance`)
is condensed onto the isolator: its unknowns are the 2H+1 coefficients of Delta whatever the
number of hull modes, and the modes enter only through the receptance sums
G(k Omega) = sum_n gamma_n W_n(x_c)^2 H_n(k Omega) (O(n_modes H) per frequency, cached per Omega).
This script measures that claim on the paper's ship (studies/paper/paper.toml) with 3, 30 and 300
elastic modes at H = 7 and Omega = 0.9:

* ``residual_s`` / ``linearize_s``: one call at a fixed Omega (the receptance sums cached), median
  over many repetitions (time.perf_counter);
* ``residual_new_omega_s`` / ``linearize_new_omega_s``: the same with Omega alternating between
  two values, so every call recomputes the receptance sums (the situation in a continuation step);
* ``newton_s``: one full Newton solve at H = 7 from the first-harmonic solution lifted to H = 7
  (a fresh residual object, so the receptance sums are computed once inside), median of a few
  repetitions, with ``newton_iterations``;
* ``receptance_sum_s``: the receptance sum G(k Omega), k = 0..H, alone (``model.receptance`` and one
  matrix-vector product), the part that must carry all of the growth with the modes;
* ``build_model_s``: building the modal model (beam modes, wave integrals) once, for scale.

The mode counts are timed interleaved, call by call, so that a varying load on a shared machine
affects all of them alike.

Prints one JSON object; the ratios are 30/3 and 300/3.  Takes a few seconds.  Only library calls
and timing live here; nothing in the library is changed.
"""
from __future__ import annotations

import json
import platform
import statistics
import time
from pathlib import Path

import numpy as np

import hbcont
from hbcont.hb.ship_residual import ShipHarmonicBalance
from hbcont.options import NewtonOptions
from hbcont.solvers.newton import newton

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / "studies" / "paper" / "paper.toml"
MODES = (3, 30, 300)
H = 7
OMEGA = 0.9
D_OMEGA = 1e-9          # the second frequency of the "new Omega" timings
REPEAT_CALL = 500       # repetitions of one residual / linearize call
REPEAT_NEWTON = 25      # repetitions of one Newton solve


def lifted_start(model, Omega: float) -> tuple[np.ndarray, int]:
    """The H = 1 harmonic-balance solution (Newton from the linear start) padded to H harmonics."""
    hb1 = ShipHarmonicBalance(model, 1)
    r = newton(lambda z: hb1.linearize(z, Omega, False)[:2], hb1.initial_guess(Omega),
               residual=lambda z: hb1.residual(z, Omega))
    if not r.converged:
        raise RuntimeError(f"H = 1 Newton did not converge: {r.message}")
    x0 = np.zeros(2 * H + 1)
    x0[:3] = r.x
    return x0, r.nit


def solve_h(model, Omega: float, x0: np.ndarray, options: NewtonOptions):
    hb = ShipHarmonicBalance(model, H)          # fresh: the receptance sums are computed inside
    return newton(lambda z: hb.linearize(z, Omega, False)[:2], x0, options,
                  residual=lambda z: hb.residual(z, Omega))


def setup(n_elastic: int) -> dict:
    """Model, solution and the timed calls for one mode count."""
    cfg = hbcont.load_config(CONFIG).set_value("ship.elastic_modes", n_elastic)
    t0 = time.perf_counter()
    model = hbcont.build_model(cfg)
    build = time.perf_counter() - t0
    x0, nit1 = lifted_start(model, OMEGA)
    opts = NewtonOptions()
    sol = solve_h(model, OMEGA, x0, opts)
    if not sol.converged:
        raise RuntimeError(f"H = {H} Newton did not converge with {n_elastic} elastic modes: {sol.message}")
    hb = ShipHarmonicBalance(model, H)
    x = sol.x
    flip = {"i": 0}
    omegas = (OMEGA, OMEGA + D_OMEGA)
    gW2 = model.gamma * model.Wc ** 2
    w = np.arange(H + 1) * OMEGA

    def new_omega(call):
        def f():
            flip["i"] ^= 1
            return call(x, omegas[flip["i"]])
        return f

    calls = {
        "residual_s": lambda: hb.residual(x, OMEGA),
        "linearize_s": lambda: hb.linearize(x, OMEGA, False),
        "residual_new_omega_s": new_omega(hb.residual),
        "linearize_new_omega_s": new_omega(lambda z, om: hb.linearize(z, om, True)),
        "receptance_sum_s": lambda: model.receptance(w) @ gW2,
    }
    info = {"elastic_modes": n_elastic, "hull_modes": int(model.n_modes), "unknowns": int(hb.n_unknowns),
            "build_model_s": build, "newton_iterations": int(sol.nit), "h1_newton_iterations": int(nit1),
            "amplitude": float(np.hypot(x[1], x[2])), "residual_norm": float(sol.residual_norm)}
    return {"info": info, "calls": calls, "newton": lambda: solve_h(model, OMEGA, x0, opts)}


def interleaved_medians(setups, name_calls, repeat: int) -> list[dict]:
    """Median time of each call, the mode counts interleaved call by call (fair under a varying load)."""
    times = [{k: [] for k in name_calls(s)} for s in setups]
    for s in setups:                      # warm-up
        for f in name_calls(s).values():
            f()
    for _ in range(repeat):
        for s, t in zip(setups, times):
            for k, f in name_calls(s).items():
                t0 = time.perf_counter()
                f()
                t[k].append(time.perf_counter() - t0)
    return [{k: statistics.median(v) for k, v in t.items()} for t in times]


def main() -> dict:
    t_start = time.perf_counter()
    setups = [setup(n) for n in MODES]
    calls = interleaved_medians(setups, lambda s: s["calls"], REPEAT_CALL)
    solves = interleaved_medians(setups, lambda s: {"newton_s": s["newton"]}, REPEAT_NEWTON)
    rows = [dict(s["info"], **c, **n) for s, c, n in zip(setups, calls, solves)]
    base = rows[0]
    keys = ("residual_s", "linearize_s", "residual_new_omega_s", "linearize_new_omega_s", "newton_s",
            "receptance_sum_s")
    ratios = {f"{r['elastic_modes']}/{base['elastic_modes']}": {k: r[k] / base[k] for k in keys} for r in rows[1:]}
    out = {
        "benchmark": "ship harmonic balance cost vs hull modes",
        "config": str(CONFIG.relative_to(ROOT)),
        "harmonics": H,
        "omega": OMEGA,
        "repeat_call": REPEAT_CALL,
        "repeat_newton": REPEAT_NEWTON,
        "results": rows,
        "ratios": ratios,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "hbcont": hbcont.__version__,
        "wall_s": time.perf_counter() - t_start,
    }
    print(json.dumps(out, indent=2))
    return out


if __name__ == "__main__":
    main()
