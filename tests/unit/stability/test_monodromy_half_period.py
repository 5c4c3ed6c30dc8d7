"""Monodromy: half a period for half-wave symmetric systems (Phi(T) = Phi(T/2)^2); exact coefficients."""
from pathlib import Path

import numpy as np

from hbcont.stability.hill import is_half_wave_symmetric
from hbcont.stability.monodromy import monodromy, monodromy_multipliers
from hbcont.hb.variational import PeriodicLinearSystem

PAPER = Path(__file__).resolve().parents[3] / "studies" / "paper" / "paper.toml"


def oscillator_pair(even_only: bool, Omega=0.8):
    """Two coupled damped oscillators with a periodic spring (harmonics 0..4 of the coefficient)."""
    A0 = np.array([[0, 0, 1, 0], [0, 0, 0, 1], [-1.0, 0.3, -0.05, 0], [0.3, -2.0, 0, -0.03]])
    B = np.array([[0, 0, -1.0, 0.5]])
    R = np.array([[1.0, 0, 0, 0]])
    h = np.array([[0.4, 0.2 + 0.1j, 0.3 - 0.05j, 0.05j, 0.1]])
    if even_only:
        h[:, 1::2] = 0.0
    return PeriodicLinearSystem(A0, B, R, h, Omega)


def test_half_period_route_is_used_exactly_for_symmetric_systems_and_agrees():
    sym, gen = oscillator_pair(True), oscillator_pair(False)
    assert is_half_wave_symmetric(sym) and not is_half_wave_symmetric(gen)
    # A(t + T/2) = A(t) for the symmetric one
    t = np.linspace(0, sym.period, 7)
    np.testing.assert_allclose(sym.matrix(t + 0.5 * sym.period), sym.matrix(t), atol=1e-12)
    ref = np.linalg.eigvals(monodromy(sym, phase_step=0.02, method="gauss"))
    half = monodromy_multipliers(sym, phase_step=0.02)
    full = monodromy_multipliers(sym, half_period=False, phase_step=0.02)
    key = lambda m: np.sort_complex(np.round(m, 9))
    np.testing.assert_allclose(key(half), key(ref), atol=1e-8)
    np.testing.assert_allclose(key(full), key(ref), atol=1e-8)
    # Phi(T) is the square of Phi(T/2)
    P_half = monodromy(sym, span=0.5 * sym.period, phase_step=0.02)
    np.testing.assert_allclose(P_half @ P_half, monodromy(sym, phase_step=0.02), atol=1e-9)
    # a system without the symmetry is integrated over the whole period
    np.testing.assert_allclose(key(monodromy_multipliers(gen, phase_step=0.02)),
                               key(np.linalg.eigvals(monodromy(gen, phase_step=0.02))), atol=1e-12)


def test_exact_coefficients_equal_the_fourier_series_where_it_is_exact():
    """f'(u) = 3 k3 u^2 (Duffing, and the ship with q = 3) is a trigonometric polynomial of degree 2H, so the
    truncated series h_0..h_2H is exact: the exact-coefficient A(t) must equal it to rounding."""
    from dataclasses import replace

    import hbcont
    import hbcont.problem as api

    duffing = {"model": "duffing", "duffing": {"damping": 0.04, "cubic": 1.0, "force": 0.3},
               "analysis": {"harmonics": 3, "omega_min": 0.5, "omega_max": 3.0}}
    ship = hbcont.load_config(PAPER).set_value("isolator.q", 3.0).with_overrides(harmonics=3)
    for cfg, w in ((duffing, 1.7), (ship, 1.1)):
        pts = hbcont.solve(cfg, w, stability=False)
        system = api.build_system(hbcont.load_config(cfg))
        x = system.from_coefficients(pts.coefficients[-1])
        psys = system.variational_system(x, w, 2 * system.harmonics)
        assert psys.exact is not None
        t = np.linspace(0.0, psys.period, 37)
        A_exact = psys.matrix(t)
        np.testing.assert_allclose(A_exact, replace(psys, exact=None).matrix(t), rtol=0,
                                   atol=1e-11 * np.abs(A_exact).max())
    # an unbounded slope (q < 1) keeps the Fourier route
    soft = hbcont.load_config(PAPER).set_value("isolator.q", 0.5)
    system = api.build_system(soft)
    x = system.from_coefficients(hbcont.solve(soft, 1.1, stability=False).coefficients[0])
    assert system.variational_system(x, 1.1, 2).exact is None
