"""Continuation through grazing points of laws with exponent < 1, checked independently.

* A one-DOF oscillator with a q = 0.5 spring (c = 0.2, F = 1) has a grazing point at
  Omega_g ~ 0.43544 at H = 7 (two zero crossings become six: the third harmonic pushes a pair
  of extrema through zero).  The branch passes through it, the grazing point is located and its
  two bracketing points (|s| < 1e-9, one on each side) are inserted; the orbits there and at
  0.03 and 0.02 from it agree with the exact periodic orbit (shooting: Newton on the period
  map of the time-domain equations) to the truncation error of H = 7, measured as its
  distance to H = 15.  Next to the grazing point the symmetric orbit is unstable (shooting's
  largest multiplier ~ 1.7): direct integration to a steady state there goes to a
  symmetry-broken orbit, so the check is by shooting.
* The paper's ship with q = 0.5 (rigid; flexible at H = 5 and 7) and p = q = 0.5 (flexible,
  H = 7) traced over the whole window: reached-end, every point an exact solution, no gap in
  Omega beyond what the step control allows, power balance closing, the grazing points
  located and listed.  The flexible cases are ``slow`` (about 30 s each on an idle core).
* Fuzzing: random one- and two-DOF systems with exponents in (0.1, 1) traced at H = 3..7 with
  the grazing monitors: no uncaught exception, no silent gap.
"""
from __future__ import annotations

import numpy as np
import pytest

import hbcont
from hbcont.continuation.palc import continue_branch
from hbcont.errors import Termination
from hbcont.hb.mdof_residual import MDOFHarmonicBalance
from hbcont.models.mdof import Element, MDOFModel, power_law_oscillator
from hbcont.models.nonlinear import PowerLaw
from hbcont.options import ContinuationOptions, NewtonOptions
from hbcont.postprocess.grazing import grazing_table
from hbcont.solvers.newton import newton
from hbcont.stability.exact_orbit import shooting

from conftest import config_with, dump_toml  # (tests/ is on sys.path)

OMEGA_G = 0.43544           # the H = 7 grazing point of the one-DOF case, to 1e-5


@pytest.fixture(scope="module")
def sdof():
    m = power_law_oscillator(damping=0.2, stiffness=1.0, k_nl=1.0, q=0.5, force=1.0)
    hb = MDOFHarmonicBalance(m, 7)
    res = continue_branch(hb, hb.initial_guess(0.40), 0.40, 0.47, options=ContinuationOptions(),
                          monitors=hb.grazing_monitors())
    return m, hb, res


def test_one_dof_branch_crosses_and_locates_its_grazing_point(sdof):
    _, hb, res = sdof
    assert res.termination is Termination.REACHED_END, res.message
    (e,) = res.grazing
    assert e.status == "located" and (e.count_before, e.count_after) == (2, 6)
    assert abs(e.omega - OMEGA_G) < 1e-5
    assert abs(e.lo[2]) < 1e-9 and abs(e.hi[2]) < 1e-9 and np.sign(e.lo[2]) != np.sign(e.hi[2])
    for x, w, _ in (e.lo, e.hi):                       # the bracket points are points of the branch
        assert np.any((res.lam == w) & np.all(res.x == x, axis=1))
    assert max(np.abs(hb.residual(x, w)).max() for x, w in zip(res.x, res.lam)) < 1e-10


@pytest.mark.parametrize("where", ["-0.03", "lo", "hi", "+0.02"])
def test_one_dof_orbits_agree_with_shooting_to_the_truncation_error(sdof, where):
    model, hb7, res = sdof
    e = res.grazing[0]
    if where in ("lo", "hi"):
        x7, w = getattr(e, where)[:2]
    else:
        w = e.omega + float(where)
        i = int(np.argmin(np.abs(res.lam - w)))
        x7 = newton(lambda z: hb7.linearize(z, w, False)[:2], res.x[i], NewtonOptions(max_iter=40)).x
    hb15 = MDOFHarmonicBalance(model, 15)
    n15 = newton(lambda z: hb15.linearize(z, w, False)[:2], np.pad(x7, (0, 16)), NewtonOptions(max_iter=40))
    assert n15.converged
    exact = shooting(hb15, n15.x, w)
    assert exact.status.name == "CONVERGED", exact.message
    c = np.ravel(exact.coefficients)
    err7, err15 = np.abs(np.pad(x7, (0, 16)) - c).max(), np.abs(n15.x - c).max()
    truncation = np.abs(np.pad(x7, (0, 16)) - n15.x).max()
    # measured (idle or not): err7 1.7e-3 .. 3.2e-3, err15 / err7 <= 0.09, err7 / truncation <= 1.09
    assert err7 <= 1.25 * truncation and err15 <= 0.2 * err7, (w, err7, err15, truncation)
    assert truncation < 5e-3


SHIP_CASES = [
    pytest.param(dict(elastic_modes=0, p=1.0, q=0.5), 7, id="rigid-q0.5-H7"),
    pytest.param(dict(elastic_modes=3, p=1.0, q=0.5), 5, id="flexible-q0.5-H5", marks=pytest.mark.slow),
    pytest.param(dict(elastic_modes=3, p=1.0, q=0.5), 7, id="flexible-q0.5-H7", marks=pytest.mark.slow),
    pytest.param(dict(elastic_modes=3, p=0.5, q=0.5), 7, id="flexible-p0.5-q0.5-H7", marks=pytest.mark.slow),
]


def _ship_config(tmp_path, case):
    path = tmp_path / "ship.toml"
    path.write_text(dump_toml(config_with(**{"ship.elastic_modes": case["elastic_modes"], "isolator.p": case["p"],
                                             "isolator.q": case["q"], "analysis.ds_max": 0.08})))
    return path


@pytest.mark.parametrize("case,H", SHIP_CASES)
def test_paper_ship_with_softening_laws_traces_the_whole_window(tmp_path, case, H):
    path = _ship_config(tmp_path, case)
    b = hbcont.trace(path, harmonics=H, stability=False)
    assert b.attrs["counters"]["points"] > 0
    system = hbcont.problem.build_system(hbcont.config.load_config(path).with_overrides(harmonics=H))
    assert "reached the end" in b.attrs["message"] or "closed" in b.attrs["message"], b.attrs["message"]
    assert b.omega.min() == pytest.approx(0.05) and b.omega.max() == pytest.approx(3.0)
    assert max(np.abs(system.residual(x, w)).max() for x, w in zip(b.coefficients, b.omega)) < 1e-9
    assert np.abs(b.balance).max() < 1e-8
    # no gap: consecutive points are at most ds_max apart in Omega (relative step 0.08, Omega <= 3)
    assert np.abs(np.diff(b.omega)).max() <= 0.08 * 3.0
    t = grazing_table(b)
    assert len(t) >= 2 and set(t.status) <= {"located", "bracketed"}
    located = np.asarray(t.index)[np.asarray(t.status) == "located"]
    assert located.size >= 2 and np.all(b.arrays["grazing"][located]) and np.all(b.arrays["grazing"][located + 1])
    # at a grazing point: both inserted points, or one of them at a near-triple zero (no extremum on the other side)
    s = np.abs(b.arrays["grazing_margin"])
    assert np.all(np.minimum(s[located].min(axis=1), s[located + 1].min(axis=1)) < 1e-9)


hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, Phase, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


@st.composite
def softening_systems(draw):
    n = draw(st.integers(1, 2))
    k = [draw(st.floats(0.5, 2.0)) for _ in range(n)]
    K = np.diag(k) if n == 1 else np.array([[k[0] + k[1], -k[1]], [-k[1], k[1]]])
    M = np.eye(n)
    C = draw(st.floats(0.02, 0.2)) * M
    elements = []
    for i in range(n):
        on = draw(st.sampled_from(["displacement", "velocity"]))
        coef = draw(st.floats(0.1, 1.0)) if on == "displacement" else draw(st.floats(0.01, 0.2))
        elements.append(Element(PowerLaw(coef, draw(st.floats(0.1, 0.99))), tuple(np.eye(n)[i]), on=on))
    force = np.zeros(n)
    force[0] = draw(st.floats(0.1, 1.0))
    model = MDOFModel(M=M, C=C, K=K, elements=tuple(elements), force=force, name="fuzz-softening")
    return model, draw(st.integers(3, 7)), draw(st.floats(0.2, 0.5))


@settings(max_examples=8, deadline=None, derandomize=True, database=None, phases=(Phase.explicit, Phase.generate),
          suppress_health_check=[HealthCheck.too_slow])
@given(softening_systems())
def test_random_softening_systems_cross_grazing_points_or_say_why_not(case):
    model, H, lo = case
    hi = lo + 1.0
    hb = MDOFHarmonicBalance(model, H)
    with np.errstate(all="ignore"):
        res = continue_branch(hb, hb.initial_guess(lo), lo, hi, options=ContinuationOptions(max_steps=400),
                              monitors=hb.grazing_monitors())
    what = f"{[(e.law.exponent, e.on) for e in model.elements]}, H = {H}, [{lo:.3g}, {hi:.3g}]: {res.message}"
    if res.termination is not Termination.REACHED_END:       # never silent: a one-line message
        assert not res.termination.success and res.message and "\n" not in res.message, what
    assert all(e.status in ("located", "bracketed") for e in res.grazing), what
    for x, w in zip(res.x, res.lam):
        assert np.abs(hb.residual(x, w)).max() <= 1e-8 * max(1.0, np.abs(x).max()), what
