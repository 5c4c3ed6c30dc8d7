"""Stability of periodic solutions.

=================  ==========================================================================
module             role
=================  ==========================================================================
``hill``           Hill's method: Floquet exponents from the harmonic-balance structure
``monodromy``      the monodromy of the variational equations by fixed-step RK4 / Gauss
``multipliers``    per point: Hill or monodromy, point by point or stacked along a branch
``classify``       the one classifier of a crossing (fold / period doubling / Neimark–Sacker) and test functions
``locate``         locating a stability change on the chord between two points; by shooting
``branch``         labels and bifurcations along a branch, inserted as points
``flow``           the period map and its monodromy (variational equations or finite differences)
``exact_orbit``    shooting: the exact periodic orbit near a harmonic-balance solution and its multipliers
=================  ==========================================================================

The shooting names are re-exported lazily, so importing the Hill modules does not
import the time-domain integrators.
"""
_SHOOTING = {"ShootingOptions": "exact_orbit", "ShootingResult": "exact_orbit", "ShootingStatus": "exact_orbit",
             "shooting": "exact_orbit", "floquet_multipliers_shooting": "exact_orbit", "multiplier_distance": "exact_orbit",
             "crossing_kind": "classify", "locate_stability_change": "locate"}


def __getattr__(name):
    if name in _SHOOTING:
        import importlib
        return getattr(importlib.import_module(f".{_SHOOTING[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = list(_SHOOTING)
