"""Monodromy matrix of the variational equations by a fourth-order one-step method (RK4 or Gauss–Legendre).

Hill's method needs a copy of every Floquet exponent in its truncated
spectrum near the fundamental strip |Im lambda| <= Omega/2.  When a natural
frequency of the linearised system is far above H_s Omega (the ship's hull
modes and equipment at low encounter frequency, where the superharmonic
resonances live) that fails.  Integrating ``s' = A(t) s`` over one period
instead is exact up to the time step, for any Omega.

Method: a fourth-order one-step method on N equal steps.  For a linear system
each step is a matrix: for the classical Runge–Kutta method, with A at the
step's start, middle and end,

    M1 = A1, M2 = A2 (I + h/2 M1), M3 = A2 (I + h/2 M2), M4 = A3 (I + h M3),
    P_k = I + h/6 (M1 + 2 M2 + 2 M3 + M4);

(the two-stage Gauss–Legendre collocation is an A-stable alternative: one
batched 2n x 2n solve).  All N step matrices are built at once and the
monodromy ``Phi = P_{N-1} ... P_0`` comes from log2(N) batched products.  N
is chosen from the fastest natural frequency w_max of the mean system and the
fastest harmonic of the coefficients, so that h w <= ``phase_step`` (default 0.25 rad;
local error O((h w)^5)).
"""
from __future__ import annotations

import numpy as np

from ..hb.variational import PeriodicLinearSystem

_C = np.array([0.5 - np.sqrt(3.0) / 6.0, 0.5 + np.sqrt(3.0) / 6.0])
_A = np.array([[0.25, 0.25 - np.sqrt(3.0) / 6.0], [0.25 + np.sqrt(3.0) / 6.0, 0.25]])
_B = np.array([0.5, 0.5])
#: the classical Runge–Kutta weights are (1, 2, 2, 1) / RK4_DENOMINATOR
RK4_DENOMINATOR = 6.0


def mean_matrix(psys: PeriodicLinearSystem) -> np.ndarray:
    """A0 + sum_j B_j h_j0 R_j^T: the time average of A(t).

    Parameters
    ----------
    psys : PeriodicLinearSystem
        The variational system ``s' = A(t) s`` (:mod:`hbcont.hb.variational`).

    Returns
    -------
    (n, n) array
    """
    return psys.A0 + np.einsum("j,ja,jb->ab", np.real(psys.h[:, 0]), psys.B, psys.R)


def fastest_frequency(psys: PeriodicLinearSystem) -> float:
    """Largest |Im| of the eigenvalues of the mean system (rad per time unit).

    Parameters
    ----------
    psys : PeriodicLinearSystem
        The variational system ``s' = A(t) s`` (:mod:`hbcont.hb.variational`).

    Returns
    -------
    float
    """
    return float(np.max(np.abs(np.linalg.eigvals(mean_matrix(psys)).imag), initial=0.0))


def _steps(psys, phase_step, min_steps, span=None):
    """Steps with h w <= phase_step for w the fastest natural frequency of the mean system and
    the fastest harmonic m_max Omega of the periodic coefficients (both must be resolved)."""
    w = max(fastest_frequency(psys), psys.Omega * max(psys.h.shape[1] - 1, 1))
    span = psys.period if span is None else span
    return max(min_steps, int(np.ceil(span * w / phase_step)))


def _ordered_product(P):
    """P_{N-1} ... P_1 P_0 of a stack, by pairwise batched products."""
    while P.shape[0] > 1:
        if P.shape[0] % 2:
            P = np.concatenate([P[:-2], (P[-1] @ P[-2])[None]])
        P = P[1::2] @ P[0::2]
    return P[0]


def monodromy(psys: PeriodicLinearSystem, steps: int | None = None, phase_step: float = 0.25,
              min_steps: int = 64, method: str = "rk4", span: float | None = None) -> np.ndarray:
    """The monodromy matrix Phi(T) of ``s' = A(t) s``, T = 2 pi / Omega.

    Or the transition matrix over ``span`` from t = 0 (e.g. T/2).

    ``method="rk4"`` (default): the classical Runge–Kutta step matrix, built for
    all steps at once by batched products (A at the step ends and midpoints);
    ``"gauss"``: two-stage Gauss–Legendre collocation (A-stable, one batched
    solve).  Both are fourth order; the step satisfies h w_max <= phase_step.

    Parameters
    ----------
    psys : PeriodicLinearSystem
        The variational system ``s' = A(t) s`` (:mod:`hbcont.hb.variational`).
    steps : int, optional
        Number of equal steps (default: from ``phase_step`` and ``min_steps``).
    phase_step : float
        Largest h w, w the fastest frequency of the mean system and of the
        coefficients (default 0.25 rad, ``StabilityOptions.monodromy_phase_step``).
    min_steps : int
        At least this many steps (default 64).
    method : {"rk4", "gauss"}
    span : float, optional
        Integrate over [0, span] instead of one period (e.g. T/2).

    Returns
    -------
    (n, n) array

    Raises
    ------
    ValueError
        For an unknown ``method``.
    """
    n = psys.n
    span = psys.period if span is None else float(span)
    steps = steps or _steps(psys, phase_step, min_steps, span)
    h = span / steps
    I = np.eye(n)
    if method == "rk4":
        A = psys.matrix(0.5 * h * np.arange(2 * steps + 1))           # ends and midpoints
        A1, A2, A4 = A[0:-1:2], A[1::2], A[2::2]
        M1 = A1
        M2 = A2 + 0.5 * h * (A2 @ M1)
        M3 = A2 + 0.5 * h * (A2 @ M2)
        M4 = A4 + h * (A4 @ M3)
        P = I + (h / RK4_DENOMINATOR) * (M1 + 2.0 * M2 + 2.0 * M3 + M4)
        return _ordered_product(P)
    if method != "gauss":
        raise ValueError(f"method: {method!r} is not allowed; use 'rk4' or 'gauss'")
    t0 = h * np.arange(steps)
    ts = (t0[:, None] + h * _C[None, :]).ravel()
    A = psys.matrix(ts).reshape(steps, 2, n, n)
    K = np.empty((steps, 2 * n, 2 * n))
    K[:, :n, :n] = I - h * _A[0, 0] * A[:, 0]
    K[:, :n, n:] = -h * _A[0, 1] * A[:, 0]
    K[:, n:, :n] = -h * _A[1, 0] * A[:, 1]
    K[:, n:, n:] = I - h * _A[1, 1] * A[:, 1]
    stages = np.linalg.solve(K, np.concatenate([A[:, 0], A[:, 1]], axis=1))
    return _ordered_product(I + h * (_B[0] * stages[:, :n] + _B[1] * stages[:, n:]))


def monodromy_multipliers(psys: PeriodicLinearSystem, half_period: bool | None = None, **kwargs) -> np.ndarray:
    """Eigenvalues of the monodromy matrix, largest modulus first.

    When every coefficient h_j(theta) has even harmonics only (a half-wave symmetric
    orbit under odd force laws: :func:`hbcont.stability.hill.is_half_wave_symmetric`),
    A(t) has period T/2, so Phi(T) = Phi(T/2)^2 and the multipliers are the squares
    of the eigenvalues of Phi(T/2): half the integration.  A multiplier -1 of the
    half map (symmetry breaking) becomes +1 of the full one, and +-i becomes -1
    (period doubling), as they should.

    Parameters
    ----------
    psys : PeriodicLinearSystem
        The variational system ``s' = A(t) s`` (:mod:`hbcont.hb.variational`).
    half_period : bool, optional
        Use the half-period map (default: detected).
    **kwargs
        ``steps``, ``phase_step``, ``min_steps``, ``method`` of :func:`monodromy`.

    Returns
    -------
    (n,) complex array
    """
    if half_period is None:
        from .hill import is_half_wave_symmetric
        half_period = is_half_wave_symmetric(psys)
    if half_period:
        mu = np.linalg.eigvals(monodromy(psys, span=0.5 * psys.period, **kwargs)) ** 2
    else:
        mu = np.linalg.eigvals(monodromy(psys, **kwargs))
    return mu[np.argsort(-np.abs(mu), kind="stable")]
