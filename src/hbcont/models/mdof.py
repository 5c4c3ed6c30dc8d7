"""Generic MDOF systems with nonlinear elements, and the bundled benchmarks.

    M y'' + C y' + K y + sum_e c_e f_e(c_e^T y or c_e^T y') = Re(f e^{i Omega t})

``c_e`` selects what element e acts on: ``c = e_i`` grounds it at DOF i,
``c = e_i - e_j`` puts it between DOFs i and j.  K must be nonsingular (no
rigid-body modes): the harmonic balance condenses onto the element
coordinates with the receptance (K - w^2 M + i w C)^-1 at every harmonic,
including w = 0.  The ship model, whose equipment floats on the isolator, has
its own condensed residual (:mod:`hbcont.hb.ship_residual`).

Time is the physical time here: Omega is the forcing frequency itself
(design.md section 4.2b).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from .nonlinear import Cubic, PowerLaw


@dataclass(frozen=True)
class Element:
    """A nonlinear force law acting on ``c^T y`` (``on="displacement"``) or ``c^T y'``."""

    law: object
    direction: tuple
    on: str = "displacement"

    def __post_init__(self):
        if self.on not in ("displacement", "velocity"):
            raise InputError("element.on", self.on, 'use "displacement" or "velocity"')


@dataclass(frozen=True)
class MDOFModel:
    """Mass, damping and stiffness matrices, nonlinear elements and forcing amplitude."""

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    elements: tuple
    force: np.ndarray
    name: str = "mdof"
    dof_names: tuple = field(default=())

    def __post_init__(self):
        M, C, K = (np.atleast_2d(np.asarray(a, dtype=float)) for a in (self.M, self.C, self.K))
        n = M.shape[0]
        for label, A in (("M", M), ("C", C), ("K", K)):
            if A.shape != (n, n) or not np.all(np.isfinite(A)):
                raise InputError(label, A.shape, f"use a finite {n}x{n} matrix")
        if np.linalg.matrix_rank(K) < n:
            raise InputError("K", "singular", "the stiffness matrix must be nonsingular (no rigid-body modes)")
        f = np.atleast_1d(np.asarray(self.force, dtype=complex))
        if f.shape != (n,):
            raise InputError("force", f.shape, f"use a vector of length {n}")
        for e in self.elements:
            if len(e.direction) != n:
                raise InputError("element.direction", e.direction, f"use a vector of length {n}")
        object.__setattr__(self, "M", M)
        object.__setattr__(self, "C", C)
        object.__setattr__(self, "K", K)
        object.__setattr__(self, "force", f)

    @property
    def ndof(self) -> int:
        return self.M.shape[0]

    def coordinates(self):
        """Distinct element directions (rows of C^T) and, per direction, its elements."""
        dirs, groups = [], []
        for e in self.elements:
            d = tuple(float(v) for v in e.direction)
            if d not in dirs:
                dirs.append(d)
                groups.append([])
            groups[dirs.index(d)].append(e)
        return np.array(dirs, dtype=float).reshape(len(dirs), self.ndof), groups


def duffing(mass=1.0, damping=0.04, stiffness=1.0, cubic=1.0, force=0.3) -> MDOFModel:
    """m x'' + c x' + k x + k3 x^3 = F cos(Omega t)."""
    return MDOFModel(M=[[mass]], C=[[damping]], K=[[stiffness]], elements=(Element(Cubic(cubic), (1.0,)),),
                     force=np.array([force]), name="duffing", dof_names=("x",))


def two_dof(m1=1.0, m2=1.0, c1=0.02, c2=0.02, k1=1.0, k2=1.0, k3=0.5, force=(0.1, 0.0)) -> MDOFModel:
    """Two masses in a chain to ground, a cubic spring k3 x1^3 from mass 1 to ground.

    The classical benchmark of NLvib's examples: M = diag(m1, m2),
    K = [[k1 + k2, -k2], [-k2, k2]], C likewise with c1, c2.
    """
    M = np.diag([m1, m2])
    K = np.array([[k1 + k2, -k2], [-k2, k2]])
    C = np.array([[c1 + c2, -c2], [-c2, c2]])
    return MDOFModel(M=M, C=C, K=K, elements=(Element(Cubic(k3), (1.0, 0.0)),), force=np.array(force),
                     name="two-dof", dof_names=("x1", "x2"))


def power_law_oscillator(mass=1.0, damping=0.02, stiffness=1.0, k_nl=1.0, q=2.0, c_nl=0.0, p=1.0,
                         force=0.1) -> MDOFModel:
    """1-DOF oscillator with power-law spring and damper: the isolator law on a rigid base."""
    elements = [Element(PowerLaw(k_nl, q), (1.0,))]
    if c_nl:
        elements.append(Element(PowerLaw(c_nl, p), (1.0,), on="velocity"))
    return MDOFModel(M=[[mass]], C=[[damping]], K=[[stiffness]], elements=tuple(elements), force=np.array([force]),
                     name="power-law", dof_names=("x",))
