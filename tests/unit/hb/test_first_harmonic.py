"""The paper's closed-form first harmonic (eqs. 16–40) against direct quadrature.

With Delta(T) = Re(Delta_1 e^{i Omega T}) = D cos(theta), theta = Omega T + phi, the
isolator force f = Delta|Delta|^(q-1) + 2 eta Delta'|Delta'|^(p-1) is a function of
theta; its first complex harmonic in T is F_1 = e^{i phi} (c_1 - i s_1), with c_1, s_1
the cosine and sine Fourier coefficients in theta, computed here by
scipy.integrate.quad between the zeros of Delta and Delta' (where the integrand
is not smooth).

The condensed equation used to check the residual is derived here from the
uncondensed equations (see test_linear_exact.py):

    E(Delta_1) = -Omega^2 Delta_1 + (1 - Omega^2 G) F_1 - Omega^2 w_wave = 0,
    G = sum gamma_n W_n^2 H_n,  w_wave = sum W_n H_n gQ_n,
    H_n = 1 / (Xi_n^2 - Omega^2 + i 2 xi_n Xi_n Omega).

The paper's 2x2 residual R = f X - F is the combination R_1 - i R_2 = E / Omega^2
(R = -(sum W_n Q_n + G X) of eq. 22 with eq. 39 substituted).
"""
from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy import integrate, optimize

import hbcont
from hbcont.hb.first_harmonic import PaperFirstHarmonic, power_law_lambda

EXPONENTS = [0.5, 1.0, 1.5, 2.0, 3.0]


def _signed_power(u, e):
    return np.sign(u) * np.abs(u) ** e


def _fourier_first(g, breaks):
    """(c_0, c_1, s_1) of g(theta) on [0, 2 pi]: (1/2pi) int g, (1/pi) int g cos, (1/pi) int g sin."""
    pts = np.unique(np.concatenate([[0.0, 2 * np.pi], np.mod(breaks, 2 * np.pi)]))
    out = []
    with warnings.catch_warnings():
        # quad may warn that round-off limits it near 1e-14; the accuracy is what the tests check
        warnings.simplefilter("ignore", integrate.IntegrationWarning)
        for weight, norm in ((lambda t: 1.0, 2 * np.pi), (np.cos, np.pi), (np.sin, np.pi)):
            total = 0.0
            for lo, hi in zip(pts[:-1], pts[1:]):
                val, _ = integrate.quad(lambda t: g(t) * weight(t), lo, hi, epsabs=1e-14, epsrel=1e-12,
                                        limit=200)
                total += val
            out.append(total / norm)
    return out


def quadrature_force(X, Omega, p, q, eta):
    """Complex first harmonics (F_spring, F_damper, F_0) of the isolator force, by quadrature."""
    D = math.hypot(X[0], X[1])
    phi = math.atan2(X[1], X[0])
    zeros_cos = [np.pi / 2, 3 * np.pi / 2]
    zeros_sin = [np.pi]
    spring = lambda t: _signed_power(D * np.cos(t), q)  # noqa: E731
    # Delta' = dDelta/dT = -D Omega sin(theta)
    damper = lambda t: 2 * eta * _signed_power(-D * Omega * np.sin(t), p)  # noqa: E731
    c0s, c1s, s1s = _fourier_first(spring, zeros_cos)
    c0d, c1d, s1d = _fourier_first(damper, zeros_sin)
    rot = np.exp(1j * phi)
    return rot * (c1s - 1j * s1s), rot * (c1d - 1j * s1d), c0s + c0d


def _model(make_config, p, q, **extra):
    cfg = make_config(**{"isolator.p": p, "isolator.q": q, **extra})
    return hbcont.build_model(cfg)


# ----------------------------------------------------------------- lambda_e


@pytest.mark.parametrize("e", EXPONENTS + [0.25, 4.0, 7.5])
def test_power_law_lambda_is_the_fourier_coefficient(e):
    """lambda_e = (1/pi) int_0^{2pi} |cos t|^(e+1) dt (eq. 18)."""
    val = 4 * integrate.quad(lambda t: np.cos(t) ** (e + 1), 0, np.pi / 2, epsabs=1e-15, epsrel=1e-13)[0] / np.pi
    assert power_law_lambda(e) == pytest.approx(val, rel=1e-13)


def test_power_law_lambda_known_values():
    assert power_law_lambda(1.0) == pytest.approx(1.0, rel=1e-15, abs=0)
    assert power_law_lambda(2.0) == pytest.approx(8 / (3 * np.pi), rel=1e-14)   # quadratic damping
    assert power_law_lambda(3.0) == pytest.approx(0.75, rel=1e-14)              # cubic: 3/4
    assert power_law_lambda(0.0) == pytest.approx(4 / np.pi, rel=1e-14)          # Coulomb-like: 4/pi


# ----------------------------------------------------------------- force harmonics


@pytest.mark.parametrize("q", EXPONENTS)
@pytest.mark.parametrize("p", EXPONENTS)
def test_force_harmonics_match_quadrature(make_config, p, q):
    model = _model(make_config, p, q)
    sys = PaperFirstHarmonic(model)
    rng = np.random.default_rng(1000 + int(10 * p) * 37 + int(10 * q))
    for _ in range(3):
        D = rng.uniform(0.05, 2.0)
        phi = rng.uniform(-np.pi, np.pi)
        Omega = rng.uniform(0.1, 2.8)
        X = np.array([D * np.cos(phi), D * np.sin(phi)])
        delta, force = sys.to_harmonics(X, Omega)
        Fs, Fd, F0 = quadrature_force(X, Omega, p, q, model.eta)
        assert delta.shape == force.shape == (2,)
        assert delta[0] == 0 and force[0] == 0
        assert abs(F0) < 1e-13 * abs(Fs + Fd)            # R_0 = 0 (eq. 18a)
        assert delta[1] == pytest.approx(complex(X[0], X[1]), rel=1e-15)
        ref = Fs + Fd
        assert abs(force[1] - ref) <= 1e-11 * abs(ref), (
            f"p={p}, q={q}, D={D:.4g}, Omega={Omega:.4g}: closed form {force[1]} vs quadrature {ref}")
        # absorbed power (eq. 57) equals <f Delta'> = 1/2 Re(F_1 conj(i Omega Delta_1))
        Pa = 0.5 * np.real(ref * np.conj(1j * Omega * delta[1]))
        assert sys.absorbed_power(X, Omega) == pytest.approx(Pa, rel=1e-11)


# ----------------------------------------------------------------- residual


def condensed_equation(model, X, Omega, F1):
    """E(Delta_1) of the module docstring and the size of its terms."""
    H = 1.0 / (model.Xi ** 2 - Omega ** 2 + 1j * model.two_zeta_Xi * Omega)
    G = np.sum(model.gamma * model.Wc ** 2 * H)
    w_wave = np.sum(model.Wc * H * model.wave_force(Omega))
    d1 = complex(X[0], X[1])
    terms = (-Omega ** 2 * d1, (1 - Omega ** 2 * G) * F1, -Omega ** 2 * w_wave)
    return sum(terms), sum(abs(t) for t in terms)


RESIDUAL_CASES = [(1.0, 1.0, 3), (1.0, 2.0, 3), (0.5, 0.5, 3), (2.0, 0.5, 0), (1.5, 3.0, 3), (3.0, 1.0, 5),
                  (0.5, 2.0, 0)]


@pytest.mark.parametrize("p,q,n_el", RESIDUAL_CASES)
def test_residual_is_the_condensed_equation(make_config, p, q, n_el):
    """R_1 - i R_2 = E / Omega^2 at random X, with F_1 from quadrature."""
    model = _model(make_config, p, q, **{"ship.elastic_modes": n_el, "ship.added_mass": 5e4})
    sys = PaperFirstHarmonic(model)
    rng = np.random.default_rng(7)
    for _ in range(4):
        X = rng.normal(size=2) * rng.uniform(0.05, 1.0)
        Omega = rng.uniform(0.1, 2.9)
        Fs, Fd, _ = quadrature_force(X, Omega, p, q, model.eta)
        E, size = condensed_equation(model, X, Omega, Fs + Fd)
        R = sys.residual(X, Omega)
        assert abs(complex(R[0], -R[1]) - E / Omega ** 2) <= 1e-11 * size / Omega ** 2, (
            f"p={p}, q={q}, Omega={Omega:.4g}: R = {R}, E/Omega^2 = {E / Omega ** 2}")


SOLVE_CASES = [(1.0, 2.0, 0.25), (1.0, 2.0, 0.9), (0.5, 1.0, 0.45), (2.0, 1.0, 1.7), (1.0, 0.5, 2.7),
               (0.5, 0.5, 0.9), (3.0, 3.0, 0.2)]


@pytest.mark.parametrize("p,q,Omega", SOLVE_CASES)
def test_solutions_agree_with_condensed_equation(make_config, p, q, Omega):
    """Solve E(Delta_1) = 0 with the quadrature force; the library's solutions are the same roots.

    The library's roots are its Newton solution from the linear start (when it
    converges) and every root of the amplitude scan ``all_solutions``.
    """
    from hbcont.options import NewtonOptions
    from hbcont.solvers.newton import newton

    model = _model(make_config, p, q)
    sys = PaperFirstHarmonic(model)
    roots = list(sys.all_solutions(Omega))
    res = newton(lambda X: sys.linearize(X, Omega, need_lambda=False)[:2], sys.initial_guess(Omega),
                 NewtonOptions(), residual=lambda X: sys.residual(X, Omega))
    if res.converged:
        roots.append(res.x)
        # Newton's root is one of the scanned roots
        assert min(np.linalg.norm(res.x - r) for r in roots[:-1]) < 1e-10 * np.linalg.norm(res.x)
    assert roots, f"no solution found at Omega = {Omega}"

    def E_real(X):
        Fs, Fd, _ = quadrature_force(X, Omega, p, q, model.eta)
        E, size = condensed_equation(model, X, Omega, Fs + Fd)
        return np.array([E.real, E.imag]) / size

    for X in roots:
        # the library's root satisfies our equation ...
        assert np.max(np.abs(E_real(X))) < 1e-12
        # ... and our own solve, started 2 % away, lands on it
        sol = optimize.root(E_real, X * np.array([1.02, 0.98]), method="hybr", tol=1e-13)
        # (hybr may report "no further improvement" at this tolerance; judge by the residual)
        assert np.max(np.abs(E_real(sol.x))) < 1e-12, sol.message
        np.testing.assert_allclose(sol.x, X, rtol=0, atol=1e-10 * np.linalg.norm(X))


# ----------------------------------------------------------------- Jacobians


JAC_CASES = [(0.5, 0.5), (0.5, 2.0), (1.0, 1.0), (2.0, 0.5), (1.5, 3.0), (3.0, 1.0), (1.0, 2.0)]


@pytest.mark.parametrize("n_el", [0, 3])
@pytest.mark.parametrize("p,q", JAC_CASES)
def test_jacobians_match_central_differences(make_config, p, q, n_el):
    """dR/dX (the Newton matrix of eq. 33) and dR/dOmega against central differences."""
    model = _model(make_config, p, q, **{"ship.elastic_modes": n_el, "ship.added_mass": 5e4})
    sys = PaperFirstHarmonic(model)
    rng = np.random.default_rng(int(100 * p + 10 * q) + n_el)
    for _ in range(4):
        X = rng.normal(size=2) * rng.uniform(0.05, 1.5)
        Omega = rng.uniform(0.1, 2.9)
        r, J, dW = sys.linearize(X, Omega)
        np.testing.assert_allclose(r, sys.residual(X, Omega), rtol=1e-15, atol=0)
        h = 1e-6 * np.linalg.norm(X)
        Jfd = np.column_stack([(sys.residual(X + h * e, Omega) - sys.residual(X - h * e, Omega)) / (2 * h)
                               for e in np.eye(2)])
        assert np.max(np.abs(J - Jfd)) <= 1e-6 * np.max(np.abs(Jfd)), (
            f"p={p}, q={q}, Omega={Omega:.4g}, X={X}: J = {J.tolist()}, FD = {Jfd.tolist()}")
        hw = 1e-6 * Omega
        dWfd = (sys.residual(X, Omega + hw) - sys.residual(X, Omega - hw)) / (2 * hw)
        assert np.max(np.abs(dW - dWfd)) <= 1e-6 * np.max(np.abs(dWfd)), (
            f"p={p}, q={q}, Omega={Omega:.4g}: dR/dOmega = {dW}, FD = {dWfd}")
        _, _, none = sys.linearize(X, Omega, need_lambda=False)
        assert none is None


# ----------------------------------------------------------------- the scan


def test_consistency_roots_are_solutions(make_config):
    """Every solution from all_solutions has zero residual and the amplitude it claims."""
    model = _model(make_config, 1.0, 2.0, **{"ship.elastic_modes": 0})
    sys = PaperFirstHarmonic(model)
    for Omega in (0.2, 0.45, 0.55, 0.8):
        sols = sys.all_solutions(Omega)
        assert sols
        for X in sols:
            D = np.hypot(*X)
            Fs, Fd, _ = quadrature_force(X, Omega, 1.0, 2.0, model.eta)
            E, size = condensed_equation(model, X, Omega, Fs + Fd)
            assert abs(E) < 1e-11 * size, f"Omega = {Omega}, D = {D}"
        amps = [np.hypot(*X) for X in sols]
        assert amps == sorted(amps)
        assert np.all(np.diff(amps) > 1e-8 * max(amps))
