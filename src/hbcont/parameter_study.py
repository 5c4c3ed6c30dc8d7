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
"""
from __future__ import annotations

import concurrent.futures as cf
import itertools
import os
import time
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from .config import Config, load_config, parse_config
from .errors import ConvergenceError, InputError

TASKS = ("trace", "sweep-up", "sweep-down")
_STUDY_KEYS = ("base", "task", "stability", "grid", "cases")


@dataclass
class StudySpec:
    """A validated study: the case configs (name -> Config, in run order) and what to run."""

    cases: dict
    overrides: dict
    task: str = "trace"
    stability: bool = True
    text: str = ""
    source: str = "<dict>"


@dataclass
class CaseResult:
    """One case: its config text, ``status`` ("done" or "failed"), the error message and its branches."""

    name: str
    config_text: str
    status: str
    error: str = ""
    branches: list = field(default_factory=list)
    overrides: dict = field(default_factory=dict)
    seconds: float = 0.0


@dataclass
class StudyResult:
    """Finished cases (name -> CaseResult) of a study; ``missing`` lists cases not run (interrupted)."""

    cases: dict
    text: str = ""
    missing: list = field(default_factory=list)
    interrupted: bool = False

    @property
    def failed(self) -> list:
        return [n for n, c in self.cases.items() if c.status != "done"]

    @property
    def done(self) -> list:
        return [n for n, c in self.cases.items() if c.status == "done"]


def _value_text(v) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def _case_names(keys, combos) -> list:
    """Readable names: ``p=0.5,q=2`` (the key's last part, or the whole key where two would clash)."""
    short = [k.rpartition(".")[2] for k in keys]
    labels = [k if short.count(s) > 1 else s for k, s in zip(keys, short)]
    return [",".join(f"{lab}={_value_text(v)}" for lab, v in zip(labels, combo)) for combo in combos]


def parse_study(source) -> StudySpec:
    """Read and validate a study file (path) or dict; every case config is built and checked here."""
    path = None
    if isinstance(source, dict):
        data, text, where = dict(source), "", "<dict>"
    elif isinstance(source, (str, Path)):
        path = Path(source)
        if not path.is_file():
            raise InputError("study", str(source), "no such file; give the path of a study TOML file")
        text = path.read_text(encoding="utf-8")
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise InputError("study", str(path), f"TOML syntax error: {exc}") from None
        where = str(path)
    else:
        raise InputError("study", type(source).__name__, "give a path to a study TOML file or a dict")
    spec = data.pop("study", None)
    if not isinstance(spec, dict):
        raise InputError("study", "missing", "a study file needs a [study] table (see docs/usage.md, studies)")
    for k in spec:
        if k not in _STUDY_KEYS:
            raise InputError(f"study.{k}", spec[k], f"unknown key; the [study] table takes {list(_STUDY_KEYS)}")
    task = spec.get("task", "trace")
    if task not in TASKS:
        raise InputError("study.task", task, f"use one of {list(TASKS)}")
    stability = spec.get("stability", True)
    if not isinstance(stability, bool):
        raise InputError("study.stability", stability, "use true or false")
    base = _base_config(spec.get("base"), data, path)
    grid = spec.get("grid", {})
    named = spec.get("cases", {})
    if not isinstance(grid, dict):
        raise InputError("study.grid", grid, 'use a table of "section.key" = [values]')
    if not isinstance(named, dict) or not all(isinstance(v, dict) for v in named.values()):
        raise InputError("study.cases", named, 'use tables [study.cases.NAME] of "section.key" = value')
    for k, values in grid.items():
        if not isinstance(values, list) or not values:
            raise InputError(f"study.grid.{k}", values, "use a non-empty list of values")
    overrides = {}
    if grid:
        keys = list(grid)
        combos = list(itertools.product(*(grid[k] for k in keys)))
        for name, combo in zip(_case_names(keys, combos), combos):
            overrides[name] = dict(zip(keys, combo))
    for name, values in named.items():
        if name in overrides:
            raise InputError(f"study.cases.{name}", "duplicate", "a named case has the name of a grid case")
        overrides[name] = dict(values)
    if not overrides:
        overrides["base"] = {}
    cases = {}
    for name, values in overrides.items():
        if not name or "/" in name or name.startswith("."):
            raise InputError(f"study.cases.{name}", name, "use a case name without '/' that does not start with '.'")
        cfg = base
        for key, value in values.items():
            try:
                cfg = cfg.set_value(key, value)
            except InputError as exc:
                raise InputError(f"study case {name!r}: {exc.field}", exc.value, exc.allowed) from None
        cases[name] = cfg
    return StudySpec(cases, overrides, task, stability, text, where)


def _base_config(base, inline: dict, path) -> Config:
    if base is None:
        return parse_config(inline, source=str(path or "<dict>"))
    if not isinstance(base, str):
        raise InputError("study.base", base, "give the path of a config TOML file")
    where = (path.parent / base) if path is not None and not Path(base).is_absolute() else Path(base)
    cfg = load_config(where)
    for section, table in inline.items():  # inline sections refine the base config
        if not isinstance(table, dict):
            raise InputError(section, table, "next to study.base only [section] tables may refine the base config")
        for key, value in table.items():
            cfg = cfg.set_value(f"{section}.{key}", value)
    return cfg


def run_case(name: str, config_text: str, task: str = "trace", stability: bool = True,
             overrides: dict | None = None, should_stop=None) -> CaseResult:
    """Run one case from its config text (a top-level function, so that process pools can pickle it).

    Never raises for a numerical failure: the case comes back ``"failed"`` with the message and
    the partial branch.  A ``should_stop`` that fires leaves a branch ending in ``user-stop``.
    """
    from . import api
    from .config import config_from_text

    t0 = time.perf_counter()
    try:
        cfg = config_from_text(config_text, f"case {name}")
        if task == "trace":
            b = api.trace(cfg, stability=stability, raise_on_failure=False, should_stop=should_stop)
        else:
            b = api.sweep(cfg, task.split("-")[1], stability=stability, raise_on_failure=False,
                          should_stop=should_stop)
        status = "done" if b.success else "failed"
        error = "" if b.success else str(b.attrs.get("message", b.termination))
        branches = [b]
    except (ConvergenceError, InputError, ValueError, ArithmeticError, MemoryError) as exc:
        status, error, branches = "failed", f"{type(exc).__name__}: {exc}", []
        partial = getattr(exc, "partial", None)
        if partial is not None and len(partial):
            branches = [partial]
    return CaseResult(name, config_text, status, error, branches, dict(overrides or {}),
                      time.perf_counter() - t0)


def run_study(spec: StudySpec, *, executor: cf.Executor | None = None, workers: int | None = None,
              should_stop=None, skip=(), on_case=None, poll: float = 0.2) -> StudyResult:
    """Run the cases of ``spec`` that are not in ``skip``.

    ``executor``: any :class:`concurrent.futures.Executor` (used, not shut down); otherwise a
    process pool of ``workers`` (default: the CPU count, at most the number of cases), or the
    cases run one after the other in this process when ``workers == 1``.  ``on_case(result)``
    is called as each case finishes (the CLI saves the file there).  When ``should_stop()``
    becomes true, no new case starts; with a pool, running cases are abandoned (their
    processes terminated when the pool is ours); the result lists the cases not finished
    in ``missing`` and has ``interrupted = True``.
    """
    todo = [n for n in spec.cases if n not in set(skip)]
    results, interrupted = {}, False
    if workers is not None and (not isinstance(workers, int) or isinstance(workers, bool) or workers < 1):
        raise InputError("workers", workers, "use an integer >= 1")

    def finish(res):
        results[res.name] = res
        if on_case is not None:
            on_case(res)

    nworkers = workers or min(os.cpu_count() or 1, max(len(todo), 1))
    if executor is None and nworkers == 1:
        for name in todo:
            if should_stop is not None and should_stop():
                interrupted = True
                break
            try:
                res = run_case(name, spec.cases[name].text, spec.task, spec.stability, spec.overrides[name],
                               should_stop=should_stop)
            except Exception as exc:  # noqa: BLE001  (as in a pool: the case fails, the study goes on)
                res = CaseResult(name, spec.cases[name].text, "failed", f"{type(exc).__name__}: {exc}",
                                 overrides=dict(spec.overrides[name]))
            if res.branches and res.branches[0].termination == "user-stop":
                interrupted = True  # stopped inside this case: not a result, run again on resume
                break
            finish(res)
    else:
        own = executor is None
        pool = cf.ProcessPoolExecutor(max_workers=nworkers, initializer=_worker_init) if own else executor
        try:
            futures = {pool.submit(run_case, n, spec.cases[n].text, spec.task, spec.stability,
                                   spec.overrides[n]): n for n in todo}
            pending = set(futures)
            while pending:
                done, pending = cf.wait(pending, timeout=poll, return_when=cf.FIRST_COMPLETED)
                for fut in done:
                    finish(_result_of(fut, futures[fut], spec))
                if pending and should_stop is not None and should_stop():
                    interrupted = True
                    for fut in pending:
                        fut.cancel()
                    break
        finally:
            if own:
                if interrupted:
                    _terminate(pool)
                pool.shutdown(wait=not interrupted, cancel_futures=True)
    ordered = {n: results[n] for n in spec.cases if n in results}
    missing = [n for n in todo if n not in results]
    return StudyResult(ordered, spec.text, missing, interrupted)


def study(source, *, executor: cf.Executor | None = None, workers: int | None = None, should_stop=None,
          resume=None, on_case=None) -> StudyResult:
    """Parse and run a study (see the module docstring); the Python face of ``hbcont study``.

    ``resume``: an earlier :class:`StudyResult` (or the path of its HDF5 file) of the same
    study: its ``"done"`` cases are kept and not run again; failed and missing ones are run.
    """
    spec = source if isinstance(source, StudySpec) else parse_study(source)
    kept = {}
    if resume is not None:
        if not isinstance(resume, StudyResult):
            from .io.hdf5 import load_study
            resume = load_study(resume)
        kept = {n: c for n, c in resume.cases.items() if c.status == "done" and n in spec.cases
                and c.config_text == spec.cases[n].text}
    res = run_study(spec, executor=executor, workers=workers, should_stop=should_stop, skip=kept, on_case=on_case)
    merged = {n: (kept.get(n) or res.cases.get(n)) for n in spec.cases if n in kept or n in res.cases}
    return StudyResult(merged, spec.text, res.missing, res.interrupted)


def _result_of(fut, name, spec) -> CaseResult:
    """The case's result; an exception that escaped the worker (a crash, a lost worker) fails the case."""
    try:
        return fut.result()
    except Exception as exc:  # noqa: BLE001  (reported as the case's error, the study goes on)
        return CaseResult(name, spec.cases[name].text, "failed", f"{type(exc).__name__}: {exc}",
                          overrides=dict(spec.overrides[name]))


def _worker_init():
    """Worker processes leave SIGINT to the parent (a Ctrl-C reaches the whole process group), which
    stops the study and terminates them; a case is never recorded as failed because of it."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _terminate(pool):
    """Stop the worker processes of our own process pool (an interrupted study does not wait for them)."""
    for p in list(getattr(pool, "_processes", {}).values()):
        try:
            p.terminate()
        except (OSError, AttributeError):
            pass


__all__ = ["StudySpec", "CaseResult", "StudyResult", "parse_study", "run_case", "run_study", "study", "TASKS"]
