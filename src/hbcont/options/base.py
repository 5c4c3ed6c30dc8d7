"""The base of every option class: validated ``replace`` and a plain-dict view."""
from __future__ import annotations

import dataclasses

from ..checks import check, positive, positive_or_inf
from ..errors import InputError

#: solve_ivp methods; the implicit ones get the analytic Jacobian when it exists
METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")
IMPLICIT = ("Radau", "BDF", "LSODA")


def check_integrator(prefix: str, method, rtol, atol, max_step):
    """Validate the solve_ivp settings shared by steady states, ramps and shooting.

    Parameters
    ----------
    prefix : str
        Option-set name used in the messages (``"steady_state"``, ``"ramp"``).
    method : str
        A solve_ivp method, one of :data:`METHODS`.
    rtol, atol : float
        Integrator tolerances, > 0.
    max_step : float
        Largest step, > 0 (``inf`` for no limit).

    Raises
    ------
    InputError
        For the first setting that is not allowed (named ``<prefix>.<setting>``).
    """
    check(f"{prefix}.method", method, method in METHODS, f"use one of {list(METHODS)}")
    positive(f"{prefix}.rtol", rtol)
    positive(f"{prefix}.atol", atol)
    positive_or_inf(f"{prefix}.max_step", max_step)


class _Options:
    """Mixin: ``replace`` with validation and a plain-dict view for provenance."""

    def replace(self, **changes):
        """A validated copy with some fields changed.

        Parameters
        ----------
        **changes
            Field name -> new value; the new set is checked by ``__post_init__``.

        Returns
        -------
        The same option class.

        Raises
        ------
        InputError
            An unknown field name, or a new value that is not allowed.

        Examples
        --------
        >>> from hbcont.options import NewtonOptions
        >>> NewtonOptions().replace(max_iter=80).max_iter
        80
        """
        names = {f.name for f in dataclasses.fields(self)}
        for key in changes:
            if key not in names:
                raise InputError(type(self).__name__, key, f"known options are {sorted(names)}")
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        """The fields as a plain dict (enum values replaced by their values), for provenance.

        Returns
        -------
        dict
        """
        return {k: (v.value if hasattr(v, "value") else v) for k, v in dataclasses.asdict(self).items()}
