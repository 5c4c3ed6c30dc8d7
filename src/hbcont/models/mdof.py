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
    """A nonlinear force law acting on ``c^T y`` (``on="displacement"``) or ``c^T y'``.

    Attributes
    ----------
    law : ForceLaw
        The scalar law f(u) (:mod:`hbcont.models.nonlinear`).
    direction : tuple of float
        The vector c (length ndof): ``e_i`` grounds the element at DOF i,
        ``e_i - e_j`` puts it between DOFs i and j; the force ``c f(u)`` acts back
        along c.
    on : {"displacement", "velocity"}
        Whether u is ``c^T y`` (a spring) or ``c^T y'`` (a damper).

    Raises
    ------
    InputError
        For another value of ``on``.
    """

    law: object
    direction: tuple
    on: str = "displacement"

    def __post_init__(self):
        if self.on not in ("displacement", "velocity"):
            raise InputError("element.on", self.on, 'use "displacement" or "velocity"')


@dataclass(frozen=True)
class MDOFModel:
    """Mass, damping and stiffness matrices, nonlinear elements and forcing amplitude.

    The equations of motion are
    ``M y'' + C y' + K y + sum_e c_e f_e(u_e) = Re(force e^{i Omega t})`` in the
    model's own (physical) units, Omega the forcing frequency itself.

    Attributes
    ----------
    M, C, K : (n, n) arrays
        Mass, viscous damping and stiffness matrices (finite; K nonsingular).
    elements : tuple of Element
        The nonlinear elements.
    force : (n,) complex array
        Complex forcing amplitude per DOF.
    name : str
        Model name stored with branches (``"duffing"``, ``"two-dof"``, ...).
    dof_names : tuple of str
        Names of the DOFs (optional).
    outputs : (k, n) array, optional
        Rows o with ``o^T y`` a DOF whose amplitude a branch stores (``analysis.outputs``;
        for a reduced model the rows of the reduction basis, so the outputs are physical DOFs).
    output_names : tuple of str
        Their names (``amplitude_<name>``, ``peak_<name>`` on a branch).

    Raises
    ------
    InputError
        A matrix that is not finite n x n, a singular K (rigid-body modes), a
        force or element direction of the wrong length.
    """

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    elements: tuple
    force: np.ndarray
    name: str = "mdof"
    dof_names: tuple = field(default=())
    outputs: np.ndarray = field(default=None, repr=False)
    output_names: tuple = field(default=())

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
        O = np.zeros((0, n)) if self.outputs is None else np.atleast_2d(np.asarray(self.outputs, dtype=float))
        if O.shape[1:] != (n,) or O.shape[0] != len(self.output_names):
            raise InputError("outputs", O.shape, f"use one row of length {n} per output name")
        object.__setattr__(self, "outputs", O)

    @property
    def ndof(self) -> int:
        """Number of degrees of freedom n."""
        return self.M.shape[0]

    def coordinates(self):
        """Distinct element directions (rows of C_d) and, per direction, its elements.

        Returns
        -------
        (dirs, groups)
            ``dirs`` is an (m, ndof) array of the distinct directions in first-seen
            order (the element coordinates ``u = C_d y`` that the harmonic balance
            solves for); ``groups[j]`` lists the elements acting along ``dirs[j]``.
        """
        dirs, groups = [], []
        for e in self.elements:
            d = tuple(float(v) for v in e.direction)
            if d not in dirs:
                dirs.append(d)
                groups.append([])
            groups[dirs.index(d)].append(e)
        return np.array(dirs, dtype=float).reshape(len(dirs), self.ndof), groups


def duffing(mass=1.0, damping=0.04, stiffness=1.0, cubic=1.0, force=0.3) -> MDOFModel:
    """The Duffing oscillator ``m x'' + c x' + k x + k3 x^3 = F cos(Omega t)``.

    Parameters
    ----------
    mass, damping, stiffness : float
        m, c and k (defaults 1, 0.04, 1: damping ratio 0.02).
    cubic : float
        k3 of the cubic spring (default 1; negative softens).
    force : float
        Forcing amplitude F (default 0.3).

    Returns
    -------
    MDOFModel
        One DOF ``"x"`` with a grounded :class:`~hbcont.models.nonlinear.Cubic` element.

    Examples
    --------
    >>> from hbcont.models.mdof import duffing
    >>> m = duffing(damping=0.1)
    >>> m.ndof, m.name, m.C
    (1, 'duffing', array([[0.1]]))
    """
    return MDOFModel(M=[[mass]], C=[[damping]], K=[[stiffness]], elements=(Element(Cubic(cubic), (1.0,)),),
                     force=np.array([force]), name="duffing", dof_names=("x",))


def two_dof(m1=1.0, m2=1.0, c1=0.02, c2=0.02, k1=1.0, k2=1.0, k3=0.5, force=(0.1, 0.0)) -> MDOFModel:
    """Two masses in a chain to ground, a cubic spring k3 x1^3 from mass 1 to ground.

    The classical benchmark of NLvib's examples: M = diag(m1, m2),
    K = [[k1 + k2, -k2], [-k2, k2]], C likewise with c1, c2.

    Parameters
    ----------
    m1, m2 : float
        Masses (default 1).
    c1, c2 : float
        Dampers mass 1 to ground and between the masses (default 0.02).
    k1, k2 : float
        Springs mass 1 to ground and between the masses (default 1).
    k3 : float
        Cubic spring coefficient (default 0.5).
    force : (2,) sequence
        Forcing amplitudes on mass 1 and mass 2 (default (0.1, 0.0)).

    Returns
    -------
    MDOFModel
        DOFs ``("x1", "x2")``, one element coordinate (x1).

    Examples
    --------
    >>> from hbcont.models.mdof import two_dof
    >>> two_dof().K
    array([[ 2., -1.],
           [-1.,  1.]])
    """
    M = np.diag([m1, m2])
    K = np.array([[k1 + k2, -k2], [-k2, k2]])
    C = np.array([[c1 + c2, -c2], [-c2, c2]])
    return MDOFModel(M=M, C=C, K=K, elements=(Element(Cubic(k3), (1.0, 0.0)),), force=np.array(force),
                     name="two-dof", dof_names=("x1", "x2"))


def power_law_oscillator(mass=1.0, damping=0.02, stiffness=1.0, k_nl=1.0, q=2.0, c_nl=0.0, p=1.0,
                         force=0.1) -> MDOFModel:
    """One-DOF oscillator with a power-law spring and damper: the isolator law on a rigid base.

    ``m x'' + c x' + k x + k_nl x|x|^(q-1) + c_nl x'|x'|^(p-1) = F cos(Omega t)``.

    Parameters
    ----------
    mass, damping, stiffness : float
        m, the linear damping c and the linear stiffness k (defaults 1, 0.02, 1).
    k_nl : float
        Coefficient of the power-law spring (default 1).
    q : float
        Its exponent, 0 < q <= 10 (default 2).
    c_nl : float
        Coefficient of the power-law damper; 0 (default) leaves it out.
    p : float
        Its exponent (default 1).
    force : float
        Forcing amplitude F (default 0.1).

    Returns
    -------
    MDOFModel
        Named ``"power-law"``.

    Raises
    ------
    InputError
        An exponent outside (0, 10] or a non-finite coefficient.
    """
    elements = [Element(PowerLaw(k_nl, q), (1.0,))]
    if c_nl:
        elements.append(Element(PowerLaw(c_nl, p), (1.0,), on="velocity"))
    return MDOFModel(M=[[mass]], C=[[damping]], K=[[stiffness]], elements=tuple(elements), force=np.array([force]),
                     name="power-law", dof_names=("x",))
