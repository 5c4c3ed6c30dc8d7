"""``solve``: every solution at one frequency that the standard starts reach."""
from __future__ import annotations

import numpy as np

from ..branch import Branch
from ..config import load_config
from ..errors import ConvergenceError, InputError, Termination
from ..options import NewtonOptions, PieceOptions, StabilityOptions
from ..problem import build_system
from ..solvers.newton import newton
from ..stability.multipliers import is_stable, points_multipliers, stack_multipliers
from ._common import check_option_types, frequency


def solve(config, omega: float, *, x0=None, stability: bool = True, name: str = "point",
          newton_options: NewtonOptions | None = None, **overrides) -> Branch:
    """All solutions at one frequency reachable from the standard starts, as a one-point-per-solution Branch.

    Newton is started from ``x0`` if given, else from every candidate start
    (the linear response and, for the ship, every exact first-harmonic
    solution; for one-coordinate MDOF models the first-harmonic amplitude
    scan); distinct converged solutions are returned sorted by norm.

    Parameters
    ----------
    config : path, dict or Config
        The problem (:func:`hbcont.load_config`; a TOML file, a dict of sections or a Config).
    omega : float
        The frequency (nondimensional encounter frequency omega_e / Omega0 for
        the ship, the forcing frequency itself for MDOF models), > 0.
    x0 : array, optional
        A start (the system's unknowns).
    stability : bool
        Also the Floquet multipliers and labels of each solution (default True).
    name : str
        Branch name (default ``"point"``).
    newton_options : NewtonOptions, optional
    **overrides
        ``[analysis]`` keys (harmonics, method, ...).

    Returns
    -------
    Branch
        Of kind ``"points"``: one point per solution, all at ``omega``, with the
        observables (and ``stable``, ``multipliers`` when ``stability``).

    Raises
    ------
    InputError
        Bad config or arguments.
    ConvergenceError
        When no start converges.

    Examples
    --------
    >>> import hbcont
    >>> pts = hbcont.solve("studies/examples/duffing.toml", 1.5, harmonics=3)
    >>> len(pts), pts.amplitude.round(4), pts.stable
    (3, array([0.249 , 1.1401, 1.3744]), array([ True, False,  True]))
    """
    check_option_types(newton_options=(newton_options, NewtonOptions))
    cfg = load_config(config).with_overrides(**overrides)
    omega = frequency("omega", omega)
    system = build_system(cfg)
    opts = newton_options or NewtonOptions()
    same = PieceOptions().same_rtol
    starts = [_start(x0, system.n_unknowns)] if x0 is not None else system.candidate_starts(omega)
    sols = []
    for s0 in starts:
        r = newton(lambda z: system.linearize(z, omega, False)[:2], s0, opts,
                   residual=lambda z: system.residual(z, omega))
        if r.converged and not any(np.allclose(r.x, s, rtol=same, atol=opts.xabs) for s in sols):
            sols.append(r.x)
    if not sols:
        raise ConvergenceError(f"Newton found no solution at Omega = {omega:.10g}; give x0 or trace the branch")
    sols.sort(key=lambda z: np.linalg.norm(z))
    attrs = {"message": f"{len(sols)} solution(s)", "config": cfg.text}
    b = Branch.from_solutions(system, [omega] * len(sols), sols, name=name, kind="points", attrs=attrs,
                              termination=Termination.REACHED_END)
    if stability:
        sopts = StabilityOptions()
        mus = points_multipliers(system, sols, [omega] * len(sols), sopts)
        b.arrays["stable"] = np.array([is_stable(m, sopts) for m in mus])
        b.arrays["multipliers"] = stack_multipliers(mus)
    return b


def _start(x0, n: int) -> np.ndarray:
    """``x0`` as a finite float vector of the system's length ``n``, else :class:`InputError`."""
    try:
        x = np.asarray(x0, dtype=float)
    except (TypeError, ValueError):
        raise InputError("x0", x0, f"give {n} real numbers (the unknowns of the harmonic balance)") from None
    if x.shape != (n,) or not np.all(np.isfinite(x)):
        raise InputError("x0", f"an array of shape {x.shape}", f"give {n} finite real numbers (the unknowns of the "
                         "harmonic balance)")
    return x
