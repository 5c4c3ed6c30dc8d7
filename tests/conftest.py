"""Shared fixtures for the hbcont test suite.

Everything here is computed independently of the library: the paper's
configuration is written out literally (section 7 of Xiong, Xing & Price 2004),
the reference roots of ``cos x cosh x = 1`` come from mpmath (or a plain
scipy root solve on the original equation), quadrature is composite
Gauss–Legendre built here, and TOML is written by a small writer of our own so
that config-error tests do not depend on ``hbcont.config.to_toml``.
"""
from __future__ import annotations

import copy
import math

import numpy as np
import pytest

# --------------------------------------------------------------- the paper's data

#: The paper's ship (section 7): flexible hull with three elastic modes, hardening
#: isolator q = 2, p = 1, wave of length L and amplitude 1 m.
PAPER_CONFIG = {
    "ship": {
        "length": 143.0,
        "breadth": 21.3,
        "draught": 7.5,
        "mass": 2.35e7,
        "EI": 5.43e12,
        "added_mass": 0.0,
        "fluid_damping": 1.9e4,
        "elastic_modes": 3,
        "water_density": 1025.0,
        "gravity": 9.81,
    },
    "equipment": {"mass": 9.6e3, "position": 0.25},
    "isolator": {"stiffness": 1.92e6, "damping": 2.0e3, "p": 1.0, "q": 2.0},
    "wave": {"amplitude": 1.0, "wavelength": 143.0},
    "analysis": {"harmonics": 1, "omega_min": 0.05, "omega_max": 3.0},
}

#: Sentinel for :func:`config_with`: remove the key.
DELETE = object()


def config_with(base=None, **changes):
    """Deep copy of ``base`` (default: the paper's config) with dotted-key changes.

    ``config_with(**{"ship.elastic_modes": 0, "isolator.q": 2.0})``; a value of
    :data:`DELETE` removes the key, a top-level key (``model``) has no dot.
    """
    cfg = copy.deepcopy(PAPER_CONFIG if base is None else base)
    for dotted, value in changes.items():
        section, _, key = dotted.partition(".")
        if not key:
            if value is DELETE:
                cfg.pop(section, None)
            else:
                cfg[section] = value
            continue
        table = cfg.setdefault(section, {})
        if value is DELETE:
            table.pop(key, None)
        else:
            table[key] = value
    return cfg


@pytest.fixture
def paper_config():
    """A fresh deep copy of the paper's configuration dict."""
    return copy.deepcopy(PAPER_CONFIG)


@pytest.fixture(scope="session")
def make_config():
    """Factory: ``make_config(**{"ship.elastic_modes": 0})`` -> modified paper config."""
    return config_with


# --------------------------------------------------------------- TOML writer


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {v!r} as TOML")


def dump_toml(data: dict) -> str:
    """Top-level scalars first, then one ``[section]`` per table (one level deep)."""
    lines = [f"{k} = {_toml_value(v)}" for k, v in data.items() if not isinstance(v, dict)]
    for section, table in data.items():
        if isinstance(table, dict):
            lines.append(f"\n[{section}]")
            lines.extend(f"{k} = {_toml_value(v)}" for k, v in table.items())
    return "\n".join(lines).strip() + "\n"


# --------------------------------------------------------------- bad configs


def _bad_configs():
    """Invalid configurations and the text their one-line error must contain."""
    paper_toml = dump_toml(PAPER_CONFIG)
    return {
        "unknown-key": (config_with(**{"ship.lenght": 143.0}), "ship.lenght"),
        "unknown-section": (config_with(**{"shipp": {"length": 143.0}}), "shipp"),
        "missing-required-key": (config_with(**{"ship.EI": DELETE}), "ship.EI"),
        "missing-section": (config_with(**{"isolator": DELETE}), "isolator."),
        "wrong-type-list": (config_with(**{"equipment.position": [0.25]}), "equipment.position"),
        "string-for-number": (config_with(**{"ship.mass": "2.35e7"}), "ship.mass"),
        "negative-mass": (config_with(**{"equipment.mass": -9.6e3}), "equipment.mass"),
        "negative-fluid-damping": (config_with(**{"ship.fluid_damping": -1.0}), "ship.fluid_damping"),
        "p-zero": (config_with(**{"isolator.p": 0.0}), "isolator.p"),
        "q-negative": (config_with(**{"isolator.q": -1.0}), "isolator.q"),
        "p-above-10": (config_with(**{"isolator.p": 10.5}), "isolator.p"),
        "position-above-1": (config_with(**{"equipment.position": 1.5}), "equipment.position"),
        "position-negative": (config_with(**{"equipment.position": -0.1}), "equipment.position"),
        "omega-min-above-max": (config_with(**{"analysis.omega_min": 3.0, "analysis.omega_max": 1.0}),
                                "analysis.omega_m"),
        "omega-min-equals-max": (config_with(**{"analysis.omega_min": 1.0, "analysis.omega_max": 1.0}),
                                 "analysis.omega_m"),
        "both-wavelength-keys": (config_with(**{"wave.wavelength_over_length": 1.0}), "wave.wavelength"),
        "no-wavelength": (config_with(**{"wave.wavelength": DELETE}), "wave.wavelength"),
        "elastic-modes-non-integer": (config_with(**{"ship.elastic_modes": 3.5}), "ship.elastic_modes"),
        "elastic-modes-negative": (config_with(**{"ship.elastic_modes": -1}), "ship.elastic_modes"),
        "bool-for-number": (config_with(**{"isolator.damping": True}), "isolator.damping"),
        "nan": (config_with(**{"ship.EI": float("nan")}), "ship.EI"),
        "inf": (config_with(**{"wave.amplitude": float("inf")}), "wave.amplitude"),
        "harmonics-zero": (config_with(**{"analysis.harmonics": 0}), "analysis.harmonics"),
        "bad-method": (config_with(**{"analysis.method": "shooting"}), "analysis.method"),
        "paper-method-with-h2": (config_with(**{"analysis.method": "paper", "analysis.harmonics": 2}),
                                 "analysis.method"),
        "bad-model-name": (config_with(**{"model": "boat"}), "model"),
        "model-name-not-a-string": (config_with(**{"model": ["ship"]}), "model"),
        "section-not-a-table": ("ship = 5\n" + dump_toml({k: v for k, v in PAPER_CONFIG.items() if k != "ship"}),
                                "ship"),
        "toml-syntax-error": (paper_toml.replace("length = 143.0", "length = = 143.0"), "TOML"),
        "duplicate-key": (paper_toml.replace("breadth = 21.3", "breadth = 21.3\nbreadth = 22.0"), "TOML"),
        "empty-file": ("", "ship.length"),
        "not-utf8 (an HDF5 file given as config)": (b"\x89HDF\r\n\x1a\n\x00\x00\x00\x00", "config"),
        "missing-file": (None, "config"),
    }


#: name -> (config: dict | TOML text | bytes | None for a missing file, text the error must contain)
BAD_CONFIGS = _bad_configs()


# --------------------------------------------------------------- quadrature


def composite_gauss_legendre(a: float, b: float, panels: int, order: int = 20):
    """Nodes and weights of a composite Gauss–Legendre rule on [a, b]."""
    t, w = np.polynomial.legendre.leggauss(order)
    edges = np.linspace(a, b, panels + 1)
    half = 0.5 * np.diff(edges)
    mid = 0.5 * (edges[:-1] + edges[1:])
    x = (mid[:, None] + half[:, None] * t[None, :]).ravel()
    wt = (half[:, None] * w[None, :]).ravel()
    return x, wt


@pytest.fixture(scope="session")
def gauss():
    """The composite Gauss–Legendre rule as a fixture (a function)."""
    return composite_gauss_legendre


# --------------------------------------------------------------- beam roots


def reference_free_free_roots(count: int) -> np.ndarray:
    """Roots of ``cos x cosh x = 1`` solved on the original equation.

    mpmath (30 digits) when available; otherwise scipy's Newton on
    ``cos x cosh x - 1`` started at (j + 1/2) pi (cosh overflows beyond
    x ~ 710, so the fallback covers the first ~220 roots only).
    """
    try:
        import mpmath
    except ImportError:  # pragma: no cover - mpmath ships with most scientific stacks
        from scipy.optimize import newton

        out = []
        for j in range(1, count + 1):
            x0 = (j + 0.5) * math.pi
            out.append(newton(lambda x: math.cos(x) * math.cosh(x) - 1.0, x0,
                              fprime=lambda x: -math.sin(x) * math.cosh(x) + math.cos(x) * math.sinh(x),
                              tol=1e-15, maxiter=100))
        return np.array(out)
    with mpmath.workdps(30):
        f = lambda x: mpmath.cos(x) * mpmath.cosh(x) - 1  # noqa: E731
        df = lambda x: -mpmath.sin(x) * mpmath.cosh(x) + mpmath.cos(x) * mpmath.sinh(x)  # noqa: E731
        roots = []
        for j in range(1, count + 1):
            # Newton on the original equation; |f| grows like cosh x, so convergence is
            # judged by the Newton step |f/f'| (verify=False skips mpmath's absolute |f| test)
            r = mpmath.findroot(f, (j + 0.5) * mpmath.pi, solver="newton", df=df, verify=False)
            assert abs(f(r) / df(r)) < mpmath.mpf(10) ** -25 * r, f"reference root {j} did not converge"
            roots.append(float(r))
        return np.array(roots)


@pytest.fixture(scope="session")
def ref_roots():
    """The first 300 reference roots (session cache)."""
    return reference_free_free_roots(300)


# --------------------------------------------------------------- models and sweeps


@pytest.fixture
def paper_model(paper_config):
    import hbcont

    return hbcont.build_model(paper_config)


#: The rigid ship with the hardening isolator q = 2, lambda = L: its naive sweeps
#: jump near Omega = 0.61 (up) and 0.33 (down).
RIGID_Q2_CONFIG = config_with(**{"ship.elastic_modes": 0, "isolator.p": 1.0, "isolator.q": 2.0,
                                 "wave.wavelength": 143.0})


@pytest.fixture(scope="session")
def rigid_q2_sweeps():
    """Up and down sweeps (step 0.01) of the rigid q = 2 ship, computed once."""
    import hbcont

    cfg = copy.deepcopy(RIGID_Q2_CONFIG)
    return {d: hbcont.sweep(cfg, d, step=0.01) for d in ("up", "down")}


@pytest.fixture
def rigid_q2_config():
    return copy.deepcopy(RIGID_Q2_CONFIG)
