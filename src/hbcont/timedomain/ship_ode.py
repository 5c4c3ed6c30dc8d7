"""The ship model's equations of motion in first-order form (paper eqs. 10–11).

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
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..hb.basis import HarmonicBasis
from ..models.ship import ShipModel
from .signals import fourier_coefficients, odd_integer, periodic_peak, power, power_slope, time_mean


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
        """Complex modal load amplitudes gQ_n(Omega) (:meth:`hbcont.models.ship.ShipModel.wave_force`).

        Parameters
        ----------
        Omega : float
            Nondimensional encounter frequency.

        Returns
        -------
        (n_modes,) complex array
        """
        return self.model.wave_force(Omega)

    @staticmethod
    def load(amplitude: np.ndarray, theta: float) -> np.ndarray:
        """``Re(A e^{i theta}) = Re A cos theta - Im A sin theta``.

        Parameters
        ----------
        amplitude : complex array
            Complex load amplitudes A (e.g. :meth:`forcing`).
        theta : float or array
            Forcing phase(s) [rad], broadcast against ``amplitude``.

        Returns
        -------
        real array, the broadcast shape
        """
        return amplitude.real * np.cos(theta) - amplitude.imag * np.sin(theta)

    # ------------------------------------------------------------ vector field
    def isolator_force(self, delta, ddelta):
        """Nondimensional isolator force ``f = 2 eta Delta'|Delta'|^(p-1) + Delta|Delta|^(q-1)`` of eq. (11).

        Parameters
        ----------
        delta, ddelta : arrays
            Delta and Delta' = dDelta/dT (units of a and a Omega0).

        Returns
        -------
        array, the broadcast shape
            f in units of M a Omega0^2.
        """
        m = self.model
        return 2.0 * m.eta * power(ddelta, m.p) + power(delta, m.q)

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
        """d(ds/dT)/ds at one state (the load does not depend on s).

        Valid for p, q >= 1 (see :attr:`has_jacobian`); for smaller exponents
        the derivative of the power law is infinite at zero.

        Parameters
        ----------
        s : (size,) array
            The state ``[Delta, Delta', q, q']``.

        Returns
        -------
        (size, size) array
        """
        m = self.model
        n = self.n_modes
        s = np.asarray(s, dtype=float).reshape(self.size)
        df = np.zeros(self.size)
        df[0] = power_slope(s[0], m.q)
        df[1] = 2.0 * m.eta * power_slope(s[1], m.p)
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
        rows = [i for i, (e, on) in enumerate(((m.q, True), (m.p, m.eta > 0.0))) if on and not odd_integer(e)]
        return np.eye(self.size)[rows]

    @property
    def kink_offsets(self) -> np.ndarray:
        """Where each kink lies, ``g @ s = 0`` for every row of :attr:`kinks`, (k,)."""
        return np.zeros(len(self.kinks))

    # ------------------------------------------------------------ outputs
    @property
    def n_outputs(self) -> int:
        """Number of analysed coordinates (Delta only)."""
        return 1

    def output(self, S) -> np.ndarray:
        """The analysed coordinate Delta from states.

        Parameters
        ----------
        S : (size, k) array
            States.

        Returns
        -------
        (1, k) array
        """
        return np.asarray(S)[:1]

    def equipment_displacement(self, S) -> np.ndarray:
        """z = Delta + sum_n W_n(x_c) q_n from states (in units of a).

        Parameters
        ----------
        S : (size, k) array
            States.

        Returns
        -------
        (k,) array
        """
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
        P_in = time_mean(np.sum(loads * self._inv_gamma * dq, axis=0))
        # the spring's power averages to zero over a period; leave it out (exact, and no round-off)
        P_a = time_mean(2.0 * self.model.eta * power(S[1], self.model.p) * S[1])
        P_fluid = time_mean(np.sum(self._diss * dq * dq, axis=0))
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
            Nondimensional encounter frequency (for the velocities).
        theta : float
            Phase of the returned state (0 for a start at T = 0).

        Returns
        -------
        (size,) array
            ``[Delta, Delta', q_0 .. q_N, q_0' .. q_N']``.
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

        The modal response follows from the force harmonics
        (:meth:`~hbcont.models.ship.ShipModel.modal_response`).

        Parameters
        ----------
        residual : ShipHarmonicBalance or PaperFirstHarmonic
            A ship residual with ``to_harmonics(x, Omega) -> (Delta_k, F_k)``.
        x : array
            Its solution (the residual's unknowns).
        Omega : float
            Nondimensional encounter frequency.

        Returns
        -------
        (size,) array
        """
        delta, _ = residual.to_harmonics(x, Omega)
        modal = residual.linear_response(x, Omega)
        return self.state_from_harmonics(HarmonicBasis.from_complex(delta), modal, Omega / residual.period)
