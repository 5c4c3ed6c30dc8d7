"""Progress reports of long computations: what the numerical core hands to a ``progress`` callback.

The core never prints.  Every long-running driver (``trace``, ``sweep``, ``compare``,
``fold_curves``, ``study``, ``ramp``, ``timesim``) takes ``progress=None``, a callable
that receives one :class:`Progress` after every accepted continuation step, sweep point,
stability point, integrated period or finished case.  The command line turns these into
progress bars (``hbcont.cli.progress``); a script can log or collect them::

    events = []
    hbcont.trace("studies/examples/duffing.toml", progress=events.append)
    events[-1].task, events[-1].omega          # ('stability', ...)

A callback must be cheap (it is called per step) and must not raise.
"""
from __future__ import annotations

from dataclasses import dataclass

#: the tasks that report, with the unit of ``done``
TASKS = {"continuation": "points", "stability": "points", "sweep": "points", "fold-curve": "points",
         "steady-state": "periods", "ramp": "cycles", "study": "cases"}


@dataclass(frozen=True)
class Progress:
    """One progress report.

    Attributes
    ----------
    task : str
        One of :data:`TASKS`: ``"continuation"`` (a trace or a piece of it),
        ``"stability"`` (multipliers along a traced branch), ``"sweep"``,
        ``"fold-curve"``, ``"steady-state"`` (``timesim``), ``"ramp"``, ``"study"``.
    done : int
        Points, periods, forcing cycles or cases done so far in this run.
    total : int or None
        What ``done`` counts up to, where known (stability points, ramp cycles,
        the period budget of a steady state, study cases).
    omega : float or None
        The frequency (or fold-curve parameter) reached.
    window : (float, float) or None
        The frequency window of the run, for a bar over Omega.
    found : int
        Folds found so far (continuation, fold curves) or jumps (sweeps).
    detail : str
        A short note (the period-to-period change of a steady state, the case just finished).
    """

    task: str
    done: int
    total: int | None = None
    omega: float | None = None
    window: tuple | None = None
    found: int = 0
    detail: str = ""

    @property
    def unit(self) -> str:
        """What ``done`` counts (``"points"``, ``"periods"``, ``"cycles"`` or ``"cases"``)."""
        return TASKS.get(self.task, "steps")


def report(progress, task: str, done: int, **fields) -> None:
    """Call ``progress(Progress(task, done, **fields))`` when a callback is given.

    Parameters
    ----------
    progress : callable or None
        The user's callback.
    task : str
        One of :data:`TASKS`.
    done : int
        Units done so far.
    **fields
        ``total``, ``omega``, ``window``, ``found``, ``detail`` of :class:`Progress`.
    """
    if progress is not None:
        progress(Progress(task, int(done), **fields))


__all__ = ["Progress", "TASKS", "report"]
