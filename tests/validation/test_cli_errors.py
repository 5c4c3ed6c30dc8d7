"""Bad input through the real command line: exit 2, one line on stderr naming the key, no traceback.

Contract (design.md sections 4.1, 4.2): an unknown key, a missing required key,
a wrong type or a non-physical value is rejected before any computation with
one line that names the key; exit status 2 on bad input, no traceback.

Each case runs ``python -m hbcont.cli sweep CONFIG -o OUT --direction up`` as a
subprocess.  The subprocesses of this module are started together (a thread
pool) so the module stays fast.
"""
from __future__ import annotations

import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import pytest

from conftest import BAD_CONFIGS, PAPER_CONFIG, config_with, dump_toml  # (tests/ is on sys.path)

PAPER_TOML = dump_toml(PAPER_CONFIG)

#: the bad configs (conftest.BAD_CONFIGS) run through the command line; all of them also go
#: through the Python API in tests/unit/test_config.py (in-process, so cheaper)
CLI_CASES = ["unknown-key", "unknown-section", "missing-required-key", "wrong-type-list", "string-for-number",
             "negative-mass", "p-zero", "p-above-10", "position-above-1", "omega-min-above-max",
             "both-wavelength-keys", "elastic-modes-non-integer", "bool-for-number", "toml-syntax-error",
             "bad-model-name", "model-name-not-a-string", "not-utf8 (an HDF5 file given as config)"]

GOOD = ["sweep", "{cfg}", "-o", "{out}", "--direction", "up"]
#: name -> (argv with {cfg}/{out} placeholders for the paper config, text the stderr line must contain)
BAD_ARGS = {
    "missing-o": (["sweep", "{cfg}", "--direction", "up"], "-o"),
    "bad-direction": (["sweep", "{cfg}", "-o", "{out}", "--direction", "sideways"], "--direction"),
    "negative-step": (GOOD + ["--step", "-0.01"], "--step"),
    "omega-min-above-config-max": (GOOD + ["--omega-min", "5"], "omega_min"),
    "unknown-command": (["swep", "{cfg}", "-o", "{out}"], "swep"),
    "no-command": ([], "command"),
}


def _run(argv, cwd):
    cmd = [sys.executable, "-m", "hbcont.cli", *argv]
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, timeout=120)
    return r.returncode, r.stdout, r.stderr


@pytest.fixture(scope="module")
def cli_runs(tmp_path_factory):
    """Run every case of this module once, in parallel; name -> (rc, stdout, stderr, out path)."""
    root = tmp_path_factory.mktemp("cli")
    good_cfg = root / "paper.toml"
    good_cfg.write_text(PAPER_TOML, encoding="utf-8")
    jobs = {}
    for name in CLI_CASES:
        cfg = BAD_CONFIGS[name][0]
        d = root / f"cfg-{len(jobs)}"
        d.mkdir()
        path = d / "config.toml"
        if isinstance(cfg, bytes):
            path.write_bytes(cfg)
        elif isinstance(cfg, str):
            path.write_text(cfg, encoding="utf-8")
        elif cfg is not None:
            path.write_text(dump_toml(cfg), encoding="utf-8")
        out = d / "out.h5"
        jobs[("config", name)] = (["sweep", str(path), "-o", str(out), "--direction", "up"], d, out)
    for name, (argv, _) in BAD_ARGS.items():
        d = root / f"arg-{len(jobs)}"
        d.mkdir()
        out = d / "out.h5"
        jobs[("args", name)] = ([a.format(cfg=good_cfg, out=out) for a in argv], d, out)
    # a positive control: a valid run must succeed (so the failures above are meaningful)
    d = root / "good"
    d.mkdir()
    jobs[("good", "paper")] = (["sweep", str(good_cfg), "-o", str(d / "out.h5"), "--direction", "up",
                                "--step", "0.25"], d, d / "out.h5")
    # `hbcont info` on a good file and on a text file
    import hbcont

    d = root / "info"
    d.mkdir()
    hbcont.save(hbcont.sweep(PAPER_CONFIG, "up", step=0.25), d / "good.h5")
    (d / "notes.txt").write_text("not an hbcont file\n", encoding="utf-8")
    jobs[("info", "json")] = (["info", str(d / "good.h5"), "--json"], d, d / "good.h5")
    jobs[("args", "info-on-a-text-file")] = (["info", str(d / "notes.txt")], d, d / "nothing")
    # an output path that is an existing directory
    d = root / "outdir"
    (d / "result.h5").mkdir(parents=True)
    jobs[("args", "output-is-a-directory")] = (["sweep", str(good_cfg), "-o", str(d / "result.h5"),
                                                "--direction", "up", "--step", "0.5"], d, d / "nothing")
    with ThreadPoolExecutor(max_workers=4) as ex:
        futures = {key: ex.submit(_run, argv, cwd) for key, (argv, cwd, _) in jobs.items()}
        return {key: (*f.result(), jobs[key][2]) for key, f in futures.items()}


def _assert_input_error(result, must_contain):
    rc, out, err, outpath = result
    assert "Traceback" not in err and "Traceback" not in out, f"traceback printed:\n{err[-1500:]}"
    lines = err.splitlines()
    assert rc == 2, f"exit status {rc} (expected 2); stderr: {err[-600:]!r}"
    assert len(lines) == 1, f"expected exactly one line on stderr, got {len(lines)}: {err[-600:]!r}"
    assert must_contain in lines[0], f"stderr line does not name {must_contain!r}: {lines[0]!r}"
    assert not outpath.exists(), "an output file was written for bad input"


def test_python_m_hbcont_cli_works(cli_runs):
    rc, out, err, outpath = cli_runs[("good", "paper")]
    assert rc == 0, err
    assert err == ""
    assert outpath.is_file()
    assert len(out.splitlines()) == 1 and "points" in out


@pytest.mark.parametrize("name", CLI_CASES)
def test_bad_config_exits_2_with_one_line(cli_runs, name):
    _assert_input_error(cli_runs[("config", name)], BAD_CONFIGS[name][1])


EXTRA_BAD_ARGS = {"output-is-a-directory": "result.h5", "info-on-a-text-file": "notes.txt"}


@pytest.mark.parametrize("name", list(BAD_ARGS) + list(EXTRA_BAD_ARGS))
def test_bad_arguments_exit_2_with_one_line(cli_runs, name):
    must = BAD_ARGS[name][1] if name in BAD_ARGS else EXTRA_BAD_ARGS[name]
    _assert_input_error(cli_runs[("args", name)], must)


def test_info_json(cli_runs):
    import json

    rc, out, err, _ = cli_runs[("info", "json")]
    assert rc == 0 and err == ""
    data = json.loads(out)
    assert [b["name"] for b in data["branches"]] == ["sweep-up"]
    assert data["branches"][0]["points"] == 13
    assert data["schema_version"] >= 1


def test_console_script_matches_module(tmp_path):
    """The installed ``hbcont`` console script gives the same exit status for bad input."""
    import shutil

    exe = shutil.which("hbcont")
    if exe is None:
        pytest.skip("the hbcont console script is not on PATH")
    cfg = tmp_path / "c.toml"
    cfg.write_text(dump_toml(config_with(**{"isolator.p": 0.0})), encoding="utf-8")
    r = subprocess.run([exe, "sweep", str(cfg), "-o", str(tmp_path / "o.h5"), "--direction", "up"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and len(r.stderr.splitlines()) == 1 and "isolator.p" in r.stderr
