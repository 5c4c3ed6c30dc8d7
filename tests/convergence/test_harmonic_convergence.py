"""Convergence tier: the harmonic-balance error against the harmonic count H, its rate fitted and asserted.

The error of an H-harmonic solution is measured against the same problem solved with many
more harmonics (H_ref), as ``max |x_H - x_ref| / max |x_ref|`` over the coefficients.

* A polynomial law (the cubic Duffing spring) gives an analytic orbit: the error falls
  exponentially, ``log err`` linear in H with a rate well below zero.
* A power law ``u|u|^(e-1)`` with a non-odd exponent e has a kink (or an infinite slope)
  where u crosses zero: ``f(u(t))`` behaves like ``|t - t0|^e`` there, so its Fourier
  coefficients decay like ``k^-(e+1)`` and the structure's receptance (~ 1/k^2) makes the
  orbit's decay like ``k^-(e+3)``; the truncation error of the retained coefficients then
  falls algebraically, about like ``H^-(e+2)``.  The fitted slope of ``log err`` against
  ``log H`` must be at least ``e + 1.5`` (half an order of margin below the estimate), which a
  quadrature with an error floor or a wrong Jacobian (Newton converging elsewhere) fails.

This is the fit that ``studies/harmonics`` reports by hand (docs/accuracy.md).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import hbcont
from hbcont.hb.mdof_residual import MDOFHarmonicBalance
from hbcont.hb.ship_residual import ShipHarmonicBalance
from hbcont.models.mdof import duffing, power_law_oscillator
from hbcont.options import NewtonOptions
from hbcont.solvers.newton import newton

PAPER = Path(__file__).resolve().parents[2] / "studies" / "paper" / "paper.toml"
MARGIN = 1.5


def solution(hb, omega):
    r = newton(lambda z: hb.linearize(z, omega, False)[:2], hb.initial_guess(omega), NewtonOptions(max_iter=100))
    assert r.converged, r.message
    return r.x


def errors(make, omega, harmonics, reference):
    """Relative max-coefficient error of each H against H = reference (single element coordinate)."""
    ref = solution(make(reference), omega)
    out = []
    for H in harmonics:
        x = np.zeros(ref.size)
        x[:2 * H + 1] = solution(make(H), omega)
        out.append(float(np.max(np.abs(x - ref)) / np.max(np.abs(ref))))
    return np.array(out)


def algebraic_slope(harmonics, err) -> float:
    return float(np.polyfit(np.log(harmonics), np.log(err), 1)[0])


@pytest.mark.parametrize("label,model,omega,exponent", [
    ("spring q = 2", power_law_oscillator(k_nl=1.0, q=2.0, force=0.3, damping=0.05), 1.3, 2.0),
    ("spring q = 0.5", power_law_oscillator(k_nl=1.0, q=0.5, force=0.3, damping=0.05), 1.3, 0.5),
    ("damper p = 2", power_law_oscillator(k_nl=0.5, q=3.0, c_nl=0.3, p=2.0, force=0.3, damping=0.02), 1.2, 2.0),
])
def test_kinked_power_laws_converge_algebraically_at_the_predicted_order(label, model, omega, exponent):
    Hs = [3, 5, 7, 9, 13, 17]
    err = errors(lambda H: MDOFHarmonicBalance(model, H), omega, Hs, 61)
    slope = algebraic_slope(Hs, err)
    assert slope <= -(exponent + MARGIN), f"{label}: error ~ H^{slope:.2f}, expected about H^-{exponent + 2:g}"
    assert np.all(np.diff(err) < 0), f"{label}: the error does not fall monotonically: {err}"


@pytest.mark.parametrize("omega", [0.9, 1.6])
def test_paper_ship_q2_converges_algebraically(omega):
    model = hbcont.build_model(PAPER)
    Hs = [3, 5, 7, 9, 13]
    err = errors(lambda H: ShipHarmonicBalance(model, H), omega, Hs, 41)
    slope = algebraic_slope(Hs, err)
    assert slope <= -(2.0 + MARGIN), f"ship q = 2 at Omega = {omega}: error ~ H^{slope:.2f}"


@pytest.mark.parametrize("omega", [0.6, 3.0])
def test_cubic_duffing_converges_exponentially(omega):
    Hs = [1, 3, 5, 7]
    err = errors(lambda H: MDOFHarmonicBalance(duffing(force=0.3), H), omega, Hs, 25)
    err = np.maximum(err, 1e-15)                 # the last one can reach rounding
    rate = float(np.polyfit(Hs[:3], np.log(err[:3]), 1)[0])
    assert rate < -1.0, f"Duffing at Omega = {omega}: log error falls by only {rate:.2f} per harmonic"
    # exponential, not algebraic: the log-log slope steepens from one pair to the next
    pair = np.diff(np.log(err[:3])) / np.diff(np.log(Hs[:3]))
    assert pair[1] < pair[0], f"Duffing at Omega = {omega}: the decay does not steepen ({pair})"


def test_uniform_aft_converges_like_n_to_the_minus_e_plus_1_for_a_kinked_law():
    """The plain uniform AFT of u|u| errs like N^-3 (docs/theory.md); the zero-crossing quadrature is exact."""
    from hbcont.hb.aft import UniformAFT
    from hbcont.hb.basis import HarmonicBasis
    from hbcont.hb.zero_crossing import ZeroCrossingQuadrature
    from hbcont.models.nonlinear import PowerLaw

    H = 5
    rng = np.random.default_rng(7)
    x = rng.normal(size=2 * H + 1) / (1.0 + np.arange(2 * H + 1))
    law = PowerLaw(1.0, 2.0)
    exact = ZeroCrossingQuadrature(HarmonicBasis(H, 64), law).evaluate(x, False)[0]
    Ns = np.array([64, 128, 256, 512, 1024])
    err = [np.max(np.abs(UniformAFT(HarmonicBasis(H, int(N)), law, minimal=False).evaluate(x, False)[0] - exact))
           for N in Ns]
    slope = algebraic_slope(Ns, err)
    assert -3.0 - 0.5 <= slope <= -3.0 + 0.5, f"uniform AFT error ~ N^{slope:.2f}, expected N^-3"
