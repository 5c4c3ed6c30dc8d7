"""Equations of motion in first-order form for the time domain.

Two systems share one small protocol (``size``, ``rhs(s, load)``,
``jacobian(s)``, ``forcing(Omega)``, ``load(A, theta)``, ``output(S)``,
``observables(...)``) used by :mod:`hbcont.timedomain.steady_state` and
:mod:`hbcont.timedomain.ramp`: :class:`ShipODE` for the paper's model and
:class:`MDOFODE` for a generic :class:`hbcont.models.mdof.MDOFModel`.

Ship model
----------

Nondimensional time T (unit 1/Omega0) and lengths in units of the wave
amplitude a, as in the paper's eqs. (10)–(12).  With n = N + 1 modes the
state is

    s = [Delta, Delta', q_0 .. q_N, q_0' .. q_N']          (size 2 + 2 n)

and the equations are

    f       = 2 eta Delta'|Delta'|^(p-1) + Delta|Delta|^(q-1)                (eq. 11)
    q_n''   = -2 xi_n Xi_n q_n' - Xi_n^2 q_n + gamma_n W_n(x_c) f + g_n(T)   (eq. 10b)
    z''     = -f                                                          (eq. 10c)
    Delta'' = z'' - sum_n W_n(x_c) q_n'' = -f - sum_n W_n(x_c) q_n''          (eqs. 10a, 10d)

with the modal wave load ``g_n(T) = Re(gQ_n(Omega) exp(i theta(T)))``
(:meth:`hbcont.models.ShipModel.wave_force`; ``theta = Omega T`` at a fixed
frequency, the integral of Omega(T) during a ramp).  The relative
displacement Delta is a state instead of the equipment displacement
``z = Delta + sum_n W_n(x_c) q_n``: the isolator acts on Delta directly, so
its force is not computed from the difference of two large numbers, and a
constant offset of z cannot drift.

The power laws are written sign-safe (``sign(v) |v|^p``), so they are finite
at v = 0 for every exponent > 0.  They are not differentiable there when
p < 1 or q < 1; explicit Runge–Kutta methods with tight tolerances still
integrate them (the step control shortens the steps near the crossings), and
the analytic Jacobian is offered only for p, q >= 1.

MDOF model
----------

For ``M y'' + C y' + K y + sum_e c_e f_e(c_e^T y or c_e^T y') = Re(F e^{i theta})``
(physical time t, Omega the forcing frequency itself) the state is
``s = [y, y']`` (size 2 ndof) and

    y'' = M^-1 (Re(F e^{i theta}) - C y' - K y - sum_e c_e f_e(u_e)),
    u_e = c_e^T y (``on="displacement"``) or c_e^T y' (``on="velocity"``).

The analysed coordinates are the distinct element directions
(:meth:`hbcont.models.mdof.MDOFModel.coordinates`), the unknowns of
:class:`hbcont.hb.mdof_residual.MDOFHarmonicBalance`.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..hb.basis import HarmonicBasis
from ..models.mdof import MDOFModel
from ..models.ship import ShipModel


def _power(v, e):
    """``sign(v) |v|^e``, with the linear case kept exact."""
    if e == 1.0:
        return v
    return np.sign(v) * np.abs(v) ** e


def _power_slope(v, e):
    """``d/dv sign(v)|v|^e = e |v|^(e-1)`` (finite for e >= 1)."""
    if e == 1.0:
        return np.ones_like(v)
    return e * np.abs(v) ** (e - 1.0)


def _odd_integer(e) -> bool:
    """u|u|^(e-1) is the polynomial u^e (smooth) exactly for odd integers e."""
    return float(e).is_integer() and int(e) % 2 == 1


def _time_mean(u) -> float:
    """Mean over equidistant samples of one period (the periodic trapezoidal rule)."""
    return float(np.mean(u))


@dataclass(frozen=True, eq=False)
class ShipODE:
    """The ship model's vector field ``s' = F(s, g)`` and its Jacobian.

    Parameters
    ----------
    model : ShipModel
        Nondimensional modal model; its arrays are copied once into column
        vectors so the vector field allocates only its output.

    Notes
    -----
    Every method that takes a state accepts ``s`` of shape ``(size,)`` or
    ``(size, k)`` (k states at once, as ``solve_ivp(vectorized=True)``
    passes them) and returns the same trailing shape.
    """

    model: ShipModel
    n_modes: int = field(init=False)
    size: int = field(init=False)
    _Xi2: np.ndarray = field(init=False, repr=False)
    _damp: np.ndarray = field(init=False, repr=False)
    _gW: np.ndarray = field(init=False, repr=False)
    _W: np.ndarray = field(init=False, repr=False)
    _diss: np.ndarray = field(init=False, repr=False)
    _inv_gamma: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        m = self.model
        n = m.n_modes
        col = lambda a: np.array(a, dtype=float).reshape(n, 1)  # noqa: E731
        for name, val in (("n_modes", n), ("size", 2 + 2 * n), ("_Xi2", col(m.Xi ** 2)),
                          ("_damp", col(m.two_zeta_Xi)), ("_gW", col(m.gamma * m.Wc)), ("_W", col(m.Wc)),
                          ("_diss", col(m.two_zeta_Xi / m.gamma)), ("_inv_gamma", col(1.0 / m.gamma))):
            if isinstance(val, np.ndarray):
                val.setflags(write=False)
            object.__setattr__(self, name, val)

    # ------------------------------------------------------------ forcing
    @property
    def n_load(self) -> int:
        """Length of the load vector g (one entry per mode)."""
        return self.n_modes

    def forcing(self, Omega: float) -> np.ndarray:
        """Complex modal load amplitudes gQ_n(Omega), shape (n_modes,)."""
        return self.model.wave_force(Omega)

    @staticmethod
    def load(amplitude: np.ndarray, theta: float) -> np.ndarray:
        """``Re(A e^{i theta}) = Re A cos theta - Im A sin theta`` (real, same shape as A)."""
        return amplitude.real * np.cos(theta) - amplitude.imag * np.sin(theta)

    # ------------------------------------------------------------ vector field
    def isolator_force(self, delta, ddelta):
        """Nondimensional isolator force f(Delta, Delta') of eq. (11)."""
        m = self.model
        return 2.0 * m.eta * _power(ddelta, m.p) + _power(delta, m.q)

    def rhs(self, s, load):
        """Time derivative of the state.

        Parameters
        ----------
        s : (size,) or (size, k) array
            State(s) ``[Delta, Delta', q, q']``.
        load : (n_modes,) array
            Modal wave load g_n(T) at the current time.

        Returns
        -------
        ds/dT, same shape as ``s``.
        """
        n = self.n_modes
        S = s.reshape(self.size, -1)
        q, dq = S[2:2 + n], S[2 + n:]
        f = self.isolator_force(S[0], S[1])
        out = np.empty_like(S)
        out[0] = S[1]
        out[2:2 + n] = dq
        acc = self._gW * f - self._damp * dq - self._Xi2 * q + np.reshape(load, (n, 1))
        out[2 + n:] = acc
        out[1] = -f - np.sum(self._W * acc, axis=0)
        return out.reshape(s.shape)

    @property
    def has_jacobian(self) -> bool:
        """True when p >= 1 and q >= 1, where ``jacobian`` is finite and continuous."""
        return self.model.p >= 1.0 and self.model.q >= 1.0

    def jacobian(self, s) -> np.ndarray:
        """d(ds/dT)/ds at one state (the load does not depend on s), shape (size, size).

        Valid for p, q >= 1 (see :attr:`has_jacobian`); for smaller exponents
        the derivative of the power law is infinite at zero.
        """
        m = self.model
        n = self.n_modes
        s = np.asarray(s, dtype=float).reshape(self.size)
        df = np.zeros(self.size)
        df[0] = _power_slope(s[0], m.q)
        df[1] = 2.0 * m.eta * _power_slope(s[1], m.p)
        dacc = np.zeros((n, self.size))               # d q_n'' / ds
        dacc[:, :2] = self._gW * df[:2]
        idx = np.arange(n)
        dacc[idx, 2 + idx] = -self._Xi2[:, 0]
        dacc[idx, 2 + n + idx] = -self._damp[:, 0]
        J = np.zeros((self.size, self.size))
        J[0, 1] = 1.0
        J[2 + idx, 2 + n + idx] = 1.0
        J[2 + n:] = dacc
        J[1] = -df - self._W[:, 0] @ dacc
        return J

    @property
    def kinks(self) -> np.ndarray:
        """Rows g with ``g @ s`` = an argument at which the vector field is not smooth.

        Delta when q is not an odd integer, Delta' when p is not (and eta > 0);
        shape (k, size), k = 0..2.  The integrators stop at their zero crossings.
        """
        m = self.model
        rows = [i for i, (e, on) in enumerate(((m.q, True), (m.p, m.eta > 0.0))) if on and not _odd_integer(e)]
        return np.eye(self.size)[rows]

    # ------------------------------------------------------------ outputs
    @property
    def n_outputs(self) -> int:
        """Number of analysed coordinates (Delta only)."""
        return 1

    def output(self, S) -> np.ndarray:
        """The analysed coordinate Delta from states (size, k), shape (1, k)."""
        return np.asarray(S)[:1]

    def equipment_displacement(self, S) -> np.ndarray:
        """z = Delta + sum_n W_n(x_c) q_n from states (size, k), shape (k,)."""
        S = np.asarray(S)
        return S[0] + self._W[:, 0] @ S[2:2 + self.n_modes]

    def observables(self, T, S, Omega: float, coefficients: np.ndarray) -> dict:
        """Power-flow quantities over one period sampled at N equidistant times.

        Parameters
        ----------
        T : (N,) array
            Sample times, ``T_j = T_0 + j 2 pi / (Omega N)``.
        S : (size, N) array
            States at T.
        Omega : float
            Nondimensional encounter frequency.
        coefficients : (1, 2H+1) or (2H+1,) array
            Real Fourier coefficients of Delta (hbcont ordering).

        Returns
        -------
        dict with the harmonic-balance keys (:func:`hbcont.postprocess.power.ship_power_flow`):
        ``amplitude`` = |Delta_1|, ``peak`` = max |Delta|, ``E_k`` = Omega^2 |Z_1|^2 / 2 with
        Z_1 the first harmonic of z, taken as F_1 / Omega^2 from z'' = -f (eq. 10c): z
        itself is the small difference of Delta and the hull motion, which would cost
        digits (the reason the paper introduces eq. 10c), ``P_in`` = <sum_n g_n q_n' / gamma_n>,
        ``P_a`` = <f Delta'> (= the damper's <2 eta Delta'|Delta'|^p>: the spring's part vanishes), ``P_fluid`` = <sum_n (2 xi_n Xi_n / gamma_n) q_n'^2> and
        ``balance`` = (P_in - P_a - P_fluid) / |P_in|; powers in units of M a^2 Omega0^3.
        Time averages are sample means (spectrally accurate for periodic samples).
        """
        n = self.n_modes
        S = np.asarray(S, dtype=float)
        dq = S[2 + n:]
        loads = self.load(self.forcing(Omega)[:, None], Omega * np.asarray(T)[None, :])
        P_in = _time_mean(np.sum(loads * self._inv_gamma * dq, axis=0))
        # the spring's power averages to zero over a period; leave it out (exact, and no round-off)
        P_a = _time_mean(2.0 * self.model.eta * _power(S[1], self.model.p) * S[1])
        P_fluid = _time_mean(np.sum(self._diss * dq * dq, axis=0))
        f = self.isolator_force(S[0], S[1])
        F = fourier_coefficients(f, 1)             # z'' = -f  =>  Z_1 = F_1 / Omega^2
        c = np.atleast_2d(coefficients)
        scale = max(abs(P_in), np.finfo(float).tiny)
        return {
            "amplitude": float(np.hypot(c[0, 1], c[0, 2])),
            "peak": periodic_peak(S[0]),
            "E_k": float(0.5 * (F[1] ** 2 + F[2] ** 2) / Omega ** 2),
            "P_in": P_in,
            "P_a": P_a,
            "P_fluid": P_fluid,
            "balance": (P_in - P_a - P_fluid) / scale,
        }

    # ------------------------------------------------------------ harmonic start
    def state_from_harmonics(self, delta: np.ndarray, modal: np.ndarray, Omega: float,
                             theta: float = 0.0) -> np.ndarray:
        """The state on a harmonic-balance orbit at phase theta = Omega T.

        Parameters
        ----------
        delta : (2H+1,) array
            Real coefficients of Delta, ``[a0, a1, b1, ..., aH, bH]``.
        modal : (H+1, n_modes) complex array
            Modal harmonics q_nk (``q_n = Re sum_k q_nk e^{i k theta}``), e.g.
            ``model.modal_response(Omega, F)`` with the isolator-force harmonics F.
        Omega : float
        theta : float
            Phase of the returned state (0 for a start at T = 0).
        """
        D = HarmonicBasis.to_complex(np.asarray(delta, dtype=float))
        modal = np.asarray(modal, dtype=complex)
        kd = np.arange(D.size)
        km = np.arange(modal.shape[0])
        ed = np.exp(1j * kd * theta)
        em = np.exp(1j * km * theta)[:, None]
        s = np.empty(self.size)
        s[0] = np.real(np.sum(D * ed))
        s[1] = np.real(np.sum(1j * kd * Omega * D * ed))
        s[2:2 + self.n_modes] = np.real(np.sum(modal * em, axis=0))
        s[2 + self.n_modes:] = np.real(np.sum(1j * km[:, None] * Omega * modal * em, axis=0))
        return s

    def state_from_hb(self, residual, x, Omega: float) -> np.ndarray:
        """The T = 0 state of a harmonic-balance solution x of ``residual`` at Omega.

        ``residual`` is a ship residual with ``to_harmonics(x, Omega) -> (Delta_k, F_k)``
        (:class:`hbcont.hb.ship_residual.ShipHarmonicBalance` or the paper's
        first-harmonic form); the modal response follows from the force harmonics.
        """
        delta, force = residual.to_harmonics(x, Omega)
        modal = self.model.modal_response(Omega, force)
        return self.state_from_harmonics(HarmonicBasis.from_complex(delta), modal, Omega)


def _element_force(law, u):
    """``law.force(u)`` with the limit value at exact zeros where the law gives nan.

    :class:`hbcont.models.nonlinear.PowerLaw` evaluates ``u |u|^(e-1)`` as
    ``0 * inf`` at u = 0 for e < 1; there the force is the mean of the
    one-sided limits (0 for an odd law).
    """
    if np.all(u != 0.0):
        return law.force(u)
    with np.errstate(divide="ignore", invalid="ignore"):
        f = np.asarray(law.force(u), dtype=float)
    bad = ~np.isfinite(f)
    if np.any(bad):
        tiny = np.array([np.finfo(float).tiny, -np.finfo(float).tiny])
        f = np.where(bad, np.mean(law.force(tiny)), f)
    return f


def _finite_slope(law) -> bool:
    with np.errstate(divide="ignore", invalid="ignore"):
        return bool(np.all(np.isfinite(law.derivative(np.zeros(1)))))


@dataclass(frozen=True, eq=False)
class MDOFODE:
    """Vector field and Jacobian of a generic MDOF model (see the module docstring).

    Parameters
    ----------
    model : MDOFModel
        ``M``, ``C``, ``K``, the nonlinear ``elements`` and the complex
        forcing amplitude ``force`` (physical units, forcing frequency Omega).

    Notes
    -----
    States may be ``(size,)`` or ``(size, k)``.  The loop over the nonlinear
    elements (their laws are independent objects) is the only Python loop of
    the vector field; the linear part is one matrix product per term.
    """

    model: MDOFModel
    n_dof: int = field(init=False)
    size: int = field(init=False)
    has_jacobian: bool = field(init=False)
    _Minv: np.ndarray = field(init=False, repr=False)
    _MK: np.ndarray = field(init=False, repr=False)
    _MC: np.ndarray = field(init=False, repr=False)
    _Dd: np.ndarray = field(init=False, repr=False)
    _Dv: np.ndarray = field(init=False, repr=False)
    _Bd: np.ndarray = field(init=False, repr=False)
    _Bv: np.ndarray = field(init=False, repr=False)
    _laws_d: tuple = field(init=False, repr=False)
    _laws_v: tuple = field(init=False, repr=False)
    _coords: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        md = self.model
        n = md.ndof
        Minv = np.linalg.inv(md.M)
        disp = [e for e in md.elements if e.on == "displacement"]
        vel = [e for e in md.elements if e.on == "velocity"]
        Dd = np.array([e.direction for e in disp], dtype=float).reshape(len(disp), n)
        Dv = np.array([e.direction for e in vel], dtype=float).reshape(len(vel), n)
        values = {
            "n_dof": n, "size": 2 * n,
            "has_jacobian": all(_finite_slope(e.law) for e in md.elements),
            "_Minv": Minv, "_MK": Minv @ md.K, "_MC": Minv @ md.C, "_Dd": Dd, "_Dv": Dv,
            "_Bd": Minv @ Dd.T, "_Bv": Minv @ Dv.T,
            "_laws_d": tuple(e.law for e in disp), "_laws_v": tuple(e.law for e in vel),
            "_coords": md.coordinates()[0],
        }
        for name, val in values.items():
            if isinstance(val, np.ndarray):
                val.setflags(write=False)
            object.__setattr__(self, name, val)

    # ------------------------------------------------------------ forcing
    @property
    def n_load(self) -> int:
        return self.n_dof

    def forcing(self, Omega: float) -> np.ndarray:
        """Complex force amplitude F (does not depend on Omega), shape (ndof,)."""
        return self.model.force

    load = staticmethod(ShipODE.load)

    # ------------------------------------------------------------ vector field
    @staticmethod
    def _forces(laws, U):
        out = np.empty_like(U)
        for i, law in enumerate(laws):
            out[i] = _element_force(law, U[i])
        return out

    def element_forces(self, S):
        """Forces of the displacement and velocity elements at states (size, k): two (e, k) arrays."""
        n = self.n_dof
        S = np.asarray(S).reshape(self.size, -1)
        return self._forces(self._laws_d, self._Dd @ S[:n]), self._forces(self._laws_v, self._Dv @ S[n:])

    def rhs(self, s, load):
        """Time derivative of the state ``[y, y']``; ``load`` is the force Re(F e^{i theta}) (ndof,)."""
        n = self.n_dof
        S = s.reshape(self.size, -1)
        y, v = S[:n], S[n:]
        acc = (self._Minv @ np.reshape(load, (n, 1))) - self._MK @ y - self._MC @ v
        if self._laws_d:
            acc -= self._Bd @ self._forces(self._laws_d, self._Dd @ y)
        if self._laws_v:
            acc -= self._Bv @ self._forces(self._laws_v, self._Dv @ v)
        out = np.empty_like(S)
        out[:n] = v
        out[n:] = acc
        return out.reshape(s.shape)

    def jacobian(self, s) -> np.ndarray:
        """d(ds/dT)/ds at one state, (size, size); finite when :attr:`has_jacobian`."""
        n = self.n_dof
        s = np.asarray(s, dtype=float).reshape(self.size)
        J = np.zeros((self.size, self.size))
        J[:n, n:] = np.eye(n)
        J[n:, :n] = -self._MK
        J[n:, n:] = -self._MC
        for laws, D, B, sl in ((self._laws_d, self._Dd, self._Bd, slice(0, n)),
                               (self._laws_v, self._Dv, self._Bv, slice(n, 2 * n))):
            if laws:
                u = D @ s[sl]
                slope = np.array([float(law.derivative(np.atleast_1d(ui))[0]) for law, ui in zip(laws, u)])
                J[n:, sl] -= (B * slope) @ D
        return J

    @property
    def kinks(self) -> np.ndarray:
        """Rows g with ``g @ s`` = the argument of a non-smooth element law, (k, size).

        An element is non-smooth unless its law says ``smooth`` (polynomial laws:
        :class:`~hbcont.models.nonlinear.Cubic`, odd-integer power laws).
        """
        n = self.n_dof
        rows = []
        for e in self.model.elements:
            if getattr(e.law, "smooth", False):
                continue
            g = np.zeros(self.size)
            sl = slice(0, n) if e.on == "displacement" else slice(n, 2 * n)
            g[sl] = e.direction
            if not any(np.array_equal(g, r) for r in rows):
                rows.append(g)
        return np.array(rows, dtype=float).reshape(len(rows), self.size)

    # ------------------------------------------------------------ outputs
    @property
    def n_outputs(self) -> int:
        """Number of distinct element coordinates m."""
        return int(self._coords.shape[0])

    def output(self, S) -> np.ndarray:
        """Element coordinates u = Cd y from states (size, k), shape (m, k)."""
        return self._coords @ np.asarray(S)[:self.n_dof]

    def observables(self, T, S, Omega: float, coefficients: np.ndarray) -> dict:
        """Amplitude, peak and power flow over one period of N equidistant samples.

        ``amplitude`` and ``peak`` refer to the first element coordinate (as
        in :class:`hbcont.api.MDOFSystem`); ``P_in = <Re(F e^{i Omega t}) . y'>``,
        ``P_a = <sum_e f_e(u_e) c_e^T y'>``, ``P_fluid = <y'^T C y'>``,
        ``balance = (P_in - P_a - P_fluid) / |P_in|`` (physical power units).
        """
        n = self.n_dof
        S = np.asarray(S, dtype=float)
        v = S[n:]
        loads = self.load(self.forcing(Omega)[:, None], Omega * np.asarray(T)[None, :])
        P_in = _time_mean(np.sum(loads * v, axis=0))
        Fd, Fv = self.element_forces(S)
        # displacement elements (springs) have zero mean power over a period; only the velocity ones absorb
        P_a = _time_mean(np.sum(Fv * (self._Dv @ v), axis=0))
        P_fluid = _time_mean(np.sum(v * (self.model.C @ v), axis=0))
        c = np.atleast_2d(coefficients)
        scale = max(abs(P_in), np.finfo(float).tiny)
        return {
            "amplitude": float(np.hypot(c[0, 1], c[0, 2])),
            "peak": periodic_peak(self.output(S)[0]),
            "P_in": P_in,
            "P_a": P_a,
            "P_fluid": P_fluid,
            "balance": (P_in - P_a - P_fluid) / scale,
        }

    # ------------------------------------------------------------ harmonic start
    def state_from_harmonics(self, y: np.ndarray, Omega: float, theta: float = 0.0) -> np.ndarray:
        """State at phase theta from complex DOF harmonics y_k, shape (H+1, ndof)."""
        y = np.asarray(y, dtype=complex)
        k = np.arange(y.shape[0])
        e = np.exp(1j * k * theta)[:, None]
        return np.concatenate([np.real(np.sum(y * e, axis=0)),
                               np.real(np.sum(1j * k[:, None] * Omega * y * e, axis=0))])

    def state_from_hb(self, residual, x, Omega: float) -> np.ndarray:
        """The t = 0 state of the solution x of an :class:`MDOFHarmonicBalance` residual."""
        return self.state_from_harmonics(residual.linear_response(x, Omega), Omega)


def as_ode(system):
    """The time-domain equations of a model: :class:`ShipODE` or :class:`MDOFODE`.

    ``system`` may be a :class:`ShipModel`, an :class:`MDOFModel` or already
    one of the two ODE classes (returned unchanged).
    """
    if isinstance(system, (ShipODE, MDOFODE)):
        return system
    if isinstance(system, ShipModel):
        return ShipODE(system)
    if isinstance(system, MDOFModel):
        return MDOFODE(system)
    raise TypeError(f"expected a ShipModel, MDOFModel, ShipODE or MDOFODE, got {type(system).__name__}")


def fourier_coefficients(u, harmonics: int) -> np.ndarray:
    """Real Fourier coefficients of equidistant samples of one period.

    Parameters
    ----------
    u : (N,) or (m, N) array
        Samples ``u(theta_j)``, ``theta_j = theta_0 + 2 pi j / N``.
    harmonics : int
        H, with 2H + 1 <= N.

    Returns
    -------
    (2H+1,) or (m, 2H+1) array ``[a0, a1, b1, ..., aH, bH]`` relative to theta_0
    (hbcont ordering, :mod:`hbcont.hb.basis`), by ``numpy.fft.rfft``.
    """
    u = np.asarray(u, dtype=float)
    N = u.shape[-1]
    c = np.fft.rfft(u, axis=-1)[..., :harmonics + 1] / N
    c[..., 1:] *= 2.0
    return np.moveaxis(HarmonicBasis.from_complex(np.moveaxis(c, -1, 0)), 0, -1)


def periodic_peak(u) -> float:
    """max |u| of periodic equidistant samples, refined by a parabola through the top three."""
    a = np.abs(np.asarray(u, dtype=float))
    j = int(np.argmax(a))
    y0, y1, y2 = a[j - 1], a[j], a[(j + 1) % a.size]
    curv = y0 - 2.0 * y1 + y2
    if curv >= 0.0:
        return float(y1)
    return float(y1 - 0.125 * (y2 - y0) ** 2 / curv)
