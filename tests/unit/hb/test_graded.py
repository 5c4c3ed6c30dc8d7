"""The graded zero-crossing quadrature against independent references, next to grazing points.

A signal u(theta) with a local extremum at margin s (s > 0: a valley of |u| that does not reach
zero, s < 0: a pair of zeros just born) is built from a random trigonometric polynomial by
shifting its mean.  References: ``mp_force`` integrates f(u) cos / sin k theta with tanh-sinh
quadrature (mpmath) between the zeros and extrema of u; ``brute_force`` (fast) puts breakpoints
at every real zero and at the real part of every complex zero with Im < 2 and grades every piece
towards each of them (ratio 2, 24-point panels, 64-point rules), the prototype's reference
(/work/scratch/grazing/refgraded.py), itself checked against mpmath here.
"""
from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest

from hbcont.hb.aft import make_quadrature
from hbcont.hb.basis import HarmonicBasis
from hbcont.hb.graded import GradedZeroCrossingQuadrature
from hbcont.hb.graded_geometry import complex_zeros, extrema
from hbcont.hb.graded_rules import PanelRules
from hbcont.hb.polynomial_force import PiecewisePolynomialForce
from hbcont.hb.zero_crossing import ZeroCrossingQuadrature, projection_scale
from hbcont.models.nonlinear import PowerLaw


def _u(x, H):
    def u(t):
        s = mp.mpf(x[0])
        for k in range(1, H + 1):
            s += x[2 * k - 1] * mp.cos(k * t) + x[2 * k] * mp.sin(k * t)
        return s
    return u


def mp_force(x, e, H, derivative=False, dps=30):
    """Reference (2H+1,) force coefficients (or the derivative harmonics h_0..h_2H, complex).

    Breakpoints at the zeros (refined in mpmath) and the extrema of u; tanh-sinh quadrature per piece."""
    mp.mp.dps = dps
    b = HarmonicBasis(H, 0)
    q = GradedZeroCrossingQuadrature(b, PowerLaw(1.0, e))
    u = _u([mp.mpf(float(v)) for v in x], H)
    zs = [mp.findroot(u, mp.mpf(float(z))) for z in q.zeros(x)]
    te, _ = extrema(q, q.signal(x))
    pts = sorted(set([mp.mpf(0), 2 * mp.pi] + [z % (2 * mp.pi) for z in zs] + [mp.mpf(float(t)) for t in te]))
    e = mp.mpf(e)
    if derivative:
        g = lambda t: e * abs(u(t)) ** (e - 1)                      # noqa: E731
        return np.array([complex(mp.quad(lambda t, m=m: g(t) * mp.expj(-m * t), pts) / (2 * mp.pi))
                         for m in range(2 * H + 1)])
    f = lambda t: mp.sign(u(t)) * abs(u(t)) ** e                   # noqa: E731
    out = [mp.quad(f, pts) / (2 * mp.pi)]
    for k in range(1, H + 1):
        out += [mp.quad(lambda t: f(t) * mp.cos(k * t), pts) / mp.pi, mp.quad(lambda t: f(t) * mp.sin(k * t), pts) / mp.pi]
    return np.array([float(v) for v in out])


def brute_force(x, e, H):
    """The brute-force reference force coefficients (see the module docstring)."""
    b = HarmonicBasis(H, 0)
    q = GradedZeroCrossingQuadrature(b, PowerLaw(1.0, e))
    rules = PanelRules(64, 24, e, 2.0, 1e-15)
    t = q.zeros(x)
    cz = complex_zeros(np.asarray(x, float), 2.0, 1e-14)
    cz = cz[~np.any((np.abs(np.angle(np.exp(1j * (cz.real[:, None] - t[None, :])))) < 1e-6)
                    & (cz.imag[:, None] < 1e-6), axis=1)] if t.size else cz
    roots = np.concatenate([t + 0j, cz])

    def scale(p):
        d = np.abs(np.angle(np.exp(1j * (roots.real - p))) + 1j * roots.imag)
        d = d[d > 1e-15]
        return d.min() if d.size else np.inf

    ends = np.append(t[1:], t[0] + 2 * np.pi)
    ar = np.where(cz.real < t[0], cz.real + 2 * np.pi, cz.real)
    out = []
    for a, c in zip(t, ends):
        pts = [(a, (True, scale(a), 10.0))]
        pts += [(r, (False, im, 10.0)) for r, im in sorted(zip(ar, cz.imag)) if a < r < c and min(r - a, c - r) > im]
        pts.append((c, (True, scale(c), 10.0)))
        for (p0, e0), (p1, e1) in zip(pts[:-1], pts[1:]):
            rules.graded(p0, p1, e0, e1, out)
    theta = np.concatenate([o[0] for o in out])
    w = np.concatenate([o[1] for o in out])
    S = b.synthesis(theta)
    return (S * projection_scale(H)).T @ (w * PowerLaw(1.0, e).force(S @ x))


def signal_at_margin(H, s, seed=3):
    """Coefficients whose local minimum of u nearest zero sits at s max|u| (sign(s) = valley / pair)."""
    rng = np.random.default_rng(seed)
    b = HarmonicBasis(H, 0)
    x = rng.normal(size=b.size) / np.arange(1, b.size + 1)
    q = GradedZeroCrossingQuadrature(b, PowerLaw(1.0, 0.5))
    th = np.linspace(0.0, 2 * np.pi, 40001)
    u = b.synthesis(th) @ x
    d = np.diff(u)
    mins = np.flatnonzero((d[:-1] < 0) & (d[1:] >= 0)) + 1
    k = mins[np.argmax(u[mins])]                       # the highest local minimum
    x[0] -= u[k]
    top = np.abs(b.synthesis(th) @ x).max()
    x[0] += s * top
    sm, _ = q.signed_margin(x, th[k])
    assert abs(sm - s) < 1e-2 * abs(s) + 1e-9        # (its margin is relative to the grid maximum)
    return b, x


def test_the_brute_force_reference_matches_mpmath():
    b, x = signal_at_margin(3, -1e-7)
    ref = mp_force(x, 0.5, 3, dps=20)
    assert np.abs(brute_force(x, 0.5, 3) - ref).max() <= 1e-14 * np.abs(ref).max()


@pytest.mark.parametrize("e,tol", [(0.5, 5e-14), (0.25, 3e-13)])
@pytest.mark.parametrize("s", [3e-4, 1e-7, -1e-7, -3e-4])
@pytest.mark.parametrize("seed", [3, 4])
def test_force_next_to_grazing_matches_the_reference(s, e, tol, seed):
    b, x = signal_at_margin(4, s, seed)
    law = PowerLaw(1.0, e)
    ref = brute_force(x, e, 4)
    got = GradedZeroCrossingQuadrature(b, law).evaluate(x, False)[0]
    plain = ZeroCrossingQuadrature(b, law).evaluate(x, False)[0]
    scale = np.abs(ref).max()
    assert np.abs(got - ref).max() <= tol * scale
    if abs(s) < 1e-3:
        assert np.abs(plain - ref).max() > 1e-9 * scale          # what the plain rule gets wrong there


def test_force_is_continuous_through_the_grazing_point():
    """F(s) across s = 0: the jumps of the plain rule (1e-6 .. 1e-4) are gone."""
    b, x0 = signal_at_margin(4, 0.0)
    law = PowerLaw(1.0, 0.5)
    g = GradedZeroCrossingQuadrature(b, law)
    top = np.abs(b.E @ x0).max()
    ss = np.array([-4e-9, -2e-9, -1e-9, 1e-9, 2e-9, 4e-9])
    F = np.array([g.evaluate(x0 + np.eye(b.size)[0] * s * top, False)[0] for s in ss])
    steps = np.abs(np.diff(F, axis=0)).max(axis=1)
    assert steps[2] <= 4.0 * max(steps[1], steps[3])           # no jump at s = 0 beyond the slope


def test_jacobian_and_derivative_harmonics_next_to_grazing():
    b, x = signal_at_margin(4, 2e-3)
    law = PowerLaw(1.0, 0.5)
    g = GradedZeroCrossingQuadrature(b, law)
    F, J = g.evaluate(x)
    h = 1e-7 * np.linalg.norm(x)
    Jfd = np.column_stack([(g.evaluate(x + h * c, False)[0] - g.evaluate(x - h * c, False)[0]) / (2 * h)
                           for c in np.eye(b.size)])
    assert np.abs(J - Jfd).max() <= 1e-6 * np.abs(J).max()
    ref = mp_force(x, 0.5, 4, derivative=True, dps=15)
    # the nodes are chosen for the force: the more singular |u|^(e-1) next to the valley is
    # resolved to ~4e-9 relative here (enough for Newton and for Hill's method)
    assert np.abs(g.derivative_harmonics(x, 8) - ref).max() <= 1e-7 * np.abs(ref).max()


def test_three_zeros_inside_one_grid_cell():
    """cos u + c cos 3u, u = t - 0.3, with c = 1/3 + 1e-5: three zeros within 0.01 of pi/2 + 0.3 (one grid cell)."""
    b = HarmonicBasis(3, 64)
    phi, c = 0.3, 1.0 / 3.0 + 1e-5
    x = np.array([0.0, np.cos(phi), np.sin(phi), 0.0, 0.0, c * np.cos(3 * phi), c * np.sin(3 * phi)])
    g = GradedZeroCrossingQuadrature(b, PowerLaw(1.0, 0.5))
    t = g.zeros(x)
    assert t.size == 6 and np.abs(b.synthesis(t) @ x).max() < 1e-14
    assert np.sum(np.abs(t - np.pi / 2 - phi) < 0.01) == 3 and np.sum(np.abs(t - 1.5 * np.pi - phi) < 0.01) == 3
    assert ZeroCrossingQuadrature(b, PowerLaw(1.0, 0.5)).zeros(x).size < 6       # the plain finder misses some
    ref = brute_force(x, 0.5, 3)
    assert np.abs(g.evaluate(x, False)[0] - ref).max() <= 1e-13 * np.abs(ref).max()


def test_laws_with_bounded_slope_keep_the_plain_rule():
    b = HarmonicBasis(5)
    assert type(make_quadrature(b, PowerLaw(1.0, 1.5))) is ZeroCrossingQuadrature
    assert type(make_quadrature(b, PowerLaw(1.0, 2.0))) is PiecewisePolynomialForce     # even integer: closed form
    assert type(make_quadrature(b, PowerLaw(1.0, 0.5))) is GradedZeroCrossingQuadrature


def test_extrema_between_three_zeros_inside_one_grid_cell():
    """The two extrema between a near-triple zero lie inside one grid cell: found from the zero intervals."""
    b = HarmonicBasis(3, 64)
    phi, c = 0.3, 1.0 / 3.0 + 1e-5
    x = np.array([0.0, np.cos(phi), np.sin(phi), 0.0, 0.0, c * np.cos(3 * phi), c * np.sin(3 * phi)])
    g = GradedZeroCrossingQuadrature(b, PowerLaw(1.0, 0.5))
    t = g.zeros(x)
    te, s = extrema(g, g.signal(x))
    ends = np.append(t[1:], t[0] + 2 * np.pi)
    inside = np.mod(te[None, :] - t[:, None], 2 * np.pi) < (ends - t)[:, None]
    assert np.all(inside.sum(axis=1) >= 1)                    # an extremum in every zero interval
    v = b.synthesis(te) @ (b.D @ x)
    assert np.abs(v).max() < 1e-12                             # ... and they are extrema
    sm, th = g.signed_margin(x)
    assert sm < 0 and abs(sm) < 1e-6                          # at one of the two near-triple zeros
    assert abs(np.angle(np.exp(2j * (th - np.pi / 2 - phi)))) < 0.02
