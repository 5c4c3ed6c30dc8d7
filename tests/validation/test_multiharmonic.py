"""Multi-harmonic balance: exact linear limit, closed forms, condensation, Jacobians."""
import numpy as np
import pytest
import hbcont
from hbcont.hb.basis import HarmonicBasis
from hbcont.hb.mdof_residual import MDOFHarmonicBalance
from hbcont.hb.ship_residual import ShipHarmonicBalance
from hbcont.models import IsolatorParameters, ShipModel
from hbcont.models.mdof import Element, MDOFModel
from hbcont.models.nonlinear import Cubic, PowerLaw
from hbcont.solvers.newton import newton

OMEGAS = np.linspace(0.07, 2.9, 12)


@pytest.mark.parametrize("H", [3, 5])
def test_linear_ship_any_H_equals_exact_frf(H):
    m = ShipModel.from_parameters(isolator=IsolatorParameters(p=1.0, q=1.0))
    G = ShipHarmonicBalance(m, H)
    for W in OMEGAS:
        x = newton(lambda z: G.linearize(z, W)[:2], G.initial_guess(W)).x
        # exact: equipment z'' = -f, f = Delta + 2 eta Delta', modes driven by the wave and f (complex solve)
        n = m.n_modes
        A = np.zeros((n + 1, n + 1), dtype=complex)   # unknowns (Delta, q_0..q_{n-1}) at harmonic 1
        b = np.zeros(n + 1, dtype=complex)
        fD = 1.0 + 2j * m.eta * W                      # f = fD * Delta
        A[0, 0] = -W ** 2 + fD
        A[0, 1:] = -W ** 2 * m.Wc                      # (Delta + sum W q)'' + f = 0
        for k in range(n):
            A[k + 1, k + 1] = m.Xi[k] ** 2 - W ** 2 + 1j * m.two_zeta_Xi[k] * W
            A[k + 1, 0] = -m.gamma[k] * m.Wc[k] * fD
            b[k + 1] = m.wave_force(W)[k]
        exact = np.linalg.solve(A, b)[0]
        d1 = complex(x[1], -x[2])
        assert abs(d1 - exact) <= 1e-10 * abs(exact)
        assert np.max(np.abs(np.delete(x, [1, 2]))) <= 1e-13 * abs(exact)   # no other harmonic


def test_duffing_h1_amplitude_satisfies_the_classical_frequency_amplitude_equation():
    b = hbcont.trace("studies/examples/duffing.toml", harmonics=1, stability=False)
    u = b.amplitude ** 2
    w = b.omega
    resid = u * ((1.0 - w ** 2 + 0.75 * u) ** 2 + (0.04 * w) ** 2) - 0.09
    assert np.max(np.abs(resid)) < 1e-10
    assert b.omega.min() == 0.5 and b.omega.max() == 3.0


def _uncondensed(m, H, W, z):
    """All modal coordinates as unknowns: z = [Delta (2H+1), q_0 (2H+1), ..., q_{n-1} (2H+1)].

    Equipment: (Delta + sum W_n q_n)'' + f = 0; modes: q'' + 2 xi Xi q' + Xi^2 q - gamma W f = gQ cos-part.
    Time derivatives in theta = Omega T: d/dT = Omega D.  Returns residual and Jacobian.
    """
    basis = HarmonicBasis(H)
    D = basis.D * W
    D2 = D @ D
    nb = basis.size
    n = m.n_modes
    G = ShipHarmonicBalance(m, H)
    delta = z[:nb]
    q = z[nb:].reshape(n, nb)
    f, JF, _ = G.force(delta, W)
    r = [D2 @ (delta + m.Wc @ q) + f]
    J = np.zeros(((n + 1) * nb, (n + 1) * nb))
    J[:nb, :nb] = D2 + JF
    gq = m.wave_force(W)
    for k in range(n):
        load = np.zeros(nb)
        load[1], load[2] = gq[k].real, -gq[k].imag
        r.append(D2 @ q[k] + m.two_zeta_Xi[k] * (D @ q[k]) + m.Xi[k] ** 2 * q[k] - m.gamma[k] * m.Wc[k] * f - load)
        rows = slice((k + 1) * nb, (k + 2) * nb)
        J[:nb, rows] = m.Wc[k] * D2
        J[rows, :nb] = -m.gamma[k] * m.Wc[k] * JF
        J[rows, rows] = D2 + m.two_zeta_Xi[k] * D + m.Xi[k] ** 2 * np.eye(nb)
    return np.concatenate(r), J


@pytest.mark.parametrize("W", [0.3, 0.9, 1.6])
def test_condensed_equals_uncondensed_H5(W):
    m = ShipModel.from_parameters(isolator=IsolatorParameters(q=2.0))
    H = 5
    G = ShipHarmonicBalance(m, H)
    sols = [newton(lambda z: G.linearize(z, W)[:2], x0) for x0 in G.candidate_starts(W)]
    x = next(s.x for s in sols if s.converged)
    # start the uncondensed solve from the condensed solution's modal response perturbed by 1e-3
    Fc = HarmonicBasis.to_complex(G.force(x, W, jacobian=False)[0])
    q = HarmonicBasis.from_complex(m.modal_response(W, Fc)).T
    z0 = np.concatenate([x, q.ravel()])
    z0 = z0 * (1.0 + 1e-3 * np.sin(np.arange(z0.size)))
    sol = newton(lambda z: _uncondensed(m, H, W, z), z0)
    assert sol.converged, sol.message
    assert np.max(np.abs(sol.x[:x.size] - x)) <= 1e-10 * np.max(np.abs(x))


def _fd_jacobian(fun, x, h):
    return np.column_stack([(fun(x + h * e) - fun(x - h * e)) / (2 * h) for e in np.eye(x.size)])


@pytest.mark.parametrize("p,q", [(0.5, 0.5), (2.0, 2.0), (1.0, 3.0), (1.5, 0.5), (3.0, 1.5)])
def test_ship_jacobians_match_central_differences(p, q):
    m = ShipModel.from_parameters(isolator=IsolatorParameters(p=p, q=q))
    G = ShipHarmonicBalance(m, 5)
    W = 1.3
    rng = np.random.default_rng(3)
    x = G.initial_guess(W)
    x[3:] = 0.05 * np.abs(x[1:3]).max() * rng.normal(size=x.size - 3)
    r, J, dW = G.linearize(x, W)
    h = 1e-7 * np.max(np.abs(x))
    Jfd = _fd_jacobian(lambda z: G.residual(z, W), x, h)
    dWfd = (G.residual(x, W + 1e-6) - G.residual(x, W - 1e-6)) / 2e-6
    assert np.max(np.abs(J - Jfd)) <= 1e-6 * np.max(np.abs(J))
    assert np.max(np.abs(dW - dWfd)) <= 1e-6 * np.max(np.abs(dW))


@pytest.mark.parametrize("p", [0.5, 1.5, 2.0])
def test_mdof_jacobians_with_velocity_power_law_and_cubic(p):
    model = MDOFModel(M=np.diag([1.0, 2.0]), C=[[0.05, -0.01], [-0.01, 0.03]], K=[[2.0, -1.0], [-1.0, 1.5]],
                      elements=(Element(Cubic(0.7), (1.0, 0.0)), Element(PowerLaw(0.3, p), (1.0, -1.0), on="velocity"),
                                Element(PowerLaw(0.5, 0.5), (1.0, -1.0))),
                      force=np.array([0.2, 0.05]))
    G = MDOFHarmonicBalance(model, 4)
    W = 0.8
    rng = np.random.default_rng(5)
    # a realistic orbit: first harmonics dominate, higher ones decay (for e = 0.5 with non-decaying random
    # harmonics the quadrature itself is only accurate to ~1e-3, see docs/theory.md section 3.3)
    k = np.tile(HarmonicBasis(4).k, G.m)
    x = 0.3 * rng.normal(size=G.n_unknowns) * 0.1 ** np.maximum(k - 1, 0)
    r, J, dW = G.linearize(x, W)
    Jfd = _fd_jacobian(lambda z: G.residual(z, W), x, 1e-7)
    dWfd = (G.residual(x, W + 1e-6) - G.residual(x, W - 1e-6)) / 2e-6
    assert np.max(np.abs(J - Jfd)) <= 1e-6 * np.max(np.abs(J))
    assert np.max(np.abs(dW - dWfd)) <= 1e-6 * np.max(np.abs(dW))


def test_newton_converges_quadratically_for_half_exponents():
    """p = q = 0.5: the zero-crossing quadrature keeps the Jacobian exact, so Newton is quadratic."""
    m = ShipModel.from_parameters(isolator=IsolatorParameters(p=0.5, q=0.5))
    G = ShipHarmonicBalance(m, 5)
    W = 1.6
    x = newton(lambda z: G.linearize(z, W)[:2], G.initial_guess(W)).x
    z = x * (1.0 + 0.02 * np.cos(np.arange(x.size)))
    errs = []
    for _ in range(5):
        r, J, _ = G.linearize(z, W)
        z = z - np.linalg.solve(J, r)
        errs.append(np.max(np.abs(z - x)) / np.max(np.abs(x)))
    # each error is at most ~ C * previous^2 until round-off
    converging = [e for e in errs if e > 1e-14]
    assert len(converging) <= 4
    for e0, e1 in zip(converging[:-1], converging[1:]):
        assert e1 <= 50.0 * e0 ** 2 + 1e-15, errs
