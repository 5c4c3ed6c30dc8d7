"""The harmonic-balance residual of a bare model, for callers that start from a model (shooting, tests)."""
from __future__ import annotations

from ..checks import check
from ..errors import InputError
from ..models.mdof import MDOFModel
from ..models.ship import ShipModel
from ..options import HBOptions
from .mdof_residual import MDOFHarmonicBalance
from .ship_residual import ShipHarmonicBalance


def harmonic_balance(model, harmonics: int, options: HBOptions = HBOptions()):
    """The multi-harmonic residual of ``model`` with ``harmonics`` harmonics.

    Parameters
    ----------
    model : ShipModel or MDOFModel
    harmonics : int
    options : HBOptions

    Returns
    -------
    ShipHarmonicBalance or MDOFHarmonicBalance

    Raises
    ------
    InputError
        For anything that is not one of the two model types.
    """
    if isinstance(model, ShipModel):
        return ShipHarmonicBalance(model, harmonics, options=options)
    if isinstance(model, MDOFModel):
        return MDOFHarmonicBalance(model, harmonics, options=options)
    raise InputError("model", type(model).__name__, "pass a ShipModel or an MDOFModel")


def harmonic_balance_for_size(model, size: int):
    """The residual of ``model`` whose unknown vector has ``size`` entries.

    Parameters
    ----------
    model : ShipModel or MDOFModel
    size : int
        Length of the unknown vector: m (2H+1) for m analysed coordinates
        (m = 1 for the ship), so H = (size/m - 1)/2.

    Returns
    -------
    ShipHarmonicBalance or MDOFHarmonicBalance
        With the default :class:`~hbcont.options.HBOptions`.

    Raises
    ------
    InputError
        When ``size`` is not m (2H+1) with H >= 1, or for another model type.
    """
    m = model.coordinates()[0].shape[0] if isinstance(model, MDOFModel) else 1
    nb = size // m if m else 0
    check("x_hb", (size,), m > 0 and size == m * nb and nb >= 3 and nb % 2 == 1,
          f"use m (2H+1) coefficients for the m = {m} analysed coordinates, H >= 1")
    return harmonic_balance(model, (nb - 1) // 2)


__all__ = ["harmonic_balance", "harmonic_balance_for_size"]
