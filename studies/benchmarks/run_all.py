"""Run every benchmark, write studies/benchmarks/results.json and print it.

    python studies/benchmarks/run_all.py [--rev REV | --src DIR] [--quick] [--skip-peers] [--out FILE]

Each script runs in its own subprocess with OPENBLAS_NUM_THREADS=1 (and OMP/MKL = 1)
in its environment, so the variable is in place before numpy is imported there;
the scripts set it themselves as well (``_common.py``), except the colleague's
``modes.py``, which relies on this environment.  ``--src`` runs the suite
against another hbcont source tree (PYTHONPATH); ``--rev REV`` extracts the
``src/`` of a git revision (``git archive``, read-only) and uses that, so the numbers
belong to a commit even while the working tree is being edited.
``--quick`` uses fewer repeats (for checking the scripts, not for numbers).
The whole run takes about 5-10 minutes on the 2-core benchmark machine (the
first run also installs pyHarm into studies/benchmarks/.venv-pyharm, a few minutes).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]

SCRIPTS = {  # name: (file, normal args, --quick args, timeout s)
    "duffing": ("duffing.py", ["--repeats", "7"], ["--repeats", "2"], 600),
    "ship": ("ship.py", ["--repeats", "3", "--c-repeats", "5"], ["--repeats", "1", "--c-repeats", "1"], 1800),
    "peers": ("peers.py", ["--repeats", "5"], ["--repeats", "1"], 2400),
    "modes": ("modes.py", [], [], 600),
}


def loadavg():
    try:
        return [round(v, 2) for v in os.getloadavg()]
    except OSError:
        return []


def run(name, quick, skip_peers_args, env):
    file, args, qargs, timeout = SCRIPTS[name]
    cmd = [sys.executable, str(HERE / file), *(qargs if quick else args), *skip_peers_args.get(name, [])]
    t0 = time.perf_counter()
    entry = {"command": " ".join(["python", f"studies/benchmarks/{file}", *cmd[2:]]), "loadavg_start": loadavg()}
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env, cwd=REPO)
        entry["returncode"] = r.returncode
        try:
            entry["result"] = json.loads(r.stdout)
        except json.JSONDecodeError:
            entry["result"] = None
            entry["stdout_tail"] = r.stdout.strip().splitlines()[-5:]
        if r.returncode != 0 or entry["result"] is None:
            entry["stderr_tail"] = r.stderr.strip().splitlines()[-15:]
    except subprocess.TimeoutExpired:
        entry["returncode"] = None
        entry["error"] = f"timed out after {timeout} s"
    entry["wall_s"] = time.perf_counter() - t0
    entry["loadavg_end"] = loadavg()
    return entry


def summary(scripts: dict) -> dict:
    """The team's targets, met or missed under the measured load."""
    s = {}
    duff = (scripts.get("duffing") or {}).get("result") or {}
    for c in duff.get("cases", []):
        if "target_s" in c:
            s[f"Duffing H={c['H']} full curve, folds + stability < {c['target_s'] * 1e3:.0f} ms"] = {
                "measured_s": c["wall_s_median"], "cpu_s": c.get("cpu_s_median"), "met": c["target_met"],
                "points": c["points"]}
    ship = (scripts.get("ship") or {}).get("result") or {}
    for c in ship.get("b", []):
        if "target_s" in c:
            s[f"ship H={c['H']} stability + folds < {c['target_s']} s"] = {
                "measured_s": c["wall_s_median"], "cpu_s": c.get("cpu_s_median"), "met": c["target_met"],
                "points": c["points"]}
    for c in ship.get("c", []):
        s[f"ship H={c['H']} 300 modes within {c['target_ratio']}x of 3 modes"] = {
            "ratio_without_stability": c["ratio_300_over_3_without_stability"],
            "cpu_ratio_without_stability": c.get("cpu_ratio_300_over_3_without_stability"),
            "per_point_ratio_without_stability": c.get("per_point_ratio_300_over_3_without_stability"),
            "met_without_stability": c["target_met_without_stability"],
            "ratio_with_stability": c["ratio_300_over_3_with_stability"],
            "ratio_with_stability_is": c["ratio_with_stability_is"],
            "met_with_stability": c["target_met_with_stability"]}
    peers = (scripts.get("peers") or {}).get("result") or {}
    for case in peers.get("cases", []):
        rows = case.get("rows", [])
        hb = next((r for r in rows if r.get("tool") == "hbcont"), None)
        for r in rows:
            if r.get("tool") != "hbcont" and "wall_s_median" in r and hb:
                s.setdefault(f"peers H={case['H']}", []).append({
                    "peer": r["label"], "wall_s": r["wall_s_median"], "hbcont_wall_s": hb["wall_s_median"],
                    "ratio_peer_over_hbcont": r["wall_s_median"] / hb["wall_s_median"],
                    "cpu_ratio_peer_over_hbcont": r.get("cpu_ratio_vs_hbcont_folds_no_stability"),
                    "peer_resolved_to_1e-3": r.get("accuracy", {}).get("resolved_to_1e-3")})
    return s


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="fewer repeats (script check, not for numbers)")
    p.add_argument("--skip-peers", action="store_true", help="do not run pyHarm (fsolve still runs)")
    p.add_argument("--only", action="append", choices=sorted(SCRIPTS), help="run only these scripts (repeatable)")
    p.add_argument("--src", help="hbcont source tree to benchmark instead of the installed one (PYTHONPATH)")
    p.add_argument("--rev", help="benchmark git revision REV: its src/ is extracted (git archive) to "
                                 "results/benchmarks/src-<sha>/ and used as --src")
    p.add_argument("--out", default=str(HERE / "results.json"))
    args = p.parse_args(argv)
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    if args.rev:
        sys.path.insert(0, str(HERE))
        from _common import snapshot
        args.src = str(snapshot(args.rev))
    if args.src:
        env["PYTHONPATH"] = str(Path(args.src).resolve()) + os.pathsep + env.get("PYTHONPATH", "")
    extra = {"peers": ["--no-pyharm"]} if args.skip_peers else {}
    t0 = time.perf_counter()
    out = {"generated": datetime.now(timezone.utc).isoformat(timespec="seconds"), "quick": args.quick,
           "src": args.src, "rev": args.rev, "OPENBLAS_NUM_THREADS": "1", "cpus": os.cpu_count(), "loadavg_start": loadavg(),
           "scripts": {}}
    for name in args.only or SCRIPTS:
        print(f"run_all: {name} ...", file=sys.stderr, flush=True)
        out["scripts"][name] = run(name, args.quick, extra, env)
        print(f"run_all: {name} done in {out['scripts'][name]['wall_s']:.0f} s "
              f"(rc {out['scripts'][name].get('returncode')})", file=sys.stderr, flush=True)
    out["loadavg_end"] = loadavg()
    out["total_wall_s"] = time.perf_counter() - t0
    out["targets"] = summary(out["scripts"])
    text = json.dumps(out, indent=1)
    Path(args.out).write_text(text + "\n")
    print(text)
    failed = [n for n, e in out["scripts"].items() if e.get("returncode") != 0]
    if failed:
        print(f"run_all: failed: {', '.join(failed)}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
