"""Parameter studies: many variants of one config, each traced (or swept), run in parallel.

A study file is a config (inline sections, or ``base = "paper.toml"`` in the
``[study]`` table) plus a ``[study]`` table that says what varies::

    [study]
    base = "paper.toml"          # optional; relative to the study file
    task = "trace"               # "trace" (default), "sweep-up" or "sweep-down"
    stability = true             # default true
    [study.grid]                 # every combination (cartesian product), in this order
    "isolator.p" = [0.5, 1.0, 2.0]
    "isolator.q" = [0.5, 2.0]
    [study.cases.stiff]          # and/or named cases with their own values
    "isolator.stiffness" = 4.0e6

Every key is a config key ``section.key`` (as for ``hbcont folds --param``);
every case is validated before anything is computed.  Cases run through a
:class:`concurrent.futures.Executor`: a process pool of ``workers`` by default,
or any executor the caller passes (a thread pool, or a Dask client's
``client.get_executor()`` for a cluster).  A case whose continuation fails is
kept with ``status = "failed"``, its message and its partial branch; it never
stops the others.  Results go to HDF5 under ``/cases/<name>/``
(:func:`hbcont.io.hdf5.save_study`, design.md section 4.3).

``spec`` reads and validates study files, ``run`` runs the cases, ``result`` holds
the plain result types (which :mod:`hbcont.io.hdf5` stores without importing the rest).
"""
from .result import CaseResult, StudyResult
from .run import run_case, run_study, study
from .spec import TASKS, StudySpec, parse_study

__all__ = ["StudySpec", "CaseResult", "StudyResult", "parse_study", "run_case", "run_study", "study", "TASKS"]
