"""What vibrates: the paper's ship model, benchmark oscillators, nonlinear elements."""
from .beam import FreeFreeBeamModes, free_free_roots
from .ship import (
    EquipmentParameters,
    IsolatorParameters,
    ShipModel,
    ShipParameters,
    WaveParameters,
)

__all__ = [
    "FreeFreeBeamModes",
    "free_free_roots",
    "ShipParameters",
    "EquipmentParameters",
    "IsolatorParameters",
    "WaveParameters",
    "ShipModel",
]
