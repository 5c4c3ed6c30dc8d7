"""A user's force law: any object with vectorised ``force(u)`` and ``derivative(u)``, checked and wrapped.

The wrapper supplies the attributes of :class:`hbcont._typing.ForceLaw` (a user law is
integrated by the uniform AFT, :func:`hbcont.hb.aft.make_quadrature`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .laws import NOT_A_POWER_LAW

#: a user law is tried on this many samples in [-1, 1] before it is accepted
PROBE_SAMPLES = 5


@dataclass(frozen=True, eq=False)
class UserLaw:
    """A user's law: any object with vectorised ``force(u)`` and ``derivative(u)``, integrated by the uniform AFT.

    The object is called on arrays of samples and must return arrays of the same shape;
    its slope must be finite (the uniform grid of ``HBOptions.time_samples`` samples per
    period integrates it: a kinked law converges like N^-2, so raise ``time_samples`` or
    write it as a :class:`Gap`).

    Parameters
    ----------
    obj : object
        Has ``force(u)`` and ``derivative(u)``.
    name : str
        How the law is described in messages (default the object's class name).

    Raises
    ------
    InputError
        An object whose ``force``/``derivative`` is missing, fails, or returns the wrong
        shape or non-finite values on a test array.

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.models.user_law import UserLaw
    >>> class Softening:
    ...     def force(self, u): return u - u ** 3 / 3
    ...     def derivative(self, u): return 1 - u ** 2
    >>> UserLaw(Softening()).force(np.array([0.0, 1.0]))
    array([0.        , 0.66666667])
    """

    obj: object
    name: str = ""

    quadrature = "uniform"
    smooth = False
    degree = 0
    bounded_slope = True
    exponent = NOT_A_POWER_LAW
    coefficient = NOT_A_POWER_LAW
    breakpoints = ()

    def __post_init__(self):
        if not self.name:
            object.__setattr__(self, "name", type(self.obj).__name__)
        probe = np.linspace(-1.0, 1.0, PROBE_SAMPLES)
        for method in ("force", "derivative"):
            fn = getattr(self.obj, method, None)
            if not callable(fn):
                raise InputError("law", self.name, f"a user law needs a method {method}(u)")
            try:
                out = np.asarray(fn(probe), dtype=float)
            except Exception as exc:   # the user's code: any failure is bad input
                raise InputError("law", self.name, f"{method}(u) failed on an array: {exc}") from None
            if out.shape != probe.shape or not np.all(np.isfinite(out)):
                raise InputError("law", self.name, f"{method}(u) must return finite values of the shape of u "
                                 "(vectorised)")

    def force(self, u):
        """The user's ``force(u)`` as a float array.

        Parameters
        ----------
        u : array_like
            Samples of the argument.

        Returns
        -------
        array, the shape of ``u``
        """
        return np.asarray(self.obj.force(np.asarray(u, dtype=float)), dtype=float)

    def derivative(self, u):
        """The user's ``derivative(u)`` as a float array.

        Parameters
        ----------
        u : array_like
            Samples of the argument.

        Returns
        -------
        array, the shape of ``u``
        """
        return np.asarray(self.obj.derivative(np.asarray(u, dtype=float)), dtype=float)
