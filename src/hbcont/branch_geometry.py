"""The shape of a branch in Omega: its pieces, where it crosses a frequency, walks along it, jump regions.

:class:`BranchGeometry` is the part of :class:`hbcont.branch.Branch` that reads a branch's
points as a curve (``omega``, its pieces, ``stable`` and ``folds``) and answers questions about
it; it holds no data of its own.
"""
from __future__ import annotations

import numpy as np

from .table import TABLES, _rows_between


def _interpolate(v: np.ndarray, idx: np.ndarray, frac: np.ndarray) -> np.ndarray:
    """``(1 - t) v[i] + t v[i + 1]`` per row (``v[i]`` itself where t = 0)."""
    t = frac.reshape((-1,) + (1,) * (v.ndim - 1))
    return (1.0 - t) * v[idx] + t * v[np.minimum(idx + 1, len(v) - 1)]


class BranchGeometry:
    """Queries of a branch's points as a curve in Omega (mixed into :class:`hbcont.branch.Branch`)."""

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
            tables = {t: _rows_between(getattr(self, t), lo, hi) for t in TABLES}
            out.append(type(self)(name=f"{self.name}-piece-{k + 1}", kind=self.kind, omega=self.omega[lo:hi],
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
