"""Floquet multipliers by shooting: the exact periodic orbit and its monodromy matrix.

A harmonic-balance solution x at frequency Omega is an approximation of a
periodic orbit of the time-domain equations s' = F(s, T)
(:mod:`hbcont.timedomain.equations`; period P = n 2 pi / Omega, n = 1 unless the
residual is a period-n one).  Shooting
refines it to the exact orbit: with the period map Phi_P (the flow over one
period from T = 0), Newton on

    r(s0) = Phi_P(s0) - s0 = 0,     dr/ds0 = M(s0) - I,

started from the harmonic-balance state s0 = :func:`hbcont.timedomain.state_from_hb`,
where M = dPhi_P/ds0 is the monodromy matrix.  The system is forced (not
autonomous), so the period is fixed and no phase condition is needed; M - I
is singular only where a multiplier equals +1 (folds, branch points), and
Newton slows down near them.  The eigenvalues of M at the converged orbit
are the Floquet multipliers (Seydel 2010, ch. 7; Nayfeh & Balachandran 1995,
sec. 3.2): the orbit is asymptotically stable when all |mu| < 1.

**Monodromy.** Where the vector field is C^1 (power-law exponents p, q >= 1,
:attr:`ShipODE.has_jacobian`) M comes from the variational equations
Phi' = J(s(T)) Phi, Phi(0) = I, integrated alongside the state
(n + n^2 equations, one solve_ivp run per Newton iteration).  For q = 2 the
Jacobian is continuous but not differentiable where Delta = 0; no saltation
term arises (the flow is C^1), and the integration is restarted at those
crossings (:func:`hbcont.timedomain.integrate.integrate`) so that every
Runge–Kutta step lies inside one smooth piece.

For p < 1 or q < 1 the law u|u|^(e-1) has an infinite slope at u = 0 and
the variational equations have an (integrable) singular coefficient there,
which no Runge–Kutta step can evaluate; M is then built column by column
from finite differences of the flow,

    M e_j = (Phi_P(s0 + h e_j) - Phi_P(s0 - h e_j)) / (2 h),   h = fd_step * |s0|_inf

(``fd_scheme="central"``; ``"forward"``: one-sided).  The 2n + 1 (or n + 1)
copies are integrated as one system with one step sequence (internal
numerical differentiation, Bock 1981), so the integration error, which
would otherwise enter the quotient as about rtol |Phi| / h, is nearly the
same for all copies and largely cancels; the truncation error is O(h^2)
(central).  The measured accuracy is in ``tests/validation/test_floquet.py``
and ``docs/stability.md``.
``monodromy="finite-difference"`` forces this route for any exponent (a
cross-check of the variational route).

**Error estimate of the harmonic balance.** The exact orbit is sampled at
``samples`` equidistant times of one period; its Fourier coefficients of the
analysed coordinates (Delta for the ship, the element coordinates for an
MDOF model), in the ordering of the harmonic-balance vector, minus the HB
coefficients give ``hb_error`` (max abs) and ``hb_error_relative``
(divided by the largest |HB coefficient|).

The period map and the two monodromy routes live in :mod:`hbcont.stability.flow`.
Invalid input raises :class:`hbcont.errors.InputError`; a numerical failure
(Newton not converged, integration failure, singular M - I) is reported in
``ShootingResult.status`` with a message that says what to change.

References: Seydel, R. (2010) Practical Bifurcation and Stability Analysis,
3rd ed., Springer, ch. 7; Nayfeh, A. H. & Balachandran, B. (1995) Applied
Nonlinear Dynamics, Wiley, sec. 3.2 and 7.1.
"""
from __future__ import annotations

import time

import numpy as np
from scipy.optimize import linear_sum_assignment

from .._typing import HarmonicBalance
from ..checks import check, positive
from ..errors import ConvergenceError, InputError, ShootingStatus
from ..hb.factory import harmonic_balance_for_size
from ..models.mdof import MDOFModel
from ..models.ship import ShipModel
from ..options import ShootingOptions
from ..timedomain.equations import as_ode, fourier_coefficients
from .flow import PeriodMap
from .orbit_result import ShootingResult

#: M - I counts as singular above this condition number (a multiplier at +1 to rounding)
SINGULAR_COND = 1.0 / np.finfo(float).eps
TINY = np.finfo(float).tiny


def _resolve(system_or_model, x):
    """(residual, ode) for a system from :func:`hbcont.build_system`, an HB residual or a model
    (the residual is then built for the H that the size of x implies)."""
    obj = system_or_model
    if isinstance(obj, (ShipModel, MDOFModel)):
        obj = harmonic_balance_for_size(obj, x.size)
    if not isinstance(obj, HarmonicBalance) or not isinstance(obj.model, (ShipModel, MDOFModel)):
        raise InputError("system_or_model", type(system_or_model).__name__,
                         "pass a ShipModel, an MDOFModel, a harmonic-balance residual or a system from "
                         "hbcont.build_system")
    check("x_hb", x.shape, x.size == obj.n_unknowns, f"use a vector of {obj.n_unknowns} unknowns")
    return obj, as_ode(obj.model)


def _use_variational(ode, options: ShootingOptions) -> bool:
    if options.monodromy == "finite-difference":
        return False
    if options.monodromy == "variational":
        if not ode.has_jacobian:
            raise InputError("shooting.monodromy", "variational",
                             "the vector field has no finite Jacobian here (an exponent < 1); use 'auto' or "
                             "'finite-difference'")
        return True
    return bool(ode.has_jacobian)


def _validate(x_hb, Omega, initial_state):
    positive("omega", Omega)
    x = np.array(x_hb, dtype=float).ravel()
    check("x_hb", "non-finite values", bool(np.all(np.isfinite(x))), "use a finite harmonic-balance solution")
    if initial_state is not None:
        s = np.array(initial_state, dtype=float).ravel()
        check("initial_state", "non-finite values", bool(np.all(np.isfinite(s))), "use a finite state vector")
    return x, float(Omega)


def _newton(flow, s, options):
    """Newton on Phi_P(s) - s with step halving: (status, s, M, residuals, message).

    An iterate whose residual exceeds that of the previous accepted one is
    replaced by the previous point plus half the step (at most
    ``options.backtrack`` times in a row; then it is accepted anyway).
    """
    n = s.size
    residuals, last, halvings, M = [], None, 0, None
    for _ in range(options.max_iter):
        phi, M, err = flow.with_monodromy(s)
        if M is None:
            return ShootingStatus.INTEGRATION_FAILED, s, None, residuals, err
        r = phi - s
        res = float(np.max(np.abs(r))) / max(float(np.max(np.abs(s))), options.atol)
        residuals.append(res)
        finite = np.isfinite(res) and bool(np.all(np.isfinite(M)))
        if finite and res <= options.tol:
            return ShootingStatus.CONVERGED, s, M, residuals, ""
        if last is not None and not (finite and res <= last[1]) and halvings < options.backtrack:
            halvings += 1
            s = last[0] + last[2] * 0.5 ** halvings
            continue
        if not finite:
            return ShootingStatus.DIVERGED, s, M, residuals, "non-finite period map"
        if len(residuals) >= options.divergence_after and res > options.divergence_factor * residuals[0]:
            return ShootingStatus.DIVERGED, s, M, residuals, f"residual grew to {res:.2e}"
        A = M - np.eye(n)
        cond = np.linalg.cond(A)
        if not cond <= SINGULAR_COND:
            return ShootingStatus.SINGULAR, s, M, residuals, f"cond(M - I) = {cond:.2e}"
        step = -np.linalg.solve(A, r)
        last, halvings = (s, res, step), 0
        s = s + step
    return ShootingStatus.MAX_ITER, s, M, residuals, ""


def _message(status, Omega, residuals, iterations, method, options, extra):
    res = residuals[-1] if residuals else float("nan")
    head = (f"shooting at Omega = {Omega:.10g}: {status.value} after {iterations} iteration(s), "
            f"residual {res:.2e} (tol {options.tol:.1e}), monodromy by {method}")
    tail = "" if status.success else f"; {status.advice}"
    return head + (f" ({extra})" if extra else "") + tail


def shooting(system_or_model, x_hb, Omega: float, *, options: ShootingOptions = ShootingOptions(),
             initial_state=None) -> ShootingResult:
    """Exact periodic orbit near a harmonic-balance solution, its monodromy and multipliers.

    Parameters
    ----------
    system_or_model
        A system from :func:`hbcont.build_system`, a harmonic-balance residual
        (:class:`~hbcont.hb.ship_residual.ShipHarmonicBalance`,
        :class:`~hbcont.hb.mdof_residual.MDOFHarmonicBalance`, the paper's
        first-harmonic form), or a :class:`ShipModel` / :class:`MDOFModel`
        (the residual is then built for the H that the size of ``x_hb`` implies).
    x_hb : array
        The harmonic-balance solution (the unknowns of that residual).
    Omega : float
        Forcing frequency (nondimensional encounter frequency for the ship).
    options : ShootingOptions
    initial_state : (n,) array, optional
        Newton start instead of the HB state (``hb_state`` still holds the HB state).

    Returns
    -------
    ShootingResult
        Check ``converged``/``status``; never raises on a numerical failure.
        Invalid input raises :class:`hbcont.errors.InputError`.

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.models.mdof import duffing
    >>> from hbcont.hb.mdof_residual import MDOFHarmonicBalance
    >>> from hbcont.solvers.newton import newton
    >>> hb = MDOFHarmonicBalance(duffing(), 5)
    >>> x = newton(lambda z: hb.linearize(z, 0.5)[:2], hb.initial_guess(0.5)).x
    >>> res = shooting(hb, x, 0.5)
    >>> res.converged, res.is_stable(), res.hb_error < 1e-6
    (True, True, True)
    """
    if not isinstance(options, ShootingOptions):
        raise InputError("options", type(options).__name__, "pass a hbcont.options.ShootingOptions")
    t0 = time.perf_counter()
    x, Omega = _validate(x_hb, Omega, initial_state)
    residual, ode = _resolve(system_or_model, x)
    s_hb = np.asarray(ode.state_from_hb(residual, x, Omega), dtype=float)
    s = s_hb.copy()
    if initial_state is not None:
        s = np.array(initial_state, dtype=float).ravel()
        check("initial_state", s.shape, s.shape == (ode.size,), f"use a state vector of length {ode.size}")
    variational = _use_variational(ode, options)
    method = "variational" if variational else "finite-difference"
    flow = PeriodMap(ode, Omega, options, variational, residual.period)
    status, s, M, residuals, extra = _newton(flow, s, options)
    c_hb = np.asarray(residual.coefficients(x), dtype=float).ravel()
    coeffs = np.full(c_hb.shape, np.nan)
    if status.success:
        coeffs = _orbit_coefficients(flow, s, c_hb.size // ode.n_outputs, options)
        if coeffs is None:
            status, extra, coeffs = ShootingStatus.INTEGRATION_FAILED, "sampling the orbit failed", \
                np.full(c_hb.shape, np.nan)
    n = ode.size
    M = np.full((n, n), np.nan) if M is None else M
    mu = _eigenvalues(M)
    err = float(np.max(np.abs(coeffs - c_hb)))
    scale = max(float(np.max(np.abs(c_hb))), TINY)
    s_scale = max(float(np.max(np.abs(s))), TINY)
    return ShootingResult(
        status=status, message=_message(status, Omega, residuals, len(residuals), method, options, extra),
        omega=Omega, period=flow.P, initial_state=s, hb_state=s_hb, coefficients=coeffs,
        hb_coefficients=c_hb, hb_error=err, hb_error_relative=err / scale,
        state_error=float(np.max(np.abs(s - s_hb))) / s_scale, monodromy=M, multipliers=mu,
        monodromy_method=method, iterations=len(residuals), residuals=np.array(residuals), nfev=flow.nfev,
        runtime=time.perf_counter() - t0, options=options)


def _orbit_coefficients(flow, s, nb, options):
    """Fourier coefficients (H = (nb-1)/2) of the analysed coordinates over one period from s."""
    N = options.samples
    H = (nb - 1) // 2
    check("samples", N, 2 * H + 1 <= N, f"use samples >= 2H+1 = {2 * H + 1}")
    S = flow.samples(s, flow.P * np.arange(N) / N)
    if S is None:
        return None
    return fourier_coefficients(flow.ode.output(S), H).ravel()


def _eigenvalues(M):
    if not np.all(np.isfinite(M)):
        return np.full(M.shape[0], np.nan, dtype=complex)
    mu = np.linalg.eigvals(M).astype(complex)
    return mu[np.argsort(-np.abs(mu), kind="stable")]


def floquet_multipliers_shooting(system_or_model, x_hb, Omega: float, *,
                                 options: ShootingOptions = ShootingOptions()) -> np.ndarray:
    """The Floquet multipliers of the exact orbit near ``x_hb``, largest modulus first.

    Parameters
    ----------
    system_or_model, x_hb, Omega, options
        As for :func:`shooting`.

    Returns
    -------
    (n,) complex array

    Raises
    ------
    ConvergenceError
        When shooting does not converge (``partial`` is the :class:`ShootingResult`).
    InputError
        Invalid input (as :func:`shooting`).
    """
    res = shooting(system_or_model, x_hb, Omega, options=options)
    if not res.converged:
        raise ConvergenceError(res.message, partial=res)
    return res.multipliers


def multiplier_distance(mu_a, mu_b) -> float:
    """Largest |mu_a - mu_b| after pairing the two sets optimally (Hungarian assignment).

    Parameters
    ----------
    mu_a, mu_b : array_like
        Two sets of the same number of multipliers, in any order.

    Returns
    -------
    float
        nan when an entry is not finite; 0 for empty sets.

    Raises
    ------
    InputError
        When the sets differ in size.

    Examples
    --------
    >>> from hbcont.stability.exact_orbit import multiplier_distance
    >>> round(multiplier_distance([1.0, 2j], [2j, 1.1]), 12)
    0.1
    """
    a = np.asarray(mu_a, dtype=complex).ravel()
    b = np.asarray(mu_b, dtype=complex).ravel()
    check("multipliers", (a.size, b.size), a.size == b.size, "compare sets of equal size")
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        return float("nan")
    D = np.abs(a[:, None] - b[None, :])
    r, c = linear_sum_assignment(D)
    return float(D[r, c].max()) if a.size else 0.0


__all__ = ["ShootingOptions", "ShootingResult", "ShootingStatus", "shooting", "floquet_multipliers_shooting",
           "multiplier_distance"]
