"""Frozen, validated option sets, one per component.

Every tolerance and limit used by a solver lives here with its documented
default; function bodies contain no bare numbers.  Invariants are checked in
``__post_init__`` and a violation raises :class:`hbcont.errors.InputError`
quoting the bad value.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from .errors import InputError


def _check(name: str, value, ok: bool, allowed: str):
    if not ok:
        raise InputError(name, value, allowed)


def _positive(name, value):
    _check(name, value, isinstance(value, (int, float)) and value > 0, "use a number > 0")


def _count(name, value, minimum):
    _check(name, value, isinstance(value, int) and not isinstance(value, bool) and value >= minimum,
           f"use an integer >= {minimum}")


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
