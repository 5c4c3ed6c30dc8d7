"""Pseudo-arclength continuation on curves with known folds (no harmonic balance)."""
import numpy as np
import pytest

from hbcont.continuation.palc import PALCStepper, continue_branch
from hbcont.errors import InputError, Termination
from hbcont.options import ContinuationOptions


class Circle:
    """x^2 + lam^2 = 1: folds at lam = +-1 (x = 0)."""

    def linearize(self, x, lam, need_lambda=True):
        return np.array([x[0] ** 2 + lam ** 2 - 1.0]), np.array([[2 * x[0]]]), np.array([2 * lam])


class Parabola:
    """x^2 = lam: one fold at lam = 0."""

    def linearize(self, x, lam, need_lambda=True):
        return np.array([x[0] ** 2 - lam]), np.array([[2 * x[0]]]), np.array([-1.0])


class SCurve:
    """lam = x^3 - x in two unknowns (the second decoupled: y = 2 x): folds at lam = -+2/(3 sqrt 3)."""

    def linearize(self, x, lam, need_lambda=True):
        r = np.array([x[0] ** 3 - x[0] - lam, x[1] - 2.0 * x[0]])
        J = np.array([[3 * x[0] ** 2 - 1.0, 0.0], [-2.0, 1.0]])
        return r, J, np.array([-1.0, 0.0])


PLAIN = ContinuationOptions(scaling="none", ds_max=0.1)
FOLD_S = 2.0 / (3.0 * np.sqrt(3.0))


def test_circle_passes_fold_and_returns():
    res = continue_branch(Circle(), np.array([-0.8]), 0.6, 1.5, options=PLAIN, window=(0.0, 1.5))
    assert res.termination is Termination.LEFT_WINDOW   # it came back to the start side
    assert "left the window" in res.message
    assert len(res.folds) == 1
    _, fold = res.folds[0]
    assert fold.status == "located"
    assert abs(fold.lam - 1.0) < 1e-10 and abs(fold.x[0]) < 1e-5  # x ~ sqrt(lam error)
    # every point lies on the circle and the branch came back on the upper half to lam = 0
    assert np.max(np.abs(res.x[:, 0] ** 2 + res.lam ** 2 - 1.0)) < 1e-10
    assert res.lam[-1] == 0.0 and abs(res.x[-1, 0] - 1.0) < 1e-10
    assert len(res.lam) < 60


def test_parabola_fold_located_to_1e10():
    res = continue_branch(Parabola(), np.array([-1.0]), 1.0, -1.0, options=PLAIN)
    assert len(res.folds) == 1
    _, fold = res.folds[0]
    assert abs(fold.lam) < 1e-10
    assert res.termination is Termination.LEFT_WINDOW
    assert abs(res.lam[-1] - 1.0) < 1e-14 and abs(res.x[-1, 0] - 1.0) < 1e-10


@pytest.mark.parametrize("corrector", ["keller", "moore-penrose"])
@pytest.mark.parametrize("predictor", ["tangent", "secant"])
def test_s_curve_two_folds(corrector, predictor):
    opts = PLAIN.replace(corrector=corrector, predictor=predictor)
    res = continue_branch(SCurve(), np.array([-1.5, -3.0]), -1.875, 2.0, options=opts)
    assert res.termination is Termination.REACHED_END
    lams = sorted(f.lam for _, f in res.folds)
    assert len(lams) == 2
    assert abs(lams[0] + FOLD_S) < 1e-10 and abs(lams[1] - FOLD_S) < 1e-10
    xs = sorted(f.x[0] for _, f in res.folds)
    assert abs(xs[0] + 1 / np.sqrt(3)) < 1e-6 and abs(xs[1] - 1 / np.sqrt(3)) < 1e-6
    # fold points are inserted: the point list is ordered along the curve (x increases monotonically)
    assert np.all(np.diff(res.x[:, 0]) > 0)
    assert len(res.lam) < 200


def test_relative_scaling_follows_decades_without_runaway():
    """u = exp(lam): the amplitude spans 8 decades; relative steps keep the count modest."""

    class Exp:
        def linearize(self, x, lam, need_lambda=True):
            return np.array([x[0] - np.exp(lam)]), np.array([[1.0]]), np.array([-np.exp(lam)])

    rel = continue_branch(Exp(), np.array([np.exp(-9.0)]), -9.0, 9.0, options=ContinuationOptions())
    assert rel.termination is Termination.REACHED_END
    steps = np.diff(np.log(rel.x[:, 0]))
    assert np.max(np.abs(steps)) < 0.2            # no point skips more than ~20 % in amplitude
    assert len(rel.lam) < 400


def test_step_below_minimum_terminates_with_message():
    class Kink:  # |x| - lam = 0 has a corner at lam = 0 that the corrector cannot pass smoothly
        def linearize(self, x, lam, need_lambda=True):
            return np.array([x[0] ** 2 + lam]), np.array([[2 * x[0]]]), np.array([np.nan if lam > -1e-3 else 1.0])

    res = continue_branch(Kink(), np.array([1.0]), -1.0, 1.0, options=PLAIN.replace(ds_min=1e-4))
    assert res.termination is Termination.DS_BELOW_MIN
    assert "ds_min" in res.message and "lam =" in res.message


def test_max_steps_and_user_stop():
    res = continue_branch(SCurve(), np.array([-1.5, -3.0]), -1.875, 2.0, options=PLAIN.replace(max_steps=5))
    assert res.termination is Termination.MAX_STEPS and "max_steps" in res.message
    calls = []
    res = continue_branch(SCurve(), np.array([-1.5, -3.0]), -1.875, 2.0, options=PLAIN,
                          should_stop=lambda: calls.append(1) or len(calls) > 3)
    assert res.termination is Termination.USER_STOP
    assert len(res.lam) == 4


def test_start_failure_is_reported():
    class NoRoot:
        def linearize(self, x, lam, need_lambda=True):
            return np.array([x[0] ** 2 + 1.0]), np.array([[2 * x[0]]]), np.array([0.0])

    res = continue_branch(NoRoot(), np.array([1.0]), 0.0, 1.0, options=PLAIN)
    assert res.termination is Termination.START_FAILED
    assert "start point" in res.message


def test_stepper_can_be_driven_by_hand():
    st = PALCStepper(SCurve(), np.array([-1.5, -3.0]), -1.875, options=PLAIN)
    lams = [st.lam]
    for _ in range(10):
        st.step()
        lams.append(st.lam)
    assert np.all(np.diff(lams) > 0)   # still on the first rising part
    assert st.counters["steps"] == 10


@pytest.mark.parametrize("bad", [dict(ds_min=1.0), dict(predictor="cubic"), dict(corrector="x"),
                                 dict(max_angle=95.0), dict(max_steps=0), dict(step_shrink=1.5)])
def test_options_validated(bad):
    with pytest.raises(InputError):
        ContinuationOptions(**bad)
