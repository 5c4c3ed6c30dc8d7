"""``fold_curves``: every fold of the response curve continued in (Omega, a config parameter), cusps located."""
from __future__ import annotations

import numpy as np

from ..branch import Branch
from ..checks import check, real
from ..config import load_config
from ..continuation.fold_curve import FoldCurveSystem
from ..continuation.palc import ContinuationResult, continue_branch
from ..errors import InputError, Termination
from ..options import ContinuationOptions, FoldCurveOptions, NewtonOptions
from ..problem import build_system
from ..progress import report
from ..solvers.newton import newton
from ..table import Table
from ._common import check_option_types, check_result
from .trace import trace


def _window(value_range):
    """(lo, hi) of a parameter window given as two different finite numbers."""
    if not isinstance(value_range, (list, tuple)) or len(value_range) != 2:
        raise InputError("range", value_range, "give two parameter values (lo, hi)")
    lo, hi = sorted(real("range", v, "give two finite parameter values") for v in value_range)
    check("range", value_range, lo != hi, "give two different parameter values")
    return lo, hi


def fold_curves(config, param: str, value_range, *, harmonics: int | None = None, log: bool | None = None,
                seeds: int | None = None, options: ContinuationOptions | None = None, raise_on_failure: bool = False,
                should_stop=None, fold_options: FoldCurveOptions | None = None, progress=None, **overrides) -> list:
    """Continue every fold of the response curve in (Omega, param); locate the cusps.

    Each fold satisfies ``R = 0, g = 0`` (the minimally augmented system of
    :mod:`hbcont.continuation.fold_curve`), followed by pseudo-arclength
    continuation in the parameter.  A cusp is a turning point of the fold curve
    in the parameter: on one side of it the jump region exists, on the other it
    does not.

    Parameters
    ----------
    config : path, dict or Config
        The problem (:func:`hbcont.load_config`; a TOML file, a dict of sections or a Config).
    param : str
        Any numeric config key ``section.key`` (``isolator.damping``, ``isolator.q``,
        ``wave.amplitude``, ``duffing.damping``, ...), in its config units.
    value_range : (float, float)
        The window of the parameter.  Folds are collected from one-parameter
        branches at the config's value of ``param`` (clipped into the window)
        and at ``seeds`` values spread over the window (log-spaced when
        ``log``), since fold curves need not be connected: new jump regions can
        appear inside the window.  Every fold not already on a computed curve
        starts a new curve.
    harmonics : int, optional
        Override of ``analysis.harmonics``.
    log : bool, optional
        Continue in log(param); default: when the window spans a factor
        ``FoldCurveOptions.log_ratio`` (10) or more.
    seeds : int, optional
        Number of window values searched for folds besides the config value
        (default ``FoldCurveOptions.seeds``, 5).
    options : ContinuationOptions, optional
        The pseudo-arclength stepper of the fold curves.
    raise_on_failure : bool
        Raise :class:`ConvergenceError` when a curve stops before both window ends (default False).
    should_stop : callable, optional
        Polled by the traces and the continuations; True ends the search.
    fold_options : FoldCurveOptions, optional
    progress : callable, optional
        ``progress(Progress)``: the traces at the seed values report as ``"continuation"``,
        each fold curve as ``"fold-curve"`` (``omega`` is then the parameter value reached,
        ``found`` the cusps so far); see :mod:`hbcont.progress`.
    **overrides
        Other ``[analysis]`` keys.

    Returns
    -------
    list of Branch
        Of kind ``"fold-curve"``: ``omega`` and ``param_value`` along the
        curve, ``amplitude`` (first harmonic of the first unknown coordinate),
        ``coefficients``, and ``cusps`` (param_value, omega, amplitude, precision).
        Empty when the response has no fold at any seed value.

    Raises
    ------
    InputError
        An unknown key, a bad window (not two different finite numbers, or not
        positive with ``log``), or a bad option type.

    Notes
    -----
    For the ship, Omega = omega_e / Omega0 with Omega0 = sqrt(K a^(q-1)/M)
    at each parameter value, so for q != 1 and param wave.amplitude the axis
    scales with the parameter.

    Examples
    --------
    >>> import hbcont
    >>> curves = hbcont.fold_curves("studies/examples/duffing.toml", "duffing.damping", (0.2, 0.3),
    ...                             harmonics=1, seeds=0)
    >>> c = curves[0]                          # the two folds of the jump meet in a cusp
    >>> len(curves), c.cusps.param_value.round(4), c.cusps.omega.round(4)
    (1, array([0.2778]), array([1.2692]))
    """
    check_option_types(options=(options, ContinuationOptions), fold_options=(fold_options, FoldCurveOptions))
    fopts = fold_options or FoldCurveOptions()
    if seeds is not None:
        fopts = fopts.replace(seeds=seeds)
    check("param", param, isinstance(param, str), "use a config key section.key, e.g. isolator.damping")
    cfg = load_config(config).with_overrides(harmonics=harmonics, **overrides)
    section, _, key = param.partition(".")
    lo, hi = _window(value_range)
    base_cfg = cfg.set_value(param, cfg.sections.get(section, {}).get(key, lo))
    mu0 = float(np.clip(base_cfg.sections[section][key], lo, hi))
    if log is None:
        log = lo > 0 and hi / lo >= fopts.log_ratio
    if log and lo <= 0:
        raise InputError("range", value_range, "a logarithmic parameter needs positive values")
    opts = options or ContinuationOptions()

    def factory(mu):
        return build_system(cfg.set_value(param, float(mu)))

    grid = np.geomspace(lo, hi, fopts.seeds) if log else np.linspace(lo, hi, fopts.seeds)
    curves, systems = [], []
    for mu_s in [mu0] + [float(v) for v in grid if not np.isclose(v, mu0)]:
        if should_stop is not None and should_stop():
            break
        branch = trace(cfg.set_value(param, mu_s), stability=False, raise_on_failure=False, should_stop=should_stop,
                       progress=progress)
        if not len(branch.folds):
            continue
        system_s = factory(mu_s)
        for i_f, w_f in zip(branch.folds.index, branch.folds.omega):
            x_f = system_s.from_coefficients(branch.coefficients[int(i_f)])
            if any(_on_curve(c, fsc, mu_s, x_f, w_f, fopts) for c, fsc in zip(curves, systems)):
                continue  # already on a computed curve (e.g. the other fold of a pair, through its cusp)
            _, Jx, _ = system_s.linearize(x_f, float(w_f), True)
            null = np.linalg.svd(Jx)[2][-1]
            fs = FoldCurveSystem(factory, null, log=log, rel_step=fopts.rel_step, fd_step=opts.fold_fd_step)
            z0 = np.append(x_f, float(w_f))
            parts = [continue_branch(fs, z0, fs.lam(mu_s), fs.lam(end), options=opts, should_stop=should_stop,
                                     window=(fs.lam(lo), fs.lam(hi)),
                                     on_step=lambda st, fs=fs: fs.update_border(st.x, st.lam),
                                     progress=_curve_progress(progress, fs, len(curves), (lo, hi)))
                     if not np.isclose(mu_s, end, rtol=fopts.same_rtol, atol=0.0) else None
                     for end in (hi, lo)]
            curves.append(_fold_curve_branch(fs, parts, param, log, cfg, len(curves), system_s))
            systems.append(fs)
    if raise_on_failure:
        for c in curves:
            check_result(c, True)
    return curves


def _curve_progress(progress, fs, k, window):
    """The reports of fold curve ``k``'s continuation with the parameter value (not log) as ``omega``."""
    if progress is None:
        return None
    return lambda p: report(progress, "fold-curve", p.done, omega=fs.mu(p.omega), window=window, found=p.found,
                            detail=f"fold curve {k}")


def _on_curve(curve, fs, mu, x, omega, fopts: FoldCurveOptions) -> bool:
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
        if abs(w - omega) > fopts.on_curve_window * max(abs(curve.omega[i + 1] - curve.omega[i]),
                                                        fopts.on_curve_min_step):
            continue
        c = curve.coefficients[i] + s * (curve.coefficients[i + 1] - curve.coefficients[i])
        z0 = np.append(np.asarray(c, dtype=float), w)
        nopts = NewtonOptions(xtol=fopts.on_curve_xtol, max_iter=fopts.on_curve_max_iter)
        r = newton(lambda z: fs.linearize(z, target, False)[:2], z0, nopts)
        if r.converged and abs(r.x[-1] - omega) <= fopts.on_curve_tol * max(1.0, abs(omega)):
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
    attrs = {"param": param, "log_param": bool(log),
             "message": f"up: {up.message}; down: {down.message}", "config": cfg.text,
             "harmonics": system0.harmonics, "counters": {"up": up.counters, "down": down.counters}}
    attrs.update({k2: v for k2, v in system0.attrs().items() if k2 not in attrs})
    b = Branch(name=f"fold-curve-{k}", kind="fold-curve", omega=W, coefficients=coeffs,
               arrays={"amplitude": amp, "param_value": mu}, attrs=attrs, termination=worst.termination)
    if cusp_rows:
        idx = np.array([i for i, _ in cusp_rows], dtype=int)
        b.cusps = Table(param_value=np.array([fs.mu(f.lam) for _, f in cusp_rows]),
                        omega=np.array([f.x[-1] for _, f in cusp_rows]),
                        amplitude=np.array([float(np.hypot(*system0.coefficients(f.x[:-1])[1:3]))
                                            if coeffs.shape[1] > 2 else abs(f.x[0]) for _, f in cusp_rows]),
                        index=idx, precision=np.array([f.precision for _, f in cusp_rows]),
                        status=np.array([f.status for _, f in cusp_rows], dtype=object))
    return b
