"""The public entry points: ``trace``, ``sweep`` and the model/system builders.

These wire a config to a model, a harmonic-balance system and a solver, and
return :class:`hbcont.branch.Branch` objects.  They read TOML files (through
:mod:`hbcont.config`) but never write, plot or print.
"""
from __future__ import annotations

import numpy as np

from . import __version__
from .branch import Branch, Table
from .config import Config, load_config
from .continuation.sweep import natural_sweep
from .errors import ConvergenceError, InputError
from .hb.first_harmonic import PaperFirstHarmonic
from .models.ship import (EquipmentParameters, IsolatorParameters, ShipModel, ShipParameters,
                          WaveParameters)
from .options import NewtonOptions, SweepOptions
from .postprocess.power import peak_value, ship_power_flow


def build_model(config) -> ShipModel:
    """The model a config describes."""
    cfg = load_config(config)
    s = cfg.sections
    if cfg.model == "ship":
        return ShipModel.from_parameters(
            ShipParameters(**s["ship"]), EquipmentParameters(**s["equipment"]),
            IsolatorParameters(**s["isolator"]), WaveParameters(**s["wave"]))
    raise InputError("model", cfg.model, "this model is not available yet")


def build_system(config, *, method: str | None = None):
    """The residual system (unknowns, R, Jacobians, observables) for a config."""
    cfg = load_config(config)
    model = build_model(cfg)
    method = method or cfg.analysis["method"]
    if method == "paper" or cfg.analysis["harmonics"] == 1:
        return ShipSystem(PaperFirstHarmonic(model))
    raise InputError("analysis.harmonics", cfg.analysis["harmonics"], "harmonics > 1 is not available yet")


class ShipSystem:
    """A ship residual plus what a branch stores about each of its solutions."""

    def __init__(self, residual):
        self.res = residual
        self.model = residual.model
        self.harmonics = residual.harmonics
        self.n_unknowns = residual.n_unknowns

    def residual(self, x, lam):
        return self.res.residual(x, lam)

    def linearize(self, x, lam, need_lambda=True):
        return self.res.linearize(x, lam, need_lambda)

    def initial_guess(self, lam):
        return self.res.initial_guess(lam)

    def candidate_starts(self, lam):
        if hasattr(self.res, "candidate_starts"):
            return self.res.candidate_starts(lam)
        return [self.res.initial_guess(lam)]

    def observables(self, x, Omega) -> dict:
        delta, force = self.res.to_harmonics(x, Omega)
        out = ship_power_flow(self.model, Omega, delta, force)
        out["peak"] = peak_value(delta)
        return out

    def coefficients(self, x):
        return self.res.coefficients(x)

    def attrs(self) -> dict:
        m = self.model
        return {"harmonics": self.harmonics, "p": m.p, "q": m.q, "Omega0": m.Omega0,
                "power_scale": m.power_scale, "model": "ship", "hbcont_version": __version__}


def make_branch(system, lam, xs, *, name: str, kind: str, attrs: dict | None = None, **tables) -> Branch:
    """Assemble a :class:`Branch` from solutions ``xs`` at parameters ``lam``."""
    lam = np.asarray(lam, dtype=float)
    obs = [system.observables(x, w) for x, w in zip(xs, lam)]
    keys = obs[0].keys() if obs else ("amplitude", "peak", "E_k", "P_in", "P_a", "P_fluid", "balance")
    arrays = {k: np.array([o[k] for o in obs], dtype=float) for k in keys}
    coeffs = np.array([system.coefficients(x) for x in xs]).reshape(len(lam), -1)
    all_attrs = system.attrs()
    all_attrs.update(attrs or {})
    return Branch(name=name, kind=kind, omega=lam, coefficients=coeffs, arrays=arrays, attrs=all_attrs, **tables)


def _jump_table(result, branch_amp) -> Table:
    rows = result.jumps
    if not rows:
        return Table.empty("omega_before", "omega_after", "amplitude_before", "amplitude_after", "index", "cause",
                           dtypes={"index": int, "cause": object})
    idx = np.array([j.index for j in rows], dtype=int)
    return Table(omega_before=np.array([j.lam_before for j in rows]), omega_after=np.array([j.lam_after for j in rows]),
                 amplitude_before=branch_amp[idx - 1], amplitude_after=branch_amp[idx], index=idx,
                 cause=np.array([j.cause for j in rows], dtype=object))


def sweep(config, direction: str = "up", step: float | None = None, *, name: str | None = None,
          newton_options: NewtonOptions | None = None, raise_on_failure: bool = True,
          should_stop=None, **overrides) -> Branch:
    """Naive frequency sweep (the paper's method), up or down.

    Parameters
    ----------
    config : path, dict or Config
    direction : "up" or "down"
    step : float, optional
        Frequency step; default ``analysis.sweep_step``.
    overrides : ``[analysis]`` keys (harmonics, omega_min, omega_max, method, ...)

    Returns
    -------
    Branch of kind ``"sweep-up"`` or ``"sweep-down"`` with its ``jumps``.
    Raises :class:`ConvergenceError` (carrying the partial branch) on a
    numerical failure unless ``raise_on_failure=False``.
    """
    if direction not in ("up", "down"):
        raise InputError("direction", direction, 'use "up" or "down"')
    cfg = load_config(config).with_overrides(**overrides)
    a = cfg.analysis
    opts = SweepOptions(step=float(step if step is not None else a["sweep_step"]))
    system = build_system(cfg)
    lo, hi = a["omega_min"], a["omega_max"]
    start, end = (lo, hi) if direction == "up" else (hi, lo)
    result = natural_sweep(system, start, end, options=opts, newton_options=newton_options or NewtonOptions(),
                           should_stop=should_stop)
    kind = f"sweep-{direction}"
    attrs = {"termination": result.termination.value, "message": result.message,
             "failed_attempts": result.failed_attempts, "sweep_step": opts.step, "config": cfg.text}
    branch = make_branch(system, result.lam, result.x, name=name or kind, kind=kind, attrs=attrs)
    branch.arrays["newton_iterations"] = result.newton_iterations.astype(float)
    if len(branch):
        branch.jumps = _jump_table(result, branch.amplitude)
    if raise_on_failure and result.termination.value not in ("reached-end", "user-stop"):
        raise ConvergenceError(result.message, partial=branch)
    return branch


def trace(config, *, harmonics: int | None = None, omega_min: float | None = None, omega_max: float | None = None,
          stability: bool = True, name: str | None = None, raise_on_failure: bool = True, should_stop=None,
          **overrides) -> Branch:
    """The response curve from omega_min to omega_max.

    For now a fine naive up-sweep (step = sweep_step / 5); it cannot pass
    folds.  ``stability`` is accepted for the API contract.
    """
    cfg = load_config(config).with_overrides(harmonics=harmonics, omega_min=omega_min, omega_max=omega_max,
                                             **overrides)
    step = cfg.analysis["sweep_step"] / 5.0
    b = sweep(cfg, "up", step, name=name or "continuation", raise_on_failure=raise_on_failure,
              should_stop=should_stop)
    b.kind = "continuation"
    b.attrs["method_note"] = "fine up-sweep"
    return b
