"""Landing analysis: where the response goes from a fold, against the branch it should reach.

A hardening Duffing oscillator (c = 0.1, k3 = 1, F = 0.3, H = 3) has two folds.  Beyond the
upper one the response must fall to the low-amplitude part of the curve (beyond the lower fold's
index), beyond the lower one it must climb to the resonant part (before the upper fold's index):
both are period-1 orbits of the same traced branch.  The landed orbit must be a stable solution
there, and an independent time integration from the fold's orbit must reach its amplitude.
"""
from __future__ import annotations

import numpy as np
import pytest

import hbcont
from hbcont.options import LandingOptions
from hbcont.problem import build_model
from hbcont.timedomain import SteadyStateOptions, state_from_hb, steady_state

CONFIG = {"model": "duffing", "duffing": {"damping": 0.1, "cubic": 1.0, "force": 0.3},
          "analysis": {"harmonics": 3, "omega_min": 0.5, "omega_max": 3.0}}


@pytest.fixture(scope="module")
def landed():
    return hbcont.landings(CONFIG)


def test_each_fold_lands_on_the_other_part_of_the_branch(landed):
    primary = landed[0]
    assert len(landed) == 1                               # nothing new to seed: both land on the traced curve
    folds = sorted(int(i) for i in primary.folds.index)
    assert len(folds) == 2 and len(primary.landings) == 2
    for row in primary.landings.rows():
        assert (row["from_kind"], row["kind"], row["period"], row["branch"]) == ("fold", "period-1", 1, "continuation")
        if row["index"] == folds[0]:                      # the resonant part ends: fall beyond the other fold
            assert row["branch_index"] > folds[1] and row["omega_landed"] > row["omega"]
        else:                                             # the low part ends: climb to the resonant part
            assert row["index"] == folds[1]
            assert row["branch_index"] < folds[0] and row["omega_landed"] < row["omega"]
        assert primary.stable[row["branch_index"]]


def test_the_landed_orbit_is_a_stable_solution_and_what_a_time_integration_reaches(landed):
    primary = landed[0]
    model = build_model(CONFIG)
    system = hbcont.build_system(CONFIG)
    for row in primary.landings.rows():
        W = row["omega_landed"]
        points = hbcont.solve(CONFIG, W)                      # every solution there, with stability
        match = np.argmin(np.abs(points.amplitude - row["amplitude"]))
        assert points.amplitude[match] == pytest.approx(row["amplitude"], rel=1e-9) and points.stable[match]
        # independently: integrate from the fold's orbit at W and read the amplitude off the time series
        fold = system.from_coefficients(primary.coefficients[row["index"]])
        r = steady_state(model, W, harmonics=3, initial_state=state_from_hb(system.res, fold, W),
                         options=SteadyStateOptions(tol=1e-9))
        assert r.success
        assert r.observables["amplitude"] == pytest.approx(row["amplitude"], rel=1e-4)   # H = 3 truncation


def test_the_table_is_stored_and_read_back(landed, tmp_path):
    path = tmp_path / "landings.h5"
    hbcont.save(landed, path)
    back = hbcont.load(path, "continuation")
    assert set(back.landings.columns) == set(landed[0].landings.columns)
    for col, v in landed[0].landings.columns.items():
        np.testing.assert_array_equal(back.landings.columns[col], v, err_msg=col)
    assert landed[0].attrs["landings"][0].startswith("jump at Omega = ")


def test_bad_input_is_an_input_error():
    with pytest.raises(hbcont.InputError):
        hbcont.landings()
    with pytest.raises(hbcont.InputError):
        LandingOptions(kinds=("branch-point",))
    b = hbcont.trace(CONFIG, stability=False)
    with pytest.raises(hbcont.InputError):
        hbcont.landings(branch=b)
