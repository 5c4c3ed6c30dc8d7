"""Period-n harmonic balance (analysis.period): orbits of period n 2 pi / Omega in harmonics of Omega / n.

References are independent of the harmonic balance: the rigid ship (p = 1, q = 2) started from
rest settles, by direct time integration, on an orbit that repeats every two forcing periods at
Omega = 0.40 and every three at Omega = 0.46 (issue 14); its Fourier coefficients over the n
periods are the reference of the period-n solution, and shooting over nT gives its Floquet
multipliers.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import hbcont
from hbcont.options import NewtonOptions, StabilityOptions
from hbcont.solvers.newton import newton
from hbcont.stability import shooting
from hbcont.stability.multipliers import point_multipliers
from hbcont.timedomain import (SteadyStateOptions, SteadyStateStatus, as_ode, fourier_coefficients, frequency_field,
                               integrate, ivp_settings, steady_state)

REPO = Path(__file__).resolve().parents[2]
RIGID = REPO / "studies" / "stability" / "cases" / "rigid_p1_q2.toml"
DUFFING = REPO / "studies" / "examples" / "duffing.toml"


def test_the_period_2_formulation_holds_the_period_1_orbits_exactly():
    """A period-1 orbit is a period-2 one with even harmonics only: lifted to 2H it solves the period-2 residual."""
    cfg = hbcont.load_config(RIGID).with_overrides(harmonics=4)
    one = hbcont.solve(cfg, 0.9, stability=False)
    two_sys = hbcont.build_system(cfg.with_overrides(harmonics=8, period=2))
    x1 = one.coefficients[0]
    x2 = np.zeros(2 * 8 + 1)
    x2[0] = x1[0]
    x2[3::4], x2[4::4] = x1[1::2], x1[2::2]            # harmonic k of Omega is harmonic 2k of Omega / 2
    r = two_sys.residual(x2, 0.9)
    assert np.max(np.abs(r)) < 1e-13 * np.max(np.abs(x2))
    b2 = hbcont.Branch.from_solutions(two_sys, [0.9], [x2], name="p2", kind="points")
    for key in ("amplitude", "peak", "E_k", "P_in", "P_a", "P_fluid"):
        assert b2.arrays[key][0] == pytest.approx(one.arrays[key][0], rel=1e-11), key
    assert b2.subharmonic_amplitude[0] == 0.0
    assert b2.attrs["period"] == 2


# (n, Omega, the harmonic counts of the convergence check: 3, 5 and 7 times Omega)
CASES = {2: (0.40, (6, 10, 14)), 3: (0.46, (9, 15, 21))}


@pytest.fixture(scope="module", params=sorted(CASES), ids=lambda n: f"period-{n}")
def rigid_period_n(request):
    """The rigid ship's period-n attractor from rest, sampled over its n periods."""
    n = request.param
    W = CASES[n][0]
    cfg = hbcont.load_config(RIGID)
    model = hbcont.build_model(cfg)
    r = steady_state(model, W, harmonics=3, options=SteadyStateOptions(max_periods=3000, tol=1e-9))
    ode = as_ode(model)
    N, P = 512, 2.0 * np.pi / W
    grid = r.periods * P + np.arange(n * N + 1) / N * P
    run = integrate(frequency_field(ode, W), (grid[0], grid[-1]), r.state, ivp_settings(ode, "DOP853", 1e-11, 1e-13,
                                                                                          np.inf),
                    kinks=ode.kinks, t_eval=grid)
    assert run.success
    return cfg, n, W, r, ode.output(run.samples[:, :n * N]), ode.observables(grid[:n * N], run.samples[:, :n * N], W,
                                                                           np.zeros(3))


def _period_n(cfg, n, W, samples, H):
    system = hbcont.build_system(cfg.with_overrides(harmonics=H, period=n))
    ref = fourier_coefficients(samples, H).ravel()
    sol = newton(lambda z: system.linearize(z, W, False)[:2], ref, NewtonOptions(max_iter=50))
    assert sol.converged
    return system, sol.x, ref


def test_rigid_ship_period_n_orbit_equals_time_integration(rigid_period_n):
    cfg, n, W, r, samples, td = rigid_period_n
    assert r.status is SteadyStateStatus.SUBHARMONIC and r.order == n
    errors = []
    for H in CASES[n][1]:
        system, x, ref = _period_n(cfg, n, W, samples, H)
        errors.append(np.max(np.abs(x - ref)) / np.max(np.abs(ref)))
    assert errors[-1] < 1e-6 and errors[0] > errors[1] > errors[2], errors
    b = hbcont.Branch.from_solutions(system, [W], [x], name=f"p{n}", kind="points")
    assert abs(b.balance[0]) < 1e-10                               # the power balance over nT
    assert b.subharmonic_amplitude[0] > 0.5 * b.amplitude[0]       # a genuine subharmonic
    # the time-averaged input power over the n periods, from the time domain
    assert b.P_in[0] == pytest.approx(td["P_in"], rel=1e-5)


def test_rigid_ship_period_n_multipliers_equal_shooting_over_n_periods(rigid_period_n):
    cfg, n, W, r, samples, _ = rigid_period_n
    system, x, _ = _period_n(cfg, n, W, samples, CASES[n][1][-1])
    sh = shooting(system, x, W)
    assert sh.converged and sh.period == pytest.approx(n * 2 * np.pi / W)
    mu = point_multipliers(system, x, W, StabilityOptions())
    assert abs(np.max(np.abs(mu)) - np.max(np.abs(sh.multipliers))) < 1e-6
    assert np.max(np.abs(mu)) < 1.0                                 # stable, as the time integration found


@pytest.mark.parametrize("overrides,field", [({"period": 0}, "analysis.period"), ({"period": 1.5}, "analysis.period"),
                                             ({"period": 3, "harmonics": 2}, "analysis.harmonics")])
def test_bad_period_is_one_line_input_error(overrides, field):
    with pytest.raises(hbcont.InputError) as info:
        hbcont.load_config(DUFFING).with_overrides(**overrides)
    assert str(info.value).startswith(field) and "\n" not in str(info.value)
