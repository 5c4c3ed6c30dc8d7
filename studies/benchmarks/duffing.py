"""Benchmark (a): the forced Duffing oscillator traced through both folds, H = 1 and H = 5.

    x'' + 2 zeta x' + x + gamma x^3 = F cos(w t),  zeta = 0.02, gamma = 1, F = 0.3, w in [0.5, 3]

``hbcont.trace`` with its default options (folds detected and located), with and
without Hill stability.  For each case: points on the branch, residual + Jacobian
evaluations (``counters["linearize"]``; every linearize computes both), continuation
steps, wall time (median of ``--repeats`` runs after one warm-up), points per second,
and the error against an independent reference (``reference.py``, numpy/scipy only):

* H = 1: the closed-form frequency-amplitude equation (exact for H = 1):
  ``max_rel_error_A`` = max |A - A_exact(w)| / A_exact (nearest exact root at the
  point's w; ill-conditioned right at a fold) and ``max_rel_distance`` = max
  first-order distance of (w, A) to the exact curve over A (well-conditioned);
  exact folds and exact peak (largest amplitude) from the closed form.
* H = 5: H = 15 harmonic balance solved independently at 9 branch points plus the
  largest-amplitude point (``max_rel_error_A_vs_H15``: the H = 5 truncation error;
  a point where the H = 15 Newton does not converge - at a fold, whose position
  moves with H - is skipped and counted);
  the H = 5 folds and peak solved independently (Moore-Spence / Lagrange systems
  on the numpy residual) for the fold and peak errors.
* every point: ``max_force_residual_rel`` = |R|_inf / F of the independent force-form
  H-harmonic residual (the solver accuracy of the points themselves).

Prints JSON.  Run:  python studies/benchmarks/duffing.py [--repeats 7]
"""
from __future__ import annotations

import _common  # noqa: F401  (first: sets OPENBLAS_NUM_THREADS=1 before numpy is imported)
from _common import base_parser, duffing_config, emit, fold_errors, loadavg, machine, timed, timing_block

import numpy as np

import hbcont
import reference as ref

TARGETS = {(1, True): 0.020, (5, True): 0.060}  # seconds, the team's targets (full curve, folds, stability)


def accuracy(branch, H: int) -> dict:
    W, Cf, A = branch.omega, branch.coefficients, branch.amplitude
    hb = ref.HB(H)
    out = {"max_force_residual_rel": max(hb.relative_residual(c, w) for c, w in zip(Cf, W))}
    i_peak = int(np.argmax(A))
    if H == 1:
        rel_a, rel_dist, rel_eq = ref.closed_form_error(W, A)
        exact_folds = ref.closed_form_folds()
        wp, ap = ref.closed_form_peak()
        out.update(reference="closed-form frequency-amplitude equation (exact for H = 1)",
                   max_rel_error_A=float(rel_a.max()), max_rel_distance=float(rel_dist.max()),
                   max_rel_equation_residual=float(rel_eq.max()))
    else:
        idx = sorted(set(np.linspace(0, len(W) - 1, 9).astype(int).tolist() + [i_peak]))
        errs, skipped = [], 0
        for i in idx:
            try:
                c15 = ref.hb_solve(15, W[i], Cf[i])
            except RuntimeError:  # at (or next to) a fold the H = 15 solution may not exist at the same w
                skipped += 1
                continue
            errs.append(abs(A[i] / ref.amplitude(c15) - 1.0))
        exact_folds = []
        for i in branch.folds.index:
            c, w = ref.hb_fold(H, Cf[int(i)], W[int(i)])
            exact_folds.append((w, ref.amplitude(c)))
        cp, wp = ref.hb_peak(H, Cf[i_peak], W[i_peak])
        ap = ref.amplitude(cp)
        out.update(reference=f"H = 15 harmonic balance (numpy, independent) at {len(idx)} branch points; "
                             f"H = {H} folds and peak solved independently",
                   max_rel_error_A_vs_H15=float(max(errs)), points_checked=len(errs), points_skipped=skipped)
    fw = [w for w, _ in exact_folds]
    out["exact_folds"] = [{"omega": w, "amplitude": a} for w, a in exact_folds]
    out["fold_omega_errors"] = fold_errors(branch.folds.omega, fw)
    fold_amp_err = []
    for w, a in exact_folds:
        if len(branch.folds):
            j = int(np.argmin(np.abs(branch.folds.omega - w)))
            fold_amp_err.append(abs(branch.folds.amplitude[j] / a - 1.0))
    out["fold_amplitude_rel_errors"] = fold_amp_err
    out["peak_exact"] = {"omega": wp, "amplitude": ap}
    out["peak_rel_error"] = abs(A[i_peak] / ap - 1.0)
    return out


def run_case(H: int, stability: bool, repeats: int) -> dict:
    cfg = duffing_config(H)
    branch, times, loads = timed(lambda: hbcont.trace(cfg, stability=stability), repeats)
    c = branch.attrs.get("counters", {})
    n = len(branch)
    d = {"case": f"duffing H={H} {'with' if stability else 'without'} stability", "H": H, "stability": stability,
         "points": n, "linearize_evaluations": c.get("linearize"), "steps": c.get("steps"),
         "rejected_steps": c.get("rejected"), "termination": branch.termination,
         "folds": [{"omega": float(w), "amplitude": float(a)} for w, a in zip(branch.folds.omega, branch.folds.amplitude)],
         "loadavg_after": loadavg()}
    if stability and branch.stable is not None:
        d["unstable_points"] = int(np.count_nonzero(~np.asarray(branch.stable, dtype=bool)))
        d["bifurcations"] = [str(k) for k in branch.bifurcations.columns.get("kind", [])]
    d.update(timing_block(times, n, loads))
    d["accuracy"] = accuracy(branch, H)
    target = TARGETS.get((H, stability))
    if target is not None:
        d["target_s"] = target
        d["target_met"] = bool(d["wall_s_median"] < target)
    return d


def main(argv=None):
    args = base_parser(__doc__.splitlines()[0], repeats=7).parse_args(argv)
    out = {"benchmark": "duffing", "machine": machine(), "cases": []}
    for H in (1, 5):
        for stability in (False, True):
            out["cases"].append(run_case(H, stability, args.repeats))
    out["loadavg_end"] = loadavg()
    emit(out, args.out)


if __name__ == "__main__":
    main()
