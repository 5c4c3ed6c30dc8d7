"""Continuation through grazing points on residuals of known shape (no harmonic balance).

The monitors here are toys with the protocol of :class:`hbcont.hb.grazing.LawMonitor`: a signed
margin s(x, lam) whose sign change is the grazing point, and a zero count that changes by two
there.  The residuals have a kink of the kind a power law with exponent < 1 gives (a term
sign(d)|d|^1.5 with an unbounded second derivative at d = 0).
"""
from __future__ import annotations

import numpy as np
import pytest

from hbcont.continuation.palc import continue_branch
from hbcont.errors import Termination
from hbcont.options import ContinuationOptions, GrazingOptions


class Monitor:
    """s = sign * (x[0] - a): the 'grazing point' is x[0] = a; two 'zeros' more on the side s < 0."""

    def __init__(self, a, name="toy", sign=1.0):
        self.a, self.name, self.sign = a, name, sign

    def margin(self, x, lam, near=None):
        return self.sign * (float(x[0]) - self.a), 0.0

    def count(self, x, lam):
        return 4 if self.margin(x, lam)[0] < 0 else 2

    def pair_phase(self, x, lam):
        return 0.0


class KinkedLine:
    """x + 0.2 sign(x - a)|x - a|^1.5 = lam: monotone in lam, not twice differentiable at x = a."""

    n_unknowns = 1

    def __init__(self, a):
        self.a = a

    def residual(self, x, lam):
        d = x[0] - self.a
        return np.array([x[0] + 0.2 * np.sign(d) * abs(d) ** 1.5 - lam])

    def linearize(self, x, lam, need_lambda=True):
        d = x[0] - self.a
        return self.residual(x, lam), np.array([[1.0 + 0.3 * abs(d) ** 0.5]]), np.array([-1.0]) if need_lambda else None


class Circle:
    """(x - 2)^2 + lam^2 = 1: a fold at lam = 1, x = 2."""

    n_unknowns = 1

    def residual(self, x, lam):
        return np.array([(x[0] - 2.0) ** 2 + lam ** 2 - 1.0])

    def linearize(self, x, lam, need_lambda=True):
        return self.residual(x, lam), np.array([[2.0 * (x[0] - 2.0)]]), np.array([2.0 * lam]) if need_lambda else None


OPTS = ContinuationOptions(scaling="none", ds_max=0.05)


def test_two_grazing_points_are_located_and_their_brackets_inserted():
    a1, a2 = 0.3137, 0.7071
    res = continue_branch(KinkedLine(a1), np.array([0.0]), 0.0, 1.5, options=OPTS,
                          monitors=[Monitor(a1, "first", -1.0), Monitor(a2, "second", -1.0)])
    assert res.termination is Termination.REACHED_END
    assert [e.law for e in res.grazing] == ["first", "second"]
    for e, a in zip(res.grazing, (a1, a2)):
        assert e.status == "located"
        assert abs(e.lo[2]) < 1e-9 and abs(e.hi[2]) < 1e-9 and np.sign(e.lo[2]) != np.sign(e.hi[2])
        assert (e.count_before, e.count_after) == (2, 4)
        lam_exact = a + 0.2 * np.sign(a - a1) * abs(a - a1) ** 1.5
        assert abs(e.omega - lam_exact) < 1e-8
        for x, lam, _ in (e.lo, e.hi):      # the bracket points are points of the branch, in order
            i = int(np.flatnonzero(res.lam == lam)[0])
            assert res.x[i, 0] == x[0]
    assert np.all(np.diff(res.lam) > 0)            # inserted in branch order
    assert np.abs([KinkedLine(a1).residual(x, w)[0] for x, w in zip(res.x, res.lam)]).max() < 1e-12


def test_grazing_next_to_a_fold_in_the_same_step():
    """The monitor changes sign at x = 2.02, just past the fold at x = 2: both are located, in curve order."""
    res = continue_branch(Circle(), np.array([1.1]), 0.0, 2.0, options=ContinuationOptions(scaling="none"),
                          monitors=[Monitor(2.02)])
    assert [(f.status, round(f.lam, 10)) for _, f in res.folds] == [("located", 1.0)]
    (e,) = res.grazing
    assert e.status == "located" and abs(e.omega - np.sqrt(1.0 - 0.02 ** 2)) < 1e-8
    assert np.all(np.diff(res.x[:, 0]) > 0)        # x increases along this curve: nothing out of order
    assert res.termination is Termination.LEFT_WINDOW


def test_location_off_records_the_step_only():
    opts = OPTS.replace(grazing=GrazingOptions(locate=False))
    res = continue_branch(KinkedLine(0.5), np.array([0.0]), 0.0, 1.0, options=opts, monitors=[Monitor(0.5)])
    (e,) = res.grazing
    assert e.status == "not located" and e.lo is None
    assert not np.any(np.isin(res.lam, [0.5]))


def test_without_monitors_the_plain_stepper_runs():
    a = continue_branch(KinkedLine(0.5), np.array([0.0]), 0.0, 1.0, options=OPTS)
    b = continue_branch(KinkedLine(0.5), np.array([0.0]), 0.0, 1.0, options=OPTS, monitors=())
    assert a.grazing == [] and np.array_equal(a.lam, b.lam) and np.array_equal(a.x, b.x)


def test_grazing_options_from_a_stored_dict():
    stored = ContinuationOptions(grazing=GrazingOptions(near=0.05)).to_dict()
    assert ContinuationOptions(**stored).grazing == GrazingOptions(near=0.05)
    with pytest.raises(ValueError):
        ContinuationOptions(grazing={"nearness": 1.0})
