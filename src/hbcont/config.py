"""TOML configuration -> validated model and analysis settings.

The keys are the contract of design.md section 4.1/4.2b (documented in
``docs/usage.md``).  Everything is checked before any computation: unknown
sections or keys, missing required keys, wrong types and non-physical values
raise :class:`hbcont.errors.InputError` with one line naming the key, the
value and what is allowed.
"""
from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from .checks import integer, real
from .errors import InputError
from .limits import MAX_ELASTIC_MODES, MAX_EXPONENT, MAX_HARMONICS, MAX_PERIOD

# --------------------------------------------------------------- validators


@dataclass(frozen=True)
class Key:
    """One config key: its type, its allowed range (as text and as a test), default."""

    kind: type
    allowed: str
    test: Callable[[Any], bool] = lambda v: True
    default: Any = None
    required: bool = False


def _num(allowed, test, default=None, required=False):
    return Key(float, allowed, test, default, required)


def _gt0(unit, default=None, required=False):
    return _num(f"use a number > 0 ({unit})", lambda v: v > 0, default, required)


def _ge0(unit, default=None, required=False):
    return _num(f"use a number >= 0 ({unit})", lambda v: v >= 0, default, required)


def _exponent(default=None, required=False):
    return _num(f"use an exponent with 0 < value <= {MAX_EXPONENT:g}", lambda v: 0 < v <= MAX_EXPONENT, default,
                required)


SHIP_KEYS = {
    "length": _gt0("m, waterline length L", required=True),
    "breadth": _gt0("m, beam B", required=True),
    "draught": _gt0("m, draught d", required=True),
    "mass": _gt0("kg, displacement M_b", required=True),
    "EI": _gt0("N m^2, bending stiffness", required=True),
    "added_mass": _ge0("kg/m, added mass per length rho_a", default=0.0),
    "fluid_damping": _ge0("N s/m^2, fluid damping per length b", required=True),
    "elastic_modes": Key(int, f"use an integer from 0 (rigid ship) to {MAX_ELASTIC_MODES}",
                         lambda v: 0 <= v <= MAX_ELASTIC_MODES, 3),
    "water_density": _gt0("kg/m^3", default=1025.0),
    "gravity": _gt0("m/s^2", default=9.81),
}
EQUIPMENT_KEYS = {
    "mass": _gt0("kg, equipment mass M", required=True),
    "position": _num("use a fraction x_c/L in [0, 1]", lambda v: 0 <= v <= 1, required=True),
}
ISOLATOR_KEYS = {
    "stiffness": _gt0("N/m^q, isolator stiffness K", required=True),
    "damping": _ge0("N (s/m)^p, isolator damping C", required=True),
    "p": _exponent(required=True),
    "q": _exponent(required=True),
}
WAVE_KEYS = {
    "amplitude": _gt0("m, wave amplitude a", required=True),
    "wavelength": _gt0("m"),
    "wavelength_over_length": _gt0("wavelength / ship length"),
}
DUFFING_KEYS = {
    "mass": _gt0("mass m", default=1.0),
    "damping": _ge0("viscous damping c", required=True),
    "stiffness": _gt0("linear stiffness k", default=1.0),
    "cubic": _num("use a finite number (cubic stiffness k3; negative softens)", lambda v: True, required=True),
    "force": _num("use a finite number (forcing amplitude F)", lambda v: True, required=True),
}
TWO_DOF_KEYS = {
    "m1": _gt0("mass 1", default=1.0), "m2": _gt0("mass 2", default=1.0),
    "c1": _ge0("damper mass 1 to ground", default=0.02), "c2": _ge0("damper between the masses", default=0.02),
    "k1": _gt0("spring mass 1 to ground", default=1.0), "k2": _gt0("spring between the masses", default=1.0),
    "cubic": _num("use a finite number (cubic spring k3 x1^3, mass 1 to ground)", lambda v: True, required=True),
    "force1": _num("use a finite number (force amplitude on mass 1)", lambda v: True, default=0.1),
    "force2": _num("use a finite number (force amplitude on mass 2)", lambda v: True, default=0.0),
}
ANALYSIS_KEYS = {
    "harmonics": Key(int, f"use an integer from 1 to {MAX_HARMONICS}", lambda v: 1 <= v <= MAX_HARMONICS, 1),
    "period": Key(int, f"use an integer n from 1 to {MAX_PERIOD} (orbits of period n 2 pi / Omega)",
                  lambda v: 1 <= v <= MAX_PERIOD, 1),
    "omega_min": _gt0("nondimensional frequency", required=True),
    "omega_max": _gt0("nondimensional frequency", required=True),
    "sweep_step": _gt0("frequency step of naive sweeps", default=0.005),
    "method": Key(str, 'use "hbm" (harmonic balance) or "paper" (the closed-form first harmonic)',
                  lambda v: v in ("hbm", "paper"), "hbm"),
    "max_steps": Key(int, "use an integer from 1 to 10^7 (continuation step budget)", lambda v: 1 <= v <= 10 ** 7),
    "ds_max": _num("use a number in (0, 10] (largest relative continuation step)", lambda v: 0 < v <= 10),
}
SECTIONS = {
    "ship": {"ship": SHIP_KEYS, "equipment": EQUIPMENT_KEYS, "isolator": ISOLATOR_KEYS,
             "wave": WAVE_KEYS, "analysis": ANALYSIS_KEYS},
    "duffing": {"duffing": DUFFING_KEYS, "analysis": ANALYSIS_KEYS},
    "two-dof": {"two-dof": TWO_DOF_KEYS, "analysis": ANALYSIS_KEYS},
}
MODELS = tuple(SECTIONS)


def _check_value(name: str, key: Key, value):
    if key.kind is float:
        value = real(name, value, key.allowed)
    elif key.kind is int:
        value = integer(name, value, key.allowed)
    elif key.kind is str:
        if not isinstance(value, str):
            raise InputError(name, value, f"expected a string; {key.allowed}")
    if not key.test(value):
        raise InputError(name, value, key.allowed)
    return value


def _section(data: dict, section: str, keys: dict) -> dict:
    raw = data.get(section, {})
    if not isinstance(raw, dict):
        raise InputError(section, raw, f"[{section}] must be a table of keys")
    for k in raw:
        if k not in keys:
            raise InputError(f"{section}.{k}", raw[k], f"unknown key; known keys of [{section}] are {sorted(keys)}")
    out = {}
    for k, spec in keys.items():
        name = f"{section}.{k}"
        if k in raw:
            out[k] = _check_value(name, spec, raw[k])
        elif spec.required:
            raise InputError(name, "missing", f"this key is required ({spec.allowed})")
        elif spec.default is not None:
            out[k] = spec.default
    return out


# --------------------------------------------------------------- the config


@dataclass(frozen=True)
class Config:
    """A validated configuration.

    Build it with :func:`load_config` (a path, a dict or a Config),
    :func:`parse_config` (a dict) or :func:`config_from_text` (TOML text).

    Attributes
    ----------
    model : str
        ``"ship"`` (the paper's model, default), ``"duffing"`` or ``"two-dof"``.
    sections : dict
        Section name -> dict of validated values, defaults filled in (SI units
        for the ship, design.md section 4.1; ``wave.wavelength_over_length`` is
        converted to ``wave.wavelength`` in metres).
    text : str
        The TOML that produced it (stored in HDF5 files; regenerated by
        :func:`to_toml` for a config built from a dict).
    source : str
        Where it came from (a path, ``"<dict>"`` or ``"<text>"``), for messages.
    raw : dict
        The parsed document before validation (what the copies start from).

    Examples
    --------
    >>> import hbcont
    >>> cfg = hbcont.load_config("studies/examples/duffing.toml")
    >>> cfg.model, cfg.analysis["harmonics"], cfg.sections["duffing"]["damping"]
    ('duffing', 5, 0.04)
    """

    model: str
    sections: dict
    text: str = ""
    source: str = "<dict>"
    raw: dict = field(default_factory=dict, repr=False)

    @property
    def analysis(self) -> dict:
        """The validated ``[analysis]`` section (harmonics, omega_min, omega_max, sweep_step, method, ...)."""
        return self.sections["analysis"]

    def with_overrides(self, **analysis) -> "Config":
        """A copy with ``[analysis]`` keys replaced (validated; None means keep).

        Parameters
        ----------
        **analysis
            ``[analysis]`` key -> new value (``harmonics=7``, ``omega_max=2.0``, ...);
            None values are ignored.

        Returns
        -------
        Config
            ``self`` when nothing changes, else a new config whose ``text`` is
            regenerated from the changed dict (:func:`to_toml`).

        Raises
        ------
        InputError
            An unknown key or a value that is not allowed.

        Examples
        --------
        >>> import hbcont
        >>> cfg = hbcont.load_config("studies/examples/duffing.toml")
        >>> cfg.with_overrides(harmonics=3, omega_max=None).analysis["harmonics"]
        3
        """
        changes = {k: v for k, v in analysis.items() if v is not None}
        if not changes:
            return self
        raw = {s: dict(v) if isinstance(v, dict) else v for s, v in self.raw.items()}
        raw.setdefault("analysis", {}).update(changes)
        return parse_config(raw, source=self.source)

    def set_value(self, dotted: str, value) -> "Config":
        """A copy with any key ``section.key`` of the config replaced (validated).

        Used for parameter studies and fold curves (``isolator.damping``,
        ``wave.amplitude``, ``duffing.damping``, ...).

        Parameters
        ----------
        dotted : str
            The key as ``section.key``; it must belong to this config's model.
        value : object
            The new value, in the key's units (SI for the ship).

        Returns
        -------
        Config
            A new config (its ``text`` regenerated by :func:`to_toml`).

        Raises
        ------
        InputError
            An unknown key, or a value that is not allowed for it.

        Examples
        --------
        >>> import hbcont
        >>> cfg = hbcont.load_config("studies/examples/duffing.toml")
        >>> cfg.set_value("duffing.damping", 0.1).sections["duffing"]["damping"]
        0.1
        """
        section, _, key = dotted.partition(".")
        if section not in SECTIONS[self.model] or key not in SECTIONS[self.model][section]:
            known = [f"{s}.{k}" for s, ks in SECTIONS[self.model].items() for k in ks]
            raise InputError("param", dotted, f"use a config key section.key; known keys are {known}")
        raw = {s: dict(v) if isinstance(v, dict) else v for s, v in self.raw.items()}
        raw.setdefault(section, {})[key] = value
        return parse_config(raw, source=self.source)


def parse_config(data: dict, *, text: str = "", source: str = "<dict>") -> Config:
    """Validate a parsed TOML document (a dict) into a :class:`Config`.

    Every section and key is checked before any computation: unknown sections or
    keys, missing required keys, wrong types and non-physical values are rejected
    (the keys of design.md section 4.1/4.2b, documented in ``docs/usage.md``).

    Parameters
    ----------
    data : dict
        Top-level ``model`` (default ``"ship"``) and one dict per section.
    text : str, optional
        The TOML text the dict was read from (default: generated by :func:`to_toml`).
    source : str
        Where the document came from, for messages (default ``"<dict>"``).

    Returns
    -------
    Config

    Raises
    ------
    InputError
        One line naming the first offending key, its value and what is allowed
        (also for ``omega_min >= omega_max``, both or neither of
        ``wave.wavelength``/``wave.wavelength_over_length``, and ``method = "paper"``
        outside the ship or with ``harmonics != 1``).

    Examples
    --------
    >>> from hbcont.config import parse_config
    >>> from hbcont.errors import InputError
    >>> try:
    ...     parse_config({"model": "duffing", "duffing": {"damping": -1.0, "cubic": 1.0, "force": 0.3},
    ...                   "analysis": {"omega_min": 0.5, "omega_max": 3.0}})
    ... except InputError as exc:
    ...     print(exc)
    duffing.damping: -1.0 is not allowed; use a number >= 0 (viscous damping c)
    """
    if not isinstance(data, dict):
        raise InputError("config", type(data).__name__, "expected a table of sections")
    model = data.get("model", "ship")
    if not isinstance(model, str) or model not in SECTIONS:
        raise InputError("model", model, f"use one of {list(MODELS)}")
    schema = SECTIONS[model]
    for s in data:
        if s != "model" and s not in schema:
            raise InputError(s, "section" if isinstance(data[s], dict) else data[s],
                             f"unknown section or key; model {model!r} takes sections {sorted(schema)}")
    sections = {name: _section(data, name, keys) for name, keys in schema.items()}
    text = text or to_toml(data)
    a = sections["analysis"]
    if a["omega_min"] >= a["omega_max"]:
        raise InputError("analysis.omega_min", a["omega_min"],
                         f"must be below analysis.omega_max = {a['omega_max']}")
    if a["harmonics"] < a["period"]:
        raise InputError("analysis.harmonics", a["harmonics"],
                         f"a period-{a['period']} orbit needs harmonics >= period = {a['period']} (harmonics count "
                         f"multiples of Omega / {a['period']})")
    if model != "ship" and a["method"] == "paper":
        raise InputError("analysis.method", "paper", "the paper's closed form exists for the ship model only")
    if model == "ship":
        w = sections["wave"]
        has = [k for k in ("wavelength", "wavelength_over_length") if k in w]
        if len(has) != 1:
            raise InputError("wave.wavelength", "missing" if not has else "both given",
                             "give exactly one of wave.wavelength (m) or wave.wavelength_over_length")
        if "wavelength_over_length" in w:
            w["wavelength"] = w.pop("wavelength_over_length") * sections["ship"]["length"]
        if a["method"] == "paper" and a["harmonics"] != 1:
            raise InputError("analysis.method", "paper", "the paper's closed form has harmonics = 1 only")
    return Config(model, sections, text, source, data)


def config_from_text(text: str, source: str = "<text>") -> Config:
    """Parse and validate TOML text (as stored in HDF5 files).

    Parameters
    ----------
    text : str
        A TOML config.
    source : str
        Where the text came from, for messages (default ``"<text>"``).

    Returns
    -------
    Config
        With ``text`` kept verbatim.

    Raises
    ------
    InputError
        A TOML syntax error, or any of the errors of :func:`parse_config`.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError("config", source, f"TOML syntax error: {exc}") from None
    return parse_config(data, text=text, source=source)


def load_config(source) -> Config:
    """Load a config from a path, a parsed dict, or a :class:`Config`.

    Parameters
    ----------
    source : str, Path, dict or Config
        A TOML file (UTF-8), a dict of sections (as :func:`parse_config` takes), or
        a Config (returned unchanged).

    Returns
    -------
    Config

    Raises
    ------
    InputError
        A missing or non-UTF-8 file, a TOML syntax error, another type of
        ``source``, or any of the errors of :func:`parse_config`.
    """
    if isinstance(source, Config):
        return source
    if isinstance(source, dict):
        return parse_config(source)
    if not isinstance(source, (str, Path)):
        raise InputError("config", type(source).__name__, "give a path to a TOML file, a dict of sections or a Config")
    path = Path(source)
    if not path.is_file():
        raise InputError("config", str(source), "no such file; give the path of a TOML config")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise InputError("config", str(path), "not a UTF-8 text file; give a TOML config") from None
    return config_from_text(text, str(path))


def to_toml(data: dict) -> str:
    """Write a config dict (top-level scalars and one level of tables) as TOML.

    Parameters
    ----------
    data : dict
        Top-level scalars (``model``) and section tables of scalars (bool, str,
        int, float).

    Returns
    -------
    str
        TOML text ending in a newline; floats are written with ``repr`` (exact
        round trip).

    Examples
    --------
    >>> from hbcont.config import to_toml
    >>> print(to_toml({"model": "duffing", "duffing": {"damping": 0.1}}))
    model = "duffing"
    <BLANKLINE>
    [duffing]
    damping = 0.1
    <BLANKLINE>
    """

    def value(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
        if isinstance(v, float):
            return repr(v)
        return str(v)

    lines = [f"{k} = {value(v)}" for k, v in data.items() if not isinstance(v, dict)]
    for section, table in data.items():
        if isinstance(table, dict):
            lines.append(f"\n[{section}]")
            lines.extend(f"{k} = {value(v)}" for k, v in table.items())
    return "\n".join(lines).strip() + "\n"
