"""The closed-form force of u|u|^(e-1) for even integer e (hb/polynomial_force.py, hb/crossings.py).

References: analytic Fourier series (cos|cos|), the Gauss–Jacobi quadrature between zero
crossings with 256 nodes per interval (spectrally accurate, independent integration),
central finite differences of F for the Jacobian, and the library's zero search for the zero set.
"""
import numpy as np
import pytest

from hbcont.errors import InputError
from hbcont.hb.aft import make_quadrature
from hbcont.hb.basis import HarmonicBasis
from hbcont.hb.polynomial_force import PiecewisePolynomialForce
from hbcont.hb.zero_crossing import ZeroCrossingQuadrature
from hbcont.models.nonlinear import Cubic, PowerLaw
from hbcont.options import HBOptions

TOL = 1e-12


def rel(a, b):
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(np.asarray(b)).max())


def signals(H, rng, count=12):
    """Random decaying harmonics, a dominant harmonic m (2m zeros) and one-signed signals of both signs."""
    b = HarmonicBasis(H)
    out = []
    for i in range(count):
        x = rng.normal(size=b.size) / (1.0 + b.k) ** 1.5
        x[0] *= 0.3
        m = 1 + i % H
        x[2 * m - 1] += 1.5
        out.append(x)
    for sign in (1.0, -1.0):
        x = rng.normal(size=b.size) / (1.0 + b.k) ** 2
        x[0] = sign * (np.abs(x[1:]).sum() + 0.05)
        out.append(x)
    return out


def test_cos_abs_cos_has_the_analytic_series():
    """cos|cos| = sum over odd k of (8 / pi) (-1)^((k-1)/2) / (k (4 - k^2)) cos k theta."""
    H = 9
    quad = PiecewisePolynomialForce(HarmonicBasis(H), PowerLaw(1.0, 2.0))
    x = np.zeros(2 * H + 1)
    x[1] = 1.0
    F, J = quad.evaluate(x)
    exact = np.zeros(2 * H + 1)
    for k in range(1, H + 1, 2):
        exact[2 * k - 1] = 8.0 / np.pi * (-1) ** ((k - 1) // 2) / (k * (4 - k * k))
    np.testing.assert_allclose(F, exact, rtol=0, atol=1e-15)
    h = quad.derivative_harmonics(x, 4)           # f' = 2|cos|: h_0 = 4 / pi, h_2 = 4 / (3 pi)
    np.testing.assert_allclose(h.real, [4 / np.pi, 0, 4 / (3 * np.pi), 0, -4 / (15 * np.pi)], atol=1e-15)


@pytest.mark.parametrize("e", [2, 4])
@pytest.mark.parametrize("H", [1, 3, 7, 15])
def test_agrees_with_gauss_jacobi_between_crossings(H, e):
    rng = np.random.default_rng(10 * H + e)
    b = HarmonicBasis(H)
    law = PowerLaw(1.7, float(e))
    new = PiecewisePolynomialForce(b, law)
    ref = ZeroCrossingQuadrature(b, law, HBOptions(nodes=256))
    for x in signals(H, rng):
        F, J = new.evaluate(x)
        F0, J0 = ref.evaluate(x)
        assert rel(F, F0) < TOL and rel(J, J0) < TOL
        assert rel(new.evaluate(x, False)[0], F0) < TOL
        for m_max in (2 * H, 4 * H + 3):
            assert rel(new.derivative_harmonics(x, m_max), ref.derivative_harmonics(x, m_max)) < TOL


@pytest.mark.parametrize("H", [1, 7])
def test_jacobian_is_the_derivative_of_the_force(H):
    rng = np.random.default_rng(H)
    quad = PiecewisePolynomialForce(HarmonicBasis(H), PowerLaw(1.0, 2.0))
    for x in signals(H, rng, 4):
        _, J = quad.evaluate(x)
        step = 1e-5 * np.abs(x).max()
        fd = np.column_stack([(quad.evaluate(x + step * e, False)[0] - quad.evaluate(x - step * e, False)[0])
                              / (2 * step) for e in np.eye(x.size)])
        assert rel(J, fd) < 1e-8


@pytest.mark.parametrize("H", [1, 3, 7, 15])
def test_zero_set_is_the_gauss_jacobi_quadratures(H):
    rng = np.random.default_rng(H + 100)
    b = HarmonicBasis(H)
    new = PiecewisePolynomialForce(b, PowerLaw(1.0, 2.0))
    ref = ZeroCrossingQuadrature(b, PowerLaw(1.0, 2.0))
    for _ in range(100):
        x = rng.normal(size=b.size) / np.arange(1, b.size + 1)
        t, t0 = new.zeros(x), ref.zeros(x)
        assert t.size == t0.size
        if t.size:
            np.testing.assert_allclose(t, t0, atol=1e-12)
            assert np.abs(b.synthesis(t) @ x).max() <= 1e-12 * np.abs(x).sum()


@pytest.mark.parametrize("H", [1, 4])
@pytest.mark.parametrize("dip", [0.25, -0.25])
def test_a_zero_pair_inside_one_grid_cell(H, dip):
    """u = 1 - cos(theta - theta_c) - delta dips through zero (dip > 0) or just misses it between two samples."""
    b = HarmonicBasis(H)
    h = 2.0 * np.pi / b.N
    tc = 5.5 * h
    delta = dip * (1.0 - np.cos(0.25 * h))
    x = np.zeros(b.size)
    x[0] = 1.0 - delta
    x[1], x[2] = -np.cos(tc), -np.sin(tc)
    assert np.all(b.E @ x >= 0)
    law = PowerLaw(1.0, 2.0)
    new = PiecewisePolynomialForce(b, law)
    ref = ZeroCrossingQuadrature(b, law, HBOptions(nodes=256))
    assert new.zeros(x).size == (2 if dip > 0 else 0)
    assert rel(new.evaluate(x)[0], ref.evaluate(x)[0]) < TOL
    assert rel(new.evaluate(x)[1], ref.evaluate(x)[1]) < TOL


def test_the_fallback_newton_gives_the_same_result():
    """With no polishing step allowed every zero goes through the safeguarded Newton."""
    rng = np.random.default_rng(5)
    b = HarmonicBasis(7)
    law = PowerLaw(1.0, 2.0)
    fast = PiecewisePolynomialForce(b, law)
    slow = PiecewisePolynomialForce(b, law, HBOptions(closed_form_polish=1, closed_form_zero_tol=1e-300))
    for x in signals(7, rng, 5):
        assert rel(slow.evaluate(x)[1], fast.evaluate(x)[1]) < TOL


def test_auto_picks_the_closed_form_for_even_integer_exponents_only():
    b = HarmonicBasis(3)
    assert type(make_quadrature(b, PowerLaw(1.0, 2.0))).__name__ == "PiecewisePolynomialForce"
    assert type(make_quadrature(b, PowerLaw(1.0, 4.0))).__name__ == "PiecewisePolynomialForce"
    assert type(make_quadrature(b, PowerLaw(1.0, 3.0))).__name__ == "UniformAFT"
    assert type(make_quadrature(b, PowerLaw(1.0, 2.5))).__name__ == "ZeroCrossingQuadrature"
    assert type(make_quadrature(b, PowerLaw(1.0, 2.0), HBOptions(quadrature="zero-crossing"))).__name__ \
        == "ZeroCrossingQuadrature"
    with pytest.raises(InputError, match="closed"):
        make_quadrature(b, PowerLaw(1.0, 1.5), HBOptions(quadrature="closed-form"))
    with pytest.raises(InputError, match="closed"):
        make_quadrature(b, Cubic(1.0), HBOptions(quadrature="closed-form"))


def test_returned_arrays_are_fresh():
    b = HarmonicBasis(3)
    quad = PiecewisePolynomialForce(b, PowerLaw(1.0, 2.0))
    x1 = np.array([0.1, 1.0, 0.2, 0.0, 0.1, 0.05, 0.0])
    F1, J1 = quad.evaluate(x1)
    h1 = quad.derivative_harmonics(x1, 6)
    keep = F1.copy(), J1.copy(), h1.copy()
    quad.evaluate(-2.0 * x1)
    quad.derivative_harmonics(3.0 * x1, 6)
    for a, k in zip((F1, J1, h1), keep):
        np.testing.assert_array_equal(a, k)
