"""Reliability: interruption, numerical failure and bad input never lose results or crash.

Contracts (design.md section 4.2, docs/errors.md): exit 0 success, 2 bad input (one line on
stderr, no traceback), 1 numerical failure (what failed and where the partial result was
saved), 130 interrupted by SIGINT/SIGTERM (the partial result is saved first, atomically).

Sections:

* signals on real subprocesses: SIGINT and SIGTERM during ``trace`` and ``sweep`` save the
  partial branch (termination ``user-stop``) and ``trace --resume`` completes it; SIGKILL
  mid-run and mid-save leaves the previous file intact;
* numerical failures: a step budget that runs out, NaN/inf in a residual or Jacobian,
  singular Jacobians, Newton failure at the first point, a solution that runs to infinity;
  through the generic continuation/sweep functions (tiny residuals written here), the
  Python API (Duffing configs) and the command line (exit 1, partial result saved);
* bad HDF5 files (schema version, missing datasets, wrong shapes, not HDF5, truncated) through
  ``hbcont.load``/``load_all`` and ``hbcont info``/``plot``/``trace --resume``;
* bad command-line and Python API arguments and option dataclasses not covered by
  ``tests/validation/test_cli_errors.py`` and ``tests/unit/test_config.py``.

Most command-line cases call ``hbcont.cli.main`` in-process (an exception escaping it is
what prints a traceback in a real run); a few are repeated as real subprocesses, and every
signal test runs a real subprocess.
"""
from __future__ import annotations

import re
import shutil
import signal
import subprocess
import sys
import textwrap
import time
import traceback
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import h5py
import numpy as np
import pytest

import hbcont
from hbcont.continuation.palc import continue_branch
from hbcont.continuation.sweep import natural_sweep
from hbcont.errors import ConvergenceError, FileFormatError, InputError, Termination
from hbcont.options import ContinuationOptions, NewtonOptions, StabilityOptions, SweepOptions

REPO = Path(__file__).resolve().parents[2]
PAPER_TOML = REPO / "studies" / "paper" / "paper.toml"

#: the forced Duffing oscillator of design.md section 4.2b (a fold pair, cheap to trace)
DUFFING = {"model": "duffing", "duffing": {"mass": 1.0, "damping": 0.04, "stiffness": 1.0, "cubic": 1.0, "force": 0.3},
           "analysis": {"harmonics": 1, "omega_min": 0.5, "omega_max": 3.0}}

#: terminations of a run that did not reach the end (documented in docs/errors.md)
FAILURES = {t.value for t in Termination if not t.success}


def duffing(**changes):
    """A copy of :data:`DUFFING` with ``section.key`` changes."""
    cfg = {k: (dict(v) if isinstance(v, dict) else v) for k, v in DUFFING.items()}
    for dotted, value in changes.items():
        section, key = dotted.split(".")
        cfg[section][key] = value
    return cfg


def toml_text(cfg: dict) -> str:
    lines = [f'model = "{cfg["model"]}"'] if "model" in cfg else []
    for section, table in cfg.items():
        if isinstance(table, dict):
            lines.append(f"[{section}]")
            lines.extend(f"{k} = {v!r}" for k, v in table.items())
    return "\n".join(lines) + "\n"


# ====================================================================== helpers


@pytest.fixture
def cli(capsys):
    """``cli(*argv) -> (rc, stdout, stderr)`` through ``hbcont.cli.main`` in this process.

    An exception escaping ``main`` is a traceback on stderr in a real run: the test fails
    with the exception and where it was raised.  The SIGINT/SIGTERM handlers that ``main``
    installs are restored afterwards.
    """
    from hbcont.cli import main

    saved = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}

    def run(*argv):
        argv = [str(a) for a in argv]
        capsys.readouterr()
        try:
            rc = main(argv)
        except BaseException as exc:  # noqa: BLE001 - that is the point
            where = traceback.extract_tb(exc.__traceback__)[-1]
            pytest.fail(f"`hbcont {' '.join(argv)}` raised {type(exc).__name__}: {exc} "
                        f"(at {where.filename}:{where.lineno}); a real run prints a traceback", pytrace=False)
        finally:
            for s, h in saved.items():
                signal.signal(s, h)
        out, err = capsys.readouterr()
        return rc, out, err

    return run


def assert_input_error(result, must_contain, *, not_written=None):
    """Exit 2, exactly one stderr line that names ``must_contain``, no traceback, no output file."""
    rc, out, err = result[:3]
    assert "Traceback" not in err + out, f"traceback printed:\n{err[-2000:]}"
    assert rc == 2, f"exit status {rc} (expected 2); stderr: {err[-800:]!r}"
    lines = err.splitlines()
    assert len(lines) == 1, f"expected one line on stderr, got {len(lines)}: {err[-800:]!r}"
    assert must_contain in lines[0], f"stderr line does not name {must_contain!r}: {lines[0]!r}"
    if not_written is not None:
        assert not Path(not_written).exists(), f"{not_written} was written for bad input"


def assert_one_line_error(exc_info, cls, must_contain):
    exc = exc_info.value
    assert isinstance(exc, cls), f"{type(exc).__name__}: {exc}"
    msg = str(exc)
    assert "\n" not in msg, f"message is not one line: {msg!r}"
    assert must_contain in msg, f"message does not name {must_contain!r}: {msg!r}"


def run_subprocess(argv, cwd, timeout=180):
    r = subprocess.run([sys.executable, "-m", "hbcont.cli", *map(str, argv)], capture_output=True, text=True,
                       cwd=cwd, timeout=timeout)
    return r.returncode, r.stdout, r.stderr


def start(argv, cwd):
    return subprocess.Popen([sys.executable, "-m", "hbcont.cli", *map(str, argv)], cwd=cwd, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def _caught_signals(pid) -> int:
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("SigCgt:"):
                    return int(line.split()[1], 16)
    except FileNotFoundError:
        pass
    return 0


def wait_until_handling_signals(proc, timeout=60.0):
    """Block until the CLI has installed its SIGTERM handler (it then computes).

    Python catches SIGINT from start-up (KeyboardInterrupt); SIGTERM is caught only once
    ``hbcont.cli.main`` installed its stop handler, just before the command runs.  Read from
    /proc/PID/status (Linux); elsewhere fall back to a fixed wait.
    """
    if not Path("/proc/self/status").exists():  # pragma: no cover - non-Linux
        time.sleep(3.0)
        return
    bit = 1 << (signal.SIGTERM - 1)
    t0 = time.monotonic()
    while not _caught_signals(proc.pid) & bit:
        if proc.poll() is not None:
            out, err = proc.communicate()
            pytest.fail(f"the run ended (exit {proc.returncode}) before it handled signals: {err[-800:]!r}")
        if time.monotonic() - t0 > timeout:
            proc.kill()
            pytest.fail("the run did not install its signal handlers within 60 s")
        time.sleep(0.005)


def finish(proc, timeout):
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        return None
    return proc.returncode, out, err


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """Good files to break: a complete Duffing continuation, a partial one (user-stop), a sweep, a 1-point one."""
    root = tmp_path_factory.mktemp("files")
    full = hbcont.trace(DUFFING, harmonics=3)
    calls = []
    partial = hbcont.trace(DUFFING, stability=False, should_stop=lambda: calls.append(1) or len(calls) > 20)
    assert partial.termination == "user-stop" and len(partial) > 5
    one = hbcont.trace(DUFFING, stability=False, should_stop=lambda: True)
    assert len(one) == 1
    paths = {"full": root / "full.h5", "partial": root / "partial.h5", "sweep": root / "sweep.h5",
             "one-point": root / "one.h5"}
    hbcont.save(full, paths["full"])
    hbcont.save(partial, paths["partial"])
    hbcont.save(hbcont.sweep(DUFFING, "up", step=0.25), paths["sweep"])
    hbcont.save(one, paths["one-point"])
    cfg = root / "duffing.toml"
    cfg.write_text(toml_text(DUFFING), encoding="utf-8")
    paths["config"] = cfg
    return paths


# ====================================================================== 1. signals


def _interrupt_trace(tmp_path, sig, extra=(), delay=0.3):
    out = tmp_path / "OUT.h5"
    proc = start(["trace", PAPER_TOML, "-o", out, "--harmonics", "5", *extra], tmp_path)
    wait_until_handling_signals(proc)
    time.sleep(delay)
    proc.send_signal(sig)
    return proc, out


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_during_trace_saves_partial_branch_and_resume_completes_it(tmp_path, sig):
    # --no-stability: with stability the interrupted run spends minutes labelling the partial
    # branch before it exits (see test_sigterm_with_stability_exits_within_a_grace_period)
    proc, out = _interrupt_trace(tmp_path, sig, ["--no-stability"])
    res = finish(proc, 60)
    assert res is not None, "the interrupted run did not exit within 60 s"
    rc, stdout, err = res
    assert rc != 0, "the run finished before the signal arrived (nothing to test): make it longer"
    assert "Traceback" not in err, err[-2000:]
    assert rc == 130, f"exit status {rc}, expected 130; stderr {err!r}"
    lines = err.splitlines()
    assert len(lines) == 1 and str(out) in lines[0], f"expected one stderr line naming {out}: {err!r}"
    assert f"signal {int(sig)}" in lines[0] and "resume" in lines[0]
    partial = hbcont.load(out)
    assert partial.termination == "user-stop", partial.termination
    assert partial.kind == "continuation" and 2 <= len(partial)
    assert partial.omega[-1] < 3.0
    assert [p.name for p in tmp_path.iterdir()] == ["OUT.h5"], "temporary files left behind"

    rc, stdout, err = run_subprocess(["trace", "--resume", out], tmp_path)
    assert rc == 0, f"resume failed with exit {rc}: {err[-1500:]}"
    assert "reached-end" in stdout and str(out) in stdout
    done = hbcont.load(out)
    assert done.termination == "reached-end" and done.omega[-1] == 3.0
    n = len(partial)
    # the resumed branch continues the stored one: its first n points are the stored ones
    np.testing.assert_array_equal(done.omega[:n], partial.omega)
    np.testing.assert_array_equal(done.coefficients[:n], partial.coefficients)
    assert len(done) > n and done.attrs["harmonics"] == 5


def test_sigint_during_sweep_saves_partial_branch(tmp_path):
    out = tmp_path / "sweep.h5"
    proc = start(["sweep", PAPER_TOML, "-o", out, "--direction", "up"], tmp_path)
    wait_until_handling_signals(proc)
    time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    res = finish(proc, 60)
    assert res is not None, "the interrupted sweep did not exit within 60 s"
    rc, _, err = res
    assert rc != 0, "the sweep finished before the signal arrived (nothing to test)"
    assert "Traceback" not in err and rc == 130, f"exit {rc}: {err[-1500:]}"
    assert len(err.splitlines()) == 1 and str(out) in err
    b = hbcont.load(out)
    assert b.kind == "sweep-up" and b.termination == "user-stop"
    assert 1 <= len(b) < 591 and b.omega[-1] < 3.0
    assert b.stable is not None and len(b.stable) == len(b)


def test_sigterm_with_stability_exits_within_a_grace_period(tmp_path):
    """SIGTERM (a scheduler, ``docker stop``, systemd) is followed by SIGKILL after a grace period,
    typically 10 s: the partial result must be on disk by then, or it is lost.

    With stability on (the default) the run first labels every point of the partial branch
    by Hill's method, which at H = 5 takes far longer than 10 s.
    """
    proc, out = _interrupt_trace(tmp_path, signal.SIGTERM)
    t0 = time.monotonic()
    res = finish(proc, 10.0)
    if res is None:
        pytest.fail(f"no exit {10.0:.0f} s after SIGTERM (stability of the partial branch is still being "
                    f"computed); a SIGKILL now would lose the partial result: saved = {out.exists()}")
    rc, _, err = res
    assert rc == 130 and out.exists(), f"exit {rc} after {time.monotonic() - t0:.1f} s: {err[-800:]!r}"
    assert hbcont.load(out).termination == "user-stop"


def _md5(path):
    import hashlib

    return hashlib.md5(Path(path).read_bytes()).hexdigest()


def test_sigkill_mid_run_leaves_the_previous_file_intact(tmp_path, files):
    out = tmp_path / "OUT.h5"
    shutil.copyfile(files["full"], out)
    before = _md5(out)
    proc = start(["trace", PAPER_TOML, "-o", out, "--harmonics", "5", "--no-stability"], tmp_path)
    wait_until_handling_signals(proc)
    time.sleep(0.3)
    proc.send_signal(signal.SIGKILL)
    proc.communicate(timeout=30)
    assert proc.returncode == -signal.SIGKILL, "the run ended before it was killed (nothing to test)"
    assert _md5(out) == before, "the previous file was modified by a killed run"
    b = hbcont.load(out)
    assert b.attrs["model"] == "duffing" and b.termination == "reached-end"


#: child process: save NEW over TARGET, blocking (then killed) at a chosen moment of the write
_SAVE_CHILD = textwrap.dedent("""
    import os, sys, time
    import h5py
    import hbcont
    new, target, hook = sys.argv[1:4]
    branch = hbcont.load(new)

    def block(label):
        print(label, flush=True)
        time.sleep(120)

    if hook == "mid-write":          # some datasets written, others not
        real = h5py.Group.create_dataset
        count = [0]
        def create_dataset(self, *a, **k):
            count[0] += 1
            if count[0] == 4:
                block("BLOCKED")
            return real(self, *a, **k)
        h5py.Group.create_dataset = create_dataset
    elif hook == "before-rename":    # the new file is complete, the rename not done
        real_replace = os.replace
        def replace(src, dst, *a, **k):
            if str(dst) == target:
                block("BLOCKED")
            return real_replace(src, dst, *a, **k)
        os.replace = replace
    hbcont.save(branch, target)
    print("SAVED", flush=True)
""")


@pytest.mark.parametrize("hook", ["mid-write", "before-rename"])
def test_sigkill_during_save_leaves_the_previous_file_intact(tmp_path, files, hook):
    target = tmp_path / "OUT.h5"
    shutil.copyfile(files["full"], target)
    before = _md5(target)
    proc = subprocess.Popen([sys.executable, "-c", _SAVE_CHILD, str(files["sweep"]), str(target), hook],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path)
    line = proc.stdout.readline().strip()
    if line != "BLOCKED":
        proc.kill()
        _, err = proc.communicate()
        pytest.fail(f"the save did not reach the {hook} point (got {line!r}): {err[-1000:]}")
    proc.send_signal(signal.SIGKILL)
    proc.communicate(timeout=30)
    assert _md5(target) == before, f"SIGKILL {hook} modified the previous file"
    assert hbcont.load(target).kind == "continuation"
    # a later save to the same path works (the stale temporary file does not get in the way)
    hbcont.save(hbcont.load(files["sweep"]), target)
    assert hbcont.load(target).kind == "sweep-up"


# ====================================================================== 2. numerical failures

# ---------------------------------------------- tiny residuals for the generic functions


class Line:
    """x = lam, with NaN/inf injected into the residual or Jacobian for lam > 0.5."""

    def __init__(self, where="residual", value=np.nan, everywhere=False):
        self.where, self.value, self.everywhere = where, value, everywhere

    def linearize(self, x, lam, need_lambda=True):
        r, J, dl = np.array([x[0] - lam]), np.array([[1.0]]), np.array([-1.0])
        if self.everywhere or lam > 0.5:
            if self.where == "residual":
                r = r + self.value
            elif self.where == "jacobian":
                J = J * self.value
        return r, J, dl

    def residual(self, x, lam):
        return self.linearize(x, lam)[0]

    def initial_guess(self, lam):
        return np.array([0.0])

    def candidate_starts(self, lam):  # the protocol of natural_sweep (hbcont._typing.StartingResidual)
        return [self.initial_guess(lam)]


@pytest.mark.parametrize("where,value", [("residual", np.nan), ("residual", np.inf), ("jacobian", np.nan)])
def test_non_finite_values_stop_continuation_cleanly(where, value):
    res = continue_branch(Line(where, value), np.array([0.0]), 0.0, 1.0,
                          options=ContinuationOptions(scaling="none", ds_max=0.05))
    assert res.termination.value in FAILURES and res.termination is not Termination.START_FAILED
    assert "non-finite" in res.message, res.message
    where = re.search(r"at (?:lam|Omega) = ([-+0-9.eE]+)", res.message)
    assert where and abs(float(where.group(1)) - 0.5) < 1e-3, f"the message does not say where: {res.message}"
    # the branch up to the bad region is kept, and every kept point is a solution
    assert len(res.lam) > 5 and np.all(res.lam <= 0.5) and res.lam[-1] > 0.4
    assert np.all(np.isfinite(res.x)) and np.max(np.abs(res.x[:, 0] - res.lam)) < 1e-12


@pytest.mark.parametrize("where,value", [("residual", np.nan), ("residual", np.inf), ("jacobian", np.nan)])
def test_non_finite_values_stop_a_sweep_cleanly(where, value):
    res = natural_sweep(Line(where, value), 0.0, 1.0, options=SweepOptions(step=0.1))
    assert res.termination is Termination.NEWTON_FAILED
    assert "Omega = 0.6" in res.message, res.message
    assert ("not finite" in res.message) or ("non-finite" in res.message), res.message
    np.testing.assert_allclose(res.lam, np.arange(6) * 0.1, atol=1e-12)
    np.testing.assert_allclose(res.x[:, 0], res.lam, atol=1e-12)


def test_nan_at_the_first_point_of_a_continuation():
    res = continue_branch(Line(everywhere=True), np.array([0.0]), 0.0, 1.0)
    assert res.termination is Termination.START_FAILED
    assert "not finite" in res.message and len(res.lam) == 0


def test_nan_at_the_first_point_of_a_sweep():
    """Newton failing at the very first sweep point must give START_FAILED, not a crash."""
    res = natural_sweep(Line(everywhere=True), 0.0, 1.0, options=SweepOptions(step=0.1))
    assert res.termination is Termination.START_FAILED
    assert len(res.lam) == 0 and res.x.shape[0] == 0
    assert "Omega = 0" in res.message


class RankOne:
    """Two equations that are one: the Jacobian is singular everywhere."""

    def linearize(self, x, lam, need_lambda=True):
        r = np.array([x[0] + x[1] - lam, 2 * (x[0] + x[1] - lam)])
        return r, np.array([[1.0, 1.0], [2.0, 2.0]]), np.array([-1.0, -2.0])


def test_singular_jacobian_at_the_start_is_reported():
    res = continue_branch(RankOne(), np.array([1.0, 0.0]), 0.0, 1.0)
    assert res.termination is Termination.START_FAILED and "singular" in res.message


class Cone:
    """x^2 + lam^2 = 0: the start (0, 0) solves R exactly but [R_x R_lam] = 0 there."""

    def linearize(self, x, lam, need_lambda=True):
        return np.array([x[0] ** 2 + lam ** 2]), np.array([[2 * x[0]]]), np.array([2 * lam])


def test_singular_extended_system_at_a_converged_start_is_reported():
    """The start converges (R = 0) but the tangent system is singular: a status, not LinAlgError."""
    try:
        res = continue_branch(Cone(), np.array([0.0]), 0.0, 1.0)
    except np.linalg.LinAlgError as exc:
        where = traceback.extract_tb(exc.__traceback__)
        frame = next((f for f in reversed(where) if "hbcont" in f.filename), where[-1])
        pytest.fail(f"LinAlgError({exc}) escaped continue_branch at {frame.filename}:{frame.lineno}", pytrace=False)
    assert res.termination.value in FAILURES and "singular" in res.message


class Blowup:
    """x (1 - lam) = 1: the solution runs to infinity at lam = 1 (Newton cannot follow)."""

    def linearize(self, x, lam, need_lambda=True):
        return np.array([x[0] * (1 - lam) - 1]), np.array([[1 - lam]]), np.array([-x[0]])

    def residual(self, x, lam):
        return self.linearize(x, lam)[0]

    def initial_guess(self, lam):
        return np.array([1.0])

    def candidate_starts(self, lam):  # the protocol of natural_sweep (hbcont._typing.StartingResidual)
        return [self.initial_guess(lam)]


def test_solution_running_to_infinity_stops_with_a_status():
    res = continue_branch(Blowup(), np.array([1.0]), 0.0, 2.0, options=ContinuationOptions(max_steps=300))
    assert res.termination.value in FAILURES and res.message
    assert np.all(res.lam < 1.0) and np.all(np.isfinite(res.x))
    # every kept point solves R (to the round-off of 1 - lam, which grows as lam -> 1)
    np.testing.assert_allclose(res.x[:, 0] * (1 - res.lam), 1.0, rtol=1e-6)
    sw = natural_sweep(Blowup(), 0.0, 2.0, options=SweepOptions(step=0.1))
    assert sw.termination is Termination.NEWTON_FAILED and "Omega = 1" in sw.message
    assert len(sw.lam) == 10


# ---------------------------------------------- through the Python API


def test_step_budget_runs_out_partial_branch_kept_and_resumable(tmp_path):
    with pytest.raises(ConvergenceError) as info:
        hbcont.trace(DUFFING, stability=False, options=ContinuationOptions(max_steps=5))
    partial = info.value.partial
    assert isinstance(partial, hbcont.Branch) and partial.termination == "max-steps"
    assert 2 <= len(partial) <= 6 and "max_steps" in str(info.value) and "\n" not in str(info.value)
    assert partial.message == str(info.value)
    # nothing lost: the partial branch is saved, reloaded and completed
    hbcont.save(partial, tmp_path / "p.h5")
    again = hbcont.resume(hbcont.load(tmp_path / "p.h5"), options=ContinuationOptions())
    assert again.termination == "reached-end" and again.omega[-1] == 3.0
    np.testing.assert_array_equal(again.omega[:len(partial)], partial.omega)
    # raise_on_failure=False returns the same partial branch
    same = hbcont.trace(DUFFING, stability=False, options=ContinuationOptions(max_steps=5), raise_on_failure=False)
    np.testing.assert_array_equal(same.omega, partial.omega)


def test_failure_message_says_at_which_omega():
    """The issue: the message says what failed, at which Omega, and what to try.

    The API message reads ``used all 5 steps at lam = 0.578...``: "lam" is the generic
    continuation's name for the parameter; a user of ``hbcont.trace`` knows it as Omega.
    """
    with pytest.raises(ConvergenceError) as info:
        hbcont.trace(DUFFING, stability=False, options=ContinuationOptions(max_steps=5))
    assert "Omega" in str(info.value), str(info.value)


def test_trace_that_turns_back_is_not_reported_as_reaching_the_end():
    """Tracing down from omega_max = 2 (the Duffing peak lies beyond it): the branch folds at
    Omega = 1.33 and leaves the window again at omega_max on the middle branch.  The run says
    "reached the start side of the window" but its termination is ``reached-end`` and no error
    is raised, although nothing below Omega = 1.33 was computed."""
    cfg = duffing(**{"analysis.omega_max": 2.0})
    try:
        b = hbcont.trace(cfg, stability=False, direction="down")
    except ConvergenceError as exc:  # a documented failure is an acceptable answer
        assert exc.partial.termination != "reached-end"
        return
    assert b.omega.min() == pytest.approx(0.5), (
        f"termination {b.termination!r} ({b.message}) but the branch covers Omega in "
        f"[{b.omega.min():.4g}, {b.omega.max():.4g}] only; omega_min = 0.5")


def test_trace_that_cannot_start_raises_convergence_error():
    """Newton fails at the first point (tolerances no iteration can meet): a documented failure."""
    impossible = ContinuationOptions(xtol=1e-300, ftol=1e-300)
    with pytest.raises(ConvergenceError) as info:
        hbcont.trace(DUFFING, stability=False, options=impossible)
    assert info.value.partial is not None and len(info.value.partial) == 0
    assert info.value.partial.termination == "start-failed"
    assert "Omega" in str(info.value) or "lam" in str(info.value)


def test_sweep_that_cannot_start_raises_convergence_error():
    hopeless = NewtonOptions(max_iter=1, xtol=1e-300, ftol=1e-300)
    with pytest.raises(ConvergenceError) as info:
        hbcont.sweep(DUFFING, "up", step=0.25, newton_options=hopeless, stability=False)
    assert info.value.partial is not None and len(info.value.partial) == 0
    assert info.value.partial.termination == "start-failed"
    assert "Omega = 0.5" in str(info.value)


def test_undamped_resonance_fails_the_sweep_at_omega_1_and_keeps_the_points():
    cfg = duffing(**{"duffing.damping": 0.0, "analysis.omega_max": 2.0})
    with pytest.raises(ConvergenceError) as info:
        hbcont.sweep(cfg, "up", step=0.01, stability=False)
    b = info.value.partial
    assert b.termination == "newton-failed" and "Omega = 1" in str(info.value)
    assert len(b) == 50 and b.omega[-1] == pytest.approx(0.99)
    assert np.all(np.isfinite(b.coefficients))


# ---------------------------------------------- through the command line (exit 1)


@pytest.fixture(scope="module")
def cli_failures(tmp_path_factory):
    """Real subprocesses, run together: two numerical failures and a few bad-input cases."""
    root = tmp_path_factory.mktemp("cli_failures")
    wide = root / "wide.toml"         # the window needs ~12 000 steps; the budget is 5000
    wide.write_text(toml_text(duffing(**{"analysis.omega_max": 1000.0})), encoding="utf-8")
    undamped = root / "undamped.toml"  # the sweep lands on the undamped resonance Omega = 1
    undamped.write_text(toml_text(duffing(**{"duffing.damping": 0.0, "analysis.omega_max": 2.0,
                                             "analysis.sweep_step": 0.01})), encoding="utf-8")
    good = root / "good.h5"
    hbcont.save(hbcont.trace(DUFFING, stability=False), good)
    text = good.read_bytes()
    (root / "truncated.h5").write_bytes(text[:len(text) // 2])
    shutil.copyfile(good, root / "schema.h5")
    with h5py.File(root / "schema.h5", "r+") as f:
        f.attrs["schema_version"] = "one"
    shutil.copyfile(good, root / "empty.h5")
    with h5py.File(root / "empty.h5", "r+") as f:
        del f["branches"]["continuation"]
    jobs = {
        "trace-max-steps": ["trace", wide, "-o", root / "wide.h5", "--no-stability"],
        "sweep-newton-failed": ["sweep", undamped, "-o", root / "undamped.h5", "--direction", "up"],
        "info-truncated": ["info", root / "truncated.h5"],
        "resume-missing": ["trace", "--resume", root / "missing.h5"],
        "info-schema-string": ["info", root / "schema.h5"],
        "plot-no-branches": ["plot", root / "empty.h5", "-o", root / "fig.png"],
    }
    with ThreadPoolExecutor(max_workers=3) as ex:
        futures = {k: ex.submit(run_subprocess, argv, root) for k, argv in jobs.items()}
        results = {k: f.result() for k, f in futures.items()}
    results["root"] = root
    return results


def _assert_numerical_failure(result, out, termination):
    rc, stdout, err = result
    assert "Traceback" not in err, err[-2000:]
    assert rc == 1, f"exit {rc}, expected 1: {err[-800:]!r}"
    last = err.splitlines()[-1]
    assert last.startswith("hbcont: numerical failure:") and f"saved to {out}" in last, last
    b = hbcont.load(out)
    assert b.termination == termination and f"({len(b)} points)" in last
    return b, last


def test_cli_step_budget_exit_1_partial_saved(cli_failures):
    out = cli_failures["root"] / "wide.h5"
    b, last = _assert_numerical_failure(cli_failures["trace-max-steps"], out, "max-steps")
    assert "max_steps" in last and len(b) > 1000 and b.omega[-1] < 1000.0


def test_cli_failure_message_names_omega(cli_failures):
    """The CLI message says ``at lam = 390.27...``: the user knows the parameter as Omega."""
    _, _, err = cli_failures["trace-max-steps"]
    last = err.splitlines()[-1]
    assert "Omega" in last, last


def test_cli_failure_advice_can_be_followed_from_the_cli(cli_failures):
    """The advice ``increase max_steps or ds_max`` must be something a CLI user can do; neither
    is an option of ``hbcont trace`` nor a config key."""
    from hbcont.cli import build_parser
    from hbcont.config import SECTIONS

    _, _, err = cli_failures["trace-max-steps"]
    assert "max_steps" in err
    try:
        build_parser().parse_args(["trace", "c.toml", "-o", "o.h5", "--max-steps", "20000"])
        return
    except Exception:  # noqa: BLE001 - the parser's one-line usage error
        pass
    keys = {k for sections in SECTIONS.values() for table in sections.values() for k in table}
    assert "max_steps" in keys, "max_steps is neither a `hbcont trace` option nor a config key"


def test_cli_sweep_newton_failure_exit_1_partial_saved(cli_failures):
    out = cli_failures["root"] / "undamped.h5"
    b, last = _assert_numerical_failure(cli_failures["sweep-newton-failed"], out, "newton-failed")
    assert "Omega = 1" in last and len(b) == 50


def test_cli_numerical_failure_prints_no_numpy_warnings(cli_failures):
    """stderr of a failed run: the failure line only, not RuntimeWarnings pointing into hbcont's source."""
    _, _, err = cli_failures["sweep-newton-failed"]
    assert len(err.splitlines()) == 1, f"stderr has {len(err.splitlines())} lines:\n{err}"


@pytest.mark.parametrize("name,must", [("info-truncated", "truncated.h5"), ("resume-missing", "missing.h5"),
                                       ("info-schema-string", "schema_version"), ("plot-no-branches", "branches")])
def test_cli_bad_files_in_a_real_subprocess(cli_failures, name, must):
    assert_input_error(cli_failures[name], must)


def test_run_command_on_a_duffing_config(cli, files, tmp_path):
    """``hbcont run`` on a valid Duffing config must not crash (it titles the figure with p and q)."""
    rc, out, err = cli("run", files["config"], "-o", tmp_path / "results")
    assert rc == 0, err
    assert (tmp_path / "results" / "duffing.h5").is_file() and (tmp_path / "results" / "duffing.png").is_file()


# ====================================================================== 3. bad HDF5 files


def _set_root(key, value):
    def mutate(f):
        f.attrs[key] = value
    return mutate


def _replace(dataset, data, dtype=None):
    def mutate(f):
        g = f["branches/continuation"]
        del g[dataset]
        g.create_dataset(dataset, data=data, dtype=dtype)
    return mutate


def _delete(path):
    def mutate(f):
        del f[path]
    return mutate


def _branch_is_dataset(f):
    del f["branches/continuation"]
    f["branches"].create_dataset("continuation", data=np.zeros(3))


def _branches_is_dataset(f):
    del f["branches"]
    f.create_dataset("branches", data=np.zeros(3))


def _ragged_folds(f):
    g = f["branches/continuation/folds"]
    del g["omega"]
    g.create_dataset("omega", data=np.zeros(7))


def _truncate(fraction=None, size=None):
    def mutate(path):
        data = path.read_bytes()
        path.write_bytes(data[:size if size is not None else int(len(data) * fraction)])
    return mutate


def _text(path):
    path.write_text(toml_text(DUFFING), encoding="utf-8")


#: name -> (mutation of the good file: h5py.File -> None, or a path -> None for raw bytes, text the error names)
HDF5_BAD = {
    "schema-version-a-string": (_set_root("schema_version", "one"), "schema_version"),
    "schema-version-zero": (_set_root("schema_version", 0), "schema_version"),
    "schema-version-an-array": (_set_root("schema_version", np.array([1, 1])), "schema_version"),
    "schema-version-from-the-future": (_set_root("schema_version", 999), "schema_version"),
    "missing-omega": (_delete("branches/continuation/omega"), "/branches/continuation/omega"),
    "missing-coefficients": (_delete("branches/continuation/coefficients"), "/branches/continuation/coefficients"),
    "coefficients-1d": (lambda f: _replace("coefficients", np.zeros(f["branches/continuation/omega"].shape[0]))(f),
                        "/branches/continuation/coefficients"),
    "omega-2d": (_replace("omega", np.zeros((3, 2))), "/branches/continuation/omega"),
    "amplitude-wrong-length": (_replace("amplitude", np.zeros(3)), "/branches/continuation/amplitude"),
    "omega-strings": (lambda f: _replace("omega", np.array(["x"] * f["branches/continuation/omega"].shape[0],
                                                           dtype=object), h5py.string_dtype())(f),
                      "/branches/continuation/omega"),
    "branch-is-a-dataset": (_branch_is_dataset, "/branches/continuation"),
    "branches-is-a-dataset": (_branches_is_dataset, "branches"),
    "json-attrs-not-json": (lambda f: f["branches/continuation"].attrs.__setitem__("json_attrs", "{not json"),
                            "json_attrs"),
    "folds-columns-of-different-length": (_ragged_folds, "folds"),
    "truncated-to-half": (_truncate(fraction=0.5), "bad.h5"),
    "truncated-to-100-bytes": (_truncate(size=100), "bad.h5"),
    "empty-file": (_truncate(size=0), "bad.h5"),
    "a-toml-file-named-h5": (_text, "bad.h5"),
}


def _make_bad(files, tmp_path, name, base="full"):
    mutate, must = HDF5_BAD[name]
    path = tmp_path / "bad.h5"
    shutil.copyfile(files[base], path)
    import inspect

    param = next(iter(inspect.signature(mutate).parameters), "f")
    if param == "path":
        mutate(path)
    else:
        with h5py.File(path, "r+") as f:
            mutate(f)
    return path, must


@pytest.mark.parametrize("name", list(HDF5_BAD))
def test_bad_hdf5_file_api(files, tmp_path, name):
    path, must = _make_bad(files, tmp_path, name)
    for reader in (hbcont.load, hbcont.load_all):
        try:
            with pytest.raises(FileFormatError) as info:
                reader(path)
        except pytest.fail.Exception:
            raise
        except Exception as exc:  # noqa: BLE001
            where = traceback.extract_tb(exc.__traceback__)[-1]
            pytest.fail(f"{reader.__name__}: {type(exc).__name__}: {exc} (at {where.filename}:{where.lineno})",
                        pytrace=False)
        assert_one_line_error(info, InputError, must)


@pytest.mark.parametrize("name", list(HDF5_BAD))
def test_bad_hdf5_file_cli_info(cli, files, tmp_path, name):
    path, must = _make_bad(files, tmp_path, name)
    assert_input_error(cli("info", path), must)


def _resume_case(files, tmp_path, name):
    """A file for ``trace --resume`` and the text its error must name."""
    src = files["partial"]
    path = tmp_path / "resume.h5"
    shutil.copyfile(src, path)
    g = "branches/continuation"
    if name == "missing-file":
        path.unlink()
        return path, "resume.h5"
    if name == "a-sweep-branch":
        shutil.copyfile(files["sweep"], path)
        return path, "sweep-up"
    if name == "a-text-file":
        path.write_text("omega, amplitude\n", encoding="utf-8")
        return path, "resume.h5"
    if name == "one-point":
        shutil.copyfile(files["one-point"], path)
        return path, "two points"
    with h5py.File(path, "r+") as f:
        if name == "coefficients-do-not-fit-the-config":
            n = f[g]["omega"].shape[0]
            del f[g]["coefficients"]
            f[g].create_dataset("coefficients", data=np.zeros((n, 4)))
            must = "coefficients"
        elif name == "unknown-stored-option":
            f[g].attrs["json_attrs"] = '{"options": {"nonsense": 1}, "counters": {}}'
            must = "nonsense"
        elif name == "nan-omega":
            f[g]["omega"][...] = np.nan
            must = "omega"
        elif name == "stored-config-invalid":
            f[g].attrs["config"] = 'model = "duffing"\n[duffing]\ndamping = -1.0\ncubic = 1.0\nforce = 0.3\n' \
                                   '[analysis]\nomega_min = 0.5\nomega_max = 3.0\n'
            must = "config"
        else:  # pragma: no cover
            raise KeyError(name)
    return path, must


RESUME_BAD = ["missing-file", "a-sweep-branch", "a-text-file", "one-point", "coefficients-do-not-fit-the-config",
              "unknown-stored-option", "nan-omega", "stored-config-invalid"]


@pytest.mark.parametrize("name", RESUME_BAD)
def test_resume_of_a_bad_file(cli, files, tmp_path, name):
    path, must = _resume_case(files, tmp_path, name)
    before = path.read_bytes() if path.exists() else None
    assert_input_error(cli("trace", "--resume", path), must)
    if before is not None:
        assert path.read_bytes() == before, "the file was changed by a rejected resume"


def test_resume_of_a_branch_name_not_in_the_file(cli, files):
    assert_input_error(cli("trace", "--resume", files["partial"], "--name", "nope"), "nope")


# ====================================================================== 4. bad CLI arguments


def _cli_case(name, files, tmp):
    cfg, full = files["config"], files["full"]
    out = tmp / "out.h5"
    return {
        "trace-without-config-or-resume": (["trace"], "trace needs CONFIG"),
        "trace-without-output": (["trace", cfg], "-o"),
        "trace-output-not-h5": (["trace", cfg, "-o", tmp / "out.txt"], "out.txt"),
        "trace-omega-max-inf": (["trace", cfg, "-o", out, "--omega-max", "inf"], "omega_max"),
        "trace-omega-min-nan": (["trace", cfg, "-o", out, "--omega-min", "nan"], "--omega-min"),
        "trace-omega-min-above-max": (["trace", cfg, "-o", out, "--omega-min", "3.5"], "omega_min"),
        "trace-harmonics-not-an-integer": (["trace", cfg, "-o", out, "--harmonics", "2.5"], "--harmonics"),
        "trace-harmonics-101": (["trace", cfg, "-o", out, "--harmonics", "101"], "--harmonics"),
        "trace-direction-sideways": (["trace", cfg, "-o", out, "--direction", "sideways"], "--direction"),
        "trace-missing-config": (["trace", tmp / "nothere.toml", "-o", out], "nothere.toml"),
        "sweep-step-zero": (["sweep", cfg, "-o", out, "--direction", "up", "--step", "0"], "--step"),
        "sweep-harmonics-zero": (["sweep", cfg, "-o", out, "--direction", "up", "--harmonics", "0"], "--harmonics"),
        "compare-figure-not-an-image": (["compare", cfg, "-o", out, "--figure", tmp / "fig.txt"], "fig.txt"),
        "run-missing-config": (["run", tmp / "nothere.toml", "-o", tmp / "res"], "nothere.toml"),
        "info-missing-file": (["info", tmp / "nothere.h5"], "nothere.h5"),
        "info-extra-argument": (["info", full, "extra"], "extra"),
        "plot-missing-file": (["plot", tmp / "nothere.h5", "-o", tmp / "fig.png"], "nothere.h5"),
        "plot-figure-not-an-image": (["plot", full, "-o", tmp / "fig.txt"], "fig.txt"),
        "plot-branch-not-in-file": (["plot", full, "-o", tmp / "fig.png", "--branch", "nope"], "nope"),
        "plot-quantity-not-stored": (["plot", full, "-o", tmp / "fig.png", "--quantity", "E_k"], "E_k"),
        "plot-bad-quantity": (["plot", full, "-o", tmp / "fig.png", "--quantity", "speed"], "--quantity"),
    }[name]


CLI_BAD = ["trace-without-config-or-resume", "trace-without-output", "trace-output-not-h5", "trace-omega-max-inf",
           "trace-omega-min-nan", "trace-omega-min-above-max", "trace-harmonics-not-an-integer", "trace-harmonics-101",
           "trace-direction-sideways", "trace-missing-config", "sweep-step-zero", "sweep-harmonics-zero",
           "compare-figure-not-an-image", "run-missing-config", "info-missing-file", "info-extra-argument",
           "plot-missing-file", "plot-figure-not-an-image", "plot-branch-not-in-file", "plot-quantity-not-stored",
           "plot-bad-quantity"]


@pytest.mark.parametrize("name", CLI_BAD)
def test_bad_command_line(cli, files, tmp_path, name):
    argv, must = _cli_case(name, files, tmp_path)
    assert_input_error(cli(*argv), must, not_written=tmp_path / "out.h5")
    assert not (tmp_path / "fig.png").exists() and not (tmp_path / "res").exists()


def test_plot_of_a_file_without_branches(cli, files, tmp_path):
    path = tmp_path / "empty.h5"
    shutil.copyfile(files["full"], path)
    with h5py.File(path, "r+") as f:
        del f["branches/continuation"]
    assert_input_error(cli("plot", path, "-o", tmp_path / "fig.png"), "branches", not_written=tmp_path / "fig.png")


@pytest.fixture
def no_computation(monkeypatch):
    """Make any computation fail loudly: bad input must be rejected before it starts."""
    def refuse(*a, **k):
        raise AssertionError("a computation started before the bad input was rejected")

    for name in ("trace", "sweep", "compare"):
        monkeypatch.setattr(hbcont, name, refuse)


def test_bad_branch_name_rejected_before_computing(cli, files, tmp_path, no_computation):
    """``--name a/b`` is only rejected by ``save``, after the whole branch was computed (and then lost)."""
    out = tmp_path / "out.h5"
    assert_input_error(cli("trace", files["config"], "-o", out, "--name", "a/b"), "a/b", not_written=out)


def test_foreign_output_file_rejected_before_computing(cli, files, tmp_path, no_computation):
    """An existing ``-o`` file that is not an hbcont file is only found when saving: the result is lost."""
    out = tmp_path / "out.h5"
    out.write_text("my notes\n", encoding="utf-8")
    assert_input_error(cli("trace", files["config"], "-o", out), "out.h5")
    assert out.read_text(encoding="utf-8") == "my notes\n"


# ====================================================================== 5. bad Python API arguments


API_BAD = {
    "trace-direction-sideways": (lambda: hbcont.trace(DUFFING, direction="sideways"), "direction"),
    "trace-options-not-an-options-object": (lambda: hbcont.trace(DUFFING, options="fast"), "options"),
    "trace-stability-options-not-an-options-object": (
        lambda: hbcont.trace(DUFFING, stability_options={"tol": 1e-3}), "stability_options"),
    "trace-config-an-int": (lambda: hbcont.trace(5), "config"),
    "trace-config-none": (lambda: hbcont.trace(None), "config"),
    "trace-config-a-list": (lambda: hbcont.trace([DUFFING]), "config"),
    "trace-harmonics-a-float": (lambda: hbcont.trace(DUFFING, harmonics=2.5), "analysis.harmonics"),
    "trace-omega-max-negative": (lambda: hbcont.trace(DUFFING, omega_max=-1.0), "analysis.omega_max"),
    "trace-unknown-keyword": (lambda: hbcont.trace(DUFFING, omega_mx=2.0), "omega_mx"),
    "sweep-step-a-string": (lambda: hbcont.sweep(DUFFING, "up", step="abc"), "step"),
    "solve-negative-omega": (lambda: hbcont.solve(DUFFING, -1.0), "omega"),
    "solve-nan-omega": (lambda: hbcont.solve(DUFFING, float("nan")), "omega"),
    "config-number-too-large-for-a-float": (
        lambda: hbcont.load_config(duffing(**{"duffing.force": 10 ** 400})), "duffing.force"),
    "resume-a-sweep": (lambda: hbcont.resume(hbcont.sweep(DUFFING, "up", step=0.5, stability=False)), "sweep-up"),
    "save-not-a-branch": (lambda: hbcont.save(["not a branch"], "x.h5"), "branches"),
    "save-to-a-directory": (lambda: (Path("existing.h5").mkdir(), hbcont.save(
        hbcont.sweep(DUFFING, "up", step=0.5, stability=False), "existing.h5")), "existing.h5"),
}


@pytest.mark.parametrize("name", list(API_BAD))
def test_bad_api_argument(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    call, must = API_BAD[name]
    try:
        call()
    except InputError as exc:
        msg = str(exc)
        assert "\n" not in msg and must in msg, f"{type(exc).__name__}: {msg!r} does not name {must!r}"
        return
    except Exception as exc:  # noqa: BLE001
        tb = traceback.extract_tb(exc.__traceback__)
        frame = next((f for f in reversed(tb) if "/hbcont/" in f.filename), tb[-1])
        pytest.fail(f"{type(exc).__name__} instead of InputError: {exc} (at {frame.filename}:{frame.lineno})",
                    pytrace=False)
    pytest.fail("accepted without an error")


API_GOOD_NUMPY = {
    "trace-harmonics-numpy-int": lambda: hbcont.load_config(DUFFING).with_overrides(harmonics=np.int64(2)),
    "config-numpy-float": lambda: hbcont.load_config(duffing(**{"duffing.force": np.float32(0.3)})),
    "newton-max-iter-numpy-int": lambda: NewtonOptions(max_iter=np.int64(10)),
    "continuation-ds0-numpy-float32": lambda: ContinuationOptions(ds0=np.float32(0.02)),
}


@pytest.mark.parametrize("name", list(API_GOOD_NUMPY))
def test_numpy_scalars_are_valid_numbers(name):
    """Values taken from numpy arrays (np.int64, np.float32) are numbers like any other."""
    try:
        API_GOOD_NUMPY[name]()
    except InputError as exc:
        pytest.fail(f"valid numpy scalar rejected: {exc}", pytrace=False)


OPTIONS_BAD = {
    "newton-xtol-inf": (lambda: NewtonOptions(xtol=float("inf")), "newton.xtol"),
    "newton-xtol-nan": (lambda: NewtonOptions(xtol=float("nan")), "newton.xtol"),
    "newton-xtol-a-string": (lambda: NewtonOptions(xtol="1e-8"), "newton.xtol"),
    "newton-xtol-a-bool": (lambda: NewtonOptions(xtol=True), "newton.xtol"),
    "newton-max-iter-a-bool": (lambda: NewtonOptions(max_iter=True), "newton.max_iter"),
    "continuation-ds-max-inf": (lambda: ContinuationOptions(ds_max=float("inf")), "continuation.ds_max"),
    "continuation-ds0-nan": (lambda: ContinuationOptions(ds0=float("nan")), "continuation.ds0"),
    "continuation-ds0-above-ds-max": (lambda: ContinuationOptions(ds0=0.5, ds_max=0.1), "ds0"),
    "continuation-detect-folds-a-string": (lambda: ContinuationOptions(detect_folds="no"), "continuation.detect_folds"),
    "continuation-max-iter-1": (lambda: ContinuationOptions(max_iter=1), "continuation.max_iter"),
    "continuation-scaling": (lambda: ContinuationOptions(scaling="log"), "continuation.scaling"),
    "sweep-step-inf": (lambda: SweepOptions(step=float("inf")), "sweep.step"),
    "stability-sorting": (lambda: StabilityOptions(sorting="magnitude"), "stability.sorting"),
    "stability-harmonics-negative": (lambda: StabilityOptions(harmonics=-1), "stability.harmonics"),
    "stability-tol-zero": (lambda: StabilityOptions(tol=0.0), "stability.tol"),
    "replace-unknown-option": (lambda: ContinuationOptions().replace(ds_maximum=0.1), "ds_maximum"),
    "replace-validates": (lambda: NewtonOptions().replace(max_iter=0), "newton.max_iter"),
}


@pytest.mark.parametrize("name", list(OPTIONS_BAD))
def test_bad_option_values(name):
    call, must = OPTIONS_BAD[name]
    try:
        value = call()
    except InputError as exc:
        assert "\n" not in str(exc) and must in str(exc), str(exc)
        return
    pytest.fail(f"accepted: {value!r}")


def test_model_building_blocks_reject_bad_values():
    from hbcont.models.mdof import Element, MDOFModel
    from hbcont.models.nonlinear import Cubic, PowerLaw

    with pytest.raises(InputError, match="exponent"):
        PowerLaw(1.0, 0.0)
    with pytest.raises(InputError, match="coefficient"):
        PowerLaw(float("nan"), 2.0)
    with pytest.raises(InputError, match="element.on"):
        Element(Cubic(1.0), (1.0,), on="acceleration")
    ok = dict(M=np.eye(2), C=0.1 * np.eye(2), K=np.eye(2), elements=(Element(Cubic(1.0), (1.0, 0.0)),), force=[1.0, 0.0])
    with pytest.raises(InputError, match="K"):
        MDOFModel(**{**ok, "K": np.zeros((2, 2))})
    with pytest.raises(InputError, match="force"):
        MDOFModel(**{**ok, "force": [1.0]})
    with pytest.raises(InputError, match="element.direction"):
        MDOFModel(**{**ok, "elements": (Element(Cubic(1.0), (1.0,)),)})
    with pytest.raises(InputError, match="M"):
        MDOFModel(**{**ok, "M": np.full((2, 2), np.nan)})


def test_a_grazing_point_of_a_q_below_1_spring_is_crossed_located_and_named():
    """Paper ship, q = 0.5, H = 7: near Omega = 1.08 the relative displacement grazes zero, where the
    residual is not differentiable; the run crosses it (it used to stop there), lists it in the grazing
    table, and a stop there would be explained in one sentence naming the law."""
    import hbcont.problem
    from hbcont.postprocess.grazing import grazing_table

    cfg = hbcont.load_config(PAPER_TOML).set_value("isolator.q", 0.5).with_overrides(harmonics=7)
    b = hbcont.trace(cfg, raise_on_failure=False, stability=False)
    assert b.termination == "reached-end", b.attrs["message"]
    assert b.omega.min() == pytest.approx(0.05) and b.omega.max() == pytest.approx(3.0)
    t = grazing_table(b)
    k = int(np.argmin(np.abs(np.asarray(t.omega) - 1.0798)))
    assert abs(t.omega[k] - 1.0797611) < 1e-6 and t.status[k] == "located" and "q = 0.5" in t.law[k]
    system = hbcont.problem.build_system(cfg)
    i = int(t.index[k])
    note = system.stall_note(b.coefficients[i], b.omega[i])
    assert "isolator spring (q = 0.5) grazes zero" in note and "\n" not in note and note.count(". ") == 0
