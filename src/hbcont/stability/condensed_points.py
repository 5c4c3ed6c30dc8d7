"""Multipliers of many points through the hull's receptance (:mod:`hbcont.stability.condensed`), batched.

:func:`condensed_multipliers` solves the condensed eigenproblem of every point at once and says
per point whether it can be trusted: ``"ok"``, ``"unresolved"`` (the window H_s = H cannot hold
the isolator's eigenfunction: the monodromy must take the point) or ``"incomplete"`` (a Newton
run failed or two runs found the same exponent: the library's other routes take the point).
"""
from __future__ import annotations

import numpy as np

from ..options import StabilityOptions
from .condensed import POLE_OFFSET, build_window, edge_and_centre, newton, rigid_base_starts
from .hill_sorting import multipliers_of

OK, UNRESOLVED, INCOMPLETE = "ok", "unresolved", "incomplete"


def _lam_bound(systems, Hs):
    """A bound of |lam| over the window: isolator (Gershgorin on the rigid base), reported hull groups, H_s Omega."""
    out = []
    for ps in systems:
        k, c = np.abs(ps.h[0]).sum(), np.abs(ps.h[1]).sum()
        xi = ps.hull.Xi[ps.hull_groups - 1] if ps.hull_groups else 0.0
        out.append(max(2.0 * np.sqrt(2.0 * k) + 2.0 * c, xi) + (Hs + 1) * ps.Omega)
    return np.array(out)


def _items(systems, iso):
    """Starts and their points: two isolator starts per point, then one per coupled reported hull group."""
    s0, pt, kind = [], [], []
    for p, ps in enumerate(systems):
        g = ps.hull.coupled(ps.hull_groups)
        s0 += list(iso[p]) + list(ps.hull.r_plus[g] * (1.0 + POLE_OFFSET))
        pt += [p] * (2 + g.size)
        kind += [0, 0] + [1] * g.size
    return np.array(s0, dtype=complex), np.array(pt, dtype=int), np.array(kind, dtype=int)


def _distinct(mu, tol) -> bool:
    """Every multiplier differs from every other by more than tol max(1, |mu|)."""
    d = np.abs(mu[:, None] - mu[None, :])
    scale = np.maximum(1.0, np.maximum(np.abs(mu)[:, None], np.abs(mu)[None, :]))
    np.fill_diagonal(d, np.inf)
    return bool(np.all(d > tol * scale))


def _predicted_edges(w, v):
    """Edge energy of the copies s -+ i Omega predicted from v: their eigenvectors are v shifted by +-1 harmonic."""
    e = np.abs(v) ** 2
    e = e / np.maximum(e.sum(axis=1, keepdims=True), np.finfo(float).tiny)
    outer = w.j.max() - 1
    return [e[:, np.abs(w.j + k) >= outer].sum(axis=1) for k in (1, -1)]


def _best_copy(w, s, ok, v, pt, options):
    """Of the copies s - i Omega, s, s + i Omega of each root, the one with the least edge energy.

    Only roots whose eigenvector carries more than ``condensed_copy_edge`` in the two outer
    harmonics are compared, and only with the copies whose shifted eigenvector predicts less.
    Returns the roots, flags and edge energies.
    """
    edge, _ = edge_and_centre(w, v)
    s, edge = s.copy(), edge.copy()
    for k, pe in zip((1, -1), _predicted_edges(w, v)):
        m = np.flatnonzero(ok & (edge > options.condensed_copy_edge) & (pe < edge))
        if m.size == 0:
            continue
        c, cok, cv = newton(w, s[m] - 1j * k * w.Omega[pt[m]], pt[m], options)
        ce = np.where(cok, edge_and_centre(w, cv)[0], np.inf)
        better = ce < edge[m]
        s[m[better]], edge[m[better]] = c[better], ce[better]
    return s, ok, edge


def condensed_multipliers(systems, options: StabilityOptions = StabilityOptions()) -> list:
    """Floquet multipliers of points whose systems carry a hull (``PeriodicLinearSystem.hull``), one batch.

    Parameters
    ----------
    systems : sequence of PeriodicLinearSystem
        With ``hull`` set and coefficients up to 2H in ``h`` (one H for all).
    options : StabilityOptions
        ``condensed_tol``, ``condensed_max_iter``, ``condensed_edge_tol``, ``condensed_copy_edge``,
        ``condensed_distinct_tol``.

    Returns
    -------
    list of (mu, status)
        Per point: the multipliers (largest modulus first; n = 2 + 2 kept modes, as the state
        of the variational system) and ``"ok"``, or None and ``"unresolved"`` / ``"incomplete"``.
    """
    systems = list(systems)
    if not systems:
        return []
    Hs = (systems[0].h.shape[1] - 1) // 2
    w = build_window(systems, Hs, _lam_bound(systems, Hs))
    s0, pt, kind = _items(systems, rigid_base_starts(systems, Hs))
    s, ok, v = newton(w, s0, pt, options)
    iso = np.flatnonzero(kind == 0)
    _, centre = edge_and_centre(w, v[iso])
    move = iso[ok[iso] & (np.abs(centre) > 0.5)]
    if move.size:                                       # the copy centred on the central harmonic
        shift = 1j * np.rint(centre[np.searchsorted(iso, move)]) * w.Omega[pt[move]]
        s[move], ok[move], v[move] = newton(w, s[move] + shift, pt[move], options)
    s, ok, edge = _best_copy(w, s, ok, v, pt, options)
    out = []
    for p, ps in enumerate(systems):
        mine = np.flatnonzero(pt == p)
        if not ok[mine].all():
            out.append((None, INCOMPLETE))
            continue
        if edge[mine[:2]].max() > options.condensed_edge_tol:
            out.append((None, UNRESOLVED))
            continue
        found = s[mine]
        hull = found[2:]
        ex = np.concatenate([found, np.conj(hull), ps.hull.uncoupled(ps.hull_groups)])
        mu = multipliers_of(ex, ps.Omega)
        if not _distinct(mu[:2 + 2 * hull.size], options.condensed_distinct_tol):
            out.append((None, INCOMPLETE))
            continue
        out.append((mu[np.argsort(-np.abs(mu), kind="stable")], OK))
    return out


__all__ = ["condensed_multipliers", "OK", "UNRESOLVED", "INCOMPLETE"]
