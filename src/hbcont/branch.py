"""What every analysis returns (sweep, continuation, ramp, fold curve): a :class:`Branch` and its special points.

Its special points are :mod:`hbcont.table` tables; its array names are the HDF5 dataset names of ``docs/hdf5.md``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import FileFormatError, Termination
from .branch_geometry import BranchGeometry
from .table import Table, _bif_empty, _cat, _cusps_empty, _folds_empty, _jumps_empty, _landings_empty

#: per-point arrays of a branch, in storage order (all optional but omega/coefficients)
POINT_ARRAYS = ("amplitude", "peak", "E_k", "P_in", "P_a", "P_fluid", "balance",
                "stable", "multipliers", "newton_iterations", "param_value", "subharmonic_amplitude")


def validate_name(name) -> str:
    """A branch name must be a non-empty string without '/' not starting with '.' (an HDF5 group name).

    Parameters
    ----------
    name : object

    Returns
    -------
    str

    Raises
    ------
    InputError
    """
    from .errors import InputError

    if not isinstance(name, str) or not name or "/" in name or name.startswith("."):
        raise InputError("name", name, "use a non-empty branch name without '/' that does not start with '.'")
    return name


@dataclass
class Branch(BranchGeometry):
    """A one-parameter family of periodic solutions.

    Attributes
    ----------
    name, kind : str
        ``kind`` is ``"continuation"``, ``"sweep-up"``, ``"sweep-down"``, ...
    omega : (n,) array
        Nondimensional frequency Omega of each point.
    coefficients : (n, m) array
        Real coefficients ``[a0, a1, b1, ..., aH, bH]`` of ``1, cos, sin k Omega T`` per analysed coordinate.
    arrays : dict
        Per-point arrays named as in :data:`POINT_ARRAYS`; also attributes.
    folds, bifurcations, jumps, cusps, landings : Table
        Special points (``jumps`` of naive sweeps, ``cusps`` of fold curves, ``landings``: where the response
        goes from a fold, NS or PD point); ``index`` is the row of the point.
    attrs : dict
        Scalars: harmonics, p, q, Omega0, power_scale, message, counters and the options used.
    termination : Termination or None
        Why the computation stopped (None: unknown); an ``attrs["termination"]`` (the HDF5 reader's) is moved here.

    Raises
    ------
    FileFormatError
        When the termination is not a :class:`Termination` value.
    """

    name: str
    kind: str
    omega: np.ndarray
    coefficients: np.ndarray
    arrays: dict = field(default_factory=dict)
    folds: Table = field(default_factory=_folds_empty)
    bifurcations: Table = field(default_factory=_bif_empty)
    jumps: Table = field(default_factory=_jumps_empty)
    cusps: Table = field(default_factory=_cusps_empty)
    landings: Table = field(default_factory=_landings_empty)
    attrs: dict = field(default_factory=dict)
    termination: Termination | None = None

    def __post_init__(self):
        self.attrs = dict(self.attrs)
        stored = self.attrs.pop("termination", None)
        value = self.termination if self.termination is not None else stored
        if value is not None and not isinstance(value, Termination):
            try:
                value = Termination(str(value))
            except ValueError:
                raise FileFormatError(f"branch {self.name!r} termination", value,
                                      f"use one of {[t.value for t in Termination]}") from None
        self.termination = value

    def __getattr__(self, name):
        arrays = self.__dict__.get("arrays", {})
        if name in arrays:
            return arrays[name]
        if name in POINT_ARRAYS:
            return None
        raise AttributeError(name)

    def __len__(self):
        return int(np.size(self.omega))

    @classmethod
    def from_solutions(cls, system, lam, xs, *, name: str, kind: str, attrs: dict | None = None,
                       termination: Termination | None = None, **tables) -> "Branch":
        """A branch of the solutions ``xs`` at parameters ``lam`` of a system (:class:`hbcont._typing.System`).

        Parameters
        ----------
        system : System
            Its ``observables_batch``, ``coefficients`` and ``attrs()`` (updated by ``attrs``) give the branch.
        lam : (n,) array_like
            Frequency Omega of each point.
        xs : (n, n_unknowns) array_like
        name, kind : str
        attrs : dict, optional
        termination : Termination, optional
        **tables : Table
            ``folds``, ``bifurcations``, ``jumps``, ``cusps``, ``landings`` (default empty).

        Returns
        -------
        Branch
        """
        lam = np.asarray(lam, dtype=float)
        arrays = system.observables_batch(lam, np.asarray(xs).reshape(len(lam), system.n_unknowns))
        width = np.size(system.coefficients(np.zeros(system.n_unknowns)))
        coeffs = np.array([system.coefficients(x) for x in xs]).reshape(len(lam), width)
        all_attrs = system.attrs()
        all_attrs.update(attrs or {})
        return cls(name=name, kind=kind, omega=lam, coefficients=coeffs, arrays=arrays, attrs=all_attrs,
                   termination=termination, **tables)

    def concatenate(self, other: "Branch") -> "Branch":
        """This branch followed by ``other`` without its first point (which repeats this branch's last).

        Arrays present in both are joined (the others dropped), folds and bifurcations appended (indices of
        ``other`` shifted), attributes and termination taken from ``other``, jumps from this one, no cusps.

        Parameters
        ----------
        other : Branch

        Returns
        -------
        Branch
        """
        n = len(self)
        arrays = {k: np.concatenate([v, other.arrays[k][1:]]) for k, v in self.arrays.items() if k in other.arrays}
        attrs = dict(other.attrs)
        attrs["counters"] = dict(other.attrs.get("counters", {}))
        return Branch(name=self.name, kind=self.kind, omega=np.concatenate([self.omega, other.omega[1:]]),
                      coefficients=np.concatenate([self.coefficients, other.coefficients[1:]]), arrays=arrays,
                      folds=_cat(self.folds, other.folds, n - 1),
                      bifurcations=_cat(self.bifurcations, other.bifurcations, n - 1),
                      jumps=self.jumps, attrs=attrs, termination=other.termination)

    def without_stability(self) -> "Branch":
        """The branch minus its stability data and the inserted bifurcation points (folds are kept).

        Returns
        -------
        Branch
        """
        keep = np.ones(len(self), dtype=bool)
        for row in self.bifurcations.rows():
            if row["kind"] != "fold":
                keep[int(row["index"])] = False
        idx_map = np.cumsum(keep) - 1
        arrays = {k: v[keep] for k, v in self.arrays.items() if k not in ("stable", "multipliers")}
        folds = self.folds.columns
        if len(folds.get("omega", [])):
            folds["index"] = idx_map[folds["index"].astype(int)]
        return Branch(name=self.name, kind=self.kind, omega=self.omega[keep], coefficients=self.coefficients[keep],
                      arrays=arrays, folds=Table(**folds) if len(folds.get("omega", [])) else self.folds,
                      jumps=self.jumps, attrs=dict(self.attrs), termination=self.termination)

    @property
    def message(self) -> str:
        """``attrs["message"]``: what happened during the computation ("" when unset)."""
        return self.attrs.get("message", "")

    @property
    def success(self) -> bool:
        """:attr:`Termination.success` of the branch's termination (False when unknown)."""
        return self.termination is not None and self.termination.success


    def summary(self) -> dict:
        """Plain-data (JSON-ready) description used by ``hbcont info`` and the CLI summary.

        Returns
        -------
        dict
        """
        out = {"name": self.name, "kind": self.kind, "points": len(self),
               "omega_range": [float(np.min(self.omega)), float(np.max(self.omega))] if len(self) else None}
        out.update({k: v for k, v in self.attrs.items() if k in ("harmonics", "period", "p", "q", "seeds",
                                                                 "switched_from")})
        out["termination"] = None if self.termination is None else self.termination.value
        out.update({k: v for k, v in self.attrs.items() if k in ("message", "Omega0", "power_scale")})
        if self.amplitude is not None and len(self):
            i = int(np.argmax(self.amplitude))
            out["max_amplitude"] = {"omega": float(self.omega[i]), "amplitude": float(self.amplitude[i])}
        if self.balance is not None and len(self):
            out["max_power_balance_error"] = float(np.max(np.abs(self.balance)))
        out["folds"] = list(self.folds.rows())
        out["jumps"] = list(self.jumps.rows())
        out["bifurcations"] = list(self.bifurcations.rows())
        for t in ("cusps", "landings"):
            if len(getattr(self, t)):
                out[t] = list(getattr(self, t).rows())
        if "param" in self.attrs:
            out["param"] = self.attrs["param"]
            pv = self.arrays.get("param_value")
            if pv is not None and len(pv):
                out["param_range"] = [float(np.min(pv)), float(np.max(pv))]
        out["jump_regions"] = [list(r) for r in self.jump_regions()]
        out["segments"] = self.segments()
        return out
