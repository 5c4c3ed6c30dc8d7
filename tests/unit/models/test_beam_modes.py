"""Dry free–free beam modes (paper section 3.1), checked against independent computations.

References: the roots of cos(x) cosh(x) = 1 are tabulated (e.g. Blevins,
*Formulas for natural frequency and mode shape*, table 8-1) and re-solved here on
the original equation; mode shapes are compared with the textbook form
``cosh + cos - sigma (sinh + sin)``, ``sigma = (cosh - cos)/(sinh - sin)``
evaluated in high-precision arithmetic; integrals use composite Gauss–Legendre.
"""
from __future__ import annotations

import numpy as np
import pytest

from hbcont.models.beam import FreeFreeBeamModes, free_free_roots

mpmath = pytest.importorskip("mpmath")

L = 143.0
TABULATED = [4.730040745, 7.853204624, 10.99560784, 14.13716549, 17.27875966]


# ----------------------------------------------------------------- roots


def test_first_roots_match_tabulated_values():
    roots = free_free_roots(5)
    # the tabulated values carry 10 significant digits
    np.testing.assert_allclose(roots, TABULATED, rtol=0, atol=6e-9)


def test_roots_match_independent_solve_of_original_equation(ref_roots):
    roots = free_free_roots(300)
    np.testing.assert_allclose(roots, ref_roots, rtol=4e-16, atol=0)
    # and they do satisfy cos x cosh x = 1 (checked at 40 digits)
    with mpmath.workdps(40):
        for x in roots[:8]:
            x = mpmath.mpf(float(x))
            # |d/dx (cos cosh)| ~ cosh x, so the residual scales with cosh(x) * eps * x
            res = mpmath.cos(x) * mpmath.cosh(x) - 1
            assert abs(res) <= 8 * 2.2e-16 * float(x) * float(mpmath.cosh(x))


def test_zero_roots_and_negative_count():
    assert free_free_roots(0).shape == (0,)
    with pytest.raises(ValueError):
        free_free_roots(-1)


# ----------------------------------------------------------------- shapes


def _textbook_shape(bl: float, xi: float, derivative: int, dps: int):
    """d^k W/dx^k / beta^k at x/L = xi for root bl, in mpmath (textbook form)."""
    with mpmath.workdps(dps):
        b = mpmath.mpf(float(bl))
        u = b * mpmath.mpf(float(xi))
        sigma = (mpmath.cosh(b) - mpmath.cos(b)) / (mpmath.sinh(b) - mpmath.sin(b))
        ch, sh, c, s = mpmath.cosh(u), mpmath.sinh(u), mpmath.cos(u), mpmath.sin(u)
        # successive derivatives of cosh + cos - sigma (sinh + sin), each divided by beta
        forms = {
            0: ch + c - sigma * (sh + s),
            1: sh - s - sigma * (ch + c),
            2: ch - c - sigma * (sh - s),
            3: sh + s - sigma * (ch - c),
        }
        return float(forms[derivative])


@pytest.mark.parametrize("derivative", [0, 1, 2, 3])
def test_shapes_match_textbook_formula_low_modes(derivative):
    modes = FreeFreeBeamModes(L, 12)
    xi = np.linspace(0.0, 1.0, 23)
    W = modes.shape(xi * L, derivative)
    beta = modes.beta
    for n in range(2, modes.n_modes):
        ref = np.array([_textbook_shape(modes.beta_L[n], v, derivative, 60) for v in xi])
        np.testing.assert_allclose(W[:, n] / beta[n] ** derivative, ref, rtol=0, atol=1e-11,
                                   err_msg=f"mode {n}, derivative {derivative}")


@pytest.mark.parametrize("n_el", [50, 150, 300])
def test_shapes_match_textbook_formula_high_modes(n_el):
    """The overflow-free form agrees with a 450-digit evaluation of the textbook form."""
    modes = FreeFreeBeamModes(L, 300)
    n = n_el + 1  # column of elastic mode n_el (columns 0, 1 are rigid)
    xi = np.array([0.0, 1e-3, 0.013, 0.25, 0.5, 0.77, 0.999, 1.0])
    W = modes.shape(xi * L)[:, n]
    bl = modes.beta_L[n]
    ref = np.array([_textbook_shape(bl, v, 0, 450) for v in xi])
    # arguments b*x carry an absolute rounding error ~ bL * eps
    np.testing.assert_allclose(W, ref, rtol=0, atol=1e-11)


def test_rigid_modes():
    modes = FreeFreeBeamModes(L, 2)
    x = np.linspace(0, L, 7)
    np.testing.assert_array_equal(modes.shape(x)[:, 0], 1.0)
    np.testing.assert_allclose(modes.shape(x)[:, 1], 2 * x / L - 1, rtol=0, atol=1e-15)
    np.testing.assert_allclose(modes.shape(x, 1)[:, 1], 2 / L, rtol=1e-15)
    np.testing.assert_array_equal(modes.shape(x, 1)[:, 0], 0.0)
    for d in (2, 3):
        np.testing.assert_array_equal(modes.shape(x, d)[:, :2], 0.0)
    np.testing.assert_array_equal(modes.beta[:2], 0.0)


@pytest.mark.parametrize("n_elastic", [3, 20, 300])
def test_free_free_boundary_conditions(n_elastic):
    """W'' = W''' = 0 at both ends, relative to beta^2, beta^3 (paper eqs. 6b, 6c)."""
    modes = FreeFreeBeamModes(L, n_elastic)
    ends = np.array([0.0, L])
    b = modes.beta[2:]
    W2 = modes.shape(ends, 2)[:, 2:] / b ** 2
    W3 = modes.shape(ends, 3)[:, 2:] / b ** 3
    assert np.all(np.isfinite(W2)) and np.all(np.isfinite(W3))
    worst = max(np.max(np.abs(W2)), np.max(np.abs(W3)))
    assert worst < 1e-10, f"free-end condition violated by {worst:.3e} (n_elastic = {n_elastic})"
    # free ends move: W(0) = 2 and |W(L)| = 2 for this normalisation
    W = modes.shape(ends)[:, 2:]
    np.testing.assert_allclose(np.abs(W), 2.0, rtol=1e-10)


def test_three_hundred_modes_are_finite_and_bounded():
    modes = FreeFreeBeamModes(L, 300)
    x = np.linspace(0.0, L, 4001)
    for d in range(4):
        V = modes.shape(x, d)
        assert np.all(np.isfinite(V)), f"non-finite values in derivative {d}"
        scaled = V[:, 2:] / modes.beta[2:] ** d
        # a free-free mode is bounded by its end value 2; its scaled derivatives by about 2
        # (the largest, 2.0016, is W'/beta of the second elastic mode)
        bound = 2.0 + 1e-9 if d == 0 else 2.01
        assert np.max(np.abs(scaled)) < bound, f"derivative {d}: max |W^({d})/beta^{d}| = {np.max(np.abs(scaled))}"

    assert np.all(np.isfinite(modes.alpha)) and np.all(np.isfinite(modes.beta))


# ----------------------------------------------------------------- orthogonality


@pytest.mark.parametrize("n_elastic", [5, 300])
def test_orthogonality_mass_and_stiffness(n_elastic, gauss, ref_roots):
    """int W_i W_j = m_i delta_ij and int W_i'' W_j'' = k_i delta_ij (eqs. 7d, 7e) to 1e-10."""
    modes = FreeFreeBeamModes(L, n_elastic)
    x, w = gauss(0.0, L, panels=400, order=20)
    W = modes.shape(x)
    gram = (W * w[:, None]).T @ W
    m = np.diag(gram).copy()
    # independent values: L (heave), L/3 (pitch), L (elastic, this normalisation)
    np.testing.assert_allclose(m[:2], [L, L / 3], rtol=1e-13)
    np.testing.assert_allclose(m[2:], L, rtol=1e-10)
    np.testing.assert_allclose(modes.modal_mass_integral, m, rtol=1e-10)
    scale = np.sqrt(np.outer(m, m))
    off = np.abs(gram - np.diag(m)) / scale
    assert off.max() < 1e-10, f"mass orthogonality error {off.max():.2e}"

    W2 = modes.shape(x, 2)[:, 2:]
    k_gram = (W2 * w[:, None]).T @ W2
    k = np.diag(k_gram).copy()
    np.testing.assert_allclose(modes.curvature_integral[2:], k, rtol=1e-10)
    np.testing.assert_array_equal(modes.curvature_integral[:2], 0.0)
    off_k = np.abs(k_gram - np.diag(k)) / np.sqrt(np.outer(k, k))
    assert off_k.max() < 1e-10, f"stiffness orthogonality error {off_k.max():.2e}"
    # k_n = beta_n^4 m_n, with beta from the independently solved roots
    beta = ref_roots[:n_elastic] / L
    np.testing.assert_allclose(k, beta ** 4 * L, rtol=1e-10)


# ----------------------------------------------------------------- derivatives


@pytest.mark.parametrize("derivative", [1, 2, 3])
def test_derivatives_match_finite_differences(derivative):
    modes = FreeFreeBeamModes(L, 10)
    h = 1e-3
    x = np.linspace(2 * h, L - 2 * h, 97)
    f = lambda s: modes.shape(s, derivative - 1)  # noqa: E731
    fd = (-f(x + 2 * h) + 8 * f(x + h) - 8 * f(x - h) + f(x - 2 * h)) / (12 * h)
    exact = modes.shape(x, derivative)
    scale = np.maximum(modes.beta, 1.0 / L) ** derivative
    err = np.max(np.abs(fd - exact) / scale)
    assert err < 1e-8, f"derivative {derivative}: finite-difference mismatch {err:.2e}"


def test_invalid_arguments():
    with pytest.raises(ValueError):
        FreeFreeBeamModes(L, 3).shape(0.0, derivative=4)
    with pytest.raises(ValueError):
        FreeFreeBeamModes(-1.0, 3)
    with pytest.raises(ValueError):
        FreeFreeBeamModes(L, -1)


# ----------------------------------------------------------------- wave integrals


def _wave_integral_quadrature(modes, k, gauss):
    x, w = gauss(0.0, modes.length, panels=400, order=20)
    return (modes.shape(x) * (w * np.exp(-1j * k * x))[:, None]).sum(axis=0)


_BETA = FreeFreeBeamModes(L, 20).beta


@pytest.mark.parametrize(
    "k",
    [0.0, 1e-7, 3e-4, 2 * np.pi / (2 * L), 2 * np.pi / L, 2 * np.pi / 50.0, 2 * np.pi / 15.0,
     _BETA[2], _BETA[3], _BETA[6], _BETA[2] * (1 + 1e-9), _BETA[4] * (1 - 1e-6), -2 * np.pi / L],
    ids=["0", "1e-7", "3e-4", "lambda=2L", "lambda=L", "lambda=50m", "lambda=15m",
         "k=beta2", "k=beta3", "k=beta6", "k~beta2", "k~beta4", "negative"],
)
def test_wave_integrals_match_quadrature(k, gauss):
    """int_0^L W_n(x) exp(-i k x) dx in closed form equals quadrature (removable singularities too)."""
    modes = FreeFreeBeamModes(L, 20)
    got = modes.wave_integrals(k)
    ref = _wave_integral_quadrature(modes, k, gauss)
    assert np.all(np.isfinite(got))
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * L)


def test_wave_integrals_three_hundred_modes(gauss):
    modes = FreeFreeBeamModes(L, 300)
    for k in (2 * np.pi / 15.0, modes.beta[200]):
        got = modes.wave_integrals(k)
        ref = _wave_integral_quadrature(modes, k, gauss)
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * L)


def test_wave_integrals_known_closed_forms():
    """Heave and pitch integrals by hand: int_0^L e^{-ikx} dx and int_0^L (2x/L - 1) e^{-ikx} dx."""
    modes = FreeFreeBeamModes(L, 0)
    for k in (0.0, 0.01, 2 * np.pi / L, 0.3):
        S = modes.wave_integrals(k)
        if k == 0.0:
            heave, pitch = L, 0.0
        else:
            heave = (1 - np.exp(-1j * k * L)) / (1j * k)
            # int (2x/L - 1) e^{-ikx} dx = (2/L) int x e^{-ikx} dx - heave
            ix = (np.exp(-1j * k * L) * (1 + 1j * k * L) - 1) / k ** 2
            pitch = 2 / L * ix - heave
        np.testing.assert_allclose(S[0], heave, rtol=1e-13, atol=1e-13 * L)
        np.testing.assert_allclose(S[1], pitch, rtol=1e-12, atol=1e-13 * L)
