"""HDF5 storage of orbits: one group per orbit under ``/orbits/<name>/`` (layout: ``docs/hdf5.md``).

An orbit file is an hbcont file (root attributes, a ``/branches`` group, possibly empty) with
an ``/orbits`` group; orbits can be appended to a file that holds branches.  Writes are atomic
(:mod:`hbcont.io.hdf5`).  Scalar attributes of the orbit become HDF5 attributes, lists and
dicts go to the JSON attribute ``json_attrs``; the time histories and profiles are datasets,
the harmonic amplitudes datasets of the subgroup ``spectra``.
"""
from __future__ import annotations

import json
from pathlib import Path

import h5py
import numpy as np

from .._version import __version__
from ..branch import validate_name
from ..errors import FileFormatError, InputError
from ..postprocess.orbit import Orbit
from .hdf5 import _attr_value, _check_file, _json_default, _root_attrs, _write_atomically

#: the datasets every stored orbit has
REQUIRED = ("T", "coefficients")
#: attributes of an orbit group that are fields of :class:`Orbit`, not entries of ``attrs``
_FIELDS = ("name", "omega", "period", "harmonics", "hbcont_version", "json_attrs")


def save_orbits(orbits, path, *, append: bool = True) -> Path:
    """Write orbits to ``path`` under ``/orbits/<name>``, atomically.

    Parameters
    ----------
    orbits : Orbit or list of Orbit
    path : str or Path
        The file; missing parent folders are created.
    append : bool
        Keep what ``path`` holds (branches and other orbits; an orbit of the same name is
        replaced).  Default True.

    Returns
    -------
    Path

    Raises
    ------
    InputError
        An orbit name that is not a valid group name, or an item that is not an Orbit.
    FileFormatError
        ``append`` and ``path`` exists but is not an hbcont file.
    """
    items = [orbits] if isinstance(orbits, Orbit) else list(orbits)
    for o in items:
        if not isinstance(o, Orbit):
            raise InputError("orbits", type(o).__name__, "pass Orbit objects (hbcont.orbits)")
        validate_name(o.name)
    path = Path(path)
    keep = append and path.exists()
    if keep:
        _check_file(path)

    def fill(f):
        config = next((o.attrs.get("config") for o in items if o.attrs.get("config")), "")
        _root_attrs(f, config if not keep else "")
        if "branches" not in f:
            f.create_group("branches", track_order=True)
        group = f["orbits"] if "orbits" in f else f.create_group("orbits", track_order=True)
        for o in items:
            if o.name in group:
                del group[o.name]
            write_orbit(group.create_group(o.name, track_order=True), o)

    return _write_atomically(path, fill, copy_from=path if keep else None)


def write_orbit(g: h5py.Group, o: Orbit):
    """Write one orbit into an (empty) group.

    Parameters
    ----------
    g : h5py.Group
        The orbit's group (``/orbits/<name>``).
    o : Orbit
    """
    g.attrs["name"] = o.name
    g.attrs["omega"] = float(o.omega)
    g.attrs["period"] = int(o.period)
    g.attrs["harmonics"] = int(o.harmonics)
    g.attrs["hbcont_version"] = __version__
    extra = {}
    for k, v in o.attrs.items():
        val = _attr_value(v)
        if val is None:
            extra[k] = v
        else:
            g.attrs[k] = val
    if extra:
        g.attrs["json_attrs"] = json.dumps(extra, default=_json_default)
    g.create_dataset("T", data=np.asarray(o.T, dtype=float))
    g.create_dataset("coefficients", data=np.asarray(o.coefficients, dtype=float))
    for k, v in o.arrays.items():
        g.create_dataset(k, data=np.asarray(v, dtype=float))
    sg = g.create_group("spectra", track_order=True)
    for k, v in o.spectra.items():
        sg.create_dataset(k, data=np.asarray(v, dtype=float))


def read_orbit(g: h5py.Group, where: str = "") -> Orbit:
    """Read one orbit group, checking what it must hold.

    Parameters
    ----------
    g : h5py.Group
        A group written by :func:`write_orbit`.
    where : str
        Its path in the file, for messages.

    Returns
    -------
    Orbit

    Raises
    ------
    FileFormatError
        A missing ``T`` or ``coefficients``, missing ``omega``/``period`` attributes, a time
        history whose last dimension is not len(T), or malformed ``json_attrs``.
    """
    for ds in REQUIRED:
        if ds not in g or not isinstance(g[ds], h5py.Dataset):
            raise FileFormatError(f"{where}/{ds}", "missing", "every orbit needs T and coefficients datasets")
    for a in ("omega", "period"):
        if a not in g.attrs:
            raise FileFormatError(f"{where}.{a}", "missing", "every orbit has omega and period attributes")
    T = np.asarray(g["T"][()], dtype=float)
    if T.ndim != 1:
        raise FileFormatError(f"{where}/T", f"shape {T.shape}", "expected a 1-D array (n_t,)")
    arrays = {}
    for k in g:
        if k in REQUIRED or not isinstance(g[k], h5py.Dataset):
            continue
        arrays[k] = g[k][()]
    spectra = {k: g["spectra"][k][()] for k in g["spectra"]} if "spectra" in g else {}
    attrs = {k: (v.item() if hasattr(v, "item") else v) for k, v in g.attrs.items() if k not in _FIELDS}
    if "json_attrs" in g.attrs:
        try:
            extra = json.loads(g.attrs["json_attrs"])
        except (TypeError, ValueError):
            raise FileFormatError(f"{where}.json_attrs", "not JSON", "must be a JSON object of attributes") from None
        if not isinstance(extra, dict):
            raise FileFormatError(f"{where}.json_attrs", type(extra).__name__, "must be a JSON object of attributes")
        attrs.update(extra)
    return Orbit(name=str(g.attrs.get("name", Path(g.name).name)), omega=float(g.attrs["omega"]),
                 period=int(g.attrs["period"]), harmonics=int(g.attrs.get("harmonics", 0)), T=T,
                 coefficients=np.asarray(g["coefficients"][()], dtype=float), arrays=arrays, spectra=spectra,
                 attrs=attrs)


def load_orbits(path) -> dict:
    """Every orbit in ``path``, in file order (an empty dict for a file without ``/orbits``).

    Parameters
    ----------
    path : str or Path
        An hbcont HDF5 file.

    Returns
    -------
    dict
        Orbit name -> Orbit.

    Raises
    ------
    FileFormatError
        Not an hbcont file, or a malformed orbit group.
    """
    path = _check_file(path)
    with h5py.File(path, "r") as f:
        if "orbits" not in f:
            return {}
        if not isinstance(f["orbits"], h5py.Group):
            raise FileFormatError("/orbits", "a dataset", "must be a group holding one group per orbit")
        return {name: read_orbit(f["orbits"][name], f"/orbits/{name}") for name in f["orbits"]}
