"""Issue 18, class 2: signals end every command.

Real subprocesses, short timeouts.  Re-runs the issue's attacks:

* ``study`` with a long case: SIGTERM to the CLI, and Ctrl-C (SIGINT to the whole process
  group), end the run within seconds with exit 130 and no worker left behind; after SIGKILL
  of the CLI its workers die too (no orphans);
* ``ramp``, ``timesim`` (a slow forcing), ``folds`` and ``compare`` stop within seconds of
  the first SIGINT or SIGTERM and exit 130 (``timesim --omega 5e-324`` is refused at once:
  tests/validation/test_reliability_inputs.py).
"""
from __future__ import annotations

import os
import signal
import sys
import time

import pytest

import hbcont
from _attack import DUFFING_TOML, spawn

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")

#: seconds a command may take to stop after a signal (a scheduler's grace period is typically 10 s)
STOP_WITHIN = 10.0
#: a Duffing config whose continuation takes minutes (many harmonics, tiny steps)
SLOW = DUFFING_TOML.replace("harmonics = 1", "harmonics = 25\nds_max = 1e-4\nmax_steps = 1000000")


def _handling_sigterm(pid) -> bool:
    try:
        with open(f"/proc/{pid}/status") as f:
            caught = next(int(ln.split()[1], 16) for ln in f if ln.startswith("SigCgt:"))
    except (FileNotFoundError, StopIteration):
        return False
    return bool(caught & (1 << (signal.SIGTERM - 1)))


def _wait_computing(proc, timeout=60.0):
    """Until the CLI installed its stop handler (it then computes), plus a moment."""
    t0 = time.monotonic()
    while not _handling_sigterm(proc.pid):
        if proc.poll() is not None:
            pytest.fail(f"the run ended (exit {proc.returncode}) early: {proc.communicate()[1][-800:]!r}")
        if time.monotonic() - t0 > timeout:
            proc.kill()
            pytest.fail("no signal handler installed within 60 s")
        time.sleep(0.01)
    time.sleep(1.0)


def _children(pid) -> set:
    out = set()
    try:
        for task in os.listdir(f"/proc/{pid}/task"):
            with open(f"/proc/{pid}/task/{task}/children") as f:
                out.update(int(c) for c in f.read().split())
    except FileNotFoundError:
        pass
    return out


def _alive(pid) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rpartition(")")[2].split()[0] not in ("Z", "X")
    except FileNotFoundError:
        return False


def _stops(proc, sig, group=False):
    """Send ``sig`` (to the process group with ``group``); (rc, stderr, seconds) or a failure after STOP_WITHIN."""
    t0 = time.monotonic()
    (os.killpg if group else os.kill)(proc.pid, sig)
    try:
        _, err = proc.communicate(timeout=STOP_WITHIN)
    except Exception:  # noqa: BLE001 - TimeoutExpired: the attack succeeded
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        pytest.fail(f"still running {STOP_WITHIN:.0f} s after {signal.Signals(sig).name}")
    return proc.returncode, err, time.monotonic() - t0


def _no_survivors(pids, timeout=5.0):
    t0 = time.monotonic()
    while any(_alive(p) for p in pids):
        if time.monotonic() - t0 > timeout:
            for p in pids:
                if _alive(p):
                    os.kill(p, signal.SIGKILL)
            pytest.fail(f"worker processes {sorted(p for p in pids if _alive(p))} outlived the study")
        time.sleep(0.05)


@pytest.fixture
def slow_study(tmp_path):
    s = tmp_path / "s.toml"
    s.write_text(SLOW + '[study]\nstability = false\n[study.grid]\n"duffing.force" = [0.3, 0.31]\n')
    return s


def _start_study(slow_study, tmp_path):
    proc = spawn(["study", slow_study, "-o", tmp_path / "s.h5", "--workers", "2"], tmp_path)
    _wait_computing(proc)
    t0 = time.monotonic()
    while len(_children(proc.pid)) < 2 and time.monotonic() - t0 < 30:
        time.sleep(0.05)
    workers = _children(proc.pid)
    assert workers, "no worker processes started"
    return proc, workers


@pytest.mark.parametrize("how", ["SIGTERM", "Ctrl-C"])
def test_study_stops_and_leaves_no_workers(slow_study, tmp_path, how):
    proc, workers = _start_study(slow_study, tmp_path)
    rc, err, _ = _stops(proc, signal.SIGTERM if how == "SIGTERM" else signal.SIGINT, group=how == "Ctrl-C")
    assert rc == 130 and "Traceback" not in err, (rc, err[-800:])
    _no_survivors(workers)


def test_workers_die_with_a_killed_study(slow_study, tmp_path):
    proc, workers = _start_study(slow_study, tmp_path)
    proc.kill()
    proc.communicate()
    _no_survivors(workers)


@pytest.mark.parametrize("command,sig", [
    (["ramp", "{cfg}", "--direction", "up", "--rate", "1e-5", "-o", "{out}"], signal.SIGINT),
    (["ramp", "{cfg}", "--direction", "down", "--rate", "1e-5", "-o", "{out}"], signal.SIGTERM),
    (["timesim", "{cfg}", "--omega", "1e-5", "-o", "{out}"], signal.SIGINT),
    (["folds", "{slow}", "--param", "duffing.force", "--range", "0.1", "0.5", "-o", "{out}"], signal.SIGINT),
    (["compare", "{slow}", "-o", "{out}", "--step", "1e-5"], signal.SIGTERM),
], ids=["ramp-SIGINT", "ramp-SIGTERM", "timesim-SIGINT", "folds-SIGINT", "compare-SIGTERM"])
def test_commands_stop_within_seconds_of_the_first_signal(tmp_path, command, sig):
    (tmp_path / "d.toml").write_text(DUFFING_TOML)
    (tmp_path / "slow.toml").write_text(SLOW)
    out = tmp_path / "o.h5"
    argv = [a.format(cfg=tmp_path / "d.toml", slow=tmp_path / "slow.toml", out=out) for a in command]
    proc = spawn(argv, tmp_path)
    _wait_computing(proc)
    rc, err, seconds = _stops(proc, sig)
    assert rc == 130 and "Traceback" not in err, (rc, err[-800:])
    if "saved to" in err:       # what was computed is saved (a fold curve may have nothing yet)
        assert hbcont.load_all(out)
    else:
        assert "nothing was saved" in err and not out.exists(), err
