"""The tutorial's figures and numbers (docs/tutorial.md): the paper's ship and an own two-DOF system,
traced, plotted and compared with the naive sweeps.

Run from the repository root::

    python3 studies/tutorial/run.py                  # writes docs/figures/tutorial_*.png and summary.json
    python3 studies/tutorial/run.py --out /tmp/tut   # somewhere else (the test suite does this)

About 30 s on an idle 2-core machine.  Every number the tutorial quotes is in ``summary.json``.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import hbcont  # noqa: E402
from hbcont.plotting import plot_comparison, plot_overview  # noqa: E402

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
PAPER = REPO / "studies" / "paper" / "paper.toml"
OWN = HERE / "my_two_dof.toml"
#: the ship's first jump region, where the tutorial compares continuation and sweeps
SHIP_WINDOW = (0.35, 0.75)
DPI = 110


def _counts(b) -> dict:
    return {"points": len(b), "folds": len(b.folds), "jumps": len(b.jumps), "termination": b.termination.value,
            "fold_omegas": [round(float(w), 6) for w in b.folds.omega],
            "bifurcations": sorted({str(k) for k in b.bifurcations.kind}) if len(b.bifurcations) else []}


def _save(fig, path: Path):
    fig.savefig(path, dpi=DPI)
    matplotlib.pyplot.close(fig)
    return path.name


def ship(out: Path) -> dict:
    """Step 2 and 3: the paper's ship traced over the whole window, then compared on its first jump."""
    branch = hbcont.trace(PAPER)
    figs = [_save(plot_overview([branch], title="The paper's ship: hbcont trace studies/paper/paper.toml")[0],
                  out / "tutorial_ship_overview.png")]
    cmp = hbcont.compare(PAPER, omega_min=SHIP_WINDOW[0], omega_max=SHIP_WINDOW[1])
    figs.append(_save(plot_comparison(cmp, title="The ship's first jump: continuation and both sweeps")[0],
                      out / "tutorial_ship_compare.png"))
    jumps = [{"sweep": k, "omega_before": round(float(r["omega_before"]), 4),
              "omega_after": round(float(r["omega_after"]), 4), "nearest_fold": float(f"{float(r['nearest_fold']):.8g}"),
              "within_step": bool(r["within_step"])} for k in ("sweep-up", "sweep-down") for r in cmp[k].jumps.rows()]
    return {"trace": _counts(branch), "compare": {k: _counts(b) for k, b in cmp.items()}, "jumps": jumps,
            "figures": figs}


def own_system(out: Path) -> dict:
    """Step 4: an own two-DOF system from a config file, traced and compared."""
    cmp = hbcont.compare(OWN)
    branch = cmp["continuation"]
    figs = [_save(plot_overview([branch], title="An own two-DOF system: studies/tutorial/my_two_dof.toml")[0],
                  out / "tutorial_two_dof_overview.png"),
            _save(plot_comparison(cmp, zoom=True, title="The two-DOF system: continuation and both sweeps")[0],
                  out / "tutorial_two_dof_compare.png")]
    return {"compare": {k: _counts(b) for k, b in cmp.items()}, "figures": figs}


def main(argv=None) -> dict:
    """Write the figures into ``--out`` and the numbers into ``--summary``; return the summary."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    default_out = str(REPO / "docs" / "figures")
    ap.add_argument("--out", default=default_out, help="folder of the figures")
    ap.add_argument("--summary", default=None, help="summary JSON (default: summary.json beside this script, "
                                                    "or in --out when --out is given)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    summary = {"ship": ship(out), "two_dof": own_system(out)}
    summary["seconds"] = round(time.perf_counter() - t0, 1)
    target = Path(args.summary) if args.summary else (HERE / "summary.json" if args.out == default_out
                                                        else out / "summary.json")
    target.write_text(json.dumps(summary, indent=1) + "\n")
    print(f"tutorial: {len(summary['ship']['figures']) + len(summary['two_dof']['figures'])} figures in {out}, "
          f"summary {target} ({summary['seconds']} s)")
    return summary


if __name__ == "__main__":
    main()
