"""HDF5 storage of branches (layout: ``docs/hdf5.md``, design.md section 4.3).

Files are written atomically and safely (:mod:`hbcont.io.safe_write`): everything
goes to an exclusive temporary file in the target's directory, which is flushed,
synced and then renamed over the target, so an interrupted or killed run leaves
either the old file or the new one, never a corrupt one; appending happens under
the output's lock.  Only plain numeric and string data are stored; no pickles.
Files are read through the validating reader (:mod:`hbcont.io.validate`,
:mod:`hbcont.io.reader`): a file that breaks the schema is refused before its data
is read.
"""
from __future__ import annotations

import datetime as _dt
import json
from pathlib import Path

import h5py
import numpy as np

from .._version import __version__
from ..branch import Branch, validate_name
from ..checks import path_like
from ..errors import FileFormatError, InputError
from .reader import read_branches
from .safe_write import existing_kind, locked, write_atomically
from .schema import ROOT_ATTRS, SCALAR, SCHEMA_VERSION, TABLES as _TABLES
from .validate import CheckedFile

_STR = h5py.string_dtype()


def _as_dict(branches) -> dict:
    if isinstance(branches, Branch):
        return {branches.name: branches}
    if isinstance(branches, dict):
        items = dict(branches)
    elif isinstance(branches, (list, tuple)):
        items = {}
        for b in branches:
            if not isinstance(b, Branch):
                raise InputError("branches", type(b).__name__, "pass Branch objects")
            items[b.name] = b
    else:
        raise InputError("branches", type(branches).__name__, "pass a Branch, a list of them or a dict name -> Branch")
    for b in items.values():
        if not isinstance(b, Branch):
            raise InputError("branches", type(b).__name__, "pass Branch objects")
    return items


def save(branches, path, *, config_text: str | None = None, append: bool = False) -> Path:
    """Write branches to ``path`` atomically.

    Parameters
    ----------
    branches : Branch, list of Branch or dict name -> Branch
        Each is stored under ``/branches/<name>`` (layout: ``docs/hdf5.md``).
    path : str or Path
        The file; missing parent folders are created.
    config_text : str, optional
        TOML text stored as the root ``config`` attribute (default: the
        ``config`` attribute of the first branch, if any).
    append : bool
        Keep the branches already in ``path`` (a branch of the same name is
        replaced).  The old file is untouched until the new one is complete.

    Returns
    -------
    Path
        The path written.

    Raises
    ------
    InputError
        A branch name that is not a valid group name, an item that is not a
        Branch, or ``path`` is a directory.
    FileFormatError
        ``append=True`` and ``path`` is not an hbcont file.

    Examples
    --------
    >>> import os, tempfile
    >>> import hbcont
    >>> from hbcont.io.hdf5 import file_info, load_all, save
    >>> up = hbcont.sweep("studies/examples/duffing.toml", "up", 0.05, harmonics=1, stability=False)
    >>> down = hbcont.sweep("studies/examples/duffing.toml", "down", 0.05, harmonics=1, stability=False)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     path = save([up, down], os.path.join(d, "sweeps.h5"))
    ...     back = load_all(path)
    ...     info = file_info(path)
    >>> list(back), info["schema_version"], bool((back["sweep-up"].omega == up.omega).all())
    (['sweep-up', 'sweep-down'], 1, True)
    >>> back["sweep-down"].jumps.cause.tolist()
    ['newton-failure']
    """
    items = _as_dict(branches)
    for name in items:
        validate_name(name)
    path = path_like("path", path)
    kind = existing_kind(path)
    if kind is not None:
        raise InputError("path", str(path), f"is {kind}; give a file name such as out.h5")
    if config_text is not None and not isinstance(config_text, str):
        raise InputError("config_text", type(config_text).__name__, "pass TOML text (a str) or None")
    if not isinstance(append, bool):
        raise InputError("append", append, "use True or False")

    def fill(f):
        text = config_text
        if text is None:
            text = next((b.attrs.get("config") for b in items.values() if b.attrs.get("config")), "")
        _root_attrs(f, text)
        group = f["branches"] if "branches" in f else f.create_group("branches", track_order=True)
        for name, b in items.items():
            if name in group:
                del group[name]
            write_branch(group.create_group(name), b)

    with locked(path):        # read-modify-write: a concurrent writer waits, and both keep their branches
        keep = append and path.exists()
        if keep:
            check_file(path)
        return write_atomically(path, fill, copy_from=path if keep else None)


def _root_attrs(f: h5py.File, config_text: str):
    f.attrs["hbcont_version"] = __version__
    f.attrs["schema_version"] = SCHEMA_VERSION
    now = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
    if "created" not in f.attrs:
        f.attrs["created"] = now
    f.attrs["modified"] = now
    if config_text or "config" not in f.attrs:
        f.attrs["config"] = config_text or ""


def _attr_value(v):
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (int, float, np.integer, np.floating, str)):
        return v
    return None


def write_branch(g: h5py.Group, b: Branch):
    """Write one branch into an (empty) group.

    Attributes that are plain scalars or strings become HDF5 attributes (the
    TOML ``config`` as a string), everything else goes to the JSON attribute
    ``json_attrs``; ``omega``, ``coefficients`` and the per-point arrays become
    datasets, the special-point tables subgroups of column datasets.

    Parameters
    ----------
    g : h5py.Group
        The branch's group (``/branches/<name>``).
    b : Branch
    """
    g.attrs["name"] = b.name
    g.attrs["kind"] = b.kind
    if b.termination is not None:
        g.attrs["termination"] = b.termination.value
    extra = {}
    for k, v in b.attrs.items():
        if k == "config":
            g.attrs["config"] = str(v)
            continue
        val = _attr_value(v)
        if val is None:
            extra[k] = v
        else:
            g.attrs[k] = val
    if extra:
        g.attrs["json_attrs"] = json.dumps(extra, default=_json_default)
    g.create_dataset("omega", data=np.asarray(b.omega, dtype=float))
    g.create_dataset("coefficients", data=np.asarray(b.coefficients, dtype=float))
    for k, v in b.arrays.items():
        if v is None:
            continue
        arr = np.asarray(v)
        g.create_dataset(k, data=arr)
    for t in _TABLES:
        table = getattr(b, t)
        tg = g.create_group(t)
        for col, arr in table.columns.items():
            if arr.dtype == object or arr.dtype.kind in "US":
                tg.create_dataset(col, data=np.array([str(s) for s in arr], dtype=object), dtype=_STR)
            else:
                tg.create_dataset(col, data=arr)


def _json_default(o):
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, (np.integer, np.floating)):
        return o.item()
    return str(o)


def check_file(path) -> Path:
    """Check that ``path`` is an hbcont file results can be added to (root, ``/branches`` and its groups).

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    Path

    Raises
    ------
    FileFormatError
        Not an hbcont file, or one that breaks the schema.
    """
    with CheckedFile(path) as cf:
        for name in cf.names(cf.branches, "/branches"):
            cf.member(cf.branches, name, "group", f"/branches/{name}")
    return cf.path


def load_all(path) -> dict:
    """Every branch in ``path``, in file order.

    Parameters
    ----------
    path : str or Path
        An hbcont HDF5 file.

    Returns
    -------
    dict
        Branch name -> Branch; a branch without its own ``config`` attribute gets
        the file's root ``config``.

    Raises
    ------
    FileFormatError
        Not an hbcont file, an unsupported schema version, or a malformed branch.
    """
    return load_branches(path)


def load_branches(path, need=None) -> dict:
    """Every branch in ``path``, reading only the per-point datasets in ``need`` (default: all).

    Parameters
    ----------
    path : str or Path
    need : collection of str, optional
        See :func:`hbcont.io.reader.read_branch` (``hbcont info`` passes its summary datasets).

    Returns
    -------
    dict
        Branch name -> Branch.

    Raises
    ------
    FileFormatError
        Not an hbcont file, or one that breaks the schema.
    """
    with CheckedFile(path) as cf:
        root_config = cf.attr(cf.root, "config", ROOT_ATTRS["config"], "/", default="")
        return read_branches(cf, cf.branches, "/branches", root_config, need)


def load(path, name: str | None = None) -> Branch:
    """One branch from ``path``: the named one, else the first continuation branch, else the first branch.

    Parameters
    ----------
    path : str or Path
        An hbcont HDF5 file.
    name : str, optional
        The branch to read.

    Returns
    -------
    Branch

    Raises
    ------
    FileFormatError
        Not an hbcont file, or a file without branches.
    InputError
        ``name`` is not a branch of the file.
    """
    if name is not None and not isinstance(name, str):
        raise InputError("name", type(name).__name__, "give a branch name (a str) or None")
    branches = load_all(path)
    if not branches:
        raise FileFormatError("file", str(path), "the file holds no branches")
    if name is not None:
        if name not in branches:
            raise InputError("name", name, f"the file holds branches {list(branches)}")
        return branches[name]
    for b in branches.values():
        if b.kind == "continuation":
            return b
    return next(iter(branches.values()))


def file_info(path) -> dict:
    """Root attributes of an hbcont file (for ``hbcont info``).

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    dict
        ``hbcont_version``, ``schema_version``, ``created``, ``modified`` (and
        ``kind`` for a study file); the root ``config`` is left out.

    Raises
    ------
    FileFormatError
        Not an hbcont file.
    """
    with CheckedFile(path) as cf:
        return {k: cf.attr(cf.root, k, ROOT_ATTRS.get(k, SCALAR), "/") for k in cf.attr_names(cf.root, "/") if k != "config"}


