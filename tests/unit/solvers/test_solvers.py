"""Newton's method and the natural-parameter sweep on problems with known answers."""
from __future__ import annotations

import numpy as np
import pytest

import hbcont
from hbcont.continuation.sweep import natural_sweep, sweep_grid
from hbcont.errors import Termination
from hbcont.options import NewtonOptions, SweepOptions
from hbcont.solvers.newton import newton


def test_newton_finds_known_root():
    # x^2 + y^2 = 4, x = y  ->  (sqrt 2, sqrt 2)
    fun = lambda z: (np.array([z[0] ** 2 + z[1] ** 2 - 4, z[0] - z[1]]),  # noqa: E731
                     np.array([[2 * z[0], 2 * z[1]], [1.0, -1.0]]))
    r = newton(fun, [1.0, 0.5])
    assert r.converged
    np.testing.assert_allclose(r.x, [np.sqrt(2), np.sqrt(2)], rtol=1e-14)
    assert r.nit <= 8
    assert r.residual_norm < 1e-14


def test_newton_quadratic_convergence():
    errors = []
    root = np.cbrt(2.0)

    def fun(z):
        errors.append(abs(z[0] - root))
        return np.array([z[0] ** 3 - 2.0]), np.array([[3 * z[0] ** 2]])

    r = newton(fun, [1.5], NewtonOptions(backtrack=0))
    assert r.converged
    e = [x for x in errors if x > 1e-13]
    # e_{k+1} ~ C e_k^2 with C = f''/(2 f') = 1/root
    for a, b in zip(e[1:-1], e[2:]):
        assert b <= 2.0 * a ** 2 / root


def test_newton_reports_failures():
    singular = newton(lambda z: (np.array([1.0]), np.array([[0.0]])), [0.0])
    assert not singular.converged and "singular" in singular.message
    budget = newton(lambda z: (np.array([np.cos(z[0]) * 10 + 20]), np.array([[-10 * np.sin(z[0])]])), [0.3],
                    NewtonOptions(max_iter=5))
    assert not budget.converged and budget.nit <= 5
    nan = newton(lambda z: (np.array([np.nan]), np.array([[1.0]])), [0.0])
    assert not nan.converged


@pytest.mark.parametrize("bad", [dict(xtol=0.0), dict(max_iter=0), dict(backtrack=-1), dict(max_iter=2.5)])
def test_newton_options_validated(bad):
    with pytest.raises(hbcont.InputError):
        NewtonOptions(**bad)


@pytest.mark.parametrize("bad", [dict(step=0.0), dict(step=-0.1), dict(same_rtol=0.0)])
def test_sweep_options_validated(bad):
    with pytest.raises(hbcont.InputError):
        SweepOptions(**bad)


@pytest.mark.parametrize("a,b,step,n", [(0.05, 3.0, 0.01, 296), (3.0, 0.05, 0.01, 296), (0.0, 1.0, 0.3, 5),
                                        (0.0, 1.0, 0.25, 5), (1.0, 0.0, 0.3, 5)])
def test_sweep_grid(a, b, step, n):
    g = sweep_grid(a, b, step)
    assert g.size == n
    assert g[0] == a and g[-1] == pytest.approx(b, abs=1e-12)
    d = np.diff(g)
    assert np.all(np.sign(d) == np.sign(b - a))
    assert np.all(np.abs(d[:-1]) == pytest.approx(step, rel=1e-9)) and abs(d[-1]) <= step * (1 + 1e-9)


class _Fold:
    """R(x, lam) = x^3 - 3x - lam: an S-curve with folds at lam = -2 (x = 1) and lam = +2 (x = -1)."""

    def residual(self, x, lam):
        return np.array([x[0] ** 3 - 3 * x[0] - lam])

    def linearize(self, x, lam, need_lambda=True):
        return self.residual(x, lam), np.array([[3 * x[0] ** 2 - 3]]), (np.array([-1.0]) if need_lambda else None)

    def initial_guess(self, lam):
        return np.array([-2.5 if lam < 0 else 2.5])

    def candidate_starts(self, lam):  # the protocol of natural_sweep (hbcont._typing.StartingResidual)
        return [self.initial_guess(lam)]


def test_natural_sweep_jumps_at_the_fold():
    """Up in lam from -4 on the lower branch x < -1: it ends at the fold lam = 2 and jumps."""
    res = natural_sweep(_Fold(), -4.0, 4.0, options=SweepOptions(step=0.1))
    assert res.termination is Termination.REACHED_END
    assert len(res.jumps) == 1
    j = res.jumps[0]
    assert j.lam_before <= 2.0 <= j.lam_after
    assert res.x[j.index - 1][0] < -0.9 and res.x[j.index][0] > 1.9
    # every point solves the equation
    for x, lam in zip(res.x, res.lam):
        assert abs(x[0] ** 3 - 3 * x[0] - lam) < 1e-12
