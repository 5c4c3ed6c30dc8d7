"""Config validation through the Python API: the same bad configs as the CLI tests.

``hbcont.sweep(dict)`` (and ``hbcont.sweep(path)`` for file-level errors) must
raise :class:`hbcont.InputError` with a one-line message naming the key, before
any computation.
"""
from __future__ import annotations

import tomllib

import numpy as np
import pytest

import hbcont
from hbcont.config import load_config
from conftest import BAD_CONFIGS, PAPER_CONFIG, dump_toml  # (tests/ is on sys.path)


def _source(cfg, tmp_path):
    """A dict is passed as is; text, bytes and 'missing' become a path."""
    if isinstance(cfg, dict):
        return cfg
    path = tmp_path / "config.toml"
    if isinstance(cfg, bytes):
        path.write_bytes(cfg)
    elif isinstance(cfg, str):
        path.write_text(cfg, encoding="utf-8")
    return path


@pytest.mark.parametrize("name", list(BAD_CONFIGS))
def test_sweep_raises_input_error(name, tmp_path, monkeypatch):
    cfg, must = BAD_CONFIGS[name]
    # computing anything would be a failure of "rejected before any computation"
    import hbcont.analyses.sweep

    def no_compute(*a, **k):
        raise AssertionError("a computation started for a bad config")

    monkeypatch.setattr(hbcont.analyses.sweep, "natural_sweep", no_compute)
    with pytest.raises(hbcont.InputError) as info:
        hbcont.sweep(_source(cfg, tmp_path), "up", step=0.01)
    msg = str(info.value)
    assert "\n" not in msg, f"message is not one line: {msg!r}"
    assert must in msg, f"message does not name {must!r}: {msg!r}"


@pytest.mark.parametrize("kwargs,must", [
    ({"direction": "sideways"}, "direction"),
    ({"step": -0.01}, "step"),
    ({"step": 0.0}, "step"),
    ({"omega_min": 5.0}, "omega_min"),
    ({"harmonics": 0}, "harmonics"),
    ({"no_such_key": 1.0}, "no_such_key"),
])
def test_sweep_bad_arguments(paper_config, kwargs, must):
    with pytest.raises(hbcont.InputError) as info:
        hbcont.sweep(paper_config, **kwargs)
    assert must in str(info.value) and "\n" not in str(info.value)


def test_input_error_fields():
    with pytest.raises(hbcont.InputError) as info:
        load_config({**PAPER_CONFIG, "isolator": {**PAPER_CONFIG["isolator"], "p": 0.0}})
    e = info.value
    assert e.field == "isolator.p" and e.value == 0.0
    assert isinstance(e, ValueError)


def test_defaults_and_wavelength_ratio():
    cfg = {k: dict(v) for k, v in PAPER_CONFIG.items()}
    for key in ("added_mass", "elastic_modes", "water_density", "gravity"):
        del cfg["ship"][key]
    del cfg["wave"]["wavelength"]
    cfg["wave"]["wavelength_over_length"] = 0.35
    c = load_config(cfg)
    assert c.sections["ship"]["added_mass"] == 0.0
    assert c.sections["ship"]["elastic_modes"] == 3
    assert c.sections["ship"]["water_density"] == 1025.0
    assert c.sections["ship"]["gravity"] == 9.81
    assert c.sections["wave"]["wavelength"] == pytest.approx(0.35 * 143.0, rel=1e-15)
    assert c.analysis["harmonics"] == 1
    model = hbcont.build_model(c)
    ref = hbcont.build_model({**PAPER_CONFIG, "wave": {"amplitude": 1.0, "wavelength": 0.35 * 143.0}})
    np.testing.assert_array_equal(model.wave_force(0.9), ref.wave_force(0.9))


def test_file_and_dict_give_the_same_config(tmp_path):
    path = tmp_path / "paper.toml"
    path.write_text(dump_toml(PAPER_CONFIG), encoding="utf-8")
    a, b = load_config(path), load_config(PAPER_CONFIG)
    assert a.sections == b.sections
    assert a.text == path.read_text(encoding="utf-8")
    # the provenance text of a dict config parses back to the same dict
    assert tomllib.loads(b.text) == PAPER_CONFIG
    assert load_config(a) is a


def test_integer_values_accepted_for_floats():
    cfg = {k: dict(v) for k, v in PAPER_CONFIG.items()}
    cfg["isolator"]["p"] = 1
    cfg["ship"]["length"] = 143
    c = load_config(cfg)
    assert c.sections["isolator"]["p"] == 1.0 and isinstance(c.sections["isolator"]["p"], float)


def test_overrides_are_validated(paper_config):
    c = load_config(paper_config).with_overrides(omega_min=0.2, omega_max=0.6)
    assert (c.analysis["omega_min"], c.analysis["omega_max"]) == (0.2, 0.6)
    with pytest.raises(hbcont.InputError, match="analysis.omega_min"):
        load_config(paper_config).with_overrides(omega_min=0.9, omega_max=0.6)


def test_sweep_step_default_from_config(make_config):
    cfg = make_config(**{"analysis.sweep_step": 0.25, "ship.elastic_modes": 0, "isolator.q": 1.0})
    b = hbcont.sweep(cfg, "up")
    np.testing.assert_allclose(np.diff(b.omega)[:-1], 0.25, rtol=1e-12)
    assert b.attrs["sweep_step"] == 0.25
