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

from ..models.ship import ShipModel


def time_average(U: np.ndarray, V: np.ndarray) -> float:
    """``<u v>`` for complex harmonics U_k, V_k, k = 0..H."""
    U = np.asarray(U)
    V = np.asarray(V)
    return float(np.real(U[0] * np.conj(V[0])) + 0.5 * np.real(np.sum(U[1:] * np.conj(V[1:]))))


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


def input_power_density(model: ShipModel, Omega: float, modal: np.ndarray, x_over_L) -> np.ndarray:
    """Time-averaged input power per nondimensional length, <p_in(x)> of eq. (47).

    ``<p_in> = 1/2 Re(f_xi(x) conj(i Omega w_1(x)))`` with the nondimensional
    load of eq. (46a) and the first harmonic of the hull displacement.
    Integrating over x-bar = x / a gives <P_in> (eq. 49).
    """
    f = model.wave_load_density(x_over_L, Omega)
    w1 = model.hull_displacement(x_over_L, modal[1])
    return 0.5 * np.real(f * np.conj(1j * Omega * w1))


def peak_value(delta: np.ndarray, samples_per_harmonic: int = 64) -> float:
    """max_T |Delta(T)| from its harmonics (grid search refined by Newton)."""
    delta = np.asarray(delta, dtype=complex)
    H = delta.size - 1
    if H == 1 and delta[0] == 0:
        return float(abs(delta[1]))
    n = samples_per_harmonic * (H + 1)
    t = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    k = np.arange(H + 1)
    E = np.exp(1j * np.outer(t, k))
    u = (E @ delta).real
    j = int(np.argmax(np.abs(u)))
    s = t[j]
    for _ in range(4):  # Newton on du/dt = 0
        e = np.exp(1j * k * s)
        d1 = np.real(np.sum(1j * k * delta * e))
        d2 = np.real(np.sum(-(k ** 2) * delta * e))
        if d2 == 0:
            break
        s -= d1 / d2
    val = abs(float(np.real(np.sum(delta * np.exp(1j * k * s)))))
    return max(val, float(abs(u[j])))


def time_average_batch(U: np.ndarray, V: np.ndarray) -> np.ndarray:
    """:func:`time_average` for stacks of harmonics, shape (..., H+1) -> (...)."""
    return np.real(U[..., 0] * np.conj(V[..., 0])) + 0.5 * np.real(np.sum(U[..., 1:] * np.conj(V[..., 1:]), axis=-1))


def ship_power_flow_batch(model: ShipModel, Omega: np.ndarray, delta: np.ndarray, force: np.ndarray) -> dict:
    """:func:`ship_power_flow` for many solutions at once (arrays over points).

    ``Omega`` (npts,), ``delta`` and ``force`` (npts, H+1) complex.
    """
    W = np.asarray(Omega, dtype=float)
    delta = np.asarray(delta, dtype=complex)
    force = np.asarray(force, dtype=complex)
    k = np.arange(delta.shape[1])
    w = W[:, None] * k                                                     # (npts, H+1)
    Hn = model.receptance(w)                                               # (npts, H+1, n)
    load = (model.gamma * model.Wc)[None, None, :] * force[:, :, None]
    gQ = model.wave_shape[None, :] * (model.wave_c0 - model.wave_c2 * W ** 2 + 1j * model.wave_c1 * W)[:, None]
    if delta.shape[1] > 1:
        load[:, 1, :] += gQ
    modal = Hn * load
    P_a = time_average_batch(force, 1j * w * delta)
    P_in = 0.5 * np.real(np.sum(gQ / model.gamma * np.conj(1j * W[:, None] * modal[:, 1, :]), axis=1))
    diss = model.two_zeta_Xi / model.gamma
    P_fluid = 0.5 * np.sum(diss * w[:, :, None] ** 2 * np.abs(modal) ** 2, axis=(1, 2))
    scale = np.maximum(np.abs(P_in), np.finfo(float).tiny)
    Z1 = force[:, 1] / W ** 2
    return {"amplitude": np.abs(delta[:, 1]), "E_k": 0.5 * W ** 2 * np.abs(Z1) ** 2, "P_in": P_in, "P_a": P_a,
            "P_fluid": P_fluid, "balance": (P_in - P_a - P_fluid) / scale}


def peak_values(delta: np.ndarray, samples_per_harmonic: int = 64) -> np.ndarray:
    """max_T |u(T)| for many signals given by complex harmonics (npts, H+1)."""
    delta = np.asarray(delta, dtype=complex)
    npts, h1 = delta.shape
    if h1 == 2 and np.all(delta[:, 0] == 0):
        return np.abs(delta[:, 1])
    k = np.arange(h1)
    t = np.linspace(0.0, 2 * np.pi, samples_per_harmonic * h1, endpoint=False)
    u = np.real(np.exp(1j * np.outer(t, k)) @ delta.T)                   # (nt, npts)
    j = np.argmax(np.abs(u), axis=0)
    s = t[j]
    best = np.abs(u[j, np.arange(npts)])
    for _ in range(4):  # Newton on du/dt = 0, all points at once
        e = np.exp(1j * np.outer(s, k))                                  # (npts, H+1)
        d1 = np.real(np.sum(1j * k * delta * e, axis=1))
        d2 = np.real(np.sum(-(k ** 2) * delta * e, axis=1))
        s = s - np.where(d2 != 0, d1 / np.where(d2 != 0, d2, 1.0), 0.0)
    val = np.abs(np.real(np.sum(delta * np.exp(1j * np.outer(s, k)), axis=1)))
    return np.maximum(val, best)
