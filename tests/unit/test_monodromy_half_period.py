"""Monodromy of half-wave symmetric variational systems from half a period: Phi(T) = Phi(T/2)^2."""
import numpy as np

from hbcont.stability.hill import is_half_wave_symmetric
from hbcont.stability.monodromy import monodromy, monodromy_multipliers
from hbcont.stability.periodic import PeriodicLinearSystem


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
