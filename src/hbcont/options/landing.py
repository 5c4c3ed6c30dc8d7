"""Options of the landing analysis and of the seeding of period-n branches (:mod:`hbcont.analyses.landings`)."""
from __future__ import annotations

from dataclasses import dataclass

from ..checks import check, count, flag, positive
from ..limits import MAX_PERIOD
from .base import _Options

LANDING_KINDS = ("fold", "neimark-sacker", "period-doubling")


@dataclass(frozen=True)
class LandingOptions(_Options):
    """Where the response goes from a fold, Neimark–Sacker or period-doubling point.

    Attributes
    ----------
    kinds : tuple of str
        The special points landed from (default fold, neimark-sacker, period-doubling).
    offset : float
        The run is at ``Omega = Omega_b (1 +- offset)`` just past the point: beyond a fold (where
        the branch no longer exists), into the unstable side of a NS or PD point (default 1e-3).
        A slow sweep leaves the branch at the fold itself, so the run should start as close to it
        as the transient's length allows: on the paper's ship the jump from the fold at
        Omega = 1.12492 lands on a period-3 orbit from 1e-3 past it and on the lower period-1
        branch from 5e-3 past it (docs/subharmonics.md); the basin boundary lies in between.
    kick : float
        Off an unstable orbit (NS, PD) the run starts this far from it, relative to the state's
        largest component, along the first displacement (default 1e-3).
    max_periods : int
        Forcing periods integrated at most (default 4000).
    tol : float
        Period-to-period (or m-periods) relative change of a settled orbit (default 1e-6: the
        landed orbit is then corrected onto the harmonic balance by Newton).
    rtol, atol : float
        The integrator's tolerances (default 1e-9, 1e-11).
    max_order : int
        Largest period tested, in forcing periods (default 12).
    match_rtol : float
        A landed orbit lies on a traced branch when its coefficients are within this of the
        branch's at that Omega, relative to their largest (default 1e-4).
    period_rtol : float
        A time-domain orbit that repeats after m periods has the period d (the smallest divisor of m)
        after which its state returns to within this of its start, relative to its largest
        component (default 1e-2: far below the distance between the points of a period-m orbit d
        periods apart, above a slowly decaying transient).  With a loose ``tol`` such a transient
        can make m a multiple of the true period.
    window_periods : int
        Periods sampled after ``max_periods`` to tell a quasi-periodic response (default 64) ...
    window_samples : int
        ... at this many samples per period (default 128).
    line_fraction : float
        Quasi-periodic: this fraction of the signal's power lies in the ``lines`` largest spectral
        lines, and one of them is not a multiple of Omega / m for m <= max_order (default 0.99).
    lines : int
        See ``line_fraction`` (default 24).
    """

    kinds: tuple = LANDING_KINDS
    offset: float = 1e-3
    kick: float = 1e-3
    max_periods: int = 4000
    tol: float = 1e-6
    rtol: float = 1e-9
    atol: float = 1e-11
    max_order: int = MAX_PERIOD
    match_rtol: float = 1e-4
    period_rtol: float = 1e-2
    window_periods: int = 64
    window_samples: int = 128
    line_fraction: float = 0.99
    lines: int = 24

    def __post_init__(self):
        kinds = tuple(self.kinds)
        check("landing.kinds", self.kinds, bool(kinds) and all(k in LANDING_KINDS for k in kinds),
              f"use some of {list(LANDING_KINDS)}")
        object.__setattr__(self, "kinds", kinds)
        for name in ("offset", "kick", "tol", "rtol", "atol", "match_rtol", "period_rtol", "line_fraction"):
            positive(f"landing.{name}", getattr(self, name))
        check("landing.offset", self.offset, self.offset < 0.5, "use a relative offset below 0.5")
        check("landing.line_fraction", self.line_fraction, self.line_fraction <= 1.0, "use a fraction <= 1")
        count("landing.max_periods", self.max_periods, 1)
        count("landing.window_periods", self.window_periods, 4)
        count("landing.window_samples", self.window_samples, 4)
        count("landing.lines", self.lines, 1)
        count("landing.max_order", self.max_order, 1)
        check("landing.max_order", self.max_order, self.max_order <= MAX_PERIOD, f"use at most {MAX_PERIOD}")


@dataclass(frozen=True)
class SeedOptions(_Options):
    """How ``trace --period N`` finds starts of period-N branches besides period doublings and landings.

    Attributes
    ----------
    scan_points : int
        The start scan integrates at this many frequencies spread evenly over the window (default 8;
        0: no scan).
    scan_scales : tuple of float
        ... from each of these multiples of the period-1 orbit's state there (0: from rest;
        default (0.0, 1.5)).
    scan_frequencies : tuple of float
        Further frequencies of the start scan, e.g. where a time integration found a subharmonic
        (default none); those outside the window are skipped.
    landings : bool
        Also seed from the landing analysis of the period-1 branch (default True).
    """

    scan_points: int = 8
    scan_scales: tuple = (0.0, 1.5)
    scan_frequencies: tuple = ()
    landings: bool = True

    def __post_init__(self):
        count("seed.scan_points", self.scan_points, 0)
        scales = tuple(float(s) for s in self.scan_scales)
        check("seed.scan_scales", self.scan_scales, all(s >= 0 for s in scales), "use multiples >= 0")
        object.__setattr__(self, "scan_scales", scales)
        freqs = tuple(float(w) for w in self.scan_frequencies)
        check("seed.scan_frequencies", self.scan_frequencies, all(w > 0 for w in freqs), "use frequencies > 0")
        object.__setattr__(self, "scan_frequencies", freqs)
        flag("seed.landings", self.landings)
