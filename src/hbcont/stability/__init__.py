"""Stability of periodic solutions: Hill's method (:mod:`.hill`, :mod:`.labels`) and shooting (:mod:`.floquet`).

The shooting names are re-exported lazily, so importing the Hill modules does
not import the time-domain integrators.
"""
_FLOQUET = ("ShootingOptions", "ShootingResult", "ShootingStatus", "shooting", "floquet_multipliers_shooting",
            "multiplier_distance", "crossing_kind", "locate_stability_change")


def __getattr__(name):
    if name in _FLOQUET:
        from . import floquet
        return getattr(floquet, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = list(_FLOQUET)
