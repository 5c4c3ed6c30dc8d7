"""The ship's orbit over one period: motions, isolator force and the instantaneous power flow (paper section 6).

From a harmonic-balance solution (harmonics Delta_k of Delta and F_k of the isolator force,
k = 0..H of the base frequency Omega / n, w_k = k Omega / n) and the hull's modal response
q_nk (:meth:`hbcont.models.ShipModel.modal_response`), all nondimensional (eqs. 10–12):

* ``delta`` = Delta(T), ``delta_dot`` = Delta'(T) (eq. 56 at H = 1);
* ``force`` = f_c(T) = Re sum_k F_k e^{i w_k T}: the harmonic-balance force, the one that
  enters the equations (eq. 52a at H = 1); ``force_law`` = the law of eq. (11) evaluated on the
  orbit, 2 eta Delta'|Delta'|^(p-1) + Delta|Delta|^(q-1), which differs from ``force`` by the
  force's truncation (its harmonics above H);
* ``z``, ``z_dot``: the equipment from z'' = -f_c (eq. 10c, as the paper does to avoid the
  difference of Delta and the hull motion): Z_k = F_k / w_k^2 for k >= 1, its mean
  Z_0 = Delta_0 + w_0(x_c) (eq. 52b at H = 1);
* ``hull`` (n_stations, n_t): w(x_s, T) = sum_n W_n(x_s) q_n(T) at the stations x_s / L;
* ``P_in(T) = sum_n Q_n(T) q_n'(T)``, Q_n = gQ_n / gamma_n the wave's modal load: the
  integral of p_in(x, T) along the hull (eq. 48), exactly, by the definition of Q_n (eq. 9c);
* ``P_e = f_c z'`` (eq. 50), ``P_a = f_c Delta'`` (eq. 54), ``e_k = z'^2 / 2`` (eq. 53a);
* the hull grid ``x`` (x / L), ``p_in`` (n_x, n_t) = f_xi(x, T) w'(x, T) (eqs. 45–46) and
  ``p_in_mean`` = <p_in>(x) (eq. 47), per unit of x-bar = x / a: the integral over x-bar,
  (L / a) times the integral over x / L, is <P_in> (eq. 49).

Since Z_k = F_k / w_k^2, <P_e> = sum_k Re(F_k conj(i F_k / w_k)) / 2 = 0 exactly (eq. 52c), and
the sample means of P_in, P_a are the branch's <P_in>, <P_a> (the products have at most 2H
harmonics and the grid has more than 4H samples).
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..models.nonlinear import PowerLaw
from ..options import OrbitOptions
from .orbit import Orbit, OrbitBuilder, amplitudes, time_grid
from .peaks import equipment_velocity, harmonics, samples, ship_peaks
from .power import input_power_density

#: named hull stations (x / L); "equipment" is the model's x_c / L
STATION_NAMES = ("equipment", "midship")
#: the signals whose harmonic amplitudes an orbit keeps
SPECTRA = ("delta", "delta_dot", "z", "z_dot", "force", "P_in", "P_e", "P_a", "e_k")


def hull_stations(model, stations=None) -> np.ndarray:
    """Positions x / L of the hull stations: numbers in [0, 1] or the names of :data:`STATION_NAMES`.

    Parameters
    ----------
    model : ShipModel
    stations : sequence of float or str, optional
        Default: the ends, the equipment and midship (0, x_c / L, 0.5, 1), duplicates dropped.

    Returns
    -------
    (n_s,) array

    Raises
    ------
    InputError
        An unknown name, or a number outside [0, 1] (one line naming it).
    """
    xc = float(model.equipment.position)
    if stations is None:
        return np.unique([0.0, xc, 0.5, 1.0])
    named = {"equipment": xc, "midship": 0.5}
    out = []
    for s in ([stations] if isinstance(stations, (str, int, float)) else list(stations)):
        if isinstance(s, str) and s.strip().lower() in named:
            out.append(named[s.strip().lower()])
            continue
        try:
            v = float(s)
        except (TypeError, ValueError):
            v = None
        if isinstance(s, bool) or v is None or not 0.0 <= v <= 1.0:
            raise InputError("station", s, f"use x / L in [0, 1] or one of {list(STATION_NAMES)}")
        out.append(v)
    if not out:
        raise InputError("stations", "none", "give at least one station, or leave them out for the default")
    return np.array(out, dtype=float)


def _signals(model, Omega, n, delta, force, modal, N):
    """The (n_t,) time histories (nondimensional) and their complex harmonics where linear."""
    H = delta.size - 1
    w = np.arange(H + 1) * Omega / n
    ddelta = 1j * w * delta
    zdot = equipment_velocity(Omega, force, n)
    Z = np.zeros_like(force)
    Z[1:] = force[1:] / w[1:] ** 2
    Z[0] = delta[0] + model.Wc @ modal[0]
    d, dd, f, zd = samples(delta, N), samples(ddelta, N), samples(force, N), samples(zdot, N)
    Q = np.zeros((model.n_modes, H + 1), dtype=complex)
    Q[:, n] = model.wave_force(Omega) / model.gamma                    # the wave acts at harmonic n
    qdot = samples((1j * w[:, None] * modal).T, N)                       # (n_modes, N)
    law = PowerLaw(1.0, model.q).force(d) + PowerLaw(2.0 * model.eta, model.p).force(dd)
    sig = {"delta": d, "delta_dot": dd, "z": samples(Z, N), "z_dot": zd, "force": f, "force_law": law,
           "P_in": np.sum(samples(Q, N) * qdot, axis=0), "P_e": f * zd, "P_a": f * dd, "e_k": 0.5 * zd * zd}
    return sig


def _hull(model, Omega, n, modal, stations, x, N):
    """Hull displacement at the stations, p_in(x, T) and <p_in>(x) on the grid x / L."""
    H = modal.shape[0] - 1
    w = np.arange(H + 1) * Omega / n
    hull = samples(model.hull_displacement(stations, modal).T, N)      # (n_s, N)
    wdot = (1j * w[:, None] * model.hull_displacement(x, modal)).T        # (n_x, H+1)
    load = np.zeros((x.size, H + 1), dtype=complex)
    load[:, n] = model.wave_load_density(x, Omega)                       # eq. (46a) at harmonic n
    p_in = samples(load, N) * samples(wdot, N)                           # eq. (45)
    return {"hull": hull, "stations": stations, "x": x, "p_in": p_in,
            "p_in_mean": input_power_density(model, Omega, modal, x, n)}


def ship_orbit(system, x, Omega: float, *, stations=None, options: OrbitOptions = OrbitOptions(),
               name: str = "orbit", attrs: dict | None = None) -> Orbit:
    """The ship's orbit x at Omega over one period (module docstring).

    Parameters
    ----------
    system : System
        A ship system (:func:`hbcont.build_system`): its residual's ``to_harmonics``,
        ``linear_response``, ``model``, ``harmonics`` and ``period``.
    x : array
        The solution (the system's unknowns).
    Omega : float
        Nondimensional encounter frequency.
    stations : sequence of float or str, optional
        Hull stations (:func:`hull_stations`).
    options : OrbitOptions
        Samples in time and along the hull, the peak search.
    name : str
        The orbit's name.
    attrs : dict, optional
        More attributes (where the orbit came from).

    Returns
    -------
    Orbit
        ``arrays`` as in the module docstring, ``spectra`` of :data:`SPECTRA` (k = 0..2H),
        ``attrs`` with the scales and the peaks (:func:`hbcont.postprocess.peaks.ship_peaks`).
    """
    model, n, H = system.model, system.period, system.harmonics
    Omega = float(Omega)
    st = hull_stations(model, stations)
    delta, force = (np.asarray(v, dtype=complex) for v in system.to_harmonics(x, Omega))
    modal = np.asarray(system.linear_response(x, Omega), dtype=complex)
    theta, T = time_grid(Omega, n, H, options.time_samples)
    arrays = _signals(model, Omega, n, delta, force, modal, theta.size)
    arrays.update(_hull(model, Omega, n, modal, st, np.linspace(0.0, 1.0, options.hull_points), theta.size))
    spectra = {k: amplitudes(harmonics(arrays[k], 2 * H), 2 * H) for k in SPECTRA}
    peaks = ship_peaks(np.array([Omega]), delta[None, :], force[None, :], n, options)
    info = {"model": "ship", "Omega0": model.Omega0, "power_scale": model.power_scale,
            "wave_amplitude": float(model.wave.amplitude), "equipment_mass": float(model.equipment.mass),
            "hull_length": float(model.ship.length), "equipment_position": float(model.equipment.position),
            "p": model.p, "q": model.q, "eta": float(model.eta)}
    info.update({k: float(v[0]) for k, v in peaks.items()})
    info.update(attrs or {})
    return Orbit(name=name, omega=Omega, period=n, harmonics=H, T=T,
                 coefficients=np.asarray(system.coefficients(x), dtype=float), arrays=arrays, spectra=spectra,
                 attrs=info)


#: the ship's orbit builder (:attr:`hbcont.system.System.orbiter`)
SHIP_ORBITS = OrbitBuilder(ship_orbit, hull_stations)
