"""Locating a stability change between two points of a branch.

* :func:`locate_on_chord` — regula falsi (Illinois) on a multiplier test function
  along the chord between two harmonic-balance points, each trial point corrected onto
  the branch: how :func:`hbcont.stability.branch.branch_stability` places period
  doublings, Neimark–Sacker and branch points (to ``StabilityOptions.locate_tol``).
* :func:`locate_stability_change` — bisection in Omega on shooting's largest |mu| - 1
  (the exact periodic orbit's multipliers): the independent cross-check.
"""
from __future__ import annotations

import time

import numpy as np

from ..checks import check, positive, real
from ..continuation.folds import correct_on_chord
from ..options import NewtonOptions, ShootingOptions
from ..solvers.bracket import falsi_point, illinois_update
from ..solvers.newton import newton
from .classify import crossing_kind, test_value
from .multipliers import point_multipliers
from .exact_orbit import shooting


def locate_on_chord(system, ya, yb, kind, options, copts, mu_a, mu_b):
    """Regula falsi (Illinois variant) on the test function along the chord ya -> yb of a branch.

    Each trial point is corrected onto the branch on the hyperplane orthogonal to the chord
    (:func:`hbcont.continuation.folds.correct_on_chord`) and its multipliers computed by
    :func:`~hbcont.stability.multipliers.point_multipliers`; the test function is
    :func:`~hbcont.stability.classify.test_value` of ``kind``.

    Parameters
    ----------
    system : System
    ya, yb : (n+1,) arrays
        The two branch points (x, lam) between which the stability changes.
    kind : str
        The crossing's kind (:func:`~hbcont.stability.classify.change_kind`).
    options : StabilityOptions
        ``locate_tol``, ``locate_max_iter``, ``test_real_tol``.
    copts : ContinuationOptions
        The corrector's ``xtol``, ``x_floor`` and ``max_iter``.
    mu_a, mu_b : arrays
        The multipliers already known at the two ends.

    Returns
    -------
    (y, status, precision)
        The located point, "located" or "bracketed", and the final bracket in the chord parameter.
    """
    def test(s):
        y, _, _ = correct_on_chord(system, ya, yb - ya, s, tol=copts.xtol, x_floor=copts.x_floor,
                                   max_iter=2 * copts.max_iter)
        mu = point_multipliers(system, y[:-1], y[-1], options)
        if mu.size and np.all(np.isnan(mu)):
            raise FloatingPointError(f"the multipliers at the trial point Omega = {y[-1]:.8g} cannot be computed "
                                     "(a variational system that is not finite)")
        return test_value(mu, kind, options.test_real_tol), y

    a, b = 0.0, 1.0
    fa, y_a = test_value(mu_a, kind, options.test_real_tol), ya
    fb, y_b = test_value(mu_b, kind, options.test_real_tol), yb
    if fa * fb > 0:
        return (y_a if abs(fa) < abs(fb) else y_b), "bracketed", 1.0
    side = 0
    y = y_a
    for _ in range(options.locate_max_iter):
        s = falsi_point(a, fa, b, fb)
        fs, y = test(s)
        if fs == 0.0:
            return y, "located", 0.0
        a, fa, b, fb, side = illinois_update(a, fa, b, fb, s, fs, side)
        if abs(b - a) <= options.locate_tol:
            return y, "located", abs(b - a)
    return y, "bracketed", abs(b - a)


def _hb_at(system, x_a, omega_a, x_b, omega_b, omega, newton_options):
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
    between the two points, so the segment must not contain a fold): the
    independent cross-check of :func:`locate_on_chord`.

    Parameters
    ----------
    system : System or harmonic-balance residual
        As for :func:`~hbcont.stability.exact_orbit.shooting`.
    omega_a, omega_b : float
        The two frequencies (different).
    x_a, x_b : arrays
        The harmonic-balance solutions there.
    options : ShootingOptions
        Shooting settings (default ``ShootingOptions()``).
    omega_tol : float
        Bracket width at which the bisection stops (default 1e-6).
    newton_options : NewtonOptions, optional
        Newton of the trial points.

    Returns
    -------
    dict
        ``omega`` (midpoint of the final bracket), ``bracket``
        (Omega_lo, Omega_hi), ``status`` ("located" when the bracket is below
        ``omega_tol``, "no-sign-change", "newton-failed" or "shooting-failed"),
        ``kind`` (:func:`crossing_kind` on the unstable side), ``multipliers``
        (of the unstable side), ``evaluations`` and ``runtime`` [s].

    Raises
    ------
    InputError
        Non-finite or equal frequencies, or ``omega_tol <= 0``.
    """
    real("omega_a", omega_a, "use a finite frequency")
    real("omega_b", omega_b, "use a finite frequency")
    check("omega_b", omega_b, omega_a != omega_b, "use two different frequencies omega_a, omega_b")
    positive("omega_tol", omega_tol)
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


__all__ = ["locate_on_chord", "locate_stability_change"]
