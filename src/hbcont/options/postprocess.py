"""Options of the post-processing: what a time-domain run's period-end states have settled on."""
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


__all__ = ["AttractorOptions"]
