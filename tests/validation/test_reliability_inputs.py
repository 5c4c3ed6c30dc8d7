"""Issue 18, classes 3, 4, 6 and 7: studies, config and arguments, the Python API, a crash after the computation.

Each test re-runs an attack of the issue's description:

* studies: grid values that format to one case name (``[0.1, 0.1000001, 0.10000002]``,
  ``[1, 1.0]``) -- names exact, or a refusal (exit 2) naming both cases;
* config and arguments: 50 000-deep nested TOML, a study file that is not UTF-8, an
  unreadable config, a newline in a key, ``sweep --step`` 1e-300 / 5e-324 / 1e-9,
  ``--omega-max 1e308``, the ship with overflow-prone values, a 5 MB bad value -- exit 2,
  one line, the key named, at most ~80 characters of the value quoted;
* the Python API: the documented :class:`~hbcont.InputError` for wrong argument types,
  ``build_system(time_samples=0 / 10**10)``; ``info --json`` is strict JSON;
* a failure after the continuation (stability that cannot be computed at some points)
  keeps the branch: saved, the failure named in one line, the points marked.
"""
from __future__ import annotations

import json
import os
import time

import numpy as np
import pytest

import hbcont
from _attack import DUFFING, DUFFING_TOML, assert_error, run_cli
from conftest import PAPER_CONFIG


@pytest.fixture
def cli(capsys):
    return lambda *argv: run_cli(capsys, *argv)


def _toml(cfg: dict) -> str:
    out = []
    for section, table in cfg.items():
        if isinstance(table, dict):
            out.append(f"[{section}]")
            out.extend(f"{k} = {v!r}" if not isinstance(v, str) else f'{k} = "{v}"' for k, v in table.items())
        else:
            out.insert(0, f'{section} = "{table}"')
    return "\n".join(out) + "\n"


# ====================================================================== 3. studies


@pytest.mark.parametrize("values", ["[0.1, 0.1000001, 0.10000002]", "[1, 1.0]"])
def test_grid_values_that_print_alike_are_never_silently_dropped(tmp_path, values):
    p = tmp_path / "s.toml"
    p.write_text(DUFFING_TOML + f'[study]\n[study.grid]\n"duffing.force" = {values}\n')
    from hbcont.parametric.spec import parse_study
    try:
        spec = parse_study(p)
    except hbcont.InputError as exc:       # refused: both cases named
        assert "\n" not in str(exc) and "same name" in str(exc)
        return
    vals = json.loads(values)
    assert len(spec.cases) == len(vals)
    for name, over in spec.overrides.items():
        assert float(name.split("=")[1]) == over["duffing.force"], (name, over)


def test_a_large_study_warns_and_is_not_refused(tmp_path):
    from hbcont.parametric.spec import WARN_CASES, StudyWarning, parse_study
    p = tmp_path / "s.toml"
    values = ", ".join(repr(0.1 + 1e-4 * i) for i in range(WARN_CASES + 1))
    p.write_text(DUFFING_TOML + f'[study]\n[study.grid]\n"duffing.force" = [{values}]\n')
    with pytest.warns(StudyWarning, match=f"{WARN_CASES + 1} cases"):
        spec = parse_study(p)
    assert len(spec.cases) == WARN_CASES + 1


# ====================================================================== 4. config and arguments


def _write(tmp_path, name, data: bytes):
    p = tmp_path / name
    p.write_bytes(data)
    return p


CONFIG_ATTACKS = {
    "nested-array": lambda t: _write(t, "a.toml", DUFFING_TOML.encode() + b"x = " + b"[" * 50_000 + b"]" * 50_000),
    "nested-table": lambda t: _write(t, "a.toml", DUFFING_TOML.encode() + b"x = " + b"{a = " * 50_000 + b"1"
                                     + b"}" * 50_000),
    "newline-in-key": lambda t: _write(t, "a.toml", DUFFING_TOML.replace("[duffing]\n", '[duffing]\n"ma\\nss" = 1\n')
                                       .encode()),
    "not-utf8": lambda t: _write(t, "a.toml", DUFFING_TOML.encode() + b"# \xff\xfe\n"),
    "huge-bad-value": lambda t: _write(t, "a.toml", DUFFING_TOML.replace("mass = 1.0", 'mass = "' + "x" * 5_000_000 + '"')
                                       .encode()),
}


@pytest.mark.parametrize("attack", list(CONFIG_ATTACKS))
def test_hostile_config_files_exit_2_with_one_short_line(cli, tmp_path, attack):
    p = CONFIG_ATTACKS[attack](tmp_path)
    assert_error(cli("trace", p, "-o", tmp_path / "o.h5"), 2)
    s = tmp_path / "s.toml"
    s.write_bytes(p.read_bytes() + b'\n[study]\n[study.grid]\n"duffing.force" = [0.1]\n')
    assert_error(cli("study", s, "-o", tmp_path / "s.h5"), 2)
    assert not (tmp_path / "o.h5").exists() and not (tmp_path / "s.h5").exists()


def test_unreadable_config_exits_2(cli, tmp_path):
    if os.geteuid() == 0:
        p = tmp_path / "dir.toml"      # root reads any file: a folder is unreadable as a config
        p.mkdir()
    else:
        p = tmp_path / "a.toml"
        p.write_text(DUFFING_TOML)
        p.chmod(0)
    assert_error(cli("trace", p, "-o", tmp_path / "o.h5"), 2)


@pytest.mark.parametrize("argv", [["--step", "1e-300"], ["--step", "5e-324"], ["--step", "1e-9"],
                                  ["--omega-max", "1e308"], ["--omega-min", "5e-324"]])
def test_sweep_arguments_that_overflow_or_allocate_gigabytes_exit_2(cli, tmp_path, argv):
    cfg = tmp_path / "d.toml"
    cfg.write_text(DUFFING_TOML)
    t0 = time.monotonic()
    assert_error(cli("sweep", cfg, "--direction", "up", "-o", tmp_path / "o.h5", *argv), 2, argv[0].lstrip("-")
                 .replace("-", "_") if argv[0] != "--step" else "step")
    assert time.monotonic() - t0 < 10


def test_timesim_at_a_denormal_frequency_exits_2_at_once(cli, tmp_path):
    cfg = tmp_path / "d.toml"
    cfg.write_text(DUFFING_TOML)
    t0 = time.monotonic()
    assert_error(cli("timesim", cfg, "--omega", "5e-324", "-o", tmp_path / "o.h5"), 2, "omega")
    assert time.monotonic() - t0 < 10


@pytest.mark.parametrize("key,value", [("wave.amplitude", 1e308), ("equipment.mass", 1e-300),
                                       ("wave.wavelength", 1e-300)])
def test_ship_values_that_overflow_the_model_exit_2_naming_the_key(cli, tmp_path, key, value):
    cfg = {s: dict(t) for s, t in PAPER_CONFIG.items()}
    section, name = key.split(".")
    cfg[section][name] = value
    p = tmp_path / "ship.toml"
    p.write_text(_toml(cfg))
    assert_error(cli("trace", p, "-o", tmp_path / "o.h5"), 2, key)


# ====================================================================== 6. the Python API


def _api_attacks(tmp_path):
    b = hbcont.trace(DUFFING, stability=False, should_stop=lambda: True)
    return {
        "load(123)": lambda: hbcont.load(123),
        "save(b, 123)": lambda: hbcont.save(b, 123),
        "trace(should_stop='yes')": lambda: hbcont.trace(DUFFING, should_stop="yes"),
        "resume('f.h5')": lambda: hbcont.resume(str(tmp_path / "f.h5")),
        "timesim(options={})": lambda: hbcont.timesim(DUFFING, 1.0, options={}),
        "fold_curves(param=5)": lambda: hbcont.fold_curves(DUFFING, param=5, value_range=(0.1, 0.3)),
        "solve(x0=wrong length)": lambda: hbcont.solve(DUFFING, 1.0, x0=np.zeros(7)),
        "build_system(time_samples=10**10)": lambda: hbcont.build_system(DUFFING, time_samples=10 ** 10),
        "build_system(time_samples=0)": lambda: hbcont.build_system(DUFFING, time_samples=0),
    }


def test_public_functions_raise_the_documented_input_error(tmp_path):
    bad = []
    for name, call in _api_attacks(tmp_path).items():
        try:
            call()
            bad.append(f"{name}: accepted")
        except hbcont.InputError as exc:
            if "\n" in str(exc):
                bad.append(f"{name}: a message of several lines")
        except Exception as exc:  # noqa: BLE001 - that is the point
            bad.append(f"{name}: {type(exc).__name__}: {str(exc)[:200]}")
    assert not bad, "\n".join(bad)


def test_info_json_is_strict_json(cli, tmp_path):
    b = hbcont.trace(DUFFING, stability=False)
    b.arrays["amplitude"] = b.amplitude.copy()
    b.arrays["amplitude"][:] = np.nan
    p = hbcont.save(b, tmp_path / "nan.h5")
    rc, out, err = cli("info", "--json", p)
    assert rc == 0, err
    json.loads(out, parse_constant=lambda c: pytest.fail(f"bare {c} in info --json"))


# ====================================================================== 7. a crash after the computation


def test_stability_that_fails_after_the_continuation_keeps_the_branch(cli, tmp_path, monkeypatch):
    """The issue's ship (q = 0.5, H = 31) raised LinAlgError from ``fastest_frequency`` after the
    continuation (5 minutes); here the same failure is injected into Duffing's stability at
    the points above Omega = 1.5, through the command line."""
    import hbcont.stability.multipliers as mm

    real_batch, real_point = mm.floquet_exponents_batch, mm.floquet_multipliers

    def poisoned(psys):
        return float(np.real(psys.period)) < 2 * np.pi / 1.5

    def batch(systems, *a, **k):
        if any(poisoned(ps) for ps in systems):
            raise np.linalg.LinAlgError("Array must not contain infs or NaNs")
        return real_batch(systems, *a, **k)

    def point(psys, *a, **k):
        if poisoned(psys):
            raise np.linalg.LinAlgError("Array must not contain infs or NaNs")
        return real_point(psys, *a, **k)

    monkeypatch.setattr(mm, "floquet_exponents_batch", batch)
    monkeypatch.setattr(mm, "floquet_multipliers", point)
    cfg = tmp_path / "d.toml"
    cfg.write_text(DUFFING_TOML)
    out = tmp_path / "o.h5"
    rc, so, err = cli("trace", cfg, "-o", out)
    assert "Traceback" not in err and rc == 1 and len(err.strip().splitlines()) == 1, (rc, err[-800:])
    assert "stability could not be computed" in err and str(out) in err
    b = hbcont.load(out)
    assert b.omega.max() > 2.9 and b.omega.min() < 0.6, "the branch was not kept whole"
    unknown = b.arrays["stability_unknown"]
    assert unknown.any() and not unknown.all()
    assert np.all(b.omega[unknown] > 1.49) and not b.arrays["stable"][unknown].any()
    assert "stability could not be computed" in b.attrs.get("failure", ""), b.attrs.get("failure")
