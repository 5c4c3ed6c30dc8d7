"""The tutorial's script runs (CI runs it here on every run), and docs/tutorial.md quotes what it computes.

``studies/tutorial/run.py --out TMP`` writes the four figures and a summary into TMP; the point,
fold and jump counts must equal the committed ``studies/tutorial/summary.json`` (the one that wrote
the committed figures), and the console lines quoted in ``docs/tutorial.md`` must carry them.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "studies" / "tutorial" / "run.py"
COMMITTED = json.loads((REPO / "studies" / "tutorial" / "summary.json").read_text())
TUTORIAL = (REPO / "docs" / "tutorial.md").read_text()
#: bound on the run (about 30 s on an idle 2-core machine)
TIMEOUT = 900


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("tutorial")
    r = subprocess.run([sys.executable, str(SCRIPT), "--out", str(out)], capture_output=True, text=True,
                       timeout=TIMEOUT, env=dict(os.environ, PYTHONPATH=str(REPO / "src")), cwd=REPO)
    assert r.returncode == 0, r.stderr[-3000:]
    return out, json.loads((out / "summary.json").read_text())


def _counts(summary):
    keys = ("points", "folds", "jumps", "termination", "fold_omegas")
    ship = {k: {q: v[q] for q in keys} for k, v in summary["ship"]["compare"].items()}
    own = {k: {q: v[q] for q in keys} for k, v in summary["two_dof"]["compare"].items()}
    return {q: summary["ship"]["trace"][q] for q in keys}, ship, own, summary["ship"]["jumps"]


def test_the_tutorial_script_writes_its_figures(run):
    out, summary = run
    figures = summary["ship"]["figures"] + summary["two_dof"]["figures"]
    assert len(figures) == 4
    for name in figures:
        data = (out / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000, name
        assert (REPO / "docs" / "figures" / name).is_file(), f"{name} is not committed under docs/figures"
        assert f"figures/{name}" in TUTORIAL, f"docs/tutorial.md does not show {name}"


def test_the_numbers_are_those_of_the_committed_run(run):
    _, summary = run
    assert _counts(summary) == _counts(COMMITTED)


def test_the_tutorial_quotes_the_committed_numbers():
    t = COMMITTED["ship"]["trace"]
    assert f"continuation 'continuation': {t['points']} points, {t['folds']} folds, reached-end" in TUTORIAL
    c = COMMITTED["ship"]["compare"]["continuation"]
    assert f"compare: continuation {c['points']} points, {c['folds']} folds" in TUTORIAL
    for j in COMMITTED["ship"]["jumps"]:
        assert f"nearest fold {j['nearest_fold']:.8g} (inside the step)" in TUTORIAL
    o = COMMITTED["two_dof"]["compare"]["continuation"]
    assert f"compare: continuation {o['points']} points, {o['folds']} folds" in TUTORIAL
