"""Options of continuation through grazing points of force laws with exponent < 1."""
from __future__ import annotations

from dataclasses import dataclass

from ..checks import check, count, flag, positive
from .base import _Options


@dataclass(frozen=True)
class GrazingOptions(_Options):
    """Continuation through grazing points (:mod:`hbcont.continuation.grazing`); a field of
    :class:`~hbcont.options.ContinuationOptions` (``ContinuationOptions().grazing``).

    A grazing point is where a pair of zero crossings of a non-smooth law's signal is born or
    dies.  The *signed margin* s of the law's extremum closest to zero (> 0: a valley of |u|,
    < 0: a peak) changes sign there, and the number of zero crossings changes by two.

    Attributes
    ----------
    near : float
        Below this |s| at the current point the corrector runs relaxed (default 1e-2): there
        Newton converges only linearly, with ratio ~ 1/(log(1/|s|) - 1) for e = 1/2 and
        1/(e + 1/2) - 1 for e < 1/2.
    max_iter : int
        Corrector iterations of the relaxed mode (default 40) ...
    contraction : float
        ... and its largest accepted contraction |dy_{k+1}| / |dy_k| (default 0.95).
    locate : bool
        Locate every grazing point crossed and insert the two points that bracket it
        (default True); else only record the step that crossed it.
    locate_tol : float
        A grazing point is located when |s| at both bracketing points is below this (default 1e-9) ...
    omega_tol : float
        ... or the bracket is narrower than this in the parameter (default 1e-11).
    locate_max : int
        Hyperplane solves per grazing point at most (default 40).
    locate_xtol : float
        A hyperplane solve has converged when |R| <= ``ContinuationOptions.ftol`` or its scaled
        update is below this (default 1e-12; also by the quadratic estimate).
    locate_ftol : float
        ... provided |R| is below this too (default 1e-11; next to a near-triple zero the
        Jacobian is so steep that a tiny update can leave |R| ~ 1e-8).
    flag : float
        Points with |s| below this are marked as next to a grazing point (default 1e-3).
    falsi_clamp : float
        Regula-falsi points are kept this fraction of the bracket away from its ends (default 1e-4).
    local_plane : float
        Once the bracket is below this fraction of the step, new points are solved on planes
        normal to the bracket's chord instead of the step's (default 0.25).
    wander : float
        A solve that moved farther than this fraction of its plane's chord from its prediction
        converged to another part of the curve and counts as failed (default 0.5).
    bad_steps : int
        Contraction failures after which a hyperplane solve gives up (default 3).
    fail_gap : float
        Where solves fail inside the bracket (Newton's window around a near-triple zero), the
        bracket is closed in from both sides down to this chord-parameter gap (default 1e-7).
    merge : float
        Two grazing points closer than this in the parameter are one (the half-period twin of
        a symmetric orbit) (default 1e-8).
    phase_tol : float
        The extremum followed through the bracket is the same on both sides when their phases
        differ by less than this [rad] (default 0.2).
    max_depth : int
        Further grazing points of the same law inside one step are located recursively, this
        deep at most (default 4).
    """

    near: float = 1e-2
    max_iter: int = 40
    contraction: float = 0.95
    locate: bool = True
    locate_tol: float = 1e-9
    omega_tol: float = 1e-11
    locate_max: int = 40
    locate_xtol: float = 1e-12
    locate_ftol: float = 1e-11
    flag: float = 1e-3
    falsi_clamp: float = 1e-4
    local_plane: float = 0.25
    wander: float = 0.5
    bad_steps: int = 3
    fail_gap: float = 1e-7
    merge: float = 1e-8
    phase_tol: float = 0.2
    max_depth: int = 4

    def __post_init__(self):
        for name in ("near", "locate_tol", "omega_tol", "locate_xtol", "locate_ftol", "flag", "falsi_clamp",
                     "local_plane", "wander", "fail_gap", "merge", "phase_tol"):
            positive(f"continuation.grazing.{name}", getattr(self, name))
        for name in ("max_iter", "locate_max", "bad_steps"):
            count(f"continuation.grazing.{name}", getattr(self, name), 1)
        count("continuation.grazing.max_depth", self.max_depth, 0)
        check("continuation.grazing.contraction", self.contraction, 0.0 < self.contraction < 1.0,
              "use 0 < contraction < 1")
        flag("continuation.grazing.locate", self.locate)
