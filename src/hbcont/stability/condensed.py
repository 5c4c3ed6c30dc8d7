"""Floquet exponents through the hull's receptance: Hill's method condensed onto the isolator.

A Floquet solution ``dDelta = e^{s T} sum_{|j| <= H} D_j e^{i j Omega T}`` of the ship's
variational equations (:mod:`hbcont.hb.ship_variational`), with the hull eliminated harmonic by
harmonic through its receptance (:mod:`hbcont.hb.condensed_hull`), gives with ``lam_j = s + i j Omega``

    T(s)_{jl} = lam_j^2 delta_jl + D(lam_j) [k_{j-l} + lam_l c_{j-l}],   D(lam) = 1 + lam^2 G(lam),

a nonlinear eigenproblem of size 2H+1 whatever the number of hull modes: the Schur complement of
the full Hill matrix (all modes, window H), so its zeros are the full Hill eigenvalues and T(0) is
the harmonic-balance Jacobian (a multiplier is 1 exactly at the located folds).  k_m, c_m are the
Fourier coefficients of the spring and damper slopes along the orbit (``PeriodicLinearSystem.h``).

Row j of T has a pole where lam_j is a root r of a hull group's p_g; every row is multiplied by
``sigma_j = lam_j - r_j`` (r_j the pole nearest lam_j), with the pole cancelled analytically, so
``T^ = diag(sigma) T`` is holomorphic there and has the same zeros.  The zeros are found by
Newton on det T^ (step ``-1 / tr(T^-1 T^')``, batched over all points and starts):

* the isolator's two exponents from the two best-centred, distinct eigenvalues of the rigid-base
  Hill problem (D = 1: the equipment on its isolator over a fixed base, a quadratic eigenproblem
  of size 2H+1), re-centred on the central harmonic once;
* each coupled hull group's exponent from its pole (the first step is the first-order
  perturbation formula); its conjugate, and the uncoupled pairs of equal-frequency groups, which
  sit exactly at the poles, complete the set.

A point is accepted when every Newton run converged, the multipliers of the runs are distinct
(every exponent found once: the count is exact), and the isolator eigenvectors carry at most
``StabilityOptions.condensed_edge_tol`` of their energy in the outermost harmonic of the window
(the window resolves the isolator; else the point is *unresolved*: the monodromy takes it).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..options import StabilityOptions
from ..hb.variational import PeriodicLinearSystem
from .hill import _toeplitz_index, floquet_exponents_batch

#: a padding group that never couples (its poles far from every lam)
FAR_POLE = 1e6
#: the Newton phase probe of the inverse iteration (any vector with no special structure)
PROBE_PHASE = 0.7
#: a start exactly on a pole is moved off it by this relative amount
POLE_OFFSET = 1e-9
#: a rigid-base exponent with Im within this fraction of Omega of 0 or Omega / 2 is real-type
REAL_TYPE_TOL = 1e-6


@dataclass
class Window:
    """The stacked data of a batch of points (one window H_s for all).

    Attributes
    ----------
    K, C : (P, nb, nb) complex arrays
        Toeplitz matrices ``[k_{j-l}]``, ``[c_{j-l}]``, j, l = -H_s..H_s.
    j : (nb,) int array
    Omega : (P,) array
        Base frequencies.
    a, z, X2 : (P, G) arrays
        The explicit hull groups of each point (padded with groups that do not couple).
    roots, other : (P, 2G) complex arrays
        Their poles (r_plus then r_minus) and the other pole of the same group.
    A : (P, FAR_TERMS) array
        Far-field moments of G of each point.
    """

    K: np.ndarray
    C: np.ndarray
    j: np.ndarray
    Omega: np.ndarray
    a: np.ndarray
    z: np.ndarray
    X2: np.ndarray
    roots: np.ndarray
    other: np.ndarray
    A: np.ndarray


def build_window(systems, Hs: int, lam_max) -> Window:
    """Stack the condensed problems of ``systems`` (each with ``hull``) in the window H_s.

    Parameters
    ----------
    systems : sequence of PeriodicLinearSystem
        The points' variational systems; term 0 of ``h`` the spring slope, term 1 the damper slope.
    Hs : int
        Window (harmonics -H_s..H_s); ``h`` must hold coefficients up to 2 H_s.
    lam_max : (P,) array
        Largest |lam| each point's solve will meet (sets the explicit groups).

    Returns
    -------
    Window
    """
    hull = systems[0].hull
    h = np.array([ps.h[:2, :2 * Hs + 1] for ps in systems])
    idx, neg = _toeplitz_index(Hs)
    T = h[..., idx]
    T = np.where(neg, np.conj(T), T)
    n_exp = np.array([hull.explicit(w) for w in lam_max], dtype=int)
    G = max(int(n_exp.max()), 1)
    valid = np.arange(G)[None, :] < n_exp[:, None]
    take = np.minimum(np.arange(G), max(hull.groups - 1, 0))

    def pick(v, fill):
        return np.where(valid, v[take], fill) if hull.groups else np.full(valid.shape, fill)

    rp, rm = pick(hull.r_plus, 1j * FAR_POLE), pick(hull.r_minus, -1j * FAR_POLE)
    return Window(T[:, 0], T[:, 1], np.arange(-Hs, Hs + 1), np.array([ps.Omega for ps in systems], dtype=float),
                  pick(hull.a, 0.0), pick(hull.z, 0.0), pick(hull.Xi ** 2, FAR_POLE ** 2),
                  np.concatenate([rp, rm], axis=1), np.concatenate([rm, rp], axis=1),
                  np.array([hull.far_moments(n) for n in n_exp]))


def scaled_receptance(w: Window, lam, pt):
    """``sigma``, ``D^ = sigma D`` and ``dD^/dlam`` for lam (B, nb) of points pt (B,) (module docstring).

    ``D^ = sigma (1 + lam^2 G_rest) + lam^2 a_g / (lam - r'_g)`` with g the group of the nearest pole r
    and r'_g its other pole, so D^ is finite and accurate at the pole.

    Parameters
    ----------
    w : Window
    lam : (B, nb) complex array
    pt : (B,) int array

    Returns
    -------
    (sigma, Dh, dDh) : three (B, nb) complex arrays
    """
    L = lam[..., None]
    roots, other = w.roots[pt], w.other[pt]
    near = np.argmin(np.abs(L - roots[:, None, :]), axis=-1)                    # (B, nb)
    r = np.take_along_axis(roots, near, axis=1)
    r2 = np.take_along_axis(other, near, axis=1)
    G = w.a.shape[1]
    g = near % G
    a, z, X2 = w.a[pt][:, None, :], w.z[pt][:, None, :], w.X2[pt][:, None, :]
    rest = np.arange(G)[None, None, :] != g[..., None]
    with np.errstate(divide="ignore", invalid="ignore"):
        p = L * L + z * L + X2
        t = np.where(rest, a / p, 0.0)
        dt = np.where(rest, -t * (2.0 * L + z) / p, 0.0)
    Gr, dGr = t.sum(axis=-1), dt.sum(axis=-1)
    A = w.A[pt]
    if A.any():
        Gf, dGf = np.zeros_like(lam), np.zeros_like(lam)
        for m in range(A.shape[1] - 1, -1, -1):                                # far field, Horner
            dGf = dGf * lam + Gf
            Gf = Gf * lam + A[:, m:m + 1]
        Gr, dGr = Gr + Gf, dGr + dGf
    an = np.take_along_axis(w.a[pt], g, axis=1)
    sig = lam - r
    l2 = lam * lam
    q = an / (lam - r2)
    base = 1.0 + l2 * Gr
    Dh = sig * base + l2 * q
    dDh = base + sig * (2.0 * lam * Gr + l2 * dGr) + 2.0 * lam * q - l2 * q / (lam - r2)
    return sig, Dh, dDh


def operator(w: Window, s, pt):
    """T^(s) and what T^'(s) v needs, for items (s, pt).

    Parameters
    ----------
    w : Window
    s : (B,) complex array
        Trial exponents.
    pt : (B,) int array
        Their points.

    Returns
    -------
    (T, parts)
        T (B, nb, nb) complex; parts = (N, C, Dh, dDh, diag') with
        ``T^' v = dDh (N v) + Dh (C v) + diag' v``.
    """
    lam = s[:, None] + 1j * w.j[None, :] * w.Omega[pt][:, None]
    sig, Dh, dDh = scaled_receptance(w, lam, pt)
    C = w.C[pt]
    N = w.K[pt] + C * lam[:, None, :]
    T = Dh[:, :, None] * N
    d = np.arange(w.j.size)
    T[:, d, d] += sig * lam * lam
    return T, (N, C, Dh, dDh, lam * lam + 2.0 * sig * lam)


def derivative_times(parts, v):
    """``T^'(s) v`` from the parts of :func:`operator`.

    Parameters
    ----------
    parts : tuple
    v : (B, nb) complex array

    Returns
    -------
    (B, nb) complex array
    """
    N, C, Dh, dDh, dg = parts
    return dDh * np.einsum("bjl,bl->bj", N, v) + Dh * np.einsum("bjl,bl->bj", C, v) + dg * v


def newton(w: Window, s0, pt, options: StabilityOptions):
    """Batched Newton on the bordered eigenproblem ``T^(s) v = 0``, ``c^H v = 1`` (one solve per step).

    ``[[T^, T^' v], [c^H, 0]] [dv; ds] = -[T^ v; c^H v - 1]``, c the normalised first vector
    ``T^(s0)^-1 p`` (one inverse iteration from a fixed probe p); steps in s capped at Omega / 4.

    Parameters
    ----------
    w : Window
    s0 : (B,) complex array
        Starts.
    pt : (B,) int array
        Their points.
    options : StabilityOptions
        ``condensed_tol`` (converged when |ds| <= tol max(1, Omega)) and ``condensed_max_iter``.

    Returns
    -------
    (s, ok, v)
        The roots, converged flags and the normalised eigenvectors (the isolator's harmonics
        D_j, (B, nb)).
    """
    s = np.array(s0, dtype=complex)
    B, nb = s.size, w.j.size
    Om = w.Omega[pt]
    T, _ = operator(w, s, pt)
    probe = np.exp(PROBE_PHASE * 1j * np.arange(nb)) / np.sqrt(nb)
    v = _solve(T, np.broadcast_to(probe, (B, nb)))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    c = v.conj()
    done = np.zeros(B, dtype=bool)
    M = np.zeros((B, nb + 1, nb + 1), dtype=complex)
    M[:, nb, :nb] = c
    for _ in range(options.condensed_max_iter):
        act = np.flatnonzero(~done & np.isfinite(s))
        if act.size == 0:
            break
        T, parts = operator(w, s[act], pt[act])
        va = v[act]
        Ma = M[act]
        Ma[:, :nb, :nb] = T
        Ma[:, :nb, nb] = derivative_times(parts, va)
        rhs = np.concatenate([-np.einsum("bjl,bl->bj", T, va), (1.0 - np.sum(c[act] * va, axis=1))[:, None]],
                             axis=1)
        d = _solve(Ma, rhs)
        ds = d[:, nb]
        cap = 0.25 * Om[act]
        scale = np.minimum(1.0, cap / np.maximum(np.abs(ds), np.finfo(float).tiny))
        s[act] += scale * ds
        v[act] = va + scale[:, None] * d[:, :nb]
        done[act] = (np.abs(ds) <= options.condensed_tol * np.maximum(1.0, Om[act])) & (scale == 1.0)
    v /= np.maximum(np.linalg.norm(v, axis=1, keepdims=True), np.finfo(float).tiny)
    return s, done & np.isfinite(s), v


def _solve(A, b):
    """Batched ``A^-1 b`` (b: (B, n)); a singular matrix (an exact root) by least squares."""
    try:
        return np.linalg.solve(A, b[..., None])[..., 0]
    except np.linalg.LinAlgError:
        return np.stack([np.linalg.lstsq(Ai, bi, rcond=None)[0] for Ai, bi in zip(A, b)])


def rigid_base_starts(systems, Hs: int):
    """The isolator's two exponents on a rigid base (D = 1) per point, by the library's batched Hill method.

    Complex ones are moved by multiples of i Omega to the copies nearest the mean isolator's
    frequencies +- (k_0 - c_0^2 / 4)^(1/2) (best centred on the central harmonic).

    ``Delta'' + k(t) Delta + c(t) Delta' = 0`` (the equipment on its isolator over a fixed base), state
    [Delta, Delta'], window H_s, copies picked by the smallest |Im| (:func:`hbcont.stability.hill.
    floquet_exponents_batch`, the odd-harmonic block for half-wave symmetric orbits).

    Parameters
    ----------
    systems : sequence of PeriodicLinearSystem
        The points (terms 0 and 1 of ``h``: spring and damper slopes).
    Hs : int
        Window.

    Returns
    -------
    (P, 2) complex array
    """
    A0 = np.array([[0.0, 1.0], [0.0, 0.0]])
    B = np.array([[0.0, -1.0], [0.0, -1.0]])
    R = np.eye(2)
    rigid = [PeriodicLinearSystem(A0, B, R, ps.h[:2], ps.Omega) for ps in systems]
    ex = np.array(floquet_exponents_batch(rigid, Hs))
    ex = np.take_along_axis(ex, np.argsort(-ex.imag, axis=1), axis=1)
    k0 = np.array([ps.h[0, 0].real for ps in systems])
    c0 = np.array([ps.h[1, 0].real for ps in systems])
    w0 = np.sqrt(np.maximum(k0 - 0.25 * c0 * c0, 0.0))             # the mean isolator's frequency
    Om = np.array([ps.Omega for ps in systems])[:, None]
    target = np.column_stack([w0, -w0])
    frac = np.abs(ex.imag) / Om
    real_type = (np.abs(frac) < REAL_TYPE_TOL) | (np.abs(frac - 0.5) < REAL_TYPE_TOL)
    shift = np.where(real_type, 0.0, np.rint((target - ex.imag) / Om))
    return ex + 1j * shift * Om


def edge_and_centre(w: Window, v):
    """Energy fraction of each vector in the two outermost harmonics |j| >= H_s - 1, and its harmonic centroid.

    Two, because a half-wave symmetric orbit's eigenvectors live on the even or on the odd
    harmonics only: the outermost harmonic of the even ones is H_s - 1 for odd H_s.

    Parameters
    ----------
    w : Window
    v : (B, nb) complex array

    Returns
    -------
    (edge, centre) : two (B,) arrays
    """
    e = np.abs(v) ** 2
    e = e / np.maximum(e.sum(axis=1, keepdims=True), np.finfo(float).tiny)
    return e[:, np.abs(w.j) >= w.j.max() - 1].sum(axis=1), e @ w.j
