"""Run pyHarm's nonlinear FRF of the forced Duffing oscillator and time it (run by peers.py).

This file is executed by the python of the separate pyHarm virtual environment
(``studies/benchmarks/.venv-pyharm``), never imported by hbcont.  It does not import
hbcont.  Usage::

    .venv-pyharm/bin/python _pyharm_runner.py '<json list of settings>' OUT.json

Each settings dict holds: ``H``, ``nti`` (AFT time samples), ``ds0``, ``ds_min``, ``ds_max``,
``solver`` ("NewtonRaphson" or "scipyroot"), ``tol`` (NewtonRaphson ``tol_residual``
and ``tol_delta_x``; scipyroot ``xtol``; None = pyHarm's defaults), ``repeats``, ``corrector``, ``omega_min``,
``omega_max``, ``timeout_s`` (pyHarm's own stop timer, default 60 s; a run that
stops on it has ``reached_end`` false).  pyHarm prints a banner and log lines on stdout, so the result goes to
OUT.json (a list, one entry per settings dict): wall times of Maestro(...) + operate() (import and one warm-up run excluded:
the warm-up triggers numba's compilation/cache load), the accepted points (omega and
harmonic coefficients in pyHarm's order [a0, a1, b1, ..., aH, bH]), the number of
Residual and Jacobian evaluations of the system, and the folds pyHarm reported.
"""
import os

os.environ["OPENBLAS_NUM_THREADS"] = "1"  # before numpy is imported, as for hbcont
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import json  # noqa: E402
import logging  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402


def _ddhhmmss(seconds):
    seconds = int(max(1, round(seconds)))
    d, rem = divmod(seconds, 86400)
    h, rem = divmod(rem, 3600)
    m, sec = divmod(rem, 60)
    return f"{d:02d}:{h:02d}:{m:02d}:{sec:02d}"


def settings_to_input(s):
    """The pyHarm input dictionary: one DOF, M = 1, C = 0.04, K = 1, cubic spring 1, cos forcing 0.3."""
    if s.get("tol") is None:  # pyHarm's own defaults for this solver
        solver_options = {}
    elif s["solver"] == "NewtonRaphson":
        solver_options = {"tol_residual": s["tol"], "tol_delta_x": s["tol"], "max_iter": 50}
    else:
        solver_options = {"root": {"method": "hybr", "options": {"xtol": s["tol"]}}}
    return {
        "export": {"status": False},
        "analysis": {"FRF": {
            "study": "frf", "puls_inf": s["omega_min"], "puls_sup": s["omega_max"],
            "ds0": s["ds0"], "ds_min": s["ds_min"], "ds_max": s["ds_max"],
            "solver": s["solver"], "solver_options": solver_options,
            "predictor": "tangent", "corrector": s["corrector"], "stepsizer": "acceptance",
            "stopper": "bounds", "verbose": False,
            # pyHarm's own wall-clock stop (default 1 h): with some step settings its continuation
            # cycles between two points forever (seen at H = 5 with ds_max = 1)
            "stopper_options": {"timeout": {"status": True, "timeout": _ddhhmmss(s.get("timeout_s", 60))}}}},
        "system": {"type": "Base", "nh": s["H"], "nti": s["nti"]},
        "substructures": {"sub": {"type": "substructure", "ndofs": 1,
                                  "matrix": {"M": np.array([[1.0]]), "C": np.array([[0.04]]),
                                             "K": np.array([[1.0]])}}},
        "connectors": {
            "cubic": {"type": "CubicSpring", "connect": {"sub": [0]}, "dirs": [0], "k": 1.0},
            "force": {"type": "CosinusForcing", "connect": {"sub": [0]}, "dirs": [0], "amp": 0.3},
        },
    }


class FoldCounter(logging.Handler):
    def __init__(self):
        super().__init__()
        self.folds = []

    def emit(self, record):
        msg = record.getMessage()
        if "Fold bifurcation" in msg:
            try:
                self.folds.append(float(msg.split("om =")[1].split()[0]))
            except (IndexError, ValueError):
                pass


def run_once(s):
    from pyHarm.Maestro import Maestro

    counts = {"residual": 0, "jacobian": 0}
    t0 = time.perf_counter()
    m = Maestro(settings_to_input(s))
    sysm = m.system
    res, jac = sysm.Residual, sysm.Jacobian

    def residual(*a, **k):
        counts["residual"] += 1
        return res(*a, **k)

    def jacobian(*a, **k):
        counts["jacobian"] += 1
        return jac(*a, **k)

    sysm.Residual, sysm.Jacobian = residual, jacobian  # looked up per call by the analysis
    m.operate()
    dt = time.perf_counter() - t0
    frf = m.nls["FRF"]
    acc = [sol for sol in frf.SolList if sol.flag_accepted]
    X = np.array([np.asarray(sol.x, dtype=float) for sol in acc])
    return dt, X, counts, len(frf.SolList)


def main():
    settings = json.loads(sys.argv[1])
    out_path = sys.argv[2]
    handler = FoldCounter()
    logging.getLogger().addHandler(handler)
    import pyHarm

    results = []
    for s in settings:
        try:
            results.append(run_settings(s, handler, pyHarm))
        except Exception as exc:  # report and go on with the next settings
            results.append({"tool": "pyHarm", "settings": s, "error": f"{type(exc).__name__}: {exc}"})
    with open(out_path, "w") as f:
        json.dump(results, f)


def run_settings(s, handler, pyHarm):
    handler.folds = []
    c0 = time.process_time()
    dt, X, counts, attempts = run_once(s)  # warm-up: numba compilation / cache load
    times, cpu = [dt], [time.process_time() - c0]
    timed_warmup = X[-1, -1] < s["omega_max"]  # did not get through: do not repeat a failing run
    if not timed_warmup:
        times, cpu = [], []
        for _ in range(s["repeats"]):
            handler.folds = []
            c0 = time.process_time()
            dt, X, counts, attempts = run_once(s)
            cpu.append(time.process_time() - c0)
            times.append(dt)
    return {
        "tool": "pyHarm", "version": getattr(pyHarm, "__version__", "?"),
        "settings": s, "times_s": times, "median_s": statistics.median(times), "cpu_median_s": statistics.median(cpu),
        "omega": X[:, -1].tolist(), "coefficients": X[:, :-1].tolist(),
        "points": int(X.shape[0]), "solver_calls_total": attempts,
        "reached_end": bool(X[-1, -1] >= s["omega_max"]), "timed_run_is_warmup": bool(timed_warmup),
        "residual_evaluations": counts["residual"], "jacobian_evaluations": counts["jacobian"],
        "folds_reported": handler.folds, "loadavg": list(os.getloadavg()),
        "numpy": np.__version__,
    }


if __name__ == "__main__":
    main()
