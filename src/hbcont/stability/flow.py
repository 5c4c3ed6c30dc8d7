"""The period map of a forced system and its monodromy matrix, for shooting.

``Phi_P(s0)`` is the flow over one forcing period P = 2 pi / Omega from T = 0
(:func:`hbcont.timedomain.integrate.integrate`, restarted at the zero crossings of
the non-smooth arguments so that every Runge–Kutta step lies in one smooth piece).
The monodromy ``M = dPhi_P / ds0`` comes either from the variational equations
``Phi' = J(s(T)) Phi, Phi(0) = I`` integrated alongside the state (where the vector
field has a continuous Jacobian: exponents p, q >= 1), or column by column from
finite differences of the flow, all copies integrated as one system with one step
sequence (internal numerical differentiation, Bock 1981), so that the integration
error largely cancels in the difference quotient::

    M e_j = (Phi_P(s0 + h e_j) - Phi_P(s0 - h e_j)) / (2 h),   h = fd_step * |s0|_inf.
"""
from __future__ import annotations

import numpy as np

from ..options import IMPLICIT, ShootingOptions
from ..timedomain.integrate import frequency_field, integrate, ivp_settings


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


class PeriodMap:
    """The period map of one ODE at one Omega, with the monodromy by variational equations or copies.

    Parameters
    ----------
    ode : ShipODE or MDOFODE
        The time-domain equations (:func:`hbcont.timedomain.equations.as_ode`).
    Omega : float
        Forcing frequency; the period is P = n 2 pi / Omega.
    options : ShootingOptions
        Integrator, finite-difference and kink settings.
    variational : bool
        Monodromy from the variational equations (needs ``ode.has_jacobian``);
        False: central or forward differences of copies (``options.fd_scheme``).
    period : int
        n: the map covers n forcing periods (a period-n orbit; default 1).

    Attributes
    ----------
    P : float
        The period n 2 pi / Omega.
    nfev : int
        Vector-field evaluations so far, per trajectory (k copies count k).
    """

    def __init__(self, ode, Omega, options: ShootingOptions, variational: bool, period: int = 1):
        self.ode, self.n, self.options = ode, ode.size, options
        self.P = period * 2.0 * np.pi / Omega          # the orbit's period: n forcing periods
        self.fun = frequency_field(ode, Omega)
        self.variational = variational
        kinks = ode.kinks if options.split_at_kinks else np.zeros((0, self.n))
        self.kinks = np.asarray(kinks, dtype=float).reshape(-1, self.n)
        self.offsets = ode.kink_offsets if options.split_at_kinks else np.zeros(0)
        self.kw = _settings(ode, options, augmented=variational)
        if not variational:   # the copies are integrated as one flat system: no (size, size) Jacobian
            self.kw = {key: v for key, v in self.kw.items() if key not in ("jac", "vectorized")}
        self.nfev = 0
        self.last = None       # (s0, trajectory, rows of the unperturbed state)

    def _run(self, fun, y0, G, copies):
        traj = integrate(fun, (0.0, self.P), y0, self.kw, kinks=G, dense=True, carry_step=False,
                         kink_offsets=self.offsets)
        self.nfev += traj.nfev * copies
        return traj

    def with_monodromy(self, s0):
        """The state after one period from s0, and the monodromy matrix there.

        Parameters
        ----------
        s0 : (n,) array
            State at T = 0.

        Returns
        -------
        (phi, M, message)
            ``Phi_P(s0)`` (n,), ``M = dPhi_P/ds0`` (n, n) or None when the
            integration failed, and the integrator's message on failure ("" otherwise).
        """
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
        """States at sorted times in [0, P), from the last run if it started at s0 (else a new integration).

        Parameters
        ----------
        s0 : (n,) array
            State at T = 0.
        times : (k,) array
            Sorted times in [0, P).

        Returns
        -------
        (n, k) array, or None
            None when a new integration fails.
        """
        if self.last is not None and np.array_equal(self.last[0], s0) and self.last[1].success:
            return self.last[1].at(times, self.last[2])
        traj = integrate(self.fun, (0.0, self.P), s0, _settings(self.ode, self.options, False),
                         kinks=self.kinks, dense=True, carry_step=False, kink_offsets=self.offsets)
        self.nfev += traj.nfev
        return traj.at(times, np.arange(self.n)) if traj.success else None
