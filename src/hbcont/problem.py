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

import numpy as np

from .checks import check, count
from .config import Config, load_config, parse_config
from .config_keys import SECTIONS
from .errors import InputError
from .limits import MAX_FREQUENCY, MAX_TIME_SAMPLES, MIN_FREQUENCY
from .hb.first_harmonic import PaperFirstHarmonic
from .hb.mdof_residual import MDOFHarmonicBalance
from .hb.ship_residual import ShipHarmonicBalance
from .models.mdof import duffing, two_dof
from .models.mdof_input import mdof_model, with_outputs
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
        ``"duffing"`` and ``"two-dof"``: :mod:`hbcont.models.mdof`; ``"mdof"``: the user's
        matrices and elements (:mod:`hbcont.models.mdof_input`), reduced by Craig–Bampton
        onto the element DOFs when large.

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
    outputs = cfg.analysis.get("outputs")
    if cfg.model == "ship":
        check("analysis.outputs", outputs, outputs is None, "outputs select DOFs of MDOF models; the ship stores "
              "its own quantities")
        return ShipModel.from_parameters(
            ShipParameters(**s["ship"]), EquipmentParameters(**s["equipment"]),
            IsolatorParameters(**s["isolator"]), WaveParameters(**s["wave"]))
    if cfg.model == "duffing":
        return with_outputs(duffing(**s["duffing"]), outputs)
    if cfg.model == "two-dof":
        t = dict(s["two-dof"])
        return with_outputs(two_dof(k3=t.pop("cubic"), force=(t.pop("force1"), t.pop("force2")), **t), outputs)
    if cfg.model == "mdof":
        return mdof_model(s["mdof"], outputs)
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
    quadrature : {"auto", "uniform", "zero-crossing", "closed-form"}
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


class MDOFSystem(Config):
    """Your own system from Python: ``M y'' + C y' + K y + sum_e c_e f_e(u_e) = Re(force e^{i Omega t})``.

    A :class:`~hbcont.config.Config` of ``model = "mdof"`` built from arrays, accepted
    wherever a config is (``trace``, ``sweep``, ``solve``, ``fold_curves``, ``timesim``,
    ``build_system``; as ``[study] base`` of :func:`hbcont.study`) with the results of the same
    system written in TOML.  The values are validated as the TOML keys of ``[mdof]`` are
    (``docs/usage.md``, section 3.5).

    Parameters
    ----------
    M, C, K : (n, n) arrays, scipy.sparse matrices or file names
        Mass, damping and stiffness (M, K symmetric; C may be None with ``rayleigh`` or
        ``modal_damping``, or for no viscous damping).
    elements : sequence of dict
        One table per element, as ``[[mdof.element]]``: ``law`` (a name of
        :data:`hbcont.mdof_keys.LAWS` or any object with vectorised ``force(u)`` and
        ``derivative(u)``), ``dof``/``between``/``direction``, ``on`` and the law's parameters.
    force : (n,) array_like
        Complex forcing amplitude per DOF (or a dict {DOF: amplitude}).
    rayleigh : (alpha, beta), optional
        ``C = alpha M + beta K`` instead of C.
    modal_damping : float or sequence of float, optional
        Modal damping ratios instead of C.
    reduction : dict, optional
        ``{"method": "auto" | "none" | "craig-bampton", "modes": 20, "static_load": True}``.
    dof_names : sequence of str, optional
    force_scale : float
        Multiplies ``force`` (default 1; a handy study parameter ``mdof.force_scale``).
    **analysis
        ``[analysis]`` keys (``harmonics``, ``omega_min``, ``omega_max``, ``period``, ``outputs``, ...);
        the frequency window may also be given later, as keywords of ``trace`` or ``sweep``.

    Raises
    ------
    InputError
        Any invalid value (one line naming the key, as for a TOML config).

    Examples
    --------
    >>> import numpy as np, hbcont
    >>> sys = hbcont.MDOFSystem([[1.0]], [[0.04]], [[1.0]], [{"law": "cubic", "dof": 0, "coefficient": 1.0}],
    ...                         [0.3], harmonics=3)
    >>> b = hbcont.trace(sys, omega_min=0.5, omega_max=3.0, stability=False)
    >>> len(b.folds)
    2
    """

    def __init__(self, M, C, K, elements, force, *, rayleigh=None, modal_damping=None, reduction=None,
                 dof_names=None, force_scale: float = 1.0, **analysis):
        table = {"M": M, "K": K, "force": force, "element": list(elements), "force_scale": force_scale}
        for key, value in (("C", C), ("rayleigh", rayleigh), ("modal_damping", modal_damping),
                           ("reduction", reduction), ("dof_names", dof_names)):
            if value is not None:
                table[key] = list(value) if key == "rayleigh" else value
        data = {"model": "mdof", "mdof": table, "analysis": dict(analysis)}
        # the window may come later (trace(system, omega_min=..., omega_max=...)): validate with placeholders
        window = {"omega_min": analysis.get("omega_min", MIN_FREQUENCY),
                  "omega_max": analysis.get("omega_max", MAX_FREQUENCY)}
        cfg = parse_config(dict(data, analysis=dict(analysis, **window)), source="<MDOFSystem>")
        Config.__init__(self, cfg.model, cfg.sections, cfg.text, cfg.source, data)

    def with_overrides(self, **analysis) -> Config:
        """The complete config with ``[analysis]`` keys given or replaced (the window must be known by now).

        Parameters
        ----------
        **analysis
            ``[analysis]`` key -> value (None: keep).

        Returns
        -------
        Config

        Raises
        ------
        InputError
            A missing frequency window or any invalid value.
        """
        raw = dict(self.raw, analysis=dict(self.raw["analysis"]))
        raw["analysis"].update({k: v for k, v in analysis.items() if v is not None})
        return parse_config(raw, source=self.source)

    def __repr__(self) -> str:
        s = self.sections["mdof"]
        return f"MDOFSystem({s['n']} DOFs, {len(s['elements'])} element(s))"


__all__ = ["build_model", "build_system", "system_of_model", "System", "MDOFSystem"]
