"""Options of stability: Hill's method, the monodromy, labels and bifurcation location, shooting."""
from __future__ import annotations

from dataclasses import dataclass

from ..checks import check, count, positive, positive_or_inf
from .base import METHODS, _Options

#: monodromy routes of :func:`hbcont.stability.exact_orbit.shooting`
MONODROMY = ("auto", "variational", "finite-difference")
#: finite-difference schemes of the monodromy
FD_SCHEMES = ("central", "forward")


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
    locate_max_iter : int
        Regula-falsi iterations of that location before it reports "bracketed" (default 80).
    real_tol : float
        A critical multiplier counts as real (a fold, a branch point or a period
        doubling) when its imaginary part is below this fraction of max(1, |mu|);
        else the crossing is a Neimark–Sacker one (default 1e-6).
    test_real_tol : float
        The test functions of the location separate real from complex multipliers
        by |Im mu| <= this (default 1e-9).
    fold_reach : int
        A label change within this many points of a located fold is attributed to the
        fold (default 3; a reduced Hill truncation can put the +1 crossing a point or
        two away from the harmonic-balance fold).
    hill_chunk : int
        Hill matrices built and eigen-solved as one stack, at most (default 128).
    monodromy_phase_step : float
        The monodromy's RK4 step resolves the fastest frequency w of the system and
        of its coefficients with h w <= this (default 0.25 rad) ...
    monodromy_min_steps : int
        ... with at least this many steps per (half) period (default 64).
    condensed : bool
        With ``method="auto"``: models whose variational system carries the linear structure's
        receptance at the nonlinear coordinate (the ship's hull at the isolator) get their
        multipliers through it (:mod:`hbcont.stability.condensed`: Hill's method with window
        H_s = H and every hull mode, cost independent of the number of modes) wherever it
        resolves the point; unresolved points (the isolator's eigenfunction reaches the window's
        edge) go to the monodromy, incomplete ones to the rules above (default True).
    condensed_edge_tol : float
        A point is resolved when the isolator's eigenvectors carry at most this fraction of
        their energy in the two outermost harmonics |j| >= H - 1 of the window (default 1e-4).
    condensed_copy_edge : float
        A root whose eigenvector carries more than this in the two outer harmonics is compared with
        its copies shifted by +-i Omega, and the best resolved is kept (default 1e-8).
    condensed_tol : float
        Newton on the condensed determinant is converged when its step is below this times
        max(1, Omega) (default 1e-11) ...
    condensed_max_iter : int
        ... within this many iterations (default 40).
    condensed_distinct_tol : float
        Two computed multipliers closer than this (relative) are one exponent found twice, and the
        point is incomplete (default 1e-6).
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
    locate_max_iter: int = 80
    real_tol: float = 1e-6
    test_real_tol: float = 1e-9
    fold_reach: int = 3
    hill_chunk: int = 128
    monodromy_phase_step: float = 0.25
    monodromy_min_steps: int = 64
    condensed: bool = False
    condensed_edge_tol: float = 1e-4
    condensed_copy_edge: float = 1e-8
    condensed_tol: float = 1e-11
    condensed_max_iter: int = 40
    condensed_distinct_tol: float = 1e-6

    def __post_init__(self):
        for name in ("condensed_edge_tol", "condensed_copy_edge", "condensed_tol", "condensed_distinct_tol"):
            positive(f"stability.{name}", getattr(self, name))
        count("stability.condensed_max_iter", self.condensed_max_iter, 1)
        check("stability.condensed", self.condensed, isinstance(self.condensed, bool), "use True or False")
        for name in ("real_tol", "test_real_tol", "monodromy_phase_step"):
            positive(f"stability.{name}", getattr(self, name))
        count("stability.locate_max_iter", self.locate_max_iter, 1)
        count("stability.fold_reach", self.fold_reach, 0)
        count("stability.hill_chunk", self.hill_chunk, 1)
        count("stability.monodromy_min_steps", self.monodromy_min_steps, 1)
        count("stability.max_size", self.max_size, 2)
        count("stability.monodromy_min_harmonics", self.monodromy_min_harmonics, 1)
        check("stability.hill_margin", self.hill_margin,
               isinstance(self.hill_margin, (int, float)) and not isinstance(self.hill_margin, bool)
               and self.hill_margin >= 1.0, "use a number >= 1")
        if self.mode_cutoff is not None:
            positive("stability.mode_cutoff", self.mode_cutoff)
        check("stability.method", self.method, self.method in ("auto", "hill", "monodromy"),
               'use "auto", "hill" or "monodromy"')
        if self.harmonics is not None:
            count("stability.harmonics", self.harmonics, 1)
        check("stability.sorting", self.sorting, self.sorting in ("imaginary", "symmetry"),
               'use "imaginary" or "symmetry"')
        positive("stability.tol", self.tol)
        positive("stability.locate_tol", self.locate_tol)


@dataclass(frozen=True)
class ShootingOptions(_Options):
    """Settings of :func:`shooting`.

    Attributes
    ----------
    method : str
        solve_ivp method (default ``"DOP853"``, 8th order: the period map needs
        about 10 correct digits).  Implicit methods get the block-diagonal
        Jacobian diag(J, J x I) of the augmented system (exact for the state
        part, the second-derivative coupling omitted).
    rtol, atol : float
        Integrator tolerances (defaults 1e-12, 1e-14), for the state and the
        variational part alike.
    max_step : float
        Largest integrator step in T (default inf).
    tol : float
        Newton is converged when ``|Phi_P(s0) - s0|_inf <= tol * |s0|_inf``
        (default 1e-9; the residual floor is about rtol times the growth of
        errors over one period).
    max_iter : int
        Newton iterations, i.e. period maps with monodromy, before status
        ``max-iterations`` (default 12; 2–4 are usual from an H >= 3 start).
    backtrack : int
        Step halvings in a row when an iterate increases the residual
        (default 4; 0 gives plain Newton).  Each halving costs an iteration.
    monodromy : {"auto", "variational", "finite-difference"}
        "auto" (default): variational equations where the vector field has a
        continuous Jacobian (p, q >= 1), finite differences otherwise.
    fd_step : float
        Finite-difference step relative to ``|s0|_inf`` (default 1e-5).  The
        integration error of the copies grows like 1/h below about 1e-6 and
        the truncation error like h^2 above 1e-4 (measured for p = 0.5 and
        q = 0.5, ``docs/stability.md``).
    fd_scheme : {"central", "forward"}
        Central (default, error O(h^2), 2n + 1 runs) or forward (O(h), n + 1 runs).
    samples : int
        Equidistant samples of the exact orbit for its Fourier coefficients
        (default 512).
    split_at_kinks : bool
        Restart the integrator at the zero crossings of the non-smooth
        arguments (default True; see :func:`hbcont.timedomain.integrate.integrate`).
    divergence_factor : float
        Newton gives up (status ``diverged``) when the residual exceeds its start value
        by this factor ...
    divergence_after : int
        ... after at least this many iterations (defaults 1e3 and 3).
    """

    method: str = "DOP853"
    rtol: float = 1e-12
    atol: float = 1e-14
    max_step: float = float("inf")
    tol: float = 1e-9
    max_iter: int = 12
    backtrack: int = 4
    monodromy: str = "auto"
    fd_step: float = 1e-5
    fd_scheme: str = "central"
    samples: int = 512
    split_at_kinks: bool = True
    divergence_factor: float = 1e3
    divergence_after: int = 3

    def __post_init__(self):
        positive("shooting.divergence_factor", self.divergence_factor)
        count("shooting.divergence_after", self.divergence_after, 1)
        check("shooting.method", self.method, self.method in METHODS, f"use one of {list(METHODS)}")
        for name in ("rtol", "atol", "tol", "fd_step"):
            positive(f"shooting.{name}", getattr(self, name))
        positive_or_inf("shooting.max_step", self.max_step)
        count("shooting.max_iter", self.max_iter, 1)
        count("shooting.backtrack", self.backtrack, 0)
        count("shooting.samples", self.samples, 3)
        check("shooting.monodromy", self.monodromy, self.monodromy in MONODROMY, f"use one of {list(MONODROMY)}")
        check("shooting.fd_scheme", self.fd_scheme, self.fd_scheme in FD_SCHEMES, f"use one of {list(FD_SCHEMES)}")
        check("shooting.split_at_kinks", self.split_at_kinks, isinstance(self.split_at_kinks, bool),
               "use True or False")
        check("shooting.fd_step", self.fd_step, self.fd_step < 1.0, "use a relative step < 1")
