"""Running a study: every case traced (or swept) through a concurrent.futures executor.

Cases run in a process pool of ``workers`` by default, one after the other in this
process with ``workers = 1``, through any :class:`concurrent.futures.Executor` the
caller passes (a thread pool), or on a Dask cluster (``client=``, a
``dask.distributed.Client``; this module never imports dask).  A case
that fails numerically is kept with ``status = "failed"``, its message and its partial
branch; it never stops the others.
"""
from __future__ import annotations

import concurrent.futures as cf
import logging
import os
import time

from ..analyses.sweep import sweep
from ..analyses.trace import trace
from ..config import config_from_text
from ..errors import ConvergenceError, InputError, Termination
from .result import CaseResult, StudyResult
from ..progress import report
from .spec import StudySpec, parse_study

log = logging.getLogger(__name__)


def run_case(name: str, config_text: str, task: str = "trace", stability: bool = True,
             overrides: dict | None = None, should_stop=None) -> CaseResult:
    """Run one case from its config text (a top-level function, so that process pools can pickle it).

    Never raises for a numerical failure or invalid input: the case comes back
    ``"failed"`` with the message and the partial branch.  A ``should_stop`` that
    fires leaves a branch ending in ``user-stop``.

    Parameters
    ----------
    name : str
        The case name.
    config_text : str
        Its TOML config.
    task : str
        ``"trace"`` (default), ``"sweep-up"`` or ``"sweep-down"``.
    stability : bool
        Compute stability along the branch (default True).
    overrides : dict, optional
        The case's study values (stored with the result).
    should_stop : callable, optional
        Polled by the trace or sweep.

    Returns
    -------
    CaseResult
    """
    t0 = time.perf_counter()
    try:
        cfg = config_from_text(config_text, f"case {name}")
        if task == "trace":
            b = trace(cfg, stability=stability, raise_on_failure=False, should_stop=should_stop)
        else:
            b = sweep(cfg, task.split("-")[1], stability=stability, raise_on_failure=False,
                          should_stop=should_stop)
        status = "done" if b.success else "failed"
        error = "" if b.success else str(b.attrs.get("message", b.termination.value))
        branches = [b]
    except (ConvergenceError, InputError, ValueError, ArithmeticError, MemoryError) as exc:
        status, error, branches = "failed", f"{type(exc).__name__}: {exc}", []
        partial = getattr(exc, "partial", None)
        if partial is not None and len(partial):
            branches = [partial]
    return CaseResult(name, config_text, status, error, branches, dict(overrides or {}),
                      time.perf_counter() - t0)


def run_study(spec: StudySpec, *, executor: cf.Executor | None = None, client=None, workers: int | None = None,
              should_stop=None, skip=(), on_case=None, poll: float = 0.2, progress=None) -> StudyResult:
    """Run the cases of ``spec`` that are not in ``skip``.

    When ``should_stop()`` becomes true, no new case starts; with a pool,
    running cases are abandoned (their processes terminated when the pool is
    ours); the result lists the cases not finished in ``missing`` and has
    ``interrupted = True``.

    Parameters
    ----------
    spec : StudySpec
    executor : concurrent.futures.Executor, optional
        Runs the cases (used, not shut down).  Default: a process pool of ``workers``.
    client : dask.distributed.Client, optional
        Run the cases on this Dask cluster (through ``client.get_executor()``); instead of ``executor``.
        Each case travels as its config text and comes back as a :class:`CaseResult`; a case whose
        worker dies is run again on another worker by the scheduler (up to Dask's
        ``distributed.scheduler.allowed-failures``, then it fails with ``KilledWorker``).
    workers : int, optional
        Pool size (default: the CPU count, at most the number of cases); with 1
        and no executor the cases run one after the other in this process.
    should_stop : callable, optional
        ``should_stop() -> bool``.
    skip : collection of str
        Case names not to run.
    on_case : callable, optional
        ``on_case(case_result)``, called as each case finishes (the CLI saves the file there).
    poll : float
        Seconds between checks of ``should_stop`` while a pool runs (default 0.2).
    progress : callable, optional
        ``progress(Progress)`` as each case finishes (task ``"study"``: cases done of those to
        run, the case's name; :mod:`hbcont.progress`).

    Returns
    -------
    StudyResult
        The finished cases in study order.

    Raises
    ------
    InputError
        For ``workers`` that is not an integer >= 1, or both ``executor`` and ``client``.
    """
    todo = [n for n in spec.cases if n not in set(skip)]
    results = {}
    if workers is not None and (not isinstance(workers, int) or isinstance(workers, bool) or workers < 1):
        raise InputError("workers", workers, "use an integer >= 1")
    if client is not None:
        if executor is not None:
            raise InputError("client", type(client).__name__, "pass either executor or client, not both")
        executor = client.get_executor()

    def finish(res):
        results[res.name] = res
        log.info("case %s: %s in %.2f s%s", res.name, res.status, res.seconds, f" ({res.error})" if res.error else "")
        report(progress, "study", len(results), total=len(todo), detail=f"{res.name}: {res.status}")
        if on_case is not None:
            on_case(res)

    nworkers = workers or min(os.cpu_count() or 1, max(len(todo), 1))
    if executor is None and nworkers == 1:
        interrupted = _run_here(spec, todo, should_stop, finish)
    else:
        own = executor is None
        pool = cf.ProcessPoolExecutor(max_workers=nworkers, initializer=_worker_init) if own else executor
        interrupted = False
        try:
            interrupted = _run_pool(pool, spec, todo, should_stop, finish, poll)
        finally:
            if own:
                if interrupted:
                    _terminate(pool)
                pool.shutdown(wait=not interrupted, cancel_futures=True)
    ordered = {n: results[n] for n in spec.cases if n in results}
    missing = [n for n in todo if n not in results]
    return StudyResult(ordered, spec.text, missing, interrupted)


def _run_here(spec, todo, should_stop, finish) -> bool:
    """The cases one after the other in this process; True when interrupted."""
    for name in todo:
        if should_stop is not None and should_stop():
            return True
        try:
            res = run_case(name, spec.cases[name].text, spec.task, spec.stability, spec.overrides[name],
                           should_stop=should_stop)
        except Exception as exc:  # noqa: BLE001  (as in a pool: the case fails, the study goes on)
            res = CaseResult(name, spec.cases[name].text, "failed", f"{type(exc).__name__}: {exc}",
                             overrides=dict(spec.overrides[name]))
        if res.branches and res.branches[0].termination is Termination.USER_STOP:
            return True  # stopped inside this case: not a result, run again on resume
        finish(res)
    return False


def _run_pool(pool, spec, todo, should_stop, finish, poll) -> bool:
    """The cases through an executor, each finished one handed to ``finish``; True when interrupted."""
    futures = {pool.submit(run_case, n, spec.cases[n].text, spec.task, spec.stability,
                           spec.overrides[n]): n for n in todo}
    pending = set(futures)
    while pending:
        done, pending = cf.wait(pending, timeout=poll, return_when=cf.FIRST_COMPLETED)
        for fut in done:
            finish(_result_of(fut, futures[fut], spec))
        if pending and should_stop is not None and should_stop():
            for fut in pending:
                fut.cancel()
            return True
    return False


def study(source, *, executor: cf.Executor | None = None, client=None, workers: int | None = None, should_stop=None,
          resume=None, on_case=None, progress=None) -> StudyResult:
    """Parse and run a study (see the module docstring); the Python face of ``hbcont study``.

    Parameters
    ----------
    source : path, dict or StudySpec
        A study file, its parsed dict, or a parsed spec.
    executor, client, workers, should_stop, on_case, progress
        As for :func:`run_study`.
    resume : StudyResult, optional
        An earlier result of the same study (:func:`hbcont.load_study` reads one
        from its file): its ``"done"`` cases whose config is unchanged are kept
        and not run again; failed and missing ones are run.

    Returns
    -------
    StudyResult
        Kept and new cases, in study order.

    Raises
    ------
    InputError
        An invalid study (:func:`parse_study`), or ``resume`` that is not a StudyResult.
    """
    spec = source if isinstance(source, StudySpec) else parse_study(source)
    kept = {}
    if resume is not None:
        if not isinstance(resume, StudyResult):
            raise InputError("resume", type(resume).__name__, "pass a StudyResult (hbcont.load_study(path))")
        kept = {n: c for n, c in resume.cases.items() if c.status == "done" and n in spec.cases
                and c.config_text == spec.cases[n].text}
    res = run_study(spec, executor=executor, client=client, workers=workers, should_stop=should_stop, skip=kept,
                    on_case=on_case, progress=progress)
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


__all__ = ["run_case", "run_study", "study"]
