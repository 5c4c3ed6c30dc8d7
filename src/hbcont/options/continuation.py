"""Options of the solvers and of continuation: Newton, naive sweeps, pseudo-arclength continuation, pieces."""
from __future__ import annotations

from dataclasses import dataclass, field

from ..checks import check, count, flag, positive
from ..errors import InputError
from .base import _Options
from .grazing import GrazingOptions

#: degrees
RIGHT_ANGLE = 90.0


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
    armijo : float
        A backtracked step is accepted when ``|R_new| <= (1 - armijo t) |R| + ftol`` for
        the step fraction t (default 1e-4).
    """

    xtol: float = 1e-12
    xabs: float = 1e-14
    ftol: float = 1e-14
    max_iter: int = 40
    backtrack: int = 6
    armijo: float = 1e-4

    def __post_init__(self):
        positive("newton.armijo", self.armijo)
        positive("newton.xtol", self.xtol)
        positive("newton.xabs", self.xabs)
        positive("newton.ftol", self.ftol)
        count("newton.max_iter", self.max_iter, 1)
        count("newton.backtrack", self.backtrack, 0)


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
    jump_depth : int
        A step whose reverse solve does not return is halved and each half tested
        the same way, this many times (default 6).
    grid_rtol : float
        The last grid point is dropped when it lies within this fraction of a step of
        the end, which is then added exactly (default 1e-9).
    """

    step: float = 0.005
    same_rtol: float = 1e-6
    jump_rtol: float = 0.05
    jump_depth: int = 6
    grid_rtol: float = 1e-9

    def __post_init__(self):
        count("sweep.jump_depth", self.jump_depth, 0)
        positive("sweep.grid_rtol", self.grid_rtol)
        positive("sweep.step", self.step)
        positive("sweep.same_rtol", self.same_rtol)
        positive("sweep.jump_rtol", self.jump_rtol)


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
        ... or the residual inf-norm below this (default 1e-13, absolute: in the units of
        the residual).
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
    start_max_iter : int
        Newton iterations correcting the start point at fixed lam (default 40).
    end_max_iter : int
        Newton iterations correcting the last point onto the window edge (default 30).
    quadratic_factor : float
        The corrector also stops when the quadratic-convergence estimate of its next
        update, |dy_k|^2 / |dy_{k-1}|, is below ``quadratic_factor * xtol`` (default 0.1).
    closed_min_steps : int
        A closed curve (an isola) is recognised only after this many steps (default 5).
    fold_max_iter : int
        Newton iterations on the minimally augmented fold system (default 12).
    fold_fd_step : float
        Relative step of the central differences that give the test function's
        derivatives, ``eps = fold_fd_step |x| / |v|`` (default 1e-6).
    fold_xtol : float
        The fold's x converged when the update is below this times |x| (default 1e-10).
    fold_wander : float
        Newton is abandoned for the chord fallback when an update exceeds this many
        times the bracket (default 10).
    fold_chord_tol : float
        Tolerance of the chord fallback: on the test function d lam / ds and on the
        bracket, and of its corrector (default 1e-13).
    fold_chord_corrector_iter, fold_chord_max_iter : int
        Corrector iterations per trial point (default 30) and regula-falsi iterations
        (default 60) of the chord fallback.
    fold_step_margin : float
        A fold found by the augmented Newton iteration is kept only when its chord parameter
        between the two points lies in [-margin, 1 + margin] (default 0.05); else the chord
        fallback locates it (next to a grazing point the finite differences of the Jacobian
        can lead Newton to another fold).
    grazing : GrazingOptions
        Continuation through grazing points of laws with exponent < 1 (a dict is converted).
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
    start_max_iter: int = 40
    end_max_iter: int = 30
    quadratic_factor: float = 0.1
    closed_min_steps: int = 5
    fold_max_iter: int = 12
    fold_fd_step: float = 1e-6
    fold_xtol: float = 1e-10
    fold_wander: float = 10.0
    fold_chord_tol: float = 1e-13
    fold_chord_corrector_iter: int = 30
    fold_chord_max_iter: int = 60
    fold_step_margin: float = 0.05
    grazing: GrazingOptions = field(default_factory=GrazingOptions)

    def __post_init__(self):
        if isinstance(self.grazing, dict):
            try:
                object.__setattr__(self, "grazing", GrazingOptions(**self.grazing))
            except TypeError as exc:
                raise InputError("continuation.grazing", self.grazing, f"use GrazingOptions fields ({exc})") from None
        check("continuation.grazing", type(self.grazing).__name__, isinstance(self.grazing, GrazingOptions),
              "pass a hbcont.options.GrazingOptions")
        for name in ("start_max_iter", "end_max_iter", "closed_min_steps", "fold_max_iter",
                     "fold_chord_corrector_iter", "fold_chord_max_iter"):
            count(f"continuation.{name}", getattr(self, name), 1)
        for name in ("quadratic_factor", "fold_fd_step", "fold_xtol", "fold_wander", "fold_chord_tol",
                     "fold_step_margin"):
            positive(f"continuation.{name}", getattr(self, name))
        for name in ("ds0", "ds_min", "ds_max", "max_contraction", "max_angle", "xtol", "ftol", "fold_tol",
                     "x_floor", "lam_scale", "x_max"):
            positive(f"continuation.{name}", getattr(self, name))
        check("continuation.ds0", self.ds0, self.ds_min <= self.ds0 <= self.ds_max,
               f"need ds_min <= ds0 <= ds_max (ds_min = {self.ds_min}, ds_max = {self.ds_max})")
        count("continuation.max_steps", self.max_steps, 1)
        count("continuation.max_iter", self.max_iter, 2)
        count("continuation.target_iter", self.target_iter, 1)
        check("continuation.predictor", self.predictor, self.predictor in ("tangent", "secant"),
               'use "tangent" or "secant"')
        check("continuation.corrector", self.corrector, self.corrector in ("keller", "moore-penrose"),
               'use "keller" or "moore-penrose"')
        check("continuation.scaling", self.scaling, self.scaling in ("relative", "none"),
               'use "relative" or "none"')
        check("continuation.step_growth", self.step_growth, self.step_growth >= 1.0, "use a factor >= 1")
        check("continuation.step_shrink", self.step_shrink, 0.0 < self.step_shrink < 1.0, "use 0 < factor < 1")
        check("continuation.max_angle", self.max_angle, self.max_angle < RIGHT_ANGLE, "use an angle below 90 degrees")
        flag("continuation.detect_folds", self.detect_folds)


@dataclass(frozen=True)
class PieceOptions(_Options):
    """Disconnected pieces and isolated branches of a response curve (:mod:`hbcont.continuation.pieces`).

    Attributes
    ----------
    max_pieces : int
        Pieces traced from solutions at the window ends that the first piece misses (default 8).
    isola_frequencies : int
        Frequencies spread over the window at which ``trace(isolas=True)`` counts the solutions
        reachable from the fresh starts (default 120).
    max_isolas : int
        Isolated closed branches traced at most (default 8).
    same_rtol : float
        Two Newton solutions at one frequency are the same when they differ by less than this
        relative to their size (default 1e-8).
    on_piece_rtol : float
        A solution this close (relative) to a traced piece's interpolated crossing of its
        frequency lies on that piece (default 1e-2: interpolation accuracy).
    point_rtol : float
        A window-end solution that equals a stored point of a piece to this relative accuracy
        starts no new piece (default 1e-6) ...
    lam_rtol : float
        ... where the point's parameter equals the end's to this relative accuracy (default 1e-12).
    min_isola_points : int
        An isola continuation with fewer points is not kept, and the search at that frequency
        stops (default 3).
    """

    max_pieces: int = 8
    isola_frequencies: int = 120
    max_isolas: int = 8
    same_rtol: float = 1e-8
    on_piece_rtol: float = 1e-2
    point_rtol: float = 1e-6
    lam_rtol: float = 1e-12
    min_isola_points: int = 3

    def __post_init__(self):
        for name in ("max_pieces", "isola_frequencies", "max_isolas", "min_isola_points"):
            count(f"pieces.{name}", getattr(self, name), 1)
        for name in ("same_rtol", "on_piece_rtol", "point_rtol", "lam_rtol"):
            positive(f"pieces.{name}", getattr(self, name))


@dataclass(frozen=True)
class FoldCurveOptions(_Options):
    """Two-parameter continuation of folds (:func:`hbcont.fold_curves`, :mod:`hbcont.continuation.fold_curve`).

    Attributes
    ----------
    seeds : int
        Parameter values spread over the window at which one-parameter branches are traced
        for folds, besides the config's own value (default 5).
    log_ratio : float
        Continue in log(param) by default when the window spans at least this factor (default 10).
    rel_step : float
        Relative step of the central differences in the parameter (default 1e-6).
    same_rtol : float
        A seed value this close to a window end is the end (no continuation towards it) (default 1e-12).
    on_curve_tol : float
        A fold lies on a computed curve when the curve's corrected crossing of its parameter
        value reaches its Omega to this relative accuracy (default 1e-7) ...
    on_curve_window : float
        ... trying only crossings whose interpolated Omega is within this fraction of the
        local step (default 0.1) ...
    on_curve_min_step : float
        ... or of this step, whichever is larger (default 1e-3).
    on_curve_xtol : float
        Newton tolerance of that correction (default 1e-11) ...
    on_curve_max_iter : int
        ... and its iteration budget (default 20).
    """

    seeds: int = 5
    log_ratio: float = 10.0
    rel_step: float = 1e-6
    same_rtol: float = 1e-12
    on_curve_tol: float = 1e-7
    on_curve_window: float = 0.1
    on_curve_min_step: float = 1e-3
    on_curve_xtol: float = 1e-11
    on_curve_max_iter: int = 20

    def __post_init__(self):
        count("fold_curves.seeds", self.seeds, 0)
        count("fold_curves.on_curve_max_iter", self.on_curve_max_iter, 1)
        for name in ("log_ratio", "rel_step", "same_rtol", "on_curve_tol", "on_curve_window", "on_curve_min_step",
                     "on_curve_xtol"):
            positive(f"fold_curves.{name}", getattr(self, name))


@dataclass(frozen=True)
class SwitchOptions(_Options):
    """Branch switching at a branch point or a period doubling (:mod:`hbcont.continuation.switching`).

    Attributes
    ----------
    step : float
        The first point of the bifurcating branch is corrected on the hyperplane through
        ``y_bp + step * max(|x_bp|, floor) * d`` orthogonal to the bifurcating direction d
        (scaled metric of the continuation; default 0.02, a 2 % perturbation).
    floor : float
        Smallest scale of that step (default 1e-8).
    corrector_iter : int
        Newton iterations of that first correction (default 30).
    """

    step: float = 0.02
    floor: float = 1e-8
    corrector_iter: int = 30

    def __post_init__(self):
        positive("switch.step", self.step)
        positive("switch.floor", self.floor)
        count("switch.corrector_iter", self.corrector_iter, 1)
