"""Profile (pyinstrument) the Duffing H = 1 trace and the ship H = 7 trace, both with folds and stability.

pyinstrument is a development tool, not a dependency of hbcont:
``python3 -m pip install pyinstrument``.

    python studies/benchmarks/profile_traces.py [--rev REV | --src DIR] [--label NAME] [--outdir DIR]

``--rev`` profiles the ``src/`` of a git revision (extracted read-only with ``git
archive`` to results/benchmarks/src-<sha>/), ``--src`` any hbcont source tree (put
first on sys.path): that is how the "before" and "after" profiles of
docs/performance.md were taken.  Writes, per trace, the pyinstrument call tree
(``<outdir>/<label>_<case>.txt``) and prints JSON with the wall time of one
unprofiled trace, and the functions with the largest own ("self") time and
the largest inclusive time in the profile.
"""
from __future__ import annotations

import _common  # noqa: F401  (first: sets OPENBLAS_NUM_THREADS=1 before numpy is imported)

import argparse
import sys
import time
from collections import defaultdict
from pathlib import Path


def frame_stats(root):
    """Self time and inclusive time per function (inclusive counted once per stack)."""
    own, incl = defaultdict(float), defaultdict(float)

    def name(f):
        path = (f.file_path_short or f.file_path or "").replace("\\", "/")
        return f"{f.function} ({path}:{f.line_no})"

    def walk(f, on_stack):
        if f.is_synthetic:  # "[self]" pseudo-frames: already in the parent's total_self_time
            return
        key = name(f)
        own[key] += f.total_self_time
        if key not in on_stack:
            incl[key] += f.time
        for ch in f.children:
            walk(ch, on_stack | {key})

    walk(root, frozenset())
    total = root.time
    top_self = sorted(own.items(), key=lambda kv: -kv[1])[:15]
    top_incl = sorted(incl.items(), key=lambda kv: -kv[1])[:25]
    return total, [{"function": k, "self_s": v, "share": v / total} for k, v in top_self], \
        [{"function": k, "inclusive_s": v, "share": v / total} for k, v in top_incl]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--src", help="hbcont source tree to profile (default: the installed one)")
    p.add_argument("--rev", help="profile git revision REV (its src/ extracted with git archive)")
    p.add_argument("--label", default="current")
    p.add_argument("--outdir", default=str(_common.REPO / "results" / "benchmarks" / "profiles"))
    p.add_argument("--duffing-loops", type=int, default=20, help="Duffing traces per profile (they are short)")
    args = p.parse_args(argv)
    if args.rev:
        args.src = str(_common.snapshot(args.rev))
    if args.src:
        sys.path.insert(0, str(Path(args.src).resolve()))
    import hbcont
    from pyinstrument import Profiler

    outdir = Path(args.outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    cases = {
        "duffing_h1": (lambda: hbcont.trace(_common.duffing_config(1), stability=True), args.duffing_loops),
        "ship_h7": (lambda: hbcont.trace(str(_common.REPO / "studies" / "paper" / "paper.toml"), harmonics=7,
                                         stability=True), 1),
    }
    out = {"label": args.label, "hbcont_path": str(Path(hbcont.__file__).parent), "machine": _common.machine(),
           "cases": {}}
    for case, (fn, loops) in cases.items():
        b = fn()  # warm-up, and the branch size
        t0 = time.perf_counter()
        fn()
        wall = time.perf_counter() - t0
        prof = Profiler(interval=0.0005)
        prof.start()
        for _ in range(loops):
            fn()
        prof.stop()
        text = prof.output_text(unicode=False, color=False, show_all=False)
        path = outdir / f"{args.label}_{case}.txt"
        path.write_text(text)
        total, top_self, top_incl = frame_stats(prof.last_session.root_frame())
        out["cases"][case] = {"points": len(b), "linearize_evaluations": b.attrs.get("counters", {}).get("linearize"),
                              "wall_s_one_trace_unprofiled": wall, "profiled_traces": loops,
                              "profiled_s": total, "tree": str(path), "top_self": top_self,
                              "top_inclusive": top_incl}
    _common.emit(out)


if __name__ == "__main__":
    main()
