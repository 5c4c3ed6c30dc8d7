"""The fresh starts of an MDOF residual beyond the linear response: the stiffened linear response, an amplitude scan, a force ramp.

The linear response ignores the elements; where an element is stiff at small amplitude (a
stuck Jenkins element, a closed contact, a linear spring written as a law) the response with
every element replaced by its slope at u = 0 is the better start (:func:`stiffened_start`).

For a trial amplitude A of ``x = A cos(theta)`` at the forcing harmonic the first harmonic of the
element force is N(A) A (a describing function, computed by the residual's quadratures), so the
condensed first-harmonic equation is linear in U: ``U = u_f / (1 + G_n N(A))``; the solutions are
the roots of ``|U(A)| - A`` on a log grid of A (:func:`hbcont.solvers.scan.scan_roots`).
"""
from __future__ import annotations

import numpy as np

from ..options import NewtonOptions
from ..solvers.newton import newton
from ..solvers.scan import scan_roots


def amplitude_scan_starts(residual, Omega):
    """Every first-harmonic solution of a one-coordinate residual at Omega (a generator).

    Parameters
    ----------
    residual : MDOFHarmonicBalance
        Its grid is ``options.scan_per_decade`` points per decade over ``options.scan_decades``
        decades, a third of them below the linear response.
    Omega : float
        Forcing frequency.

    Yields
    ------
    (2H+1,) array
        Each solution lifted to the residual's unknowns (the forcing harmonic only).
    """

    if residual.m != 1 or residual.harmonics < 1:
        return
    G, _, e, _, _ = residual.linear.at(Omega)
    n = residual.period
    uf = complex(e[2 * n - 1], -e[2 * n])
    if uf == 0:
        return
    per_decade, decades = residual.options.scan_per_decade, residual.options.scan_decades
    amps = abs(uf) * np.logspace(-decades / 3, 2 * decades / 3, int(per_decade * decades) + 1)
    g1 = G[n, 0, 0]
    b = residual.basis

    def responses(A):
        """U(A) for an array of amplitudes: the force of x = A cos(theta), all at once where possible."""
        A = np.atleast_1d(np.asarray(A, dtype=float))
        X = np.zeros((residual.nb, A.size))
        X[2 * n - 1] = A
        F = np.zeros((residual.nb, A.size))
        disp, vel = residual.elements[0]
        for q in disp:
            F += q.evaluate_columns(X)
        for q in vel:
            F += q.evaluate_columns(Omega / n * (b.D @ X))
        with np.errstate(divide="ignore", invalid="ignore"):
            N = (F[2 * n - 1] - 1j * F[2 * n]) / A
            return uf / (1.0 + g1 * N)

    values = np.abs(responses(amps)) - amps
    for A in scan_roots(lambda A: float(abs(responses(A)[0]) - A), amps, values):
        U = responses(A)[0]
        x = np.zeros(residual.n_unknowns)
        x[2 * n - 1], x[2 * n] = U.real, -U.imag
        yield x


def stiffened_start(residual, Omega):
    """The forced response with every element replaced by its slope at u = 0, or None when no slope is nonzero.

    At the forcing harmonic ``(I + G_n diag(k_j + i w c_j)) U = u_f`` (k_j, c_j the summed
    slopes at zero of the displacement and velocity laws on coordinate j, w = Omega).
    Unbounded slopes (exponents below 1) are left out.

    Parameters
    ----------
    residual : MDOFHarmonicBalance
    Omega : float
        Forcing frequency.

    Returns
    -------
    (m (2H+1),) array or None
    """
    def slope(quads):
        values = [float(q.pointwise_derivative(np.zeros(1))[0]) for q in quads]
        return sum(v for v in values if np.isfinite(v))

    kd = np.array([slope(d) for d, _ in residual.elements])
    kv = np.array([slope(v) for _, v in residual.elements])
    n = residual.period
    if not (np.any(kd) or np.any(kv)) or residual.harmonics < n:
        return None
    G, _, e, _, _ = residual.linear.at(Omega)
    idx = np.arange(residual.m) * residual.nb
    uf = e[idx + 2 * n - 1] - 1j * e[idx + 2 * n]
    U = np.linalg.solve(np.eye(residual.m) + G[n] * (kd + 1j * Omega * kv)[None, :], uf)
    x = np.zeros(residual.n_unknowns)
    x[idx + 2 * n - 1], x[idx + 2 * n] = U.real, -U.imag
    return x


def force_ramp_starts(residual, Omega):
    """The solution at Omega reached by ramping the force up from a small fraction (a homotopy; a generator).

    Solves ``R(x) + (1 - s) e = 0`` (``R = x - e + G F(x)``, e the linear response, so the
    force is ``s f``) by Newton for ``s = s_0, s_0 g, s_0 g^2, ... , 1``, each solve started
    from the previous solution scaled by the ratio of the fractions; a failed solve takes
    ``g <- sqrt(g)`` from the last solution, and the ramp gives up below
    ``options.ramp_min_growth``.  At ``s_0 = options.ramp_first`` the response is nearly linear
    (a closed gap, a stuck friction element: the stiffened start), which is what makes a start
    far inside a strongly nonlinear regime reachable.  Assumes no fold in s at this Omega.

    Parameters
    ----------
    residual : MDOFHarmonicBalance
    Omega : float
        Forcing frequency.

    Yields
    -------
    (m (2H+1),) array
        The converged solution of the full force; nothing when the ramp gave up.
    """
    o = residual.options
    e = residual.initial_guess(Omega)
    if not np.any(e):
        return
    stiff = stiffened_start(residual, Omega)
    s, g = o.ramp_first, o.ramp_growth
    x, s_ok, x_ok = s * (e if stiff is None else stiff), None, None
    while g >= o.ramp_min_growth:
        fraction = s
        sol = newton(lambda z: _shifted(residual.linearize(z, Omega, False), (1.0 - fraction) * e), x, NewtonOptions())
        if sol.converged:
            if s == 1.0:
                yield sol.x
                return
            s_ok, x_ok = s, sol.x
        elif s_ok is None:
            return
        else:
            g = np.sqrt(g)
        s = min(1.0, s_ok * g)
        x = x_ok * (s / s_ok)


def _shifted(linearization, shift):
    """``(R + shift, J)`` of a ``(R, J, dR)`` linearization."""
    r, J, _ = linearization
    return r + shift, J
