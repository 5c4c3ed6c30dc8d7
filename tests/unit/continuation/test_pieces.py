"""pieces.continue_through and is_closed on curves with known shape (no harmonic balance).

``old_runs`` is the continuation part of ``continuation_from`` in studies/jumps/run.py as of
commit b3aa88d (before it moved to the library): the library must give the same runs.
"""
from __future__ import annotations

import numpy as np
import pytest

from hbcont.continuation.palc import continue_branch
from hbcont.continuation.pieces import continue_through, is_closed
from hbcont.errors import Termination
from hbcont.options import ContinuationOptions


class Ring:
    """x^2 + (lam - 1)^2 = r^2: a closed curve (an isola) in lam in [1 - r, 1 + r]."""

    n_unknowns = 1

    def __init__(self, r=0.5):
        self.r = r

    def residual(self, x, lam):
        return np.array([x[0] ** 2 + (lam - 1.0) ** 2 - self.r ** 2])

    def linearize(self, x, lam, need_lambda=True):
        return self.residual(x, lam), np.array([[2 * x[0]]]), np.array([2 * (lam - 1.0)]) if need_lambda else None


class Tilted:
    """x = lam^2 / 4 - 1 (one branch across every window: no fold)."""

    n_unknowns = 1

    def residual(self, x, lam):
        return np.array([x[0] - 0.25 * lam ** 2 + 1.0])

    def linearize(self, x, lam, need_lambda=True):
        return self.residual(x, lam), np.array([[1.0]]), np.array([-0.5 * lam]) if need_lambda else None


class Hairpin:
    """lam = 2 - x^2 (a fold at lam = 2): from the window end 1 the curve leaves and comes back to 1."""

    n_unknowns = 1

    def residual(self, x, lam):
        return np.array([lam - 2.0 + x[0] ** 2])

    def linearize(self, x, lam, need_lambda=True):
        return self.residual(x, lam), np.array([[2 * x[0]]]), np.array([1.0]) if need_lambda else None


OPTS = ContinuationOptions(scaling="none", ds_max=0.05)


def old_runs(system, x0, omega, lo, hi, opts):
    """The runs of continuation_from (studies/jumps/run.py) without the branch building."""
    if omega >= hi:
        runs = [("down", lo, (lo, hi))]
    elif omega <= lo:
        runs = [("up", hi, (lo, hi))]
    else:
        runs = [("up", hi, (omega, hi)), ("down", lo, (lo, omega))]
    return [(tag, continue_branch(system, x0, omega, end, options=opts, window=window, lam_name="Omega"))
            for tag, end, window in runs]


CASES = {
    "isola from inside": (Ring(), np.array([0.5]), 1.0, (0.0, 3.0)),
    "isola from near its fold": (Ring(), np.array([0.3]), 1.4, (0.0, 3.0)),
    "open curve from inside": (Tilted(), np.array([0.0]), 2.0, (1.0, 3.0)),
    "open curve from the lower end": (Tilted(), np.array([-0.75]), 1.0, (1.0, 3.0)),
    "open curve from the upper end": (Tilted(), np.array([1.25]), 3.0, (1.0, 3.0)),
    "detached piece from the lower end": (Hairpin(), np.array([-1.0]), 1.0, (1.0, 3.0)),
}


@pytest.mark.parametrize("key", sorted(CASES))
def test_continue_through_equals_the_study_runs(key):
    system, x0, lam, (lo, hi) = CASES[key]
    new = continue_through(system, x0, lam, (lo, hi), OPTS)
    old = old_runs(system, x0, lam, lo, hi, OPTS)
    assert [t for t, _ in new] == [t for t, _ in old]
    for (_, a), (_, b) in zip(new, old):
        assert a.termination is b.termination and a.message == b.message
        assert np.array_equal(a.lam, b.lam) and np.array_equal(a.x, b.x)
        assert [i for i, _ in a.folds] == [i for i, _ in b.folds]


def test_an_isola_is_closed_and_its_halves_meet():
    system, x0, lam, window = CASES["isola from inside"]
    runs = continue_through(system, x0, lam, window, OPTS)
    assert [t for t, _ in runs] == ["up", "down"] and is_closed(runs)
    for tag, r in runs:
        assert r.termination is Termination.LEFT_WINDOW
        assert np.max(np.abs(r.x[:, 0] ** 2 + (r.lam - 1.0) ** 2 - 0.25)) < 1e-9     # on the ring
        assert len(r.folds) == 1 and abs(r.folds[0][1].lam - (1.5 if tag == "up" else 0.5)) < 1e-8
        assert r.lam[-1] == pytest.approx(1.0) and r.x[-1, 0] == pytest.approx(-0.5)  # back at the start, other side


def test_open_curves_and_runs_from_an_end_are_not_closed():
    for key in ("open curve from inside", "open curve from the lower end", "open curve from the upper end",
                "detached piece from the lower end"):
        system, x0, lam, window = CASES[key]
        runs = continue_through(system, x0, lam, window, OPTS)
        assert not is_closed(runs), key
        assert len(runs) == (2 if key == "open curve from inside" else 1)
    system, x0, lam, window = CASES["open curve from inside"]
    up, down = (r for _, r in continue_through(system, x0, lam, window, OPTS))
    assert up.termination is down.termination is Termination.REACHED_END
    assert up.lam[-1] == pytest.approx(3.0) and down.lam[-1] == pytest.approx(1.0)
    system, x0, lam, window = CASES["detached piece from the lower end"]
    ((tag, r),) = continue_through(system, x0, lam, window, OPTS)
    assert tag == "up" and len(r.folds) == 1 and r.lam[-1] == pytest.approx(1.0) and r.x[-1, 0] == \
        pytest.approx(1.0)
