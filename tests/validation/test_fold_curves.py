"""Two-parameter fold continuation and cusps against closed forms and one-parameter folds."""
import numpy as np
import pytest

import hbcont

DUFFING = {"model": "duffing",
           "duffing": dict(mass=1.0, damping=0.04, stiffness=1.0, cubic=1.0, force=0.3),
           "analysis": dict(omega_min=0.5, omega_max=3.0)}


def duffing_cusp(m=1.0, k=1.0, k3=1.0, F=0.3):
    """Cusp of the first-order Duffing frequency response, derived independently.

    With u = A^2, a = k - m w^2, b = 3 k3 / 4, d = c w, the response is
    G = u[(a + b u)^2 + d^2] - F^2 = 0.  Folds: dG/du = 0.  The cusp adds
    d2G/du2 = 6 b^2 u + 4 a b = 0, i.e. u = -2a / (3b); then dG/du = 0 gives
    d^2 = a^2 / 3 and G = 0 gives -8 a^3 / (27 b) = F^2:
    a = -(3/2) (b F^2)^(1/3),  w^2 = (k - a)/m,  c* = |a| / (sqrt(3) w).
    """
    b = 0.75 * k3
    a = -1.5 * (b * F * F) ** (1.0 / 3.0)
    w = np.sqrt((k - a) / m)
    return abs(a) / (np.sqrt(3.0) * w), w, np.sqrt(-2.0 * a / (3.0 * b))


@pytest.fixture(scope="module")
def damping_curve():
    curves = hbcont.fold_curves(DUFFING, "duffing.damping", (0.01, 0.5), harmonics=1)
    assert len(curves) == 1
    return curves[0]


def test_duffing_cusp_matches_closed_form(damping_curve):
    c_star, w_star, a_star = duffing_cusp()
    cusps = damping_curve.cusps
    assert len(cusps) == 1
    assert cusps.status[0] == "located"
    assert abs(cusps.param_value[0] - c_star) < 1e-8 * c_star
    assert abs(cusps.omega[0] - w_star) < 1e-7
    assert abs(cusps.amplitude[0] - a_star) < 1e-6
    # no fold beyond the cusp: the curve never exceeds c*
    assert damping_curve.arrays["param_value"].max() <= c_star * (1 + 1e-9)


@pytest.mark.parametrize("c", [0.05, 0.1, 0.2])  # both folds inside [0.5, 3]
def test_fold_curve_passes_through_one_parameter_folds(damping_curve, c):
    cfg = hbcont.load_config(DUFFING).set_value("duffing.damping", c)
    b = hbcont.trace(cfg, harmonics=1, stability=False)
    assert len(b.folds) == 2
    pv = damping_curve.arrays["param_value"]
    lam = np.log(pv)
    for w_fold in b.folds.omega:
        # interpolate the fold curve at c on both of its sides (upper and lower fold) and correct
        d = lam - np.log(c)
        crossings = np.nonzero(np.sign(d[:-1]) * np.sign(d[1:]) <= 0)[0]
        ws = []
        for i in crossings:
            s = d[i] / (d[i] - d[i + 1])
            ws.append(damping_curve.omega[i] + s * (damping_curve.omega[i + 1] - damping_curve.omega[i]))
        assert min(abs(np.array(ws) - w_fold)) < 2e-3  # the interpolation error of the stored curve
    # exactly: the points of the fold curve satisfy the one-parameter fold condition (checked at the stored points)
    from hbcont.continuation.fold_curve import FoldCurveSystem
    system = hbcont.build_system(cfg)
    i = int(np.argmin(abs(lam - np.log(c))))
    fs = FoldCurveSystem(lambda mu: hbcont.build_system(cfg.set_value("duffing.damping", mu)),
                         np.ones(system.n_unknowns), log=True)
    z = np.append(damping_curve.coefficients[i], damping_curve.omega[i])
    r = fs.residual(z, lam[i])
    assert np.max(np.abs(r[:-1])) < 1e-8      # R(x, Omega; c) = 0
    _, Jx, _ = fs.system(pv[i]).linearize(z[:-1], z[-1], False)
    sv = np.linalg.svd(Jx, compute_uv=False)
    assert sv[-1] < 1e-7 * sv[0]               # and R_x is singular there


def test_fold_frequency_on_curve_equals_one_parameter_fold_to_1e8(damping_curve):
    """Re-solve the fold system at a sampled c from the curve and compare with the 1-parameter fold."""
    from hbcont.continuation.fold_curve import FoldCurveSystem
    from hbcont.solvers.newton import newton
    c = 0.1
    cfg = hbcont.load_config(DUFFING)
    b = hbcont.trace(cfg.set_value("duffing.damping", c), harmonics=1, stability=False)
    assert len(b.folds) == 2, "c = 0.1 lies below the cusp: two folds"
    fs = FoldCurveSystem(lambda mu: hbcont.build_system(cfg.set_value("duffing.damping", mu)),
                         np.ones(3), log=True)
    pv = damping_curve.arrays["param_value"]
    for w_fold, i_fold in zip(b.folds.omega, b.folds.index):
        j = int(np.argmin(abs(np.log(pv) - np.log(c)) + 10 * abs(damping_curve.omega - w_fold)))
        z0 = np.append(damping_curve.coefficients[j], damping_curve.omega[j])
        fs.b = np.linalg.svd(fs.system(c).linearize(z0[:-1], z0[-1], False)[1])[2][-1]
        sol = newton(lambda z: fs.linearize(z, np.log(c), False)[:2], z0)
        assert sol.converged
        assert abs(sol.x[-1] - w_fold) < 1e-8


def test_rigid_ship_quadratic_isolator_jump_disappears_at_the_cusp():
    cfg = (hbcont.load_config("studies/paper/paper.toml").set_value("ship.elastic_modes", 0)
           .set_value("isolator.p", 2.0).set_value("isolator.q", 2.0))
    curves = hbcont.fold_curves(cfg, "isolator.damping", (2e3, 1e5), harmonics=1, seeds=2)
    cusps = [c for cv in curves for c in cv.cusps.rows()]
    assert len(cusps) == 1
    c_star = cusps[0]["param_value"]
    assert 2e3 < c_star < 8e4    # the paper: 40 C = 8e4 removes the jump
    below = hbcont.trace(cfg.set_value("isolator.damping", c_star * 0.99), stability=False)
    above = hbcont.trace(cfg.set_value("isolator.damping", c_star * 1.01), stability=False)
    assert len(below.folds) == 2
    assert len(above.folds) == 0
