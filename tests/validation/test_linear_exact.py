"""Linear isolator (p = q = 1): the H = 1 solution is the exact steady state.

The exact solution is built here from the *uncondensed* nondimensional modal
equations (paper eqs. 10a–d with p = q = 1), in complex amplitudes
u(T) = Re(U exp(i Omega T)):

    z''  = -f,                           f = Delta + 2 eta Delta'
    q_n'' + 2 xi_n Xi_n q_n' + Xi_n^2 q_n = gQ_n + gamma_n W_n(x_c) f
    Delta = z - sum_n W_n(x_c) q_n

one complex linear system in (Z, q_0 .. q_N), solved with numpy.  For a linear
isolator the first harmonic is the whole response, so every frequency must
agree to round-off.
"""
from __future__ import annotations

import numpy as np
import pytest

import hbcont
from hbcont.hb.first_harmonic import PaperFirstHarmonic
from hbcont.options import NewtonOptions
from hbcont.solvers.newton import newton

CASES = {
    "paper-flexible": {"isolator.p": 1.0, "isolator.q": 1.0},
    "rigid": {"isolator.p": 1.0, "isolator.q": 1.0, "ship.elastic_modes": 0},
    "general": {"isolator.p": 1.0, "isolator.q": 1.0, "ship.elastic_modes": 6, "ship.added_mass": 1.8e5,
                "wave.amplitude": 0.5, "wave.wavelength": 50.0, "equipment.position": 0.37,
                "isolator.damping": 2.0e4},
}
#: a dozen frequencies in [0.05, 3] (the sweep grid below), plus the exact resonances in a separate test
OMEGAS = 0.05 + 0.25 * np.arange(12)


def exact_linear(model, Omega):
    """(Delta_1, Z_1, q_n) of the linear modal equations, by a dense complex solve."""
    N = model.n_modes
    c = 1.0 + 2j * model.eta * Omega               # f = c * Delta for one harmonic
    d = np.concatenate([[1.0], -model.Wc])         # Delta = d @ [Z, q_0, .., q_N]
    A = np.zeros((N + 1, N + 1), dtype=complex)
    rhs = np.zeros(N + 1, dtype=complex)
    A[0] = c * d                                   # -Omega^2 Z + f = 0
    A[0, 0] += -Omega ** 2
    gQ = model.wave_force(Omega)
    for n in range(N):
        A[1 + n] = -model.gamma[n] * model.Wc[n] * c * d
        A[1 + n, 1 + n] += model.Xi[n] ** 2 - Omega ** 2 + 1j * model.two_zeta_Xi[n] * Omega
        rhs[1 + n] = gQ[n]
    u = np.linalg.solve(A, rhs)
    return d @ u, u[0], u[1:]


@pytest.fixture(params=list(CASES), ids=list(CASES))
def linear_case(request, make_config):
    cfg = make_config(**CASES[request.param])
    return cfg, hbcont.build_model(cfg)


def test_newton_solution_is_exact(linear_case):
    _, model = linear_case
    sys = PaperFirstHarmonic(model)
    for Omega in OMEGAS:
        res = newton(lambda X: sys.linearize(X, Omega, need_lambda=False)[:2], sys.initial_guess(Omega),
                     NewtonOptions(), residual=lambda X: sys.residual(X, Omega))
        assert res.converged, f"Newton failed at Omega = {Omega}: {res.message}"
        d1, Z1, q = exact_linear(model, Omega)
        got = complex(res.x[0], res.x[1])
        assert abs(got - d1) <= 1e-10 * abs(d1), f"Omega = {Omega}: Delta_1 {got} vs exact {d1}"
        # modal coordinates of eq. (39): q_n(T) = q_n1 cos + q_n2 sin  <=>  q_n = q_n1 - i q_n2
        Qn = sys.modal_coordinates(res.x, Omega)
        qc = Qn[:, 0] - 1j * Qn[:, 1]
        np.testing.assert_allclose(qc, q, rtol=0, atol=1e-10 * np.max(np.abs(q)),
                                   err_msg=f"modal coordinates at Omega = {Omega}")
        # for p = q = 1 the linear start value already is the solution
        x0 = sys.initial_guess(Omega)
        assert abs(complex(*x0) - d1) <= 1e-10 * abs(d1)


@pytest.mark.parametrize("method", ["hbm", "paper"])
def test_sweep_points_are_exact(linear_case, method):
    """hbcont.sweep at H = 1, by the harmonic balance and by the paper's closed form."""
    cfg, model = linear_case
    branch = hbcont.sweep(cfg, "up", step=0.25, method=method)
    np.testing.assert_allclose(branch.omega, np.append(OMEGAS, 3.0), rtol=0, atol=1e-12)
    assert len(branch.jumps) == 0
    for i, Omega in enumerate(branch.omega):
        d1, Z1, _ = exact_linear(model, Omega)
        a0, a1, b1 = branch.coefficients[i]
        # hbcont stores Delta = a0 + a1 cos + b1 sin, so Delta_1 = a1 - i b1
        got = complex(a1, -b1)
        assert abs(a0) <= 1e-14 * abs(d1)                # no mean relative displacement
        assert abs(got - d1) <= 1e-10 * abs(d1), f"Omega = {Omega}: {got} vs exact {d1}"
        np.testing.assert_allclose(branch.amplitude[i], abs(d1), rtol=1e-10)
        # E_k = Omega^2 |Z_1|^2 / 2 (paper eq. 53b)
        np.testing.assert_allclose(branch.E_k[i], 0.5 * Omega ** 2 * abs(Z1) ** 2, rtol=1e-10)
        np.testing.assert_allclose(branch.peak[i], abs(d1), rtol=1e-10)


def test_down_sweep_equals_up_sweep(linear_case):
    cfg, _ = linear_case
    up = hbcont.sweep(cfg, "up", step=0.25)
    down = hbcont.sweep(cfg, "down", step=0.25)
    # the grids start at opposite ends; compare at the common frequencies
    common = np.intersect1d(np.round(up.omega, 12), np.round(down.omega, 12))
    iu = np.searchsorted(np.round(up.omega, 12), common)
    idn = [int(np.argmin(np.abs(down.omega - w))) for w in common]
    assert len(common) >= 2
    np.testing.assert_allclose(down.coefficients[idn], up.coefficients[iu], rtol=1e-10,
                               atol=1e-12 * np.max(np.abs(up.coefficients)))


def test_exact_at_resonances(linear_case):
    """At Omega = Xi_n (the undamped hull resonances) the agreement still holds."""
    _, model = linear_case
    sys = PaperFirstHarmonic(model)
    for Omega in np.unique(model.Xi[(model.Xi > 0.05) & (model.Xi < 3.0)]):
        res = newton(lambda X: sys.linearize(X, Omega, need_lambda=False)[:2], sys.initial_guess(Omega),
                     NewtonOptions(), residual=lambda X: sys.residual(X, Omega))
        d1, _, _ = exact_linear(model, Omega)
        assert res.converged
        assert abs(complex(*res.x) - d1) <= 1e-10 * abs(d1), f"Omega = Xi = {Omega}"
