"""Progress bars and log output of the ``hbcont`` command (the core reports through callbacks).

:class:`ProgressBars` turns the :class:`hbcont.progress.Progress` reports of the numerical
core into tqdm bars on stderr: one bar per task, replaced when the task changes.  Bars are
shown only when stderr is a terminal and ``--quiet`` is not given; otherwise the callback
does nothing.  :func:`configure_logging` sets up the ``hbcont`` logger for ``-v`` (INFO:
folds, bifurcations, fresh starts, pieces, cases) and ``-vv`` (DEBUG: every step-size
decision and rejected step); log lines go through ``tqdm.write`` so that they do not break a bar.

tqdm rather than rich: one small pure-Python package with no dependencies of its own, it
writes to any stream, disables itself cleanly, and has ``tqdm.write`` for interleaved log
lines; rich would bring pygments and markdown-it for bars we draw in one line.
"""
from __future__ import annotations

import logging
import shutil
import sys
import time

#: seconds between redraws of a bar (reports come per step; drawing each would cost more than the step)
REDRAW_SECONDS = 0.1
#: resolution of the bars drawn over a frequency (or parameter) window
WINDOW_TICKS = 1000
#: terminal width assumed when the terminal does not tell (a pty without a size)
FALLBACK_COLUMNS = 100
#: what each task is called on the bar
LABELS = {"continuation": "trace", "stability": "stability", "sweep": "sweep", "fold-curve": "fold curve",
          "steady-state": "timesim", "ramp": "ramp", "study": "study"}


class ProgressBars:
    """A ``progress`` callback that draws tqdm bars on ``stream`` (nothing when disabled).

    Parameters
    ----------
    enabled : bool
        Draw bars (the CLI passes: stderr is a terminal and no ``--quiet``).
    stream : file, optional
        Where the bars go (default ``sys.stderr``).
    """

    def __init__(self, enabled: bool, stream=None):
        self.enabled = bool(enabled)
        self.stream = stream if stream is not None else sys.stderr
        self.bar = None
        self.task = None
        self.offset = self.last = 0
        self.found_offset = self.found_last = 0
        self.t_draw = 0.0
        self.pending = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        """Close the current bar (its last state stays on the terminal)."""
        if self.bar is not None:
            if self.pending is not None:
                self._draw(self.pending)
            self.bar.close()
        self.bar, self.task = None, None

    def __call__(self, p) -> None:
        """Show one :class:`hbcont.progress.Progress` report.

        Parameters
        ----------
        p : Progress
        """
        if not self.enabled:
            return
        if p.task != self.task or (p.task == "study" and self.bar is None):
            self._new_bar(p)
        if p.task == "continuation" and p.done < self.last:   # a new piece starts: keep counting
            self.offset += self.last
            self.found_offset += self.found_last
        self.last, self.found_last = p.done, p.found
        now = time.monotonic()
        if now - self.t_draw < REDRAW_SECONDS and not (p.total and p.done >= p.total):
            self.pending = p    # drawn with the next report that is due, or when the bar closes
            return
        self.t_draw = now
        self._draw(p)

    def _new_bar(self, p):
        from tqdm import tqdm

        self.close()
        self.task = p.task
        self.offset = self.last = self.found_offset = self.found_last = 0
        label = LABELS.get(p.task, p.task)
        if p.window is not None:
            total, fmt = WINDOW_TICKS, "{desc}: |{bar:24}|{postfix} [{elapsed}]"
        elif p.total and p.task != "steady-state":
            total, fmt = p.total, "{desc}: {n_fmt}/{total_fmt} " + p.unit + " |{bar:24}|{postfix} [{elapsed}<{remaining}]"
        else:
            total, fmt = None, "{desc}: {n_fmt} " + p.unit + "{postfix} [{elapsed}]"
        columns = shutil.get_terminal_size((FALLBACK_COLUMNS, 0)).columns or FALLBACK_COLUMNS
        self.bar = tqdm(total=total, desc=label, file=self.stream, bar_format=fmt, leave=True, ncols=columns,
                        mininterval=REDRAW_SECONDS)

    def _draw(self, p):
        self.pending = None
        bar = self.bar
        if p.window is not None:
            lo, hi = p.window
            frac = 0.0 if hi == lo or p.omega is None else (p.omega - lo) / (hi - lo)
            bar.n = int(round(min(max(frac, 0.0), 1.0) * WINDOW_TICKS))
        else:
            bar.n = p.done
        bar.set_postfix_str(self._postfix(p), refresh=False)
        bar.refresh()

    def _postfix(self, p) -> str:
        parts = []
        if p.omega is not None:
            parts.append(f"{'value' if p.task == 'fold-curve' else 'Omega'} = {p.omega:.5g}")
        if p.window is not None:
            parts.append(f"{self.offset + p.done} {p.unit}")
        found = self.found_offset + p.found
        if p.task in ("continuation", "fold-curve", "sweep") and found:
            parts.append(f"{found} {'jumps' if p.task == 'sweep' else 'cusps' if p.task == 'fold-curve' else 'folds'}")
        if p.detail:
            parts.append(p.detail)
        return ", ".join(parts)


class _BarSafeHandler(logging.StreamHandler):
    """Log lines through ``tqdm.write`` so that a progress bar is redrawn below them."""

    def emit(self, record):
        try:
            from tqdm import tqdm
            tqdm.write(self.format(record), file=self.stream)
        except Exception:  # noqa: BLE001  (logging must never break the command)
            self.handleError(record)


def configure_logging(verbosity: int, stream=None) -> logging.Logger:
    """Send the ``hbcont`` logger to ``stream`` at WARNING, INFO (``-v``) or DEBUG (``-vv``).

    Parameters
    ----------
    verbosity : int
        Number of ``-v`` flags.
    stream : file, optional
        Default ``sys.stderr``.

    Returns
    -------
    logging.Logger
        The ``hbcont`` logger (its handler replaced, not added to, when called again).
    """
    logger = logging.getLogger("hbcont")
    for h in list(logger.handlers):
        if getattr(h, "_hbcont_cli", False):
            logger.removeHandler(h)
    handler = _BarSafeHandler(stream if stream is not None else sys.stderr)
    handler._hbcont_cli = True
    handler.setFormatter(logging.Formatter("%(levelname)s %(name)s: %(message)s"))
    logger.addHandler(handler)
    logger.setLevel(logging.DEBUG if verbosity >= 2 else logging.INFO if verbosity == 1 else logging.WARNING)
    logger.propagate = False
    return logger


def reset_logging() -> None:
    """Undo :func:`configure_logging` (``hbcont.cli.main`` called in-process leaves the logger as it found it)."""
    logger = logging.getLogger("hbcont")
    for h in list(logger.handlers):
        if getattr(h, "_hbcont_cli", False):
            logger.removeHandler(h)
    logger.setLevel(logging.NOTSET)
    logger.propagate = True


def bars_wanted(args, stream=None) -> bool:
    """Progress bars for this command: stderr is a terminal and ``--quiet`` was not given.

    Parameters
    ----------
    args : argparse.Namespace
    stream : file, optional
        Default ``sys.stderr``.

    Returns
    -------
    bool
    """
    stream = stream if stream is not None else sys.stderr
    try:
        tty = stream.isatty()
    except (AttributeError, ValueError):
        tty = False
    return tty and not getattr(args, "quiet", False)


__all__ = ["ProgressBars", "configure_logging", "reset_logging", "bars_wanted"]
