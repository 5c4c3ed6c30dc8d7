"""Issue 15 before/after: the ship at H = 7 with stability, 300 against 3 hull modes, Duffing H = 1 / 5.

    python studies/benchmarks/issue15.py [--before REV] [--repeats N] [--out FILE]

Every case is traced by ``hbcont.trace`` (stability, located folds and bifurcations: the defaults)
in a fresh subprocess per run, for three variants run alternately case by case, so that load
changes hit all alike: ``before`` (the ``src/`` of git revision REV, default 2020d8b, extracted
read-only), ``after`` (this tree, default options) and ``after-condensed`` (this tree,
``StabilityOptions(condensed=True)``: stability through the hull's receptance).  Each run reports
wall and CPU time of the trace (after one warm-up trace of the same case in that process), the
folds, the bifurcation list and the largest multiplier modulus per point; the driver compares each
variant with ``before``: max |Delta Omega| of the folds, max |Delta max|mu|| (when the two branches
have the same points), and whether the bifurcation lists (kind, Omega to 1e-10) are identical.
Prints JSON (the run of the issue-15 note: issue15_ship.json with --repeats 1 and the five ship cases,
issue15_duffing.json with --repeats 5 and the two Duffing cases; issue15_ship2.json the four 3 / 300-mode
cases again after the fix of the condensed route's incomplete points, commit bad0338).
"""
from __future__ import annotations

import _common  # noqa: F401  (first: sets OPENBLAS_NUM_THREADS=1 before numpy is imported)
from _common import REPO, snapshot

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

PAPER = REPO / "studies" / "paper" / "paper.toml"
DUFFING = REPO / "studies" / "examples" / "duffing.toml"
CASES = {  # name: (config, elastic modes or None, harmonics, omega window or None)
    "ship3_h7": (PAPER, 3, 7, (0.05, 3.0)),
    "ship300_h7": (PAPER, 300, 7, (0.05, 3.0)),
    "ship3_h7_0.3-2.5": (PAPER, 3, 7, (0.3, 2.5)),
    "ship300_h7_0.3-2.5": (PAPER, 300, 7, (0.3, 2.5)),
    "rigid_h7": (PAPER, 0, 7, (0.05, 3.0)),
    "duffing_h1": (DUFFING, None, 1, None),
    "duffing_h5": (DUFFING, None, 5, None),
}
SAME_OMEGA = 1e-10


def worker(case: str, condensed: bool, repeats: int) -> dict:
    import numpy as np
    import hbcont
    from hbcont.options import StabilityOptions
    path, modes, H, window = CASES[case]
    cfg = hbcont.load_config(path)
    if modes is not None:
        cfg = cfg.set_value("ship.elastic_modes", modes)
    kw = {"harmonics": H, "raise_on_failure": False}
    if window:
        kw.update(omega_min=window[0], omega_max=window[1])
    if condensed:
        kw["stability_options"] = StabilityOptions(condensed=True)
    b = hbcont.trace(cfg, **kw)
    wall, cpu = [], []
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        b = hbcont.trace(cfg, **kw)
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return {"wall_s": wall, "cpu_s": cpu, "points": len(b), "hbcont": hbcont.__file__,
            "omega": [float(w) for w in b.omega],
            "folds": [float(w) for w in b.folds.omega],
            "bifurcations": [(r["kind"], float(r["omega"])) for r in b.bifurcations.rows()],
            "max_mu": [float(np.max(np.abs(m))) for m in b.multipliers]}


def run(case, src, condensed, repeats):
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1",
               PYTHONPATH=str(src))
    cmd = [sys.executable, __file__, "--worker", case, "--repeats", str(repeats)] + (["--condensed"] if condensed else [])
    r = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=REPO, check=True)
    return json.loads(r.stdout)


def compare(a: dict, b: dict) -> dict:
    import numpy as np
    out = {"points": [a["points"], b["points"]]}
    fa, fb = np.array(a["folds"]), np.array(b["folds"])
    out["folds_max_domega"] = float(np.max(np.abs(fa - fb))) if fa.size == fb.size and fa.size else (
        0.0 if fa.size == fb.size else None)
    if a["points"] == b["points"] and np.allclose(a["omega"], b["omega"], rtol=0, atol=1e-8):
        out["max_mu_max_diff"] = float(np.max(np.abs(np.array(a["max_mu"]) - np.array(b["max_mu"]))))
    else:
        out["max_mu_max_diff"] = None
    ka, kb = a["bifurcations"], b["bifurcations"]
    out["bifurcations_identical"] = len(ka) == len(kb) and all(
        x[0] == y[0] and abs(x[1] - y[1]) <= SAME_OMEGA for x, y in zip(ka, kb))
    if not out["bifurcations_identical"]:
        out["bifurcations"] = [ka, kb]
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--worker")
    p.add_argument("--condensed", action="store_true")
    p.add_argument("--repeats", type=int, default=1)
    p.add_argument("--before", default="2020d8b")
    p.add_argument("--only", action="append", choices=sorted(CASES))
    p.add_argument("--out")
    args = p.parse_args(argv)
    if args.worker:
        print(json.dumps(worker(args.worker, args.condensed, args.repeats)))
        return 0
    variants = {"before": (snapshot(args.before), False), "after": (REPO / "src", False),
                "after-condensed": (REPO / "src", True)}
    out = {"before": args.before, "repeats": args.repeats, "loadavg_start": list(os.getloadavg()), "cases": {}}
    for case in args.only or CASES:
        res = {}
        for name, (src, cond) in variants.items():
            print(f"issue15: {case} {name} ...", file=sys.stderr, flush=True)
            res[name] = run(case, src, cond, args.repeats)
        row = {name: {"wall_s_median": statistics.median(r["wall_s"]), "cpu_s_median": statistics.median(r["cpu_s"]),
                      "points": r["points"]} for name, r in res.items()}
        row["compare"] = {name: compare(res["before"], res[name]) for name in ("after", "after-condensed")}
        out["cases"][case] = row
    out["loadavg_end"] = list(os.getloadavg())
    text = json.dumps(out, indent=1)
    if args.out:
        Path(args.out).write_text(text + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
