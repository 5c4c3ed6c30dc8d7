"""Matrices and vectors of ``model = "mdof"``: inline values or files, dense or sparse, checked.

A matrix value is a nested list (inline TOML), a numpy array or a scipy.sparse matrix
(Python), or a file name relative to the config file: ``.npy`` (one array), ``.npz`` (a
``scipy.sparse.save_npz`` file, or arrays by name: ``"model.npz:K"``), Matrix Market
``.mtx`` (``scipy.io.mmread``) or MATLAB ``.mat`` (``scipy.io.loadmat``; a variable by name:
``"model.mat:K"``, the only one when there is one).  Every failure is an
:class:`~hbcont.errors.InputError` of one line that names the key.
"""
from __future__ import annotations

import numbers
from pathlib import Path

import numpy as np
import scipy.io
import scipy.sparse as sp

from .errors import InputError

#: file types a matrix or vector may come from
SUFFIXES = (".npy", ".npz", ".mtx", ".mat")
#: relative tolerance of the symmetry test |A - A^T| <= SYMMETRY_RTOL max|A|
SYMMETRY_RTOL = 1e-10
#: dense matrices up to this size have their definiteness checked by a Cholesky factorisation
DENSE_CHECK_MAX = 2000


def split_key(text: str):
    """``"file.npz:K"`` -> ("file.npz", "K"); a name without a key after a known suffix -> (name, None).

    Parameters
    ----------
    text : str
        A file name, optionally followed by ``:name`` of an array inside it.

    Returns
    -------
    (str, str or None)
    """
    head, sep, tail = text.rpartition(":")
    if sep and Path(head).suffix.lower() in SUFFIXES and tail:
        return head, tail
    return text, None


def resolve(name: str, text: str, base: Path) -> Path:
    """The file a matrix key names, relative to ``base`` (the config's folder).

    Parameters
    ----------
    name : str
        The key (for messages).
    text : str
        The file name (without a ``:name`` part).
    base : Path
        Folder of relative names.

    Returns
    -------
    Path
        An existing file with a known suffix.

    Raises
    ------
    InputError
        An unknown suffix or a missing file.
    """
    path = Path(text).expanduser()
    path = path if path.is_absolute() else base / path
    if path.suffix.lower() not in SUFFIXES:
        raise InputError(name, text, f"give a matrix inline or a file {'/'.join(SUFFIXES)} (relative to the config)")
    if not path.is_file():
        raise InputError(name, text, f"no such file (looked for {path})")
    return path


def _pick(name, text, arrays: dict, key):
    """One array out of a named collection (.npz, .mat)."""
    arrays = {k: v for k, v in arrays.items() if not k.startswith("__")}
    if key is not None:
        if key not in arrays:
            raise InputError(name, text, f"the file has no array {key!r}; it holds {sorted(arrays)}")
        return arrays[key]
    if len(arrays) != 1:
        raise InputError(name, text, f"the file holds {sorted(arrays)}: name one as FILE:NAME")
    return next(iter(arrays.values()))


def load_array(name: str, text: str, base: Path):
    """Read the array a file value names (``file`` or ``file:NAME``).

    Parameters
    ----------
    name : str
        The key (for messages).
    text : str
        The value.
    base : Path
        Folder of relative names.

    Returns
    -------
    (array or sparse matrix, str)
        The content and the value with an absolute path (what a regenerated config stores).

    Raises
    ------
    InputError
        A missing file, an unknown suffix, a file that cannot be read as that type, a missing
        or ambiguous array name.
    """
    fname, key = split_key(text)
    path = resolve(name, fname, base)
    kind = path.suffix.lower()
    try:
        if kind == ".npy":
            out = np.load(path, allow_pickle=False)
        elif kind == ".mtx":
            out = scipy.io.mmread(path)
        elif kind == ".mat":
            out = _pick(name, text, scipy.io.loadmat(path), key)
        else:
            with np.load(path, allow_pickle=False) as z:
                files = set(z.files)
                arrays = None if {"format", "indptr", "indices", "data", "shape"} <= files else \
                    {k: z[k] for k in z.files}
            out = sp.load_npz(path) if arrays is None else _pick(name, text, arrays, key)
    except InputError:
        raise
    except Exception as exc:       # a corrupt file or one of another type: bad input, not a crash
        raise InputError(name, text, f"could not read it as a {kind} file ({type(exc).__name__})") from None
    absolute = str(path.resolve()) + (f":{key}" if key is not None else "")
    return out, absolute


def _as_matrix(name, value, what):
    """A numeric 2-D array or a CSR matrix from a value that is already in memory."""
    if sp.issparse(value):
        A = sp.csr_matrix(value)
    else:
        try:
            A = np.asarray(value)
        except (ValueError, TypeError):
            A = None
        if A is None or A.dtype == object or A.dtype.kind not in "biufc":
            raise InputError(name, what, "give a matrix of numbers (a list of equal-length rows, or a file)")
        A = np.atleast_2d(A)
    if A.ndim != 2:
        raise InputError(name, f"{A.ndim}-D array", "give a 2-D matrix")
    data = A.data if sp.issparse(A) else A
    if np.iscomplexobj(data):
        raise InputError(name, what, "give a real matrix")
    if not np.all(np.isfinite(data)):
        raise InputError(name, what, "the matrix has non-finite entries")
    return A.astype(float)


def matrix(name: str, value, base: Path):
    """A checked real square matrix from a config value.

    Parameters
    ----------
    name : str
        The key (``"mdof.K"``).
    value : list, str, ndarray or sparse matrix
        Inline rows, a file name, or the matrix itself.
    base : Path
        Folder of relative file names.

    Returns
    -------
    (ndarray or csr_matrix, object)
        The matrix (float) and the value to keep in the config (an absolute file name for a file).

    Raises
    ------
    InputError
        Not a matrix, not square, complex or non-finite entries, or any file error.
    """
    keep = value
    if isinstance(value, str):
        value, keep = load_array(name, value, base)
        what = keep
    elif isinstance(value, (list, tuple)):
        what = "inline value"
        if not value or not all(isinstance(r, (list, tuple)) for r in value) or len({len(r) for r in value}) != 1:
            raise InputError(name, "inline value", "give a matrix as a list of rows of equal length")
    else:
        what = type(value).__name__
    A = _as_matrix(name, value, what)
    if A.shape[0] != A.shape[1]:
        raise InputError(name, f"{A.shape[0]}x{A.shape[1]}", "give a square matrix")
    return A, keep


def check_symmetric(name: str, A) -> None:
    """Raise unless ``|A - A^T| <= SYMMETRY_RTOL max|A|``.

    Parameters
    ----------
    name : str
        The key (for the message).
    A : ndarray or sparse matrix

    Raises
    ------
    InputError
        A matrix that is not symmetric.
    """
    D = A - A.T
    big = abs(A).max() if A.size else 0.0
    worst = abs(D).max() if (D.nnz if sp.issparse(D) else D.size) else 0.0
    if worst > SYMMETRY_RTOL * max(big, np.finfo(float).tiny):
        raise InputError(name, f"not symmetric (|A - A^T| = {worst:.3g})", "give a symmetric matrix")


def check_positive_definite(name: str, A) -> None:
    """Raise unless A is positive definite (Cholesky for dense matrices up to DENSE_CHECK_MAX; a positive diagonal else).

    Parameters
    ----------
    name : str
        The key (for the message).
    A : ndarray or sparse matrix

    Raises
    ------
    InputError
        When the test fails.
    """
    if not sp.issparse(A) and A.shape[0] <= DENSE_CHECK_MAX:
        try:
            np.linalg.cholesky(A)
            return
        except np.linalg.LinAlgError:
            raise InputError(name, "not positive definite", "give a positive definite mass matrix") from None
    d = A.diagonal()
    if not np.all(d > 0):
        raise InputError(name, f"diagonal entry {float(d.min()):g}", "give a positive definite mass matrix")


def _entry(name, v):
    """A number or a complex number written as a string ("0.1-0.2j")."""
    if isinstance(v, str):
        try:
            return complex(v.replace(" ", ""))
        except ValueError:
            raise InputError(name, v, 'use a number or a complex number written as "0.1-0.2j"') from None
    if isinstance(v, bool) or not isinstance(v, numbers.Number):
        raise InputError(name, v, 'use a number or a complex number written as "0.1-0.2j"')
    return complex(v)


def vector(name: str, value, n: int, base: Path):
    """A complex vector of length n: a list, a table {DOF = value}, a file, or an array.

    Parameters
    ----------
    name : str
        The key (``"mdof.force"``).
    value : list, dict, str or array
        Entries may be complex (strings ``"0.1-0.2j"`` in TOML).
    n : int
        The number of DOFs.
    base : Path
        Folder of relative file names.

    Returns
    -------
    ((n,) complex array, object)
        The vector and the value to keep in the config.

    Raises
    ------
    InputError
        A wrong length, an index out of range, a non-number or a file error.
    """
    keep = value
    if isinstance(value, dict):
        f = np.zeros(n, dtype=complex)
        for k, v in value.items():
            try:
                i = int(k)
            except (TypeError, ValueError):
                i = -1
            if not 0 <= i < n:
                raise InputError(f"{name}.{k}", k, f"use DOF indices 0..{n - 1} as keys")
            f[i] = _entry(f"{name}.{k}", v)
        return f, keep
    if isinstance(value, str):
        value, keep = load_array(name, value, base)
        value = value.toarray() if sp.issparse(value) else value
    if isinstance(value, (list, tuple)):
        f = np.array([_entry(name, v) for v in value], dtype=complex)
    else:
        arr = np.asarray(value)
        if arr.dtype.kind not in "biufc":
            raise InputError(name, type(value).__name__, "give a vector of numbers")
        f = arr.astype(complex).ravel() if arr.ndim <= 1 or min(arr.shape) == 1 else None
        if f is None:
            raise InputError(name, f"{arr.shape} array", "give a vector")
    if f.shape != (n,):
        raise InputError(name, f"length {f.size}", f"give {n} entries, one per DOF")
    if not np.all(np.isfinite(f)):
        raise InputError(name, "non-finite entry", "give finite values")
    return f, keep


__all__ = ["SUFFIXES", "matrix", "vector", "load_array", "check_symmetric", "check_positive_definite"]
