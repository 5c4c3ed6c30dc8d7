"""Inside one orbit (issue 19): the instantaneous power flow of the paper's section 6.

Independent references:

* the branch's time-averaged spectra (computed from the harmonics by Parseval, not from
  samples): the orbit's sample means of P_in(T), P_a(T) equal <P_in>, <P_a> to 1e-10, and
  <P_e> = 0 (eq. 52c) to 1e-12 of max |P_e|; its peaks are the branch's per-point peaks;
* the hull integrals (eqs. 48, 49) by Simpson's rule over the orbit's grid along the hull;
* at H = 1, the paper's closed forms written out here from its text: eqs. (14), (16)–(18) with
  lambda_e by quadrature, (43c), (44c), (52a, b), (53a, b), (56), the products (50), (54), and
  p_in = f_xi w' (45) with the load of eq. (46a) from the SI parameters and the hull velocity of
  eq. (46b) from the paper's own modal coordinates (eq. 39, :meth:`PaperFirstHarmonic.modal_coordinates`);
* direct time integration (:func:`hbcont.timedomain.steady_state`) at three frequencies of the
  rigid ship, one of them in its jump region (both stable orbits there): the orbit's time
  histories and peaks agree with it to the truncation error, estimated by the same orbit at
  H = 15.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy import integrate
from scipy.integrate import simpson

import hbcont
from hbcont.hb.first_harmonic import PaperFirstHarmonic
from hbcont.options import OrbitOptions, SteadyStateOptions
from hbcont.timedomain import ShipODE, state_from_hb, steady_state

REPO = Path(__file__).resolve().parents[2]
RIGID = REPO / "studies" / "stability" / "cases" / "rigid_p1_q2.toml"
DUFFING = REPO / "studies" / "examples" / "duffing.toml"
TWO_DOF = REPO / "studies" / "examples" / "two_dof.toml"


def _lambda(e):
    """(1/pi) int_0^{2 pi} |cos t|^(e+1) dt (eq. 18), by quadrature."""
    return 4 * integrate.quad(lambda t: np.cos(t) ** (e + 1), 0, np.pi / 2, epsabs=1e-15, epsrel=1e-13)[0] / np.pi


def _rel(a, b):
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(b)))


# ------------------------------------------------------------------ time averages and hull integrals
def _ship(make_config, modes, p, q):
    return make_config(**{"ship.elastic_modes": modes, "isolator.p": p, "isolator.q": q})


AVERAGE_CASES = {
    "paper-H7": (lambda mk: _ship(mk, 3, 1.0, 2.0), {"harmonics": 7}, (0.3, 0.55, 1.3)),
    "flexible-p0.5-q0.5-H5": (lambda mk: _ship(mk, 3, 0.5, 0.5), {"harmonics": 5}, (0.5,)),
    "rigid-p2-q1.5-H4": (lambda mk: _ship(mk, 0, 2.0, 1.5), {"harmonics": 4}, (0.4,)),
    "duffing-H5": (lambda mk: DUFFING, {"harmonics": 5}, (1.5,)),
    "two-dof-H3": (lambda mk: TWO_DOF, {"harmonics": 3}, (1.0,)),
}


@pytest.mark.parametrize("case", list(AVERAGE_CASES))
def test_time_averages_and_peaks_equal_the_branch(make_config, case):
    make, overrides, omegas = AVERAGE_CASES[case]
    cfg = hbcont.load_config(make(make_config)).with_overrides(**overrides)
    for w in omegas:
        pts = hbcont.solve(cfg, w, stability=False)
        for k in range(len(pts)):
            o = hbcont.orbit(pts, index=k)
            assert o.omega == w and o.T.size >= 4 * (o.harmonics + 1)
            for name in ("P_in", "P_a"):
                ref, avg = float(pts.arrays[name][k]), o.mean(name)
                assert abs(avg - ref) <= 1e-10 * abs(ref) + 1e-15 * np.max(np.abs(o.arrays[name])), (w, k, name)
            for name, value in o.peaks().items():
                assert value == pytest.approx(float(pts.arrays[name][k]), rel=1e-13), (w, k, name)
            if not o.ship:
                assert abs(o.mean("P_in") - o.mean("P_a") - o.mean("P_fluid")) < 1e-10 * abs(o.mean("P_in"))
                assert o.arrays["element_force"].shape == (len(hbcont.build_model(cfg).elements), o.T.size)
                continue
            assert abs(o.mean("P_e")) <= 1e-12 * np.max(np.abs(o.P_e)), (w, k)          # eq. (52c)
            xbar = o.x * o.attrs["hull_length"] / o.attrs["wave_amplitude"]
            assert simpson(o.p_in_mean, x=xbar) == pytest.approx(o.mean("P_in"), rel=1e-7)        # eq. (49)
            assert np.max(np.abs(simpson(o.p_in, x=xbar, axis=0) - o.P_in)) < 1e-7 * np.max(np.abs(o.P_in))  # (48)
            assert np.allclose(np.mean(o.p_in, axis=1), o.p_in_mean, rtol=1e-12, atol=1e-14 * np.abs(o.p_in).max())


def test_a_period_2_orbit_is_the_period_1_orbit_twice():
    """A period-1 orbit written as a period-2 one (harmonic k of Omega -> 2k of Omega/2) spans two forcing periods."""
    cfg = hbcont.load_config(RIGID).with_overrides(harmonics=3)
    one = hbcont.solve(cfg, 0.9, stability=False)
    two = hbcont.build_system(cfg.with_overrides(harmonics=6, period=2))
    x1 = one.coefficients[0]
    x2 = np.zeros(13)
    x2[0], x2[3::4], x2[4::4] = x1[0], x1[1::2], x1[2::2]
    o1 = hbcont.orbit(one, index=0)
    o2 = two.orbit(x2, 0.9, options=OrbitOptions(time_samples=2 * o1.T.size))
    assert o2.period == 2 and o2.duration == pytest.approx(2 * o1.duration, rel=1e-15)
    half = o1.T.size
    for name in ("delta", "delta_dot", "z_dot", "force", "P_in", "P_e", "P_a", "e_k"):
        v1, v2 = o1.arrays[name], o2.arrays[name]
        scale = np.max(np.abs(v1))
        assert np.max(np.abs(v2[:half] - v1)) < 1e-12 * scale and np.max(np.abs(v2[half:] - v1)) < 1e-12 * scale, name
        assert np.allclose(o2.spectra[name][::2][:o1.spectra[name].size], o1.spectra[name], atol=1e-12 * scale)
        assert np.all(o2.spectra[name][1::2] < 1e-12 * scale), name
    assert np.allclose(o2.p_in_mean, o1.p_in_mean, rtol=1e-11)
    for name, value in o1.peaks().items():
        assert o2.peaks()[name] == pytest.approx(value, rel=1e-10), name


# ------------------------------------------------------------------ the paper's closed forms at H = 1
def _closed_forms(cfg, o):
    """Eqs. (14), (16)-(18), (43c), (44c), (50), (52)-(54), (56) and p_in of (45)-(46), from the paper's text."""
    s, wave, iso = cfg["ship"], cfg["wave"], cfg["isolator"]
    a, M, p, q = wave["amplitude"], cfg["equipment"]["mass"], iso["p"], iso["q"]
    O0 = np.sqrt(iso["stiffness"] * a ** (q - 1) / M)
    eta = iso["damping"] * a ** (p - 1) * O0 ** (p - 2) / (2 * M)                       # eq. (12)
    W, th = o.omega, o.omega * o.T
    _, a1, b1 = o.coefficients
    X = np.array([a1, -b1])                                                            # eq. (23f)
    D1, phi = np.hypot(*X), np.arctan2(X[1], X[0])                                    # Delta = D1 cos(th + phi), (14)
    R1, R2 = _lambda(q) * D1 ** q, -2 * eta * W ** p * _lambda(p) * D1 ** p              # eq. (18)
    R, th_fc = np.hypot(R1, R2), np.arctan2(R2, R1)                                    # eq. (17d)
    th_z, Dz = phi - th_fc, np.hypot(R1, R2) / W ** 2                                  # eqs. (44c), (43c)
    out = {"delta": D1 * np.cos(th + phi), "delta_dot": -W * D1 * np.sin(th + phi),   # eqs. (14), (56)
           "force": R * np.cos(th + th_z), "z_dot": -W * Dz * np.sin(th + th_z),       # eqs. (52a, b)
           "e_k": 0.5 * W ** 2 * Dz ** 2 * np.sin(th + th_z) ** 2}                      # eqs. (53a, b)
    out["P_e"] = out["force"] * out["z_dot"]                                           # eq. (50)
    out["P_a"] = out["delta_dot"] * out["force"]                                       # eq. (54)
    # eqs. (45)-(46): the wave load per x-bar and the hull velocity from the paper's modal coordinates (eq. 39)
    model = hbcont.build_model(cfg)
    x = o.x * s["length"]
    k_w = s["water_density"] * s["gravity"] * s["breadth"]
    kw_, rho_, b_ = a * k_w / (M * O0 ** 2), a * s["added_mass"] / M, a * s["fluid_damping"] / (M * O0)   # eq. (12)
    kx = 2 * np.pi / wave["wavelength"] * x
    f_xi = (kw_ - rho_ * W ** 2) * np.sin(kx[:, None] - th[None, :]) - b_ * W * np.cos(kx[:, None] - th[None, :])
    qn = PaperFirstHarmonic(model).modal_coordinates(X, W)                             # (n_modes, 2): q_n1, q_n2
    Wn = model.modes.shape(x)                                                           # (n_x, n_modes)
    C, S = Wn @ qn[:, 0], Wn @ qn[:, 1]
    Dw, th_w = np.hypot(C, S), np.arctan2(S, C)                                        # eqs. (43a), (44a)
    wdot = -W * Dw[:, None] * np.sin(th[None, :] - th_w[:, None])                      # eq. (46b)
    out["p_in"] = f_xi * wdot                                                          # eq. (45)
    return out


@pytest.mark.parametrize("method", ["hbm", "paper"])
@pytest.mark.parametrize("modes,p,q,omegas", [(3, 1.0, 2.0, (0.3, 0.55, 1.3)), (0, 0.5, 1.5, (0.5, 1.0))])
def test_at_H1_the_instantaneous_quantities_are_the_paper_closed_forms(make_config, method, modes, p, q, omegas):
    cfg = _ship(make_config, modes, p, q)
    cfg["analysis"]["method"] = method
    for w in omegas:
        pts = hbcont.solve(cfg, w, stability=False)
        for k in range(len(pts)):
            o = hbcont.orbit(pts, index=k)
            ref = _closed_forms(cfg, o)
            for name, v in ref.items():
                assert _rel(o.arrays[name], v) < 1e-10, (w, name, _rel(o.arrays[name], v))
            assert o.attrs["e_k_peak"] == pytest.approx(pts.E_k[k], rel=1e-12)      # max of E_k sin^2 is E_k (53a)
            xbar = o.x * cfg["ship"]["length"] / cfg["wave"]["amplitude"]
            assert _rel(simpson(ref["p_in"], x=xbar, axis=0), o.P_in) < 1e-7                   # eq. (48)


# ------------------------------------------------------------------ against time integration
H, H_REF = 5, 15
#: the rigid ship (p = 1, q = 2): below, inside (0.33 .. 0.61: two stable orbits) and above its jump region
TIME_OMEGAS = (0.2, 0.45, 1.0)


def _time_domain(ode, res, W):
    """The orbit's quantities from the integrated states (the isolator law evaluated exactly)."""
    S, n = res.states, ode.n_modes
    f = ode.isolator_force(S[0], S[1])
    zd = S[1] + ode.model.Wc @ S[2 + n:]
    loads = ode.load(ode.forcing(W)[:, None], W * res.T[None, :])
    return {"delta": S[0], "delta_dot": S[1], "force_law": f, "z_dot": zd, "P_e": f * zd, "P_a": f * S[1],
            "e_k": 0.5 * zd ** 2, "P_in": np.sum(loads / ode.model.gamma[:, None] * S[2 + n:], axis=0)}


@pytest.fixture(scope="module")
def time_runs():
    """(W, orbit at H, orbit at H_REF, time-domain quantities) for every stable orbit at TIME_OMEGAS."""
    cfg = hbcont.load_config(RIGID).with_overrides(harmonics=H)
    fine = cfg.with_overrides(harmonics=H_REF)
    ref = hbcont.build_system(fine)
    ode = ShipODE(ref.model)
    opts = OrbitOptions(time_samples=512)
    out = []
    for W in TIME_OMEGAS:
        for o in hbcont.orbits(cfg, W, options=opts):
            if not o.attrs["stable"]:
                continue
            x0 = np.zeros(ref.n_unknowns)
            x0[:o.coefficients.size] = o.coefficients
            x = ref.from_coefficients(hbcont.solve(fine, W, x0=x0, stability=False).coefficients[0])
            res = steady_state(ref.model, W, harmonics=H, initial_state=state_from_hb(ref, x, W),
                               options=SteadyStateOptions(tol=1e-7, samples=512, max_periods=400))
            assert res.success, res.message
            out.append((W, o, ref.orbit(x, W, options=opts), _time_domain(ode, res, W)))
    return out


def test_time_integration_visits_a_jump_region(time_runs):
    assert sorted({W for W, *_ in time_runs}) == list(TIME_OMEGAS)
    assert sum(W == 0.45 for W, *_ in time_runs) == 2          # two coexisting stable orbits there


def test_time_histories_agree_with_time_integration_to_the_truncation_error(time_runs):
    for W, o, fine, td in time_runs:
        for name, v in td.items():
            trunc = _rel(o.arrays[name], fine.arrays[name])
            err = _rel(o.arrays[name], v)
            assert err <= 1.5 * trunc + 1e-6, (W, name, err, trunc)
            assert _rel(fine.arrays[name], v) < max(0.25 * trunc, 1e-6), (W, name)   # the reference is closer
        # the harmonic-balance force differs from the law by its truncation (harmonics above H)
        assert _rel(o.force, td["force_law"]) <= 1.5 * _rel(o.force, fine.force) + 1e-6


#: peak -> (its signal in an orbit, in the time domain, where the force is the law itself)
PEAKS = {"P_e_peak": (lambda a: np.abs(a["P_e"]),) * 2, "P_a_peak": (lambda a: a["P_a"],) * 2,
         "e_k_peak": (lambda a: a["e_k"],) * 2,
         "force_peak": (lambda a: np.abs(a["force"]), lambda a: np.abs(a["force_law"]))}


def test_peaks_agree_with_time_integration_to_the_truncation_error(time_runs):
    for W, o, fine, td in time_runs:
        for name, (of_orbit, of_td) in PEAKS.items():
            sampled = float(np.max(of_td(td)))                     # time domain: the largest of 512 samples
            trunc = abs(o.attrs[name] - fine.attrs[name]) / fine.attrs[name]
            grid = (fine.attrs[name] - float(np.max(of_orbit(fine.arrays)))) / fine.attrs[name]
            assert 0 <= grid < 1e-3, (W, name, grid)               # sampling lowers a maximum, a little
            assert abs(o.attrs[name] - sampled) / sampled <= 1.5 * trunc + grid + 1e-6, (W, name, trunc)


# ------------------------------------------------------------------ from a branch
def test_the_orbits_of_a_branch_at_a_frequency_are_its_solutions_there():
    """Between stored points the interpolated coefficients are corrected by Newton onto the solutions at Omega."""
    b = hbcont.trace(DUFFING, harmonics=3)
    pts = hbcont.solve(DUFFING, 1.5, harmonics=3)
    found = hbcont.orbits(b, 1.5)
    assert len(found) == 3 == len(pts)
    for o in found:
        k = int(np.argmin([np.max(np.abs(o.coefficients - c)) for c in pts.coefficients]))
        assert np.max(np.abs(o.coefficients - pts.coefficients[k])) < 1e-9 * np.max(np.abs(pts.coefficients[k]))
        assert o.attrs["stable"] == bool(pts.stable[k]) and 0 < o.attrs["fraction"] < 1
    assert [o.name for o in found] == [f"continuation-omega1.5-{k}" for k in (1, 2, 3)]
    one = hbcont.orbit(b, index=10)
    assert np.array_equal(one.coefficients, b.coefficients[10]) and one.omega == b.omega[10]
    assert one.attrs["P_a_peak"] == pytest.approx(b.P_a_peak[10], rel=1e-14)
    assert one.attrs["force_peak"] == pytest.approx(b.force_peak[10], rel=1e-14)
    assert hbcont.orbit(b, 1.5, solution=2).name == found[2].name
    for kw, field in ((dict(omega=1.5), "omega"), (dict(omega=1.5, solution=3), "solution"),
                      (dict(omega=3.5), "omega"), (dict(index=len(b)), "index"), (dict(index=-1), "index"),
                      (dict(omega=1.5, index=2), "omega"), (dict(omega=1.5, stations=[0.5]), "station")):
        with pytest.raises(hbcont.InputError) as info:
            hbcont.orbit(b, **kw)
        assert str(info.value).startswith(field) and "\n" not in str(info.value), (kw, str(info.value))
