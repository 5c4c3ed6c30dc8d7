"""The config keys: for every model, its sections, and for every key its type, allowed range, default.

These tables are the contract of design.md section 4.1 / 4.2b (documented in ``docs/usage.md``);
:mod:`hbcont.config` validates a TOML document against them.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

from .limits import MAX_ELASTIC_MODES, MAX_EXPONENT, MAX_HARMONICS, MAX_PERIOD
from .mdof_keys import MDOF_SECTION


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


def _outputs_ok(v) -> bool:
    """A non-empty list of distinct DOF indices >= 0 or DOF names (their range is checked with the model)."""
    ok = isinstance(v, (list, tuple)) and len(v) > 0 and len(set(map(str, v))) == len(v)
    return ok and all((isinstance(i, int) and not isinstance(i, bool) and i >= 0) or (isinstance(i, str) and i)
                      for i in v)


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
    "max_angle": _num("use an angle in (0, 90) degrees (largest turn of the tangent per step; a Jenkins element's "
                      "slip onset is a corner of the response curve: 45)", lambda v: 0 < v < 90),
    "outputs": Key(list, "use a list of DOF indices (integers >= 0) or DOF names (MDOF models)", _outputs_ok),
}


SECTIONS = {
    "ship": {"ship": SHIP_KEYS, "equipment": EQUIPMENT_KEYS, "isolator": ISOLATOR_KEYS,
             "wave": WAVE_KEYS, "analysis": ANALYSIS_KEYS},
    "duffing": {"duffing": DUFFING_KEYS, "analysis": ANALYSIS_KEYS},
    "two-dof": {"two-dof": TWO_DOF_KEYS, "analysis": ANALYSIS_KEYS},
    # your own system: matrices, elements and reduction, validated by hbcont.mdof_keys
    "mdof": {"mdof": MDOF_SECTION, "analysis": ANALYSIS_KEYS},
}


MODELS = tuple(SECTIONS)
