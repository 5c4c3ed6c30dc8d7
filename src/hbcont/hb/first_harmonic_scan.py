"""Every first-harmonic solution of the paper's closed form at one frequency: an amplitude scan.

For a trial amplitude D the closed form (eq. 25) is linear in X, so the solutions are the roots
of ``g(D) = |f(D, Omega)^{-1} F(Omega)| - D`` (:func:`consistency`), found on a log grid of D
(:func:`all_solutions`).
"""
from __future__ import annotations

import numpy as np

from ..solvers.scan import scan_roots

#: the 2x2 matrices of eq. (23): I1 = diag(-1, 1), I2 the exchange
I1 = np.array([[-1.0, 0.0], [0.0, 1.0]])
I2 = np.array([[0.0, 1.0], [1.0, 0.0]])


def consistency(fh, D, Omega):
    """``g(D) = |f(D, Omega)^{-1} F(Omega)| - D`` for an array of amplitudes D.

    For a trial amplitude D eq. (25) is linear in X; the solutions of the
    first-harmonic problem are exactly the roots of g.  Vectorised over D.

    Parameters
    ----------
    fh : PaperFirstHarmonic
    D : (nd,) array_like
        Trial amplitudes Delta1 > 0.
    Omega : float
        Nondimensional encounter frequency omega_e / Omega0.

    Returns
    -------
    (g, X)
        g (nd,) and the solutions X (nd, 2) of the linear problem at each D.
    """
    m, lq, lp = fh.model, fh.lam_q, fh.lam_p
    D = np.asarray(D, dtype=float)
    Ainv, _ = fh._A_inv(Omega)
    Sa = np.einsum("n,nij->ij", m.Wc * fh._gW * lq, Ainv)
    Sb = np.einsum("n,nij->ij", m.Wc * fh._gW * 2.0 * m.eta * Omega ** m.p * lp, Ainv)
    Fn, _ = fh._F_n(Omega)
    F = np.einsum("n,nij,nj->i", m.Wc, Ainv, Fn)
    kq = D ** (m.q - 1.0)
    kp = D ** (m.p - 1.0)
    cq = lq * kq * Omega ** -2
    cp = 2 * m.eta * Omega ** (m.p - 2) * lp * kp
    f = ((Sa @ I1)[None] * kq[:, None, None] + (Sb @ I2)[None] * kp[:, None, None]
         + I1[None] - cq[:, None, None] * I1[None] - cp[:, None, None] * I2[None])
    X = np.linalg.solve(f, np.broadcast_to(F, (D.size, 2))[..., None])[..., 0]
    return np.hypot(X[:, 0], X[:, 1]) - D, X

def all_solutions(fh, Omega, d_min: float = 1e-10, d_max: float = 1e3, per_decade: int = 100):
    """Every first-harmonic solution at ``Omega`` with d_min <= Delta1 <= d_max.

    Roots of :func:`consistency` bracketed on a log grid (with the pair
    detection of :func:`hbcont.solvers.scan.scan_roots`) and refined by
    Brent's method; an independent way to count solutions (and so to check
    folds) at H = 1.

    Parameters
    ----------
    fh : PaperFirstHarmonic
    Omega : float
        Nondimensional encounter frequency omega_e / Omega0.
    d_min, d_max : float
        The amplitude window (defaults 1e-10 and 1e3, in units of a).
    per_decade : int
        Grid points per decade of amplitude (default 100).

    Returns
    -------
    list of (2,) arrays
        The solutions X, sorted by amplitude.
    """
    grid = np.logspace(np.log10(d_min), np.log10(d_max), int(per_decade * np.log10(d_max / d_min)) + 1)
    g, _ = consistency(fh, grid, Omega)
    roots = scan_roots(lambda d: consistency(fh, np.array([d]), Omega)[0][0], grid, g)
    return [consistency(fh, np.array([D]), Omega)[1][0] for D in roots]
