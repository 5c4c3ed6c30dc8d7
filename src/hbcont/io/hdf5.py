"""HDF5 storage of branches (layout: ``docs/hdf5.md``, design.md section 4.3).

Files are written atomically: everything goes to a temporary file in the
target's directory, which is flushed, synced and then renamed over the target
(``os.replace``), so an interrupted or killed run leaves either the old file or
the new one, never a corrupt one.  Only plain numeric and string data are
stored; no pickles.
"""
from __future__ import annotations

import datetime as _dt
import json
import os
import shutil
from pathlib import Path

import h5py
import numpy as np

from .._version import __version__
from ..branch import POINT_ARRAYS, Branch, validate_name
from ..errors import FileFormatError, InputError
from ..table import TABLES as _TABLES, Table

SCHEMA_VERSION = 1
_STR = h5py.string_dtype()


def _as_dict(branches) -> dict:
    if isinstance(branches, Branch):
        return {branches.name: branches}
    if isinstance(branches, dict):
        return dict(branches)
    out = {}
    for b in branches:
        if not isinstance(b, Branch):
            raise InputError("branches", type(b).__name__, "pass Branch objects")
        out[b.name] = b
    return out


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
    path = Path(path)
    if path.is_dir():
        raise InputError("path", str(path), "is a directory; give a file name such as out.h5")
    keep = append and path.exists()
    if keep:
        _check_file(path)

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

    return _write_atomically(path, fill, copy_from=path if keep else None)


def _root_attrs(f: h5py.File, config_text: str):
    f.attrs["hbcont_version"] = __version__
    f.attrs["schema_version"] = SCHEMA_VERSION
    now = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
    if "created" not in f.attrs:
        f.attrs["created"] = now
    f.attrs["modified"] = now
    if config_text or "config" not in f.attrs:
        f.attrs["config"] = config_text or ""


def _write_atomically(path: Path, fill, copy_from: Path | None = None) -> Path:
    """Build the file in a temporary sibling (a copy of ``copy_from`` if given) with ``fill(h5file)``,
    flush and fsync it, then rename it over ``path``: the old file stays intact until the new one is whole."""
    if path.is_dir():
        raise InputError("path", str(path), "is a directory; give a file name such as out.h5")
    if path.parent and not path.parent.exists():
        path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        if copy_from is not None:
            shutil.copyfile(copy_from, tmp)
        with h5py.File(tmp, "r+" if copy_from is not None else "w", track_order=True) as f:
            fill(f)
            f.flush()
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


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


def _check_file(path: Path) -> h5py.File:
    path = Path(path)
    if not path.is_file():
        raise FileFormatError("file", str(path), "no such file; give the path of an hbcont HDF5 file")
    try:
        f = h5py.File(path, "r")
    except OSError:
        raise FileFormatError("file", str(path), "not an HDF5 file (or it is damaged)") from None
    with f:
        version = f.attrs.get("schema_version")
        if version is None or "branches" not in f:
            raise FileFormatError("file", str(path), "not an hbcont file (no schema_version attribute or /branches group)")
        if not isinstance(f["branches"], h5py.Group):
            raise FileFormatError("/branches", "a dataset", "must be a group holding one group per branch")
        if np.ndim(version) != 0 or not np.issubdtype(np.asarray(version).dtype, np.integer):
            raise FileFormatError("schema_version", version, f"must be an integer from 1 to {SCHEMA_VERSION}")
        if not 1 <= int(version) <= SCHEMA_VERSION:
            raise FileFormatError("schema_version", int(version),
                                  f"this hbcont ({__version__}) reads schema versions 1..{SCHEMA_VERSION}; "
                                  f"upgrade hbcont for newer files")
    return path


def read_branch(g: h5py.Group, where: str = "") -> Branch:
    """Read one branch group, checking the datasets it must have.

    Parameters
    ----------
    g : h5py.Group
        A group written by :func:`write_branch`.
    where : str
        Its path in the file, for messages.

    Returns
    -------
    Branch

    Raises
    ------
    FileFormatError
        A missing or non-numeric ``omega``/``coefficients`` dataset, arrays of
        the wrong shape, an unknown termination, malformed ``json_attrs`` or
        table columns of different lengths.
    """
    for ds in ("omega", "coefficients"):
        if ds not in g:
            raise FileFormatError(f"{where}/{ds}", "missing", "every branch needs omega and coefficients datasets")
    for ds in ("omega", "coefficients"):
        if not isinstance(g[ds], h5py.Dataset) or not np.issubdtype(g[ds].dtype, np.number):
            raise FileFormatError(f"{where}/{ds}", "not numeric", "must be a numeric dataset")
    omega = g["omega"][()]
    coeffs = g["coefficients"][()]
    if omega.ndim != 1:
        raise FileFormatError(f"{where}/omega", f"shape {omega.shape}", "expected a 1-D array (n,)")
    if coeffs.ndim != 2 or coeffs.shape[0] != omega.shape[0]:
        raise FileFormatError(f"{where}/coefficients", f"shape {coeffs.shape}",
                              f"expected (n, m) with n = len(omega) = {omega.shape[0]}")
    arrays = {}
    for k in g:
        if k in ("omega", "coefficients") or k in _TABLES or not isinstance(g[k], h5py.Dataset):
            continue
        arr = g[k][()]
        if arr.shape[:1] != omega.shape:
            raise FileFormatError(f"{where}/{k}", f"shape {arr.shape}", f"expected first dimension {omega.shape[0]}")
        arrays[k] = arr
    attrs = {}
    for k, v in g.attrs.items():
        if k in ("name", "kind", "json_attrs"):
            continue
        attrs[k] = v.item() if hasattr(v, "item") else v
    if "json_attrs" in g.attrs:
        try:
            extra = json.loads(g.attrs["json_attrs"])
        except (TypeError, ValueError):
            raise FileFormatError(f"{where}.json_attrs", "not JSON", "must be a JSON object of attributes") from None
        if not isinstance(extra, dict):
            raise FileFormatError(f"{where}.json_attrs", type(extra).__name__, "must be a JSON object of attributes")
        attrs.update(extra)
    tables = {}
    for t in _TABLES:
        if t in g:
            cols = {}
            for col in g[t]:
                arr = g[t][col][()]
                if arr.dtype == object:
                    arr = np.array([s.decode() if isinstance(s, bytes) else s for s in arr], dtype=object)
                cols[col] = arr
            if cols:
                if len({len(np.atleast_1d(v)) for v in cols.values()}) > 1:
                    raise FileFormatError(f"{where}/{t}", {c: len(v) for c, v in cols.items()},
                                          "all columns of a table must have the same length")
                tables[t] = Table(**cols)
    name = g.attrs.get("name", Path(g.name).name)
    return Branch(name=str(name), kind=str(g.attrs.get("kind", "")), omega=omega, coefficients=coeffs,
                  arrays=arrays, attrs=attrs, **tables)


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
    path = _check_file(path)
    with h5py.File(path, "r") as f:
        root_config = f.attrs.get("config", "")
        out = {}
        for name in f["branches"]:
            b = read_branch(f["branches"][name], f"/branches/{name}")
            b.attrs.setdefault("config", root_config)
            out[name] = b
    return out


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
    path = _check_file(path)
    with h5py.File(path, "r") as f:
        return {k: (v.item() if hasattr(v, "item") else v) for k, v in f.attrs.items() if k != "config"}


