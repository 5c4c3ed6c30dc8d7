"""The stacked Hill path (one eigen-solve for many points) against the point-by-point one."""
import numpy as np
import pytest

import hbcont
import hbcont.problem as api
from hbcont.options import StabilityOptions
from hbcont.stability.hill import (floquet_exponents, floquet_exponents_batch, hill_matrices_real, hill_matrix,
                                   hill_matrix_real)
from hbcont.stability.multipliers import point_multipliers, points_multipliers
from hbcont.hb.variational import PeriodicLinearSystem


def random_system(rng, n=4, terms=3, H=3, Omega=None, even_only=False):
    A0 = rng.normal(size=(n, n))
    B = rng.normal(size=(terms, n))
    R = rng.normal(size=(terms, n)) * (rng.random((terms, n)) < 0.6)
    R[:, 0] += 1.0  # at least one nonzero entry per term
    h = rng.normal(size=(terms, 2 * H + 1)) + 1j * rng.normal(size=(terms, 2 * H + 1))
    h[:, 0] = h[:, 0].real
    if even_only:
        h[:, 1::2] = 0.0
    return PeriodicLinearSystem(A0, B, R, h, float(Omega if Omega is not None else rng.uniform(0.3, 3.0)))


def duffing(H):
    return {"model": "duffing", "duffing": {"mass": 1.0, "damping": 0.04, "stiffness": 1.0, "cubic": 1.0, "force": 0.3},
            "analysis": {"harmonics": H, "omega_min": 0.5, "omega_max": 3.0}}


def stack(systems):
    return (np.array([s.A0 for s in systems]), np.array([s.B for s in systems]), np.array([s.R for s in systems]),
            np.array([s.h for s in systems]), np.array([s.Omega for s in systems]))


@pytest.mark.parametrize("H", [1, 2, 4])
def test_stacked_hill_matrices_equal_the_single_ones(H):
    rng = np.random.default_rng(H)
    systems = [random_system(rng, H=H) for _ in range(5)]
    M = hill_matrices_real(*stack(systems), H)
    for Mi, s in zip(M, systems):
        np.testing.assert_allclose(Mi, hill_matrix_real(s, H), rtol=1e-13, atol=1e-13)
        # and the real form has the spectrum of the complex Hill matrix
        ev_r = np.linalg.eigvals(Mi)
        ev_c = np.linalg.eigvals(hill_matrix(s, H))
        gap = np.abs(ev_r[:, None] - ev_c[None, :])
        assert gap.min(axis=1).max() < 1e-8 * np.abs(ev_c).max()
        assert gap.min(axis=0).max() < 1e-8 * np.abs(ev_c).max()


def test_batched_exponents_equal_the_single_ones_symmetric_or_not():
    rng = np.random.default_rng(7)
    systems = [random_system(rng, n=2, terms=2, H=3, even_only=(i % 2 == 0)) for i in range(8)]
    batch = floquet_exponents_batch(systems, 3)
    for s, ex in zip(systems, batch):
        np.testing.assert_allclose(ex, floquet_exponents(s, 3), rtol=1e-10, atol=1e-12)


def test_shifted_copies_go_through_the_eigenvector_test():
    """A stiff linear oscillator at low Omega: smallest |Im| alone would pick two copies of one exponent."""
    w, zeta, Omega, H = 5.0, 0.02, 0.7, 2
    A0 = np.array([[0.0, 1.0], [-w * w, -2 * zeta * w]])
    systems = [PeriodicLinearSystem(A0, np.zeros((1, 2)), np.array([[1.0, 0.0]]), np.zeros((1, 2 * H + 1), complex),
                                    Omega)]
    (ex,) = floquet_exponents_batch(systems, H)
    lam_exact = -zeta * w + 1j * w * np.sqrt(1 - zeta ** 2)
    # the two exponents are one conjugate pair (each known modulo i Omega): real parts exact, imaginary parts opposite
    np.testing.assert_allclose(ex.real, [lam_exact.real] * 2, rtol=1e-10)
    k = np.rint((ex.imag - lam_exact.imag) / Omega)
    kc = np.rint((ex.imag + lam_exact.imag) / Omega)
    assert np.min(np.abs(ex.imag - lam_exact.imag - k * Omega)) < 1e-9
    assert np.min(np.abs(ex.imag + lam_exact.imag - kc * Omega)) < 1e-9
    np.testing.assert_allclose(np.abs(np.exp(ex * 2 * np.pi / Omega)), np.exp(lam_exact.real * 2 * np.pi / Omega))
    np.testing.assert_allclose(ex, floquet_exponents(systems[0], H))


@pytest.mark.parametrize("H", [1, 5])
def test_branch_multipliers_equal_point_by_point_on_duffing(H):
    cfg = duffing(H)
    b = hbcont.trace(cfg, stability=False)
    system = api.build_system(hbcont.load_config(cfg))
    xs = [system.from_coefficients(c) for c in b.coefficients]
    opts = StabilityOptions()
    batch = points_multipliers(system, xs, b.omega, opts.replace(hill_chunk=16))
    single = [point_multipliers(system, x, w, opts) for x, w in zip(xs, b.omega)]
    unstable = 0
    for mb, ms in zip(batch, single):
        np.testing.assert_allclose(mb, ms, rtol=1e-10, atol=1e-12)
        unstable += bool(np.any(np.abs(ms) > 1 + opts.tol))
    assert unstable > 0  # the branch passes the unstable middle segment, so the comparison covers both labels


def test_points_multipliers_polls_should_stop():
    cfg = duffing(1)
    b = hbcont.trace(cfg, stability=False)
    system = api.build_system(hbcont.load_config(cfg))
    xs = [system.from_coefficients(c) for c in b.coefficients]
    assert points_multipliers(system, xs, b.omega, StabilityOptions(), should_stop=lambda: True) is None


def test_variational_systems_equal_the_single_ones_for_every_element_kind():
    """Cubic (uniform AFT), power laws (zero-crossing quadrature), linear law, on displacement and velocity."""
    from hbcont.hb.mdof_residual import MDOFHarmonicBalance
    from hbcont.models.mdof import Element, MDOFModel
    from hbcont.models.nonlinear import Cubic, PowerLaw

    M = np.diag([1.0, 2.0])
    K = np.array([[3.0, -1.0], [-1.0, 1.0]])
    C = 0.02 * K
    elements = (Element(Cubic(0.7), (1.0, 0.0)), Element(PowerLaw(0.3, 0.5), (1.0, -1.0)),
                Element(PowerLaw(0.05, 2.0), (0.0, 1.0), on="velocity"), Element(PowerLaw(0.2, 1.0), (1.0, 0.0)))
    model = MDOFModel(M=M, C=C, K=K, elements=elements, force=np.array([0.2, 0.0]), name="mixed")
    hb = MDOFHarmonicBalance(model, 3)
    rng = np.random.default_rng(3)
    xs = rng.normal(size=(4, hb.n_unknowns))
    Om = rng.uniform(0.5, 2.0, size=4)
    many = hb.variational_systems(xs, Om)
    for x, w, ps in zip(xs, Om, many):
        one = hb.variational_system(x, w)
        assert ps.Omega == one.Omega
        np.testing.assert_array_equal(ps.A0, one.A0)
        np.testing.assert_allclose(ps.h, one.h, rtol=1e-12, atol=1e-13)
