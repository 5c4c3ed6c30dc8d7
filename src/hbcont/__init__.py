"""hbcont: harmonic balance, continuation, stability and power flow for nonlinear vibration.

The public API (design.md section 4.4)::

    import hbcont
    branch = hbcont.trace("paper.toml", harmonics=7)
    hbcont.save(branch, "out.h5"); same = hbcont.load("out.h5")
    up = hbcont.sweep("paper.toml", direction="up", step=0.005)

``import hbcont`` does not import matplotlib or h5py; ``save``/``load`` import
h5py when called.
"""
from ._version import __version__  # noqa: E402

from .branch import Branch  # noqa: E402
from .table import Table  # noqa: E402
from .config import Config, load_config  # noqa: E402
from .errors import ConvergenceError, InputError, Termination  # noqa: E402
from .progress import Progress  # noqa: E402
from .problem import MDOFSystem, System, build_model, build_system  # noqa: E402
from .analyses.compare import compare  # noqa: E402
from .analyses.fold_curves import fold_curves  # noqa: E402
from .analyses.orbit import orbit, orbits  # noqa: E402
from .analyses.point import solve  # noqa: E402
from .analyses.resume import resume  # noqa: E402
from .analyses.sweep import sweep  # noqa: E402
from .analyses.landings import landings  # noqa: E402
from .analyses.period_branches import period_branches  # noqa: E402
from .analyses.switch import switch  # noqa: E402
from .analyses.timesim import ramp, timesim  # noqa: E402
from .analyses.trace import trace  # noqa: E402


def save(branches, path, *, config_text=None, append=False):
    """Write one branch or a list/dict of branches to an HDF5 file (atomically).

    A thin wrapper around :func:`hbcont.io.hdf5.save` that imports h5py only
    when called.

    Parameters
    ----------
    branches : Branch, list of Branch or dict name -> Branch
        The branches to store, each under ``/branches/<name>``.
    path : str or Path
        The file to write (e.g. ``"out.h5"``); missing parent folders are created.
    config_text : str, optional
        TOML text stored as the file's root ``config`` attribute (default: the
        ``config`` attribute of the first branch that has one).
    append : bool
        Keep the branches already in ``path`` (one of the same name is
        replaced); default False overwrites the file.

    Returns
    -------
    Path
        The path written.

    Raises
    ------
    InputError
        A branch name that is not a valid group name, or ``path`` is a directory.
    FileFormatError
        ``append=True`` and ``path`` exists but is not an hbcont file.

    Examples
    --------
    >>> import os, tempfile
    >>> import hbcont
    >>> b = hbcont.trace("studies/examples/duffing.toml", harmonics=1, stability=False)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     path = hbcont.save(b, os.path.join(d, "duffing.h5"))
    ...     same = hbcont.load(path)
    >>> same.name, len(same) == len(b), same.termination.value
    ('continuation', True, 'reached-end')
    """
    from .io.hdf5 import save as _save
    return _save(branches, path, config_text=config_text, append=append)


def load(path, name=None):
    """Read one branch from an hbcont HDF5 file (see :func:`hbcont.io.hdf5.load`).

    Parameters
    ----------
    path : str or Path
        An hbcont HDF5 file (written by :func:`save` or the ``hbcont`` command).
    name : str, optional
        The branch to read.  Default: the first branch of kind
        ``"continuation"``, else the first branch of the file.

    Returns
    -------
    Branch
        With its stored ``config`` in ``attrs`` (the file's root ``config`` when
        the branch has none of its own).

    Raises
    ------
    FileFormatError
        Not an hbcont file, an unsupported schema version, a malformed branch, or
        a file without branches.
    InputError
        ``name`` is not a branch of the file.

    Examples
    --------
    See :func:`save`.
    """
    from .io.hdf5 import load as _load
    return _load(path, name)


def study(source, *, executor=None, client=None, workers=None, should_stop=None, resume=None, on_case=None,
          progress=None):
    """Run a parameter study (a grid of config variants), in parallel; see :mod:`hbcont.parametric`.

    Parameters
    ----------
    source : path, dict or StudySpec
        A study file (a config plus a ``[study]`` table), its parsed dict, or a
        :class:`~hbcont.parametric.spec.StudySpec`.
    executor : concurrent.futures.Executor, optional
        Runs the cases (used, not shut down): e.g. a thread pool or a Dask
        client's ``client.get_executor()``.  Default: a process pool of ``workers``.
    client : dask.distributed.Client, optional
        Run the cases on this Dask cluster (``pip install "hbcont[dask]"``); a case whose
        worker dies is run again on another worker (docs/usage.md, "Studies on a cluster").
    workers : int, optional
        Worker processes of the default pool (default: the CPU count, at most the
        number of cases); 1 runs the cases one after the other in this process.
    should_stop : callable, optional
        ``should_stop() -> bool``, polled between cases (and inside each case with
        ``workers=1``); True ends the study early with ``interrupted = True``.
    resume : StudyResult or path, optional
        An earlier result of the same study, or the path of its HDF5 file: its
        ``"done"`` cases whose config is unchanged are kept and not run again.
    on_case : callable, optional
        ``on_case(case_result)``, called as each case finishes.
    progress : callable, optional
        ``progress(Progress)`` as each case finishes (:mod:`hbcont.progress`).

    Returns
    -------
    StudyResult
        The cases (name -> :class:`~hbcont.parametric.result.CaseResult`) in
        study order; a numerically failed case has ``status = "failed"``.

    Raises
    ------
    InputError
        An invalid study file or case config (before anything runs).

    Examples
    --------
    >>> import hbcont
    >>> spec = {"model": "duffing", "duffing": {"damping": 0.04, "cubic": 1.0, "force": 0.3},
    ...         "analysis": {"harmonics": 1, "omega_min": 0.5, "omega_max": 3.0},
    ...         "study": {"stability": False, "grid": {"duffing.damping": [0.04, 0.4]}}}
    >>> res = hbcont.study(spec, workers=1)
    >>> res.done
    ['damping=0.04', 'damping=0.4']
    >>> [len(c.branches[0].folds) for c in res.cases.values()]
    [2, 0]
    """
    from .parametric.result import StudyResult
    from .parametric.run import study as _study
    if resume is not None and not isinstance(resume, StudyResult):
        resume = load_study(resume)
    return _study(source, executor=executor, client=client, workers=workers, should_stop=should_stop,
                  resume=resume, on_case=on_case, progress=progress)


def save_study(result, path):
    """Write a study's cases to HDF5 under ``/cases/<name>/`` (atomically).

    Parameters
    ----------
    result : StudyResult
        What :func:`study` returned (or :func:`load_study` read).
    path : str or Path
        The file to write (replaced if it exists).

    Returns
    -------
    Path
        The path written.

    Raises
    ------
    InputError
        A case or branch name that is not a valid group name.
    """
    from .io.study_file import save_study as _save_study
    return _save_study(result, path)


def load_study(path):
    """Read a study file back (see :func:`hbcont.io.hdf5.load_study`).

    Parameters
    ----------
    path : str or Path
        A file written by :func:`save_study` or ``hbcont study``.

    Returns
    -------
    StudyResult
        The stored cases in file order.

    Raises
    ------
    FileFormatError
        Not an hbcont file, or not a study file (no ``/cases`` group).
    """
    from .io.study_file import load_study as _load_study
    return _load_study(path)


def load_all(path):
    """Read every branch of an hbcont HDF5 file as a dict name -> Branch.

    Parameters
    ----------
    path : str or Path
        An hbcont HDF5 file.

    Returns
    -------
    dict
        Branch name -> :class:`~hbcont.branch.Branch`, in file order.

    Raises
    ------
    FileFormatError
        Not an hbcont file, an unsupported schema version or a malformed branch.
    """
    from .io.hdf5 import load_all as _load_all
    return _load_all(path)


__all__ = ["Branch", "Table", "Config", "load_config", "ConvergenceError", "InputError", "Termination", "Progress", "System",
           "MDOFSystem",
           "build_model", "build_system", "compare", "orbit", "orbits", "switch", "landings", "period_branches", "fold_curves", "ramp", "timesim", "resume", "solve", "sweep", "trace", "save", "load", "load_all", "study", "save_study", "load_study", "__version__"]
