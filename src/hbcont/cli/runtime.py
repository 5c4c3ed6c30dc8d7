"""What every command shares: the one-line errors, the stop flag, output checks, saving partial results."""
from __future__ import annotations

import os
import signal
from pathlib import Path

from ..errors import ConvergenceError, Termination

EXIT_OK, EXIT_FAILURE, EXIT_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130
#: resolution of the figures written by the commands
FIGURE_DPI = 150


class UsageError(Exception):
    """Bad command-line arguments (exit 2, one line)."""


class Failure(Exception):
    """A numerical failure of a command (exit 1); the message says what failed and what was saved."""
    pass


class Interrupted(Exception):
    """A command stopped by SIGINT/SIGTERM after saving its partial result (exit 130)."""
    pass


class StopFlag:
    """Turns SIGINT/SIGTERM into a polite stop request polled by the solvers."""

    def __init__(self):
        self.signal = None

    def __call__(self):
        return self.signal is not None

    def install(self):
        """Install the handlers for SIGINT and SIGTERM: the first sets the flag, a second raises KeyboardInterrupt.

        Returns
        -------
        StopFlag
            ``self``.
        """
        def handler(signum, frame):
            if self.signal is not None:  # second signal: give up at once
                raise KeyboardInterrupt
            self.signal = signum
        for s in (signal.SIGINT, signal.SIGTERM):
            signal.signal(s, handler)
        return self


def check_output(path, suffixes=(".h5", ".hdf5")):
    """Reject an unusable output path before any computation.

    Parameters
    ----------
    path : str or Path or None
        The ``-o`` argument (None: nothing to check).
    suffixes : tuple of str
        Allowed suffixes (default HDF5: ``.h5``, ``.hdf5``); an existing ``.h5``
        output must be an hbcont file, since results are appended to it.

    Raises
    ------
    UsageError
        A directory or a wrong suffix.
    FileFormatError
        An existing output file that is not an hbcont file.
    """
    if path is None:
        return
    p = Path(path)
    if p.is_dir():
        raise UsageError(f"-o {path}: is a directory; give a file name such as {p / 'out.h5'}")
    if p.suffix.lower() not in suffixes:
        raise UsageError(f"-o {path}: use a file name ending in {' or '.join(suffixes)}")
    if p.exists() and suffixes[0] == ".h5":  # results are appended: the file must be an hbcont file
        from ..io.hdf5 import _check_file
        _check_file(p)


def save_partial(branch, output, config_text=None):
    """Append ``branch`` to the HDF5 file ``output``.

    Parameters
    ----------
    branch : Branch
    output : str or Path
    config_text : str, optional
        Root ``config`` attribute (default: the branch's).

    Returns
    -------
    The ``output`` argument.
    """
    from ..io.hdf5 import save
    save(branch, output, config_text=config_text, append=True)
    return output


def run_branch(compute, output, stop: StopFlag, label: str):
    """Run ``compute(should_stop)``; save the branch (also a partial one) to ``output``.

    Parameters
    ----------
    compute : callable
        ``compute(stop) -> Branch``.
    output : str or Path
        The HDF5 file the branch is appended to.
    stop : StopFlag
    label : str
        The command's name, for messages.

    Returns
    -------
    Branch

    Raises
    ------
    Failure
        On a :class:`~hbcont.errors.ConvergenceError` (its partial branch saved first, if any).
    Interrupted
        When the branch ends in ``user-stop`` (after saving it).
    """
    from .text import short_message
    try:
        branch = compute(stop)
    except ConvergenceError as exc:
        if exc.partial is not None and len(exc.partial):
            save_partial(exc.partial, output)
            raise Failure(f"{label} failed: {short_message(exc)}; partial result ({len(exc.partial)} points) saved "
                          f"to {output}")
        raise Failure(f"{label} failed: {short_message(exc)}; nothing was saved")
    save_partial(branch, output)
    if branch.termination is Termination.USER_STOP:
        raise Interrupted(f"{label} interrupted by signal {stop.signal}; partial result ({len(branch)} points) "
                           f"saved to {output}; resume with --resume (where supported) or rerun")
    return branch


def atomic_savefig(fig, path: Path):
    """Save a figure to a temporary sibling and rename it over ``path`` (at :data:`FIGURE_DPI`).

    Parameters
    ----------
    fig : matplotlib Figure
    path : Path
        Missing parent folders are created.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}{path.suffix}")
    fig.savefig(tmp, dpi=FIGURE_DPI)
    os.replace(tmp, path)


