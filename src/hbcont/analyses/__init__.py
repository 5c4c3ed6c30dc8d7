"""One thin driver per user-facing task: config -> problem -> algorithm -> Branch.

=================  =========================================================
module             driver
=================  =========================================================
``point``          :func:`solve` — every solution at one frequency
``sweep``          :func:`sweep` — the paper's naive frequency sweep
``trace``          :func:`trace` — the whole response curve by continuation
``resume``         :func:`resume` — an interrupted trace continued
``fold_curves``    :func:`fold_curves` — folds in (Omega, parameter), cusps
``compare``        :func:`compare` — continuation plus both sweeps, jumps matched to folds
``timesim``        :func:`timesim`, :func:`ramp` — the time domain
``orbit``          :func:`orbits`, :func:`orbit` — solutions over one period, instantaneous power flow
=================  =========================================================

Each reads a config (path, dict or :class:`hbcont.config.Config`), builds the
:class:`hbcont.problem.System`, runs the algorithm of :mod:`hbcont.continuation`,
:mod:`hbcont.stability` or :mod:`hbcont.timedomain` and returns
:class:`hbcont.branch.Branch` objects; none writes, plots or prints.

The package re-exports nothing (each module has the name of its driver); the
drivers are re-exported by :mod:`hbcont` itself (``hbcont.trace``, ...).
"""
