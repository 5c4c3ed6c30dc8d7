"""What the MDOF equations of motion need from element laws beyond f(u): kinks and the Jenkins state.

* Kinks: a law with breakpoints b (a gap at u = g, a power law at 0) makes the vector field
  non-smooth where ``c^T y = b`` (or ``c^T y' = b``); the integrator stops there
  (:func:`hbcont.timedomain.integrate.integrate`, rows g and offsets b).
* The Jenkins element (:class:`hbcont.models.laws.Jenkins`) has memory: its force f is a
  state, ``f' = k u'`` while it sticks and 0 while it slips (``|f| = F_s`` and ``f u' > 0``).
  Its kinks are the velocity reversals ``u' = 0`` (slip -> stick) and ``f = +-F_s``
  (stick -> slip).
"""
from __future__ import annotations

import numpy as np

from ..options import HBOptions

#: a Jenkins element counts as slipping when |f| >= (1 - SLIP_TOL) F_s (and f moves outward)
SLIP_TOL = 1e-9


def law_kinks(elements, n: int, size: int):
    """Rows g and offsets b of the breakpoints of the memoryless element laws.

    Parameters
    ----------
    elements : sequence of Element
        The model's elements (Jenkins elements are skipped: :class:`JenkinsStates`).
    n : int
        DOFs (the state is ``[y, y', ...]``).
    size : int
        State size.

    Returns
    -------
    (G, b)
        (k, size) and (k,) arrays, each (row, offset) once.
    """
    rows, offsets = [], []
    for e in elements:
        if e.law.quadrature == "hysteretic":
            continue
        sl = slice(0, n) if e.on == "displacement" else slice(n, 2 * n)
        for point in e.law.breakpoints:
            g = np.zeros(size)
            g[sl] = e.direction
            if not any(np.array_equal(g, r) and point == o for r, o in zip(rows, offsets)):
                rows.append(g)
                offsets.append(float(point))
    return np.array(rows, dtype=float).reshape(len(rows), size), np.array(offsets, dtype=float)


class JenkinsStates:
    """The force states of the Jenkins elements of a model (the last entries of the MDOF state).

    Parameters
    ----------
    elements : sequence of Element
        The model's elements; those with ``law.quadrature == "hysteretic"`` get a state.
    n : int
        DOFs.
    Minv : (n, n) array
        M^-1 (the forces act on the accelerations through ``M^-1 c``).
    """

    def __init__(self, elements, n: int, Minv):
        self.elements = tuple(e for e in elements if e.law.quadrature == "hysteretic")
        self.count = len(self.elements)
        self.n = n
        self.D = np.array([e.direction for e in self.elements], dtype=float).reshape(self.count, n)
        self.B = Minv @ self.D.T
        self.k = np.array([e.law.stiffness for e in self.elements], dtype=float)[:, None]
        self.limit = np.array([e.law.limit for e in self.elements], dtype=float)[:, None]

    def rate(self, f, v):
        """df/dt: k u' while stuck, 0 while slipping.

        Parameters
        ----------
        f : (count, k) array
            The forces.
        v : (n, k) array
            The velocities y'.

        Returns
        -------
        (count, k) array
        """
        du = self.D @ v
        slipping = (np.abs(f) >= (1.0 - SLIP_TOL) * self.limit) & (f * du > 0.0)
        return np.where(slipping, 0.0, self.k * du)

    def kinks(self, size: int):
        """Rows and offsets of the switching surfaces: u' = 0, f = F_s, f = -F_s per element.

        Parameters
        ----------
        size : int
            State size (the forces are the last ``count`` entries).

        Returns
        -------
        (G, b)
            (3 count, size) and (3 count,) arrays.
        """
        rows, offsets = [], []
        for j in range(self.count):
            g = np.zeros(size)
            g[self.n:2 * self.n] = self.D[j]
            e = np.zeros(size)
            e[size - self.count + j] = 1.0
            rows += [g, e, e]
            offsets += [0.0, float(self.limit[j, 0]), -float(self.limit[j, 0])]
        return np.array(rows, dtype=float).reshape(len(rows), size), np.array(offsets, dtype=float)

    def initial(self, residual, x, Omega, coordinates) -> np.ndarray:
        """The forces at theta = 0 on the harmonic-balance orbit x.

        The element coordinate's harmonics (``residual.to_harmonics``) are sampled on the
        hysteresis grid of the default :class:`~hbcont.options.HBOptions` and the law marched
        around the period (as the harmonic balance does).

        Parameters
        ----------
        residual : MDOFHarmonicBalance or System
            Anything with ``to_harmonics(x, Omega)`` and ``harmonics``.
        x : array
            Its solution.
        Omega : float
            Forcing frequency.
        coordinates : (m, n) array
            The element directions (rows of ``to_harmonics``), :meth:`MDOFModel.coordinates`.

        Returns
        -------
        (count,) array
        """
        U, _ = residual.to_harmonics(x, Omega)
        N = HBOptions().hysteresis_samples_for(residual.harmonics)
        phase = np.exp(1j * np.outer(2.0 * np.pi * np.arange(N) / N, np.arange(U.shape[1])))
        out = []
        for e in self.elements:
            j = next(i for i, c in enumerate(coordinates) if np.array_equal(c, np.asarray(e.direction, dtype=float)))
            out.append(e.law.march(np.real(phase @ U[j]))[0][0])
        return np.array(out, dtype=float)
