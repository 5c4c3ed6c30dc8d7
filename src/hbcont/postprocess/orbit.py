"""One periodic solution over its period: the :class:`Orbit` result and its physical units.

An orbit is a harmonic-balance solution synthesised over one period of the orbit (n forcing
periods for a period-n orbit) at ``n_t`` equidistant times ``T_j = j duration / n_t`` (the end
point left out, so that the sample mean of a signal of at most n_t / 2 - 1 harmonics is its
exact time average).  What it holds, and how it is computed from the harmonics, is described in
:mod:`hbcont.postprocess.ship_orbit` (the paper's ship, section 6 of the paper) and
:mod:`hbcont.postprocess.mdof_orbit` (MDOF models); the HDF5 layout is ``docs/hdf5.md``
(``/orbits/<name>/``).

Everything is stored in the nondimensional units of the branch datasets (ship: length a, time
1/Omega0, force M a Omega0^2, power M a^2 Omega0^3).  :meth:`Orbit.scaled` converts to SI
through the model's scales kept in ``attrs``; for MDOF models every scale is 1 (the model's
own units).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

#: what each stored quantity is (its unit follows from the kind and the orbit's scales)
KINDS = {
    "T": "time", "delta": "length", "z": "length", "hull": "length", "y": "length", "u": "length", "element_argument": "length",
    "delta_dot": "velocity", "z_dot": "velocity", "y_dot": "velocity", "u_dot": "velocity",
    "force": "force", "force_law": "force", "element_force": "force",
    "P_in": "power", "P_e": "power", "P_a": "power", "P_fluid": "power", "element_power": "power",
    "e_k": "energy", "p_in": "power_density", "p_in_mean": "power_density",
    "x": "position", "stations": "position",
}
#: SI unit of each kind (ship)
SI_UNITS = {"time": "s", "length": "m", "velocity": "m/s", "force": "N", "power": "W", "energy": "J",
            "power_density": "W/m", "position": "m"}
#: the peaks stored with each orbit (and, as per-point arrays, with each branch)
PEAK_NAMES = ("P_e_peak", "P_a_peak", "e_k_peak", "force_peak")


@dataclass
class Orbit:
    """One periodic solution sampled over its period, with its instantaneous power flow.

    Attributes
    ----------
    name : str
        Its name (the HDF5 group ``/orbits/<name>``).
    omega : float
        The frequency Omega (ship: omega_e / Omega0).
    period : int
        n: the orbit repeats every n forcing periods; ``duration = 2 pi n / Omega``.
    harmonics : int
        H of the harmonic balance (harmonics of the base frequency Omega / n).
    T : (n_t,) array
        Sample times over one period of the orbit, end point left out.
    coefficients : array
        The solution (one row of ``Branch.coefficients``).
    arrays : dict
        Time histories and profiles, nondimensional (:data:`KINDS`): (n_t,) signals, (k, n_t)
        families (hull stations, DOFs, elements), the hull grid ``x`` (x / L) with ``p_in_mean``
        and ``p_in``; attribute access ``orbit.delta``.
    spectra : dict
        Harmonic amplitudes |U_k|, k = 0..2H (harmonics of Omega / n; U_0 the mean), of the
        (n_t,) signals.
    attrs : dict
        Scalars: ``model``, the scales (``Omega0``, ``power_scale``, ``wave_amplitude``,
        ``equipment_mass``, ``hull_length``), the peaks (:data:`PEAK_NAMES`), where it came from
        (``source``, ``index``, ``stable`` when known, ``config``).
    """

    name: str
    omega: float
    period: int
    harmonics: int
    T: np.ndarray = field(repr=False)
    coefficients: np.ndarray = field(repr=False)
    arrays: dict = field(default_factory=dict, repr=False)
    spectra: dict = field(default_factory=dict, repr=False)
    attrs: dict = field(default_factory=dict, repr=False)

    def __getattr__(self, name):
        arrays = self.__dict__.get("arrays", {})
        if name in arrays:
            return arrays[name]
        raise AttributeError(name)

    @property
    def duration(self) -> float:
        """The orbit's period 2 pi n / Omega in the model's time (ship: nondimensional T)."""
        return 2.0 * np.pi * self.period / self.omega

    @property
    def ship(self) -> bool:
        """True for the paper's ship model (SI units through its scales)."""
        return self.attrs.get("model", "ship") == "ship"

    def mean(self, name: str) -> float:
        """Time average of a stored (n_t,) signal over the period (the sample mean; exact, see module docstring).

        Parameters
        ----------
        name : str
            An (n_t,) array, e.g. ``"P_in"``.

        Returns
        -------
        float
        """
        return float(np.mean(self.arrays[name]))

    def peaks(self) -> dict:
        """The peaks over the period (:data:`PEAK_NAMES` that this model has), nondimensional.

        Returns
        -------
        dict of float
        """
        return {k: float(self.attrs[k]) for k in PEAK_NAMES if k in self.attrs}

    def scale(self, kind: str) -> tuple:
        """The factor and unit that turn a nondimensional quantity of ``kind`` into SI.

        Parameters
        ----------
        kind : str
            One of the values of :data:`KINDS`.

        Returns
        -------
        (factor, unit)
            ``(1.0, "")`` for MDOF models (their own units).
        """
        if not self.ship:
            return 1.0, ""
        a = float(self.attrs["wave_amplitude"])
        O0 = float(self.attrs["Omega0"])
        Ps = float(self.attrs["power_scale"])
        factor = {"time": 1.0 / O0, "length": a, "velocity": a * O0, "force": Ps / (a * O0),
                  "power": Ps, "energy": Ps / O0, "power_density": Ps / a,
                  "position": float(self.attrs["hull_length"])}[kind]
        return factor, SI_UNITS[kind]

    def scaled(self, name: str, nondimensional: bool = False) -> tuple:
        """A stored quantity in SI units (or as stored), with its unit.

        Parameters
        ----------
        name : str
            ``"T"``, a key of ``arrays`` or a peak name (``"P_e_peak"`` scales like ``P_e``).
        nondimensional : bool
            Return the stored values (the paper's nondimensional ones, unit ``""``).

        Returns
        -------
        (values, unit)
        """
        base = name[:-len("_peak")] if name.endswith("_peak") else name
        v = self.T if name == "T" else (self.attrs[name] if name in PEAK_NAMES else self.arrays[name])
        if nondimensional:
            return np.asarray(v, dtype=float), ""
        factor, unit = self.scale(KINDS[base])
        return np.asarray(v, dtype=float) * factor, unit

    def summary(self) -> dict:
        """Plain-data description (for ``hbcont info`` and the ``orbit`` command).

        Returns
        -------
        dict
            ``name``, ``omega``, ``period``, ``harmonics``, ``samples``, ``stable`` (or None), the
            peaks and the time averages of the powers (nondimensional).
        """
        out = {"name": self.name, "omega": float(self.omega), "period": int(self.period),
               "harmonics": int(self.harmonics), "samples": int(self.T.size), "stable": self.attrs.get("stable"),
               "source": self.attrs.get("source", "")}
        out.update(self.peaks())
        out.update({f"mean_{k}": self.mean(k) for k in ("P_in", "P_a", "P_e") if k in self.arrays})
        return out


@dataclass(frozen=True)
class OrbitBuilder:
    """How a model's orbits are built: what :func:`hbcont.problem.build_system` gives a System.

    Attributes
    ----------
    build : callable
        ``build(system, x, Omega, *, stations, options, name, attrs) -> Orbit``.
    stations : callable
        ``stations(model, stations) -> array or None``: the validated hull stations (raises
        :class:`~hbcont.errors.InputError`), so that bad input is refused before anything is solved.
    """

    build: Callable
    stations: Callable


def time_grid(Omega: float, period: int, harmonics: int, time_samples: int) -> np.ndarray:
    """Phases theta_j = 2 pi j / n_t of the orbit's base frequency and the times T_j = theta_j n / Omega.

    Parameters
    ----------
    Omega : float
    period : int
        n.
    harmonics : int
        H; n_t = max(time_samples, 4 (H + 1)).
    time_samples : int

    Returns
    -------
    (theta, T) : two (n_t,) arrays
    """
    nt = max(int(time_samples), 4 * (harmonics + 1))
    theta = 2.0 * np.pi * np.arange(nt) / nt
    return theta, theta * period / Omega


def amplitudes(U: np.ndarray, K: int) -> np.ndarray:
    """|U_k|, k = 0..K, of complex harmonics (zero-padded beyond their length).

    Parameters
    ----------
    U : (..., k) complex array
    K : int

    Returns
    -------
    (..., K+1) array
    """
    U = np.asarray(U, dtype=complex)
    out = np.zeros(U.shape[:-1] + (K + 1,))
    m = min(U.shape[-1], K + 1)
    out[..., :m] = np.abs(U[..., :m])
    return out
