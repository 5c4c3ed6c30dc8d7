"""Nondimensional coefficients of ShipModel (paper eqs. 9c, 12) from first principles.

Every quantity is rebuilt here from the SI parameters: the modal integrals by
quadrature of the mode shapes, Omega0, eta, the damping and mass ratios, the
receptances, and the wave's modal force (by integrating the wave load
f_xi = rho_a xi_tt + b xi_t + k_w xi, xi = a sin(kx - omega t), along the hull at
several instants, eq. 9c) in the model's scaling gQ_n = Q_n / (M_n a Omega0^2)
with u(T) = Re(U exp(i Omega T)).
"""
from __future__ import annotations

import numpy as np
import pytest

import hbcont
from hbcont.models.ship import (EquipmentParameters, IsolatorParameters, ShipModel, ShipParameters,
                                WaveParameters)

#: a deliberately general case: added mass, a != 1, p, q != 1, an off-centre mount, lambda = 50 m
GENERAL = {"ship.added_mass": 1.8e5, "ship.elastic_modes": 5, "wave.amplitude": 0.7,
           "wave.wavelength": 50.0, "isolator.p": 1.5, "isolator.q": 2.0, "equipment.position": 0.37}


@pytest.fixture
def general_case(make_config):
    cfg = make_config(**GENERAL)
    return cfg, hbcont.build_model(cfg)


def _modal_mass_integrals(model, gauss):
    L = model.ship.length
    x, w = gauss(0.0, L, panels=200, order=20)
    W = model.modes.shape(x)
    return (W ** 2 * w[:, None]).sum(axis=0)


def test_scales(general_case):
    cfg, m = general_case
    K, C, M = cfg["isolator"]["stiffness"], cfg["isolator"]["damping"], cfg["equipment"]["mass"]
    a, p, q = cfg["wave"]["amplitude"], cfg["isolator"]["p"], cfg["isolator"]["q"]
    Omega0 = np.sqrt(K * a ** (q - 1) / M)
    np.testing.assert_allclose(m.Omega0, Omega0, rtol=1e-15)
    np.testing.assert_allclose(m.eta, C * a ** (p - 1) * Omega0 ** (p - 2) / (2 * M), rtol=1e-14)
    np.testing.assert_allclose(m.power_scale, M * a ** 2 * Omega0 ** 3, rtol=1e-14)
    assert (m.p, m.q) == (p, q)


def test_modal_coefficients(general_case, gauss, ref_roots):
    cfg, m = general_case
    s, M = cfg["ship"], cfg["equipment"]["mass"]
    L = s["length"]
    rho_v = s["mass"] / L + s["added_mass"]
    k_w = s["water_density"] * s["gravity"] * s["breadth"]
    mn = _modal_mass_integrals(m, gauss)
    Mn = rho_v * mn
    Cn = s["fluid_damping"] * mn
    beta = np.concatenate([[0, 0], ref_roots[: s["elastic_modes"]] / L])
    Kn = (s["EI"] * beta ** 4 + k_w) * mn
    omega_n = np.sqrt(Kn / Mn)
    np.testing.assert_allclose(m.Xi, omega_n / m.Omega0, rtol=1e-12)
    # 2 xi_n Xi_n = C_n / (M_n omega_n) * omega_n / Omega0
    np.testing.assert_allclose(m.two_zeta_Xi, Cn / Mn / m.Omega0, rtol=1e-12)
    np.testing.assert_allclose(m.gamma, M / Mn, rtol=1e-12)
    assert m.n_modes == s["elastic_modes"] + 2


def test_mount_mode_values(general_case):
    """W_n(x_c) from the textbook mode formula at x_c = 0.37 L."""
    cfg, m = general_case
    L, xc = cfg["ship"]["length"], cfg["equipment"]["position"] * cfg["ship"]["length"]
    bl = m.modes.beta_L[2:]
    sigma = (np.cosh(bl) - np.cos(bl)) / (np.sinh(bl) - np.sin(bl))
    u = bl * xc / L
    elastic = np.cosh(u) + np.cos(u) - sigma * (np.sinh(u) + np.sin(u))
    np.testing.assert_allclose(m.Wc[:2], [1.0, 2 * xc / L - 1], rtol=1e-15)
    # cosh(0.37 bL) <= 2e3 for these five modes: the textbook form is good to ~1e-13 here
    np.testing.assert_allclose(m.Wc[2:], elastic, rtol=0, atol=1e-12)


def test_receptance(general_case):
    cfg, m = general_case
    w = np.array([0.0, 0.3, 1.1, 2.7])
    H = m.receptance(w)
    for i, wi in enumerate(w):
        # (Xi^2 - w^2 + i 2 xi Xi w) H = 1, the operator of d^2/dT^2 + 2 xi Xi d/dT + Xi^2 on e^{iwT}
        lhs = ((1j * wi) ** 2 + m.two_zeta_Xi * (1j * wi) + m.Xi ** 2) * H[i]
        np.testing.assert_allclose(lhs, 1.0, rtol=1e-14)


@pytest.mark.parametrize("Omega", [0.05, 0.45, 1.3, 2.9])
def test_wave_modal_force_by_quadrature(general_case, gauss, Omega):
    """Q_n(t) = int_0^L f_xi(x, t) W_n(x) dx equals Re(gQ_n M_n a Omega0^2 e^{i Omega T})."""
    cfg, m = general_case
    s = cfg["ship"]
    L, a, lam = s["length"], cfg["wave"]["amplitude"], cfg["wave"]["wavelength"]
    k = 2 * np.pi / lam
    rho_a, b = s["added_mass"], s["fluid_damping"]
    k_w = s["water_density"] * s["gravity"] * s["breadth"]
    omega = Omega * m.Omega0
    x, w = gauss(0.0, L, panels=300, order=20)
    W = m.modes.shape(x)
    Mn = (s["mass"] / L + rho_a) * (W ** 2 * w[:, None]).sum(axis=0)
    gQ = m.wave_force(Omega)
    for t in np.linspace(0.0, 2 * np.pi / omega, 7, endpoint=False) + 0.123 / omega:
        phase = k * x - omega * t
        xi = a * np.sin(phase)
        xi_t = -a * omega * np.cos(phase)
        xi_tt = -a * omega ** 2 * np.sin(phase)
        f_xi = rho_a * xi_tt + b * xi_t + k_w * xi
        Q = (f_xi[:, None] * W * w[:, None]).sum(axis=0)          # N, per mode
        T = m.Omega0 * t
        model_Q = np.real(gQ * np.exp(1j * Omega * T)) * Mn * a * m.Omega0 ** 2
        scale = np.max(np.abs(gQ)) * np.max(Mn) * a * m.Omega0 ** 2
        np.testing.assert_allclose(model_Q, Q, rtol=0, atol=1e-11 * scale,
                                   err_msg=f"Omega = {Omega}, t = {t:.4g} s")


def test_wave_force_derivative(general_case):
    _, m = general_case
    for Omega in (0.2, 1.7):
        h = 1e-6
        fd = (m.wave_force(Omega + h) - m.wave_force(Omega - h)) / (2 * h)
        np.testing.assert_allclose(m.wave_force_derivative(Omega), fd, rtol=1e-8,
                                   atol=1e-8 * np.max(np.abs(fd)))


def test_wave_load_density_is_the_wave_load(general_case, gauss):
    """The complex per-length load f_xi / (M Omega0^2) reproduces f_xi(x, t) pointwise."""
    cfg, m = general_case
    s = cfg["ship"]
    L, a, k = s["length"], cfg["wave"]["amplitude"], 2 * np.pi / cfg["wave"]["wavelength"]
    k_w = s["water_density"] * s["gravity"] * s["breadth"]
    Omega = 0.8
    omega = Omega * m.Omega0
    xl = np.linspace(0, 1, 11)
    F = m.wave_load_density(xl, Omega)
    for T in (0.0, 0.7, 2.1):
        t = T / m.Omega0
        phase = k * xl * L - omega * t
        f = (a * (k_w - s["added_mass"] * omega ** 2) * np.sin(phase)
             - a * s["fluid_damping"] * omega * np.cos(phase))
        np.testing.assert_allclose(np.real(F * np.exp(1j * Omega * T)),
                                   f / (cfg["equipment"]["mass"] * m.Omega0 ** 2), rtol=1e-12,
                                   atol=1e-12 * np.max(np.abs(F)))


def test_modal_response_is_receptance_times_load(general_case):
    _, m = general_case
    Omega = 0.9
    F = np.array([0.3, 0.2 - 0.1j, 0.05j])
    q = m.modal_response(Omega, F)
    H0, H1, H2 = m.receptance(np.array([0.0, Omega, 2 * Omega]))
    np.testing.assert_allclose(q[0], H0 * m.gamma * m.Wc * F[0], rtol=1e-14)
    np.testing.assert_allclose(q[1], H1 * (m.gamma * m.Wc * F[1] + m.wave_force(Omega)), rtol=1e-14)
    np.testing.assert_allclose(q[2], H2 * m.gamma * m.Wc * F[2], rtol=1e-14)


@pytest.mark.parametrize("bad", [
    lambda: ShipParameters(mass=-1.0), lambda: ShipParameters(elastic_modes=2.5),
    lambda: ShipParameters(elastic_modes=True), lambda: EquipmentParameters(position=1.2),
    lambda: IsolatorParameters(p=0.0), lambda: IsolatorParameters(q=11.0),
    lambda: WaveParameters(wavelength=0.0), lambda: ShipParameters(EI=float("nan")),
])
def test_parameter_validation(bad):
    with pytest.raises(hbcont.InputError):
        bad()


def test_from_parameters_defaults_are_the_paper():
    m = ShipModel.from_parameters(isolator=IsolatorParameters(q=2.0))
    ref = hbcont.build_model({"ship": {"length": 143.0, "breadth": 21.3, "draught": 7.5, "mass": 2.35e7,
                                       "EI": 5.43e12, "fluid_damping": 1.9e4},
                              "equipment": {"mass": 9.6e3, "position": 0.25},
                              "isolator": {"stiffness": 1.92e6, "damping": 2e3, "p": 1.0, "q": 2.0},
                              "wave": {"amplitude": 1.0, "wavelength": 143.0},
                              "analysis": {"omega_min": 0.05, "omega_max": 3.0}})
    np.testing.assert_array_equal(m.Xi, ref.Xi)
    np.testing.assert_array_equal(m.wave_force(0.7), ref.wave_force(0.7))
