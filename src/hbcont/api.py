"""The public entry points: ``trace``, ``sweep`` and the model/system builders.

These wire a config to a model, a harmonic-balance system and a solver, and
return :class:`hbcont.branch.Branch` objects.  They read TOML files (through
:mod:`hbcont.config`) but never write, plot or print.
"""
from __future__ import annotations

import numpy as np

from . import __version__
from .branch import Branch, Table, validate_name
from .config import SECTIONS, Config, config_from_text, load_config
from .continuation.palc import ContinuationResult, continue_branch
from .continuation.sweep import natural_sweep
from .errors import ConvergenceError, FileFormatError, InputError, Termination, as_real
from .hb.first_harmonic import PaperFirstHarmonic
from .hb.mdof_residual import MDOFHarmonicBalance
from .hb.ship_residual import ShipHarmonicBalance
from .models.mdof import duffing, two_dof
from .models.ship import (EquipmentParameters, IsolatorParameters, ShipModel, ShipParameters,
                          WaveParameters)
from .options import ContinuationOptions, NewtonOptions, StabilityOptions, SweepOptions
from .stability.labels import (StabilityResult, branch_stability, point_multipliers, points_multipliers,
                               stack_multipliers)
from .postprocess.power import peak_value, ship_power_flow
from .solvers.newton import newton


def build_model(config):
    """The model a config describes (:class:`ShipModel` or :class:`MDOFModel`)."""
    cfg = load_config(config)
    s = cfg.sections
    if cfg.model == "ship":
        return ShipModel.from_parameters(
            ShipParameters(**s["ship"]), EquipmentParameters(**s["equipment"]),
            IsolatorParameters(**s["isolator"]), WaveParameters(**s["wave"]))
    if cfg.model == "duffing":
        return duffing(**s["duffing"])
    if cfg.model == "two-dof":
        t = dict(s["two-dof"])
        return two_dof(k3=t.pop("cubic"), force=(t.pop("force1"), t.pop("force2")), **t)
    raise InputError("model", cfg.model, f"use one of {list(SECTIONS)}")


def build_system(config, *, method: str | None = None, time_samples: int | None = None,
                 quadrature: str = "auto"):
    """The residual system (unknowns, R, Jacobians, observables) for a config.

    ``method`` (default ``analysis.method``): ``"hbm"`` is the multi-harmonic
    balance of :mod:`hbcont.hb.ship_residual`; ``"paper"`` the closed-form
    first harmonic of the paper (H = 1 only).
    """
    cfg = load_config(config)
    model = build_model(cfg)
    H = cfg.analysis["harmonics"]
    method = method or cfg.analysis["method"]
    if method not in ("hbm", "paper"):
        raise InputError("method", method, 'use "hbm" or "paper"')
    if cfg.model == "ship":
        if method == "paper":
            if H != 1:
                raise InputError("analysis.method", "paper", "the paper's closed form has harmonics = 1 only")
            return ShipSystem(PaperFirstHarmonic(model))
        return ShipSystem(ShipHarmonicBalance(model, H, time_samples=time_samples, quadrature=quadrature))
    return MDOFSystem(MDOFHarmonicBalance(model, H, time_samples=time_samples, quadrature=quadrature))


class _System:
    """A residual plus what a branch stores about each of its solutions."""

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
        """Start values (an iterable; computed lazily where expensive)."""
        if hasattr(self.res, "candidate_starts"):
            return self.res.candidate_starts(lam)
        return iter([self.res.initial_guess(lam)])

    def coefficients(self, x):
        return self.res.coefficients(x)

    def from_coefficients(self, c):
        return self.res.from_coefficients(c)

    def variational_system(self, x, lam, m_max=None, **kwargs):
        """Linearised equations of motion about solution x (for Hill's method)."""
        res = self.res
        if not hasattr(res, "variational_system"):  # the paper's closed form: same orbit, general residual
            if getattr(self, "_hb", None) is None:
                self._hb = ShipHarmonicBalance(self.model, self.harmonics)
            res, x = self._hb, self.res.coefficients(x)
        if isinstance(res, ShipHarmonicBalance):
            return res.variational_system(x, lam, m_max, **kwargs)
        return res.variational_system(x, lam, m_max)

    def variational_systems(self, xs, lams, m_max=None, **kwargs) -> list:
        """:meth:`variational_system` for many solutions (vectorised where the residual provides it)."""
        if isinstance(self.res, MDOFHarmonicBalance):  # no hull modes, so no mode cutoff
            return self.res.variational_systems(xs, lams, m_max)
        return [self.variational_system(x, w, m_max, **kwargs) for x, w in zip(xs, lams)]


class ShipSystem(_System):
    """The ship residual (closed form or multi-harmonic) and its power flow."""

    def observables(self, x, Omega) -> dict:
        delta, force = self.res.to_harmonics(x, Omega)
        out = ship_power_flow(self.model, Omega, delta, force)
        out["peak"] = peak_value(delta)
        return out

    def attrs(self) -> dict:
        m = self.model
        return {"harmonics": self.harmonics, "p": m.p, "q": m.q, "Omega0": m.Omega0,
                "power_scale": m.power_scale, "model": "ship", "hbcont_version": __version__}


class MDOFSystem(_System):
    """A generic MDOF residual; amplitude and peak of the first element coordinate."""

    def observables(self, x, Omega) -> dict:
        U, _ = self.res.to_harmonics(x, Omega)
        out = {"amplitude": float(abs(U[0, 1])), "peak": peak_value(U[0])}
        out.update(self.res.power_flow(x, Omega))
        return out

    def attrs(self) -> dict:
        return {"harmonics": self.harmonics, "model": self.model.name, "Omega0": 1.0, "power_scale": 1.0,
                "hbcont_version": __version__}


def solve(config, omega: float, *, x0=None, stability: bool = True, name: str = "point",
          newton_options: NewtonOptions | None = None, **overrides) -> Branch:
    """All solutions at one frequency reachable from the standard starts, as a one-point-per-solution Branch.

    Newton is started from ``x0`` if given, else from every candidate start
    (the linear response and, for the ship, every exact first-harmonic
    solution); distinct converged solutions are returned sorted by amplitude.
    """
    cfg = load_config(config).with_overrides(**overrides)
    omega = as_real("omega", omega, "use a frequency > 0")
    if omega <= 0:
        raise InputError("omega", omega, "use a frequency > 0")
    system = build_system(cfg)
    opts = newton_options or NewtonOptions()
    starts = [np.asarray(x0, dtype=float)] if x0 is not None else system.candidate_starts(omega)
    sols = []
    for s0 in starts:
        r = newton(lambda z: system.linearize(z, omega, False)[:2], s0, opts,
                   residual=lambda z: system.residual(z, omega))
        if r.converged and not any(np.allclose(r.x, s, rtol=1e-8, atol=1e-14) for s in sols):
            sols.append(r.x)
    if not sols:
        raise ConvergenceError(f"Newton found no solution at Omega = {omega:.10g}; give x0 or trace the branch")
    sols.sort(key=lambda z: np.linalg.norm(z))
    attrs = {"termination": Termination.REACHED_END.value, "message": f"{len(sols)} solution(s)", "config": cfg.text}
    b = make_branch(system, [omega] * len(sols), sols, name=name, kind="points", attrs=attrs)
    if stability:
        sopts = StabilityOptions()
        mus = points_multipliers(system, sols, [omega] * len(sols), sopts)
        b.arrays["stable"] = np.array([np.max(np.abs(m)) <= 1.0 + sopts.tol for m in mus])
        b.arrays["multipliers"] = stack_multipliers(mus)
    return b


def make_branch(system, lam, xs, *, name: str, kind: str, attrs: dict | None = None, **tables) -> Branch:
    """Assemble a :class:`Branch` from solutions ``xs`` at parameters ``lam``."""
    lam = np.asarray(lam, dtype=float)
    if len(lam) and hasattr(system.res, "observables_batch"):
        arrays = {k: np.asarray(v, dtype=float) for k, v in system.res.observables_batch(lam, np.asarray(xs)).items()}
    else:
        obs = [system.observables(x, w) for x, w in zip(xs, lam)]
        keys = obs[0].keys() if obs else ("amplitude", "peak", "E_k", "P_in", "P_a", "P_fluid", "balance")
        arrays = {k: np.array([o[k] for o in obs], dtype=float) for k in keys}
    width = np.size(system.coefficients(np.zeros(system.n_unknowns)))
    coeffs = np.array([system.coefficients(x) for x in xs]).reshape(len(lam), width)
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
          options: SweepOptions | None = None, newton_options: NewtonOptions | None = None, stability: bool = True,
          stability_options: StabilityOptions | None = None, raise_on_failure: bool = True,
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
    if step is not None and as_real("step", step, "use a frequency step > 0") <= 0:
        raise InputError("step", step, "use a frequency step > 0")
    _check_option_types(options=(options, SweepOptions), newton_options=(newton_options, NewtonOptions),
                        stability_options=(stability_options, StabilityOptions))
    cfg = load_config(config).with_overrides(**overrides)
    a = cfg.analysis
    opts = options or SweepOptions()
    opts = opts.replace(step=float(step if step is not None else (a["sweep_step"] if options is None else opts.step)))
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
        if stability:
            sopts = stability_options or StabilityOptions()
            mus = points_multipliers(system, list(result.x), result.lam, sopts)
            branch.arrays["stable"] = np.array([np.max(np.abs(m)) <= 1.0 + sopts.tol for m in mus])
            branch.arrays["multipliers"] = stack_multipliers(mus)
    if raise_on_failure and result.termination.value not in ("reached-end", "user-stop"):
        raise ConvergenceError(result.message, partial=branch)
    return branch


def _check_option_types(**pairs):
    for name, (value, cls) in pairs.items():
        if value is not None and not isinstance(value, cls):
            raise InputError(name, type(value).__name__, f"pass a hbcont.options.{cls.__name__} (or None)")


def _continuation_options(options, analysis) -> ContinuationOptions:
    """Explicit options win; otherwise the config's analysis.max_steps / analysis.ds_max on top of the defaults."""
    if options is not None:
        if not isinstance(options, ContinuationOptions):
            raise InputError("options", type(options).__name__, "pass a hbcont.options.ContinuationOptions")
        return options
    base = ContinuationOptions()
    changes = {k: analysis[k] for k in ("max_steps", "ds_max") if k in analysis}
    if "ds_max" in changes and changes["ds_max"] < base.ds0:
        changes["ds0"] = changes["ds_max"]
    return base.replace(**changes) if changes else base


def _continuation_branch(system, cfg, result, *, name, direction, opts, stability=True,
                         stability_options: StabilityOptions | None = None, should_stop=None) -> Branch:
    counters = dict(result.counters, points=len(result.lam))
    attrs = {"termination": result.termination.value, "message": result.message, "config": cfg.text,
             "direction": direction, "counters": counters, "options": opts.to_dict(), "stability": bool(stability)}
    lam, xs = list(result.lam), list(result.x)
    fold_idx = [i for i, _ in result.folds]
    fold_cols = None
    if result.folds:
        pts = [f for _, f in result.folds]
        fold_cols = dict(omega=np.array([f.lam for f in pts]), precision=np.array([f.precision for f in pts]),
                         status=np.array([f.status for f in pts], dtype=object))
    stab = None
    if stability and len(lam):
        got = _stability_of_points(system, lam, xs, fold_idx, stability_options, opts, should_stop,
                                   counters.get("piece_starts", [0])[1:])
        if got is None:
            attrs["message"] += "; stability not computed (interrupted)"
            if attrs["termination"] == Termination.REACHED_END.value:
                attrs["termination"] = Termination.USER_STOP.value
        else:
            n_before = len(lam)
            lam, xs, stab, fold_idx, bif_rows = got
            counters["points"] = len(lam)
            if "piece_starts" in counters and len(lam) != n_before:
                inserted = sorted(r["index"] for r in bif_rows if r["kind"] != "fold")
                counters["piece_starts"] = [int(s + sum(1 for k, j in enumerate(inserted) if j - k <= s))
                                            for s in counters["piece_starts"]]
    branch = make_branch(system, lam, xs, name=name, kind="continuation", attrs=attrs)
    if fold_cols is not None:
        idx = np.array(fold_idx, dtype=int)
        branch.folds = Table(omega=fold_cols["omega"], amplitude=branch.amplitude[idx], index=idx,
                             precision=fold_cols["precision"], status=fold_cols["status"])
    if stab is not None:
        _attach_stability(branch, stab, bif_rows)
    return branch


def _stability_of_points(system, lam, xs, fold_idx, options, copts, should_stop, breaks):
    """Labels, multipliers and inserted bifurcation points; None when interrupted."""
    sopts = options or StabilityOptions()
    stab = branch_stability(system, lam, xs, fold_idx, sopts, copts, should_stop=should_stop, breaks=breaks)
    if stab is None:
        return None
    return _insert_bifurcations(system, lam, xs, stab, fold_idx, sopts)


def add_stability(system, branch: Branch, options: StabilityOptions | None = None,
                  continuation_options: ContinuationOptions | None = None, should_stop=None) -> Branch:
    """Floquet multipliers (Hill) and labels at every point, bifurcations located and inserted.

    If ``should_stop()`` turns true during the computation the branch is
    returned without stability (``attrs["stability"]`` stays True so that a
    resumed run computes it).
    """
    xs = [system.from_coefficients(c) for c in branch.coefficients]
    fold_idx = [int(i) for i in branch.folds.index]
    got = _stability_of_points(system, list(branch.omega), xs, fold_idx, options,
                               continuation_options or ContinuationOptions(), should_stop,
                               branch.piece_starts()[1:])
    if got is None:
        branch.attrs["message"] = branch.attrs.get("message", "") + "; stability not computed (interrupted)"
        if branch.termination == Termination.REACHED_END.value:
            branch.attrs["termination"] = Termination.USER_STOP.value
        return branch
    lam, xs, stab, new_folds, bif_rows = got
    if len(lam) != len(branch):
        folds = branch.folds.columns
        branch = make_branch(system, lam, xs, name=branch.name, kind=branch.kind, attrs=branch.attrs)
        if len(folds.get("omega", [])):
            folds["index"] = np.array(new_folds, dtype=int)
            folds["amplitude"] = branch.amplitude[folds["index"]]
            branch.folds = Table(**folds)
        branch.attrs["counters"] = dict(branch.attrs.get("counters", {}), points=len(lam))
    _attach_stability(branch, stab, bif_rows)
    return branch


def _attach_stability(branch, stab, bif_rows):
    branch.arrays["stable"] = np.asarray(stab.stable, dtype=bool)
    branch.arrays["multipliers"] = stab.multipliers
    if bif_rows:
        idx = np.array([b["index"] for b in bif_rows], dtype=int)
        branch.bifurcations = Table(omega=np.array([b["lam"] for b in bif_rows]), amplitude=branch.amplitude[idx],
                                    index=idx, kind=np.array([b["kind"] for b in bif_rows], dtype=object),
                                    status=np.array([b["status"] for b in bif_rows], dtype=object),
                                    precision=np.array([b["precision"] for b in bif_rows]))


def _insert_bifurcations(system, lam, xs, stab, fold_idx, sopts):
    """Insert located non-fold bifurcation points into the point list (segments split there)."""
    inserts = sorted((b for b in stab.bifurcations if b["kind"] != "fold"), key=lambda b: b["index"])
    n_ins = np.zeros(len(lam) + 1, dtype=int)
    for b in inserts:
        n_ins[b["index"]:] += 1
    new_lam, new_x, new_stable, new_mu = [], [], [], []
    rows = []
    k = 0
    mu_cols = stab.multipliers.shape[1]
    for i in range(len(lam)):
        while k < len(inserts) and inserts[k]["index"] == i:
            b = inserts[k]
            rows.append(dict(b, index=len(new_lam)))
            new_lam.append(b["lam"])
            new_x.append(b["x"])
            new_stable.append(False)
            mu = point_multipliers(system, b["x"], b["lam"], sopts)
            new_mu.append(np.pad(mu, (0, max(mu_cols - mu.size, 0)), constant_values=np.nan)[:mu_cols])
            k += 1
        new_lam.append(lam[i])
        new_x.append(xs[i])
        new_stable.append(bool(stab.stable[i]))
        new_mu.append(stab.multipliers[i])
    new_folds = [int(i + n_ins[i]) for i in fold_idx]
    for b in stab.bifurcations:
        if b["kind"] == "fold":
            rows.append(dict(b, index=int(b["index"] + n_ins[b["index"]])))
    rows.sort(key=lambda r: r["index"])
    out = StabilityResult(np.array(new_stable), np.array(new_mu).reshape(len(new_lam), mu_cols), rows)
    return new_lam, new_x, out, new_folds, rows


def _check_result(branch, raise_on_failure):
    ok = (Termination.REACHED_END.value, Termination.LEFT_WINDOW.value, Termination.USER_STOP.value)
    if raise_on_failure and branch.termination not in ok:
        raise ConvergenceError(branch.message, partial=branch)
    return branch


def trace(config, *, harmonics: int | None = None, omega_min: float | None = None, omega_max: float | None = None,
          stability: bool = True, name: str | None = None, direction: str = "up",
          options: ContinuationOptions | None = None, stability_options: StabilityOptions | None = None,
          pieces: bool = True, isolas: int | bool = False, raise_on_failure: bool = True, should_stop=None,
          **overrides) -> Branch:
    """The complete response curve from omega_min to omega_max by arclength continuation.

    Passes through folds and follows unstable segments; folds are located
    (``branch.folds``) and inserted as branch points.

    Parameters
    ----------
    config : path, dict or Config
    harmonics, omega_min, omega_max : overrides of the ``[analysis]`` keys
    direction : "up" (start at omega_min) or "down" (start at omega_max)
    options : ContinuationOptions, optional
    pieces : bool
        After the first branch, look for solutions at both window ends that
        it does not contain (by the same amplitude scans as the fresh starts)
        and trace each into the window: a response curve can enter the window
        in several disconnected pieces (e.g. past a fold that lies outside the
        window).  The pieces are kept in one branch (``Branch.piece_starts()``).
        Isolated closed branches that touch neither end: see ``isolas``.
    isolas : bool or int
        Also search for isolated closed branches: at ``isolas`` frequencies
        (120 for True) spread over the window, count the solutions reachable
        from the fresh starts (the first-harmonic amplitude scans) and compare
        with the branch's; every solution the branch misses starts a new piece,
        followed until it closes.  Costs about one amplitude scan per frequency.
    raise_on_failure : raise :class:`ConvergenceError` (with the partial branch) if
        the branch does not reach the end of the window

    Returns
    -------
    Branch of kind ``"continuation"``.
    """
    if direction not in ("up", "down"):
        raise InputError("direction", direction, 'use "up" or "down"')
    _check_option_types(options=(options, ContinuationOptions), stability_options=(stability_options, StabilityOptions))
    if name is not None:
        validate_name(name)
    cfg = load_config(config).with_overrides(harmonics=harmonics, omega_min=omega_min, omega_max=omega_max,
                                             **overrides)
    a = cfg.analysis
    system = build_system(cfg)
    opts = _continuation_options(options, a)
    lam0, lam1 = (a["omega_min"], a["omega_max"]) if direction == "up" else (a["omega_max"], a["omega_min"])
    result = _start_and_continue(system, lam0, lam1, opts, should_stop)
    if pieces and (result.termination in (Termination.LEFT_WINDOW, Termination.REACHED_END)
                   or (result.termination is Termination.DS_BELOW_MIN and len(result.lam))):
        # a branch stopped inside the window: the rest of the window is traced from its other end
        result = _add_other_pieces(system, result, lam0, lam1, opts, should_stop)
    if isolas and result.termination.success:
        result = _add_isolas(system, result, lam0, lam1, opts, should_stop, isolas if isolas > 1 else 120)
    branch = _continuation_branch(system, cfg, result, name=name or "continuation", direction=direction, opts=opts,
                                  stability=stability, stability_options=stability_options,
                                  should_stop=should_stop)
    return _check_result(branch, raise_on_failure)


def _grazing_note(system, x, lam) -> str:
    """Why a step size collapsed, when the residual knows: a non-smooth law grazing zero at the last point."""
    graze = getattr(system.res, "grazing", None)
    found = graze(x, lam) if graze is not None else []
    if not found:
        return ""
    return (f"; at the last point (Omega = {lam:.10g}) {'; '.join(found)}: a force law with exponent below 1 is not "
            f"differentiable where a zero pair is born, so Newton cannot cross this grazing point (a property of "
            f"the model, not of the step size; `trace` goes on from the other end of the window).")


def _continue(system, x0, lam0, lam1, opts, should_stop) -> ContinuationResult:
    """:func:`continue_branch` in Omega; a collapsed step size is explained where the residual can (grazing)."""
    result = continue_branch(system, x0, lam0, lam1, options=opts, should_stop=should_stop, lam_name="Omega")
    if result.termination in (Termination.DS_BELOW_MIN, Termination.MAX_STEPS) and len(result.lam):
        result.message += _grazing_note(system, result.x[-1], result.lam[-1])
    return result


def _start_and_continue(system, lam0, lam1, opts, should_stop):
    result = None
    for x0 in system.candidate_starts(lam0):
        result = _continue(system, x0, lam0, lam1, opts, should_stop)
        if result.termination is not Termination.START_FAILED:
            break
    return result


def _add_other_pieces(system, first, lam0, lam1, opts, should_stop, max_pieces: int = 8):
    """Trace the solutions at the window ends that the first piece does not contain."""
    pieces = [first]
    for edge, other in ((lam1, lam0), (lam0, lam1)):
        for x0 in system.candidate_starts(edge):
            if len(pieces) >= max_pieces or (should_stop is not None and should_stop()):
                break
            sol = newton(lambda z: system.linearize(z, edge, False)[:2], x0, NewtonOptions(),
                         residual=lambda z: system.residual(z, edge))
            if not sol.converged or any(_has_point(p, sol.x, edge) for p in pieces):
                continue
            piece = _continue(system, sol.x, edge, other, opts, should_stop)
            if len(piece.lam) > 1:
                pieces.append(piece)
    return pieces[0] if len(pieces) == 1 else _join_pieces(pieces)


def _crossing_states(result, lam):
    """Interpolated branch states where the branch crosses ``lam`` (never across pieces)."""
    starts = set(result.counters.get("piece_starts", [0])[1:])
    d = result.lam - lam
    out = []
    for i in np.nonzero(np.sign(d[:-1]) * np.sign(d[1:]) <= 0)[0]:
        if i + 1 in starts or d[i] == d[i + 1]:
            continue
        s = d[i] / (d[i] - d[i + 1])
        out.append(result.x[i] + s * (result.x[i + 1] - result.x[i]))
    return out


def _add_isolas(system, result, lam0, lam1, opts, should_stop, n_grid, max_isolas: int = 8):
    """Trace solutions that the branch does not contain (isolated closed curves)."""
    lo, hi = min(lam0, lam1), max(lam0, lam1)
    pieces = [result]
    grid = np.linspace(lo, hi, n_grid + 2)[1:-1]
    for lam in grid:
        if len(pieces) > max_isolas or (should_stop is not None and should_stop()):
            break
        sols = []
        for x0 in system.candidate_starts(lam):
            r = newton(lambda z: system.linearize(z, lam, False)[:2], x0, NewtonOptions(),
                       residual=lambda z: system.residual(z, lam))
            if r.converged and not any(np.linalg.norm(r.x - s) <= 1e-8 * max(np.linalg.norm(s), 1e-300)
                                       for s in sols):
                sols.append(r.x)
        while True:
            on = [x for p in pieces for x in _crossing_states(p, lam)]
            if len(sols) <= len(on):
                break
            dist = [min((np.linalg.norm(x - y) / max(np.linalg.norm(x), 1e-300) for y in on), default=np.inf)
                    for x in sols]
            k = int(np.argmax(dist))
            if dist[k] < 1e-2:  # every solution is (to interpolation accuracy) on a traced piece
                break
            iso = continue_branch(system, sols[k], lam, hi, options=opts, should_stop=should_stop,
                                  window=(lo, hi), lam_name="Omega", closed=True)
            if len(iso.lam) <= 2:
                break
            pieces.append(iso)
    return pieces[0] if len(pieces) == 1 else _join_pieces(_flatten_pieces(pieces))


def _flatten_pieces(pieces):
    """Split already-joined results back into their pieces (for a new join)."""
    out = []
    for p in pieces:
        starts = p.counters.get("piece_starts", [0])
        if len(starts) == 1:
            out.append(p)
            continue
        ends = list(starts[1:]) + [len(p.lam)]
        for a, b in zip(starts, ends):
            folds = [(i - a, f) for i, f in p.folds if a <= i < b]
            out.append(ContinuationResult(p.lam[a:b], p.x[a:b], p.tangent[a:b], folds, p.termination, p.message,
                                          {k: v for k, v in p.counters.items() if k != "piece_starts"}))
    return out


def _has_point(piece, x, lam, rtol=1e-6):
    at = np.nonzero(np.abs(piece.lam - lam) <= 1e-12 * max(1.0, abs(lam)))[0]
    scale = max(np.linalg.norm(x), 1e-300)
    return any(np.linalg.norm(piece.x[i] - x) <= rtol * scale for i in at)


def _join_pieces(pieces) -> ContinuationResult:
    """Disconnected pieces of one response curve; ``counters["piece_starts"]`` marks where each starts."""
    starts, folds, lams, xs, ts, msgs = [], [], [], [], [], []
    counters = {}
    n = 0
    for k, p in enumerate(pieces):
        starts.append(n)
        folds.extend((i + n, f) for i, f in p.folds)
        lams.append(p.lam)
        xs.append(p.x)
        ts.append(p.tangent)
        msgs.append(f"piece {k + 1}: {p.message}")
        for key, v in p.counters.items():
            if isinstance(v, (int, float)) and key != "last_ds":
                counters[key] = counters.get(key, 0) + v
        n += len(p.lam)
    counters["piece_starts"] = starts
    counters["last_ds"] = pieces[-1].counters.get("last_ds")
    failed = [p.termination for p in pieces if not p.termination.success]
    term = failed[0] if failed else pieces[0].termination
    if not failed and any(p.termination is Termination.REACHED_END for p in pieces):
        term = Termination.REACHED_END
    return ContinuationResult(np.concatenate(lams), np.concatenate(xs), np.concatenate(ts), folds, term,
                              f"{len(pieces)} pieces; " + "; ".join(msgs), counters)


def resume(branch: Branch, *, options: ContinuationOptions | None = None, raise_on_failure: bool = True,
           should_stop=None) -> Branch:
    """Continue a stored continuation branch from its last point.

    The step size and direction are those the interrupted run would have
    used next, so an interrupted and resumed run gives the same branch as one
    uninterrupted run.  A branch that already reached the end is returned as is.
    """
    if branch.kind != "continuation":
        raise InputError("branch", branch.name, f"only continuation branches can be resumed (kind is {branch.kind!r})")
    if branch.termination == Termination.REACHED_END.value:
        return branch
    if len(branch) < 2:
        raise InputError("branch", branch.name, "needs at least two points to resume; rerun the trace")
    try:
        cfg = config_from_text(branch.attrs.get("config", ""), source=f"the stored config of branch {branch.name!r}")
    except InputError as exc:
        raise FileFormatError(f"branch {branch.name!r} config", "invalid", f"cannot resume: {exc}") from None
    system = build_system(cfg)
    stored = branch.attrs.get("options", {})
    if options is None:
        try:
            options = ContinuationOptions(**dict(stored))
        except (TypeError, InputError) as exc:
            raise FileFormatError(f"branch {branch.name!r} options", "invalid", f"cannot resume: {exc}") from None
    opts = options
    if branch.coefficients.shape[1] != np.size(system.coefficients(np.zeros(system.n_unknowns))) \
            or not np.all(np.isfinite(branch.coefficients[-2:])):
        raise FileFormatError(f"branch {branch.name!r} coefficients", f"shape {branch.coefficients.shape}",
                              "do not fit its stored config (or are not finite); cannot resume")
    if not np.all(np.isfinite(branch.omega[-2:])):
        raise FileFormatError(f"branch {branch.name!r} omega", branch.omega[-2:].tolist(),
                              "the last points are not finite; cannot resume")
    a = cfg.analysis
    direction = branch.attrs.get("direction", "up")
    lam_end = a["omega_max"] if direction == "up" else a["omega_min"]
    x = [system.from_coefficients(c) for c in branch.coefficients[-2:]]
    lam = branch.omega[-2:]
    hint = np.append(x[1] - x[0], lam[1] - lam[0])
    counters = branch.attrs.get("counters", {})
    result = continue_branch(system, x[1], float(lam[1]), lam_end, options=opts, should_stop=should_stop,
                             window=(a["omega_min"], a["omega_max"]), tangent_hint=hint,
                             ds0=counters.get("last_ds"), lam_name="Omega")
    want_stability = bool(branch.attrs.get("stability", branch.stable is not None))
    new = _continuation_branch(system, cfg, result, name=branch.name, direction=direction, opts=opts,
                               stability=False)
    merged = concatenate(_without_stability(branch), new)
    for key in ("steps", "rejected", "linearize", "solves"):
        merged.attrs["counters"][key] = counters.get(key, 0) + result.counters.get(key, 0)
    merged.attrs["counters"]["points"] = len(merged)
    if want_stability:
        merged = add_stability(system, merged, None, opts, should_stop)
    return _check_result(merged, raise_on_failure)


def _without_stability(branch: Branch) -> Branch:
    """The branch minus its stability data and the inserted bifurcation points (kept: folds)."""
    keep = np.ones(len(branch), dtype=bool)
    for row in branch.bifurcations.rows():
        if row["kind"] != "fold":
            keep[int(row["index"])] = False
    idx_map = np.cumsum(keep) - 1
    arrays = {k: v[keep] for k, v in branch.arrays.items() if k not in ("stable", "multipliers")}
    folds = branch.folds.columns
    if len(folds.get("omega", [])):
        folds["index"] = idx_map[folds["index"].astype(int)]
    return Branch(name=branch.name, kind=branch.kind, omega=branch.omega[keep], coefficients=branch.coefficients[keep],
                  arrays=arrays, folds=Table(**folds) if len(folds.get("omega", [])) else branch.folds,
                  jumps=branch.jumps, attrs=dict(branch.attrs))


def concatenate(first: Branch, second: Branch) -> Branch:
    """``first`` followed by ``second`` without its first point (which repeats the last of ``first``)."""
    n = len(first)
    arrays = {k: np.concatenate([v, second.arrays[k][1:]]) for k, v in first.arrays.items() if k in second.arrays}

    def cat(t1, t2, shift):
        cols = {}
        for c, v in t1.columns.items():
            w = t2.columns.get(c, np.zeros(0, v.dtype))
            cols[c] = np.concatenate([v, w + shift if c == "index" else w])
        return Table(**cols)

    attrs = dict(second.attrs)
    attrs["counters"] = dict(second.attrs.get("counters", {}))
    return Branch(name=first.name, kind=first.kind, omega=np.concatenate([first.omega, second.omega[1:]]),
                  coefficients=np.concatenate([first.coefficients, second.coefficients[1:]]), arrays=arrays,
                  folds=cat(first.folds, second.folds, n - 1), bifurcations=cat(first.bifurcations, second.bifurcations, n - 1),
                  jumps=first.jumps, attrs=attrs)


def fold_curves(config, param: str, value_range, *, harmonics: int | None = None, log: bool | None = None,
                seeds: int = 5, options: ContinuationOptions | None = None, raise_on_failure: bool = False,
                should_stop=None, **overrides) -> list:
    """Continue every fold of the response curve in (Omega, param); locate the cusps.

    Parameters
    ----------
    config : path, dict or Config
    param : str
        Any numeric config key ``section.key`` (``isolator.damping``, ``isolator.q``,
        ``wave.amplitude``, ``duffing.damping``, ...).
    value_range : (float, float)
        The window of the parameter.  Folds are collected from one-parameter
        branches at the config's value of ``param`` (clipped into the window)
        and at ``seeds`` values spread over the window (log-spaced when
        ``log``), since fold curves need not be connected: new jump regions can
        appear inside the window.  Every fold not already on a computed curve
        starts a new curve.
    log : bool, optional
        Continue in log(param); default: when the window spans a factor 10 or more.
    seeds : int
        Number of window values searched for folds besides the config value (default 5).

    Returns
    -------
    list of Branch of kind ``"fold-curve"``: ``omega`` and ``param_value`` along the
    curve, ``amplitude`` (first harmonic of the first unknown coordinate),
    ``coefficients``, and ``cusps`` (param_value, omega, amplitude, precision).
    A cusp is a turning point of the fold curve in the parameter: on one side of
    it the jump region exists, on the other it does not.

    Note: for the ship, Omega = omega_e / Omega0 with Omega0 = sqrt(K a^(q-1)/M)
    at each parameter value, so for q != 1 and param wave.amplitude the axis
    scales with the parameter.
    """
    from .continuation.fold_curve import FoldCurveSystem

    cfg = load_config(config).with_overrides(harmonics=harmonics, **overrides)
    section, _, key = param.partition(".")
    lo, hi = sorted(float(v) for v in value_range)
    if lo == hi:
        raise InputError("range", value_range, "give two different parameter values")
    base_cfg = cfg.set_value(param, cfg.sections.get(section, {}).get(key, lo))
    mu0 = float(np.clip(base_cfg.sections[section][key], lo, hi))
    if log is None:
        log = lo > 0 and hi / lo >= 10.0
    if log and lo <= 0:
        raise InputError("range", value_range, "a logarithmic parameter needs positive values")
    opts = options or ContinuationOptions()

    def factory(mu):
        return build_system(cfg.set_value(param, float(mu)))

    grid = np.geomspace(lo, hi, seeds) if log else np.linspace(lo, hi, seeds)
    curves, systems = [], []
    for mu_s in [mu0] + [float(v) for v in grid if not np.isclose(v, mu0)]:
        if should_stop is not None and should_stop():
            break
        branch = trace(cfg.set_value(param, mu_s), stability=False, raise_on_failure=False, should_stop=should_stop)
        if not len(branch.folds):
            continue
        system_s = factory(mu_s)
        for i_f, w_f in zip(branch.folds.index, branch.folds.omega):
            x_f = system_s.from_coefficients(branch.coefficients[int(i_f)])
            if any(_on_curve(c, fsc, mu_s, x_f, w_f) for c, fsc in zip(curves, systems)):
                continue  # already on a computed curve (e.g. the other fold of a pair, through its cusp)
            _, Jx, _ = system_s.linearize(x_f, float(w_f), True)
            null = np.linalg.svd(Jx)[2][-1]
            fs = FoldCurveSystem(factory, null, log=log)
            z0 = np.append(x_f, float(w_f))
            parts = [continue_branch(fs, z0, fs.lam(mu_s), fs.lam(end), options=opts, should_stop=should_stop,
                                     window=(fs.lam(lo), fs.lam(hi)),
                                     on_step=lambda st, fs=fs: fs.update_border(st.x, st.lam))
                     if not np.isclose(mu_s, end, rtol=1e-12, atol=0.0) else None
                     for end in (hi, lo)]
            curves.append(_fold_curve_branch(fs, parts, param, log, cfg, len(curves), system_s))
            systems.append(fs)
    if raise_on_failure:
        for c in curves:
            _check_result(c, True)
    return curves


def _on_curve(curve, fs, mu, x, omega, tol=1e-7):
    """Does the fold (x, omega) at parameter mu lie on ``curve``?

    Each crossing of mu by the curve is interpolated and corrected onto the
    fold system at fixed mu; the fold is on the curve when one corrected
    crossing equals it.
    """
    pv = curve.arrays["param_value"]
    lam = np.array([fs.lam(v) for v in pv])
    target = fs.lam(mu)
    d = lam - target
    for i in np.nonzero(np.sign(d[:-1]) * np.sign(d[1:]) <= 0)[0]:
        if d[i] == d[i + 1]:
            continue
        s = d[i] / (d[i] - d[i + 1])
        w = curve.omega[i] + s * (curve.omega[i + 1] - curve.omega[i])
        if abs(w - omega) > 0.1 * max(abs(curve.omega[i + 1] - curve.omega[i]), 1e-3):
            continue
        c = curve.coefficients[i] + s * (curve.coefficients[i + 1] - curve.coefficients[i])
        z0 = np.append(np.asarray(c, dtype=float), w)
        r = newton(lambda z: fs.linearize(z, target, False)[:2], z0, NewtonOptions(xtol=1e-11, max_iter=20))
        if r.converged and abs(r.x[-1] - omega) <= tol * max(1.0, abs(omega)):
            return True
    return False


def _fold_curve_branch(fs, parts, param, log, cfg, k, system0) -> Branch:
    up, down = parts
    if up is None or down is None:  # started at a window edge: one direction only
        only = up if up is not None else down
        empty = ContinuationResult(np.zeros(0), np.zeros((0, only.x.shape[1])), np.zeros((0, only.x.shape[1] + 1)),
                                   [], Termination.REACHED_END, "started at the window edge", {})
        up, down = (only, empty) if up is not None else (empty, only)
    z = np.concatenate([down.x[::-1], up.x[1:]]) if len(down.x) else up.x
    lam = np.concatenate([down.lam[::-1], up.lam[1:]]) if len(down.lam) else up.lam
    if not len(up.x):
        z, lam = down.x[::-1], down.lam[::-1]
    mu = np.array([fs.mu(v) for v in lam])
    n_down = len(down.lam)
    off = max(n_down - 1, 0)
    cusp_rows = [(n_down - 1 - i, f) for i, f in down.folds] + [(off + i, f) for i, f in up.folds]
    X, W = z[:, :-1], z[:, -1]
    coeffs = np.array([system0.coefficients(x) for x in X]).reshape(len(W), -1)
    amp = np.hypot(coeffs[:, 1], coeffs[:, 2]) if coeffs.shape[1] > 2 else np.abs(coeffs[:, 0])
    worst = next((r for r in (up, down) if r.termination is not Termination.REACHED_END), up)
    attrs = {"param": param, "log_param": bool(log), "termination": worst.termination.value,
             "message": f"up: {up.message}; down: {down.message}", "config": cfg.text,
             "harmonics": system0.harmonics, "counters": {"up": up.counters, "down": down.counters}}
    attrs.update({k2: v for k2, v in system0.attrs().items() if k2 not in attrs})
    b = Branch(name=f"fold-curve-{k}", kind="fold-curve", omega=W, coefficients=coeffs,
               arrays={"amplitude": amp, "param_value": mu}, attrs=attrs)
    if cusp_rows:
        idx = np.array([i for i, _ in cusp_rows], dtype=int)
        b.cusps = Table(param_value=np.array([fs.mu(f.lam) for _, f in cusp_rows]),
                        omega=np.array([f.x[-1] for _, f in cusp_rows]),
                        amplitude=np.array([float(np.hypot(*system0.coefficients(f.x[:-1])[1:3]))
                                            if coeffs.shape[1] > 2 else abs(f.x[0]) for _, f in cusp_rows]),
                        index=idx, precision=np.array([f.precision for _, f in cusp_rows]),
                        status=np.array([f.status for _, f in cusp_rows], dtype=object))
    return b


def compare(config, *, step: float | None = None, name: str = "continuation", raise_on_failure: bool = True,
            should_stop=None, options: ContinuationOptions | None = None, sweep_options: SweepOptions | None = None,
            newton_options: NewtonOptions | None = None, stability_options: StabilityOptions | None = None,
            **overrides) -> dict:
    """Continuation plus naive up and down sweeps, each sweep jump matched to a fold.

    Returns a dict of three branches (``continuation``, ``sweep-up``,
    ``sweep-down``).  The sweeps' ``jumps`` tables gain the columns
    ``nearest_fold`` (Omega of the nearest located fold), ``fold_distance``
    (0 when the fold lies inside the jump step, else its distance from the
    step) and ``within_step`` (bool).
    """
    cfg = load_config(config).with_overrides(**overrides)
    branches = {"continuation": trace(cfg, name=name, raise_on_failure=raise_on_failure, should_stop=should_stop,
                                      options=options, stability_options=stability_options)}
    for direction in ("up", "down"):
        b = sweep(cfg, direction, step, raise_on_failure=raise_on_failure, should_stop=should_stop,
                  options=sweep_options, newton_options=newton_options, stability_options=stability_options)
        b.jumps = match_jumps(b.jumps, branches["continuation"].folds)
        branches[b.name] = b
    return branches


def match_jumps(jumps: Table, folds: Table) -> Table:
    """Add the nearest fold to each sweep jump (see :func:`compare`)."""
    cols = jumps.columns
    n = len(jumps)
    nearest = np.full(n, np.nan)
    dist = np.full(n, np.nan)
    for i in range(n):
        a, b = sorted((cols["omega_before"][i], cols["omega_after"][i]))
        if len(folds):
            d = np.maximum(0.0, np.maximum(a - folds.omega, folds.omega - b))
            mid = np.abs(folds.omega - 0.5 * (a + b))
            j = int(np.lexsort((mid, d))[0])
            nearest[i] = folds.omega[j]
            dist[i] = d[j]
    cols.update(nearest_fold=nearest, fold_distance=dist, within_step=(dist == 0))
    return Table(**cols)


def timesim(config, omega: float, *, harmonics: int | None = None, start: str = "rest",
            options=None, name: str = "timesim", **overrides) -> Branch:
    """Time-domain steady state at one frequency, as a one-point Branch of kind ``"timesim"``.

    ``start="rest"`` integrates from rest (what the system settles to from
    zero); ``start="hb"`` starts from the smallest-amplitude harmonic-balance
    solution at ``omega`` (faster convergence onto that orbit).  The
    observables are those of the harmonic balance (amplitude, peak, E_k,
    P_in, P_a, P_fluid, balance); the coefficients use the HB ordering.
    """
    from .timedomain import SteadyStateOptions, state_from_hb, steady_state

    if start not in ("rest", "hb"):
        raise InputError("start", start, 'use "rest" or "hb"')
    omega = as_real("omega", omega, "use a frequency > 0")
    if omega <= 0:
        raise InputError("omega", omega, "use a frequency > 0")
    cfg = load_config(config).with_overrides(harmonics=harmonics, **overrides)
    H = cfg.analysis["harmonics"]
    system = build_system(cfg)
    s0 = None
    if start == "hb":
        pts = solve(cfg, omega, stability=False)
        s0 = state_from_hb(system.res, system.from_coefficients(pts.coefficients[0]), omega)
    res = steady_state(system.model, omega, harmonics=H, initial_state=s0, options=options or SteadyStateOptions())
    attrs = dict(system.attrs(), termination=Termination.REACHED_END.value if res.success else res.status.value,
                 message=res.message, periods=res.periods, order=res.order, start=start, config=cfg.text,
                 harmonics=H)
    obs = {k: np.array([float(v)]) for k, v in res.observables.items()}
    b = Branch(name=name, kind="timesim", omega=np.array([float(omega)]),
               coefficients=np.asarray(res.coefficients, dtype=float).reshape(1, -1), arrays=obs, attrs=attrs)
    if not res.success:
        raise ConvergenceError(res.message, partial=b)
    return b


def ramp(config, direction: str = "up", *, rate: float | None = None, name: str | None = None,
         start: str = "hb", options=None, **overrides) -> Branch:
    """A slow linear frequency ramp from omega_min to omega_max (or back) in the time domain.

    Starts (``start="hb"``, default) from the harmonic-balance solution at the
    first frequency that continues the linear response (the branch a trace
    from there follows), or (``start="rest"``) from the steady state reached
    from rest — which can be a subharmonic orbit, and then the ramp stops with
    a message.  Returns a Branch of kind ``"ramp-up"`` / ``"ramp-down"`` with
    the first-harmonic envelope and the jumps found in it (the physical
    counterpart of a naive sweep).
    """
    from .timedomain import RampOptions, state_from_hb
    from .timedomain import ramp as _ramp

    if direction not in ("up", "down"):
        raise InputError("direction", direction, 'use "up" or "down"')
    if start not in ("rest", "hb"):
        raise InputError("start", start, 'use "rest" or "hb"')
    cfg = load_config(config).with_overrides(**overrides)
    a = cfg.analysis
    opts = options or RampOptions()
    if rate is not None:
        opts = opts.replace(rate=as_real("rate", rate, "use a ramp rate dOmega/dT > 0"))
    system = build_system(cfg)
    w0, w1 = (a["omega_min"], a["omega_max"]) if direction == "up" else (a["omega_max"], a["omega_min"])
    s0 = None
    if start == "hb":
        pt = solve(cfg, w0, x0=system.initial_guess(w0), stability=False)
        s0 = state_from_hb(system.res, system.from_coefficients(pt.coefficients[0]), w0)
    res = _ramp(system.model, w0, w1, initial_state=s0, options=opts)
    attrs = dict(system.attrs(), config=cfg.text)
    b = res.to_branch(name=name or f"ramp-{direction}", attrs=attrs)
    if not res.success:
        raise ConvergenceError(res.message, partial=b)
    return b
