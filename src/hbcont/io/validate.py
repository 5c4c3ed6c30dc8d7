"""Validated access to an untrusted HDF5 file: links, attributes and datasets checked before data is read.

:class:`CheckedFile` opens a file (a regular file, an HDF5 file, an hbcont file of a
schema version this reader knows) and hands out its objects only through checks:

* :meth:`CheckedFile.member` follows hard links only: a soft link (dangling, looping or
  not) and an external link (to ``/etc/passwd``, to another HDF5 file) are refused, so
  nothing is ever read from outside the file;
* :meth:`CheckedFile.attr` checks an attribute's shape (a scalar), type and size
  (:mod:`hbcont.io.schema`) before reading it, decodes strings as strict UTF-8 and
  parses JSON with a size and depth limit;
* :meth:`CheckedFile.dataset` checks a dataset's data class, rank and length, and what
  reading it would allocate (against :data:`~hbcont.io.schema.MAX_DATASET_BYTES`, the
  bytes it occupies in the file and the compression ratio), before :meth:`CheckedFile.read`
  reads it.

Any violation raises :class:`~hbcont.errors.InvalidFileError`
(``FILE: not a valid hbcont file: <what, where>``).
"""
from __future__ import annotations

import os
import stat
from typing import NamedTuple

import h5py
import numpy as np

from .._version import __version__
from ..checks import path_like
from ..errors import FileFormatError, InvalidFileError, quote
from . import schema as S
from .attributes import AttributeReader, data_class as _data_class



class Data(NamedTuple):
    """A dataset checked by :meth:`CheckedFile.dataset`: its low-level id, dtype, shape and data class."""

    id: object
    dtype: np.dtype
    shape: tuple
    cls: str


def _accepts(wanted, got: str) -> bool:
    wanted = (wanted,) if isinstance(wanted, str) else tuple(wanted)
    return got in wanted or (got == S.INDEX_DATA and S.REAL_DATA in wanted)


class CheckedFile(AttributeReader):
    """An hbcont file opened for validated reading (a context manager).

    Parameters
    ----------
    path : str or Path
        The file.

    Raises
    ------
    FileFormatError
        No such file, not a regular file, not an HDF5 file, or not an hbcont file.
    InvalidFileError
        A root attribute breaks the schema, or the schema version is newer than this reader's.
    """

    def __init__(self, path):
        self.path = path_like("file", path)
        self.name = str(path)
        try:
            st = os.stat(self.path)
        except FileNotFoundError:
            raise FileFormatError("file", self.name, "no such file; give the path of an hbcont HDF5 file") from None
        except OSError as exc:
            raise FileFormatError("file", self.name, f"cannot be read ({exc.strerror})") from None
        if not stat.S_ISREG(st.st_mode):
            what = "a directory" if stat.S_ISDIR(st.st_mode) else "not a regular file (a FIFO, device or socket)"
            raise FileFormatError("file", self.name, f"is {what}; give the path of an hbcont HDF5 file")
        self.size = st.st_size
        try:
            self.f = h5py.File(self.path, "r")
        except OSError as exc:
            if isinstance(exc, PermissionError) or "ermission" in str(exc):
                raise FileFormatError("file", self.name, "cannot be read (permission denied)") from None
            raise FileFormatError("file", self.name, "not an HDF5 file (or it is damaged)") from None
        try:
            self._check_root()
        except BaseException:
            self.f.close()
            raise

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.f.close()

    def fail(self, what: str):
        """Raise :class:`InvalidFileError` for this file.

        Parameters
        ----------
        what : str
            What is wrong, and where.
        """
        raise InvalidFileError(self.name, what)

    # ------------------------------------------------------------ the root
    def _check_root(self):
        self.root = h5py.h5g.open(self.f.id, b"/")
        if not h5py.h5a.exists(self.root, b"schema_version") or self.link_type(self.root, "branches") is None:
            raise FileFormatError("file", self.name, "not an hbcont file (no schema_version attribute or /branches group)")
        version = self.attr(self.root, "schema_version", S.INT, "/")
        if not 1 <= version <= S.SCHEMA_VERSION:
            raise InvalidFileError(self.name, f"schema_version {version}: this hbcont ({__version__}) reads schema "
                                              f"versions 1..{S.SCHEMA_VERSION}; upgrade hbcont for newer files")
        self.branches = self.member(self.root, "branches", "group", "/branches")

    # ------------------------------------------------------------ links and members
    def link_type(self, group, name: str):
        """The link class of ``group/name`` ("hard", "soft", "external", "user") or None when absent.

        Parameters
        ----------
        group : h5py.h5g.GroupID
        name : str

        Returns
        -------
        str or None
        """
        try:
            info = group.links.get_info(name.encode("utf-8", "surrogateescape"))
        except (KeyError, RuntimeError):      # h5py raises RuntimeError for a missing name
            return None
        return {h5py.h5l.TYPE_HARD: "hard", h5py.h5l.TYPE_SOFT: "soft",
                h5py.h5l.TYPE_EXTERNAL: "external"}.get(info.type, "user")

    def names(self, group, where: str) -> list:
        """The member names of ``group`` in storage order (each valid UTF-8).

        Parameters
        ----------
        group : h5py.h5g.GroupID
        where : str
            Its path, for messages.

        Returns
        -------
        list of str
        """
        out = []
        for raw in group:
            try:
                out.append(raw.decode("utf-8"))
            except UnicodeDecodeError:
                self.fail(f"{where}: a member name that is not UTF-8 ({quote(raw)})")
        return out

    def is_dataset(self, group, name: str, where: str) -> bool:
        """True when ``group/name`` is a dataset, False for a group or a named datatype; links are refused.

        Parameters
        ----------
        group : h5py.h5g.GroupID
        name : str
        where : str
            The member's path, for messages.

        Returns
        -------
        bool
        """
        link = self.link_type(group, name)
        if link != "hard":
            self.fail(f"{where}: a {link} link; hbcont files hold their data themselves (no links)")
        try:
            kind = h5py.h5g.get_objinfo(group, name.encode("utf-8", "surrogateescape")).type
        except (KeyError, OSError) as exc:
            self.fail(f"{where}: cannot be opened ({exc})")
        return kind == h5py.h5g.DATASET

    def member(self, group, name: str, kind: str, where: str, required: bool = True):
        """``group/name`` opened if it is a hard link to a ``kind`` ("group" or "dataset"); None when absent and optional.

        Parameters
        ----------
        group : h5py.h5g.GroupID
        name : str
        kind : {"group", "dataset"}
        where : str
            The member's path, for messages.
        required : bool
            An absent member is an error (default True).

        Returns
        -------
        h5py.h5g.GroupID or h5py.h5d.DatasetID or None
        """
        link = self.link_type(group, name)
        if link is None:
            if required:
                self.fail(f"{where}: missing")
            return None
        if link != "hard":
            self.fail(f"{where}: a {link} link; hbcont files hold their data themselves (no links)")
        try:
            obj = h5py.h5o.open(group, name.encode("utf-8", "surrogateescape"))
        except (KeyError, OSError, ValueError, TypeError, RuntimeError) as exc:
            self.fail(f"{where}: cannot be opened ({exc})")
        want = h5py.h5d.DatasetID if kind == "dataset" else h5py.h5g.GroupID
        if not isinstance(obj, want):
            got = {h5py.h5d.DatasetID: "a dataset", h5py.h5g.GroupID: "a group"}.get(type(obj), "a named datatype")
            self.fail(f"{where}: {got}; expected a {kind}")
        return obj

    # ------------------------------------------------------------ datasets
    def dataset(self, group, name: str, where: str, classes, ranks, length=None, required=True):
        """A member dataset checked for data class, rank, first dimension and read size (not yet read).

        Parameters
        ----------
        group : h5py.h5g.GroupID
        name : str
        where : str
            Its path, for messages.
        classes : str or tuple of str
            Allowed data classes (:mod:`hbcont.io.schema`; ``REAL_DATA`` also admits integers).
        ranks : int or tuple of int
            Allowed ranks.
        length : int, optional
            Required first dimension.
        required : bool
            An absent dataset is an error (default True).

        Returns
        -------
        Data or None
            The dataset's id, dtype, shape and data class.
        """
        ds = self.member(group, name, "dataset", where, required)
        if ds is None:
            return None
        dtype, shape = ds.dtype, ds.shape
        cls = _data_class(dtype)
        if cls is None or not _accepts(classes, cls):
            wanted = classes if isinstance(classes, str) else " or ".join(classes)
            self.fail(f"{where}: of HDF5 type {dtype}" + (f" ({cls} data)" if cls else "") + f"; expected {wanted} data")
        ranks = (ranks,) if isinstance(ranks, int) else tuple(ranks)
        if shape is None or len(shape) not in ranks:
            self.fail(f"{where}: shape {shape}; expected " + " or ".join(f"{r}-D" for r in ranks))
        if length is not None and shape[0] != length:
            self.fail(f"{where}: shape {shape}; expected first dimension {length} (one row per point)")
        if shape and shape[0] > S.MAX_ROWS:
            self.fail(f"{where}: {shape[0]} rows; at most {S.MAX_ROWS}")
        data = Data(ds, dtype, shape, cls)
        self._check_size(data, where)
        return data

    def _check_size(self, data, where: str):
        ds = data.id
        declared = int(np.prod(data.shape, dtype=float) * data.dtype.itemsize)
        if declared > S.MAX_DATASET_BYTES:
            self.fail(f"{where}: declares {declared} bytes; a dataset may hold at most {S.MAX_DATASET_BYTES}")
        stored = ds.get_storage_size()
        if stored > self.size:
            self.fail(f"{where}: claims {stored} bytes of storage in a file of {self.size}")
        if declared > S.SMALL_DATASET_BYTES and declared > S.MAX_COMPRESSION_RATIO * stored:
            self.fail(f"{where}: declares {declared} bytes but stores {stored} (more than {S.MAX_COMPRESSION_RATIO} "
                      "times compressed, or unwritten fill value)")

    def read(self, data, where: str) -> np.ndarray:
        """The data of a dataset checked by :meth:`dataset` (strings as an object array of ``str``).

        Parameters
        ----------
        data : Data
            What :meth:`dataset` returned.
        where : str
            Its path, for messages.

        Returns
        -------
        numpy.ndarray
        """
        out = np.empty(data.shape, dtype=data.dtype)
        try:
            if out.size:
                data.id.read(h5py.h5s.ALL, h5py.h5s.ALL, out)
        except (OSError, ValueError, TypeError, MemoryError, RuntimeError) as exc:
            self.fail(f"{where}: cannot be read ({type(exc).__name__}: {exc})")
        if data.cls != S.STRING_DATA:
            return out
        try:
            return np.array([(v if isinstance(v, bytes) else bytes(v)).decode("utf-8") for v in out.ravel()],
                            dtype=object).reshape(out.shape)
        except UnicodeDecodeError:
            self.fail(f"{where}: strings that are not valid UTF-8")


def open_checked(path) -> CheckedFile:
    """Open ``path`` for validated reading (see :class:`CheckedFile`).

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    CheckedFile
    """
    return CheckedFile(path)


__all__ = ["CheckedFile", "open_checked"]
