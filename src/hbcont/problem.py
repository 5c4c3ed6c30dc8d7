"""Config -> model -> one :class:`System`: the problem every analysis works on.

:func:`build_model` turns a validated config into the model it describes (the
paper's ship, a Duffing oscillator, the two-DOF chain); :func:`build_system`
wraps the model's harmonic-balance residual (:mod:`hbcont.hb`) in a
:class:`System`, which adds what a branch stores about each solution (power
flow, peak, the model's scales) and implements the protocol of
:class:`hbcont._typing.System` that the drivers in :mod:`hbcont.analyses`
and the algorithms below them rely on.  The choice of residual and of
observables is made here, once, from the config's model; nothing downstream
looks at classes.
"""
from __future__ import annotations

from .checks import check, count
from .config import load_config
from .config_keys import SECTIONS
from .errors import InputError
from .limits import MAX_TIME_SAMPLES
from .hb.first_harmonic import PaperFirstHarmonic
from .hb.mdof_residual import MDOFHarmonicBalance
from .hb.ship_residual import ShipHarmonicBalance
from .models.mdof import duffing, two_dof
from .models.ship import EquipmentParameters, IsolatorParameters, ShipModel, ShipParameters, WaveParameters
from .options import QUADRATURES, HBOptions
from .postprocess.mdof_orbit import MDOF_ORBITS
from .postprocess.power import mdof_observables, ship_observables
from .postprocess.ship_orbit import SHIP_ORBITS
from .system import System


def build_model(config):
    """The model a config describes.

    Parameters
    ----------
    config : path, dict or Config
        Anything :func:`hbcont.config.load_config` accepts.

    Returns
    -------
    ShipModel or MDOFModel
        ``model = "ship"``: the paper's model in nondimensional form (eqs. 10–12);
        ``"duffing"`` and ``"two-dof"``: :mod:`hbcont.models.mdof`.

    Raises
    ------
    InputError
        An invalid config (one line naming the key).

    Examples
    --------
    >>> import hbcont
    >>> model = hbcont.build_model("studies/examples/duffing.toml")
    >>> model.name, model.ndof, float(model.C[0, 0])
    ('duffing', 1, 0.04)
    """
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
                 quadrature: str = "auto", options: HBOptions | None = None) -> "System":
    """The residual system (unknowns, R, Jacobians, observables) for a config.

    Parameters
    ----------
    config : path, dict or Config
    method : {"hbm", "paper"}, optional
        Default ``analysis.method``.  ``"hbm"``: the multi-harmonic balance
        (:mod:`hbcont.hb.ship_residual`, :mod:`hbcont.hb.mdof_residual`);
        ``"paper"``: the paper's closed-form first harmonic (ship, H = 1 only).
    time_samples : int, optional
        N of the AFT grid (``HBOptions.time_samples``).
    quadrature : {"auto", "uniform", "zero-crossing"}
        ``HBOptions.quadrature``.
    options : HBOptions, optional
        All discretisation settings (``time_samples`` and ``quadrature`` override it).

    Returns
    -------
    System

    Examples
    --------
    >>> import hbcont
    >>> s = hbcont.build_system({"model": "duffing", "duffing": {"damping": 0.04, "cubic": 1.0, "force": 0.3},
    ...                          "analysis": {"harmonics": 3, "omega_min": 0.5, "omega_max": 3.0}})
    >>> s.n_unknowns, s.harmonics
    (7, 3)
    """
    cfg = load_config(config)
    opts = _hb_options(options, time_samples, quadrature)
    model = build_model(cfg)
    H = cfg.analysis["harmonics"]
    n = cfg.analysis["period"]
    method = method or cfg.analysis["method"]
    if method not in ("hbm", "paper"):
        raise InputError("method", method, 'use "hbm" or "paper"')
    if cfg.model == "ship" and method == "paper":
        if H != 1 or n != 1:
            raise InputError("analysis.method", "paper", "the paper's closed form has harmonics = 1 and period = 1 only")
        return System(PaperFirstHarmonic(model), ship_observables, _ship_attrs, SHIP_ORBITS)
    return system_of_model(model, H, period=n, options=opts)


def system_of_model(model, harmonics: int, *, period: int = 1, options: HBOptions | None = None) -> "System":
    """The multi-harmonic :class:`System` of a model built in code rather than from a config.

    Parameters
    ----------
    model : ShipModel or MDOFModel
        E.g. an :class:`~hbcont.models.mdof.MDOFModel` with any nonlinear laws of
        :mod:`hbcont.models.nonlinear`.
    harmonics : int
        H, harmonics of Omega / period.
    period : int
        n of period-n orbits (default 1).
    options : HBOptions, optional

    Returns
    -------
    System

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.models.mdof import Element, MDOFModel
    >>> from hbcont.models.nonlinear import Polynomial
    >>> escape = MDOFModel(M=[[1.0]], C=[[0.1]], K=[[1.0]], elements=(Element(Polynomial(((2, -1.0),)), (1.0,)),),
    ...                    force=np.array([-0.06j]), name="escape")
    >>> system_of_model(escape, 8, period=2).n_unknowns
    17
    """
    opts = _hb_options(options, None, "auto")
    if isinstance(model, ShipModel):
        return System(ShipHarmonicBalance(model, harmonics, options=opts, period=period), ship_observables, _ship_attrs,
                      SHIP_ORBITS)
    return System(MDOFHarmonicBalance(model, harmonics, options=opts, period=period), mdof_observables, _mdof_attrs,
                  MDOF_ORBITS)


def _hb_options(options, time_samples, quadrature) -> HBOptions:
    if options is not None and not isinstance(options, HBOptions):
        raise InputError("options", type(options).__name__, "pass a hbcont.options.HBOptions")
    opts = options or HBOptions()
    if time_samples is not None:
        count("time_samples", time_samples, 1)
        check("time_samples", time_samples, time_samples <= MAX_TIME_SAMPLES, f"use at most {MAX_TIME_SAMPLES}")
        opts = opts.replace(time_samples=int(time_samples))
    check("quadrature", quadrature, quadrature in QUADRATURES, f"use one of {list(QUADRATURES)}")
    if quadrature != "auto":
        opts = opts.replace(quadrature=quadrature)
    return opts


def _ship_attrs(model) -> dict:
    return {"p": model.p, "q": model.q, "Omega0": model.Omega0, "power_scale": model.power_scale, "model": "ship"}


def _mdof_attrs(model) -> dict:
    return {"model": model.name, "Omega0": 1.0, "power_scale": 1.0}


__all__ = ["build_model", "build_system", "system_of_model", "System"]
