"""Parameter studies on a real Dask cluster: a LocalCluster of 2 worker processes (issue 17, item 1).

* every case run on the cluster equals the same case run by the process pool and by its own
  ``hbcont.trace``, array for array (the same code on the same numbers: bit for bit);
* ``hbcont study --scheduler ADDRESS`` (an existing cluster) and ``--scheduler local:N`` write the
  same study file;
* a worker killed with SIGKILL in the middle of a case: Dask's scheduler runs that case again on a
  live worker (the nanny restarts the dead one), so the case is **retried**, not failed; every case
  ends done and equal to its own trace, and the file is a readable study file.

The extra is installed by the README's test command (``pip install -e ".[test,dask]"``); without
it these tests fail, they do not skip.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import hbcont
from hbcont.parametric import parse_study

try:
    from dask.distributed import Client, LocalCluster
except ImportError:  # pragma: no cover - the README installs the extra
    Client = LocalCluster = None

REPO = Path(__file__).resolve().parents[2]
PAPER = REPO / "studies" / "paper" / "paper.toml"
#: bounds on the waits of this module (s); a cluster on a loaded 2-core machine starts in about 10 s
CLUSTER_START = 120
CASE_WAIT = 300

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

#: three rigid-ship cases of a few seconds each: long enough to kill a worker in the middle of one
SLOW_STUDY = f"""
[study]
base = "{PAPER.as_posix()}"
stability = false
[study.grid]
"isolator.damping" = [2000.0, 2500.0, 3000.0]
[ship]
elastic_modes = 0
[analysis]
harmonics = 5          # a few seconds per case: long enough to be killed in the middle of one
"""


def test_dask_is_installed():
    assert LocalCluster is not None, 'dask.distributed is missing: install the test extras, pip install -e ".[test,dask]"'


@pytest.fixture(scope="module")
def cluster():
    if LocalCluster is None:
        pytest.fail('dask.distributed is missing: pip install -e ".[test,dask]"')
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None, silence_logs=40) as c:
        with Client(c, timeout=CLUSTER_START) as client:
            client.wait_for_workers(2, timeout=CLUSTER_START)
            yield c, client


@pytest.fixture(scope="module")
def duffing_study(tmp_path_factory):
    p = tmp_path_factory.mktemp("dask") / "study.toml"
    p.write_text(DUFFING_STUDY)
    return p


@pytest.fixture(scope="module")
def on_cluster(cluster, duffing_study):
    """The Duffing study run once on the cluster through the Python API."""
    return hbcont.study(duffing_study, client=cluster[1])


def _same_branch(a, b):
    np.testing.assert_array_equal(a.omega, b.omega)
    np.testing.assert_array_equal(a.coefficients, b.coefficients)
    np.testing.assert_array_equal(a.amplitude, b.amplitude)
    np.testing.assert_array_equal(a.folds.omega, b.folds.omega)
    if a.stable is None:
        assert b.stable is None
    else:
        np.testing.assert_array_equal(a.stable, b.stable)
    assert a.termination == b.termination


def test_cluster_equals_process_pool_and_own_trace(cluster, duffing_study, on_cluster):
    _, client = cluster
    assert len(client.scheduler_info()["workers"]) == 2
    in_pool = hbcont.study(duffing_study, workers=2)
    spec = parse_study(duffing_study)
    assert list(on_cluster.cases) == list(in_pool.cases) == list(spec.cases)
    assert not on_cluster.missing and not on_cluster.failed
    for name, case in on_cluster.cases.items():
        assert case.status == in_pool.cases[name].status == "done"
        _same_branch(case.branches[0], in_pool.cases[name].branches[0])
        _same_branch(case.branches[0], hbcont.trace(spec.cases[name]))


def test_client_and_executor_are_exclusive(cluster, duffing_study):
    _, client = cluster
    from concurrent.futures import ThreadPoolExecutor
    with ThreadPoolExecutor(1) as ex, pytest.raises(hbcont.InputError, match="executor or client"):
        hbcont.study(duffing_study, client=client, executor=ex)


def _cli(args, cwd, **kw):
    env = dict(os.environ, PYTHONPATH=str(REPO / "src"))
    return subprocess.run([sys.executable, "-m", "hbcont.cli", *map(str, args)], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=CASE_WAIT, **kw)


def test_cli_scheduler_address_writes_the_study_file(cluster, duffing_study, on_cluster, tmp_path):
    c, _ = cluster
    out = tmp_path / "on-cluster.h5"
    r = _cli(["study", duffing_study, "-o", out, "--scheduler", c.scheduler_address], tmp_path)
    assert r.returncode == 0, r.stderr[-2000:]
    assert "5 of 5 cases done" in r.stdout
    assert r.stderr == ""      # not a terminal: no progress bars, and no Dask chatter
    res = hbcont.load_study(out)
    for name, case in on_cluster.cases.items():
        _same_branch(res.cases[name].branches[0], case.branches[0])


@pytest.mark.parametrize("argv, text", [(["--scheduler", "local:0"], "local:N"),
                                        (["--scheduler", "local:two"], "local:N"),
                                        (["--scheduler", "local:1", "--workers", "2"], "--workers")])
def test_cli_scheduler_errors_are_one_line(tmp_path, duffing_study, capsys, argv, text):
    from hbcont.cli import main
    rc = main(["study", str(duffing_study), "-o", str(tmp_path / "x.h5"), *argv])
    err = capsys.readouterr().err
    assert rc == 2 and len(err.splitlines()) == 1 and text in err, err
    assert not (tmp_path / "x.h5").exists()


def _worker_pids(c) -> dict:
    """Worker address -> pid of its process (the nanny's child)."""
    return {n.worker_address: n.process.pid for n in c.workers.values() if n.process is not None
            and n.process.pid is not None}


def _kill_a_worker_mid_case(c, client, stop: threading.Event, killed: dict):
    """Wait until a worker is busy with a case for a moment, then SIGKILL its process."""
    deadline = time.monotonic() + CASE_WAIT
    while time.monotonic() < deadline and not stop.is_set():
        busy = [w for w, keys in client.processing().items() if keys]
        if busy:
            time.sleep(0.3)                      # inside the case (each takes seconds)
            busy = [w for w, keys in client.processing().items() if keys]
            pids = _worker_pids(c)
            if busy and busy[0] in pids:
                killed.update(address=busy[0], pid=pids[busy[0]], keys=list(client.processing()[busy[0]]))
                os.kill(pids[busy[0]], signal.SIGKILL)
                return
        time.sleep(0.1)


def test_a_worker_killed_mid_case_is_retried_and_the_file_is_intact(cluster, tmp_path):
    c, client = cluster
    study_file = tmp_path / "slow.toml"
    study_file.write_text(SLOW_STUDY)
    out = tmp_path / "slow.h5"
    stop, killed = threading.Event(), {}
    killer = threading.Thread(target=_kill_a_worker_mid_case, args=(c, client, stop, killed), daemon=True)
    killer.start()
    try:
        r = _cli(["study", study_file, "-o", out, "--scheduler", c.scheduler_address], tmp_path)
    finally:
        stop.set()
        killer.join(timeout=10)
    assert killed, "no worker was busy with a case: the kill did not happen"
    assert r.returncode == 0, r.stderr[-2000:]
    assert "3 of 3 cases done, 0 failed" in r.stdout, r.stdout
    res = hbcont.load_study(out)                 # the file is a readable study file
    spec = parse_study(study_file)
    assert list(res.cases) == list(spec.cases) and res.done == list(spec.cases)
    for name, case in res.cases.items():         # the retried case too: equal to its own trace
        _same_branch(case.branches[0], hbcont.trace(spec.cases[name], stability=False))
    client.wait_for_workers(2, timeout=CLUSTER_START)   # the nanny restarted the killed worker
    assert killed["pid"] not in _worker_pids(c).values()
