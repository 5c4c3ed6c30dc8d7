"""hbcont.postprocess.attractors against the functions it replaces in studies/stability/run.py.

The reference functions below are copied verbatim from studies/stability/run.py as of
commit b3aa88d (before they moved to the library), with their module constants; every
library result must equal theirs exactly on the sample period-end sequences, and the
sample sequences are built so that each verdict (back on the orbit, growing, period-m,
approaching period-m, neither) is reached.
"""
from __future__ import annotations

import numpy as np
import pytest

from hbcont.errors import InputError
from hbcont.options import AttractorOptions
from hbcont.postprocess.attractors import (amplitude_spectrum, classify_attractor, growth_rate, orbit_distance,
                                           spectrum_peaks)

# ------------------------------------------------------------------ the old study functions (reference)
PERIODIC_TOL = 1e-5
APPROACH_TOL = 1e-3
ORBIT_TOL = 1e-3
SATURATION = 1e-1
MAX_ORDER = 12
GROWTH_SKIP, GROWTH_CAP, GROWTH_MIN = 50, 1e-1, 10


def old_classify(ends, s_star, scale, last):
    tail, prev = ends[-last:], ends[-2 * last:-last]
    d_orbit = float(np.max(np.abs(tail - s_star)) / scale)
    out = {"distance_to_orbit": d_orbit, "left": bool(np.max(np.abs(ends - s_star)) / scale > ORBIT_TOL)}
    if d_orbit < ORBIT_TOL:
        return dict(out, attractor="period-1 (the analysed orbit)", order=1)
    if d_orbit < SATURATION:
        return dict(out, attractor=f"growing, not saturated after {len(ends) - 1} periods", order=0)
    for m in range(1, MAX_ORDER + 1):
        d_now = float(np.max(np.abs(tail[m:] - tail[:-m])) / scale)
        d_before = float(np.max(np.abs(prev[m:] - prev[:-m])) / scale) if len(prev) > m else float("inf")
        name = f"period-{m}" + (" (another period-1 orbit)" if m == 1 else "")
        if d_now < PERIODIC_TOL:
            return dict(out, attractor=name, order=m, mismatch=d_now)
        if d_now < APPROACH_TOL and d_now <= 0.5 * d_before:
            return dict(out, attractor=f"approaching {name}", order=m, mismatch=d_now, mismatch_before=d_before)
    spread = float(np.max(np.ptp(tail, axis=0)) / scale)
    return dict(out, attractor="not periodic up to period 12 (quasi-periodic or chaotic)", order=0, spread=spread)


def old_growth_rate(ends, s_star, scale):
    dist = np.max(np.abs(ends - s_star), axis=1) / scale
    end = int(np.argmax(dist >= GROWTH_CAP)) if np.any(dist >= GROWTH_CAP) else dist.size
    start = min(GROWTH_SKIP, end // 3)
    if end - start < GROWTH_MIN:
        return float("nan")
    k = np.arange(start, end)
    return float(np.exp(np.polyfit(k, np.log(dist[start:end]), 1)[0]))


def old_peaks(freq, spec, count=6):
    i = np.nonzero((spec[1:-1] > spec[:-2]) & (spec[1:-1] >= spec[2:]))[0] + 1
    top = i[np.argsort(-spec[i])[:count]]
    return [(float(freq[k]), float(spec[k])) for k in sorted(top)]


def old_spectrum(delta, P, n_sub, omega):
    spec = np.abs(np.fft.rfft((np.array(delta) - np.mean(delta)) * np.hanning(len(delta)))) / len(delta)
    freq = np.fft.rfftfreq(len(delta), d=P / n_sub) * 2.0 * np.pi / omega
    return freq, spec


# ------------------------------------------------------------------ sample period-end sequences
ORBIT = np.array([0.8, -0.3, 0.05, 1.2])
SCALE = float(np.max(np.abs(ORBIT)))
DIRECTION = np.array([1.0, 0.5, -0.2, 0.3])


def grow(rate, periods, start=1e-4, cap=2.0):
    """A perturbation growing by ``rate`` per period along DIRECTION, saturating at ``cap`` (times SCALE)."""
    k = np.arange(periods + 1)
    amp = np.minimum(start * rate ** k, cap)
    return ORBIT + SCALE * amp[:, None] * DIRECTION


def cycle(states, periods, decay=0.0, rng=None):
    """Period-end states cycling through ``states`` (far from ORBIT), with a decaying mismatch."""
    states = np.asarray(states, dtype=float)
    k = np.arange(periods + 1)
    out = states[k % len(states)].copy()
    if decay:
        noise = (rng or np.random.default_rng(0)).standard_normal(out.shape)
        out += SCALE * decay ** k[:, None] * noise
    return out


def torus(periods, rotation=np.sqrt(2.0) - 1.0, radius=0.6):
    """Period-end states on a closed curve around a point far from ORBIT (irrational rotation)."""
    th = 2.0 * np.pi * rotation * np.arange(periods + 1)
    centre = ORBIT + SCALE * np.array([1.0, 0.0, 0.0, 0.0])
    return centre + SCALE * radius * np.column_stack([np.cos(th), np.sin(th), 0.3 * np.cos(th), 0.1 * np.sin(th)])


def three_states(seed):
    rng = np.random.default_rng(seed)
    return ORBIT + SCALE * (0.5 + rng.random((3, ORBIT.size)))


SAMPLES = {
    "back on the orbit": (ORBIT + 1e-5 * SCALE * 0.97 ** np.arange(301)[:, None] * DIRECTION, 1),
    "growing": (grow(1.01, 300), 0),
    "period-1 elsewhere": (cycle([ORBIT + 0.5 * SCALE], 300, decay=0.9), 1),
    "period-3": (cycle(three_states(1), 600), 3),
    "approaching period-3": (cycle(three_states(2), 600, decay=0.98), 3),
    "period-7": (cycle(ORBIT + SCALE * (0.5 + np.random.default_rng(3).random((7, 4))), 800), 7),
    "torus": (torus(700), 0),
    "growing then torus": (np.vstack([grow(1.05, 200, cap=1e-2)[:-1], torus(400)]), 0),
}


@pytest.mark.parametrize("key", sorted(SAMPLES))
@pytest.mark.parametrize("last", [100, 37])
def test_classification_equals_the_study_function(key, last):
    ends, order = SAMPLES[key]
    new = classify_attractor(ends, ORBIT, SCALE, last)
    assert new == old_classify(ends, ORBIT, SCALE, last)
    if last == 100:
        assert new["order"] == order, new


def test_each_verdict_is_reached():
    verdicts = {k: classify_attractor(e, ORBIT, SCALE, 100)["attractor"] for k, (e, _) in SAMPLES.items()}
    assert verdicts["back on the orbit"] == "period-1 (the analysed orbit)"
    assert verdicts["growing"] == "growing, not saturated after 300 periods"
    assert verdicts["period-1 elsewhere"] == "period-1 (another period-1 orbit)"
    assert verdicts["period-3"] == "period-3"
    assert verdicts["approaching period-3"] == "approaching period-3"
    assert verdicts["period-7"] == "period-7"
    assert verdicts["torus"] == "not periodic up to period 12 (quasi-periodic or chaotic)"


def test_default_scale_is_the_orbit_size_and_options_apply():
    ends, _ = SAMPLES["growing"]
    assert classify_attractor(ends, ORBIT) == classify_attractor(ends, ORBIT, SCALE)
    strict = AttractorOptions(saturation=1e-3, orbit_tol=1e-4)
    assert classify_attractor(ends, ORBIT, options=strict)["attractor"].startswith("not periodic up to period 12")
    short = AttractorOptions(max_order=2)
    assert classify_attractor(SAMPLES["period-3"][0], ORBIT, options=short)["attractor"] == \
        "not periodic up to period 2 (quasi-periodic or chaotic)"


@pytest.mark.parametrize("key", sorted(SAMPLES))
def test_growth_rate_equals_the_study_function(key):
    ends, _ = SAMPLES[key]
    new, old = growth_rate(ends, ORBIT, SCALE), old_growth_rate(ends, ORBIT, SCALE)
    assert (np.isnan(new) and np.isnan(old)) or new == old


@pytest.mark.parametrize("rate", [1.003, 1.02, 1.2])
def test_growth_rate_recovers_a_geometric_growth(rate):
    ends = grow(rate, 1500)
    assert growth_rate(ends, ORBIT) == pytest.approx(rate, rel=1e-9)
    assert growth_rate(ends, ORBIT) == old_growth_rate(ends, ORBIT, SCALE)


def test_growth_rate_is_nan_without_a_linear_phase():
    assert np.isnan(growth_rate(grow(2.0, 40, start=0.05), ORBIT))   # saturates after 2 periods
    assert np.isnan(growth_rate(ORBIT[None] + np.zeros((5, 4)) + 1e-3, ORBIT))


def test_orbit_distance():
    ends = np.array([ORBIT, ORBIT + [0.0, 0.6, 0.0, 0.0], ORBIT - [0.0, 0.0, 0.0, 2.4]])
    assert np.allclose(orbit_distance(ends, ORBIT), [0.0, 0.5, 2.0])
    with pytest.raises(InputError):
        orbit_distance(ends[:, :3], ORBIT)
    with pytest.raises(InputError):
        orbit_distance(ends, np.zeros(4))


def test_bad_arguments_raise():
    with pytest.raises(InputError):
        classify_attractor(SAMPLES["torus"][0], ORBIT, last=1)
    for bad in ({"orbit_tol": 0.0}, {"saturation": 1e-4}, {"max_order": 0}, {"approach_ratio": 2.0},
                {"growth_min": 1}):
        with pytest.raises(InputError):
            AttractorOptions(**bad)


# ------------------------------------------------------------------ spectra
def signal(omega, n_sub, periods, parts):
    P = 2.0 * np.pi / omega
    t = np.arange(periods * n_sub) * P / n_sub
    return sum(a * np.cos(f * omega * t + ph) for f, a, ph in parts) + 0.3, P


@pytest.mark.parametrize("omega", [1.28, 0.37])
def test_spectrum_and_peaks_equal_the_study_functions(omega):
    n_sub, periods = 8, 120
    u, P = signal(omega, n_sub, periods, [(1.0, 1.0, 0.2), (1.0 / 3.0, 0.05, 1.0), (2.0, 0.01, 0.0),
                                          (0.618, 0.002, 0.5)])
    freq, spec = amplitude_spectrum(list(u), P / n_sub, omega)
    f_old, s_old = old_spectrum(list(u), P, n_sub, omega)
    assert np.array_equal(freq, f_old) and np.array_equal(spec, s_old)
    peaks = spectrum_peaks(freq, spec)
    assert peaks == old_peaks(f_old, s_old)
    assert spectrum_peaks(freq, spec, count=3) == old_peaks(f_old, s_old, count=3)
    # the three largest components are found where they are (in units of omega), largest first by size
    top = sorted(spectrum_peaks(freq, spec, count=3), key=lambda p: -p[1])
    assert [round(f, 2) for f, _ in top] == [1.0, 0.33, 2.0]
    assert top[0][1] == pytest.approx(0.25, rel=1e-2)    # a / 2 of the Hann window's coherent gain 1/2


def test_spectrum_needs_a_signal():
    with pytest.raises(InputError):
        amplitude_spectrum([1.0], 0.1, 1.0)
