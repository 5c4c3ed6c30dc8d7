"""Time-domain validation: direct integration against exact and harmonic-balance solutions.

* the linear ship (p = q = 1): the time-domain steady state equals the exact
  complex solution of the modal equations, built here independently;
* the Duffing oscillator: time-domain Fourier coefficients equal the H = 7
  harmonic balance;
* the paper's ship with the hardening isolator q = 2: H = 7 agrees with the
  time domain in Delta_1 and E_k (design target 0.5 %), and the error falls with H;
* the steady-state detector converges, and fails cleanly on a short budget;
* a slow ramp up on the rigid q = 2 ship jumps just past the fold found by
  continuation, and a faster ramp jumps later.

Measured values (for the docs): see the assertion messages.  The module
takes about 15 s on one idle core.
"""
from __future__ import annotations

import copy

import numpy as np
import pytest

import hbcont
from hbcont.errors import InputError
from hbcont.hb.basis import HarmonicBasis
from hbcont.hb.mdof_residual import MDOFHarmonicBalance
from hbcont.hb.ship_residual import ShipHarmonicBalance
from hbcont.models import IsolatorParameters, ShipModel, ShipParameters
from hbcont.models.mdof import duffing, power_law_oscillator
from hbcont.options import NewtonOptions
from hbcont.postprocess.power import mdof_power_flow, ship_power_flow
from hbcont.solvers.newton import newton
from hbcont.timedomain import (MDOFODE, RampOptions, ShipODE, SteadyStateOptions, SteadyStateStatus,
                               fourier_coefficients, ramp, state_from_hb, steady_state)

# --------------------------------------------------------------- helpers


def exact_linear(model, Omega):
    """(Delta_1, q_n1) of the linear modal equations (p = q = 1) by a dense complex solve.

    Unknowns [Z, q_0 .. q_N]; f = (1 + 2 i eta Omega) Delta, Delta = Z - sum W_n q_n:
    -Omega^2 Z + f = 0 and (Xi_n^2 - Omega^2 + i 2 xi_n Xi_n Omega) q_n - gamma_n W_n f = gQ_n.
    """
    N = model.n_modes
    c = 1.0 + 2j * model.eta * Omega
    d = np.concatenate([[1.0], -model.Wc])
    A = np.zeros((N + 1, N + 1), dtype=complex)
    rhs = np.zeros(N + 1, dtype=complex)
    A[0] = c * d
    A[0, 0] += -Omega ** 2
    A[1:] = -(model.gamma * model.Wc)[:, None] * c * d[None, :]
    A[1 + np.arange(N), 1 + np.arange(N)] += model.Xi ** 2 - Omega ** 2 + 1j * model.two_zeta_Xi * Omega
    rhs[1:] = model.wave_force(Omega)
    u = np.linalg.solve(A, rhs)
    return complex(d @ u), u[1:]


def linear_state(model, Omega, delta1, q1):
    """T = 0 state of u(T) = Re(U e^{i Omega T}) for Delta and the modal coordinates."""
    return np.concatenate([[delta1.real, (1j * Omega * delta1).real], q1.real, (1j * Omega * q1).real])


def solve_hb(residual, Omega, x0):
    res = newton(lambda x: residual.linearize(x, Omega, need_lambda=False)[:2], x0, NewtonOptions(),
                 residual=lambda x: residual.residual(x, Omega))
    assert res.converged, f"HB Newton failed at Omega = {Omega}: {res.message}"
    return res.x


def ship_hb(model, H, Omega):
    """Converged H-harmonic ship solution from the lifted first-harmonic starts."""
    r = ShipHarmonicBalance(model, H)
    for x0 in r.candidate_starts(Omega):
        res = newton(lambda x: r.linearize(x, Omega, need_lambda=False)[:2], x0, NewtonOptions(),
                     residual=lambda x: r.residual(x, Omega))
        if res.converged:
            return r, res.x
    raise AssertionError(f"no HB solution at Omega = {Omega}, H = {H}")


def rigid_q2():
    return ShipModel.from_parameters(ship=ShipParameters(elastic_modes=0), isolator=IsolatorParameters(q=2.0))


# --------------------------------------------------------------- equations


def test_ship_vector_field_is_vectorised_and_jacobian_matches_finite_differences():
    m = ShipModel.from_parameters(isolator=IsolatorParameters(q=2.0, p=1.5))
    ode = ShipODE(m)
    rng = np.random.default_rng(1)
    S = rng.normal(size=(ode.size, 5))
    load = rng.normal(size=ode.n_load)
    cols = np.stack([ode.rhs(S[:, i], load) for i in range(5)], axis=1)
    np.testing.assert_allclose(ode.rhs(S, load), cols, rtol=0, atol=1e-15)
    s = S[:, 0]
    eps = 1e-6
    fd = np.stack([(ode.rhs(s + eps * e, load) - ode.rhs(s - eps * e, load)) / (2 * eps) for e in np.eye(ode.size)],
                  axis=1)
    assert ode.has_jacobian
    np.testing.assert_allclose(ode.jacobian(s), fd, rtol=0, atol=1e-8)
    # z'' = -f: the equipment acceleration, Delta'' + sum W_n q_n'', is minus the isolator force
    ds = ode.rhs(s, load)
    n = ode.n_modes
    assert abs(ds[1] + m.Wc @ ds[2 + n:] + ode.isolator_force(s[0], s[1])) < 1e-14
    assert not ShipODE(ShipModel.from_parameters(isolator=IsolatorParameters(p=0.5))).has_jacobian


def test_mdof_jacobian_and_zero_argument_of_sublinear_law():
    md = power_law_oscillator(c_nl=0.05, p=0.5)
    ode = MDOFODE(md)
    assert not ode.has_jacobian and ode.kinks.shape == (2, 2)
    # PowerLaw.force(0) is nan for exponents < 1; the vector field must stay finite at rest
    assert np.all(np.isfinite(ode.rhs(np.zeros(2), np.zeros(1))))
    ode = MDOFODE(duffing())
    assert ode.has_jacobian and ode.kinks.shape == (0, 2)
    s = np.array([0.3, -0.7])
    eps = 1e-7
    fd = np.stack([(ode.rhs(s + eps * e, np.zeros(1)) - ode.rhs(s - eps * e, np.zeros(1))) / (2 * eps)
                   for e in np.eye(2)], axis=1)
    np.testing.assert_allclose(ode.jacobian(s), fd, rtol=0, atol=1e-8)


def test_fourier_coefficients_follow_the_hb_ordering():
    b = HarmonicBasis(4, 64)
    x = np.array([0.1, 1.0, -0.5, 0.2, 0.3, 0.0, -0.05, 0.01, 0.02])
    u = b.inverse(x)
    np.testing.assert_allclose(fourier_coefficients(u, 4), x, atol=1e-14)
    np.testing.assert_allclose(fourier_coefficients(np.stack([u, 2 * u]), 4), np.stack([x, 2 * x]), atol=1e-14)


def test_state_from_hb_lies_on_the_hb_orbit():
    m = ShipModel.from_parameters(isolator=IsolatorParameters(q=2.0))
    Omega = 0.9
    r, x = ship_hb(m, 3, Omega)
    s = state_from_hb(r, x, Omega)
    basis = HarmonicBasis(3)
    assert abs(s[0] - basis.synthesis(0.0) @ x) < 1e-15
    assert abs(s[1] - Omega * (basis.synthesis(0.0) @ (basis.D @ x))) < 1e-15
    _, F = r.to_harmonics(x, Omega)
    q = m.modal_response(Omega, F)
    np.testing.assert_allclose(s[2:2 + m.n_modes], q.sum(axis=0).real, atol=1e-15)


# --------------------------------------------------------------- steady states


@pytest.mark.parametrize("modes", [3, 0], ids=["flexible", "rigid"])
@pytest.mark.parametrize("Omega", [0.3, 0.9, 1.6])
def test_linear_ship_steady_state_is_exact(modes, Omega):
    m = ShipModel.from_parameters(ship=ShipParameters(elastic_modes=modes), isolator=IsolatorParameters(q=1.0))
    d1, q1 = exact_linear(m, Omega)
    res = steady_state(m, Omega, harmonics=3, initial_state=linear_state(m, Omega, d1, q1),
                       options=SteadyStateOptions(max_periods=400))
    assert res.success, res.message
    got = complex(res.coefficients[1], -res.coefficients[2])
    err = abs(got - d1) / abs(d1)
    assert err <= 1e-6, f"Omega = {Omega}, {modes} elastic modes: Delta_1 {got} vs exact {d1} (rel. {err:.1e})"
    # a linear isolator has no higher harmonics
    assert np.max(np.abs(res.coefficients[3:])) <= 1e-6 * abs(d1)
    assert abs(res.observables["balance"]) <= 1e-6


def test_linear_rigid_ship_from_rest_reaches_the_exact_solution():
    m = ShipModel.from_parameters(ship=ShipParameters(elastic_modes=0), isolator=IsolatorParameters(q=1.0))
    Omega = 0.3
    res = steady_state(m, Omega, harmonics=1, options=SteadyStateOptions(max_periods=600))
    assert res.success and res.order == 1, res.message
    d1, _ = exact_linear(m, Omega)
    got = complex(res.coefficients[1], -res.coefficients[2])
    assert abs(got - d1) <= 1e-6 * abs(d1), f"from rest: {got} vs exact {d1}"


def test_duffing_time_domain_equals_harmonic_balance():
    md = duffing()
    Omega = 1.0
    r = MDOFHarmonicBalance(md, 7)
    x = solve_hb(r, Omega, r.initial_guess(Omega))
    res = steady_state(md, Omega, harmonics=7)
    assert res.success, res.message
    err = np.max(np.abs(res.coefficients - x))
    assert err <= 1e-6, f"Duffing H=7 vs time domain: max coefficient difference {err:.2e}"
    hb_power = mdof_power_flow(r, x, Omega)
    for key in ("P_in", "P_a", "P_fluid"):
        assert abs(res.observables[key] - hb_power[key]) <= 1e-6 * abs(hb_power["P_in"]), key
    assert abs(res.observables["amplitude"] - np.hypot(x[1], x[2])) <= 1e-6


@pytest.mark.parametrize("Omega", [0.9, 1.6])
def test_paper_ship_q2_harmonic_balance_converges_to_time_domain(Omega):
    m = ShipModel.from_parameters(isolator=IsolatorParameters(q=2.0))
    r1, x1 = ship_hb(m, 1, Omega)
    # start from the first-harmonic solution, so the reference does not depend on H = 7
    res = steady_state(m, Omega, harmonics=7, initial_state=state_from_hb(r1, x1, Omega),
                       options=SteadyStateOptions(max_periods=1500))
    assert res.success, res.message
    td = res.observables
    errors = {}
    for H in (1, 3, 5, 7):
        r, x = ship_hb(m, H, Omega)
        hb = ship_power_flow(m, Omega, *r.to_harmonics(x, Omega))
        errors[H] = (hb["amplitude"] / td["amplitude"] - 1.0, hb["E_k"] / td["E_k"] - 1.0)
    report = ", ".join(f"H={H}: dDelta1={a:+.2e} dE_k={e:+.2e}" for H, (a, e) in errors.items())
    assert abs(errors[7][0]) <= 5e-3 and abs(errors[7][1]) <= 5e-3, f"Omega = {Omega}: {report}"
    # the multi-harmonic balance improves on the paper's first harmonic (E_k: 1e-6 -> 1e-8)
    assert abs(errors[7][1]) <= 0.1 * abs(errors[1][1]), f"Omega = {Omega}: {report}"
    assert abs(td["balance"]) <= 1e-6, f"time-domain power balance {td['balance']:.1e}"


def test_steady_state_detector_converges_and_fails_cleanly():
    md = duffing()
    ok = steady_state(md, 1.0, harmonics=3)
    assert ok.status is SteadyStateStatus.CONVERGED and ok.success and ok.order == 1
    assert np.all(ok.changes[-2:] <= ok.options.tol) and ok.changes[-3] > ok.options.tol
    short = steady_state(md, 1.0, harmonics=3, options=SteadyStateOptions(max_periods=2))
    assert short.status is SteadyStateStatus.MAX_PERIODS and not short.success
    assert short.periods == 3 and short.changes.size == 2
    assert "not steady after 2 periods" in short.message and "max_periods" in short.message
    # the last period is still analysed
    assert np.isfinite(short.observables["amplitude"]) and short.T.size == short.options.samples


def test_invalid_input_raises():
    md = duffing()
    with pytest.raises(InputError, match="omega"):
        steady_state(md, -1.0)
    with pytest.raises(InputError, match="initial_state"):
        steady_state(md, 1.0, initial_state=np.zeros(3))
    with pytest.raises(InputError, match="method"):
        SteadyStateOptions(method="Euler")
    with pytest.raises(InputError, match="rate"):
        RampOptions(rate=0.0)
    with pytest.raises(InputError, match="omega_end"):
        ramp(md, 1.0, 1.0)


# --------------------------------------------------------------- ramps


@pytest.fixture(scope="module")
def rigid_fold_and_start(rigid_q2_config_module):
    """Upper fold of the rigid q = 2 ship (continuation, H = 3) and the upper-branch state at 0.55."""
    branch = hbcont.trace(rigid_q2_config_module, harmonics=3, omega_min=0.2, omega_max=1.0, stability=False)
    fold = float(np.max(branch.folds.omega))
    m = rigid_q2()
    r = ShipHarmonicBalance(m, 3)
    Omega = 0.55
    near = np.flatnonzero(np.abs(branch.omega - Omega) < 0.02)
    x = solve_hb(r, Omega, branch.coefficients[near[np.argmax(branch.amplitude[near])]])
    return fold, state_from_hb(r, x, Omega)


@pytest.fixture(scope="module")
def rigid_q2_config_module():
    from conftest import RIGID_Q2_CONFIG

    return copy.deepcopy(RIGID_Q2_CONFIG)


def test_ramp_up_jumps_just_past_the_fold(rigid_fold_and_start):
    fold, s0 = rigid_fold_and_start
    assert 0.60 < fold < 0.62
    delays = {}
    for rate in (1e-4, 3e-4):
        res = ramp(rigid_q2(), 0.55, 0.68, initial_state=s0, options=RampOptions(rate=rate))
        assert res.success, res.message
        assert len(res.jumps) == 1, f"rate {rate}: jumps {list(res.jumps.rows())}"
        j = next(res.jumps.rows())
        assert j["kind"] == "drop"
        np.testing.assert_allclose(j["resolution"], rate * 2 * np.pi / j["omega"], rtol=0.01)
        assert j["amplitude_before"] > 0.4 and j["amplitude_after"] < 0.2
        # the slow passage delays the jump past the fold, by a few hundredths at most
        delays[rate] = j["omega"] - fold
        assert 0.0 < delays[rate] < 0.02, f"rate {rate}: jump at {j['omega']:.4f}, fold at {fold:.4f}"
        assert fold - 2 * j["resolution"] <= j["omega_before"] <= j["omega"]
    # a slower ramp jumps closer to the fold
    assert delays[1e-4] < delays[3e-4], f"delays {delays}"
    branch = res.to_branch()
    assert branch.kind == "ramp-up" and branch.success and len(branch.jumps) == 1
