"""Branch switching at simple branch points of residuals with known branches."""
from __future__ import annotations

import numpy as np

from hbcont.continuation.switching import bifurcating_direction, switch_branch
from hbcont.errors import Termination
from hbcont.options import ContinuationOptions


class Pitchfork:
    """R = (x0 - lam, x1 (x0 - x1^2)): the primary branch x1 = 0, x0 = lam, and x1 = +-sqrt(lam) from lam = 0."""

    n_unknowns = 2

    def residual(self, x, lam):
        return np.array([x[0] - lam, x[1] * (x[0] - x[1] ** 2)])

    def linearize(self, x, lam, need_lambda=True):
        J = np.array([[1.0, 0.0], [x[1], x[0] - 3 * x[1] ** 2]])
        return self.residual(x, lam), J, (np.array([-1.0, 0.0]) if need_lambda else None)


class Transcritical:
    """R = (x0 - lam, x1 (x1 - x0)) shifted: primary x1 = 0 crosses x1 = x0 = lam at lam = 1 (x0 = 1)."""

    n_unknowns = 2

    def residual(self, x, lam):
        return np.array([x[0] - lam, x[1] * (x[1] - (x[0] - 1.0))])

    def linearize(self, x, lam, need_lambda=True):
        J = np.array([[1.0, 0.0], [-x[1], 2 * x[1] - (x[0] - 1.0)]])
        return self.residual(x, lam), J, (np.array([-1.0, 0.0]) if need_lambda else None)


def test_pitchfork_direction_is_perpendicular_to_the_primary_branch():
    d = bifurcating_direction(Pitchfork(), np.array([0.0, 0.0]), 0.0, np.array([1.0, 0.0, 1.0]))
    np.testing.assert_allclose(np.abs(d), [0.0, 1.0, 0.0], atol=1e-12)


def test_switching_at_a_pitchfork_follows_both_halves_of_the_parabola():
    halves = switch_branch(Pitchfork(), np.array([0.0, 0.0]), 0.0, np.array([1.0, 0.0, 1.0]), (-1.0, 1.0),
                           options=ContinuationOptions(ds_max=0.05))
    assert len(halves) == 2
    signs = []
    for h in halves:
        assert h.termination is Termination.REACHED_END, h.message
        assert h.lam[0] == 0.0 and np.all(h.lam >= -1e-12)         # the new branch lives at lam >= 0
        x0, x1, lam = h.x[1:, 0], h.x[1:, 1], h.lam[1:]
        np.testing.assert_allclose(x0, lam, atol=1e-12)
        np.testing.assert_allclose(x1 ** 2, lam, atol=1e-10)     # x1 = +-sqrt(lam): not the primary x1 = 0
        assert np.all(np.abs(x1) > 0)
        assert h.lam[-1] == 1.0
        signs.append(np.sign(x1[-1]))
    assert sorted(signs) == [-1.0, 1.0]


def test_switching_at_a_transcritical_point_reaches_the_other_line():
    halves = switch_branch(Transcritical(), np.array([1.0, 0.0]), 1.0, np.array([1.0, 0.0, 1.0]), (0.0, 2.0),
                           options=ContinuationOptions(ds_max=0.05))
    for h in halves:
        assert h.termination is Termination.REACHED_END, h.message
        np.testing.assert_allclose(h.x[1:, 1], h.x[1:, 0] - 1.0, atol=1e-9)   # on x1 = x0 - 1, not x1 = 0
    assert {float(h.lam[-1]) for h in halves} == {0.0, 2.0}


def test_stop_when_ends_a_half_with_an_event():
    halves = switch_branch(Pitchfork(), np.array([0.0, 0.0]), 0.0, np.array([1.0, 0.0, 1.0]), (-1.0, 1.0),
                           stop_when=lambda x, lam: "far enough" if lam > 0.25 else None)
    for h in halves:
        assert h.termination is Termination.EVENT and "far enough" in h.message
        assert 0.25 < h.lam[-1] < 0.5
