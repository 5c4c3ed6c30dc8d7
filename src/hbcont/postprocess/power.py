"""Power flow of the ship model (paper section 6) and the power balance.

All quantities are nondimensional (power unit M a^2 Omega0^3, see
:attr:`hbcont.models.ShipModel.power_scale`).  With complex harmonics
``u(T) = Re sum_k U_k exp(i k Omega T)`` the time average of a product is
``<u v> = Re(U_0 V_0) + 1/2 sum_{k>=1} Re(U_k conj(V_k))``.

Time-averaged powers (derivation in ``docs/theory.md``):

* input power (eq. 49), the wave load times the hull velocity integrated
  over the hull, equal by mode orthogonality to the modal sum
  ``<P_in> = 1/2 Re sum_n conj(i Omega q_n1) gQ_n / gamma_n``;
* isolator absorption (eqs. 54–55) ``<P_a> = <f_c Delta'>`` (the spring part
  averages to zero); for one harmonic it is eq. (57);
* fluid damping in the hull ``<P_fluid> = sum_k sum_n (2 xi_n Xi_n / gamma_n) (k Omega)^2 |q_nk|^2 / 2``.

Energy conservation over one period gives ``<P_in> = <P_a> + <P_fluid>``; the
harmonic balance satisfies it exactly (it is a Galerkin method), so its
residual ``balance`` measures solver error only.
"""
from __future__ import annotations

import numpy as np

from ..hb.signals import peak_values, time_average, time_average_batch
from ..models.ship import ShipModel
from .peaks import mdof_peaks, ship_peaks


def ship_power_flow(model: ShipModel, Omega: float, delta: np.ndarray, force: np.ndarray) -> dict:
    """Power-flow quantities at one solution.

    Parameters
    ----------
    model : ShipModel
    Omega : float
        Nondimensional encounter frequency.
    delta, force : (H+1,) complex arrays
        Harmonics of the relative displacement Delta and isolator force f_c.

    Returns
    -------
    dict with ``amplitude`` (|Delta_1|), ``E_k`` (eq. 53b with Z_1 = F_1/Omega^2),
    ``P_in``, ``P_a``, ``P_fluid`` and ``balance`` = (P_in - P_a - P_fluid)/|P_in|.
    """
    delta = np.asarray(delta, dtype=complex)
    force = np.asarray(force, dtype=complex)
    k = np.arange(delta.size)
    modal = model.modal_response(Omega, force)
    P_a = time_average(force, 1j * k * Omega * delta)
    gQ = model.wave_force(Omega)
    P_in = 0.5 * float(np.real(np.sum(gQ / model.gamma * np.conj(1j * Omega * modal[1]))))
    diss = model.two_zeta_Xi / model.gamma
    P_fluid = 0.5 * float(np.sum(diss * (k[:, None] * Omega) ** 2 * np.abs(modal) ** 2))
    Z1 = force[1] / Omega ** 2
    scale = max(abs(P_in), np.finfo(float).tiny)
    return {
        "amplitude": float(abs(delta[1])),
        "E_k": float(0.5 * Omega ** 2 * abs(Z1) ** 2),
        "P_in": P_in,
        "P_a": P_a,
        "P_fluid": P_fluid,
        "balance": (P_in - P_a - P_fluid) / scale,
    }


def input_power_density(model: ShipModel, Omega: float, modal: np.ndarray, x_over_L, period: int = 1) -> np.ndarray:
    """Time-averaged input power per nondimensional length, <p_in(x)> of eq. (47).

    ``<p_in> = 1/2 Re(f_xi(x) conj(i Omega w_n(x)))`` with the nondimensional
    load of eq. (46a) and the harmonic n (at the wave's frequency Omega) of the hull
    displacement.  Integrating over x-bar = x / a gives <P_in> (eq. 49).

    Parameters
    ----------
    model : ShipModel
    Omega : float
        Nondimensional encounter frequency.
    modal : (H+1, n_modes) complex array
        Modal harmonics q_nk (only k = n is used), e.g. from
        :meth:`~hbcont.models.ship.ShipModel.modal_response`.
    x_over_L : float or array_like
        Positions x / L along the hull.
    period : int
        n of period-n orbits (default 1): the wave acts at harmonic n of Omega / n.

    Returns
    -------
    array, the shape of ``x_over_L``
        In units of M a Omega0^3 (power per unit of x / a).
    """
    f = model.wave_load_density(x_over_L, Omega)
    w1 = model.hull_displacement(x_over_L, modal[period])
    return 0.5 * np.real(f * np.conj(1j * Omega * w1))


def ship_power_flow_batch(model: ShipModel, Omega: np.ndarray, delta: np.ndarray, force: np.ndarray,
                          period: int = 1) -> dict:
    """:func:`ship_power_flow` for many solutions at once (arrays over points).

    ``Omega`` (npts,), ``delta`` and ``force`` (npts, H+1) complex: harmonics k of
    Omega / period (the wave acts at k = period; time averages over the orbit's period).
    ``amplitude`` and ``E_k`` are those of the component at the forcing frequency Omega.

    Parameters
    ----------
    model : ShipModel
    Omega : (npts,) array
        Nondimensional encounter frequencies.
    delta, force : (npts, H+1) complex arrays
        Harmonics of Delta and of the isolator force f_c per point.
    period : int
        n of period-n orbits (default 1).

    Returns
    -------
    dict of (npts,) arrays
        ``amplitude``, ``E_k``, ``P_in``, ``P_a``, ``P_fluid``, ``balance`` as in
        :func:`ship_power_flow` (powers in units of M a^2 Omega0^3); for n > 1 also
        ``subharmonic_amplitude`` (|Delta_1|, the component at Omega / n).
    """
    n = period
    W = np.asarray(Omega, dtype=float)
    delta = np.asarray(delta, dtype=complex)
    force = np.asarray(force, dtype=complex)
    k = np.arange(delta.shape[1])
    w = W[:, None] * k / n                                                 # (npts, H+1)
    Hn = model.receptance(w)                                               # (npts, H+1, n)
    load = (model.gamma * model.Wc)[None, None, :] * force[:, :, None]
    gQ = model.wave_shape[None, :] * (model.wave_c0 - model.wave_c2 * W ** 2 + 1j * model.wave_c1 * W)[:, None]
    if delta.shape[1] > n:
        load[:, n, :] += gQ
    modal = Hn * load
    P_a = time_average_batch(force, 1j * w * delta)
    P_in = 0.5 * np.real(np.sum(gQ / model.gamma * np.conj(1j * W[:, None] * modal[:, n, :]), axis=1))
    diss = model.two_zeta_Xi / model.gamma
    P_fluid = 0.5 * np.sum(diss * w[:, :, None] ** 2 * np.abs(modal) ** 2, axis=(1, 2))
    scale = np.maximum(np.abs(P_in), np.finfo(float).tiny)
    Z1 = force[:, n] / W ** 2
    out = {"amplitude": np.abs(delta[:, n]), "E_k": 0.5 * W ** 2 * np.abs(Z1) ** 2, "P_in": P_in, "P_a": P_a,
           "P_fluid": P_fluid, "balance": (P_in - P_a - P_fluid) / scale}
    if n > 1:
        out["subharmonic_amplitude"] = np.abs(delta[:, 1])
    return out


def ship_observables(residual, lams, X) -> dict:
    """Power flow, amplitude and peak of the ship for many points (the force per point, the rest vectorised).

    Parameters
    ----------
    residual : ShipHarmonicBalance or PaperFirstHarmonic (anything with ``to_harmonics`` and ``model``)
    lams : (n,) array
        Nondimensional encounter frequencies Omega.
    X : (n, 2H+1) array
        Solutions (coefficients of Delta).

    Returns
    -------
    dict of (n,) arrays: the keys of :func:`ship_power_flow_batch`, ``peak`` (max |Delta|) and the
    peaks over the period of the instantaneous powers and force, ``P_e_peak``, ``P_a_peak``,
    ``e_k_peak``, ``force_peak`` (:func:`hbcont.postprocess.peaks.ship_peaks`).
    """
    lams = np.asarray(lams, dtype=float)
    X = np.asarray(X, dtype=float).reshape(lams.size, residual.n_unknowns)
    pairs = [residual.to_harmonics(x, w) for x, w in zip(X, lams)]
    delta = np.array([d for d, _ in pairs]).reshape(lams.size, -1)
    force = np.array([f for _, f in pairs]).reshape(lams.size, -1)
    out = ship_power_flow_batch(residual.model, lams, delta, force, residual.period)
    out["peak"] = peak_values(delta)
    out.update(ship_peaks(lams, delta, force, residual.period))
    return out


def mdof_observables(residual, lams, X) -> dict:
    """Amplitude and peak of the first element coordinate and the power flow, for many points.

    Parameters
    ----------
    residual : MDOFHarmonicBalance
    lams : (n,) array
        Forcing frequencies Omega.
    X : (n, m (2H+1)) array
        Solutions (the residual's unknowns).

    Returns
    -------
    dict of (n,) arrays: ``amplitude`` (|U_1|), ``peak`` (max |u|), ``P_in`` = <f . y'>,
    ``P_a`` (absorbed by the nonlinear elements), ``P_fluid`` (by C) and the relative
    ``balance`` (P_in - P_a - P_fluid) / |P_in|, in the model's units, and the peaks over the
    period ``P_a_peak`` (of the elements' total power) and ``force_peak`` (of the first element
    coordinate's force), :func:`hbcont.postprocess.peaks.mdof_peaks`;
    with several element coordinates or ``analysis.outputs``, ``amplitude_u<j>`` per element
    coordinate and ``amplitude_<name>``, ``peak_<name>`` per output DOF (then ``amplitude`` and
    ``peak`` are the first output's).
    """
    lams = np.asarray(lams, dtype=float)
    X = np.asarray(X, dtype=float).reshape(lams.size, residual.n_unknowns)
    nb, m, md = residual.nb, residual.m, residual.model
    F = np.array([residual.force(x, w, jacobian=False)[0] for x, w in zip(X, lams)]).reshape(lams.size, m, nb)
    Xc = X.reshape(lams.size, m, nb)
    U = np.concatenate([Xc[..., :1].astype(complex), Xc[..., 1::2] - 1j * Xc[..., 2::2]], axis=-1)
    Fc = np.concatenate([F[..., :1].astype(complex), F[..., 1::2] - 1j * F[..., 2::2]], axis=-1)
    n = residual.period
    k = np.arange(residual.harmonics + 1)
    w = lams[:, None] * k / n                                              # (npts, H+1)
    Hk = residual.receptance(w.ravel()).reshape(lams.size, k.size, md.ndof, md.ndof)
    load = -np.einsum("jn,pjk->pkn", residual.Cd, Fc)                          # (npts, H+1, n)
    if residual.harmonics >= n:
        load[:, n, :] += md.force
    y = np.einsum("pkij,pkj->pki", Hk, load)
    v = 1j * w[:, :, None] * y
    P_in = 0.5 * np.real(np.sum(md.force * np.conj(v[:, n, :]), axis=1)) if residual.harmonics else np.zeros(lams.size)
    P_a = np.sum(time_average_batch(Fc, 1j * w[:, None, :] * U), axis=1)
    P_lin = 0.5 * np.real(np.einsum("pki,ij,pkj->p", np.conj(v), md.C, v))
    scale = np.maximum(np.abs(P_in), np.finfo(float).tiny)
    out = {"amplitude": np.abs(U[:, 0, n]) if residual.harmonics else np.abs(U[:, 0, 0]),
           "peak": peak_values(U[:, 0, :]), "P_in": P_in, "P_a": P_a, "P_fluid": P_lin,
           "balance": (P_in - P_a - P_lin) / scale}
    if n > 1:
        out["subharmonic_amplitude"] = np.abs(U[:, 0, 1])
    out.update(mdof_peaks(lams, U, Fc, n))
    out.update(_dof_outputs(md, U, y, min(n, residual.harmonics)))
    return out


def _dof_outputs(model, U, y, n) -> dict:
    """``amplitude_<name>``, ``peak_<name>`` of the chosen DOFs (``analysis.outputs``) and of every element
    coordinate ``u<j>``; with outputs, ``amplitude`` and ``peak`` are those of the first output."""
    out = {}
    if not len(model.output_names) and U.shape[1] == 1:
        return out
    for j in range(U.shape[1]):
        out[f"amplitude_u{j}"] = np.abs(U[:, j, n])
    Y = np.einsum("oi,pki->pok", model.outputs, y)                         # (npts, outputs, H+1)
    for o, name in enumerate(model.output_names):
        out[f"amplitude_{name}"] = np.abs(Y[:, o, n])
        out[f"peak_{name}"] = peak_values(Y[:, o, :])
    if len(model.output_names):
        out["amplitude"], out["peak"] = out[f"amplitude_{model.output_names[0]}"], out[f"peak_{model.output_names[0]}"]
    return out


def mdof_power_flow(residual, x, Omega) -> dict:
    """Power flow of an MDOF solution at one point.

    Parameters
    ----------
    residual : MDOFHarmonicBalance
    x : (m (2H+1),) array
        The solution (the residual's unknowns).
    Omega : float
        Forcing frequency.

    Returns
    -------
    dict of float
        ``P_in = <f . y'>``, ``P_a`` (absorbed by the nonlinear elements),
        ``P_fluid`` (by C) and ``balance = (P_in - P_a - P_fluid) / |P_in|``, in
        the model's units.
    """
    md = residual.model
    n = residual.period
    y = residual.linear_response(x, Omega)
    k = np.arange(y.shape[0])
    v = 1j * (k * Omega / n)[:, None] * y
    P_in = 0.5 * float(np.real(np.sum(md.force * np.conj(v[n])))) if y.shape[0] > n else 0.0
    U, Fc = residual.to_harmonics(x, Omega)
    P_a = sum(time_average(Fc[j], 1j * k * Omega / n * U[j]) for j in range(residual.m))
    P_lin = 0.5 * float(np.real(np.einsum("ki,ij,kj->", np.conj(v), md.C, v)))
    scale = max(abs(P_in), np.finfo(float).tiny)
    return {"P_in": P_in, "P_a": P_a, "P_fluid": P_lin, "balance": (P_in - P_a - P_lin) / scale}
