"""hbcont.postprocess.peaks against dense sampling: products of signals and their maxima over a period.

The references sample the signals at 20 001 phases directly from their harmonics
(u = Re sum_k U_k e^{i k theta}), written out here; a sampled maximum lies below the true one by
at most the grid's curvature error (~1e-8 relative), so the library's refined maximum must lie
within that above it.
"""
from __future__ import annotations

import numpy as np
import pytest

from hbcont.options import OrbitOptions
from hbcont.postprocess.peaks import abs_max, equipment_velocity, harmonics, product, samples, signal_max

RNG = np.random.default_rng(19)
THETA = 2 * np.pi * np.arange(20001) / 20001


def _dense(U):
    k = np.arange(np.shape(U)[-1])
    return np.real(np.exp(1j * np.outer(THETA, k)) @ np.atleast_2d(U).T).T     # (npts, n_theta)


def _random(npts, H, decay=0.5):
    U = (RNG.normal(size=(npts, H + 1)) + 1j * RNG.normal(size=(npts, H + 1))) * decay ** np.arange(H + 1)
    U[:, 0] = U[:, 0].real
    return U


@pytest.mark.parametrize("H", [1, 3, 7])
def test_samples_and_harmonics_are_inverse(H):
    U = _random(4, H)
    N = 4 * (H + 1)
    u = samples(U, N)
    theta = 2 * np.pi * np.arange(N) / N
    k = np.arange(H + 1)
    assert np.allclose(u, np.real(np.exp(1j * np.outer(theta, k)) @ U.T).T, rtol=0, atol=1e-14)
    assert np.allclose(harmonics(u, H), U, rtol=0, atol=1e-14)


@pytest.mark.parametrize("H", [1, 4, 9])
def test_product_has_the_exact_harmonics_of_the_product(H):
    U, V = _random(3, H), _random(3, H)
    W = product(U, V)
    assert W.shape == (3, 2 * H + 1)
    assert np.max(np.abs(_dense(W) - _dense(U) * _dense(V))) < 1e-13 * np.max(np.abs(_dense(U) * _dense(V)))


@pytest.mark.parametrize("H", [1, 3, 7])
def test_signal_max_and_abs_max_match_dense_sampling(H):
    U = _random(25, H)
    u = _dense(U)
    top, atop = signal_max(U), abs_max(U)
    scale = np.abs(u).max(axis=1)
    assert np.all(top >= u.max(axis=1) - 1e-14 * scale) and np.all(top <= u.max(axis=1) + 1e-6 * scale)
    assert np.all(atop >= scale * (1 - 1e-14)) and np.all(atop <= scale * (1 + 1e-6))
    assert signal_max(U[0]) == pytest.approx(top[0], rel=1e-15)        # one signal: a float
    # a coarse grid refined by more Newton steps: never above the true maximum, mostly on it
    coarse = signal_max(U, OrbitOptions(peak_samples_per_harmonic=8, peak_newton_steps=8))
    assert np.all(coarse <= top + 1e-12 * np.abs(top)) and np.mean(np.isclose(coarse, top, rtol=1e-12)) > 0.8


def test_signal_max_of_a_sinusoid_is_its_amplitude():
    U = np.array([[0.0, 2.0 * np.exp(0.3j)], [0.5, -1.0j]])
    assert np.allclose(signal_max(U), [2.0, 1.5], rtol=1e-15)
    assert np.allclose(abs_max(U), [2.0, 1.5], rtol=1e-15)


def test_equipment_velocity_integrates_z_double_prime_equals_minus_f():
    """z'' = -f_c: the derivative of z'_k = i F_k / w_k is -F_k, for a period-2 orbit too."""
    F = _random(2, 4)
    W = np.array([0.7, 1.3])
    for n in (1, 2):
        zd = equipment_velocity(W, F, n)
        w = W[:, None] * np.arange(5) / n
        assert np.allclose((1j * w * zd)[:, 1:], -F[:, 1:], rtol=1e-15)
        assert np.all(zd[:, 0] == 0)
