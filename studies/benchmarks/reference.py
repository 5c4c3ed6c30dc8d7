"""Independent reference solutions for the forced Duffing oscillator (numpy/scipy only, no hbcont).

    x'' + c x' + x + g x^3 = F cos(w t),   c = 0.04 (zeta = 0.02), g = 1, F = 0.3

Used by ``duffing.py`` and ``peers.py`` to measure every tool's points with the same ruler:

* ``closed_form_*``: the first-order frequency-amplitude equation
  ``u [(1 - w^2 + 0.75 u)^2 + (c w)^2] = F^2`` with ``u = A^2``.  It is the exact
  H = 1 harmonic balance of this system (the first harmonic of (A cos)^3 is
  0.75 A^3 cos), so an H = 1 branch must satisfy it to solver tolerance.
  Its folds are the double roots in u, found from the cubic's discriminant.
* ``hb_residual`` / ``hb_jacobian``: the harmonic-balance equations for any H in
  force form (dynamic stiffness), unknowns ``[a0, a1, b1, ..., aH, bH]`` with
  ``x = a0 + sum a_k cos(k w t) + b_k sin(k w t)`` (the hbcont ordering), the
  cubic evaluated by sampling on ``N >= 3 (2H + 1)`` points (exact for a cubic).
* ``hb_solve`` (Newton at fixed w, e.g. H = 15 as the reference for H = 5) and
  ``hb_fold`` (a fold located by the Moore-Spence system R = 0, J phi = 0,
  l.phi = 1), both from a start the caller supplies.
"""
from __future__ import annotations

import numpy as np

C, G, F = 0.04, 1.0, 0.3


# ----------------------------------------------------------------- closed form (H = 1)

def _fd_newton(fun, z, tol, max_iter, check):
    """Newton with a central-difference Jacobian; converged when the update of z[:check] is below
    tol (relative).  Returns z, or None without convergence."""
    for _ in range(max_iter):
        f = fun(z)
        n = z.size
        Jz = np.empty((n, n))
        for j in range(n):
            h = 1e-6 * max(1.0, abs(z[j]))
            e = np.zeros(n)
            e[j] = h
            Jz[:, j] = (fun(z + e) - fun(z - e)) / (2 * h)
        dz = np.linalg.solve(Jz, -f)
        z = z + dz
        if np.max(np.abs(dz[:check])) <= tol * max(1.0, np.max(np.abs(z[:check]))):
            return z
    return None

def _cubic(w):
    """Coefficients of the cubic in u: 0.5625 u^3 + 1.5 a u^2 + (a^2 + b^2) u - F^2."""
    a, b = 1.0 - w * w, C * w
    return 0.5625 * G * G, 1.5 * G * a, a * a + b * b, -F * F


def closed_form_residual(w, A):
    """F(u, w) = u [(1 - w^2 + 0.75 g u)^2 + (c w)^2] - F^2 and its partial derivatives in w and A."""
    w, A = np.asarray(w, float), np.asarray(A, float)
    u = A * A
    a = 1.0 - w * w + 0.75 * G * u
    b = C * w
    Fv = u * (a * a + b * b) - F * F
    dF_du = a * a + b * b + 1.5 * G * u * a
    dF_dw = u * (2.0 * a * (-2.0 * w) + 2.0 * b * C)
    return Fv, dF_dw, 2.0 * A * dF_du


def closed_form_amplitudes(w):
    """All real positive amplitudes A at frequency w (1 or 3), ascending."""
    r = np.roots(_cubic(float(w)))
    # near a fold the two merging roots come out with an imaginary part ~ sqrt(eps): keep them
    u = np.sort(r[(np.abs(r.imag) < 1e-6 * np.maximum(1.0, np.abs(r))) & (r.real > 0)].real)
    return np.sqrt(u)


def closed_form_error(w, A):
    """Error of branch points (w, A) against the closed form.

    Returns ``(rel_A, rel_dist, rel_eq)`` arrays:
    ``rel_A``  |A - A_ref| / A_ref with A_ref the nearest exact amplitude at the same w
               (ill-conditioned right at a fold, where two roots merge: an error
               eps in the equation moves A by ~sqrt(eps) there);
    ``rel_dist`` the first-order distance from (w, A) to the exact curve,
               |F| / |grad F|, divided by A (well conditioned everywhere);
    ``rel_eq`` |F| / F^2, the relative residual of the equation.
    """
    w, A = np.atleast_1d(np.asarray(w, float)), np.atleast_1d(np.asarray(A, float))
    Fv, Fw, FA = closed_form_residual(w, A)
    rel_dist = np.abs(Fv) / np.hypot(Fw, FA) / A
    rel_A = np.array([np.min(np.abs(ai - closed_form_amplitudes(wi)) / closed_form_amplitudes(wi))
                      for wi, ai in zip(w, A)])
    return rel_A, rel_dist, np.abs(Fv) / (F * F)


def closed_form_folds(w_lo=0.5, w_hi=3.0, n=5001):
    """Exact folds (w, A) of the H = 1 curve in [w_lo, w_hi]: zeros of the cubic's discriminant."""
    from scipy.optimize import brentq

    def disc(w):
        a, b, c, d = _cubic(w)
        return 18 * a * b * c * d - 4 * b ** 3 * d + b * b * c * c - 4 * a * c ** 3 - 27 * a * a * d * d

    ws = np.linspace(w_lo, w_hi, n)
    ds = np.array([disc(v) for v in ws])
    out = []
    for i in np.nonzero(np.sign(ds[:-1]) * np.sign(ds[1:]) < 0)[0]:
        wf = brentq(disc, ws[i], ws[i + 1], xtol=1e-15, rtol=4 * np.finfo(float).eps)
        r = np.sort(np.roots(_cubic(wf)).real)  # at a fold two of the three real roots coincide
        k = int(np.argmin(np.diff(r)))
        out.append((wf, float(np.sqrt(0.5 * (r[k] + r[k + 1])))))
    return out


# ----------------------------------------------------------------- harmonic balance (any H)
class HB:
    """Harmonic balance of the Duffing oscillator in force form, hbcont coefficient ordering."""

    def __init__(self, H: int, samples: int | None = None):
        self.H = int(H)
        self.nb = 2 * self.H + 1
        N = samples or max(32, 4 * self.nb)
        th = 2.0 * np.pi * np.arange(N) / N
        E = np.ones((N, self.nb))
        P = np.full((self.nb, N), 1.0 / N)
        for k in range(1, self.H + 1):
            E[:, 2 * k - 1], E[:, 2 * k] = np.cos(k * th), np.sin(k * th)
            P[2 * k - 1], P[2 * k] = 2.0 / N * np.cos(k * th), 2.0 / N * np.sin(k * th)
        self.E, self.P = E, P
        self.rhs = np.zeros(self.nb)
        if self.H >= 1:
            self.rhs[1] = F

    def linear(self, w):
        L = np.zeros((self.nb, self.nb))
        L[0, 0] = 1.0
        for k in range(1, self.H + 1):
            s, d = 1.0 - (k * w) ** 2, C * k * w
            i, j = 2 * k - 1, 2 * k
            L[i, i] = L[j, j] = s
            L[i, j], L[j, i] = d, -d
        return L

    def residual(self, c, w):
        c = np.asarray(c, float)
        xt = self.E @ c
        return self.linear(w) @ c + self.P @ (G * xt ** 3) - self.rhs

    def jacobian(self, c, w):
        xt = self.E @ np.asarray(c, float)
        return self.linear(w) + self.P @ ((3.0 * G * xt * xt)[:, None] * self.E)

    def relative_residual(self, c, w):
        """|R|_inf / F: the force-balance error of a point as a fraction of the forcing."""
        return float(np.max(np.abs(self.residual(c, w)))) / F

    def pad(self, c):
        """Coefficients of a lower-H solution padded with zeros to this H."""
        out = np.zeros(self.nb)
        c = np.asarray(c, float)[: self.nb]
        out[: c.size] = c
        return out


def amplitude(c):
    c = np.asarray(c, float)
    return float(np.hypot(c[1], c[2]))


def hb_solve(H, w, c0, tol=1e-13, max_iter=50):
    """Newton at fixed w from c0 (padded to H); returns the converged coefficients or raises."""
    hb = HB(H)
    c = hb.pad(c0)
    for _ in range(max_iter):
        r = hb.residual(c, w)
        dc = np.linalg.solve(hb.jacobian(c, w), -r)
        c = c + dc
        if np.max(np.abs(dc)) <= tol * max(1.0, np.max(np.abs(c))):
            return c
    raise RuntimeError(f"reference Newton did not converge at w = {w}")


def hb_fold(H, c0, w0, tol=1e-13, max_iter=60):
    """Fold (c, w) of the H-harmonic curve near (c0, w0) by Newton on the Moore-Spence system.

    Unknowns (c, w, phi): R(c, w) = 0, J(c, w) phi = 0, l . phi = 1, with l the
    null vector at the start.  The Jacobian of the J phi block is taken by
    central differences in (c, w) (the system is small).
    """
    hb = HB(H)
    nb = hb.nb
    c = hb.pad(c0)
    w = float(w0)
    phi = np.linalg.svd(hb.jacobian(c, w))[2][-1]
    lvec = phi / np.dot(phi, phi)
    z = np.concatenate([c, [w], phi])

    def fun(z):
        c, w, phi = z[:nb], z[nb], z[nb + 1:]
        return np.concatenate([hb.residual(c, w), hb.jacobian(c, w) @ phi, [lvec @ phi - 1.0]])

    z = _fd_newton(fun, z, tol, max_iter, z.size)
    if z is not None:
        return z[:nb], float(z[nb])
    raise RuntimeError("reference fold Newton did not converge")


def closed_form_peak():
    """(w, A) of the largest amplitude of the exact H = 1 curve.

    dA = 0 along F(u, w) = 0 needs dF/dw = 0: 1 - w^2 + 0.75 g u = c^2 / 2, so
    u = F^2 / (c^4/4 + c^2 w^2), and w solves w^2 = 1 + 0.75 g u(w) - c^2/2.
    (The peak lies just past the upper fold, on the unstable middle branch.)
    """
    from scipy.optimize import brentq

    def u(w):
        return F * F / (C ** 4 / 4 + C * C * w * w)

    w = brentq(lambda w: w * w - 1.0 - 0.75 * G * u(w) + C * C / 2, 1.0, 10.0, xtol=1e-15,
               rtol=4 * np.finfo(float).eps)
    return w, float(np.sqrt(u(w)))


def _dlinear_dw(hb, w):
    D = np.zeros((hb.nb, hb.nb))
    for k in range(1, hb.H + 1):
        i, j = 2 * k - 1, 2 * k
        D[i, i] = D[j, j] = -2.0 * k * k * w
        D[i, j], D[j, i] = C * k, -C * k
    return D


def hb_peak(H, c0, w0, tol=1e-13, max_iter=60):
    """Largest amplitude A = |(a1, b1)| on the H-harmonic curve near (c0, w0).

    At the peak the curve's tangent t = (t_c, t_w) (null vector of [J_c, J_w])
    has no amplitude component: unknowns (c, w, t) with R(c, w) = 0,
    [J_c, J_w] t = 0, l . t = 1 and grad A . t_c = 0 - regular at the nearby fold,
    unlike dA/dw = 0.  Newton with a central-difference Jacobian from a branch
    point near the top (e.g. its largest amplitude).
    """
    hb = HB(H)
    nb = hb.nb
    c = hb.pad(c0)
    w = float(w0)

    def full_jac(c, w):
        return np.column_stack([hb.jacobian(c, w), _dlinear_dw(hb, w) @ c])

    t = np.linalg.svd(full_jac(c, w))[2][-1]
    lvec = t / np.dot(t, t)
    z = np.concatenate([c, [w], t])

    def fun(z):
        c, w, t = z[:nb], z[nb], z[nb + 1:]
        a = np.hypot(c[1], c[2])
        return np.concatenate([hb.residual(c, w), full_jac(c, w) @ t, [lvec @ t - 1.0],
                               [(c[1] * t[1] + c[2] * t[2]) / a]])

    z = _fd_newton(fun, z, tol, max_iter, nb + 1)
    if z is not None:
        return z[:nb], float(z[nb])
    raise RuntimeError("reference peak Newton did not converge")
