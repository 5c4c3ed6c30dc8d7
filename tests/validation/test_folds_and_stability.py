"""Folds from continuation against closed forms, naive sweeps and stability labels."""
import numpy as np
import pytest
from scipy.optimize import brentq

import hbcont
from hbcont import resume

DUFFING = {"model": "duffing",
           "duffing": dict(mass=1.0, damping=0.04, stiffness=1.0, cubic=1.0, force=0.3),
           "analysis": dict(omega_min=0.5, omega_max=3.0)}


def duffing_first_order_folds(m=1.0, c=0.04, k=1.0, k3=1.0, F=0.3, guesses=()):
    """Folds of the first-order frequency-amplitude equation, derived independently.

    x = A cos(w t - phi) in m x'' + c x' + k x + k3 x^3 = F cos w t gives
    G(u, w) = u [(k - m w^2 + 3/4 k3 u)^2 + (c w)^2] - F^2 = 0 with u = A^2.
    A fold in w is a point of the curve G = 0 with dG/du = 0, i.e.
    3 b^2 u^2 + 4 a b u + a^2 + d^2 = 0 (a = k - m w^2, b = 3 k3 / 4, d = c w).
    """
    b = 0.75 * k3

    def g_on_fold(w, sign):
        a = k - m * w * w
        d = c * w
        disc = 16 * a * a * b * b - 12 * b * b * (a * a + d * d)
        u = (-4 * a * b + sign * np.sqrt(max(disc, 0.0))) / (6 * b * b)
        return u * ((a + b * u) ** 2 + d * d) - F * F, u

    out = []
    for w0 in guesses:
        for sign in (1.0, -1.0):
            f = lambda w: g_on_fold(w, sign)[0]
            lo, hi = w0 - 0.02, w0 + 0.02
            try:
                w = brentq(f, lo, hi, xtol=1e-15, rtol=1e-15)
            except ValueError:
                continue
            u = g_on_fold(w, sign)[1]
            if u > 0:
                out.append((w, np.sqrt(u)))
    return out


def test_duffing_h1_folds_match_closed_form():
    b = hbcont.trace(DUFFING, harmonics=1, stability=False)
    assert b.success
    assert len(b.folds) == 2
    ref = duffing_first_order_folds(guesses=b.folds.omega)
    for w, amp in zip(b.folds.omega, b.folds.amplitude):
        wr, ar = min(ref, key=lambda r: abs(r[0] - w))
        assert abs(w - wr) < 1e-8, (w, wr)
        assert abs(amp - ar) < 1e-6 * ar
    assert len(b) < 400


@pytest.mark.parametrize("H", [1, 7])
def test_duffing_middle_branch_unstable(H):
    b = hbcont.trace(DUFFING, harmonics=H)
    i_hi, i_lo = sorted(b.folds.index)  # the upper fold comes first along the branch from omega_min
    st = b.stable
    assert st[:i_hi].all(), "the resonant branch below the upper fold is stable"
    assert not st[i_hi + 1:i_lo].any(), "the middle branch between the folds is unstable"
    assert st[i_lo + 1:].all(), "the non-resonant branch is stable"
    # each stability change is a fold bifurcation at the located fold
    kinds = list(b.bifurcations.kind)
    assert kinds == ["fold", "fold"]
    assert np.allclose(np.sort(b.bifurcations.omega), np.sort(b.folds.omega), atol=1e-6)


def test_duffing_hill_multiplier_is_one_at_folds():
    """At a fold of the truncated problem a Floquet multiplier equals +1 (Hill at s = 0 is the HB Jacobian)."""
    b = hbcont.trace(DUFFING, harmonics=3)
    assert len(b.folds) == 2, "the Duffing curve at H = 3 has its two folds"
    for i in b.folds.index:
        mu = b.multipliers[i]
        assert np.min(np.abs(mu - 1.0)) < 1e-6


def test_sorting_methods_agree_on_duffing():
    from hbcont.options import StabilityOptions
    a = hbcont.trace(DUFFING, harmonics=5, stability_options=StabilityOptions(sorting="imaginary"))
    b = hbcont.trace(DUFFING, harmonics=5, stability_options=StabilityOptions(sorting="symmetry"))
    assert np.array_equal(a.stable, b.stable)
    ma = np.sort(np.abs(a.multipliers), axis=1)
    mb = np.sort(np.abs(b.multipliers), axis=1)
    assert np.max(np.abs(ma - mb)) < 1e-8


def rigid_q2():
    cfg = hbcont.load_config("studies/paper/paper.toml")
    return cfg.set_value("ship.elastic_modes", 0)


def test_rigid_ship_folds_match_sweep_jumps():
    cfg = rigid_q2()
    step = 0.005
    branches = hbcont.compare(cfg, step=step, harmonics=1)
    cont = branches["continuation"]
    assert len(cont.folds) == 2
    assert len(cont) < 600
    for key in ("sweep-up", "sweep-down"):
        jumps = branches[key].jumps
        assert len(jumps) == 1, key
        assert bool(jumps.within_step[0]), (key, list(jumps.rows()))
    up = branches["sweep-up"].jumps
    down = branches["sweep-down"].jumps
    assert up.nearest_fold[0] > down.nearest_fold[0]   # hardening: the up-sweep jumps at the upper fold


def test_ship_branch_returns_to_single_solution_and_is_bounded():
    b = hbcont.trace("studies/paper/paper.toml", stability=False)
    assert b.success
    assert b.omega[-1] == 3.0
    assert b.solution_count(2.0) == 1
    assert b.solution_count(0.55) == 3
    assert len(b) < 1500


def test_resume_equals_uninterrupted(tmp_path):
    cfg = rigid_q2()
    full = hbcont.trace(cfg, stability=False)
    calls = []
    part = hbcont.trace(cfg, stability=False, should_stop=lambda: calls.append(1) or len(calls) > 40)
    assert part.termination == "user-stop"
    hbcont.save(part, tmp_path / "part.h5")
    again = resume(hbcont.load(tmp_path / "part.h5"))
    assert len(again) == len(full)
    assert np.max(np.abs(again.omega - full.omega)) < 1e-12
    assert np.max(np.abs(again.coefficients - full.coefficients)) < 1e-12
    assert np.allclose(again.folds.omega, full.folds.omega, rtol=0, atol=1e-12)
    assert list(again.folds.index) == list(full.folds.index)


def test_linear_ship_multipliers_are_exact():
    """p = q = 1: the multipliers are exp(eig(A) T) of the constant-coefficient system."""
    from scipy.optimize import linear_sum_assignment

    from hbcont.hb.ship_residual import ShipHarmonicBalance
    from hbcont.models import IsolatorParameters, ShipModel
    from hbcont.solvers.newton import newton
    from hbcont.stability.hill import floquet_multipliers

    m = ShipModel.from_parameters(isolator=IsolatorParameters(p=1.0, q=1.0))
    G = ShipHarmonicBalance(m, 4)
    for W in (0.3, 0.7, 1.9):
        x = newton(lambda z: G.linearize(z, W)[:2], G.initial_guess(W)).x
        ps = G.variational_system(x, W)
        A = ps.A0 + sum(np.outer(B, R) * h[0].real for B, R, h in zip(ps.B, ps.R, ps.h))
        exact = np.exp(np.linalg.eigvals(A) * 2 * np.pi / W)
        # W = 0.3: the top hull mode (Xi = 2.4) has no copy in the fundamental strip at H = 4
        for sorting in ("imaginary", "symmetry"):
            mu = floquet_multipliers(ps, 4, sorting)
            D = np.abs(mu[:, None] - exact[None, :])
            r, c = linear_sum_assignment(D)
            assert D[r, c].max() < 1e-10


def test_isola_is_found_and_matches_the_solution_count():
    """Flexible ship q = 2: a closed branch near Omega 0.33-0.43 that no end of the window reaches."""
    from hbcont.hb.first_harmonic import PaperFirstHarmonic

    cfg = hbcont.load_config("studies/paper/paper.toml")
    plain = hbcont.trace(cfg, stability=False)
    full = hbcont.trace(cfg, stability=False, isolas=True)
    assert len(full.piece_starts()) == len(plain.piece_starts()) + 1
    model = hbcont.build_model(cfg)
    for w in (0.36, 0.38, 0.40):
        exact = len(PaperFirstHarmonic(model).all_solutions(w))   # independent: the amplitude scan
        assert plain.solution_count(w) == exact - 2
        assert full.solution_count(w) == exact
    start = full.piece_starts()[-1]
    iso = full.omega[start:]
    assert iso[0] == iso[-1]                       # closed
    assert 0.32 < iso.min() < 0.34 and 0.42 < iso.max() < 0.44


@pytest.mark.parametrize("H", [1, 5])
def test_stability_segments_split_exactly_at_the_folds(H):
    """Stable up to the upper fold, unstable between the folds, stable after: the fold points are shared ends."""
    b = hbcont.trace(DUFFING, harmonics=H)
    segs = b.segments()
    assert [s["stable"] for s in segs] == [True, False, True]
    folds = sorted(b.folds.omega, reverse=True)   # traced upwards: the upper fold comes first
    assert segs[0]["omega_end"] == segs[1]["omega_start"] == folds[0]
    assert segs[1]["omega_end"] == segs[2]["omega_start"] == folds[1]
    assert segs[0]["end"] == segs[1]["start"] and segs[1]["end"] == segs[2]["start"]
