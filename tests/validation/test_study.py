"""Parameter studies (`hbcont study`): grid expansion, parallel = serial = single traces, failures kept,
HDF5 /cases layout, bad study files, interruption and resume."""
from __future__ import annotations

import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import h5py
import numpy as np
import pytest

import hbcont
from hbcont.errors import InputError
from hbcont.parametric import parse_study

REPO = Path(__file__).resolve().parents[2]
PAPER = REPO / "studies" / "paper" / "paper.toml"

DUFFING_STUDY = """
model = "duffing"
[duffing]
damping = 0.04
cubic = 1.0
force = 0.3
[analysis]
harmonics = 1
omega_min = 0.5
omega_max = 3.0
[study]
[study.grid]
"duffing.force" = [0.1, 0.3]
"analysis.harmonics" = [1, 3]
[study.cases.soft]
"duffing.cubic" = -0.05
"duffing.force" = 0.05
"""


@pytest.fixture
def duffing_study(tmp_path):
    p = tmp_path / "study.toml"
    p.write_text(DUFFING_STUDY)
    return p


def test_grid_and_named_cases_expand_in_order_with_readable_names(duffing_study):
    spec = parse_study(duffing_study)
    assert list(spec.cases) == ["force=0.1,harmonics=1", "force=0.1,harmonics=3", "force=0.3,harmonics=1",
                                "force=0.3,harmonics=3", "soft"]
    assert spec.overrides["force=0.3,harmonics=3"] == {"duffing.force": 0.3, "analysis.harmonics": 3}
    cfg = spec.cases["soft"]
    assert cfg.sections["duffing"]["cubic"] == -0.05 and cfg.sections["duffing"]["force"] == 0.05
    assert cfg.sections["duffing"]["damping"] == 0.04  # the rest comes from the base


@pytest.mark.parametrize("runner", ["processes", "serial", "threads"])
def test_every_case_equals_its_own_trace(duffing_study, runner):
    """A process pool, one process, or an external executor (as a Dask client would give): same branches."""
    kw = {"processes": {"workers": 2}, "serial": {"workers": 1}}.get(runner, {})
    if runner == "threads":
        with ThreadPoolExecutor(2) as ex:
            res = hbcont.study(duffing_study, executor=ex)
    else:
        res = hbcont.study(duffing_study, **kw)
    spec = parse_study(duffing_study)
    assert list(res.cases) == list(spec.cases) and not res.missing and not res.interrupted
    for name, case in res.cases.items():
        ref = hbcont.trace(spec.cases[name])
        b = case.branches[0]
        assert case.status == ("done" if ref.success else "failed")
        np.testing.assert_array_equal(b.omega, ref.omega)
        np.testing.assert_array_equal(b.folds.omega, ref.folds.omega)
        np.testing.assert_array_equal(b.stable, ref.stable)


def test_a_failing_case_is_kept_with_its_message_and_partial_branch(tmp_path):
    """An undamped resonance makes one case fail; the others are done."""
    p = tmp_path / "study.toml"
    p.write_text(DUFFING_STUDY.split("[study]")[0] + '[study]\ntask = "sweep-up"\nstability = false\n'
                 '[study.grid]\n"duffing.damping" = [0.0, 0.04]\n"duffing.cubic" = [0.0]\n')
    res = hbcont.study(p, workers=1)
    assert res.done == ["damping=0.04,cubic=0"]
    assert res.failed == ["damping=0,cubic=0"]
    bad = res.cases["damping=0,cubic=0"]
    assert "Omega" in bad.error and len(bad.branches) == 1 and 0 < len(bad.branches[0]) < 2500
    assert max(bad.branches[0].omega) < 1.0 + 1e-9  # kept up to the resonance at Omega = 1


def test_study_file_layout_round_trip_and_stored_config_reproduces_the_case(duffing_study, tmp_path):
    res = hbcont.study(duffing_study, workers=1)
    out = hbcont.save_study(res, tmp_path / "s.h5")
    with h5py.File(out, "r") as f:
        assert list(f["cases"]) == list(res.cases)
        g = f["cases"]["force=0.3,harmonics=3"]
        assert g.attrs["status"] == "done" and g.attrs["error"] == ""
        assert "force = 0.3" in g.attrs["config"] and "harmonics = 3" in g.attrs["config"]
        assert set(g["branches"]["continuation"]) >= {"omega", "coefficients", "amplitude", "stable"}
        assert "branches" in f and f.attrs["schema_version"] == 1
    back = hbcont.load_study(out)
    for name, case in res.cases.items():
        other = back.cases[name]
        assert (other.status, other.error, other.overrides) == (case.status, case.error, case.overrides)
        np.testing.assert_array_equal(other.branches[0].coefficients, case.branches[0].coefficients)
    again = hbcont.trace(hbcont.config.config_from_text(back.cases["force=0.3,harmonics=3"].config_text))
    np.testing.assert_allclose(again.folds.omega, res.cases["force=0.3,harmonics=3"].branches[0].folds.omega,
                               rtol=0, atol=1e-12)


@pytest.mark.parametrize("body, field", [
    ("", "study"),                                                        # no [study] table
    ('[study]\nmode = "trace"\n', "study.mode"),                          # unknown key
    ('[study]\ntask = "shoot"\n', "study.task"),
    ('[study]\nstability = "yes"\n', "study.stability"),
    ('[study]\n[study.grid]\n"duffing.force" = []\n', "study.grid.duffing.force"),
    ('[study]\n[study.grid]\n"duffing.speed" = [1.0]\n', "param"),          # not a config key
    ('[study]\n[study.grid]\n"duffing.mass" = [1.0, -2.0]\n', "duffing.mass"),  # out of range in one case
    ('[study]\nbase = "nowhere.toml"\n', "config"),
])
def test_bad_study_files_are_rejected_before_any_computation(tmp_path, body, field):
    p = tmp_path / "bad.toml"
    p.write_text(DUFFING_STUDY.split("[study]")[0] + body)
    with pytest.raises(InputError) as exc:
        parse_study(p)
    assert field in str(exc.value)
    r = subprocess.run([sys.executable, "-m", "hbcont.cli", "study", str(p), "-o", str(tmp_path / "o.h5")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "o.h5").exists()


def test_a_base_config_file_with_inline_refinements(tmp_path):
    p = tmp_path / "ship_study.toml"
    p.write_text(f'[study]\nbase = "{PAPER}"\n[study.grid]\n"isolator.q" = [0.5, 2.0]\n'
                 f'[analysis]\nharmonics = 3\n')
    spec = parse_study(p)
    assert list(spec.cases) == ["q=0.5", "q=2"]
    for cfg in spec.cases.values():
        assert cfg.sections["analysis"]["harmonics"] == 3 and cfg.sections["ship"]["length"] == 143.0


def test_cli_study_interrupted_saves_done_cases_and_resume_finishes(tmp_path):
    """SIGINT during a serial study of six ship cases: exit 130 with the finished cases saved; --resume
    runs only the rest; an existing file is never overwritten without --resume."""
    p = tmp_path / "ship_study.toml"
    p.write_text(f'[study]\nbase = "{PAPER}"\nstability = false\n'
                 f'[study.grid]\n"isolator.damping" = [1500.0, 2000.0, 2500.0, 3000.0, 3500.0, 4000.0]\n')
    out = tmp_path / "ship.h5"
    cmd = [sys.executable, "-m", "hbcont.cli", "study", str(p), "-o", str(out), "--workers", "1"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline and not out.exists():
        time.sleep(0.05)
    assert out.exists(), "no case was saved"
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    first = hbcont.load_study(out)
    if proc.returncode == 0:  # the machine was fast enough to finish: nothing to resume
        assert len(first.cases) == 6
        return
    assert proc.returncode == 130, err
    assert "--resume" in err and "Traceback" not in err
    assert 1 <= len(first.cases) < 6 and all(c.status == "done" for c in first.cases.values())
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 2 and "--resume" in r.stderr          # no silent overwrite
    r = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    final = hbcont.load_study(out)
    assert len(final.cases) == 6 and final.failed == []
    for name, case in first.cases.items():                       # kept, not recomputed
        assert final.cases[name].seconds == case.seconds
        np.testing.assert_array_equal(final.cases[name].branches[0].omega, case.branches[0].omega)


def test_cli_study_exit_1_lists_the_failed_cases(tmp_path):
    p = tmp_path / "study.toml"
    p.write_text(DUFFING_STUDY.split("[study]")[0] + '[study]\ntask = "sweep-up"\nstability = false\n'
                 '[study.grid]\n"duffing.damping" = [0.0, 0.04]\n"duffing.cubic" = [0.0]\n')
    out = tmp_path / "s.h5"
    r = subprocess.run([sys.executable, "-m", "hbcont.cli", "study", str(p), "-o", str(out)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 1 and "Traceback" not in r.stderr
    assert "damping=0,cubic=0: failed" in r.stdout and "1 of 2 cases failed" in r.stderr
    info = subprocess.run([sys.executable, "-m", "hbcont.cli", "info", str(out)], capture_output=True, text=True)
    assert info.returncode == 0 and "case damping=0.04,cubic=0: done" in info.stdout


def test_plot_of_a_study_file_overlays_its_cases(duffing_study, tmp_path):
    out = hbcont.save_study(hbcont.study(duffing_study, workers=1), tmp_path / "s.h5")
    fig = tmp_path / "s.png"
    r = subprocess.run([sys.executable, "-m", "hbcont.cli", "plot", str(out), "-o", str(fig),
                        "--branch", "soft continuation", "--branch", "force=0.3,harmonics=1 continuation"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert fig.stat().st_size > 10_000
    r = subprocess.run([sys.executable, "-m", "hbcont.cli", "plot", str(out), "-o", str(fig), "--branch", "nope"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "soft continuation" in r.stderr
