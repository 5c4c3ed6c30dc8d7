"""Setup and trace time of an FE-sized structure against its DOF count (issue 16, "Bring your own system").

Run from the repository root:

    python3 studies/benchmarks/fe_reduction.py [--sizes 1000 10000 100000] [--repeats 1] [--out FILE]

The structure is a clamped square membrane (``studies/examples/fe_structures.py``: bilinear
elements, sparse M and K, about 10^3, 10^4 and 10^5 DOFs) with a grounded cubic spring at its
centre and a unilateral spring (gap) at (0.3, 0.3), forced at the centre, Rayleigh damping.  It
is given to ``hbcont.MDOFSystem`` as scipy.sparse matrices; ``build_system`` reduces it by
Craig–Bampton onto the two element DOFs with 20 fixed-interface modes and the static load
vector (:mod:`hbcont.models.reduction`), so the harmonic balance has 2 (2H+1) unknowns and the
reduced model 23 DOFs at every size.  Timed separately (median of ``--repeats`` runs):

* ``config_s`` — ``hbcont.MDOFSystem(...)``: the checks of the matrices (symmetry, definiteness);
* ``reduce_s`` — ``hbcont.build_system``: sparse LU of K_ii, the shift-invert Lanczos run for the
  modes, the constraint modes and the projections;
* ``trace_s`` / ``trace_stability_s`` — the continuation over the window on the built system
  (``continuation.pieces.trace_window`` + ``analyses.trace.continuation_branch``, the calls
  ``hbcont.trace`` makes after building the system), without and with stability.

Also recorded: the reduced size, points, folds, and the amplitude at the first fold.  The
curves at the three sizes are not the same: the static flexibility of a membrane under a point
load grows like log(1 / h), so the springs see a softer membrane on a finer mesh (the timings
are the point here; a beam, whose point flexibility converges, has a stiffness matrix with
condition number ~ (elements)^4, too large in double precision at 10^5 DOFs).  Writes JSON to
``studies/benchmarks/fe_reduction.json`` (or ``--out``) and prints it.
"""
from __future__ import annotations

import _common  # noqa: F401  (first: thread settings)

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import hbcont
from hbcont.analyses._common import continuation_options
from hbcont.analyses.trace import continuation_branch
from hbcont.continuation.pieces import trace_window

sys.path.insert(0, str(_common.REPO / "studies" / "examples"))
from fe_structures import membrane, membrane_node  # noqa: E402

OUT = Path(__file__).resolve().parent / "fe_reduction.json"
H = 5
W1 = np.pi * np.sqrt(2.0)          # first natural frequency of the unit membrane (tension = density = 1)
FORCE = 0.02                       # point force at the centre


def system_for(cells: int):
    M, K = membrane(cells)
    n = M.shape[0]
    centre, corner = membrane_node(cells, 0.5, 0.5), membrane_node(cells, 0.3, 0.3)
    f = np.zeros(n)
    f[centre] = FORCE
    elements = [{"law": "cubic", "dof": centre, "coefficient": 20.0},
                {"law": "gap", "dof": corner, "gap": 0.004, "stiffness": 2.0}]
    t0 = time.perf_counter()
    s = hbcont.MDOFSystem(M, None, K, elements, f, rayleigh=(0.0, 2e-3), harmonics=H, omega_min=0.8 * W1,
                          omega_max=1.3 * W1, outputs=[centre, corner], reduction={"method": "craig-bampton"})
    return s, time.perf_counter() - t0


def traced(system, cfg, stability: bool):
    a = cfg.analysis
    opts = continuation_options(None, a)
    t0 = time.perf_counter()
    result = trace_window(system, a["omega_min"], a["omega_max"], opts, None)
    b = continuation_branch(system, cfg, result, name="continuation", direction="up", opts=opts, stability=stability)
    return b, time.perf_counter() - t0


def one_size(n_target: int, repeats: int) -> dict:
    cells = int(round(np.sqrt(n_target))) + 1
    runs = {"config_s": [], "reduce_s": [], "trace_s": [], "trace_stability_s": []}
    for _ in range(repeats):
        s, t_cfg = system_for(cells)
        cfg = s.with_overrides()
        t0 = time.perf_counter()
        system = hbcont.build_system(cfg)
        t_red = time.perf_counter() - t0
        b, t_tr = traced(system, cfg, False)
        bs, t_st = traced(system, cfg, True)
        for k, v in zip(runs, (t_cfg, t_red, t_tr, t_st)):
            runs[k].append(v)
    out = {"dofs": int(s.sections["mdof"]["n"]), "cells": cells, "reduced_dofs": int(system.model.ndof),
           "unknowns": int(system.n_unknowns), "points": len(b), "termination": b.termination.value,
           "folds": [round(float(w), 6) for w in b.folds.omega],
           "amplitude_at_first_fold": round(float(b.folds.amplitude[0]), 6) if len(b.folds) else None,
           "stable_points": int(np.sum(bs.stable)), "bifurcations": len(bs.bifurcations)}
    out.update({k: round(statistics.median(v), 3) for k, v in runs.items()})
    out["loadavg"] = _common.loadavg()
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000, 100000])
    p.add_argument("--repeats", type=int, default=1)
    p.add_argument("--out", type=Path, default=OUT)
    args = p.parse_args(argv)
    results = {"benchmark": "fe_reduction", "git": _common.git_state(), "harmonics": H,
               "reduction": "craig-bampton, 20 fixed-interface modes + static load vector",
               "sizes": [one_size(n, args.repeats) for n in args.sizes]}
    args.out.write_text(json.dumps(results, indent=1) + "\n", encoding="utf-8")
    print(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
