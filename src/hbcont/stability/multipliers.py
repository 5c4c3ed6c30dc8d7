"""Floquet multipliers of harmonic-balance solutions: Hill's method or the monodromy, point by point or stacked.

For each solution the variational system (:class:`hbcont.hb.variational.PeriodicLinearSystem`)
comes from the residual; ``StabilityOptions.method`` picks Hill's method
(:mod:`hbcont.stability.hill`) or the monodromy of the variational equations
(:mod:`hbcont.stability.monodromy`) — with ``"auto"`` and ``condensed=True`` (opt-in), for the
ship, Hill's method through the hull's receptance (:mod:`hbcont.stability.condensed`: window
H_s = H, every hull mode) wherever that window resolves the isolator and the monodromy where it
does not; otherwise Hill wherever its
truncated spectrum resolves the system (the fastest natural frequency of the mean linearised
system times ``hill_margin`` at most (H_s + 1/2) Omega), the monodromy elsewhere.
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..options import StabilityOptions
from ..progress import report
from .hill import floquet_exponents_batch, floquet_multipliers
from .condensed_points import OK, UNRESOLVED, condensed_multipliers
from .hill_sorting import multipliers_of
from .monodromy import fastest_frequency, mean_matrix, monodromy_multipliers

#: what a point's stability computation may raise when its variational system is not finite
#: (an infinite slope of a law with an exponent below 1 at a zero of its argument); the point
#: then gets NaN multipliers: its stability is unknown (:func:`unknown_points`)
NUMERICAL_ERRORS = (np.linalg.LinAlgError, FloatingPointError, ArithmeticError, ValueError)


def hill_harmonics(system, options: StabilityOptions, n_states: int) -> int:
    """H_s of the Hill matrix: the requested (or the solution's) H, capped by ``options.max_size``.

    Parameters
    ----------
    system : System
        Supplies the solution's H (``system.harmonics``).
    options : StabilityOptions
        ``harmonics`` (None: the solution's H) and ``max_size``.
    n_states : int
        State size n of the variational system.

    Returns
    -------
    int
        ``min(H, max(1, (max_size // n - 1) // 2))``.
    """
    H = system.harmonics if options.harmonics is None else options.harmonics
    cap = max(1, (options.max_size // max(n_states, 1) - 1) // 2)
    return int(min(H, cap))


def check_options(options):
    """Check that ``options`` is a :class:`StabilityOptions`.

    Parameters
    ----------
    options : object

    Raises
    ------
    InputError
        For anything else.
    """
    if not isinstance(options, StabilityOptions):
        raise InputError("stability_options", type(options).__name__, "pass a hbcont.options.StabilityOptions")


def choose_method(system, psys, Hs: int, options: StabilityOptions) -> str:
    """``options.method``, with "auto" resolved for this point (see :class:`StabilityOptions`).

    "auto" gives ``"monodromy"`` for a system whose coefficients Hill's truncation cannot
    carry (``psys.hill_resolves`` False: a Jenkins element), ``"hill"`` for orbits with fewer
    than ``monodromy_min_harmonics`` harmonics, and otherwise where the fastest natural frequency of the mean
    system is at most (H_s + 1/2) Omega / hill_margin (a Gershgorin bound decides
    first when it can); ``"monodromy"`` elsewhere.

    Parameters
    ----------
    system : System
        Supplies the solution's H.
    psys : PeriodicLinearSystem
        The point's variational system.
    Hs : int
        Harmonics of the Hill matrix (:func:`hill_harmonics`).
    options : StabilityOptions

    Returns
    -------
    str
        ``"hill"`` or ``"monodromy"``.
    """
    method = options.method
    if method != "auto":
        return method
    if not psys.hill_resolves:         # coefficients a truncated Fourier series cannot carry (a Jenkins reset)
        return "monodromy"
    if system.harmonics < options.monodromy_min_harmonics:
        return "hill"
    limit = (Hs + 0.5) * psys.Omega / options.hill_margin
    # |eigenvalue| <= max row sum (Gershgorin): skip the eigen-solve when that already decides
    resolved = np.abs(mean_matrix(psys)).sum(axis=1).max() <= limit or fastest_frequency(psys) <= limit
    return "hill" if resolved else "monodromy"


def _monodromy(psys, options: StabilityOptions):
    return monodromy_multipliers(psys, phase_step=options.monodromy_phase_step,
                                 min_steps=options.monodromy_min_steps)


def _condensed(system, systems, options: StabilityOptions) -> dict:
    """Multipliers through the hull's receptance where ``"auto"`` uses it (:mod:`hbcont.stability.condensed`).

    For ``method="auto"`` with ``options.condensed``, orbits of at least ``monodromy_min_harmonics``
    harmonics and systems that carry a hull: index -> multipliers of the resolved points, and the
    monodromy's for the unresolved ones (the window cannot hold the isolator's eigenfunction, so
    no Hill window of that size is trusted there), and for the incomplete ones (two Newton runs met
    the same exponent: near folds and internal resonances) Hill's method on the full state with the
    same window H_s = H, whose spectrum the condensed problem reproduces, where that window resolves
    the kept modes (:func:`choose_method`), else the monodromy: with many kept modes full-state Hill
    at H_s = H has spurious large multipliers (copies of the fast hull modes).
    """
    if options.method != "auto" or not options.condensed or options.harmonics is not None \
            or system.harmonics < options.monodromy_min_harmonics:
        return {}
    idx = [i for i, ps in enumerate(systems) if ps.hull is not None]
    out = {}
    for i, (mu, status) in zip(idx, condensed_multipliers([systems[i] for i in idx], options)):
        if status == OK:
            out[i] = mu
        elif status == UNRESOLVED:
            out[i] = _monodromy(systems[i], options)
        elif choose_method(system, systems[i], system.harmonics, options) == "monodromy":
            out[i] = _monodromy(systems[i], options)
        else:
            out[i] = floquet_multipliers(systems[i], system.harmonics, options.sorting)
    return out


def points_multipliers(system, xs, lams, options: StabilityOptions, should_stop=None, progress=None):
    """Floquet multipliers of many solutions ``(x_i, lam_i)``: a list of arrays, largest modulus first.

    The same numbers as :func:`point_multipliers` point by point; the points
    solved by Hill's method are grouped by problem size and their Hill matrices
    built and eigen-solved as stacks of up to ``options.hill_chunk`` (the Python
    cost per point is what dominates small systems).

    Parameters
    ----------
    system : System
        The harmonic-balance system (:func:`hbcont.build_system`) whose solutions are analysed.
    xs : sequence of arrays
        The solutions (the system's unknowns).
    lams : sequence of float
        Their frequencies Omega.
    options : StabilityOptions
    should_stop : callable, optional
        ``should_stop() -> bool``, polled at every point.
    progress : callable, optional
        ``progress(Progress)`` (task ``"stability"``: points done of all) after every monodromy
        and every stack of Hill matrices (:mod:`hbcont.progress`).

    Returns
    -------
    list of complex arrays, or None
        One (n,) array per point (all NaN where they cannot be computed,
        :func:`unknown_points`); None when ``should_stop()`` became true.

    Raises
    ------
    InputError
        When ``options`` is not a :class:`StabilityOptions`.
    """
    check_options(options)
    H = system.harmonics if options.harmonics is None else options.harmonics
    out = [None] * len(xs)
    done, total = 0, len(xs)
    groups = {}
    systems = system.variational_systems(xs, lams, 2 * H, mode_cutoff=options.mode_cutoff) if len(xs) else []
    pre = _condensed(system, systems, options)
    for i, psys in enumerate(systems):
        if should_stop is not None and should_stop():
            return None
        if i in pre:
            out[i] = pre[i]
            done += 1
            continue
        Hs = hill_harmonics(system, options, psys.n)
        try:
            if choose_method(system, psys, Hs, options) == "monodromy":
                out[i] = _monodromy(psys, options)
                done += 1
                report(progress, "stability", done, total=total, omega=float(lams[i]))
            else:
                groups.setdefault((psys.n, psys.B.shape[0], Hs), []).append((i, psys))
        except InputError:
            raise
        except NUMERICAL_ERRORS:
            out[i] = _unknown(psys.n)
            done += 1
    chunk = options.hill_chunk
    for (_, _, Hs), items in groups.items():
        for start in range(0, len(items), chunk):
            part = items[start:start + chunk]
            if should_stop is not None and should_stop():
                return None
            for i, mu in _hill_chunk(part, Hs, options):
                out[i] = mu
            done += len(part)
            report(progress, "stability", done, total=total, omega=float(lams[part[-1][0]]))
    return out


def _unknown(n: int) -> np.ndarray:
    return np.full(n, np.nan, dtype=complex)


def _hill_chunk(part, Hs, options):
    """(index, multipliers) of a chunk of Hill problems; one that fails is retried point by point."""
    try:
        exps = floquet_exponents_batch([ps for _, ps in part], Hs, options.sorting)
        return [(i, multipliers_of(ex, ps.Omega)) for (i, ps), ex in zip(part, exps)]
    except InputError:
        raise
    except NUMERICAL_ERRORS:
        if len(part) == 1:
            return [(part[0][0], _unknown(part[0][1].n))]
        return [r for item in part for r in _hill_chunk([item], Hs, options)]


def unknown_points(mus) -> np.ndarray:
    """Per point: True when its stability could not be computed (all its multipliers NaN).

    Parameters
    ----------
    mus : sequence of arrays
        Multipliers per point (:func:`points_multipliers`).

    Returns
    -------
    (n,) bool array
    """
    return np.array([np.size(m) > 0 and bool(np.all(np.isnan(m))) for m in mus], dtype=bool)


def point_multipliers(system, x, lam, options: StabilityOptions):
    """Floquet multipliers of one solution (Hill's method or the monodromy matrix, ``options.method``).

    Parameters
    ----------
    system : System
        The harmonic-balance system (:func:`hbcont.build_system`) whose solutions are analysed.
    x : array
        The solution (the system's unknowns).
    lam : float
        Its frequency Omega.
    options : StabilityOptions

    Returns
    -------
    (n,) complex array
        Largest modulus first; n is the state size of the variational system
        (2 ndof for MDOF models; 2 + 2 n_kept_modes for the ship).  All NaN when they
        cannot be computed (a variational system that is not finite).

    Raises
    ------
    InputError
        When ``options`` is not a :class:`StabilityOptions`.

    Examples
    --------
    >>> import hbcont
    >>> from hbcont.options import StabilityOptions
    >>> from hbcont.stability.multipliers import is_stable, point_multipliers
    >>> system = hbcont.build_system("studies/examples/duffing.toml")       # H = 5
    >>> points = hbcont.solve("studies/examples/duffing.toml", 1.5, stability=False)
    >>> opts = StabilityOptions()
    >>> [is_stable(point_multipliers(system, system.from_coefficients(c), 1.5, opts), opts)
    ...  for c in points.coefficients]                                       # the middle branch is unstable
    [True, False, True]
    """
    check_options(options)
    H = system.harmonics if options.harmonics is None else options.harmonics
    psys = system.variational_system(x, lam, 2 * H, mode_cutoff=options.mode_cutoff)
    done = _condensed(system, [psys], options)
    if done:
        return done[0]
    Hs = hill_harmonics(system, options, psys.n)
    try:
        if choose_method(system, psys, Hs, options) == "monodromy":
            return _monodromy(psys, options)
        return floquet_multipliers(psys, Hs, options.sorting)
    except InputError:
        raise
    except NUMERICAL_ERRORS:
        return _unknown(psys.n)


def stack_multipliers(mus) -> np.ndarray:
    """Multipliers of several points as one (npts, k) array, padded with nan (k may vary along a branch).

    Parameters
    ----------
    mus : sequence of 1-D arrays
        The multipliers of each point.

    Returns
    -------
    (npts, k) complex array
        k the largest count; missing entries are nan.
    """
    k = max((np.size(m) for m in mus), default=0)
    out = np.full((len(mus), k), np.nan, dtype=complex)
    for i, m in enumerate(mus):
        out[i, :np.size(m)] = m
    return out


def is_stable(mu, options: StabilityOptions) -> bool:
    """All |mu| <= 1 + tol (``options.tol``).

    Parameters
    ----------
    mu : array
        Floquet multipliers of one point.
    options : StabilityOptions

    Returns
    -------
    bool
    """
    return bool(np.max(np.abs(mu)) <= 1.0 + options.tol)


__all__ = ["points_multipliers", "point_multipliers", "stack_multipliers", "hill_harmonics", "choose_method",
           "unknown_points",
           "is_stable"]
