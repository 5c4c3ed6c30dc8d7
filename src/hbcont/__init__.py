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

from .branch import Branch, Table  # noqa: E402
from .config import Config, load_config  # noqa: E402
from .errors import ConvergenceError, InputError, Termination  # noqa: E402
from .problem import System, build_model, build_system  # noqa: E402
from .analyses.compare import compare  # noqa: E402
from .analyses.fold_curves import fold_curves  # noqa: E402
from .analyses.point import solve  # noqa: E402
from .analyses.resume import resume  # noqa: E402
from .analyses.sweep import sweep  # noqa: E402
from .analyses.switch import switch  # noqa: E402
from .analyses.timesim import ramp, timesim  # noqa: E402
from .analyses.trace import trace  # noqa: E402


def save(branches, path, *, config_text=None, append=False):
    """Write one branch or a list/dict of branches to HDF5 (atomically)."""
    from .io.hdf5 import save as _save
    return _save(branches, path, config_text=config_text, append=append)


def load(path, name=None):
    """Read a branch from an hbcont HDF5 file (see :func:`hbcont.io.hdf5.load`)."""
    from .io.hdf5 import load as _load
    return _load(path, name)


def study(source, *, executor=None, workers=None, should_stop=None, resume=None, on_case=None):
    """Run a parameter study (a grid of config variants) in parallel; see :mod:`hbcont.parametric`.

    ``resume``: an earlier :class:`~hbcont.parametric.result.StudyResult` or the path of its HDF5 file.
    """
    from .parametric.result import StudyResult
    from .parametric.run import study as _study
    if resume is not None and not isinstance(resume, StudyResult):
        resume = load_study(resume)
    return _study(source, executor=executor, workers=workers, should_stop=should_stop, resume=resume,
                  on_case=on_case)


def save_study(result, path):
    """Write a study's cases to HDF5 under ``/cases/<name>/`` (atomically)."""
    from .io.hdf5 import save_study as _save_study
    return _save_study(result, path)


def load_study(path):
    """Read a study file back (see :func:`hbcont.io.hdf5.load_study`)."""
    from .io.hdf5 import load_study as _load_study
    return _load_study(path)


def load_all(path):
    """Read every branch of an hbcont HDF5 file as a dict name -> Branch."""
    from .io.hdf5 import load_all as _load_all
    return _load_all(path)


__all__ = ["Branch", "Table", "Config", "load_config", "ConvergenceError", "InputError", "Termination", "System",
           "build_model", "build_system", "compare", "switch", "fold_curves", "ramp", "timesim", "resume", "solve", "sweep", "trace", "save", "load", "load_all", "study", "save_study", "load_study", "__version__"]
