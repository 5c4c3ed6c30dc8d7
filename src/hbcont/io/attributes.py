"""Checked reading of HDF5 attributes (the attribute half of :class:`hbcont.io.validate.CheckedFile`).

An attribute is read only after its shape (a scalar), its type (a number, a boolean or a
string) and its stored size (:data:`~hbcont.io.schema.MAX_TEXT_BYTES`) were checked;
strings are decoded as strict UTF-8, JSON texts parsed with a size and depth limit
(:data:`~hbcont.io.schema.MAX_JSON_BYTES`, :data:`~hbcont.io.schema.MAX_JSON_DEPTH`).
"""
from __future__ import annotations

import json

import h5py
import numpy as np

from ..errors import quote
from . import schema as S

_MISSING = object()


def _json_depth_ok(text: str, limit: int) -> bool:
    """Nesting of ``[``/``{`` outside strings stays within ``limit`` (checked before ``json.loads`` recurses)."""
    depth, in_str, escaped = 0, False, False
    for ch in text:
        if in_str:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == '"':
                in_str = False
        elif ch == '"':
            in_str = True
        elif ch in "[{":
            depth += 1
            if depth > limit:
                return False
        elif ch in "]}":
            depth -= 1
    return True


def data_class(dtype: np.dtype) -> str | None:
    """The schema's data class of an HDF5 dtype (:mod:`hbcont.io.schema`).

    Parameters
    ----------
    dtype : numpy.dtype
        As h5py reports it (complex for the compound {r, i}, bool for its enum).

    Returns
    -------
    str or None
        ``STRING_DATA``, ``BOOL_DATA``, ``INDEX_DATA``, ``REAL_DATA``, ``COMPLEX_DATA``, or None
        for anything else (compound, vlen, reference, opaque).
    """
    if h5py.check_string_dtype(dtype) is not None:
        return S.STRING_DATA
    if dtype.kind == "b":
        return S.BOOL_DATA
    if dtype.kind in "iu":
        return S.INDEX_DATA
    if dtype.kind == "f":
        return S.REAL_DATA
    if dtype.kind == "c":
        return S.COMPLEX_DATA
    return None


class AttributeReader:
    """Mixin: checked attribute reads; the class using it provides ``fail(what)``."""

    def attr(self, obj, name: str, kind: str, where: str, default=_MISSING):
        """Attribute ``name`` of ``obj`` checked against ``kind`` (:mod:`hbcont.io.schema`) and read.

        Parameters
        ----------
        obj : h5py.h5g.GroupID
        name : str
        kind : str
            ``INT``, ``REAL``, ``BOOL``, ``STR``, ``TEXT``, ``JSON`` or ``SCALAR``.
        where : str
            The object's path, for messages.
        default : object, optional
            Returned when the attribute is absent (default: absent is an error).

        Returns
        -------
        int, float, bool, str, or the parsed JSON
        """
        aid, cls, here = self._open(obj, name, where, default is _MISSING)
        if aid is None:
            return default
        out = np.empty((), dtype=aid.dtype)
        try:
            aid.read(out)
        except (OSError, ValueError, TypeError) as exc:
            self.fail(f"attribute {here}: cannot be read ({exc})")
        return self._convert(out[()], cls, kind, here)

    def _open(self, obj, name: str, where: str, required: bool):
        """(attribute id, data class, path) after the shape, size and type checks; (None, None, path) if absent."""
        here = f"{where.rstrip('/')}/.{name}" if where != "/" else f"/.{name}"
        try:
            aid = h5py.h5a.open(obj, name.encode("utf-8", "surrogateescape"))
        except (KeyError, RuntimeError):
            if required:
                self.fail(f"attribute {here}: missing")
            return None, None, here
        shape, dtype = aid.shape, aid.dtype
        if shape != ():
            self.fail(f"attribute {here}: " + ("an empty attribute" if shape is None else
                                                f"an array of shape {shape}") + "; expected a single value")
        if aid.get_storage_size() > S.MAX_TEXT_BYTES:
            self.fail(f"attribute {here}: {aid.get_storage_size()} bytes; at most {S.MAX_TEXT_BYTES}")
        cls = data_class(dtype)
        if cls is None:
            self.fail(f"attribute {here}: of HDF5 type {dtype}; expected a number, a boolean or a string")
        return aid, cls, here

    def attr_type(self, obj, name: str, kind: str, where: str) -> None:
        """Check attribute ``name`` (when present) against ``kind`` without reading it (what a summary skips).

        Parameters
        ----------
        obj : h5py.h5g.GroupID
        name : str
        kind : str
            As for :meth:`attr`.
        where : str
            The object's path, for messages.
        """
        _, cls, here = self._open(obj, name, where, False)
        if cls is None:
            return
        wanted = {S.STR: S.STRING_DATA, S.TEXT: S.STRING_DATA, S.JSON: S.STRING_DATA, S.BOOL: S.BOOL_DATA,
                  S.INT: S.INDEX_DATA}.get(kind)
        if wanted is not None and cls != wanted:
            self.fail(f"attribute {here}: a {cls} value; expected {wanted} data")
        if kind == S.REAL and cls not in (S.REAL_DATA, S.INDEX_DATA):
            self.fail(f"attribute {here}: a {cls} value; expected a number")
        if cls == S.COMPLEX_DATA:
            self.fail(f"attribute {here}: a complex number; expected a real number, a boolean or a string")

    def _convert(self, v, cls: str, kind: str, here: str):
        if kind == S.SCALAR:
            kind = {S.STRING_DATA: S.TEXT, S.BOOL_DATA: S.BOOL, S.INDEX_DATA: S.INT}.get(cls, S.REAL)
            if cls == S.COMPLEX_DATA:
                self.fail(f"attribute {here}: a complex number; expected a real number, a boolean or a string")
        if kind in (S.STR, S.TEXT, S.JSON):
            if cls != S.STRING_DATA:
                self.fail(f"attribute {here}: a {cls} value; expected a string")
            text = self._decode(v, here)
            if kind == S.STR and len(text) > S.MAX_STR_CHARS:
                self.fail(f"attribute {here}: a string of {len(text)} characters; at most {S.MAX_STR_CHARS}")
            return self._json(text, here) if kind == S.JSON else text
        if kind == S.BOOL:
            if cls != S.BOOL_DATA:
                self.fail(f"attribute {here}: a {cls} value; expected true or false")
            return bool(v)
        if kind == S.INT:
            if cls != S.INDEX_DATA:
                self.fail(f"attribute {here}: a {cls} value; expected an integer")
            return int(v)
        if cls not in (S.REAL_DATA, S.INDEX_DATA):
            self.fail(f"attribute {here}: a {cls} value; expected a number")
        return float(v)

    def _decode(self, v, here: str) -> str:
        raw = v if isinstance(v, bytes) else str(v).encode("utf-8", "surrogateescape")
        try:
            return raw.decode("utf-8")
        except UnicodeDecodeError:
            self.fail(f"attribute {here}: a string that is not valid UTF-8")

    def _json(self, text: str, here: str):
        if len(text) > S.MAX_JSON_BYTES:
            self.fail(f"attribute {here}: JSON of {len(text)} characters; at most {S.MAX_JSON_BYTES}")
        if not _json_depth_ok(text, S.MAX_JSON_DEPTH):
            self.fail(f"attribute {here}: JSON nested deeper than {S.MAX_JSON_DEPTH} levels")
        try:
            return json.loads(text)
        except (ValueError, RecursionError):
            self.fail(f"attribute {here}: not JSON")

    def attr_names(self, obj, where: str) -> list:
        """The attribute names of ``obj`` (each valid UTF-8).

        Parameters
        ----------
        obj : h5py.h5g.GroupID
        where : str
            Its path, for messages.

        Returns
        -------
        list of str
        """
        out = []
        for i in range(h5py.h5a.get_num_attrs(obj)):
            raw = h5py.h5a.open(obj, index=i).name
            try:
                out.append(raw.decode("utf-8") if isinstance(raw, bytes) else raw)
            except UnicodeDecodeError:
                self.fail(f"{where}: an attribute name that is not UTF-8 ({quote(raw)})")
        return out


__all__ = ["AttributeReader", "data_class"]
