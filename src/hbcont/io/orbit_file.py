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
from ..errors import InputError
from ..postprocess.orbit import Orbit
from . import schema as S
from .hdf5 import _attr_value, _json_default, _root_attrs, check_file
from .safe_write import locked, write_atomically
from .validate import CheckedFile

#: the datasets every stored orbit has
REQUIRED = ("T", "coefficients")
#: attributes of an orbit group that are fields of :class:`Orbit`, not entries of ``attrs``
_FIELDS = ("name", "omega", "period", "harmonics", "hbcont_version", "json_attrs")
#: datasets over a hull or an element grid, not over T (their last dimension is not len(T))
_PROFILES = ("stations", "x", "p_in_mean")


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

    with locked(path):        # read-modify-write under the output's lock (io/safe_write)
        keep = append and path.exists()
        if keep:
            check_file(path)
        return write_atomically(path, fill, copy_from=path if keep else None)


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


def read_orbit(cf: CheckedFile, g, where: str) -> Orbit:
    """Read one orbit group, checked against the schema before its data is read (:mod:`hbcont.io.validate`).

    Parameters
    ----------
    cf : CheckedFile
        The open file.
    g : h5py.h5g.GroupID
        A group written by :func:`write_orbit`.
    where : str
        Its path in the file, for messages.

    Returns
    -------
    Orbit

    Raises
    ------
    InvalidFileError
        A missing ``T`` or ``coefficients``, missing ``omega``/``period`` attributes, links,
        datasets of the wrong type or rank, a time history whose last dimension is not len(T),
        attributes of the wrong type, malformed ``json_attrs``, sizes above the reader's limits.
    """
    T = cf.read(cf.dataset(g, "T", f"{where}/T", S.REAL_DATA, 1), f"{where}/T").astype(float)
    coeffs = cf.read(cf.dataset(g, "coefficients", f"{where}/coefficients", S.REAL_DATA, 1),
                     f"{where}/coefficients").astype(float)
    arrays = {}
    for k in cf.names(g, where):
        if k in REQUIRED or not cf.is_dataset(g, k, f"{where}/{k}"):
            continue
        data = cf.dataset(g, k, f"{where}/{k}", S.REAL_DATA, (1, 2))
        if data.shape[-1] != T.shape[0] and k not in _PROFILES:
            cf.fail(f"{where}/{k}: shape {data.shape}; expected last dimension len(T) = {T.shape[0]}")
        arrays[k] = cf.read(data, f"{where}/{k}").astype(float)
    spectra = {}
    sg = cf.member(g, "spectra", "group", f"{where}/spectra", required=False)
    if sg is not None:
        for k in cf.names(sg, f"{where}/spectra"):
            spectra[k] = cf.read(cf.dataset(sg, k, f"{where}/spectra/{k}", S.REAL_DATA, 1),
                                 f"{where}/spectra/{k}").astype(float)
    attrs = {k: cf.attr(g, k, S.SCALAR, where) for k in cf.attr_names(g, where) if k not in _FIELDS}
    extra = cf.attr(g, "json_attrs", S.JSON, where, default={})
    if not isinstance(extra, dict):
        cf.fail(f"attribute {where}/.json_attrs: a JSON {type(extra).__name__}; expected an object")
    attrs.update(extra)
    return Orbit(name=cf.attr(g, "name", S.TEXT, where, default=where.rpartition("/")[2]),
                 omega=cf.attr(g, "omega", S.REAL, where), period=cf.attr(g, "period", S.INT, where),
                 harmonics=cf.attr(g, "harmonics", S.INT, where, default=0), T=T, coefficients=coeffs,
                 arrays=arrays, spectra=spectra, attrs=attrs)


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
    with CheckedFile(path) as cf:
        group = cf.member(cf.root, "orbits", "group", "/orbits", required=False)
        if group is None:
            return {}
        return {name: read_orbit(cf, cf.member(group, name, "group", f"/orbits/{name}"), f"/orbits/{name}")
                for name in cf.names(group, "/orbits")}
