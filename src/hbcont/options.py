"""Frozen, validated option sets, one per component.

Every tolerance and limit used by a solver lives here with its documented
default; function bodies contain no bare numbers.  Invariants are checked in
``__post_init__`` and a violation raises :class:`hbcont.errors.InputError`
quoting the bad value.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from .errors import InputError, as_int, as_real


def _check(name: str, value, ok: bool, allowed: str):
    if not ok:
        raise InputError(name, value, allowed)


def _positive(name, value):
    _check(name, value, as_real(name, value, "use a finite number > 0") > 0, "use a finite number > 0")


def _count(name, value, minimum):
    _check(name, value, as_int(name, value, f"use an integer >= {minimum}") >= minimum, f"use an integer >= {minimum}")


def _flag(name, value):
    _check(name, value, isinstance(value, bool), "use True or False")


class _Options:
    """Mixin: ``replace`` with validation and a plain-dict view for provenance."""

    def replace(self, **changes):
        names = {f.name for f in dataclasses.fields(self)}
        for key in changes:
            if key not in names:
                raise InputError(type(self).__name__, key, f"known options are {sorted(names)}")
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        return {k: (v.value if hasattr(v, "value") else v) for k, v in dataclasses.asdict(self).items()}


@dataclass(frozen=True)
class NewtonOptions(_Options):
    """Newton–Raphson iteration limits.

    Attributes
    ----------
    xtol : float
        Converged when the update satisfies ``|dx|_inf <= xtol * (|x|_inf + xabs)``
        (default 1e-12).
    xabs : float
        Absolute floor of the step test, in units of the unknowns (default 1e-14).
    ftol : float
        Also converged when ``|R|_inf <= ftol`` (default 1e-14).
    max_iter : int
        Iteration budget per solve (default 40).
    backtrack : int
        Maximum number of step halvings when a full step increases ``|R|``
        (default 6; 0 gives the plain Newton iteration of the paper, eq. 33).
    """

    xtol: float = 1e-12
    xabs: float = 1e-14
    ftol: float = 1e-14
    max_iter: int = 40
    backtrack: int = 6

    def __post_init__(self):
        _positive("newton.xtol", self.xtol)
        _positive("newton.xabs", self.xabs)
        _positive("newton.ftol", self.ftol)
        _count("newton.max_iter", self.max_iter, 1)
        _count("newton.backtrack", self.backtrack, 0)


@dataclass(frozen=True)
class SweepOptions(_Options):
    """Natural-parameter (naive) frequency sweep, the paper's method.

    Each point starts Newton from the previous solution.  A step from point
    i-1 to point i is a *jump* when the two solutions are not on one branch:
    Newton at Omega_{i-1} started from solution i does not return to solution
    i-1 (a solution that stays on its branch does), or the step's Newton
    failed and only a fresh start recovered.

    Attributes
    ----------
    step : float
        Frequency step in Omega (default 0.005).
    same_rtol : float
        Two solutions are the same when their coefficient vectors differ by
        less than this relative to their size (default 1e-6).
    jump_rtol : float
        When the reverse solve fails to converge, the step still counts as a
        jump if the amplitude changed by more than this fraction (default 0.05).
    """

    step: float = 0.005
    same_rtol: float = 1e-6
    jump_rtol: float = 0.05

    def __post_init__(self):
        _positive("sweep.step", self.step)
        _positive("sweep.same_rtol", self.same_rtol)
        _positive("sweep.jump_rtol", self.jump_rtol)


@dataclass(frozen=True)
class ContinuationOptions(_Options):
    """Pseudo-arclength continuation (``hbcont.continuation.palc``).

    Distances are measured in the scaled metric
    ``|dy|^2 = |dx|^2 / sigma_x^2 + dlam^2 / lam_scale^2`` with
    ``sigma_x = max(|x|_2, x_floor)`` updated at every accepted point
    (``scaling="relative"``), so a step of ``ds`` changes the solution by about
    ``ds`` relative to its size: branches whose amplitude spans decades take
    steps in proportion to their *relative* change (see ``docs/continuation.md``).

    Attributes
    ----------
    ds0, ds_min, ds_max : float
        Initial, minimum and maximum step (defaults 0.01, 1e-7, 0.12).
        Stability is evaluated at the branch points, so ds_max also bounds the
        narrowest unstable interval that can be seen: on the paper's ship with
        q = 0.5 a Neimark–Sacker interval of width 0.023 in Omega is found with
        0.12 and missed with 0.2.
    max_steps : int
        Step budget (default 5000).
    predictor : {"tangent", "secant"}
    corrector : {"keller", "moore-penrose"}
        Keller: Newton on the hyperplane orthogonal to the tangent through the
        predicted point; Moore–Penrose: the update is orthogonal to the
        current null vector.
    max_iter : int
        Corrector iterations before the step is rejected (default 8).
    target_iter : int
        Iteration count the step control aims at (default 4; with the
        quadratic-convergence acceptance a step converging in 2–3 iterations
        grows, so steps follow the branch's curvature (max_angle) rather than
        the corrector's comfort; peaks of the paper's hull resonances are then
        resolved to about 4e-4 in amplitude with 2.5 times fewer points than
        with 3).
    max_contraction : float
        Reject when |dy_{k+1}| / |dy_k| exceeds this (default 0.6).
    max_angle : float
        Reject when consecutive tangents differ by more than this [deg] (default 20).
    step_growth, step_shrink : float
        Largest growth factor after a good step (2.0) and factor after a rejection (0.5).
    xtol : float
        Corrector converged when the scaled update is below this (default 1e-10).
    ftol : float
        ... or the residual inf-norm below this (default 1e-13 times the residual scale).
    detect_folds : bool
        Detect and locate folds (default True).
    fold_tol : float
        Fold localisation tolerance on the update in lam (default 1e-12).
    scaling : {"relative", "none"}
    x_floor : float
        Smallest sigma_x (default 1e-12).
    lam_scale : float
        Scale of the parameter in the metric (default 1.0).
    x_max : float
        The run stops with ``Termination.UNBOUNDED`` when |x|_2 exceeds this
        (default 1e10, in the units of the unknowns: for hbcont's models a
        nondimensional amplitude far beyond any physical response).
    """

    ds0: float = 0.01
    ds_min: float = 1e-7
    ds_max: float = 0.12
    max_steps: int = 5000
    predictor: str = "tangent"
    corrector: str = "keller"
    max_iter: int = 8
    target_iter: int = 4
    max_contraction: float = 0.6
    max_angle: float = 20.0
    step_growth: float = 2.0
    step_shrink: float = 0.5
    xtol: float = 1e-10
    ftol: float = 1e-13
    detect_folds: bool = True
    fold_tol: float = 1e-12
    scaling: str = "relative"
    x_floor: float = 1e-12
    lam_scale: float = 1.0
    x_max: float = 1e10

    def __post_init__(self):
        for name in ("ds0", "ds_min", "ds_max", "max_contraction", "max_angle", "xtol", "ftol", "fold_tol",
                     "x_floor", "lam_scale", "x_max"):
            _positive(f"continuation.{name}", getattr(self, name))
        _check("continuation.ds0", self.ds0, self.ds_min <= self.ds0 <= self.ds_max,
               f"need ds_min <= ds0 <= ds_max (ds_min = {self.ds_min}, ds_max = {self.ds_max})")
        _count("continuation.max_steps", self.max_steps, 1)
        _count("continuation.max_iter", self.max_iter, 2)
        _count("continuation.target_iter", self.target_iter, 1)
        _check("continuation.predictor", self.predictor, self.predictor in ("tangent", "secant"),
               'use "tangent" or "secant"')
        _check("continuation.corrector", self.corrector, self.corrector in ("keller", "moore-penrose"),
               'use "keller" or "moore-penrose"')
        _check("continuation.scaling", self.scaling, self.scaling in ("relative", "none"),
               'use "relative" or "none"')
        _check("continuation.step_growth", self.step_growth, self.step_growth >= 1.0, "use a factor >= 1")
        _check("continuation.step_shrink", self.step_shrink, 0.0 < self.step_shrink < 1.0, "use 0 < factor < 1")
        _check("continuation.max_angle", self.max_angle, self.max_angle < 90.0, "use an angle below 90 degrees")
        _flag("continuation.detect_folds", self.detect_folds)


@dataclass(frozen=True)
class StabilityOptions(_Options):
    """Stability of periodic solutions by Hill's method (``hbcont.stability``).

    Attributes
    ----------
    method : {"auto", "hill", "monodromy"}
        ``"hill"``: Hill's method at every point; ``"monodromy"``: the monodromy
        matrix of the variational equations integrated over one period
        (:mod:`hbcont.stability.monodromy`); ``"auto"`` (default): Hill where its
        truncated spectrum resolves the system, i.e. where the fastest natural
        frequency of the mean linearised system times ``hill_margin`` is at most
        (H_s + 1/2) Omega (then a copy of every exponent lies near the
        fundamental strip), and
        the monodromy elsewhere (for the ship: the hull modes at low Omega) —
        provided the orbit has at least ``monodromy_min_harmonics`` harmonics:
        the variational equations of a one-harmonic orbit are not those of the
        true orbit (its missing harmonics show up as spurious parametric
        instabilities), while Hill's method with the solution's own H is
        consistent with its folds.
    monodromy_min_harmonics : int
        See ``method`` (default 3).
    hill_margin : float
        See ``method`` (default 1, the bare condition).  2 sends more points to
        the monodromy: on the flexible ship at H = 7 that moves the NS points to
        within 3e-5 of shooting (4e-4 with Hill at H_s = 3) and fixes a rigid-ship
        label at Omega = 0.0889 (docs/jumps.md, H = 7), but on the H = 3 p, q grid
        it raised the difference from shooting at some points (up to 7e-2 in the
        largest modulus), where Hill with the solution's own H is the consistent
        choice; docs/stability.md section 2.
    mode_cutoff : float or None
        Ship model: the stability problem keeps the hull modes with
        Xi_n <= mode_cutoff * max((H + 1) Omega, 1) (default 3; all modes of the
        paper's 3-mode hull are kept at every Omega); None keeps every mode.
    harmonics : int or None
        Harmonics of the Hill matrix; None (default) uses the H of the
        solution, for which the Hill matrix at s = 0 is the harmonic-balance
        Jacobian of the full system, so stability changes at folds coincide
        with the located folds exactly — unless that exceeds ``max_size``.
    max_size : int
        Largest Hill matrix, n (2 H_s + 1) <= max_size for n states (default 96):
        H_s is reduced for systems with many states (the paper's ship with 3
        elastic modes has n = 12, so H_s <= 3), because the eigen-solve costs
        O(size^3) at every point.  Label changes then sit within a few points of
        the located folds and are attributed to them.
    sorting : {"imaginary", "symmetry"}
        How the physical Floquet exponents are picked from the Hill spectrum,
        one copy per exponent: by the smallest |Im s| (default), or by the
        eigenvectors centred on the central harmonic (Lazarus & Thomas 2010);
        see :mod:`hbcont.stability.hill` for when each fails.
    tol : float
        A solution is stable when every multiplier satisfies |mu| <= 1 + tol
        (default 1e-7).
    locate_tol : float
        Bisection tolerance for period-doubling and Neimark–Sacker points, in
        the chord parameter (default 1e-10).
    """

    method: str = "auto"
    monodromy_min_harmonics: int = 3
    hill_margin: float = 1.0
    mode_cutoff: float | None = 3.0
    harmonics: int | None = None
    max_size: int = 96
    sorting: str = "imaginary"
    tol: float = 1e-7
    locate_tol: float = 1e-10

    def __post_init__(self):
        _count("stability.max_size", self.max_size, 2)
        _count("stability.monodromy_min_harmonics", self.monodromy_min_harmonics, 1)
        _check("stability.hill_margin", self.hill_margin,
               isinstance(self.hill_margin, (int, float)) and not isinstance(self.hill_margin, bool)
               and self.hill_margin >= 1.0, "use a number >= 1")
        if self.mode_cutoff is not None:
            _positive("stability.mode_cutoff", self.mode_cutoff)
        _check("stability.method", self.method, self.method in ("auto", "hill", "monodromy"),
               'use "auto", "hill" or "monodromy"')
        if self.harmonics is not None:
            _count("stability.harmonics", self.harmonics, 1)
        _check("stability.sorting", self.sorting, self.sorting in ("imaginary", "symmetry"),
               'use "imaginary" or "symmetry"')
        _positive("stability.tol", self.tol)
        _positive("stability.locate_tol", self.locate_tol)
