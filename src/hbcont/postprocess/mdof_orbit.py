"""An MDOF model's orbit over one period: every DOF, every element, the instantaneous powers.

From a harmonic-balance solution of :class:`~hbcont.hb.mdof_residual.MDOFHarmonicBalance`
(harmonics U_jk of the element coordinates u_j = c_j^T y and F_jk of the summed forces along
them, k = 0..H of Omega / n, w_k = k Omega / n) and the DOF harmonics y_k, in the model's units:

* ``y``, ``y_dot`` (ndof, n_t): every DOF's displacement and velocity;
* ``u``, ``u_dot`` (m, n_t): the element coordinates; ``delta``, ``delta_dot`` = the first one
  (what the branch's ``amplitude`` and ``peak`` describe), ``force`` = F_0(T), the
  harmonic-balance force along it;
* ``element_argument``, ``element_force``, ``element_power`` (n_elements, n_t), in the order of
  ``model.elements``: each element's argument c_e^T y (c_e^T y' for a damper), its law evaluated
  on the orbit, f_e(argument), and the power it absorbs, f_e (c_e^T y');
* ``P_in(T) = Re(f e^{i Omega T}) . y'``, ``P_a(T) = sum_j F_j(T) u_j'(T)`` (absorbed by the
  nonlinear elements), ``P_fluid(T) = y'^T C y'`` (by the linear damping).

The sample means of P_in and P_a are the branch's <P_in> and <P_a> (products of at most 2H
harmonics on more than 4H samples); those of ``element_power`` sum to <P_a> up to the
truncation of the laws' forces (their harmonics above H).
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..options import OrbitOptions
from .orbit import Orbit, OrbitBuilder, amplitudes, time_grid
from .peaks import harmonics, mdof_peaks, samples

#: the signals whose harmonic amplitudes an MDOF orbit keeps
SPECTRA = ("delta", "delta_dot", "force", "P_in", "P_a", "P_fluid")


def element_labels(model) -> list:
    """One label per element: ``"<law> on <dof or direction>"`` (for legends and the HDF5 attributes).

    Parameters
    ----------
    model : MDOFModel

    Returns
    -------
    list of str
    """
    names = list(model.dof_names) or [f"y{i}" for i in range(model.ndof)]
    out = []
    for e in model.elements:
        c = np.asarray(e.direction, dtype=float)
        nz = np.flatnonzero(c)
        where = names[nz[0]] if nz.size == 1 and c[nz[0]] == 1.0 else \
            " ".join(f"{c[i]:+g} {names[i]}" for i in nz)
        dot = "'" if e.on == "velocity" else ""
        out.append(f"{type(e.law).__name__} on {where}{dot}")
    return out


def no_stations(model, stations=None):
    """MDOF models have no hull: None, or an input error for any stations.

    Parameters
    ----------
    model : MDOFModel
    stations : object
        Must be None.

    Returns
    -------
    None

    Raises
    ------
    InputError
        Stations given.
    """
    if stations is not None:
        raise InputError("station", stations, f"the {model.name} model has no hull stations; leave them out")
    return None


def mdof_orbit(system, x, Omega: float, *, stations=None, options: OrbitOptions = OrbitOptions(),
               name: str = "orbit", attrs: dict | None = None) -> Orbit:
    """An MDOF model's orbit x at Omega over one period (module docstring).

    Parameters
    ----------
    system : System
        An MDOF system (:func:`hbcont.build_system`).
    x : array
        The solution (the system's unknowns).
    Omega : float
        Forcing frequency.
    stations : None
        MDOF models have no hull: anything but None is an input error.
    options : OrbitOptions
    name : str
        The orbit's name.
    attrs : dict, optional
        More attributes.

    Returns
    -------
    Orbit
        ``arrays`` as in the module docstring, ``spectra`` of :data:`SPECTRA`, ``attrs`` with
        ``P_a_peak`` and ``force_peak`` (:func:`hbcont.postprocess.peaks.mdof_peaks`).

    Raises
    ------
    InputError
        Stations given for a model without a hull.
    """
    model, n, H = system.model, system.period, system.harmonics
    no_stations(model, stations)
    Omega = float(Omega)
    U, F = (np.asarray(v, dtype=complex) for v in system.to_harmonics(x, Omega))
    Y = np.asarray(system.linear_response(x, Omega), dtype=complex).T            # (ndof, H+1)
    theta, T = time_grid(Omega, n, H, options.time_samples)
    N = theta.size
    w = np.arange(H + 1) * Omega / n
    y, ydot = samples(Y, N), samples(1j * w * Y, N)
    u, udot, f = samples(U, N), samples(1j * w * U, N), samples(F, N)
    load = np.zeros((model.ndof, H + 1), dtype=complex)
    load[:, n] = model.force
    args, forces, powers = [], [], []
    for e in model.elements:
        c = np.asarray(e.direction, dtype=float)
        args.append(c @ (ydot if e.on == "velocity" else y))
        forces.append(e.law.force(args[-1]))
        powers.append(forces[-1] * (c @ ydot))
    arrays = {"y": y, "y_dot": ydot, "u": u, "u_dot": udot, "delta": u[0], "delta_dot": udot[0], "force": f[0],
              "element_argument": np.array(args).reshape(len(args), N),
              "element_force": np.array(forces).reshape(len(forces), N),
              "element_power": np.array(powers).reshape(len(powers), N),
              "P_in": np.sum(samples(load, N) * ydot, axis=0), "P_a": np.sum(f * udot, axis=0),
              "P_fluid": np.einsum("it,ij,jt->t", ydot, model.C, ydot)}
    spectra = {k: amplitudes(harmonics(arrays[k], 2 * H), 2 * H) for k in SPECTRA}
    peaks = mdof_peaks(np.array([Omega]), U[None], F[None], n, options)
    info = {"model": model.name, "Omega0": 1.0, "power_scale": 1.0,
            "dof_names": list(model.dof_names) or [f"y{i}" for i in range(model.ndof)],
            "element_labels": element_labels(model)}
    info.update({k: float(v[0]) for k, v in peaks.items()})
    info.update(attrs or {})
    return Orbit(name=name, omega=Omega, period=n, harmonics=H, T=T,
                 coefficients=np.asarray(system.coefficients(x), dtype=float), arrays=arrays, spectra=spectra,
                 attrs=info)


#: the MDOF models' orbit builder (:attr:`hbcont.system.System.orbiter`)
MDOF_ORBITS = OrbitBuilder(mdof_orbit, no_stations)
