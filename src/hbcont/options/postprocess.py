"""Options of the post-processing: what a time-domain run's period-end states have settled on; one orbit's sampling."""
from __future__ import annotations

from dataclasses import dataclass

from ..checks import check, count, positive
from .base import _Options


@dataclass(frozen=True)
class AttractorOptions(_Options):
    """Thresholds of :mod:`hbcont.postprocess.attractors` (all distances relative to the orbit's size).

    Attributes
    ----------
    orbit_tol : float
        The last period-end states within this of the analysed orbit: back on it (default 1e-3).
    saturation : float
        ... farther, but within this: the perturbation is still growing (default 1e-1).
    periodic_tol : float
        The last states repeating every m periods to this: period-m (default 1e-5).
    approach_tol : float
        ... repeating to this only, with the mismatch at most ``approach_ratio`` times the one of
        the states before them: approaching period-m (default 1e-3; lightly damped orbits take
        many periods).
    approach_ratio : float
        See ``approach_tol`` (default 0.5: the mismatch halves or faster).
    max_order : int
        Largest m tested (default 12).
    growth_skip : int
        The linear phase of the growth starts at period ``min(growth_skip, end / 3)``, after the
        stable components have decayed (default 50) ...
    growth_cap : float
        ... and ends where the distance to the orbit first reaches this (default 1e-1) ...
    growth_min : int
        ... and needs at least this many periods, else the growth rate is nan (default 10).
    """

    orbit_tol: float = 1e-3
    saturation: float = 1e-1
    periodic_tol: float = 1e-5
    approach_tol: float = 1e-3
    approach_ratio: float = 0.5
    max_order: int = 12
    growth_skip: int = 50
    growth_cap: float = 1e-1
    growth_min: int = 10

    def __post_init__(self):
        for name in ("orbit_tol", "saturation", "periodic_tol", "approach_tol", "approach_ratio", "growth_cap"):
            positive(f"attractor.{name}", getattr(self, name))
        for name, low in (("max_order", 1), ("growth_skip", 0), ("growth_min", 2)):
            count(f"attractor.{name}", getattr(self, name), low)
        check("attractor.saturation", self.saturation, self.saturation >= self.orbit_tol,
              "use a value at least attractor.orbit_tol")
        check("attractor.approach_ratio", self.approach_ratio, self.approach_ratio <= 1.0, "use a value <= 1")


@dataclass(frozen=True)
class OrbitOptions(_Options):
    """Sampling of one orbit (:mod:`hbcont.postprocess.orbit`) and of the per-point peaks of a branch.

    Attributes
    ----------
    time_samples : int
        Equidistant samples of the orbit's (n-fold) period (default 512); raised to 4 (H + 1)
        when that is more, so that the products of two signals (the powers, 2H harmonics) are
        sampled exactly: their sample means are their exact time averages and the FFT of the
        samples gives their exact harmonics.
    hull_points : int
        Equidistant positions x / L in [0, 1] of the input power density along the hull
        (default 201; odd, so that Simpson's rule applies).
    peak_samples_per_harmonic : int
        Grid points per harmonic of the search for a maximum over the period, refined by Newton
        (default 64, as ``HBOptions.peak_samples_per_harmonic``).
    peak_newton_steps : int
        Newton steps on du/dtheta = 0 from the best grid point (default 4).
    """

    time_samples: int = 512
    hull_points: int = 201
    peak_samples_per_harmonic: int = 64
    peak_newton_steps: int = 4

    def __post_init__(self):
        for name, low in (("time_samples", 4), ("hull_points", 3), ("peak_samples_per_harmonic", 4),
                          ("peak_newton_steps", 0)):
            count(f"orbit.{name}", getattr(self, name), low)
        check("orbit.hull_points", self.hull_points, self.hull_points % 2 == 1, "use an odd number (Simpson's rule)")


__all__ = ["AttractorOptions", "OrbitOptions"]
