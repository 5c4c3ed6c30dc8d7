"""Period doubling and the period-2 branch born there, against shooting and time integration.

The escape equation x'' + 0.1 x' + x - x^2 = 0.06 sin(Omega t) (Thompson 1989; a quadratic
spring, so its orbits have no half-wave symmetry and can double their period) at H = 8:

* the period doubling that the branch's stability locates has, by shooting on the equation of
  motion (independent of the harmonic balance's Floquet analysis), a multiplier at -1;
* the branch switched onto there, in the doubled formulation, holds an orbit that a direct time
  integration started on it keeps for hundreds of periods as a period-2 attractor, with the same
  Fourier coefficients;
* the multipliers of the real system come real or in conjugate pairs, and their product obeys
  Liouville's formula exp(-c T).
"""
from __future__ import annotations

import numpy as np
import pytest

from hbcont.analyses.switch import switch_halves
from hbcont.continuation.palc import continue_branch
from hbcont.models.mdof import Element, MDOFModel
from hbcont.models.nonlinear import Polynomial
from hbcont.options import ContinuationOptions, NewtonOptions, SwitchOptions
from hbcont.problem import system_of_model
from hbcont.solvers.newton import newton
from hbcont.stability.branch import branch_stability
from hbcont.stability.exact_orbit import floquet_multipliers_shooting
from hbcont.timedomain import (SteadyStateOptions, SteadyStateStatus, as_ode, fourier_coefficients, frequency_field,
                               integrate, ivp_settings, state_from_hb, steady_state)

DAMPING = 0.1
H = 8
WINDOW = (0.4, 1.2)


def escape_model():
    return MDOFModel(M=[[1.0]], C=[[DAMPING]], K=[[1.0]], elements=(Element(Polynomial(((2, -1.0),)), (1.0,)),),
                     force=np.array([-0.06j]), name="escape", dof_names=("x",))


@pytest.fixture(scope="module")
def primary():
    system = system_of_model(escape_model(), H)
    res = continue_branch(system, system.initial_guess(WINDOW[1]), WINDOW[1], WINDOW[0])
    stab = branch_stability(system, list(res.lam), list(res.x), [i for i, _ in res.folds])
    return system, res, stab


def _period_doublings(stab):
    return [b for b in stab.bifurcations if b["kind"] == "period-doubling"]


def test_the_located_period_doubling_has_a_multiplier_at_minus_one_by_shooting(primary):
    system, _, stab = primary
    pds = _period_doublings(stab)
    assert len(pds) == 1 and pds[0]["status"] == "located"
    b = pds[0]
    mu = floquet_multipliers_shooting(system, b["x"], b["lam"])
    assert np.min(np.abs(mu + 1.0)) < 1e-6, mu
    assert 0.6 < b["lam"] < 0.8


def test_multipliers_are_real_or_conjugate_and_obey_liouville(primary):
    _, res, stab = primary
    T = 2 * np.pi / np.asarray(res.lam)
    mus = stab.multipliers[:len(res.lam)]
    assert np.allclose(np.prod(mus, axis=1), np.exp(-DAMPING * T), rtol=1e-8, atol=0)
    for mu in mus:                                  # real, or a conjugate pair
        assert np.all(mu.imag == 0.0) or abs(mu[0] - np.conj(mu[1])) < 1e-12 * abs(mu[0])


@pytest.fixture(scope="module")
def period_2(primary):
    system, res, stab = primary
    b = _period_doublings(stab)[0]
    i = b["index"]
    doubled = system_of_model(escape_model(), 2 * H, period=2)
    out = switch_halves(doubled, [res.x[i - 1], b["x"], res.x[i]], [res.lam[i - 1], b["lam"], res.lam[i]], H, 2,
                        WINDOW, ContinuationOptions(), SwitchOptions())
    return doubled, out, b


def test_one_half_is_traced_and_rejoins_the_primary_branch(period_2):
    _, out, b = period_2
    assert "piece_starts" not in out.counters or out.counters["piece_starts"] == [0]
    assert out.lam[0] == pytest.approx(b["lam"], abs=1e-12)
    assert "rejoined the branch it doubled from" in out.message
    assert WINDOW[0] < out.lam[-1] < b["lam"]


def test_the_period_2_orbit_is_what_a_time_integration_keeps(period_2):
    doubled, out, _ = period_2
    W = 0.69
    j = int(np.argmin(np.abs(np.asarray(out.lam) - W)))
    sol = newton(lambda z: doubled.linearize(z, W, False)[:2], out.x[j], NewtonOptions(max_iter=30))
    assert sol.converged
    model = escape_model()
    ode = as_ode(model)
    r = steady_state(model, W, harmonics=H, initial_state=state_from_hb(doubled.res, sol.x, W),
                     options=SteadyStateOptions(max_periods=600, tol=1e-9))
    assert r.status is SteadyStateStatus.SUBHARMONIC and r.order == 2      # kept it, for hundreds of periods
    N, P = 512, 2 * np.pi / W                                             # sample the two periods it repeats over
    grid = r.periods * P + np.arange(2 * N + 1) / N * P
    run = integrate(frequency_field(ode, W), (grid[0], grid[-1]), r.state, ivp_settings(ode, "DOP853", 1e-11, 1e-13,
                                                                                          np.inf), t_eval=grid)
    assert run.success
    td = fourier_coefficients(ode.output(run.samples[:, :2 * N]), 2 * H).ravel()
    hb = sol.x
    sub = np.abs(hb[1::4]) + np.abs(hb[2::4])               # harmonics 1, 3, 5, ... of Omega / 2
    assert np.max(sub) > 0.05 * np.max(np.abs(hb))          # a genuine subharmonic
    shift = np.where(np.arange(hb.size) % 4 == 1, -1.0, 1.0) * np.where(np.arange(hb.size) % 4 == 2, -1.0, 1.0)
    err = min(np.max(np.abs(td - hb)), np.max(np.abs(td - shift * hb)))   # the orbit or its shift by T
    assert err < 1e-5 * np.max(np.abs(hb)), err
