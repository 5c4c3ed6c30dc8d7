"""Power flow (paper section 6): balance at every sweep point and independent recomputation.

Independent checks, in the nondimensional power unit M a^2 Omega0^3 and
x-bar = x / a:

* <P_a> = eta lambda_p (Delta_1 Omega)^(p+1) (eq. 57), lambda_p by quadrature;
* <P_in> = int_0^{L/a} <f_xi-bar(x, T) w-bar'(x, T)> dx-bar (eqs. 45–49), with the
  wave load f_xi-bar = [(k_w - rho_a w^2) sin(kx - wt) - b w cos(kx - wt)] a/(M Omega0^2)
  (eq. 46a, its b w^2 misprint of eq. 5 corrected) and the hull velocity rebuilt
  from the modal coordinates, averaged over one period by sampling in T;
* <P_fluid> = int b-bar <w-bar'^2> dx-bar, b-bar = a b / (M Omega0), the power the
  fluid damping b takes out of the hull;
* E_k = R^2 / (2 Omega^2) (eq. 53b).
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate

import hbcont
from hbcont.hb.first_harmonic import PaperFirstHarmonic
from hbcont.postprocess.power import input_power_density

PQ = [(1.0, 1.0), (2.0, 1.0), (0.5, 1.0), (1.0, 2.0), (1.0, 0.5), (2.0, 2.0)]
SHIPS = {"rigid": 0, "flexible": 3}


def _lambda(e):
    return 4 * integrate.quad(lambda t: np.cos(t) ** (e + 1), 0, np.pi / 2, epsabs=1e-15, epsrel=1e-13)[0] / np.pi


class _LazySweeps:
    """The up sweep (step 0.01) of each (ship, p, q) case, computed on first use and cached.

    Lazy, so that a sweep that fails makes only the tests of its own case fail.
    """

    def __init__(self, make_config):
        self.make_config = make_config
        self.cache = {}

    def __getitem__(self, case):
        if case not in self.cache:
            ship, p, q = case
            cfg = self.make_config(**{"ship.elastic_modes": SHIPS[ship], "isolator.p": p, "isolator.q": q})
            try:
                self.cache[case] = (cfg, hbcont.sweep(cfg, "up", step=0.01))
            except Exception as exc:  # remembered, so a failing sweep is not recomputed per test
                self.cache[case] = exc
        value = self.cache[case]
        if isinstance(value, Exception):
            raise value
        return value


@pytest.fixture(scope="module")
def sweeps(make_config):
    return _LazySweeps(make_config)


CASES = [(s, p, q) for s in SHIPS for p, q in PQ]
IDS = [f"{s}-p{p:g}-q{q:g}" for s, p, q in CASES]


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_balance_closes_at_every_point(sweeps, case):
    _, b = sweeps[case]
    assert b.success and len(b) == 296
    assert np.max(np.abs(b.balance)) < 1e-8, f"worst stored balance {np.max(np.abs(b.balance)):.2e}"
    mine = (b.P_in - b.P_a - b.P_fluid) / np.abs(b.P_in)
    worst = int(np.argmax(np.abs(mine)))
    assert abs(mine[worst]) < 1e-8, (
        f"P_in - P_a - P_fluid = {mine[worst]:.2e} P_in at Omega = {b.omega[worst]:.3f}")
    # a passive system: all three powers are positive
    assert np.all(b.P_in > 0) and np.all(b.P_a > 0) and np.all(b.P_fluid > 0)


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_absorbed_power_is_eq57(sweeps, case):
    cfg, b = sweeps[case]
    model = hbcont.build_model(cfg)
    _, p, _ = case
    expected = model.eta * _lambda(p) * (b.amplitude * b.omega) ** (p + 1)
    # the library averages f_c * Delta' with the whole force; the spring part averages to zero
    # only up to round-off, eps * (spring / damper force) ~ 3e-11 relative at low Omega
    np.testing.assert_allclose(b.P_a, expected, rtol=1e-9)


def _hull_fields(model, X, Omega, xl, nT=64):
    """w-bar'(x, T) on a grid (nT samples per period) from the eq.-(39) modal coordinates."""
    sys = PaperFirstHarmonic(model)
    Qn = sys.modal_coordinates(X, Omega)               # q_n(T) = q_n1 cos + q_n2 sin
    W = model.modes.shape(xl * model.ship.length)      # (nx, n)
    T = 2 * np.pi / Omega * np.arange(nT) / nT
    # q_n'(T) = Omega (-q_n1 sin + q_n2 cos)
    qdot = Omega * (-np.outer(np.sin(Omega * T), Qn[:, 0]) + np.outer(np.cos(Omega * T), Qn[:, 1]))
    return T, qdot @ W.T                               # (nT, nx)


def _points(b):
    """A few sweep points: the P_in peak, the largest amplitude and three spread ones."""
    idx = {int(np.argmax(b.P_in)), int(np.argmax(b.amplitude)), 3, len(b) // 2, len(b) - 5}
    return sorted(idx)


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_input_and_fluid_power_by_x_integration(sweeps, case, gauss):
    cfg, b = sweeps[case]
    model = hbcont.build_model(cfg)
    s = cfg["ship"]
    L, a, M = s["length"], cfg["wave"]["amplitude"], cfg["equipment"]["mass"]
    k = 2 * np.pi / cfg["wave"]["wavelength"]
    k_w = s["water_density"] * s["gravity"] * s["breadth"]
    O0 = model.Omega0
    xl, wq = gauss(0.0, 1.0, panels=40, order=20)       # x / L and weights in x / L
    dxbar = L / a                                      # d(x-bar) = (L/a) d(x/L)
    for i in _points(b):
        Omega = b.omega[i]
        a0, a1, b1 = b.coefficients[i]
        X = np.array([a1, -b1])
        T, wdot = _hull_fields(model, X, Omega, xl)
        omega = Omega * O0
        phase = k * xl[None, :] * L - Omega * T[:, None]
        f_bar = (a * (k_w - s["added_mass"] * omega ** 2) * np.sin(phase)
                 - a * s["fluid_damping"] * omega * np.cos(phase)) / (M * O0 ** 2)
        P_in = np.sum(np.mean(f_bar * wdot, axis=0) * wq) * dxbar
        b_bar = a * s["fluid_damping"] / (M * O0)
        P_fluid = np.sum(np.mean(b_bar * wdot ** 2, axis=0) * wq) * dxbar
        assert P_in == pytest.approx(b.P_in[i], rel=1e-8), f"P_in at Omega = {Omega}"
        assert P_fluid == pytest.approx(b.P_fluid[i], rel=1e-8), f"P_fluid at Omega = {Omega}"
        # the library's own density, integrated over x-bar
        sys = PaperFirstHarmonic(model)
        delta, force = sys.to_harmonics(X, Omega)
        modal = model.modal_response(Omega, force)
        dens = input_power_density(model, Omega, modal, xl)
        assert np.sum(dens * wq) * dxbar == pytest.approx(b.P_in[i], rel=1e-8), f"density at Omega = {Omega}"
        # E_k = R^2 / (2 Omega^2) with R = |F_1| (eqs. 17d, 53b)
        assert b.E_k[i] == pytest.approx(abs(force[1]) ** 2 / (2 * Omega ** 2), rel=1e-12)


def test_power_scale_converts_to_watts(sweeps):
    """P [W] = P-bar * M a^2 Omega0^3, stored as the branch's power_scale."""
    cfg, b = sweeps[("flexible", 2.0, 1.0)]
    M, a = cfg["equipment"]["mass"], cfg["wave"]["amplitude"]
    O0 = np.sqrt(cfg["isolator"]["stiffness"] * a ** (cfg["isolator"]["q"] - 1) / M)
    assert b.attrs["power_scale"] == pytest.approx(M * a ** 2 * O0 ** 3, rel=1e-14)
    assert b.attrs["Omega0"] == pytest.approx(O0, rel=1e-15)


@pytest.mark.parametrize("ship,p,q", [("flexible", 1.0, 2.0), ("rigid", 0.5, 1.0), ("flexible", 2.0, 2.0)])
def test_balance_closes_with_the_paper_closed_form(make_config, ship, p, q):
    """The same balance through the paper's closed-form first harmonic (method = "paper")."""
    cfg = make_config(**{"ship.elastic_modes": SHIPS[ship], "isolator.p": p, "isolator.q": q})
    b = hbcont.sweep(cfg, "up", step=0.01, method="paper")
    mine = (b.P_in - b.P_a - b.P_fluid) / np.abs(b.P_in)
    assert np.max(np.abs(mine)) < 1e-8 and np.max(np.abs(b.balance)) < 1e-8
