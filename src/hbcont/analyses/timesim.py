"""``timesim`` and ``ramp``: the time-domain steady state at one frequency, and a slow frequency ramp."""
from __future__ import annotations

import numpy as np

from ..branch import Branch
from ..checks import real
from ..config import load_config
from ..errors import ConvergenceError
from ..options import RampOptions, SteadyStateOptions
from ..problem import build_system
from ..timedomain.ramp import ramp as time_ramp
from ..timedomain.steady_state import state_from_hb, steady_state
from ._common import check_option_types, choice, frequency
from .point import solve


def timesim(config, omega: float, *, harmonics: int | None = None, start: str = "rest",
            options=None, name: str = "timesim", progress=None, **overrides) -> Branch:
    """Time-domain steady state at one frequency, as a one-point Branch of kind ``"timesim"``.

    ``start="rest"`` integrates from rest (what the system settles to from
    zero); ``start="hb"`` starts from the smallest-amplitude harmonic-balance
    solution at ``omega`` (faster convergence onto that orbit).  The
    observables are those of the harmonic balance (amplitude, peak, E_k,
    P_in, P_a, P_fluid, balance); the coefficients use the HB ordering
    (:func:`hbcont.timedomain.steady_state.steady_state`).

    Parameters
    ----------
    config : path, dict or Config
        The problem (:func:`hbcont.load_config`; a TOML file, a dict of sections or a Config).
    omega : float
        The frequency (nondimensional encounter frequency for the ship), > 0.
    harmonics : int, optional
        H of the stored coefficients (default ``analysis.harmonics``).
    start : {"rest", "hb"}
        Where the integration starts (default ``"rest"``).
    options : SteadyStateOptions, optional
        Integrator and convergence settings.
    name : str
        Branch name (default ``"timesim"``).
    progress : callable, optional
        ``progress(Progress)`` after every integrated period (task ``"steady-state"``;
        :mod:`hbcont.progress`).
    **overrides
        Other ``[analysis]`` keys.

    Returns
    -------
    Branch
        One point; ``attrs`` hold ``periods``, ``order`` and ``start``.

    Raises
    ------
    InputError
        Bad config or arguments.
    ConvergenceError
        When no steady state is reached (``partial`` is the one-point branch,
        analysed over the last period when one was integrated).

    Examples
    --------
    >>> import hbcont
    >>> from hbcont.options import SteadyStateOptions
    >>> cfg = {"model": "duffing", "duffing": {"damping": 0.2, "cubic": 1.0, "force": 0.3},
    ...        "analysis": {"harmonics": 3, "omega_min": 0.5, "omega_max": 3.0}}
    >>> b = hbcont.timesim(cfg, 1.0, start="hb", options=SteadyStateOptions(tol=1e-6, rtol=1e-8, atol=1e-10))
    >>> b.termination.value, round(float(b.amplitude[0]), 4), round(float(hbcont.solve(cfg, 1.0).amplitude[0]), 4)
    ('reached-end', 0.7027, 0.7028)
    """
    choice("start", start, ("rest", "hb"))
    check_option_types(options=(options, SteadyStateOptions))
    omega = frequency("omega", omega)
    cfg = load_config(config).with_overrides(harmonics=harmonics, **overrides)
    H = cfg.analysis["harmonics"]
    system = build_system(cfg)
    s0 = None
    if start == "hb":
        pts = solve(cfg, omega, stability=False)
        s0 = state_from_hb(system, system.from_coefficients(pts.coefficients[0]), omega)
    res = steady_state(system.model, omega, harmonics=H, initial_state=s0, options=options or SteadyStateOptions(),
                       progress=progress)
    attrs = dict(system.attrs(), message=res.message, periods=res.periods, order=res.order, start=start,
                 config=cfg.text, harmonics=H)
    obs = {k: np.array([float(v)]) for k, v in res.observables.items()}
    b = Branch(name=name, kind="timesim", omega=np.array([float(omega)]),
               coefficients=np.asarray(res.coefficients, dtype=float).reshape(1, -1), arrays=obs, attrs=attrs,
               termination=res.status.termination)
    if not res.success:
        raise ConvergenceError(res.message, partial=b)
    return b


def ramp(config, direction: str = "up", *, rate: float | None = None, name: str | None = None,
         start: str = "hb", options=None, progress=None, **overrides) -> Branch:
    """A slow linear frequency ramp from omega_min to omega_max (or back) in the time domain.

    Starts (``start="hb"``, default) from the harmonic-balance solution at the
    first frequency that continues the linear response (the branch a trace
    from there follows), or (``start="rest"``) from the steady state reached
    from rest — which can be a subharmonic orbit, and then the ramp stops with
    a message (:func:`hbcont.timedomain.ramp.ramp`).

    Parameters
    ----------
    config : path, dict or Config
        The problem (:func:`hbcont.load_config`; a TOML file, a dict of sections or a Config).
    direction : {"up", "down"}
        From ``omega_min`` to ``omega_max``, or back (default ``"up"``).
    rate : float, optional
        |dOmega/dT| per unit of the model's time (default ``RampOptions.rate``, 1e-4).
    name : str, optional
        Branch name (default the kind).
    start : {"hb", "rest"}
        Where the ramp starts (default ``"hb"``).
    options : RampOptions, optional
        Integrator, window and jump-detection settings.
    progress : callable, optional
        ``progress(Progress)`` per forcing cycle (task ``"ramp"``; :mod:`hbcont.progress`).
    **overrides
        ``[analysis]`` keys (``omega_min``, ``omega_max``, ``harmonics``, ...).

    Returns
    -------
    Branch
        Of kind ``"ramp-up"`` / ``"ramp-down"``: the first-harmonic envelope,
        one point per forcing cycle, and the jumps found in it (the physical
        counterpart of a naive sweep).

    Raises
    ------
    InputError
        Bad config or arguments (also a ramp of fewer than 3 forcing cycles).
    ConvergenceError
        When the start does not settle or the integration fails.

    Examples
    --------
    >>> import hbcont
    >>> cfg = {"model": "duffing", "duffing": {"damping": 0.1, "cubic": 1.0, "force": 0.3},
    ...        "analysis": {"harmonics": 1, "omega_min": 1.2, "omega_max": 2.2}}
    >>> up = hbcont.ramp(cfg, "up", rate=0.01)       # a fast ramp drops well past the fold at 1.774
    >>> up.kind, up.jumps.cause.tolist(), bool(up.jumps.omega[0] > 1.774)
    ('ramp-up', ['ramp-drop'], True)
    """
    choice("direction", direction, ("up", "down"))
    choice("start", start, ("rest", "hb"))
    check_option_types(options=(options, RampOptions))
    cfg = load_config(config).with_overrides(**overrides)
    a = cfg.analysis
    opts = options or RampOptions()
    if rate is not None:
        opts = opts.replace(rate=real("rate", rate, "use a ramp rate dOmega/dT > 0"))
    system = build_system(cfg)
    w0, w1 = (a["omega_min"], a["omega_max"]) if direction == "up" else (a["omega_max"], a["omega_min"])
    s0 = None
    if start == "hb":
        pt = solve(cfg, w0, x0=system.initial_guess(w0), stability=False)
        s0 = state_from_hb(system, system.from_coefficients(pt.coefficients[0]), w0)
    res = time_ramp(system.model, w0, w1, initial_state=s0, options=opts, progress=progress)
    attrs = dict(system.attrs(), config=cfg.text)
    b = res.to_branch(name=name or f"ramp-{direction}", attrs=attrs)
    if not res.success:
        raise ConvergenceError(res.message, partial=b)
    return b
