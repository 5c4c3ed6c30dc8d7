"""Zero crossings of the zero-crossing quadrature: safeguarded Newton inside each grid bracket."""
import numpy as np
import pytest

from hbcont.hb.aft import ZeroCrossingQuadrature
from hbcont.hb.basis import HarmonicBasis
from hbcont.models.nonlinear import PowerLaw


@pytest.mark.parametrize("H", [1, 3, 7, 20])
def test_every_zero_is_a_root_to_rounding(H):
    b = HarmonicBasis(H, 0)
    q = ZeroCrossingQuadrature(b, PowerLaw(1.0, 2.0))
    rng = np.random.default_rng(H)
    for _ in range(200):
        x = rng.normal(size=b.size) / np.arange(1, b.size + 1)
        t = q.zeros(x)
        if t.size:
            assert np.abs(b.synthesis(t) @ x).max() <= 1e-12 * np.abs(x).sum()
            assert np.all(np.diff(t) > 0) and t[0] >= 0.0 and t[-1] < 2.0 * np.pi


def test_newton_leaving_its_bracket_falls_back_to_bisection():
    """A case where plain Newton clipped to the grid cell stuck at the cell edge (error 3.5e-5 before)."""
    H = 7
    b = HarmonicBasis(H, 0)
    q = ZeroCrossingQuadrature(b, PowerLaw(1.0, 2.0))
    rng = np.random.default_rng(H)
    for _ in range(18):
        x = rng.normal(size=b.size) / np.arange(1, b.size + 1)
    t = q.zeros(x)
    th = np.linspace(0.0, 2.0 * np.pi, 2_000_001)
    u = b.synthesis(th) @ x
    fine = th[np.flatnonzero(np.sign(u[1:]) != np.sign(u[:-1]))]
    assert t.size == fine.size
    np.testing.assert_allclose(t, fine, atol=4e-6)
    assert np.abs(b.synthesis(t) @ x).max() < 1e-13
