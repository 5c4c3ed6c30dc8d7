"""Speed-up of a 16-case study (study16.toml) on 1 and 2 workers: process pool and Dask LocalCluster.

Five ways of running the same 16 cases, one after the other in this run (same load):

* ``serial``: ``hbcont.study(..., workers=1)``, the cases one after the other in this process;
* ``pool-1`` / ``pool-2``: a ``ProcessPoolExecutor`` of 1 / 2 processes (``executor=``);
* ``dask-1`` / ``dask-2``: a ``LocalCluster`` of 1 / 2 single-threaded worker processes
  (``client=``); the cluster's start is timed apart, the study time is from a running cluster.

Every run's cases are compared with the serial run's (the same branches, array for array), and
what travels over the wire is measured as the pickled size of one case's task (its config text
and options) and of its result (the CaseResult with its branch).  The load average
(``os.getloadavg()``) is recorded before and after every run: other processes on the machine
inflate the numbers, and a speed-up measured under load is a lower bound.

    python3 studies/benchmarks/study_speedup.py [--repeats N] [--out FILE]   # about 3 min on an idle 2-core machine

Needs the dask extra (``pip install -e ".[dask]"``).
"""
from __future__ import annotations

import _common  # noqa: F401  (threads first)

import argparse
import concurrent.futures as cf
import json
import os
import pickle
import statistics
import time

import numpy as np

import hbcont
from hbcont.parametric import parse_study
from hbcont.parametric.run import _worker_init, run_case

from _common import REPO, git_state, loadavg

STUDY = REPO / "studies" / "benchmarks" / "study16.toml"


def _same(a, b) -> bool:
    """The two studies hold the same cases with the same branches, array for array."""
    if list(a.cases) != list(b.cases):
        return False
    for n in a.cases:
        ba, bb = a.cases[n].branches[0], b.cases[n].branches[0]
        if a.cases[n].status != b.cases[n].status or len(ba) != len(bb):
            return False
        if not (np.array_equal(ba.omega, bb.omega) and np.array_equal(ba.coefficients, bb.coefficients)):
            return False
    return True


def _timed(run) -> dict:
    before = loadavg()
    t0 = time.perf_counter()
    res = run()
    wall = time.perf_counter() - t0
    return {"wall_s": round(wall, 2), "case_s_sum": round(sum(c.seconds for c in res.cases.values()), 2),
            "done": len(res.done), "load_before": before, "load_after": loadavg()}, res


def _pool(n):
    def run():
        with cf.ProcessPoolExecutor(max_workers=n, initializer=_worker_init) as pool:
            return hbcont.study(STUDY, executor=pool)
    return run


def _dask(n, runs: list, repeats: int, reference) -> dict:
    from dask.distributed import Client, LocalCluster
    import logging

    t0 = time.perf_counter()
    with LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        client.wait_for_workers(n)
        start = time.perf_counter() - t0
        for _ in range(repeats):
            rec, res = _timed(lambda: hbcont.study(STUDY, client=client))
            rec["same_as_serial"] = _same(res, reference)
            runs.append(rec)
    return {"cluster_start_s": round(start, 2)}


def wire_sizes() -> dict:
    """Pickled bytes of one case's task (what the scheduler sends) and of its result (what comes back)."""
    spec = parse_study(STUDY)
    name = next(iter(spec.cases))
    task = (run_case, name, spec.cases[name].text, spec.task, spec.stability, spec.overrides[name])
    res = run_case(*task[1:])
    return {"case": name, "task_bytes": len(pickle.dumps(task)), "config_text_bytes": len(spec.cases[name].text),
            "result_bytes": len(pickle.dumps(res)), "points": len(res.branches[0])}


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=1, help="timed runs of each way (the median is reported)")
    ap.add_argument("--out", default=None, help="JSON output (default: print only)")
    args = ap.parse_args(argv)
    out = {"study": str(STUDY.relative_to(REPO)), "git": git_state(), "cpus": os.cpu_count(),
           "repeats": args.repeats, "wire": wire_sizes(), "runs": {}}
    serial = []
    for _ in range(args.repeats):
        rec, reference = _timed(lambda: hbcont.study(STUDY, workers=1))
        serial.append(rec)
    out["runs"]["serial"] = serial
    for n in (1, 2):
        runs = []
        for _ in range(args.repeats):
            rec, res = _timed(_pool(n))
            rec["same_as_serial"] = _same(res, reference)
            runs.append(rec)
        out["runs"][f"pool-{n}"] = runs
        runs = []
        out[f"dask-{n}"] = _dask(n, runs, args.repeats, reference)
        out["runs"][f"dask-{n}"] = runs
    base = statistics.median(r["wall_s"] for r in serial)
    out["median_wall_s"] = {k: statistics.median(r["wall_s"] for r in v) for k, v in out["runs"].items()}
    out["speedup_vs_serial"] = {k: round(base / v, 2) for k, v in out["median_wall_s"].items()}
    text = json.dumps(out, indent=1)
    if args.out:
        with open(args.out, "w") as fh:
            fh.write(text + "\n")
    print(text)
    return out


if __name__ == "__main__":
    main()
