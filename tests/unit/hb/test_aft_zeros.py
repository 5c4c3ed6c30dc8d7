"""Zero crossings of the zero-crossing quadrature: safeguarded Newton inside each grid bracket."""
import numpy as np
import pytest

from hbcont.hb.aft import ZeroCrossingQuadrature
from hbcont.hb.basis import HarmonicBasis
from hbcont.models.nonlinear import PowerLaw


def random_orbits(H, count):
    """The quadrature for u|u| at H, and ``count`` random coefficient vectors with decaying harmonics."""
    b = HarmonicBasis(H, 0)
    rng = np.random.default_rng(H)
    xs = [rng.normal(size=b.size) / np.arange(1, b.size + 1) for _ in range(count)]
    return b, ZeroCrossingQuadrature(b, PowerLaw(1.0, 2.0)), xs


@pytest.mark.parametrize("H", [1, 3, 7, 20])
def test_every_zero_is_a_root_to_rounding(H):
    b, q, xs = random_orbits(H, 200)
    for x in xs:
        t = q.zeros(x)
        if t.size:
            assert np.abs(b.synthesis(t) @ x).max() <= 1e-12 * np.abs(x).sum()
            assert np.all(np.diff(t) > 0) and t[0] >= 0.0 and t[-1] < 2.0 * np.pi


def test_newton_leaving_its_bracket_falls_back_to_bisection():
    """A case where plain Newton clipped to the grid cell stuck at the cell edge (error 3.5e-5 before)."""
    b, q, xs = random_orbits(7, 18)
    x = xs[-1]
    t = q.zeros(x)
    th = np.linspace(0.0, 2.0 * np.pi, 2_000_001)
    u = b.synthesis(th) @ x
    fine = th[np.flatnonzero(np.sign(u[1:]) != np.sign(u[:-1]))]
    assert t.size == fine.size
    np.testing.assert_allclose(t, fine, atol=4e-6)
    assert np.abs(b.synthesis(t) @ x).max() < 1e-13


@pytest.mark.parametrize("H", [1, 4])
def test_a_pair_of_zeros_inside_one_grid_cell_is_found(H):
    """u = 1 - cos(theta - theta_c) - delta: two zeros theta_c +- acos(1 - delta), both between two samples."""
    b = HarmonicBasis(H, 0)
    q = ZeroCrossingQuadrature(b, PowerLaw(1.0, 0.5))
    h = 2.0 * np.pi / b.N
    tc = 5 * h + 0.5 * h
    delta = 0.25 * (1.0 - np.cos(0.25 * h))
    x = np.zeros(b.size)
    x[0] = 1.0 - delta
    x[1], x[2] = -np.cos(tc), -np.sin(tc)
    grid = b.E @ x
    assert np.all(grid >= 0)  # the grid alone sees no sign change
    t = q.zeros(x)
    half = np.arccos(1.0 - delta)
    np.testing.assert_allclose(t, [tc - half, tc + half], rtol=0, atol=1e-12)
    # and the force integrates |u|^(-1/2) u across the dip: compare with a fine-grid reference
    F, _ = q.evaluate(x, jacobian=False)
    th = (np.arange(2_000_000) + 0.5) * (2 * np.pi / 2_000_000)
    u = b.synthesis(th) @ x
    Fref = (b.synthesis(th) * (np.sign(u) * np.abs(u) ** 0.5)[:, None]).mean(axis=0) * np.where(
        np.arange(b.size) == 0, 1.0, 2.0)
    np.testing.assert_allclose(F, Fref, atol=1e-6)


def test_grazing_margin_measures_how_close_an_extremum_comes_to_zero():
    from hbcont.hb.signals import grazing_margin

    b = HarmonicBasis(3, 0)
    for eps in (1e-2, 1e-5, 1e-8):
        x = np.zeros(b.size)
        x[0], x[1] = 1.0 + eps, 1.0          # u = 1 + eps + cos: minimum eps at theta = pi, maximum 2 + eps
        assert grazing_margin(b, x) == pytest.approx(eps / (2.0 + eps), rel=1e-6)
    x = np.zeros(b.size)
    x[1] = 1.0                                # a pure cosine: extrema at +-1
    assert grazing_margin(b, x) == pytest.approx(1.0)
