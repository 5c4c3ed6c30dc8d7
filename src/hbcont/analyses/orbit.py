"""``orbits`` and ``orbit``: solutions over one period, with their instantaneous power flow (paper section 6).

From a stored branch (every point at a frequency, or one stored point) or from a config (every
solution at a frequency that :func:`hbcont.solve` finds).  What an orbit holds is described in
:mod:`hbcont.postprocess.ship_orbit` and :mod:`hbcont.postprocess.mdof_orbit`.
"""
from __future__ import annotations

import numpy as np

from ..branch import Branch, validate_name
from ..checks import integer
from ..config import config_from_text, load_config
from ..errors import ConvergenceError, FileFormatError, InputError
from ..options import NewtonOptions, OrbitOptions, PieceOptions
from ..postprocess.orbit import Orbit
from ..problem import build_system
from ..solvers.newton import newton
from ._common import check_option_types, frequency
from .point import solve


def orbits(source, omega: float | None = None, *, index: int | None = None, stations=None,
           options: OrbitOptions | None = None, name: str | None = None, stability: bool = True,
           newton_options: NewtonOptions | None = None, **overrides) -> list:
    """Every solution at ``omega`` (or the stored point ``index`` of a branch) over one period.

    Parameters
    ----------
    source : Branch, path, dict or Config
        A branch with its stored config (e.g. :func:`hbcont.load`): its points at ``omega`` (each
        crossing of the branch; between two stored points the interpolated coefficients are
        corrected by Newton at ``omega``), or its point ``index``.  A config: every solution at
        ``omega`` that :func:`hbcont.solve` finds.
    omega : float, optional
        The frequency (ship: omega_e / Omega0); required unless ``index`` is given.
    index : int, optional
        A stored point of the branch (``source`` must be a Branch); its own Omega is used.
    stations : sequence of float or str, optional
        Hull stations x / L for the ship (default 0, x_c / L, 0.5, 1; names ``"equipment"``,
        ``"midship"``); MDOF models have none.
    options : OrbitOptions, optional
        Samples in time and along the hull.
    name : str, optional
        Prefix of the orbit names (default the branch name, ``"point"`` for a config); the names
        are ``<prefix>-omega<W>[-<k>]`` or ``<prefix>-index<I>``.
    stability : bool
        From a config: also the stability of each solution (``attrs["stable"]``, default True).
    newton_options : NewtonOptions, optional
    **overrides
        ``[analysis]`` keys of a config (not allowed with a branch, which keeps its own).

    Returns
    -------
    list of Orbit
        In branch order (from a config: by increasing norm), each with ``attrs`` ``source``,
        ``index`` (and ``fraction`` for an interpolated crossing), ``stable`` (when known),
        ``config``.

    Raises
    ------
    InputError
        Omega outside the branch, an index out of range, an unknown station, bad arguments.
    ConvergenceError
        Newton fails at an interpolated crossing, or no solution is found from a config.

    Examples
    --------
    >>> import hbcont
    >>> cfg = {"model": "duffing", "duffing": {"damping": 0.04, "cubic": 1.0, "force": 0.3},
    ...        "analysis": {"harmonics": 3, "omega_min": 0.5, "omega_max": 3.0}}
    >>> [(o.name, o.attrs["stable"]) for o in hbcont.orbits(cfg, 1.5)]
    [('point-omega1.5-1', True), ('point-omega1.5-2', False), ('point-omega1.5-3', True)]
    """
    check_option_types(options=(options, OrbitOptions), newton_options=(newton_options, NewtonOptions))
    opts = options or OrbitOptions()
    if isinstance(source, Branch):
        if overrides:
            raise InputError(next(iter(overrides)), "an override", "a branch keeps its own settings; drop it")
        return _from_branch(source, omega, index, stations, opts, name, newton_options or NewtonOptions())
    if index is not None:
        raise InputError("index", index, "picks a stored point of a branch; give a Branch (or a file and its branch)")
    if omega is None:
        raise InputError("omega", None, "give the frequency of the orbits")
    cfg = load_config(source).with_overrides(**overrides)
    omega = frequency("omega", omega)
    system = build_system(cfg)
    st = system.check_stations(stations)
    prefix = validate_name(name or "point")
    pts = solve(cfg, omega, stability=stability, newton_options=newton_options)
    out = []
    for k in range(len(pts)):
        attrs = {"source": "solve", "index": k, "config": cfg.text}
        if pts.stable is not None:
            attrs["stable"] = bool(pts.stable[k])
        label = f"{prefix}-omega{omega:.6g}" + (f"-{k + 1}" if len(pts) > 1 else "")
        out.append(system.orbit(system.from_coefficients(pts.coefficients[k]), omega, stations=st, options=opts,
                                name=label, attrs=attrs))
    return out


def orbit(source, omega: float | None = None, *, index: int | None = None, solution: int | None = None,
          **kw) -> Orbit:
    """One orbit: :func:`orbits` when it finds exactly one, else the one numbered ``solution``.

    Parameters
    ----------
    source : Branch, path, dict or Config
        As for :func:`orbits`.
    omega : float, optional
    index : int, optional
        As for :func:`orbits`.
    solution : int, optional
        Which of several solutions at ``omega`` (0-based, in the order of :func:`orbits`).
    **kw
        The other keywords of :func:`orbits`.

    Returns
    -------
    Orbit

    Raises
    ------
    InputError
        Several solutions and no ``solution``, or ``solution`` out of range; the errors of :func:`orbits`.

    Examples
    --------
    >>> import hbcont
    >>> o = hbcont.orbit("studies/paper/paper.toml", 0.3)
    >>> o.T.size, bool(abs(o.mean("P_e")) < 1e-12 * abs(o.P_e).max())
    (512, True)
    """
    found = orbits(source, omega, index=index, **kw)
    if solution is None:
        if len(found) > 1:
            raise InputError("omega", omega, f"has {len(found)} solutions; pick one with solution=0..{len(found) - 1} "
                             "or use hbcont.orbits")
        return found[0]
    k = integer("solution", solution, f"use 0..{len(found) - 1}")
    if not 0 <= k < len(found):
        raise InputError("solution", solution, f"use 0..{len(found) - 1} ({len(found)} solutions)")
    return found[k]


def _restore(branch: Branch):
    """The system of a stored branch (its config, with the branch's own harmonics and period)."""
    try:
        cfg = config_from_text(branch.attrs.get("config", ""), source=f"the stored config of branch {branch.name!r}")
        cfg = cfg.with_overrides(harmonics=branch.attrs.get("harmonics"), period=branch.attrs.get("period"))
    except InputError as exc:
        raise FileFormatError(f"branch {branch.name!r} config", "invalid", f"cannot build its orbits: {exc}") from None
    system = build_system(cfg)
    width = np.size(system.coefficients(np.zeros(system.n_unknowns)))
    if branch.coefficients.ndim != 2 or branch.coefficients.shape[1] != width:
        raise FileFormatError(f"branch {branch.name!r} coefficients", f"shape {branch.coefficients.shape}",
                              "do not fit its stored config; cannot build its orbits")
    return cfg, system


def _stable(branch, i, t):
    st = branch.stable
    if st is None:
        return None
    return bool(st[i]) if t == 0 else bool(st[i] and st[min(i + 1, len(st) - 1)])


def _crossings(branch: Branch, omega, index):
    """(i, t, Omega) of the branch points asked for."""
    if index is not None:
        if omega is not None:
            raise InputError("omega", omega, "give omega or index, not both (a stored point has its own Omega)")
        i = integer("index", index, f"use a point index 0..{len(branch) - 1}")
        if not 0 <= i < len(branch):
            raise InputError("index", index, f"use a point index 0..{len(branch) - 1} (branch {branch.name!r} "
                             f"has {len(branch)} points)")
        return [(i, 0.0, float(branch.omega[i]))]
    if omega is None:
        raise InputError("omega", None, "give the frequency of the orbits, or the index of a stored point")
    omega = frequency("omega", omega)
    w = np.asarray(branch.omega, dtype=float)
    if not len(w) or not w.min() <= omega <= w.max():
        span = f"Omega = {w.min():.6g}..{w.max():.6g}" if len(w) else "no points"
        raise InputError("omega", omega, f"it lies outside branch {branch.name!r} ({span}); choose a frequency inside")
    idx, frac = branch.crossings(omega)
    if not idx.size:
        raise InputError("omega", omega, f"it falls between the pieces of branch {branch.name!r}; choose another frequency")
    return [(int(i), float(t), omega) for i, t in zip(idx, frac)]


def _from_branch(branch, omega, index, stations, opts, name, nopts):
    cfg, system = _restore(branch)
    st = system.check_stations(stations)
    rows = _crossings(branch, omega, index)
    prefix = validate_name(name or branch.name)
    same = PieceOptions().same_rtol
    out, seen = [], []
    for k, (i, t, w) in enumerate(rows):
        c = branch.coefficients
        x = system.from_coefficients((1.0 - t) * c[i] + t * c[min(i + 1, len(branch) - 1)])
        if t > 0:
            r = newton(lambda z: system.linearize(z, w, False)[:2], x, nopts, residual=lambda z: system.residual(z, w))
            if not r.converged:
                raise ConvergenceError(f"Newton at Omega = {w:.10g} from between points {i} and {i + 1} of branch "
                                       f"{branch.name!r} did not converge ({r.message}); use --index of a stored point")
            x = r.x
        if any(np.allclose(x, s, rtol=same, atol=nopts.xabs) for s in seen):
            continue
        seen.append(x)
        attrs = {"source": branch.name, "index": i, "config": cfg.text}
        if t > 0:
            attrs["fraction"] = t
        if _stable(branch, i, t) is not None:
            attrs["stable"] = _stable(branch, i, t)
        label = f"{prefix}-index{i}" if index is not None else \
            f"{prefix}-omega{w:.6g}" + (f"-{k + 1}" if len(rows) > 1 else "")
        out.append(system.orbit(x, w, stations=st, options=opts, name=label, attrs=attrs))
    return out
