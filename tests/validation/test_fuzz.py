"""Property-based tests (hypothesis): every input either works or fails with a documented error.

* Config values: any value in any key of a ship or Duffing config (numbers out of range,
  NaN, inf, huge integers, bools, strings, lists, tables, unknown keys) either validates or
  raises :class:`hbcont.InputError` with one line naming the key; never another exception.
* Random small MDOF systems (1-3 DOF, grounded or relative power-law springs and dampers
  with real exponents 0.5..3, cubic springs, H = 1..3) traced by
  :func:`hbcont.continuation.palc.continue_branch` on :class:`MDOFHarmonicBalance`: the run
  reaches the end of the window with a power balance that closes at every point, or stops
  with a documented :class:`~hbcont.errors.Termination`, keeping only true solutions.
* Random Duffing configs and continuation options through ``hbcont.trace`` and
  ``hbcont.sweep``: a branch whose power balance closes, or :class:`ConvergenceError` with
  the partial branch; never an uncaught exception.

Bounded for CI: fixed example counts, ``derandomize=True`` (the same examples on every
run, no example database), no deadline, and no shrinking in the expensive tests (a failure
reports the first failing example).  ``HBCONT_FUZZ_SCALE=10`` multiplies the counts for a
longer local run.
"""
from __future__ import annotations

import math
import os

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, Phase, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import hbcont  # noqa: E402
from hbcont.config import SECTIONS, load_config  # noqa: E402
from hbcont.continuation.palc import continue_branch  # noqa: E402
from hbcont.errors import ConvergenceError, InputError, Termination  # noqa: E402
from hbcont.hb.mdof_residual import MDOFHarmonicBalance  # noqa: E402
from hbcont.models.mdof import Element, MDOFModel  # noqa: E402
from hbcont.models.nonlinear import Cubic, PowerLaw  # noqa: E402
from hbcont.options import ContinuationOptions  # noqa: E402
from hbcont.postprocess.power import mdof_power_flow  # noqa: E402

from conftest import PAPER_CONFIG  # noqa: E402  (tests/ is on sys.path)

SCALE = max(1, int(os.environ.get("HBCONT_FUZZ_SCALE", "1")))

#: example counts (times HBCONT_FUZZ_SCALE)
N_CONFIG = 300 * SCALE
N_MDOF = 30 * SCALE
N_DUFFING_TRACE = 40 * SCALE
N_DUFFING_SWEEP = 25 * SCALE

CHEAP = settings(max_examples=N_CONFIG, deadline=None, derandomize=True, database=None,
                 suppress_health_check=[HealthCheck.too_slow])
EXPENSIVE = dict(deadline=None, derandomize=True, database=None, phases=(Phase.explicit, Phase.generate),
                 suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

#: documented terminations of a run that did not reach the end
FAILED = {t for t in Termination if not t.success}
#: relative power balance (P_in - P_a - P_fluid) / P_in the solver tolerance guarantees
BALANCE_TOL = 1e-7

DUFFING = {"model": "duffing", "duffing": {"mass": 1.0, "damping": 0.04, "stiffness": 1.0, "cubic": 1.0, "force": 0.3},
           "analysis": {"harmonics": 1, "omega_min": 0.5, "omega_max": 3.0}}


# ====================================================================== config values

SPECIAL = [0, -1, 0.0, -0.0, -1e-300, 1e-300, 1e308, -1e308, float("nan"), float("inf"), float("-inf"), True, False,
           10 ** 400, -(10 ** 400), 2 ** 63, "", "1.0", "nan", [], [1.0], {}, {"a": 1}, None, 101, 2000, 2001, 0.5,
           1.0, 10.0, 10.000001, 1e-12, "hbm", "paper", "ship", "duffing"]

values = st.one_of(
    st.sampled_from(SPECIAL),  # twice: the boundary cases are where validators break
    st.sampled_from(SPECIAL),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(),
    st.booleans(),
    st.text(max_size=8),
    st.lists(st.floats(allow_nan=False), max_size=3),
    st.none(),
)


def _base(model):
    if model == "ship":
        return {k: (dict(v) if isinstance(v, dict) else v) for k, v in PAPER_CONFIG.items()}
    return {k: (dict(v) if isinstance(v, dict) else v) for k, v in DUFFING.items()}


@st.composite
def mutated_configs(draw):
    model = draw(st.sampled_from(["ship", "duffing"]))
    cfg = _base(model)
    schema = SECTIONS[model]
    keys = [(s, k) for s, table in schema.items() for k in table] + [(s, "bogus_key") for s in schema]
    changes = draw(st.lists(st.sampled_from(keys), min_size=1, max_size=3, unique=True))
    touched = []
    for section, key in changes:
        how = draw(st.sampled_from(["set", "set", "set", "delete"]))
        if how == "delete":
            cfg[section].pop(key, None)
        else:
            cfg[section][key] = draw(values)
        touched.append(f"{section}.{key}")
    if draw(st.booleans()) and draw(st.booleans()):
        cfg[draw(st.sampled_from(["model", "extra_section", "analysis"]))] = draw(values)
        touched.append("top-level")
    return cfg, touched


@CHEAP
@given(mutated_configs())
def test_any_config_value_validates_or_raises_input_error(case):
    cfg, touched = case
    try:
        c = load_config(cfg)
    except InputError as exc:
        msg = str(exc)
        assert "\n" not in msg, f"not one line: {msg!r}"
        assert isinstance(exc.field, str) and exc.field, f"no field in {msg!r}"
        assert msg.startswith(exc.field), msg
        return
    # accepted: then every value is a finite number in range where the schema says so
    for section, table in c.sections.items():
        for key, value in table.items():
            if isinstance(value, float):
                assert math.isfinite(value), f"{section}.{key} = {value!r} accepted"
    a = c.analysis
    assert 0 < a["omega_min"] < a["omega_max"] and 1 <= a["harmonics"] <= 100


@CHEAP
@given(st.dictionaries(st.sampled_from(["harmonics", "omega_min", "omega_max", "sweep_step", "method", "step", "x"]),
                       values, min_size=1, max_size=3))
def test_any_analysis_override_validates_or_raises_input_error(overrides):
    base = load_config(DUFFING)
    try:
        c = base.with_overrides(**overrides)
    except InputError as exc:
        assert "\n" not in str(exc) and str(exc).startswith("analysis."), str(exc)
        return
    a = c.analysis
    assert 0 < a["omega_min"] < a["omega_max"] and 1 <= a["harmonics"] <= 100


# ====================================================================== random MDOF systems

exponents = st.floats(0.5, 3.0, allow_nan=False)


@st.composite
def mdof_systems(draw):
    n = draw(st.integers(1, 3))
    masses = [draw(st.floats(0.5, 2.0)) for _ in range(n)]
    springs = [draw(st.floats(0.5, 3.0)) for _ in range(n)]
    # a chain: spring i between mass i-1 and mass i, spring 0 to ground (K positive definite)
    K = np.zeros((n, n))
    for i, k in enumerate(springs):
        K[i, i] += k
        if i > 0:
            K[i - 1, i - 1] += k
            K[i - 1, i] -= k
            K[i, i - 1] -= k
    M = np.diag(masses)
    C = draw(st.floats(0.005, 0.05)) * M + draw(st.floats(0.0, 0.02)) * K
    elements = []
    for _ in range(draw(st.integers(1, 3))):
        d = np.zeros(n)
        i = draw(st.integers(0, n - 1))
        d[i] = 1.0
        if i > 0 and draw(st.booleans()):
            d[i - 1] = -1.0  # between two masses
        kind = draw(st.sampled_from(["spring", "damper", "cubic"]))
        if kind == "spring":
            elements.append(Element(PowerLaw(draw(st.floats(0.05, 1.0)), draw(exponents)), tuple(d)))
        elif kind == "damper":
            elements.append(Element(PowerLaw(draw(st.floats(0.005, 0.2)), draw(exponents)), tuple(d), on="velocity"))
        else:
            elements.append(Element(Cubic(draw(st.floats(0.05, 1.0))), tuple(d)))
    force = np.zeros(n)
    force[draw(st.integers(0, n - 1))] = draw(st.floats(0.02, 0.4))
    model = MDOFModel(M=M, C=C, K=K, elements=tuple(elements), force=force, name="fuzz")
    H = draw(st.integers(1, 3))
    lo = draw(st.floats(0.2, 0.6))
    hi = lo + draw(st.floats(0.5, 1.5))
    return model, H, lo, hi


def _describe(model, H, lo, hi):
    els = ", ".join(f"{type(e.law).__name__}({getattr(e.law, 'coefficient', 0):.3g}"
                    f"{', e=%.3g' % e.law.exponent if hasattr(e.law, 'exponent') else ''}) on {e.on} {e.direction}"
                    for e in model.elements)
    return f"{model.ndof} DOF, H={H}, window [{lo:.3g}, {hi:.3g}], elements: {els}"


@settings(max_examples=N_MDOF, **EXPENSIVE)
@given(mdof_systems())
def test_random_mdof_system_closes_power_balance_or_fails_cleanly(case):
    model, H, lo, hi = case
    what = _describe(model, H, lo, hi)
    hb = MDOFHarmonicBalance(model, H)
    with np.errstate(all="ignore"):
        res = continue_branch(hb, hb.initial_guess(lo), lo, hi, options=ContinuationOptions(max_steps=400))
    assert isinstance(res.termination, Termination)
    if res.termination is not Termination.REACHED_END:
        assert res.termination in FAILED and res.message and "\n" not in res.message, (what, res.message)
    else:
        assert res.lam[-1] == pytest.approx(hi, abs=1e-12), what
    assert np.all(np.isfinite(res.x)), what
    for x, w in zip(res.x, res.lam):
        r = hb.residual(x, w)
        assert np.max(np.abs(r)) <= 1e-8 * max(1.0, np.max(np.abs(x))), f"{what}: |R| = {np.max(np.abs(r)):.1e} at {w}"
        pf = mdof_power_flow(hb, x, w)
        scale = max(abs(pf["P_in"]), abs(pf["P_a"]) + abs(pf["P_fluid"]), 1e-300)
        gap = abs(pf["P_in"] - pf["P_a"] - pf["P_fluid"]) / scale
        assert gap < BALANCE_TOL, f"{what}: power balance {gap:.1e} at Omega = {w:.6g}"
        # a passive system: power flows in and is dissipated
        assert pf["P_in"] >= -1e-12 * scale and pf["P_fluid"] >= -1e-12 * scale, (what, w, pf)


# ====================================================================== Duffing through the API


@st.composite
def duffing_configs(draw):
    cfg = {"model": "duffing",
           "duffing": {"mass": draw(st.floats(0.5, 2.0)), "damping": draw(st.floats(0.005, 0.3)),
                       "stiffness": draw(st.floats(0.5, 2.0)), "cubic": draw(st.floats(-0.3, 2.0)),
                       "force": draw(st.floats(0.01, 0.6))},
           "analysis": {"harmonics": draw(st.integers(1, 3))}}
    lo = draw(st.floats(0.2, 1.0))
    cfg["analysis"].update(omega_min=lo, omega_max=lo + draw(st.floats(0.3, 2.5)))
    return cfg


continuation_options = st.builds(
    lambda ds_max, max_steps, corrector, predictor: ContinuationOptions(
        ds0=min(0.01, ds_max), ds_max=ds_max, max_steps=max_steps, corrector=corrector, predictor=predictor),
    st.floats(0.005, 0.2), st.integers(5, 600), st.sampled_from(["keller", "moore-penrose"]),
    st.sampled_from(["tangent", "secant"]))


def _check_branch(b, cfg, what):
    assert isinstance(b, hbcont.Branch)
    assert len(b.omega) == len(b.coefficients) == len(b.balance), what
    if len(b):
        assert np.all(np.isfinite(b.coefficients)), what
        worst = float(np.max(np.abs(b.balance)))
        assert worst < BALANCE_TOL, f"{what}: power balance {worst:.1e}"
        a = cfg["analysis"]
        assert np.all(b.omega >= a["omega_min"] - 1e-9) and np.all(b.omega <= a["omega_max"] + 1e-9), what


@settings(max_examples=N_DUFFING_TRACE, **EXPENSIVE)
@given(duffing_configs(), continuation_options, st.booleans(), st.sampled_from(["up", "down"]))
def test_duffing_trace_succeeds_or_raises_convergence_error(cfg, opts, stability, direction):
    what = f"trace({cfg}, {opts.to_dict()}, stability={stability}, direction={direction})"
    try:
        with np.errstate(all="ignore"):
            b = hbcont.trace(cfg, options=opts, stability=stability, direction=direction)
    except ConvergenceError as exc:
        p = exc.partial
        assert p is not None and p.termination in {t.value for t in FAILED}, what
        assert str(exc) and "\n" not in str(exc), what
        _check_branch(p, cfg, what)
        return
    assert b.termination == "reached-end", what
    _check_branch(b, cfg, what)
    # the branch ends on the window edge (the far one, or the start side when the branch turns
    # back and leaves there: see test_reliability.py::test_trace_that_turns_back_is_not_reported_as_reaching_the_end)
    a = cfg["analysis"]
    assert min(abs(b.omega[-1] - a["omega_min"]), abs(b.omega[-1] - a["omega_max"])) < 1e-12, what
    if stability:
        assert b.stable is not None and len(b.stable) == len(b), what


@settings(max_examples=N_DUFFING_SWEEP, **EXPENSIVE)
@given(duffing_configs(), st.sampled_from(["up", "down"]), st.floats(0.01, 0.2))
def test_duffing_sweep_succeeds_or_raises_convergence_error(cfg, direction, step):
    what = f"sweep({cfg}, {direction!r}, step={step})"
    try:
        with np.errstate(all="ignore"):
            b = hbcont.sweep(cfg, direction, step=step, stability=False)
    except ConvergenceError as exc:
        p = exc.partial
        assert p is not None and p.termination in {t.value for t in FAILED}, what
        assert str(exc) and "\n" not in str(exc), what
        _check_branch(p, cfg, what)
        return
    assert b.termination == "reached-end", what
    _check_branch(b, cfg, what)
