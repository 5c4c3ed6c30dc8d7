"""Natural frequencies of the paper's hull, by hand, against the model and the paper.

omega_n^2 = (EI beta_n^4 + k_w) / (rho_b + rho_a),  k_w = rho g B,  rho_b = M_b / L
(paper eqs. 9b, 9c with the orthogonality relations 7d, 7e), and the dry
frequencies of eq. (7a).  The paper (section 7.1.1) quotes 0.18 Hz for the two
rigid modes and 1.01, 2.75, 5.37 Hz for the elastic ones.
"""
from __future__ import annotations

import numpy as np
import pytest

import hbcont

PAPER_HZ = np.array([0.18, 0.18, 1.01, 2.75, 5.37])
#: the paper's peak frequency ratios of <P_in> (section 7.1.1): Omega = 0.08, 0.08, 0.45, 1.22, 2.39
PAPER_OMEGA_PEAKS = np.array([0.08, 0.08, 0.45, 1.22, 2.39])


def _hand_frequencies(cfg, roots):
    s = cfg["ship"]
    L = s["length"]
    k_w = s["water_density"] * s["gravity"] * s["breadth"]
    rho_b = s["mass"] / L
    rho_a = s.get("added_mass", 0.0)
    beta = np.concatenate([[0.0, 0.0], roots[: s["elastic_modes"]] / L])
    wet = np.sqrt((s["EI"] * beta ** 4 + k_w) / (rho_b + rho_a)) / (2 * np.pi)
    dry = np.sqrt(s["EI"] / rho_b) * beta ** 2 / (2 * np.pi)
    return wet, dry


@pytest.mark.parametrize("added_mass", [0.0, 1.8e5])
@pytest.mark.parametrize("elastic_modes", [0, 3, 10])
def test_frequencies_match_hand_computation(make_config, ref_roots, added_mass, elastic_modes):
    cfg = make_config(**{"ship.added_mass": added_mass, "ship.elastic_modes": elastic_modes})
    model = hbcont.build_model(cfg)
    wet, dry = _hand_frequencies(cfg, ref_roots)
    np.testing.assert_allclose(model.natural_frequencies_hz, wet, rtol=1e-12)
    np.testing.assert_allclose(model.dry_frequencies_hz, dry, rtol=1e-12, atol=0)
    assert model.natural_frequencies_hz.shape == (elastic_modes + 2,)


def test_paper_frequencies_within_one_percent(paper_model):
    got = paper_model.natural_frequencies_hz
    rel = np.abs(got / PAPER_HZ - 1)
    assert np.all(rel < 0.01), (
        f"wet natural frequencies {np.array2string(got, precision=5)} Hz vs the paper's "
        f"{PAPER_HZ} Hz: relative differences {np.array2string(rel, precision=4)}")


def test_paper_frequency_ratios_within_one_percent(paper_model):
    """Xi_n = omega_n / Omega0 with Omega0 = sqrt(K/M) (a = 1 m): the paper's <P_in> peaks."""
    Omega0 = np.sqrt(1.92e6 / 9.6e3)
    np.testing.assert_allclose(paper_model.Omega0, Omega0, rtol=1e-15)
    Xi = paper_model.Xi
    np.testing.assert_allclose(Xi, 2 * np.pi * paper_model.natural_frequencies_hz / Omega0, rtol=1e-14)
    rel = np.abs(Xi / PAPER_OMEGA_PEAKS - 1)
    assert np.all(rel < 0.01), (
        f"Xi = {np.array2string(Xi, precision=5)} vs the paper's peaks {PAPER_OMEGA_PEAKS}: "
        f"relative differences {np.array2string(rel, precision=4)}")


def test_dry_elastic_frequencies_near_paper(paper_model):
    """The dry (in vacuo) elastic frequencies are also within 1 % of the quoted values."""
    dry = paper_model.dry_frequencies_hz[2:]
    rel = np.abs(dry / PAPER_HZ[2:] - 1)
    assert np.all(rel < 0.01), f"dry frequencies {dry} Hz vs {PAPER_HZ[2:]} Hz"
    np.testing.assert_array_equal(paper_model.dry_frequencies_hz[:2], 0.0)
