"""The commands of issue 14 through the real command line: landings, switch, trace --period N.

Bad input exits 2 with one line naming the key (design.md 4.2); a landing run on the Duffing
oscillator writes its table and ``hbcont info`` prints where each jump lands.
"""
from __future__ import annotations

import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

import hbcont

REPO = Path(__file__).resolve().parents[2]
DUFFING = REPO / "studies" / "examples" / "duffing.toml"


def _run(argv, cwd):
    r = subprocess.run([sys.executable, "-m", "hbcont.cli", *argv], capture_output=True, text=True, cwd=cwd,
                       timeout=300)
    return r.returncode, r.stdout, r.stderr


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("orbits")
    config = root / "duffing.toml"                      # the example, damped more: faster landings
    config.write_text(DUFFING.read_text(encoding="utf-8").replace("damping = 0.04", "damping = 0.1"),
                      encoding="utf-8")
    traced = root / "traced.h5"
    hbcont.save(hbcont.trace(config, harmonics=1), traced)
    d = str(config)
    jobs = {
        "period-zero": (["trace", d, "--period", "0", "-o", str(root / "a.h5")], "--period"),
        "period-too-large": (["trace", d, "--period", "13", "-o", str(root / "b.h5")], "period"),
        "harmonics-below-period": (["trace", d, "--period", "3", "--harmonics", "2", "-o", str(root / "c.h5")],
                                   "harmonics"),
        "scan-without-period": (["trace", d, "--scan", "3", "-o", str(root / "d.h5")], "--scan"),
        "switch-not-a-branch-point": (["switch", str(traced), "--at", "5", "-o", str(root / "e.h5")], "at"),
        "switch-at-not-an-integer": (["switch", str(traced), "--at", "1.5", "-o", str(root / "f.h5")], "--at"),
        "landings-without-output": (["landings", d], "-o"),
        # H = 3: at H = 1 the upper fold lies further than LandingOptions.offset from the true one, and
        # the run past it stays on the (true) upper orbit, which the H = 1 balance does not have there
        "landings": (["landings", d, "--harmonics", "3", "-o", str(root / "landed.h5")], None),
        "compare": (["compare", d, "--harmonics", "3", "--step", "0.05", "--landings", "-o", str(root / "compared.h5"),
                     "--figure", str(root / "compared.png")], None),
    }
    with ThreadPoolExecutor(max_workers=4) as ex:
        futures = {k: ex.submit(_run, argv, root) for k, (argv, _) in jobs.items()}
        results = {k: f.result() for k, f in futures.items()}
    info = _run(["info", str(root / "landed.h5")], root)
    return results, {k: must for k, (_, must) in jobs.items()}, info, root


@pytest.mark.parametrize("name", ["period-zero", "period-too-large", "harmonics-below-period", "scan-without-period",
                                  "switch-not-a-branch-point", "switch-at-not-an-integer", "landings-without-output"])
def test_bad_input_exits_2_with_one_line(runs, name):
    results, must, _, root = runs
    rc, out, err = results[name]
    assert "Traceback" not in err
    assert rc == 2, err
    lines = err.splitlines()
    assert len(lines) == 1 and must[name] in lines[0], err
    assert sorted(p.name for p in root.glob("*.h5")) == ["compared.h5", "landed.h5", "traced.h5"]  # nothing else


def test_landings_command_writes_the_table_and_info_prints_it(runs):
    results, _, info, root = runs
    rc, out, err = results["landings"]
    assert rc == 0, err
    assert out.count("lands on a period-1 orbit of continuation") == 2
    landed = hbcont.load(root / "landed.h5", "continuation")
    assert list(landed.landings.kind) == ["period-1", "period-1"]
    rc, text, err = info
    assert rc == 0 and text.count("(fold) lands on a period-1 orbit") == 2


def test_compare_with_landings_stores_them_and_draws_them(runs):
    results, _, _, root = runs
    rc, out, err = results["compare"]
    assert rc == 0, err
    assert out.count("lands on a period-1 orbit of continuation") == 2
    cont = hbcont.load(root / "compared.h5", "continuation")
    assert len(cont.landings) == 2 and (root / "compared.png").stat().st_size > 0
