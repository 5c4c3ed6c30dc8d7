"""Floquet multipliers by shooting (hbcont.stability.shooting) against exact values and Hill's method.

Reference values and the distances excluded around bifurcations are measured
in ``studies/stability`` (``docs/stability.md``); in short:

* a linear ship's monodromy is exp(A T): shooting's multipliers equal the exact
  ones to 1e-10 by the variational equations and 4e-8 by finite differences;
* Duffing at H = 7: Hill and shooting agree on the label at every point but the
  fold points themselves (there the multiplier is 1 to within the HB error and
  the label is a convention: Hill takes the unstable side).  Their multipliers
  differ by at most 6.4e-8 farther than FOLD_DISTANCE = 1e-3 in Omega from a
  fold; closer the difference grows (6.0e-7 between 1e-4 and 1e-3, 3.7e-5 at a
  fold) with the HB truncation error of the orbit, because near a fold the
  orbit depends on Omega like sqrt(distance) (shooting moves the orbit by up to
  4e-8 relative beyond 1e-3, 1.8e-7 beyond 1e-4);
* the paper's ship (q = 2) at H = 7: labels (the branch's, and Hill's method
  alone) agree at every compared point with
  Omega >= 0.2 and farther than SHIP_DISTANCE = 5e-3 from a located fold or
  Neimark–Sacker point.  Below Omega = 0.2 the H = 7 orbit itself is not
  converged (shooting moves it by 1e-3 to 1 relative) and the two methods
  analyse different orbits; the study documents that region.  Near the
  flexible ship's Neimark–Sacker points the default Hill truncation
  (StabilityOptions.max_size caps H_s at 3 for 12 states) puts them 4e-4 from
  shooting's, hence the 5e-3.
"""
import numpy as np
import pytest

import hbcont
from hbcont.problem import build_system
from hbcont.errors import ConvergenceError, InputError
from hbcont.hb.ship_residual import ShipHarmonicBalance
from hbcont.models import IsolatorParameters, ShipModel
from hbcont.solvers.newton import newton
from hbcont.stability import (ShootingOptions, ShootingStatus, crossing_kind, floquet_multipliers_shooting,
                                      locate_stability_change, multiplier_distance, shooting)
from hbcont.stability.multipliers import point_multipliers
from hbcont.stability.condensed_points import OK, condensed_multipliers
from hbcont.options import StabilityOptions
from hbcont.timedomain import as_ode
from hbcont.timedomain.integrate import frequency_field, integrate, ivp_settings

DUFFING = {"model": "duffing", "duffing": {"damping": 0.04, "cubic": 1.0, "force": 0.3},
           "analysis": {"omega_min": 0.5, "omega_max": 3.0}}
PAPER = "studies/paper/paper.toml"
H = 7
FOLD_DISTANCE = 1e-3        # Duffing: excluded from the multiplier comparison around each fold (in Omega)
DUFFING_MU_TOL = 1e-6       # measured 6.4e-8 (15x margin: branch points move with the continuation defaults)
SHIP_DISTANCE = 5e-3        # ship: excluded around every located fold / Neimark-Sacker point (in Omega)
SHIP_OMEGA_MIN = 0.2        # below, the H = 7 orbit is not converged (see the module docstring)
SHIP_POINTS = 14            # subsample size along each ship branch (runtime)
CONDENSED_MU_TOL = 1e-6     # condensed Hill (hull receptance, H_s = H) against shooting, largest |mu| (issue 15)
DUFFING_SHOOT = ShootingOptions(rtol=1e-10, atol=1e-12)   # integration error ~1e-9 << DUFFING_MU_TOL
TOL = StabilityOptions().tol
HILL_ONLY = StabilityOptions(method="hill")   # Hill's method at every point (no monodromy route)


def hill_label(mu):
    return bool(np.max(np.abs(mu)) <= 1.0 + TOL)


def distance_to_bifurcations(branch, omega):
    marks = np.concatenate([branch.folds.omega, branch.bifurcations.omega])
    return float(np.min(np.abs(marks - omega))) if marks.size else np.inf


def subsample(branch, count, distance):
    ok = [i for i in range(len(branch)) if distance_to_bifurcations(branch, branch.omega[i]) > distance]
    pick = np.linspace(0, len(ok) - 1, min(count, len(ok))).round().astype(int)
    return [ok[k] for k in pick]


# ------------------------------------------------------------------ fixtures

@pytest.fixture(scope="module")
def duffing_case():
    cfg = hbcont.load_config(DUFFING).with_overrides(harmonics=H)
    return hbcont.trace(cfg), build_system(cfg)


def _ship(rigid: bool):
    cfg = hbcont.load_config(PAPER)
    if rigid:
        cfg = cfg.set_value("ship.elastic_modes", 0)
    cfg = cfg.with_overrides(harmonics=H, omega_min=SHIP_OMEGA_MIN)
    return hbcont.trace(cfg), build_system(cfg)


@pytest.fixture(scope="module")
def rigid_case():
    return _ship(True)


@pytest.fixture(scope="module")
def flexible_case():
    return _ship(False)


# ------------------------------------------------------------------ exact multipliers

def _linear_ship():
    m = ShipModel.from_parameters(isolator=IsolatorParameters(p=1.0, q=1.0))
    return ShipHarmonicBalance(m, 1)


def _exact(G, x, W):
    """exp(eig(A) T) of the constant-coefficient variational system (h_0 only)."""
    ps = G.variational_system(x, W, 0)
    A = ps.A0 + sum(np.outer(B, R) * h[0].real for B, R, h in zip(ps.B, ps.R, ps.h))
    return np.exp(np.linalg.eigvals(A) * 2.0 * np.pi / W)


@pytest.mark.parametrize("W", [0.3, 0.7, 1.9])
def test_linear_ship_shooting_multipliers_are_exact(W):
    G = _linear_ship()
    x = newton(lambda z: G.linearize(z, W)[:2], G.initial_guess(W)).x
    exact = _exact(G, x, W)
    res = shooting(G, x, W)
    assert res.converged and res.monodromy_method == "variational"
    assert multiplier_distance(res.multipliers, exact) < 1e-8
    assert res.hb_error_relative < 1e-9          # H = 1 is exact for a linear isolator
    fd = shooting(G, x, W, options=ShootingOptions(monodromy="finite-difference"))
    assert fd.converged and fd.monodromy_method == "finite-difference"
    assert multiplier_distance(fd.multipliers, exact) < 1e-6


# ------------------------------------------------------------------ Hill against shooting

def test_duffing_hill_and_shooting_agree_along_the_branch(duffing_case):
    branch, system = duffing_case
    assert len(branch.folds) == 2
    worst, compared = 0.0, 0
    for i in range(len(branch)):
        W = branch.omega[i]
        res = shooting(system, system.from_coefficients(branch.coefficients[i]), W, options=DUFFING_SHOOT)
        assert res.converged, res.message
        d = np.min(np.abs(branch.folds.omega - W))
        if d == 0.0:          # a located fold point: the label is the convention of the method
            continue
        assert res.is_stable() == bool(branch.stable[i]), (i, W, res.multipliers, branch.multipliers[i])
        if d > FOLD_DISTANCE:
            compared += 1
            worst = max(worst, multiplier_distance(res.multipliers, branch.multipliers[i]))
    assert compared >= len(branch) - 10
    assert worst < DUFFING_MU_TOL, worst


def _condensed(system, x, W):
    opt = StabilityOptions()
    psys = system.variational_systems([x], [W], 2 * system.harmonics, mode_cutoff=opt.mode_cutoff)
    return condensed_multipliers(psys, opt)[0]


def _compare_ship(branch, system):
    """Shooting against the branch's labels (the default StabilityOptions: Hill through the hull's
    receptance where its window resolves the isolator, Hill where its truncated spectrum resolves the
    system, the HB orbit's monodromy elsewhere) and against Hill alone; the condensed multipliers
    against shooting's in the largest modulus (every compared point is resolved there)."""
    rows = []
    for i in subsample(branch, SHIP_POINTS, SHIP_DISTANCE):
        W = branch.omega[i]
        x = system.from_coefficients(branch.coefficients[i])
        res = shooting(system, x, W)
        assert res.converged, res.message
        assert res.hb_error_relative < 1e-4, (W, res.hb_error_relative)
        assert res.is_stable() == bool(branch.stable[i]), (i, W, res.multipliers, branch.multipliers[i])
        assert res.is_stable() == hill_label(point_multipliers(system, x, W, HILL_ONLY)), (i, W)
        mu, status = _condensed(system, x, W)
        assert status == OK, (W, status)
        err = abs(np.max(np.abs(mu)) - np.max(np.abs(res.multipliers)))
        assert err < CONDENSED_MU_TOL, (W, err)
        rows.append(res)
    return rows


def test_rigid_ship_q2_hill_and_shooting_agree(rigid_case):
    branch, system = rigid_case
    rows = _compare_ship(branch, system)
    assert len(rows) == SHIP_POINTS
    assert any(not r.is_stable() for r in rows) and any(r.is_stable() for r in rows)


def test_flexible_ship_q2_hill_and_shooting_agree(flexible_case):
    branch, system = flexible_case
    rows = _compare_ship(branch, system)
    assert len(rows) == SHIP_POINTS


def test_condensed_multipliers_in_the_neimark_sacker_band_agree_with_shooting(flexible_case):
    """Inside the unstable band between the NS points (|mu| up to 1.5) the condensed problem gives
    shooting's largest |mu| to 1e-6 (measured 9e-8 at Omega = 1.301), where the HB-orbit monodromy is
    2.6e-4 off; this is the evidence for the condensed route with 300 modes (docs/stability.md)."""
    branch, system = flexible_case
    band = [i for i in range(len(branch)) if 1.285 <= branch.omega[i] <= 1.305 and not branch.stable[i]]
    assert band
    for i in (band[0], band[-1]):
        W = branch.omega[i]
        x = system.from_coefficients(branch.coefficients[i])
        res = shooting(system, x, W)
        assert res.converged, res.message
        mu, status = _condensed(system, x, W)
        assert status == OK and np.max(np.abs(mu)) > 1.0 + TOL
        assert abs(np.max(np.abs(mu)) - np.max(np.abs(res.multipliers))) < CONDENSED_MU_TOL, W


def test_flexible_ship_neimark_sacker_points_confirmed_by_shooting(flexible_case):
    branch, system = flexible_case
    ns = [r for r in branch.bifurcations.rows() if r["kind"] == "neimark-sacker"]
    assert [round(r["omega"], 2) for r in ns] == [1.28, 1.32]
    for row in ns:
        i = int(row["index"])
        for step in (-1, 1):   # the nearest branch points at least SHIP_DISTANCE / 2 from the NS point
            j = i + step
            while abs(branch.omega[j] - row["omega"]) < 0.5 * SHIP_DISTANCE:
                j += step
            res = shooting(system, system.from_coefficients(branch.coefficients[j]), branch.omega[j])
            assert res.converged
            assert res.is_stable() == bool(branch.stable[j])
            if not res.is_stable():
                assert crossing_kind(res.multipliers) == "neimark-sacker"
    # the first one located by shooting alone: within 1e-3 of Hill's (measured 3.7e-4)
    i = int(ns[0]["index"])
    a, b = i - 1, i + 1
    while branch.omega[i] - branch.omega[a] < 0.5 * SHIP_DISTANCE:
        a -= 1
    while branch.omega[b] - branch.omega[i] < 0.5 * SHIP_DISTANCE:
        b += 1
    loc = locate_stability_change(system, branch.omega[a], branch.coefficients[a], branch.omega[b],
                                  branch.coefficients[b], omega_tol=1e-5)
    assert loc["status"] == "located" and loc["kind"] == "neimark-sacker"
    assert abs(loc["omega"] - ns[0]["omega"]) < 1e-3


# ------------------------------------------------------------------ long time integration

def _period_ends(ode, W, s0, periods):
    fun = frequency_field(ode, W)
    kw = ivp_settings(ode, "DOP853", 1e-11, 1e-13, np.inf)
    P, s, out = 2.0 * np.pi / W, np.array(s0, dtype=float), []
    for k in range(periods):
        run = integrate(fun, (k * P, (k + 1) * P), s, kw, kinks=ode.kinks)
        assert run.success
        s = run.state
        out.append(s)
    return np.array(out)


def test_stable_orbit_stays_unstable_orbit_leaves(rigid_case):
    branch, system = rigid_case
    ode = as_ode(system.model)
    idx = subsample(branch, 40, SHIP_DISTANCE)
    mods = [np.max(np.abs(branch.multipliers[i])) for i in idx]
    stable = idx[int(np.argmin([abs(m - 0.95) if m < 1 else np.inf for m in mods]))]
    unstable = idx[int(np.argmax(mods))]
    assert branch.stable[stable] and not branch.stable[unstable]

    W = branch.omega[stable]
    res = shooting(system, system.from_coefficients(branch.coefficients[stable]), W)
    # the orbit itself (the HB solution refined by shooting) stays put for 50 periods ...
    s_star = res.initial_state
    ends = _period_ends(ode, W, s_star, 50)
    assert np.max(np.abs(ends - s_star)) / np.max(np.abs(s_star)) < 1e-6
    # ... and a start from the HB state (res.state_error away from it) contracts onto it
    ends = _period_ends(ode, W, res.hb_state, 50)
    assert np.max(np.abs(ends[-1] - s_star)) < 0.5 * np.max(np.abs(res.hb_state - s_star))

    W = branch.omega[unstable]
    res = shooting(system, system.from_coefficients(branch.coefficients[unstable]), W)
    assert not res.is_stable()
    s0 = res.initial_state
    direction = np.ones_like(s0) / np.sqrt(s0.size)
    scale = np.max(np.abs(s0))
    periods = int(np.ceil(np.log(1e3 / 1e-6) / np.log(res.max_modulus))) + 10
    ends = _period_ends(ode, W, s0 + 1e-6 * scale * direction, periods)
    assert np.max(np.abs(ends - s0)) / scale > 1e-3


# ------------------------------------------------------------------ the non-smooth route, errors

def test_nonsmooth_damper_uses_finite_differences_and_agrees_with_hill():
    cfg = hbcont.load_config(PAPER).set_value("isolator.p", 0.5).with_overrides(harmonics=H)
    system = build_system(cfg)
    W = 2.0
    sol = hbcont.solve(cfg, W)
    x = system.from_coefficients(sol.coefficients[0])
    a = shooting(system, x, W)
    b = shooting(system, x, W, options=ShootingOptions(fd_step=1e-4))
    assert a.converged and b.converged and a.monodromy_method == "finite-difference"
    assert multiplier_distance(a.multipliers, b.multipliers) < 1e-5   # measured 3.5e-6
    mu_hill = point_multipliers(system, x, W, StabilityOptions())
    assert a.is_stable() == hill_label(mu_hill)
    assert np.max(np.abs(np.abs(a.multipliers) - np.sort(np.abs(mu_hill))[::-1])) < 1e-4


def test_bad_input_raises_input_error():
    G = _linear_ship()
    x = G.initial_guess(0.7)
    for kwargs in ({"Omega": -1.0}, {"Omega": float("nan")}):
        with pytest.raises(InputError):
            shooting(G, x, **kwargs)
    with pytest.raises(InputError, match="x_hb"):
        shooting(G, np.zeros(5), 0.7)
    with pytest.raises(InputError, match="x_hb"):
        shooting(G, np.full(3, np.nan), 0.7)
    with pytest.raises(InputError, match="system_or_model"):
        shooting("ship", x, 0.7)
    with pytest.raises(InputError, match="initial_state"):
        shooting(G, x, 0.7, initial_state=np.zeros(3))
    for bad in ({"rtol": -1.0}, {"monodromy": "exact"}, {"fd_scheme": "backward"}, {"max_iter": 0},
                {"fd_step": 2.0}, {"method": "Euler"}, {"split_at_kinks": 1}):
        with pytest.raises(InputError):
            ShootingOptions(**bad)
    soft = ShipModel.from_parameters(isolator=IsolatorParameters(p=0.5, q=2.0))
    with pytest.raises(InputError, match="monodromy"):
        shooting(soft, np.array([0.0, 0.1, 0.0]), 0.7, options=ShootingOptions(monodromy="variational"))


def test_numerical_failure_is_a_status_not_an_exception():
    G = _linear_ship()
    W = 0.7
    x = newton(lambda z: G.linearize(z, W)[:2], G.initial_guess(W)).x
    res = shooting(G, x, W, initial_state=np.full(G.model.n_modes * 2 + 2, 0.3),
                   options=ShootingOptions(max_iter=1))
    assert res.status is ShootingStatus.MAX_ITER and not res.converged
    assert "max_iter" in res.message
    assert np.isnan(res.hb_error)
    with pytest.raises(ConvergenceError) as info:
        floquet_multipliers_shooting(G, 2.0 * x, W, options=ShootingOptions(max_iter=1))
    assert info.value.partial.status is ShootingStatus.MAX_ITER
