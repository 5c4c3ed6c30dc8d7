"""Helpers of the second-round reliability tests (``test_reliability_*.py``, issue 18).

``cli`` runs ``hbcont.cli.main`` in this process and fails the test on an escaping exception
(what prints a traceback in a real run); ``contract`` asserts the error contract of
docs/errors.md: exit 0 or the expected code, at most one stderr line, no traceback, a line
that quotes at most :data:`QUOTE_MAX` characters of any bad value.
"""
from __future__ import annotations

import signal
import subprocess
import sys
import traceback

import pytest

#: the forced Duffing oscillator of design.md section 4.2b (a fold pair, cheap to trace)
DUFFING_TOML = """model = "duffing"
[duffing]
mass = 1.0
damping = 0.04
stiffness = 1.0
cubic = 1.0
force = 0.3
[analysis]
harmonics = 1
omega_min = 0.5
omega_max = 3.0
"""
DUFFING = {"model": "duffing", "duffing": {"mass": 1.0, "damping": 0.04, "stiffness": 1.0, "cubic": 1.0, "force": 0.3},
           "analysis": {"harmonics": 1, "omega_min": 0.5, "omega_max": 3.0}}
#: an error line is short: the prefix, the key, the allowed values and a quoted value of ~80 characters
LINE_MAX = 600


def run_cli(capsys, *argv):
    """``(rc, stdout, stderr)`` of ``hbcont.cli.main(argv)``; an escaping exception fails the test."""
    from hbcont.cli import main

    saved = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    argv = [str(a) for a in argv]
    capsys.readouterr()
    try:
        rc = main(argv)
    except BaseException as exc:  # noqa: BLE001 - that is the point
        where = traceback.extract_tb(exc.__traceback__)[-1]
        pytest.fail(f"`hbcont {' '.join(argv)}` raised {type(exc).__name__}: {str(exc)[:300]} "
                    f"(at {where.filename}:{where.lineno}); a real run prints a traceback", pytrace=False)
    finally:
        for s, h in saved.items():
            signal.signal(s, h)
    out, err = capsys.readouterr()
    return rc, out, err


def assert_error(result, code=2, must_contain=None):
    """Exit ``code``, one stderr line ``hbcont: error: ...`` (short, naming ``must_contain``), no traceback."""
    rc, out, err = result
    assert "Traceback" not in out + err, f"traceback printed:\n{err[-1500:]}"
    assert rc == code, f"exit status {rc} (expected {code}); stderr: {err[-600:]!r}"
    lines = [ln for ln in err.splitlines() if not ln.startswith("hbcont: warning:")]
    assert len(lines) == 1, f"expected one line on stderr, got {len(lines)}: {err[-800:]!r}"
    assert len(lines[0]) <= LINE_MAX, f"the error line has {len(lines[0])} characters: {lines[0][:200]!r}..."
    if must_contain is not None:
        assert must_contain in lines[0], f"stderr line does not name {must_contain!r}: {lines[0]!r}"
    return lines[0]


def spawn(argv, cwd, **kw):
    """A real ``python -m hbcont.cli`` subprocess (its own session, so a test can signal its group)."""
    return subprocess.Popen([sys.executable, "-m", "hbcont.cli", *map(str, argv)], cwd=cwd, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True, **kw)
