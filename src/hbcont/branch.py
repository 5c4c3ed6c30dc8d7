"""What every analysis returns (sweep, continuation, ramp, fold curve): a :class:`Branch` and its special points.

Its special points are :mod:`hbcont.table` tables; its array names are the HDF5 dataset names of ``docs/hdf5.md``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import FileFormatError, Termination
from .table import Table, _bif_empty, _cat, _cusps_empty, _folds_empty, _jumps_empty, _rows_between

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


def _interpolate(v: np.ndarray, idx: np.ndarray, frac: np.ndarray) -> np.ndarray:
    """``(1 - t) v[i] + t v[i + 1]`` per row (``v[i]`` itself where t = 0)."""
    t = frac.reshape((-1,) + (1,) * (v.ndim - 1))
    return (1.0 - t) * v[idx] + t * v[np.minimum(idx + 1, len(v) - 1)]


@dataclass
class Branch:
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
    folds, bifurcations, jumps, cusps : Table
        Special points (``jumps`` of naive sweeps, ``cusps`` of fold curves); ``index`` is the row of the point.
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
            ``folds``, ``bifurcations``, ``jumps``, ``cusps`` (default empty).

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

    def piece_starts(self) -> list:
        """Indices where the branch's disconnected pieces start ([0] for one connected curve).

        Returns
        -------
        list of int
        """
        return list(self.attrs.get("counters", {}).get("piece_starts", [0])) if isinstance(
            self.attrs.get("counters"), dict) else [0]

    def _links(self) -> np.ndarray:
        """Boolean per consecutive pair: True when points i and i+1 are joined by the curve."""
        link = np.ones(max(len(self) - 1, 0), dtype=bool)
        for s in self.piece_starts()[1:]:
            if 0 < s <= len(link):
                link[s - 1] = False
        return link

    def pieces(self) -> list:
        """One branch per connected piece (:meth:`piece_starts`), named ``"<name>-piece-<k>"``, k = 1, 2, ...

        Returns
        -------
        list of Branch
            Arrays and tables sliced (indices from the piece's start), counters without ``piece_starts``.
        """
        n, edges = len(self), list(self.piece_starts()) + [len(self)]
        counters = {c: v for c, v in self.attrs.get("counters", {}).items() if c != "piece_starts"}
        out = []
        for k, (lo, hi) in enumerate(zip(edges[:-1], edges[1:])):
            arrays = {key: v[lo:hi] for key, v in self.arrays.items() if v is not None and np.ndim(v) and len(v) == n}
            tables = {t: _rows_between(getattr(self, t), lo, hi) for t in ("folds", "bifurcations", "jumps", "cusps")}
            out.append(Branch(name=f"{self.name}-piece-{k + 1}", kind=self.kind, omega=self.omega[lo:hi],
                              coefficients=self.coefficients[lo:hi], arrays=arrays,
                              attrs=dict(self.attrs, counters=dict(counters)), termination=self.termination, **tables))
        return out

    def crossings(self, omega: float, stable: bool | None = None) -> tuple:
        """Where the branch passes ``omega``, in branch order, never between two pieces.

        Parameters
        ----------
        omega : float
        stable : bool, optional
            True: the stable points and crossings between two stable points; False: the others; None: all.

        Returns
        -------
        index, fraction : (m,) arrays
            ``(i, 0)``: a point at omega; ``(i, t)``, 0 < t < 1: linear between linked neighbours i, i + 1.
        """
        w = np.asarray(self.omega, dtype=float)
        d = w - omega
        seg, hit = np.flatnonzero((np.sign(d[:-1]) * np.sign(d[1:]) < 0) & self._links()), np.flatnonzero(d == 0)
        if stable is not None:
            st = np.asarray(self.stable, dtype=bool)
            seg, hit = seg[(st[seg] & st[seg + 1]) == bool(stable)], hit[st[hit] == bool(stable)]
        idx = np.concatenate([hit, seg]).astype(int)
        frac = np.concatenate([np.zeros(hit.size), (omega - w[seg]) / (w[seg + 1] - w[seg])])
        order = np.lexsort((frac, idx))
        return idx[order], frac[order]

    def at(self, omega: float, stable: bool | None = None, values: str = "coefficients") -> np.ndarray:
        """``values`` (``"coefficients"`` or a per-point array) at every :meth:`crossings` of ``omega``.

        Parameters
        ----------
        omega : float
        stable : bool, optional
        values : str

        Returns
        -------
        (m, ...) array
            One row per crossing ``(i, t)``: ``(1 - t) v_i + t v_{i+1}``.
        """
        v = self.coefficients if values == "coefficients" else self.arrays[values]
        return _interpolate(np.asarray(v), *self.crossings(omega, stable))

    def walk(self, i: int, distance: float, direction: int = 1):
        """The point at ``|omega - omega_i| = distance`` walking from point i (``direction`` +1 or -1 in index).

        Parameters
        ----------
        i, direction : int
        distance : float

        Returns
        -------
        (omega, coefficients) or None
            Interpolated; at a fold first, half the distance reached there; None at the end of the branch or piece.
        """
        w, link = np.asarray(self.omega, dtype=float), self._links()
        j, sign = i, 0.0
        while 0 <= j + direction < len(w) and link[min(j, j + direction)]:
            k = j + direction
            step = w[k] - w[j]
            if sign == 0.0:
                sign = np.sign(step)
            elif np.sign(step) != sign:            # omega turns back: a fold between j and k
                half = 0.5 * abs(w[j] - w[i])
                return self.walk(i, half, direction) if half > 0 else None
            if abs(w[k] - w[i]) >= distance:
                t = (w[i] + sign * distance - w[j]) / step
                return float(w[i] + sign * distance), (1.0 - t) * self.coefficients[j] + t * self.coefficients[k]
            j = k
        return None

    def solution_count(self, omega: float, stable: bool | None = None) -> int:
        """How many points of the branch lie at ``omega`` (the :meth:`crossings` of the vertical line).

        Parameters
        ----------
        omega : float
        stable : bool, optional

        Returns
        -------
        int
        """
        return int(self.crossings(omega, stable)[0].size)

    def jump_regions(self) -> list:
        """Omega intervals in which the branch has several solutions (bounded by folds and the branch's ends).

        Between consecutive fold frequencies the count is constant; adjacent intervals of several are merged.

        Returns
        -------
        list of (float, float)
        """
        if len(self.folds) < 1 or len(self) < 2:
            return []
        w = np.asarray(self.omega, dtype=float)
        edges = np.unique(np.concatenate([np.asarray(self.folds.omega, dtype=float), [w.min(), w.max()]]))
        regions = []
        for a, b in zip(edges[:-1], edges[1:]):
            if self.solution_count(0.5 * (a + b)) > 1:
                if regions and regions[-1][1] == a:
                    regions[-1][1] = b
                else:
                    regions.append([a, b])
        return [(float(a), float(b)) for a, b in regions]

    def jump_region(self):
        """The hull of :meth:`jump_regions` ``(lowest, highest)``, or None."""
        r = self.jump_regions()
        return (r[0][0], r[-1][1]) if r else None

    def segments(self) -> list:
        """Stable/unstable segments: dicts with start, end (indices), omega_start, omega_end, stable, points.

        A segment ends at the point where the label changes (a fold or bifurcation point belongs to both
        neighbours); a piece start begins a new one.  Empty without stability.

        Returns
        -------
        list of dict
        """
        if self.stable is None or not len(self):
            return []
        st = np.asarray(self.stable, dtype=bool)
        cuts = np.nonzero((st[1:] != st[:-1]) | ~self._links())[0] + 1
        edges = np.concatenate([[0], cuts, [len(st)]])
        w = np.asarray(self.omega)
        out = []
        breaks = set(self.piece_starts()[1:])
        # located folds and bifurcations are points of the branch (labelled with the unstable side):
        # a label change there puts that point at the end of one segment and the start of the next
        marked = {int(i) for t in (self.folds, self.bifurcations) for i in t.columns.get("index", [])}
        for a, b in zip(edges[:-1], edges[1:]):
            lo = a if (a == 0 or a in breaks or a in marked) else a - 1
            hi = b if (b < len(st) and b in marked and b not in breaks) else b - 1
            out.append({"start": int(lo), "end": int(hi), "omega_start": float(w[lo]), "omega_end": float(w[hi]),
                        "stable": bool(st[a]), "points": int(b - a)})
        return out

    def summary(self) -> dict:
        """Plain-data (JSON-ready) description used by ``hbcont info`` and the CLI summary.

        Returns
        -------
        dict
        """
        out = {"name": self.name, "kind": self.kind, "points": len(self),
               "omega_range": [float(np.min(self.omega)), float(np.max(self.omega))] if len(self) else None}
        out.update({k: v for k, v in self.attrs.items() if k in ("harmonics", "p", "q")})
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
        if len(self.cusps):
            out["cusps"] = list(self.cusps.rows())
        if "param" in self.attrs:
            out["param"] = self.attrs["param"]
            pv = self.arrays.get("param_value")
            if pv is not None and len(pv):
                out["param_range"] = [float(np.min(pv)), float(np.max(pv))]
        out["jump_regions"] = [list(r) for r in self.jump_regions()]
        out["segments"] = self.segments()
        return out
