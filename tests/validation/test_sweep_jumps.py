"""Naive sweeps of the rigid ship with a hardening isolator (q = 2, p = 1, lambda = L).

The up sweep follows the large-amplitude branch and falls off it past the
right-hand fold; the down sweep follows the small-amplitude branch and jumps up
past the left-hand fold.  Independently, the number of H = 1 solutions at one
frequency (PaperFirstHarmonic.all_solutions, an amplitude scan) is 3 between
the folds and 1 outside; the fold frequencies are found here by bisection on
that count and must lie inside the sweeps' jump intervals.
"""
from __future__ import annotations

import numpy as np
import pytest

import hbcont
from hbcont.hb.first_harmonic import PaperFirstHarmonic

#: a fine amplitude scan, so that two roots close to a fold are still told apart
SCAN = dict(d_min=1e-4, d_max=10.0, per_decade=20000)


@pytest.fixture(scope="module")
def rigid_system():
    from conftest import RIGID_Q2_CONFIG  # (tests/ is on sys.path)

    return PaperFirstHarmonic(hbcont.build_model(RIGID_Q2_CONFIG))


def _count(system, Omega):
    return len(system.all_solutions(Omega, **SCAN))


def _bisect_count_change(system, inside, outside, tol=1e-7):
    """Omega where the solution count changes from 3 (at ``inside``) to 1 (at ``outside``)."""
    assert _count(system, inside) == 3 and _count(system, outside) == 1
    while abs(outside - inside) > tol:
        mid = 0.5 * (inside + outside)
        n = _count(system, mid)
        assert n in (1, 3), f"{n} solutions at Omega = {mid}"
        if n == 3:
            inside = mid
        else:
            outside = mid
    return 0.5 * (inside + outside)


def test_one_jump_each_way(rigid_q2_sweeps):
    up, down = rigid_q2_sweeps["up"], rigid_q2_sweeps["down"]
    assert up.success and down.success
    assert len(up.jumps) == 1, f"up-sweep jumps: {up.jumps.columns}"
    assert len(down.jumps) == 1, f"down-sweep jumps: {down.jumps.columns}"
    ju, jd = next(up.jumps.rows()), next(down.jumps.rows())
    assert ju["omega_after"] > ju["omega_before"] and jd["omega_after"] < jd["omega_before"]
    assert ju["omega_before"] > jd["omega_before"], "the up-jump must lie above the down-jump (hardening)"
    # the up sweep falls down, the down sweep jumps up
    assert ju["amplitude_after"] < 0.5 * ju["amplitude_before"]
    assert jd["amplitude_after"] > 2.0 * jd["amplitude_before"]
    # the stated frequencies: near 0.61 (up) and 0.33 (down), within the sweep step
    assert abs(ju["omega_before"] - 0.61) <= 0.011 and abs(jd["omega_after"] - 0.33) <= 0.011
    # the table agrees with the arrays it indexes
    i = ju["index"]
    assert up.omega[i] == ju["omega_after"] and up.omega[i - 1] == ju["omega_before"]
    assert up.amplitude[i] == ju["amplitude_after"]


@pytest.mark.parametrize("Omega,count", [(0.1, 1), (0.25, 1), (0.38, 3), (0.45, 3), (0.55, 3), (0.7, 1), (1.5, 1)])
def test_solution_count(rigid_system, Omega, count):
    sols = rigid_system.all_solutions(Omega, **SCAN)
    assert len(sols) == count, f"{len(sols)} solutions at Omega = {Omega}: {[np.hypot(*x) for x in sols]}"
    for X in sols:
        r = rigid_system.residual(X, Omega)
        assert np.max(np.abs(r)) < 1e-10 * max(1.0, np.hypot(*X))


def test_jump_intervals_bracket_the_folds(rigid_system, rigid_q2_sweeps):
    up, down = rigid_q2_sweeps["up"], rigid_q2_sweeps["down"]
    ju, jd = next(up.jumps.rows()), next(down.jumps.rows())
    right_fold = _bisect_count_change(rigid_system, 0.45, 0.8)
    left_fold = _bisect_count_change(rigid_system, 0.45, 0.2)
    assert ju["omega_before"] <= right_fold <= ju["omega_after"], (
        f"up jump [{ju['omega_before']}, {ju['omega_after']}] does not contain the fold {right_fold:.7f}")
    assert jd["omega_after"] <= left_fold <= jd["omega_before"], (
        f"down jump [{jd['omega_after']}, {jd['omega_before']}] does not contain the fold {left_fold:.7f}")


def test_sweeps_follow_the_outer_branches(rigid_system, rigid_q2_sweeps):
    """Between the folds the up sweep is on the largest solution, the down sweep on the smallest."""
    up, down = rigid_q2_sweeps["up"], rigid_q2_sweeps["down"]
    for Omega in (0.4, 0.5, 0.6):
        amps = sorted(np.hypot(*x) for x in rigid_system.all_solutions(Omega, **SCAN))
        assert len(amps) == 3
        iu = int(np.argmin(np.abs(up.omega - Omega)))
        idn = int(np.argmin(np.abs(down.omega - Omega)))
        assert abs(up.omega[iu] - Omega) < 1e-9 and abs(down.omega[idn] - Omega) < 1e-9
        assert up.amplitude[iu] == pytest.approx(amps[-1], rel=1e-8)
        assert down.amplitude[idn] == pytest.approx(amps[0], rel=1e-8)


def test_sweep_directions_and_grid(rigid_q2_sweeps):
    up, down = rigid_q2_sweeps["up"], rigid_q2_sweeps["down"]
    assert up.kind == "sweep-up" and down.kind == "sweep-down"
    assert np.all(np.diff(up.omega) > 0) and np.all(np.diff(down.omega) < 0)
    assert up.omega[0] == pytest.approx(0.05) and up.omega[-1] == pytest.approx(3.0)
    assert down.omega[0] == pytest.approx(3.0) and down.omega[-1] == pytest.approx(0.05)
    np.testing.assert_allclose(np.abs(np.diff(up.omega)), 0.01, rtol=1e-9)
    # outside the fold region both sweeps are on the same (unique) solution
    for Omega in (0.1, 0.2, 0.8, 2.0):
        iu = int(np.argmin(np.abs(up.omega - Omega)))
        idn = int(np.argmin(np.abs(down.omega - Omega)))
        assert up.amplitude[iu] == pytest.approx(down.amplitude[idn], rel=1e-9)


@pytest.mark.parametrize("method", ["paper", "hbm"])
def test_both_h1_methods_give_the_same_sweep(rigid_q2_sweeps, rigid_q2_config, method):
    """The closed form (method = "paper") and the H = 1 harmonic balance agree point by point."""
    b = hbcont.sweep(rigid_q2_config, "up", step=0.01, method=method)
    ref = rigid_q2_sweeps["up"]
    np.testing.assert_array_equal(b.omega, ref.omega)
    np.testing.assert_allclose(b.amplitude, ref.amplitude, rtol=1e-10)
    np.testing.assert_allclose(b.coefficients, ref.coefficients, rtol=0,
                               atol=1e-10 * np.max(np.abs(ref.coefficients)))
    np.testing.assert_array_equal(b.jumps.index, ref.jumps.index)
