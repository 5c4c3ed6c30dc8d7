"""Frozen, validated option sets, one per component.

Every tolerance and limit a solver uses is a documented field here with its
default; function bodies hold no tuning numbers.  Invariants are checked in
``__post_init__`` and a violation raises :class:`hbcont.errors.InputError`
quoting the bad value (:mod:`hbcont.checks`).  ``replace(**changes)`` gives a
validated copy, ``to_dict()`` a plain view for provenance.

=================  =====================================================
module             options
=================  =====================================================
``continuation``   :class:`NewtonOptions`, :class:`SweepOptions`, :class:`ContinuationOptions`, :class:`PieceOptions`,
                   :class:`FoldCurveOptions`, :class:`SwitchOptions`
``hb``             :class:`HBOptions`
``stability``      :class:`StabilityOptions`, :class:`ShootingOptions`
``timedomain``     :class:`SteadyStateOptions`, :class:`RampOptions`
``postprocess``    :class:`AttractorOptions`, :class:`OrbitOptions`
``landing``        :class:`LandingOptions`, :class:`SeedOptions`
=================  =====================================================
"""
from .base import IMPLICIT, METHODS, _Options, check_integrator
from .continuation import (ContinuationOptions, FoldCurveOptions, NewtonOptions, PieceOptions, SweepOptions,
                           SwitchOptions)
from .hb import QUADRATURES, HBOptions
from .landing import LANDING_KINDS, LandingOptions, SeedOptions
from .postprocess import AttractorOptions, OrbitOptions
from .stability import FD_SCHEMES, MONODROMY, ShootingOptions, StabilityOptions
from .timedomain import RampOptions, SteadyStateOptions

__all__ = ["NewtonOptions", "SweepOptions", "ContinuationOptions", "PieceOptions", "FoldCurveOptions", "SwitchOptions",
           "HBOptions", "StabilityOptions", "ShootingOptions", "SteadyStateOptions", "RampOptions", "AttractorOptions",
           "OrbitOptions", "LandingOptions", "SeedOptions", "LANDING_KINDS",
           "QUADRATURES", "MONODROMY", "FD_SCHEMES", "METHODS",
           "IMPLICIT", "check_integrator", "_Options"]
