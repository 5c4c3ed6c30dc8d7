"""How the graded quadrature picks its nodes for one signal: plain, doubled or graded, per interval.

See :mod:`hbcont.hb.graded` for the method.  :class:`RuleSelector` works on the quadrature it
belongs to (its basis, law, options, rules and statistics).
"""
from __future__ import annotations

import numpy as np

from .graded_geometry import (TWO_PI, complex_coefficients, complex_zeros, evaluate_at, interval_of, valley_cells,
                              valleys)

#: 3!, the denominator of the cubic Taylor coefficient
CUBIC = 6.0
#: a rule is (theta, weight, S, u, F)
RULE_FIELDS = 5


class Intervals:
    """The intervals [t_i, t_{i+1}] between consecutive zero crossings (cyclic).

    Parameters
    ----------
    t : (z,) array
        Sorted zero crossings, z >= 2.
    """

    def __init__(self, t):
        self.t = t
        self.ends = np.append(t[1:], t[0] + TWO_PI)
        self.lens = self.ends - t
        self.mid = 0.5 * (t + self.ends)
        self.half = 0.5 * self.lens


class RuleSelector:
    """The node selection of a :class:`~hbcont.hb.graded.GradedZeroCrossingQuadrature`.

    Parameters
    ----------
    q : GradedZeroCrossingQuadrature
    """

    def __init__(self, q):
        self.q = q
        self._sig = None
        self._inside = []

    def select(self, sig):
        """``(theta, weight, S, u, F)`` for the signal (F None unless already summed), or None (the grid rule).

        Parameters
        ----------
        sig : Signal
            With its zero crossings.

        Returns
        -------
        tuple or None
        """
        self._sig = sig
        t = sig.zeros
        return self._one_signed_rule(sig) if t.size < 2 else self._crossing_rule(sig, Intervals(t))

    def _cubic_scales(self, sig, t):
        """Distance from each zero to the nearest other root of the local cubic Taylor polynomial (inf if
        beyond ``graded_triple_scale / H``); the cubic is formed only where the slope allows such a root."""
        q = self.q
        H = q.basis.H
        radius = q.options.graded_triple_scale / max(H, 1)
        ax = np.abs(sig.x)
        bound = 0.5 * float(q._k2 @ ax) * radius + float(q._k3 @ ax) / CUBIC * radius * radius
        out = np.full(t.size, np.inf)
        near = np.flatnonzero(np.abs(sig.cache["slopes"]) <= bound)
        if not near.size:
            return out
        d = evaluate_at(sig, t[near], 3)
        C = complex_coefficients(sig)
        d3 = (np.exp(np.multiply.outer(1j * t[near], np.arange(H + 1))) @ (-1j * np.arange(H + 1) ** 3 * C[:, 0])).real
        a2, a1, a0 = d3 / CUBIC, d[:, 2] * 0.5, d[:, 1]
        with np.errstate(divide="ignore", invalid="ignore"):
            disc = np.sqrt((a1 * a1 - 4.0 * a2 * a0).astype(complex))
            lz3 = np.minimum(np.abs((-a1 + disc) / (2.0 * a2)), np.abs((-a1 - disc) / (2.0 * a2)))
        out[near] = np.where(np.isfinite(lz3) & (lz3 < radius), lz3, np.inf)
        return out

    def _nodes(self, iv, tau, w, which=None):
        """Nodes and weights of one rule on every interval (or on the intervals ``which``)."""
        mid, half = (iv.mid, iv.half) if which is None else (iv.mid[which], iv.half[which])
        return (mid[:, None] + half[:, None] * tau).ravel(), (half[:, None] * w).ravel()

    def _estimate(self, iv):
        """The plain rule (nodes, weights, S, u), its per-interval force sums A and the difference to the
        embedded n/2 rule per interval, relative to the largest force coefficient."""
        tau, w, n_main = self.q._rules.embedded
        theta_all, weight_all = self._nodes(iv, tau, w)
        S_all = self.q.basis.synthesis(theta_all)
        u_all = S_all @ self._sig.x
        m, k = iv.t.size, S_all.shape[1]
        f = ((S_all * self.q._scale) * (weight_all * self.q.law.force(u_all))[:, None]).reshape(m, tau.size, k)
        A = f[:, :n_main].sum(axis=1)
        B = f[:, n_main:].sum(axis=1)
        keep = np.tile(np.arange(tau.size) < n_main, m)
        theta, weight, u = theta_all[keep], weight_all[keep], u_all[keep]
        self._fscale = max(float(np.abs(A.sum(axis=0)).max()), np.finfo(float).tiny)
        est = np.abs(A - B).max(axis=1) / self._fscale
        return (theta, weight, S_all[keep], u), A, est

    def _triggers(self, sig, iv):
        """Geometric triggers per interval, the cubic scales at the zeros and the valley candidates."""
        o = self.q.options
        lens = iv.lens
        short = o.graded_trigger_zero * lens
        geo = (_previous(lens) < short) | (_following(lens) < short)
        lz3 = self._cubic_scales(sig, iv.t)
        geo |= (lz3 < short) | (_following(lz3) < short)
        cells, est = valley_cells(self.q, sig)
        if not cells.size or est.min() >= o.graded_trigger * lens.max():
            return geo, lz3, cells[:0]
        vidx = interval_of(iv.t, self.q._grid[cells])
        near = est < o.graded_trigger * lens[vidx]
        geo[vidx[near]] = True
        return geo, lz3, cells[near]

    def _crossing_rule(self, sig, iv):
        """Plain, doubled or graded, interval by interval (module docstring)."""
        o = self.q.options
        geo, lz3, cells = self._triggers(sig, iv)
        plain, A, est = self._estimate(iv)
        flagged = geo | (est >= o.graded_estimate_tol)
        if not flagged.any():
            self.q.stats["plain"] += 1
            return plain + (A.sum(axis=0),)
        n = self.q._tau.size
        parts = [_select(plain, np.repeat(~flagged, n), A[~flagged].sum(axis=0))] if (~flagged).any() else []
        fine = flagged & ~geo & (est < o.graded_estimate_tol2)      # smooth but not resolved: try 2n points
        tried = fine.copy()
        if fine.any():
            fine, part = self._doubled(iv, fine, plain, A, est)
            if part is not None:
                parts.append(part)
        bad = flagged & ~fine
        if bad.any():
            lz, narrow = self._scales(sig, iv, lz3, cells)
            late = bad & ~narrow & ~tried & (est < o.graded_estimate_tol2)
            if late.any():
                parts.append(self._nodes(iv, *self.q._rules.double["both"], late))
            panels = []
            for i in np.flatnonzero(bad & ~late):
                self._panels(iv, i, lz, panels)
            if panels:
                parts.append((np.concatenate([p[0] for p in panels]), np.concatenate([p[1] for p in panels])))
            self.q.stats["graded" if (bad & ~late).any() else "double"] += 1
        else:
            self.q.stats["double"] += 1
        return self._assemble(parts)

    def _doubled(self, iv, fine, plain, A, est):
        """Which intervals the 2n-point rule resolves (its difference d to the n-point rule: d^2 / est below
        ``graded_target``, the next error for a convergence rate that does not slow down), and their part."""
        tau2, w2 = self.q._rules.double["both"]
        theta, weight = self._nodes(iv, tau2, w2, fine)
        S = self.q.basis.synthesis(theta)
        u = S @ self._sig.x
        k = S.shape[1]
        C = ((S * self.q._scale) * (weight * self.q.law.force(u))[:, None]).reshape(-1, tau2.size, k).sum(axis=1)
        est2 = np.abs(C - A[fine]).max(axis=1) / self._fscale
        good = est2 * est2 < self.q.options.graded_target * est[fine]
        ok = np.zeros_like(fine)
        ok[np.flatnonzero(fine)[good]] = True
        if not good.any():
            return ok, None
        return ok, _select((theta, weight, S, u), np.repeat(good, tau2.size), C[good].sum(axis=0))

    def _scales(self, sig, iv, lz3, cells):
        """Scale of the nearest singularity at every zero, and which intervals hold a narrow feature.

        Also stores, per interval, the near-real complex zeros (and valleys) to split it at.
        """
        o = self.q.options
        t, lens = iv.t, iv.lens
        cz = complex_zeros(sig.x, o.graded_strip, o.graded_coefficient_floor)
        if cz.size:
            d = np.abs(np.angle(np.exp(1j * (cz.real[:, None] - t[None, :]))))
            cz = cz[~np.any((d < o.graded_same_zero) & (cz.imag[:, None] < o.graded_same_zero), axis=1)]
        lz = np.minimum(np.minimum(_previous(lens), lens), lz3)
        if cz.size:
            dc = np.abs(np.angle(np.exp(1j * (cz.real[None, :] - t[:, None]))) + 1j * cz.imag[None, :])
            lz = np.minimum(lz, dc.min(axis=1))
        narrow = (lz < o.graded_trigger_zero * lens) | (_following(lz) < o.graded_trigger_zero * lens)
        inside = [[] for _ in range(t.size)]
        if cz.size:
            ar = np.where(cz.real < t[0], cz.real + TWO_PI, cz.real)
            idx = interval_of(t, cz.real)
            narrow[idx[cz.imag < o.graded_trigger * lens[idx]]] = True
            for a, bk, i in zip(ar, cz.imag, idx):
                if bk < o.graded_trigger * lens[i] and min(a - t[i], iv.ends[i] - a) > bk:
                    inside[i].append((a, bk))
        te, _, le = valleys(self.q, sig, cells, o.graded_min_scale)
        if te.size:
            vidx = interval_of(t, te)
            narrow[vidx[le < o.graded_trigger * lens[vidx]]] = True
            tv = np.where(te < t[0], te + TWO_PI, te)
            for a, scale, i in zip(tv, le, vidx):          # valleys the root finder may have merged (tangency)
                if not inside[i] and scale < o.graded_trigger * lens[i]:
                    inside[i].append((a, scale))
        self._inside = inside
        return lz, narrow

    def _panels(self, iv, i, lz, out):
        """Graded panels of the interval i: split at its near-real complex zeros, graded towards each."""
        o = self.q.options
        a, b, length = iv.t[i], iv.ends[i], iv.lens[i]
        tz, tr = o.graded_trigger_zero, o.graded_trigger
        la = lz[i] if lz[i] < tz * length else np.inf
        j = (i + 1) % iv.t.size
        lb = lz[j] if lz[j] < tz * length else np.inf
        pts = sorted(self._inside[i])
        if not pts and not (np.isfinite(la) or np.isfinite(lb)):
            out.append(self._nodes(iv, *self.q._rules.double["both"], [i]))   # the estimate failed, no structure found
            return
        ends = [(a, (True, la, tz))] + [(p, (False, s, tr)) for p, s in pts] + [(b, (True, lb, tz))]
        for (p0, e0), (p1, e1) in zip(ends[:-1], ends[1:]):
            self.q._rules.graded(p0, p1, e0, e1, out)

    def _assemble(self, parts):
        """One rule from its parts: (theta, weight, S, u, F) pieces already summed, (theta, weight) pieces not."""
        done = [p for p in parts if len(p) == RULE_FIELDS]
        todo = [p for p in parts if len(p) == 2]
        if todo:
            theta = np.concatenate([p[0] for p in todo])
            weight = np.concatenate([p[1] for p in todo])
            S = self.q.basis.synthesis(theta)
            u = S @ self._sig.x
            done.append((theta, weight, S, u, (S * self.q._scale).T @ (weight * self.q.law.force(u))))
        if len(done) == 1:
            return done[0]
        return (np.concatenate([p[0] for p in done]), np.concatenate([p[1] for p in done]),
                np.vstack([p[2] for p in done]), np.concatenate([p[3] for p in done]), sum(p[4] for p in done))

    def _one_signed_rule(self, sig):
        """No zero crossing: the grid rule unless a valley of |u| is narrower than the grid resolves
        or the half-grid estimate disagrees; then panels between the complex zeros of u."""
        o = self.q.options
        _, est = valley_cells(self.q, sig)
        if not (est.size and est.min() * self.q.basis.N < o.graded_grid_scale) \
                and self._grid_estimate(sig.u) < o.graded_estimate_tol:
            return None
        cz = complex_zeros(sig.x, o.graded_strip, o.graded_coefficient_floor)
        if not cz.size:
            return None
        order = np.argsort(cz.real)
        a_, l_ = cz.real[order], cz.imag[order]
        out = []
        for a, b, la, lb in zip(a_, np.append(a_[1:], a_[0] + TWO_PI), l_, np.append(l_[1:], l_[0])):
            self.q._rules.graded(a, b, (False, la, o.graded_trigger), (False, lb, o.graded_trigger), out)
        self.q.stats["graded"] += 1
        return self._assemble([(np.concatenate([p[0] for p in out]), np.concatenate([p[1] for p in out]))])

    def _grid_estimate(self, u) -> float:
        """|trapezoidal rule on the grid - on every other sample| / max |F| (0 for an odd grid)."""
        E, N = self.q.basis.E, self.q.basis.N
        if N % 2:
            return 0.0
        f = self.q.law.force(u)
        full = self.q.basis.P @ f
        half = self.q._scale * (E[::2].T @ f[::2]) * (2.0 * TWO_PI / N)
        return float(np.abs(full - half).max()) / max(float(np.abs(full).max()), np.finfo(float).tiny)


def _previous(v):
    """v[i - 1] (cyclic)."""
    return np.concatenate((v[-1:], v[:-1]))


def _following(v):
    """v[i + 1] (cyclic)."""
    return np.concatenate((v[1:], v[:1]))


def _select(rule, mask, F):
    """The nodes ``mask`` of a rule (theta, weight, S, u), with their force sum F."""
    return rule[0][mask], rule[1][mask], rule[2][mask], rule[3][mask], F


__all__ = ["RuleSelector", "Intervals"]
