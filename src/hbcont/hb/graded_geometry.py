"""Geometry of a periodic signal near zero: its zero crossings, valleys, extrema and complex zeros.

What the graded quadrature (:mod:`hbcont.hb.graded`) and the grazing monitors
(:mod:`hbcont.hb.grazing`) need to know about ``u(theta) = S(theta) x``:

* :func:`find_zeros` — every real zero crossing, including two inside one grid cell (a pair
  being born) and three inside one grid cell (a zero at which a pair of extrema is being born,
  the "near-triple zero"), which the plain zero finder of
  :class:`~hbcont.hb.zero_crossing.ZeroCrossingQuadrature` misses;
* :func:`valleys` — local minima of |u| close to zero (no crossing there yet);
* :func:`extrema` — all local extrema with their *signed margin*
  ``s = u_e sign(u''_e) / max|u|``: s > 0 a valley of |u|, s < 0 a peak of |u| (for a small
  one: the short interval between the two zeros of a pair); s changes sign continuously at a
  grazing point;
* :func:`complex_zeros` — the zeros a + ib of the trigonometric polynomial near the real axis
  (roots of the degree-2H polynomial z^H u(z)), the near-singularities of |u|^(e-1).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

TWO_PI = 2.0 * np.pi


@dataclass
class Signal:
    """A signal and its first two derivatives, on the sample grid and as coefficients.

    Attributes
    ----------
    x, dx, ddx : (2H+1,) arrays
        Coefficients of u, u', u''.
    u, v, w : (N,) arrays
        u, u', u'' on the grid.
    zeros : (z,) array or None
        The zero crossings (filled by :func:`find_zeros`).
    cache : dict
        Per-signal results (valleys, extrema, rules) computed once.
    """

    x: np.ndarray
    dx: np.ndarray
    ddx: np.ndarray
    u: np.ndarray
    v: np.ndarray
    w: np.ndarray
    zeros: np.ndarray | None = None
    cache: dict = field(default_factory=dict)


def make_signal(basis, x) -> Signal:
    """The :class:`Signal` of coefficients x (one grid synthesis for u, u', u'').

    Parameters
    ----------
    basis : HarmonicBasis
    x : (2H+1,) array

    Returns
    -------
    Signal
    """
    dx = basis.D @ x
    ddx = basis.D @ dx
    grid = _grid_matrices(basis) @ x
    return Signal(x, dx, ddx, grid[0], grid[1], grid[2])


_GRIDS = {}


def _grid_matrices(basis) -> np.ndarray:
    """(3, N, 2H+1): the grid synthesis of u, u' and u'' (built once per basis)."""
    key = (basis.H, basis.N)
    if key not in _GRIDS:
        _GRIDS[key] = np.stack([basis.E, basis.E @ basis.D, basis.E @ basis.D @ basis.D])
    return _GRIDS[key]


def complex_coefficients(sig: Signal) -> np.ndarray:
    """``C_k`` with ``u = Re sum_k C_k e^{i k theta}`` (k = 0..H), and the same for u' and u'' (cached).

    Parameters
    ----------
    sig : Signal

    Returns
    -------
    (H+1, 3) complex array
    """
    if "C" not in sig.cache:
        x = sig.x
        H = (x.size - 1) // 2
        k = np.arange(H + 1)
        C = np.empty(H + 1, dtype=complex)
        C[0] = x[0]
        C[1:] = x[1::2] - 1j * x[2::2]
        sig.cache["C"] = np.column_stack([C, 1j * k * C, -(k * k) * C])
    return sig.cache["C"]


def evaluate_at(sig: Signal, theta, columns: int = 2) -> np.ndarray:
    """u, u' (and u'' for ``columns = 3``) at the phases theta, by complex exponentials.

    Parameters
    ----------
    sig : Signal
    theta : array_like
        Phases.
    columns : int
        2 (u, u') or 3 (u, u', u'').

    Returns
    -------
    (len(theta), columns) array
    """
    C = complex_coefficients(sig)
    H = C.shape[0] - 1
    return (np.exp(np.multiply.outer(1j * np.asarray(theta, dtype=float), np.arange(H + 1))) @ C[:, :columns]).real


def _newton(q, sig, a, c, pos_a, t0):
    """Newton from the interpolated starts; the safeguarded refinement when a step leaves its bracket.

    Returns the zeros and u' there (None after the safeguarded refinement)."""
    tol = q.options.zero_step / max(1.0, q.basis.H) ** 0.5
    t = t0
    for _ in range(q.newton_iterations):
        g = evaluate_at(sig, t)
        step = g[:, 0] / g[:, 1]
        t = t - step
        if not np.abs(step).max() >= tol:             # converged (or nan: checked below)
            break
    if np.all(np.isfinite(t)) and np.all((t >= a) & (t <= c)) and np.abs(step).max() < tol:
        return t, g[:, 1]
    return q._refine(sig.x, sig.dx, a, c, pos_a, t0), None


def _hidden_pairs(q, sig, pos, posn):
    """Brackets of two zeros inside one grid cell of equal end signs (the plain finder's rule)."""
    b, h, nxt = q.basis, q._h, q._next
    u, v = sig.u, sig.v
    vpos = v > 0
    hidden = np.flatnonzero((pos == posn) & (vpos != vpos[nxt]))
    if hidden.size:
        bound = 0.5 * float(q._k2 @ np.abs(sig.x)) * h * h
        hidden = hidden[np.minimum(np.abs(u[hidden]), np.abs(u[nxt][hidden])) <= bound]
    if not hidden.size:
        return None
    hlo = q._grid[hidden]
    te = q._refine(sig.dx, sig.ddx, hlo, hlo + h, v[hidden] > 0, hlo + 0.5 * h)
    split = (b.synthesis(te) @ sig.x) * u[hidden] < 0
    if not split.any():
        return None
    hlo, te, hpos = hlo[split], te[split], pos[hidden][split]
    return (np.concatenate([hlo, te]), np.concatenate([te, hlo + h]), np.concatenate([hpos, ~hpos]),
            np.concatenate([0.5 * (hlo + te), 0.5 * (te + hlo + h)]))


def _triple_cells(q, sig, cells, pos):
    """Sign-change cells that hold three zeros: u' keeps its sign at the ends but vanishes twice inside.

    Returns (positions in ``cells``, brackets a, c, pos_a, start) or None.
    """
    b, h, nxt = q.basis, q._h, q._next
    v, w = sig.v, sig.w
    vpos, wpos = v > 0, w > 0
    tri = np.flatnonzero((vpos[cells] == vpos[nxt][cells]) & (wpos[cells] != wpos[nxt][cells]))
    if tri.size:
        bound = 0.5 * float(q._k3 @ np.abs(sig.x)) * h * h        # |u'''| <= sum k^3 |x_k|
        tri = tri[np.minimum(np.abs(v[cells[tri]]), np.abs(v[nxt][cells[tri]])) <= bound]
    if not tri.size:
        return None
    cc = cells[tri]
    clo = q._grid[cc]
    dddx = b.D @ sig.ddx
    tw = q._refine(sig.ddx, dddx, clo, clo + h, w[cc] > 0, clo + 0.5 * h)         # the inflection
    two = np.sign(b.synthesis(tw) @ sig.dx) != np.sign(v[cc])
    if not two.any():
        return None
    tri, cc, clo, tw = tri[two], cc[two], clo[two], tw[two]
    vp = v[cc] > 0
    e1 = q._refine(sig.dx, sig.ddx, clo, tw, vp, 0.5 * (clo + tw))
    e2 = q._refine(sig.dx, sig.ddx, tw, clo + h, ~vp, 0.5 * (tw + clo + h))
    u1, u2 = b.synthesis(e1) @ sig.x, b.synthesis(e2) @ sig.x
    ok = (np.sign(u1) != np.sign(sig.u[cc])) & (np.sign(u2) != np.sign(u1))
    if not ok.any():
        return None
    clo, e1, e2, p0 = clo[ok], e1[ok], e2[ok], pos[cc[ok]]
    return (tri[ok], np.concatenate([clo, e1, e2]), np.concatenate([e1, e2, clo + h]),
            np.concatenate([p0, ~p0, p0]), np.concatenate([0.5 * (clo + e1), 0.5 * (e1 + e2), 0.5 * (e2 + clo + h)]))


def find_zeros(q, sig: Signal) -> np.ndarray:
    """Sorted zero crossings of the signal in [0, 2 pi), stored in ``sig.zeros``.

    Simple zeros are bracketed by sign changes on the grid and a pair inside one cell by the
    cell's extremum (as :meth:`ZeroCrossingQuadrature.zeros`).  Three zeros inside one cell
    (u ~ b s + c s^3 with b small: a pair of extrema being born at a zero) are found from a sign
    change of u'' inside a sign-change cell whose u' keeps its sign, one derivative up: missing
    them makes the residual jump.  Each zero is refined by safeguarded Newton.

    Parameters
    ----------
    q : ZeroCrossingQuadrature
        Supplies the grid and the safeguarded Newton refinement.
    sig : Signal

    Returns
    -------
    (z,) array
    """
    h, nxt = q._h, q._next
    u = sig.u
    pos = u > 0
    posn = pos[nxt]
    cells = np.flatnonzero(pos != posn)
    lo = q._grid[cells]
    a, c, pos_a = lo, lo + h, pos[cells]
    t0 = lo + h * u[cells] / (u[cells] - u[nxt][cells])
    if cells.size:
        triple = _triple_cells(q, sig, cells, pos)
        if triple is not None:
            keep = np.ones(a.size, dtype=bool)
            keep[triple[0]] = False
            a, c, pos_a, t0 = (np.concatenate([arr[keep], extra]) for arr, extra in zip((a, c, pos_a, t0), triple[1:]))
    hidden = _hidden_pairs(q, sig, pos, posn)
    if hidden is not None:
        a, c, pos_a, t0 = (np.concatenate([arr, extra]) for arr, extra in zip((a, c, pos_a, t0), hidden))
    if not a.size:
        sig.zeros, sig.cache["slopes"] = np.zeros(0), np.zeros(0)
        return sig.zeros
    t, slopes = _newton(q, sig, a, c, pos_a, t0)
    order = np.argsort(t)
    sig.zeros = t[order]
    sig.cache["slopes"] = slopes[order] if slopes is not None else evaluate_at(sig, sig.zeros)[:, 1]
    return sig.zeros


def interval_of(t: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Index i of the interval [t_i, t_{i+1}) (cyclic) holding each phase theta.

    Parameters
    ----------
    t : (z,) array
        Sorted zero crossings, z >= 1.
    theta : array
        Phases in [0, 2 pi).

    Returns
    -------
    int array, the shape of ``theta``
    """
    tv = np.where(theta < t[0], theta + TWO_PI, theta)
    return np.clip(np.searchsorted(t, tv, side="right") - 1, 0, t.size - 1)


def _refined_extrema(q, sig, cells):
    """Phases, values and second derivatives of u at the extrema inside the given grid cells."""
    lo = q._grid[cells]
    te = q._refine(sig.dx, sig.ddx, lo, lo + q._h, sig.v[cells] > 0, lo + 0.5 * q._h)
    S = q.basis.synthesis(te)
    return te, S @ sig.x, S @ sig.ddx


def valley_cells(q, sig: Signal):
    """Grid cells holding a local minimum of |u| without a crossing, and the grid estimate of its scale.

    The estimate ``sqrt(2 min|u| / |u''|)`` at the cell's ends is at most about the true scale
    l = sqrt(2 |u_e / u''_e|) plus the grid spacing, so it flags every narrow valley.

    Parameters
    ----------
    q : ZeroCrossingQuadrature
    sig : Signal

    Returns
    -------
    (cells, estimate) : int array and float array
    """
    u, v, nxt = sig.u, sig.v, q._next
    vp, up = v > 0, u > 0
    cells = np.flatnonzero((vp != vp[nxt]) & (up == up[nxt]) & (u * v[nxt] > 0))
    with np.errstate(divide="ignore", invalid="ignore"):
        est = np.sqrt(2.0 * np.minimum(np.abs(u[cells]), np.abs(u[nxt][cells])) / np.abs(sig.w[cells]))
    return cells, np.where(np.isfinite(est), est, np.inf)


def valleys(q, sig: Signal, cells, min_scale: float):
    """The local minima of |u| in the given grid cells: (theta_e, u_e, scale l = sqrt(2 |u_e / u''_e|)).

    Parameters
    ----------
    q : ZeroCrossingQuadrature
    sig : Signal
    cells : int array
        Candidate cells (:func:`valley_cells`).
    min_scale : float
        Floor of the scale (an exact tangency).

    Returns
    -------
    (theta, u_e, scale) : three arrays
    """
    if not np.size(cells):
        return np.zeros(0), np.zeros(0), np.zeros(0)
    te, ue, uppe = _refined_extrema(q, sig, cells)
    keep = (np.sign(ue) == np.sign(sig.u[cells])) & (ue * uppe > 0)
    te, ue, uppe = te[keep], ue[keep], uppe[keep]
    scale = np.maximum(np.sqrt(2.0 * np.abs(ue / uppe)), min_scale)
    return np.mod(te, TWO_PI), ue, scale


def extrema(q, sig: Signal):
    """All local extrema of u: phases and signed margins ``s = u_e sign(u''_e) / max|u|``.

    From sign changes of u' on the grid, and one more in every interval between zero crossings
    where the grid saw none (two extrema inside one cell, next to a near-triple zero).

    Parameters
    ----------
    q : ZeroCrossingQuadrature
    sig : Signal

    Returns
    -------
    (theta, s) : two arrays
    """
    if "extrema" in sig.cache:
        return sig.cache["extrema"]
    top = float(np.max(np.abs(sig.u))) or 1.0
    vp = sig.v > 0
    cells = np.flatnonzero(vp != vp[q._next])
    te, ue, uppe = _refined_extrema(q, sig, cells) if cells.size else (np.zeros(0),) * 3
    te = np.mod(te, TWO_PI)
    t = sig.zeros if sig.zeros is not None else np.zeros(0)
    if t.size >= 2:     # every zero interval holds an extremum: the grid misses two inside one cell
        ends = np.append(t[1:], t[0] + TWO_PI)
        bare = ~np.any(np.mod(te[None, :] - t[:, None], TWO_PI) < (ends - t)[:, None], axis=1)
        if bare.any():
            a, c = t[bare], ends[bare]
            th = q._refine(sig.dx, sig.ddx, a, c, evaluate_at(sig, a)[:, 1] > 0, 0.5 * (a + c))
            val = evaluate_at(sig, th, 3)
            te, ue, uppe = (np.append(te, np.mod(th, TWO_PI)), np.append(ue, val[:, 0]), np.append(uppe, val[:, 2]))
    out = (te, ue * np.sign(uppe) / top)
    sig.cache["extrema"] = out
    return out


def complex_zeros(x, strip: float, floor: float) -> np.ndarray:
    """Zeros theta = a + ib, 0 < b < strip, of the trigonometric polynomial with real coefficients x.

    With z = exp(i theta), z^H u is a polynomial of degree 2H; its roots off the unit circle come
    in pairs z, 1/conj(z) and are the complex-conjugate zero pairs of u (those with |z| < 1 give
    b > 0).  Eigenvalues of the companion matrix.

    Parameters
    ----------
    x : (2H+1,) array
    strip : float
        Largest imaginary part kept.
    floor : float
        Leading and trailing coefficients below ``floor`` times the largest are dropped.

    Returns
    -------
    (k,) complex array
        Real parts in [0, 2 pi).
    """
    H = (x.size - 1) // 2
    c = np.empty(2 * H + 1, dtype=complex)
    c[H] = x[0]
    ck = 0.5 * (x[1::2] - 1j * x[2::2])
    c[H + 1:] = ck
    c[:H] = np.conj(ck[::-1])
    coef = c[::-1]
    top = np.abs(coef).max()
    if top == 0.0:
        return np.zeros(0, dtype=complex)
    nz = np.flatnonzero(np.abs(coef) > floor * top)
    coef = coef[nz[0]:nz[-1] + 1]
    if coef.size < 2:
        return np.zeros(0, dtype=complex)
    n = coef.size - 1
    A = np.zeros((n, n), dtype=complex)
    A[0] = -coef[1:] / coef[0]
    A[np.arange(1, n), np.arange(n - 1)] = 1.0
    z = np.linalg.eigvals(A)
    z = z[np.abs(z) > 0]
    th = -1j * np.log(z)
    th = th[(th.imag > 0) & (th.imag < strip)]
    return np.mod(th.real, TWO_PI) + 1j * th.imag


__all__ = ["Signal", "make_signal", "complex_coefficients", "evaluate_at", "find_zeros", "valley_cells", "valleys", "extrema", "complex_zeros", "interval_of"]
