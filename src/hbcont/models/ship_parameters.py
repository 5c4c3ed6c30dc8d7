"""The paper's model parameters in SI units (config sections [ship], [equipment], [isolator], [wave]).

Each dataclass validates its values at construction (one-line :class:`hbcont.errors.InputError`).
"""
from __future__ import annotations

from dataclasses import dataclass

from ..checks import check, integer, nonnegative, positive, real
from ..errors import InputError
from ..limits import MAX_ELASTIC_MODES, MAX_EXPONENT, MAX_SCALE_RATIO


@dataclass(frozen=True)
class ShipParameters:
    """The hull and the water, SI units (config section ``[ship]``).

    Attributes
    ----------
    length, breadth, draught : float
        L, B and d [m] (defaults 143, 21.3, 7.5: the paper's ship).
    mass : float
        Displacement M_b [kg] (default 2.35e7).
    EI : float
        Bending stiffness [N m^2] (default 5.43e12).
    added_mass : float
        rho_a [kg/m] (default 0).
    fluid_damping : float
        b [N s/m^2] (default 1.9e4).
    elastic_modes : int
        Elastic modes besides heave and pitch, 0 (rigid ship) to
        :data:`~hbcont.limits.MAX_ELASTIC_MODES` (default 3).
    water_density, gravity : float
        rho [kg/m^3] and g [m/s^2] (defaults 1025, 9.81); buoyancy k_w = rho g B.

    Raises
    ------
    InputError
        A value that is not positive (non-negative for added_mass and
        fluid_damping) or an elastic mode count out of range.
    """

    length: float = 143.0
    breadth: float = 21.3
    draught: float = 7.5
    mass: float = 2.35e7
    EI: float = 5.43e12
    added_mass: float = 0.0
    fluid_damping: float = 1.9e4
    elastic_modes: int = 3
    water_density: float = 1025.0
    gravity: float = 9.81

    def __post_init__(self):
        for name in ("length", "breadth", "draught", "mass", "EI", "water_density", "gravity"):
            positive(f"ship.{name}", getattr(self, name))
        nonnegative("ship.added_mass", self.added_mass)
        nonnegative("ship.fluid_damping", self.fluid_damping)
        allowed = f"use an integer from 0 (rigid ship) to {MAX_ELASTIC_MODES}"
        m = integer("ship.elastic_modes", self.elastic_modes, allowed)
        check("ship.elastic_modes", m, 0 <= m <= MAX_ELASTIC_MODES, allowed)


@dataclass(frozen=True)
class EquipmentParameters:
    """Equipment mass [kg] and mounting position x_c / L (``[equipment]``).

    Attributes
    ----------
    mass : float
        M [kg], > 0 (default 9.6e3).
    position : float
        x_c / L in [0, 1] (default 0.25).

    Raises
    ------
    InputError
        A non-positive mass or a position outside [0, 1].
    """

    mass: float = 9.6e3
    position: float = 0.25

    def __post_init__(self):
        positive("equipment.mass", self.mass)
        x = real("equipment.position", self.position, "use a fraction of the ship length in [0, 1]")
        check("equipment.position", x, 0.0 <= x <= 1.0, "use a fraction of the ship length in [0, 1]")


@dataclass(frozen=True)
class IsolatorParameters:
    """Isolator law ``f_c = C d'|d'|^(p-1) + K d|d|^(q-1)`` (``[isolator]``, eq. 1c).

    Attributes
    ----------
    stiffness : float
        K [N/m^q], > 0 (default 1.92e6).
    damping : float
        C [N (s/m)^p], >= 0 (default 2e3).
    p, q : float
        Damping and stiffness exponents, 0 < p, q <= 10 (defaults 1, 1: linear).

    Raises
    ------
    InputError
        A value out of range.
    """

    stiffness: float = 1.92e6
    damping: float = 2.0e3
    p: float = 1.0
    q: float = 1.0

    def __post_init__(self):
        positive("isolator.stiffness", self.stiffness)
        nonnegative("isolator.damping", self.damping)
        for name in ("p", "q"):
            allowed = f"use an exponent with 0 < value <= {MAX_EXPONENT:g}"
            v = real(f"isolator.{name}", getattr(self, name), allowed)
            check(f"isolator.{name}", v, 0.0 < v <= MAX_EXPONENT, allowed)


@dataclass(frozen=True)
class WaveParameters:
    """Wave amplitude a [m] and wavelength lambda [m] (``[wave]``).

    Attributes
    ----------
    amplitude : float
        a [m], > 0 (default 1); the length scale of the nondimensional model.
    wavelength : float
        lambda [m], > 0 (default 143, the paper's L).

    Raises
    ------
    InputError
        A value that is not positive.
    """

    amplitude: float = 1.0
    wavelength: float = 143.0

    def __post_init__(self):
        positive("wave.amplitude", self.amplitude)
        positive("wave.wavelength", self.wavelength)


def check_scales(ship: ShipParameters, equipment: EquipmentParameters, wave: WaveParameters) -> None:
    """Ratios of like quantities within :data:`~hbcont.limits.MAX_SCALE_RATIO` (the model's arithmetic stays finite).

    ``1/R <= a / L, lambda / L, M / M_b <= R``: beyond, ``M a^2 Omega0^3`` or the wave
    integrals of ``k L = 2 pi L / lambda`` overflow.

    Parameters
    ----------
    ship : ShipParameters
    equipment : EquipmentParameters
    wave : WaveParameters

    Raises
    ------
    InputError
        Naming the key whose ratio is out of range.
    """
    for key, value, ref, ref_key in (("wave.amplitude", wave.amplitude, ship.length, "ship.length"),
                                     ("wave.wavelength", wave.wavelength, ship.length, "ship.length"),
                                     ("equipment.mass", equipment.mass, ship.mass, "ship.mass")):
        ratio = value / ref
        if not 1.0 / MAX_SCALE_RATIO <= ratio <= MAX_SCALE_RATIO:
            raise InputError(key, value, f"must be within a factor {MAX_SCALE_RATIO:g} of {ref_key} = {ref:g}")
