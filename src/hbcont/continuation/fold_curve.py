"""Two-parameter continuation of folds and cusp detection.

A fold of ``R(x, Omega; mu) = 0`` satisfies the minimally augmented system

    R(x, Omega; mu) = 0,   g(x, Omega; mu) = 0,

with g from the bordered system of :mod:`hbcont.continuation.folds`.  In the
unknowns ``z = (x, Omega)`` and the parameter ``mu`` this is again a residual
of the generic protocol, so the fold curve is followed by the same
pseudo-arclength stepper.  A **cusp** — where the two folds of a jump region
meet and the jump disappears — is a turning point of the fold curve in mu, i.e.
a fold of this augmented system, and is detected and located by the stepper's
fold machinery.

Derivatives: R_x, R_Omega are analytic; g_x, g_Omega come from two extra
linearisations at x +- eps v; R_mu and g_mu are central differences in mu
(the model is rebuilt at mu +- h).  The parameter can be continued in log(mu)
(``log=True``), which suits damping coefficients spanning decades.

Generic: the caller passes ``factory(mu) -> system`` (any residual system);
this module never imports ``hb``.
"""
from __future__ import annotations

from collections import OrderedDict

import numpy as np

TINY = np.finfo(float).tiny


class FoldCurveSystem:
    """Residual protocol for the fold curve: unknowns (x, Omega), parameter lam = mu or log(mu).

    Parameters
    ----------
    factory : callable
        ``factory(mu)`` returns a residual system at parameter value mu
        (``linearize(x, Omega, need_lambda=True)``).
    border : (n,) array
        Bordering vector b = c, the null vector of R_x at the starting fold.
    log : bool
        Continue in lam = log(mu) (mu > 0).
    rel_step : float
        Relative step of the central differences in mu (default 1e-6).
    fd_step : float
        Relative step of the differences along the null vector that give g_x, g_Omega
        (default 1e-6, :attr:`ContinuationOptions.fold_fd_step`).
    cache : int
        Systems kept for recent parameter values (default 16).
    """

    def __init__(self, factory, border, *, log: bool = False, rel_step: float = 1e-6, fd_step: float = 1e-6,
                 cache: int = 16):
        self.factory = factory
        self.b = np.asarray(border, dtype=float) / np.linalg.norm(border)
        self.log = bool(log)
        self.rel_step = float(rel_step)
        self.fd_step = float(fd_step)
        self._systems = OrderedDict()
        self._cache = cache
        self.n = self.b.size
        self.n_unknowns = self.n + 1

    # -------------------------------------------------------------- helpers
    def mu(self, lam: float) -> float:
        """The parameter value mu of a continuation parameter lam (``exp(lam)`` with ``log=True``).

        Parameters
        ----------
        lam : float

        Returns
        -------
        float
        """
        return float(np.exp(lam)) if self.log else float(lam)

    def lam(self, mu: float) -> float:
        """The continuation parameter of a parameter value mu (``log(mu)`` with ``log=True``).

        Parameters
        ----------
        mu : float

        Returns
        -------
        float
        """
        return float(np.log(mu)) if self.log else float(mu)

    def system(self, mu: float):
        """The residual system at parameter value mu (from ``factory``; the last ``cache`` kept).

        Parameters
        ----------
        mu : float

        Returns
        -------
        The factory's residual system.
        """
        key = float(mu)
        if key in self._systems:
            self._systems.move_to_end(key)
            return self._systems[key]
        sys_ = self.factory(key)
        self._systems[key] = sys_
        if len(self._systems) > self._cache:
            self._systems.popitem(last=False)
        return sys_

    def _g(self, Jx):
        n = self.n
        M = np.zeros((n + 1, n + 1))
        M[:n, :n] = Jx
        M[:n, n] = self.b
        M[n, :n] = self.b
        e = np.zeros(n + 1)
        e[n] = 1.0
        vg = np.linalg.solve(M, e)
        wg = np.linalg.solve(M.T, e)
        return vg[:n], wg[:n], vg[n]

    def update_border(self, z, lam):
        """Refresh the bordering vector with the current null vector (keeps the bordered system well conditioned).

        Called after every accepted step of the fold curve (``on_step`` of
        :func:`~hbcont.continuation.palc.continue_branch`).

        Parameters
        ----------
        z : (n+1,) array
            The current point (x, Omega).
        lam : float
            Its continuation parameter.
        """
        x, W = z[:-1], z[-1]
        _, Jx, _ = self.system(self.mu(lam)).linearize(x, W, True)
        v, _, _ = self._g(Jx)
        if np.dot(v, self.b) < 0:
            v = -v
        self.b = v / np.linalg.norm(v)

    # -------------------------------------------------------------- protocol
    def residual(self, z, lam):
        """``(R(x, Omega; mu), g(x, Omega; mu))``, the minimally augmented fold system.

        Parameters
        ----------
        z : (n+1,) array
            Unknowns (x, Omega).
        lam : float
            Continuation parameter (mu or log mu).

        Returns
        -------
        (n+1,) array
        """
        x, W = z[:-1], z[-1]
        r, Jx, _ = self.system(self.mu(lam)).linearize(x, W, False)
        return np.append(r, self._g(Jx)[2])

    def linearize(self, z, lam, need_lambda: bool = True):
        """Residual, Jacobian in z = (x, Omega) and derivative in lam of the fold system.

        R_x, R_Omega are analytic; g_x, g_Omega come from linearisations at
        ``x +- eps v`` (``eps = fd_step |x| / |v|``); R_lam, g_lam are central
        differences with the model rebuilt at lam +- h, ``h = rel_step max(|lam|, 1)``.

        Parameters
        ----------
        z : (n+1,) array
            Unknowns (x, Omega).
        lam : float
            Continuation parameter (mu or log mu).
        need_lambda : bool
            Also compute d/dlam (default True; two extra model builds).

        Returns
        -------
        (r, J, dr)
            r (n+1,), J (n+1, n+1) and dr (n+1,) or None.
        """
        x, W = np.asarray(z[:-1], dtype=float), float(z[-1])
        mu = self.mu(lam)
        sys_ = self.system(mu)
        r, Jx, JW = sys_.linearize(x, W, True)
        v, w, g = self._g(Jx)
        scale = max(np.linalg.norm(x), TINY)
        eps = self.fd_step * scale / max(np.linalg.norm(v), TINY)
        _, Jp, JWp = sys_.linearize(x + eps * v, W, True)
        _, Jm, JWm = sys_.linearize(x - eps * v, W, True)
        gx = -(w @ Jp - w @ Jm) / (2 * eps)
        gW = -(w @ JWp - w @ JWm) / (2 * eps)
        n = self.n
        J = np.empty((n + 1, n + 1))
        J[:n, :n] = Jx
        J[:n, n] = JW
        J[n, :n] = gx
        J[n, n] = gW
        out_r = np.append(r, g)
        if not need_lambda:
            return out_r, J, None
        h = self.rel_step * max(abs(lam), 1.0)
        rp, Jxp, _ = self.system(self.mu(lam + h)).linearize(x, W, False)
        rm, Jxm, _ = self.system(self.mu(lam - h)).linearize(x, W, False)
        dr = (rp - rm) / (2 * h)
        dg = (self._g(Jxp)[2] - self._g(Jxm)[2]) / (2 * h)
        return out_r, J, np.append(dr, dg)
