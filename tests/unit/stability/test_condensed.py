"""Stability through the hull's receptance (hbcont.stability.condensed, issue 15 item 2).

Independent checks: the far-field power series of the receptance against the direct modal sum;
the condensed problem's exponents against Hill's method on the full state with every hull mode
kept and the same window H_s = H (the condensed matrix is that Hill matrix's Schur complement,
so the two agree up to the choice of copies); a point whose window cannot hold the isolator
(the rigid ship at Omega = 0.088, H = 7, where the H = 7 orbit itself is 1e-2 off) is reported
unresolved, not given a wrong multiplier.  Shooting is the reference in
tests/validation/test_floquet.py.
"""
import numpy as np
import pytest

import hbcont
from hbcont.hb.condensed_hull import FAR_FACTOR, CondensedHull
from hbcont.options import StabilityOptions
from hbcont.problem import build_system
from hbcont.stability.condensed import build_window, scaled_receptance
from hbcont.stability.condensed_points import OK, UNRESOLVED, condensed_multipliers
from hbcont.stability.multipliers import points_multipliers

PAPER = "studies/paper/paper.toml"
H = 7
MU_TOL = 1e-6            # largest |mu|, condensed against full-state Hill (measured <= 4e-7 on the ship's branch)


def _ship(modes, harmonics=H):
    cfg = hbcont.load_config(PAPER).set_value("ship.elastic_modes", modes).with_overrides(harmonics=harmonics)
    return cfg, build_system(cfg)


def _point(cfg, system, W):
    pts = hbcont.solve(cfg, W, stability=False)
    return system.from_coefficients(pts.coefficients[0])


def test_far_field_series_matches_the_modal_sum():
    rng = np.random.default_rng(3)
    Xi = np.sort(rng.uniform(0.5, 400.0, 300))
    z = 0.02 * Xi
    a = rng.uniform(0.1, 1.0, 300)
    hull = CondensedHull.from_modes(Xi, z, a)
    lam_max = 20.0
    n = hull.explicit(lam_max)
    assert 0 < n < hull.groups and np.all(hull.Xi[n:] > FAR_FACTOR * lam_max)
    lam = np.array([0.3 + 5j, -0.1 + 19j, 2.0 - 11j])
    direct = np.sum(hull.a[n:] / (lam[:, None] ** 2 + hull.z[n:] * lam[:, None] + hull.Xi[n:] ** 2), axis=1)
    series = np.polyval(hull.far_moments(n)[::-1], lam)
    assert np.max(np.abs(series - direct) / np.abs(direct)) < 1e-10


def test_equal_modes_are_grouped_and_their_other_pairs_sit_at_the_poles():
    hull = CondensedHull.from_modes([1.0, 2.0, 2.0, 3.0], [0.1, 0.2, 0.2, 0.3], [1.0, 0.5, 0.25, 0.0])
    assert hull.groups == 3 and list(hull.multiplicity) == [1, 2, 1]
    assert np.isclose(hull.a[1], 0.75)
    assert list(hull.coupled(3)) == [0, 1]
    free = hull.uncoupled(3)               # one pair of the double group, the uncoupled group's pair
    assert free.size == 4
    double, single = free[[0, 2]], free[[1, 3]]       # r_plus of each group, then r_minus
    assert np.allclose(double ** 2 + 0.2 * double + 4.0, 0.0, atol=1e-12)
    assert np.allclose(single ** 2 + 0.3 * single + 9.0, 0.0, atol=1e-12)


def test_scaled_receptance_is_finite_at_a_pole_and_equals_sigma_D_elsewhere():
    cfg, system = _ship(3)
    x = _point(cfg, system, 1.0)
    ps = system.variational_systems([x], [1.0], 2 * H, mode_cutoff=3.0)[0]
    w = build_window([ps], H, np.array([50.0]))
    hull = ps.hull
    r = hull.r_plus[2]
    lam = np.array([[r, r + 0.3 + 0.1j]])
    sig, Dh, dDh = scaled_receptance(w, lam, np.array([0]))
    assert np.all(np.isfinite(Dh)) and abs(sig[0, 0]) == 0.0 and abs(Dh[0, 0]) > 0.0
    L = lam[0, 1]
    G = np.sum(hull.a / (L ** 2 + hull.z * L + hull.Xi ** 2))
    assert abs(Dh[0, 1] - sig[0, 1] * (1.0 + L ** 2 * G)) < 1e-10 * abs(Dh[0, 1])


@pytest.mark.parametrize("W", [0.35, 0.8, 1.6, 2.6])
def test_condensed_equals_full_state_hill_with_every_mode(W):
    cfg, system = _ship(12)
    x = _point(cfg, system, W)
    ps = system.variational_systems([x], [W], 2 * H, mode_cutoff=None)
    mu, status = condensed_multipliers(ps, StabilityOptions())[0]
    assert status == OK
    full = points_multipliers(system, [x], [W], StabilityOptions(method="hill", max_size=10 ** 6,
                                                                   mode_cutoff=None))[0]
    assert mu.size == full.size == ps[0].n
    assert abs(np.max(np.abs(mu)) - np.max(np.abs(full))) < MU_TOL


def test_cost_does_not_grow_with_the_hull_modes():
    """300 modes: the explicit groups of the window are those below FAR_FACTOR times its largest |lam|."""
    cfg, system = _ship(300)
    x = _point(cfg, system, 0.5)
    ps = system.variational_systems([x], [0.5], 2 * H, mode_cutoff=3.0)[0]
    w = build_window([ps], H, np.array([10.0]))
    assert ps.hull.groups >= 300 and w.a.shape[1] < 20
    mu3, s3 = condensed_multipliers(system.variational_systems([x], [0.5], 2 * H, mode_cutoff=3.0))[0]
    assert s3 == OK and mu3.size == ps.n


def test_the_rigid_ships_superharmonic_point_is_unresolved_and_goes_to_the_monodromy():
    cfg, system = _ship(0)
    W = 0.088
    x = _point(cfg, system, W)
    ps = system.variational_systems([x], [W], 2 * H, mode_cutoff=3.0)
    _, status = condensed_multipliers(ps, StabilityOptions())[0]
    assert status == UNRESOLVED
    auto = points_multipliers(system, [x], [W], StabilityOptions(condensed=True))[0]
    mono = points_multipliers(system, [x], [W], StabilityOptions(method="monodromy"))[0]
    assert np.allclose(auto, mono)
