"""Shared set-up of the benchmark scripts: threads, timing, machine state, JSON.

Import this module FIRST in every benchmark script: it sets
``OPENBLAS_NUM_THREADS=1`` (and the OpenMP/MKL equivalents) in the process
environment before numpy is imported, because the harmonic-balance matrices
are small (3 x 3 ... 100 x 100) and multithreaded BLAS only adds overhead on
them; the benchmark machine has 2 cores.  The value actually in effect is
recorded in every JSON output.
"""
from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import json  # noqa: E402
import platform  # noqa: E402
import statistics  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from datetime import datetime, timezone  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

DUFFING = {"mass": 1.0, "damping": 0.04, "stiffness": 1.0, "cubic": 1.0, "force": 0.3}


def duffing_config(H: int, omega_min: float = 0.5, omega_max: float = 3.0) -> dict:
    """The benchmark Duffing config of design.md 4.2b (zeta = 0.02, gamma = 1, F = 0.3)."""
    return {"model": "duffing", "duffing": dict(DUFFING),
            "analysis": {"harmonics": int(H), "omega_min": omega_min, "omega_max": omega_max}}


def loadavg() -> list:
    try:
        return [round(v, 2) for v in os.getloadavg()]
    except OSError:
        return []


def git_state() -> dict:
    def run(*args):
        try:
            return subprocess.run(["git", *args], cwd=REPO, capture_output=True, text=True, timeout=20).stdout
        except (OSError, subprocess.SubprocessError):
            return ""

    dirty = [ln[3:] for ln in run("status", "--porcelain", "--", "src").splitlines() if ln.strip()]
    return {"commit": run("rev-parse", "--short", "HEAD").strip(), "src_uncommitted": dirty}


def snapshot(rev: str) -> Path:
    """Extract ``src/`` of git revision ``rev`` to results/benchmarks/src-<sha>/ and return its src path.

    Benchmarking a commit rather than the working tree gives numbers that can be
    attributed (the working tree may be edited while the benchmarks run).  The
    repository itself is only read (``git archive``).
    """
    import io
    import tarfile

    sha = subprocess.run(["git", "rev-parse", "--short", rev], cwd=REPO, capture_output=True, text=True,
                         check=True).stdout.strip()
    dest = REPO / "results" / "benchmarks" / f"src-{sha}"
    if not (dest / "src" / "hbcont" / "__init__.py").exists():
        tar = subprocess.run(["git", "archive", "--format=tar", sha, "src"], cwd=REPO, capture_output=True,
                             check=True).stdout
        dest.mkdir(parents=True, exist_ok=True)
        with tarfile.open(fileobj=io.BytesIO(tar)) as t:
            t.extractall(dest, filter="data")
    return dest / "src"


def source_state(hbcont_path) -> dict:
    """Which hbcont was measured: a snapshot of a commit, or the working tree (with its uncommitted files)."""
    p = Path(hbcont_path) if hbcont_path else None
    if p is not None and p.parent.name == "src" and p.parent.parent.name.startswith("src-"):
        return {"snapshot_of_commit": p.parent.parent.name[4:]}
    return {"working_tree": git_state()}


def machine() -> dict:
    import scipy

    try:
        import hbcont
        hv, hpath = hbcont.__version__, str(Path(hbcont.__file__).parent)
    except ImportError:  # peers-only runs
        hv, hpath = None, None
    return {"python": platform.python_version(), "numpy": np.__version__, "scipy": scipy.__version__,
            "hbcont": hv, "hbcont_path": hpath, "cpus": os.cpu_count(), "platform": platform.platform(),
            "OPENBLAS_NUM_THREADS": os.environ.get("OPENBLAS_NUM_THREADS"), "loadavg": loadavg(),
            "date": datetime.now(timezone.utc).isoformat(timespec="seconds"), "source": source_state(hpath)}


class Times(list):
    """Wall times of the timed runs, with the process CPU times alongside (``.cpu``)."""

    def __init__(self):
        super().__init__()
        self.cpu = []


def timed(fn, repeats: int, warmup: int = 1):
    """Run ``fn`` warmup + repeats times; returns (last result, wall times of the repeats, load averages).

    The returned list of wall times also carries the process CPU times of the same
    runs (``times.cpu``): on a loaded machine CPU time is the steadier number.
    """
    out = None
    for _ in range(warmup):
        out = fn()
    times, loads = Times(), []
    for _ in range(max(1, repeats)):
        c0 = time.process_time()
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
        times.cpu.append(time.process_time() - c0)
        loads.append(loadavg()[:1])
    return out, times, loads


def timing_block(times, points=None, loads=None) -> dict:
    med = statistics.median(times)
    d = {"wall_s_median": med, "wall_s_min": min(times), "wall_s_all": [round(t, 6) for t in times],
         "runs": len(times)}
    if getattr(times, "cpu", None):
        d["cpu_s_median"] = statistics.median(times.cpu)
    if points is not None:
        d["points_per_s"] = points / med if med > 0 else None
    if loads:
        d["loadavg_1min_during"] = [v[0] for v in loads if v]
    return d


def turning_points(omega) -> np.ndarray:
    """Omega at the local extrema of omega along a branch (where a curve folds back)."""
    w = np.asarray(omega, dtype=float)
    d = np.diff(w)
    nz = np.nonzero(d)[0]
    out = []
    for a, b in zip(nz[:-1], nz[1:]):
        if d[a] * d[b] < 0:
            out.append(w[b])
    return np.array(out)


def fold_errors(found, exact) -> list:
    """For each exact fold frequency, |nearest found - exact| (inf when nothing was found)."""
    found = np.asarray(found, dtype=float)
    return [float(np.min(np.abs(found - w))) if found.size else float("inf") for w in exact]


def clean(obj):
    """JSON-safe copy (numpy scalars and arrays to Python, non-finite floats to strings)."""
    if isinstance(obj, dict):
        return {str(k): clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return clean(obj.tolist())
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if np.isfinite(v) else str(v)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def emit(result: dict, path: str | None = None):
    """Print the result as JSON on stdout (and write it to ``path`` if given)."""
    text = json.dumps(clean(result), indent=1)
    if path:
        Path(path).write_text(text + "\n")
    print(text)


def base_parser(description: str, repeats: int):
    import argparse

    p = argparse.ArgumentParser(description=description)
    p.add_argument("--repeats", type=int, default=repeats, help=f"timed runs per case (median reported; default {repeats})")
    p.add_argument("--out", help="also write the JSON to this file")
    return p
