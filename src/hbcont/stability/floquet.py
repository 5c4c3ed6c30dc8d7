"""Floquet multipliers by shooting: the exact periodic orbit and its monodromy matrix.

A harmonic-balance solution x at frequency Omega is an approximation of a
periodic orbit of the time-domain equations s' = F(s, T)
(:mod:`hbcont.timedomain.equations`; period P = 2 pi / Omega).  Shooting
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
crossings (:func:`hbcont.timedomain.steady_state.integrate`) so that every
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

Invalid input raises :class:`hbcont.errors.InputError`; a numerical failure
(Newton not converged, integration failure, singular M - I) is reported in
``ShootingResult.status`` with a message that says what to change.

References: Seydel, R. (2010) Practical Bifurcation and Stability Analysis,
3rd ed., Springer, ch. 7; Nayfeh, A. H. & Balachandran, B. (1995) Applied
Nonlinear Dynamics, Wiley, sec. 3.2 and 7.1.
"""
from __future__ import annotations

import enum
import time
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import linear_sum_assignment

from ..errors import ConvergenceError, InputError
from ..hb.mdof_residual import MDOFHarmonicBalance
from ..hb.ship_residual import ShipHarmonicBalance
from ..models.mdof import MDOFModel
from ..models.ship import ShipModel
from ..options import StabilityOptions, _Options
from ..timedomain.equations import as_ode, fourier_coefficients
from ..timedomain.steady_state import IMPLICIT, METHODS, frequency_field, ivp_settings

MONODROMY = ("auto", "variational", "finite-difference")
FD_SCHEMES = ("central", "forward")
#: Newton gives up (status ``diverged``) when the residual exceeds its start value by this factor
DIVERGENCE_FACTOR = 1e3
#: M - I counts as singular above this condition number (a multiplier at +1 to rounding)
SINGULAR_COND = 1.0 / np.finfo(float).eps
#: bound on the integrator restarts at zero crossings within one period
MAX_SEGMENTS = 1000


def _check(name, value, ok, allowed):
    if not ok:
        raise InputError(name, value, allowed)


def _is_real(value) -> bool:
    return isinstance(value, (int, float, np.floating, np.integer)) and not isinstance(value, bool) \
        and bool(np.isfinite(value))


def _positive(name, value):
    _check(name, value, _is_real(value) and value > 0, "use a finite number > 0")


def _count(name, value, minimum):
    _check(name, value, isinstance(value, (int, np.integer)) and not isinstance(value, bool) and value >= minimum,
           f"use an integer >= {minimum}")


@dataclass(frozen=True)
class ShootingOptions(_Options):
    """Settings of :func:`shooting`.

    Attributes
    ----------
    method : str
        solve_ivp method (default ``"DOP853"``, 8th order: the period map needs
        about 10 correct digits).  Implicit methods get the block-diagonal
        Jacobian diag(J, J x I) of the augmented system (exact for the state
        part, the second-derivative coupling omitted).
    rtol, atol : float
        Integrator tolerances (defaults 1e-11, 1e-13), for the state and the
        variational part alike.
    max_step : float
        Largest integrator step in T (default inf).
    tol : float
        Newton is converged when ``|Phi_P(s0) - s0|_inf <= tol * |s0|_inf``
        (default 1e-9; the residual floor is about rtol times the growth of
        errors over one period).
    max_iter : int
        Newton iterations, i.e. period maps with monodromy, before status
        ``max-iterations`` (default 12; 2–4 are usual from an H >= 3 start).
    backtrack : int
        Step halvings in a row when an iterate increases the residual
        (default 4; 0 gives plain Newton).  Each halving costs an iteration.
    monodromy : {"auto", "variational", "finite-difference"}
        "auto" (default): variational equations where the vector field has a
        continuous Jacobian (p, q >= 1), finite differences otherwise.
    fd_step : float
        Finite-difference step relative to ``|s0|_inf`` (default 1e-5).  The
        integration error of the copies grows like 1/h below about 1e-6 and
        the truncation error like h^2 above 1e-4 (measured for p = 0.5 and
        q = 0.5, ``docs/stability.md``).
    fd_scheme : {"central", "forward"}
        Central (default, error O(h^2), 2n + 1 runs) or forward (O(h), n + 1 runs).
    samples : int
        Equidistant samples of the exact orbit for its Fourier coefficients
        (default 512).
    split_at_kinks : bool
        Restart the integrator at the zero crossings of the non-smooth
        arguments (default True; see :func:`hbcont.timedomain.steady_state.integrate`).
    """

    method: str = "DOP853"
    rtol: float = 1e-12
    atol: float = 1e-14
    max_step: float = float("inf")
    tol: float = 1e-9
    max_iter: int = 12
    backtrack: int = 4
    monodromy: str = "auto"
    fd_step: float = 1e-5
    fd_scheme: str = "central"
    samples: int = 512
    split_at_kinks: bool = True

    def __post_init__(self):
        _check("shooting.method", self.method, self.method in METHODS, f"use one of {list(METHODS)}")
        for name in ("rtol", "atol", "tol", "fd_step"):
            _positive(f"shooting.{name}", getattr(self, name))
        _check("shooting.max_step", self.max_step,
               isinstance(self.max_step, (int, float)) and not isinstance(self.max_step, bool) and self.max_step > 0,
               "use a number > 0 (inf for no limit)")
        _count("shooting.max_iter", self.max_iter, 1)
        _count("shooting.backtrack", self.backtrack, 0)
        _count("shooting.samples", self.samples, 3)
        _check("shooting.monodromy", self.monodromy, self.monodromy in MONODROMY, f"use one of {list(MONODROMY)}")
        _check("shooting.fd_scheme", self.fd_scheme, self.fd_scheme in FD_SCHEMES, f"use one of {list(FD_SCHEMES)}")
        _check("shooting.split_at_kinks", self.split_at_kinks, isinstance(self.split_at_kinks, bool),
               "use True or False")
        _check("shooting.fd_step", self.fd_step, self.fd_step < 1.0, "use a relative step < 1")


class ShootingStatus(enum.Enum):
    """Outcome of :func:`shooting`."""

    CONVERGED = "converged"
    MAX_ITER = "max-iterations"
    SINGULAR = "singular"
    DIVERGED = "diverged"
    INTEGRATION_FAILED = "integration-failed"

    @property
    def success(self) -> bool:
        return self is ShootingStatus.CONVERGED

    @property
    def advice(self) -> str:
        return _ADVICE[self]


_ADVICE = {
    ShootingStatus.CONVERGED: "the period map returns to the initial state",
    ShootingStatus.MAX_ITER: (
        "increase max_iter, start from a harmonic-balance solution with more harmonics, or loosen tol "
        "(a residual that stalls above tol means integration noise: tighten rtol/atol); near a fold "
        "M - I is nearly singular and Newton slows down"
    ),
    ShootingStatus.SINGULAR: (
        "M - I is singular: a multiplier equals +1 (the point is a fold or branch point); move away "
        "from it along the branch"
    ),
    ShootingStatus.DIVERGED: (
        "the Newton iterates left the basin (non-finite or growing residual); start from a better "
        "harmonic-balance solution (more harmonics) or from a point farther from a fold"
    ),
    ShootingStatus.INTEGRATION_FAILED: "tighten rtol/atol, set max_step, or use method='Radau'",
}


@dataclass
class ShootingResult:
    """An exact periodic orbit, its monodromy matrix and its distance to the HB solution.

    Attributes
    ----------
    status : ShootingStatus
    message : str
    omega, period : float
        Forcing frequency Omega and P = 2 pi / Omega.
    initial_state : (n,) array
        State of the exact orbit at T = 0 (the last Newton iterate).
    hb_state : (n,) array
        The harmonic-balance start state (:func:`~hbcont.timedomain.state_from_hb`).
    coefficients : (m (2H+1),) array
        Real Fourier coefficients of the exact orbit's analysed coordinates
        (Delta for the ship), ordered like the harmonic-balance vector.
    hb_coefficients : (m (2H+1),) array
        The harmonic-balance coefficients in the same ordering.
    hb_error, hb_error_relative : float
        ``max |coefficients - hb_coefficients|`` and that divided by
        ``max |hb_coefficients|``.
    state_error : float
        ``|initial_state - hb_state|_inf / |initial_state|_inf``.
    monodromy : (n, n) array
        M at ``initial_state`` (state ordering of the ODE class).
    multipliers : (n,) complex array
        Eigenvalues of M, largest modulus first.
    monodromy_method : str
        ``"variational"`` or ``"finite-difference"``.
    iterations : int
        Period maps with monodromy evaluated (Newton iterations).
    residuals : (iterations,) array
        ``|Phi_P(s0) - s0|_inf / |s0|_inf`` at each iterate.
    nfev : int
        Vector-field evaluations, per trajectory (the augmented variational
        system counts once per call; k finite-difference copies count k).
    runtime : float
        Wall-clock seconds.
    options : ShootingOptions
    """

    status: ShootingStatus
    message: str
    omega: float
    period: float
    initial_state: np.ndarray
    hb_state: np.ndarray
    coefficients: np.ndarray = field(repr=False)
    hb_coefficients: np.ndarray = field(repr=False)
    hb_error: float
    hb_error_relative: float
    state_error: float
    monodromy: np.ndarray = field(repr=False)
    multipliers: np.ndarray
    monodromy_method: str
    iterations: int
    residuals: np.ndarray = field(repr=False)
    nfev: int
    runtime: float
    options: ShootingOptions = field(repr=False)

    @property
    def converged(self) -> bool:
        return self.status.success

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def max_modulus(self) -> float:
        """Largest |mu| (nan when the monodromy is unknown)."""
        mu = self.multipliers
        return float(np.max(np.abs(mu))) if mu.size and np.all(np.isfinite(mu)) else float("nan")

    def is_stable(self, tol: float | None = None) -> bool:
        """All |mu| <= 1 + tol (default tol: :class:`~hbcont.options.StabilityOptions`'s ``tol``)."""
        tol = StabilityOptions().tol if tol is None else tol
        return bool(self.max_modulus <= 1.0 + tol)


# ---------------------------------------------------------------- input

def _resolve(system_or_model, x):
    """(residual, ode) for an api system, an HB residual or a model (residual built from the size of x)."""
    obj = getattr(system_or_model, "res", system_or_model)       # hbcont.api ShipSystem / MDOFSystem
    if isinstance(obj, ShipModel):
        H = (x.size - 1) // 2
        _check("x_hb", x.shape, x.size >= 3 and x.size % 2 == 1, "use 2H+1 coefficients of Delta, H >= 1")
        obj = ShipHarmonicBalance(obj, H)
    elif isinstance(obj, MDOFModel):
        m = obj.coordinates()[0].shape[0]
        nb = x.size // m if m else 0
        _check("x_hb", x.shape, m > 0 and x.size == m * nb and nb >= 3 and nb % 2 == 1,
               f"use m (2H+1) coefficients for the m = {m} element coordinates, H >= 1")
        obj = MDOFHarmonicBalance(obj, (nb - 1) // 2)
    model = getattr(obj, "model", None)
    if not isinstance(model, (ShipModel, MDOFModel)) or not hasattr(obj, "n_unknowns"):
        raise InputError("system_or_model", type(system_or_model).__name__,
                         "pass a ShipModel, an MDOFModel, a harmonic-balance residual or a system from "
                         "hbcont.build_system")
    _check("x_hb", x.shape, x.size == obj.n_unknowns, f"use a vector of {obj.n_unknowns} unknowns")
    return obj, as_ode(model)


def _hb_state(residual, ode, x, Omega):
    return np.asarray(ode.state_from_hb(residual, x, Omega), dtype=float)


def _hb_coefficients(residual, x):
    c = getattr(residual, "coefficients", None)
    return np.asarray(c(x) if c is not None else x, dtype=float).ravel()


# ---------------------------------------------------------------- flow

def _settings(ode, options: ShootingOptions, augmented: bool) -> dict:
    if not augmented:
        return ivp_settings(ode, options.method, options.rtol, options.atol, options.max_step)
    kw = {"method": options.method, "rtol": options.rtol, "atol": options.atol}
    if np.isfinite(options.max_step):
        kw["max_step"] = options.max_step
    if options.method in IMPLICIT:
        n = ode.size

        def jac(T, y):
            J = ode.jacobian(y[:n])
            out = np.zeros((n + n * n, n + n * n))
            out[:n, :n] = J
            out[n:, n:] = np.kron(J, np.eye(n))
            return out
        kw["jac"] = jac
    return kw


def _augmented_field(ode, fun):
    n = ode.size

    def fun_aug(T, y):
        s = y[:n]
        out = np.empty_like(y)
        out[:n] = fun(T, s)
        out[n:] = (ode.jacobian(s) @ y[n:].reshape(n, n)).ravel()
        return out
    return fun_aug


class _Trajectory:
    """One integration over a period: end state, dense output per smooth segment, counters."""

    def __init__(self, pieces, state, success, message, nfev):
        self.pieces, self.state, self.success, self.message, self.nfev = pieces, state, success, message, nfev

    def at(self, times, rows):
        """Components ``rows`` of the state at sorted times in [0, P), (len(rows), len(times))."""
        out = np.empty((len(rows), len(times)))
        ends = np.array([p[1] for p in self.pieces])
        which = np.minimum(np.searchsorted(ends, times, side="right"), len(self.pieces) - 1)
        for k, (_, _, dense) in enumerate(self.pieces):
            sel = which == k
            if np.any(sel):
                out[:, sel] = dense(times[sel])[rows]
        return out


class _Flow:
    """The period map of one ODE at one Omega, with the monodromy by variational equations or copies."""

    def __init__(self, ode, Omega, options: ShootingOptions, variational: bool):
        self.ode, self.n, self.options = ode, ode.size, options
        self.P = 2.0 * np.pi / Omega
        self.fun = frequency_field(ode, Omega)
        self.variational = variational
        kinks = ode.kinks if options.split_at_kinks else np.zeros((0, self.n))
        self.kinks = np.asarray(kinks, dtype=float).reshape(-1, self.n)
        self.kw = _settings(ode, options, augmented=variational)
        if not variational:   # the copies are integrated as one flat system: no (size, size) Jacobian
            self.kw = {key: v for key, v in self.kw.items() if key not in ("jac", "vectorized")}
        self.nfev = 0
        self.last = None       # (s0, trajectory, rows of the unperturbed state)

    def _run(self, fun, y0, G, copies):
        traj = _dense_segments(fun, y0, self.P, self.kw, G, MAX_SEGMENTS)
        self.nfev += traj.nfev * copies
        return traj

    def with_monodromy(self, s0):
        """(Phi_P(s0), M, message); M is None on failure."""
        if self.variational:
            n = self.n
            G = np.hstack([self.kinks, np.zeros((self.kinks.shape[0], n * n))])
            traj = self._run(_augmented_field(self.ode, self.fun), np.concatenate([s0, np.eye(n).ravel()]), G, 1)
            self.last = (s0.copy(), traj, np.arange(n))
            if not traj.success:
                return traj.state[:n], None, traj.message
            return traj.state[:n], traj.state[n:].reshape(n, n), ""
        return self._finite_difference(s0)

    def _finite_difference(self, s0):
        """Period map of s0 and of its 2n (central) or n (forward) perturbations in one integration.

        All copies share one step sequence (the ODE classes evaluate (size, k)
        states at once), so the integration error of the difference quotient
        varies smoothly with the perturbation; the integrator restarts at the
        zero crossings of the unperturbed copy (those of the perturbed copies
        lie within about h of them).
        """
        n = self.n
        h = self.options.fd_step * max(float(np.max(np.abs(s0))), self.options.atol)
        E = h * np.eye(n)
        central = self.options.fd_scheme == "central"
        Y0 = np.hstack([s0[:, None], s0[:, None] + E] + ([s0[:, None] - E] if central else []))
        k = Y0.shape[1]
        fun = self.fun

        def fun_copies(T, y):
            return fun(T, y.reshape(n, k)).ravel()

        G = np.zeros((self.kinks.shape[0], n * k))
        G[:, ::k] = self.kinks                    # the unperturbed copy is column 0
        traj = self._run(fun_copies, Y0.ravel(), G, k)
        self.last = (s0.copy(), traj, np.arange(n) * k)
        Y = traj.state.reshape(n, k)
        if not traj.success:
            return Y[:, 0], None, traj.message
        plus = Y[:, 1:n + 1]
        minus = Y[:, n + 1:] if central else Y[:, :1]
        return Y[:, 0], (plus - minus) / ((2.0 if central else 1.0) * h), ""

    def samples(self, s0, times):
        """States at sorted times in [0, P) (n, len(times)), from the last run if it started at s0."""
        if self.last is not None and np.array_equal(self.last[0], s0) and self.last[1].success:
            return self.last[1].at(times, self.last[2])
        traj = _dense_segments(self.fun, s0, self.P, _settings(self.ode, self.options, False),
                               self.kinks, MAX_SEGMENTS)
        self.nfev += traj.nfev
        return traj.at(times, np.arange(self.n)) if traj.success else None


# ---------------------------------------------------------------- driver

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
    _check("omega", Omega, _is_real(Omega) and Omega > 0, "use a finite frequency > 0")
    x = np.array(x_hb, dtype=float).ravel()
    _check("x_hb", "non-finite values", bool(np.all(np.isfinite(x))), "use a finite harmonic-balance solution")
    if initial_state is not None:
        s = np.array(initial_state, dtype=float).ravel()
        _check("initial_state", "non-finite values", bool(np.all(np.isfinite(s))), "use a finite state vector")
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
        if len(residuals) >= 3 and res > DIVERGENCE_FACTOR * residuals[0]:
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
        raise InputError("options", type(options).__name__, "pass a hbcont.stability.floquet.ShootingOptions")
    t0 = time.perf_counter()
    x, Omega = _validate(x_hb, Omega, initial_state)
    residual, ode = _resolve(system_or_model, x)
    s_hb = _hb_state(residual, ode, x, Omega)
    s = s_hb.copy()
    if initial_state is not None:
        s = np.array(initial_state, dtype=float).ravel()
        _check("initial_state", s.shape, s.shape == (ode.size,), f"use a state vector of length {ode.size}")
    variational = _use_variational(ode, options)
    method = "variational" if variational else "finite-difference"
    flow = _Flow(ode, Omega, options, variational)
    status, s, M, residuals, extra = _newton(flow, s, options)
    c_hb = _hb_coefficients(residual, x)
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
    scale = max(float(np.max(np.abs(c_hb))), np.finfo(float).tiny)
    s_scale = max(float(np.max(np.abs(s))), np.finfo(float).tiny)
    return ShootingResult(
        status=status, message=_message(status, Omega, residuals, len(residuals), method, options, extra),
        omega=Omega, period=2.0 * np.pi / Omega, initial_state=s, hb_state=s_hb, coefficients=coeffs,
        hb_coefficients=c_hb, hb_error=err, hb_error_relative=err / scale,
        state_error=float(np.max(np.abs(s - s_hb))) / s_scale, monodromy=M, multipliers=mu,
        monodromy_method=method, iterations=len(residuals), residuals=np.array(residuals), nfev=flow.nfev,
        runtime=time.perf_counter() - t0, options=options)


def _orbit_coefficients(flow, s, nb, options):
    """Fourier coefficients (H = (nb-1)/2) of the analysed coordinates over one period from s."""
    N = options.samples
    H = (nb - 1) // 2
    _check("samples", N, 2 * H + 1 <= N, f"use samples >= 2H+1 = {2 * H + 1}")
    S = flow.samples(s, flow.P * np.arange(N) / N)
    if S is None:
        return None
    return fourier_coefficients(flow.ode.output(S), H).ravel()


class _Crossing:
    """Terminal solve_ivp event ``g @ y = 0`` in one direction."""

    terminal = True

    def __init__(self, g, direction):
        self.g, self.direction = g, float(direction)

    def __call__(self, t, y):
        return float(self.g @ y)


def _dense_segments(fun, s0, t_end, kw, G, max_segments) -> "_Trajectory":
    """solve_ivp with dense output over (0, t_end), restarted at every zero crossing of ``G @ s``.

    The same restarts as :func:`hbcont.timedomain.steady_state.integrate`
    (every Runge–Kutta step inside one smooth piece), plus the dense output
    of every piece for sampling the orbit.
    """
    t, s, fired, pieces, nfev = 0.0, np.array(s0, dtype=float), None, [], 0
    tiny = 64.0 * np.finfo(float).eps * max(1.0, abs(t_end))
    for _ in range(max_segments):
        g0 = G @ s
        heading = np.sign(G @ fun(t, s)) if len(G) else g0
        nfev += 1 if len(G) else 0
        side = [heading[j] if (j == fired or g0[j] == 0.0) else np.sign(g0[j]) for j in range(len(G))]
        index = [j for j in range(len(G)) if side[j] != 0.0]
        events = [_Crossing(G[j], -side[j]) for j in index]
        sol = solve_ivp(fun, (t, t_end), s, events=events or None, dense_output=True, **kw)
        nfev += sol.nfev
        if sol.status == -1:
            return _Trajectory(pieces, s, False, sol.message, nfev)
        pieces.append((t, float(sol.t[-1]), sol.sol))
        if sol.status != 1:
            return _Trajectory(pieces, np.array(sol.y[:, -1], dtype=float), True, "", nfev)
        te, i = min((ev[0], k) for k, ev in enumerate(sol.t_events) if ev.size)
        s, t, fired = np.array(sol.y_events[i][0], dtype=float), float(te), index[i]
        if t_end - t <= tiny:
            return _Trajectory(pieces, s, True, "", nfev)
    return _Trajectory(pieces, s, False, f"more than {max_segments} zero crossings of a non-smooth argument in one "
                       "period (chattering near zero); set split_at_kinks=False", nfev)


def _eigenvalues(M):
    if not np.all(np.isfinite(M)):
        return np.full(M.shape[0], np.nan, dtype=complex)
    mu = np.linalg.eigvals(M).astype(complex)
    return mu[np.argsort(-np.abs(mu), kind="stable")]


def floquet_multipliers_shooting(system_or_model, x_hb, Omega: float, *,
                                 options: ShootingOptions = ShootingOptions()) -> np.ndarray:
    """The Floquet multipliers of the exact orbit near ``x_hb``, largest modulus first.

    Raises :class:`hbcont.errors.ConvergenceError` (``partial`` = the
    :class:`ShootingResult`) when shooting does not converge.
    """
    res = shooting(system_or_model, x_hb, Omega, options=options)
    if not res.converged:
        raise ConvergenceError(res.message, partial=res)
    return res.multipliers


def crossing_kind(multipliers, tol: float | None = None) -> str:
    """Type of the critical multiplier (largest modulus) of a set: how the unit circle is crossed there.

    ``"neimark-sacker"`` for a complex pair, ``"period-doubling"`` for a real
    negative multiplier, ``"fold"`` for a real positive one (a fold or a
    branch point of the period-1 branch; :mod:`hbcont.stability.labels`
    tells them apart by the located folds).  ``tol`` (default: the
    :class:`~hbcont.options.StabilityOptions` tol) is the imaginary part,
    relative to the modulus, below which the multiplier counts as real.
    """
    tol = StabilityOptions().tol if tol is None else tol
    mu = np.asarray(multipliers, dtype=complex)
    c = mu[int(np.argmax(np.abs(mu)))]
    if abs(c.imag) > tol * max(1.0, abs(c)):
        return "neimark-sacker"
    return "period-doubling" if c.real < 0 else "fold"


def _hb_at(system, x_a, omega_a, x_b, omega_b, omega, newton_options):
    from ..solvers.newton import newton

    w = (omega - omega_a) / (omega_b - omega_a)
    x0 = (1.0 - w) * np.asarray(x_a, dtype=float) + w * np.asarray(x_b, dtype=float)
    r = newton(lambda z: system.linearize(z, omega, False)[:2], x0, newton_options,
               residual=lambda z: system.residual(z, omega))
    return r.x if r.converged else None


def locate_stability_change(system, omega_a: float, x_a, omega_b: float, x_b, *,
                            options: ShootingOptions = ShootingOptions(), omega_tol: float = 1e-6,
                            newton_options=None) -> dict:
    """The frequency between two HB points of a branch where shooting's largest |mu| crosses 1.

    Bisection in Omega on ``max |mu| - 1`` of :func:`shooting`, each trial
    point the harmonic-balance solution at that Omega (Newton from the chord
    between the two points, so the segment must not contain a fold).

    Returns
    -------
    dict with ``omega`` (midpoint of the final bracket), ``bracket``
    (Omega_lo, Omega_hi), ``status`` ("located" when the bracket is below
    ``omega_tol``, "no-sign-change", "newton-failed" or "shooting-failed"),
    ``kind`` (:func:`crossing_kind` on the unstable side), ``multipliers``
    (of the unstable side), ``evaluations`` and ``runtime`` [s].
    """
    from ..options import NewtonOptions

    if not (_is_real(omega_a) and _is_real(omega_b) and omega_a != omega_b):
        raise InputError("omega_a, omega_b", (omega_a, omega_b), "use two different finite frequencies")
    _positive("omega_tol", omega_tol)
    nopts = newton_options or NewtonOptions()
    t0 = time.perf_counter()
    ends = []
    for x, w in ((x_a, omega_a), (x_b, omega_b)):
        ends.append(shooting(system, x, w, options=options))
    out = {"omega": float("nan"), "bracket": (float(omega_a), float(omega_b)), "kind": "", "multipliers": None,
           "evaluations": 2}
    if not all(r.converged for r in ends):
        return dict(out, status="shooting-failed", runtime=time.perf_counter() - t0)
    g = [r.max_modulus - 1.0 for r in ends]
    if g[0] * g[1] > 0:
        return dict(out, status="no-sign-change", runtime=time.perf_counter() - t0)
    lo, hi = (float(omega_a), float(omega_b))
    glo, unstable = g[0], (ends[0] if g[0] > 0 else ends[1])
    status = "located"
    while abs(hi - lo) > omega_tol:
        mid = 0.5 * (lo + hi)
        x = _hb_at(system, x_a, omega_a, x_b, omega_b, mid, nopts)
        if x is None:
            status = "newton-failed"
            break
        r = shooting(system, x, mid, options=options)
        out["evaluations"] += 1
        if not r.converged:
            status = "shooting-failed"
            break
        gm = r.max_modulus - 1.0
        if gm > 0:
            unstable = r
        if gm * glo > 0:
            lo, glo = mid, gm
        else:
            hi = mid
    return dict(out, omega=0.5 * (lo + hi), bracket=(lo, hi), status=status, kind=crossing_kind(unstable.multipliers),
                multipliers=unstable.multipliers, runtime=time.perf_counter() - t0)


def multiplier_distance(mu_a, mu_b) -> float:
    """Largest |mu_a - mu_b| after pairing the two sets optimally (Hungarian assignment).

    Both arrays hold the same number of multipliers in any order; non-finite
    entries make the distance nan.
    """
    a = np.asarray(mu_a, dtype=complex).ravel()
    b = np.asarray(mu_b, dtype=complex).ravel()
    _check("multipliers", (a.size, b.size), a.size == b.size, "compare sets of equal size")
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        return float("nan")
    D = np.abs(a[:, None] - b[None, :])
    r, c = linear_sum_assignment(D)
    return float(D[r, c].max()) if a.size else 0.0


__all__ = ["ShootingOptions", "ShootingResult", "ShootingStatus", "shooting", "floquet_multipliers_shooting",
           "multiplier_distance", "crossing_kind", "locate_stability_change"]
