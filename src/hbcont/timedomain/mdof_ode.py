"""A generic MDOF model's equations of motion in first-order form.

For ``M y'' + C y' + K y + sum_e c_e f_e(c_e^T y or c_e^T y') = Re(F e^{i theta})``
(physical time t, Omega the forcing frequency itself) the state is
``s = [y, y']`` (size 2 ndof) and

    y'' = M^-1 (Re(F e^{i theta}) - C y' - K y - sum_e c_e f_e(u_e)),
    u_e = c_e^T y (``on="displacement"``) or c_e^T y' (``on="velocity"``).

The analysed coordinates are the distinct element directions
(:meth:`hbcont.models.mdof.MDOFModel.coordinates`), the unknowns of
:class:`hbcont.hb.mdof_residual.MDOFHarmonicBalance`.  A Jenkins element (a law with
memory) adds its force as a state: ``s = [y, y', f_1 .. f_J]``
(:mod:`hbcont.timedomain.mdof_elements`).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..hb.basis import HarmonicBasis
from ..models.mdof import MDOFModel
from .mdof_elements import JenkinsStates, law_kinks
from .ship_ode import ShipODE
from .signals import fourier_coefficients, periodic_peak, time_mean


def _element_force(law, u):
    """``law.force(u)`` with the limit value at exact zeros where the law gives nan.

    :class:`hbcont.models.nonlinear.PowerLaw` evaluates ``u |u|^(e-1)`` as
    ``0 * inf`` at u = 0 for e < 1; there the force is the mean of the
    one-sided limits (0 for an odd law).
    """
    if np.all(u != 0.0):
        return law.force(u)
    with np.errstate(divide="ignore", invalid="ignore"):
        f = np.asarray(law.force(u), dtype=float)
    bad = ~np.isfinite(f)
    if np.any(bad):
        tiny = np.array([np.finfo(float).tiny, -np.finfo(float).tiny])
        f = np.where(bad, np.mean(law.force(tiny)), f)
    return f


@dataclass(frozen=True, eq=False)
class MDOFODE:
    """Vector field and Jacobian of a generic MDOF model (see the module docstring).

    Parameters
    ----------
    model : MDOFModel
        ``M``, ``C``, ``K``, the nonlinear ``elements`` and the complex
        forcing amplitude ``force`` (physical units, forcing frequency Omega).

    Notes
    -----
    States may be ``(size,)`` or ``(size, k)``.  The loop over the nonlinear
    elements (their laws are independent objects) is the only Python loop of
    the vector field; the linear part is one matrix product per term.
    """

    model: MDOFModel
    n_dof: int = field(init=False)
    size: int = field(init=False)
    has_jacobian: bool = field(init=False)
    _Minv: np.ndarray = field(init=False, repr=False)
    _MK: np.ndarray = field(init=False, repr=False)
    _MC: np.ndarray = field(init=False, repr=False)
    _Dd: np.ndarray = field(init=False, repr=False)
    _Dv: np.ndarray = field(init=False, repr=False)
    _Bd: np.ndarray = field(init=False, repr=False)
    _Bv: np.ndarray = field(init=False, repr=False)
    _laws_d: tuple = field(init=False, repr=False)
    _laws_v: tuple = field(init=False, repr=False)
    _coords: np.ndarray = field(init=False, repr=False)
    _jenkins: JenkinsStates = field(init=False, repr=False)

    def __post_init__(self):
        md = self.model
        n = md.ndof
        Minv = np.linalg.inv(md.M)
        jenkins = JenkinsStates(md.elements, n, Minv)
        disp = [e for e in md.elements if e.on == "displacement" and e not in jenkins.elements]
        vel = [e for e in md.elements if e.on == "velocity"]
        Dd = np.array([e.direction for e in disp], dtype=float).reshape(len(disp), n)
        Dv = np.array([e.direction for e in vel], dtype=float).reshape(len(vel), n)
        values = {
            "n_dof": n, "size": 2 * n + jenkins.count, "_jenkins": jenkins,
            "has_jacobian": all(e.law.bounded_slope for e in md.elements) and not jenkins.count,
            "_Minv": Minv, "_MK": Minv @ md.K, "_MC": Minv @ md.C, "_Dd": Dd, "_Dv": Dv,
            "_Bd": Minv @ Dd.T, "_Bv": Minv @ Dv.T,
            "_laws_d": tuple(e.law for e in disp), "_laws_v": tuple(e.law for e in vel),
            "_coords": md.coordinates()[0],
        }
        for name, val in values.items():
            if isinstance(val, np.ndarray):
                val.setflags(write=False)
            object.__setattr__(self, name, val)

    # ------------------------------------------------------------ forcing
    @property
    def n_load(self) -> int:
        """Length of the load vector (one force per DOF)."""
        return self.n_dof

    def forcing(self, Omega: float) -> np.ndarray:
        """Complex force amplitude F (it does not depend on Omega).

        Parameters
        ----------
        Omega : float
            Forcing frequency (unused).

        Returns
        -------
        (ndof,) complex array
        """
        return self.model.force

    load = staticmethod(ShipODE.load)

    # ------------------------------------------------------------ vector field
    @staticmethod
    def _forces(laws, U):
        out = np.empty_like(U)
        for i, law in enumerate(laws):
            out[i] = _element_force(law, U[i])
        return out

    def element_forces(self, S):
        """Forces f_e(u_e) of the displacement and velocity elements at states.

        Parameters
        ----------
        S : (size,) or (size, k) array
            States ``[y, y']``.

        Returns
        -------
        (Fd, Fv)
            Two arrays (e_d, k) and (e_v, k), one row per displacement / velocity element.
        """
        n = self.n_dof
        S = np.asarray(S).reshape(self.size, -1)
        return self._forces(self._laws_d, self._Dd @ S[:n]), self._forces(self._laws_v, self._Dv @ S[n:2 * n])

    def rhs(self, s, load):
        """Time derivative of the state ``[y, y']``.

        Parameters
        ----------
        s : (size,) or (size, k) array
            State(s).
        load : (ndof,) array
            The external force Re(F e^{i theta}) at the current time.

        Returns
        -------
        array, the shape of ``s``
        """
        n = self.n_dof
        S = s.reshape(self.size, -1)
        y, v = S[:n], S[n:2 * n]
        acc = (self._Minv @ np.reshape(load, (n, 1))) - self._MK @ y - self._MC @ v
        if self._laws_d:
            acc -= self._Bd @ self._forces(self._laws_d, self._Dd @ y)
        if self._laws_v:
            acc -= self._Bv @ self._forces(self._laws_v, self._Dv @ v)
        out = np.empty_like(S)
        out[:n] = v
        out[n:2 * n] = acc
        if self._jenkins.count:
            f = S[2 * n:]
            out[n:2 * n] -= self._jenkins.B @ f
            out[2 * n:] = self._jenkins.rate(f, v)
        return out.reshape(s.shape)

    def jacobian(self, s) -> np.ndarray:
        """d(ds/dt)/ds at one state; finite when :attr:`has_jacobian` (every element slope bounded).

        Parameters
        ----------
        s : (size,) array

        Returns
        -------
        (size, size) array
        """
        n = self.n_dof
        s = np.asarray(s, dtype=float).reshape(self.size)
        J = np.zeros((self.size, self.size))
        J[:n, n:] = np.eye(n)
        J[n:, :n] = -self._MK
        J[n:, n:] = -self._MC
        for laws, D, B, sl in ((self._laws_d, self._Dd, self._Bd, slice(0, n)),
                               (self._laws_v, self._Dv, self._Bv, slice(n, 2 * n))):
            if laws:
                u = D @ s[sl]
                slope = np.array([float(law.derivative(np.atleast_1d(ui))[0]) for law, ui in zip(laws, u)])
                J[n:, sl] -= (B * slope) @ D
        return J

    @property
    def kinks(self) -> np.ndarray:
        """Rows g with ``g @ s = b`` where the vector field is not smooth, (k, size); b is :attr:`kink_offsets`.

        A law's breakpoints (``law.breakpoints``: 0 for a power law that is not a
        polynomial, the clearance of a gap) on its element coordinate or velocity, and for
        a Jenkins element its velocity reversals and ``f = +-F_s``.
        """
        return self._kinks()[0]

    @property
    def kink_offsets(self) -> np.ndarray:
        """The values b of the kinks ``g @ s = b``, (k,)."""
        return self._kinks()[1]

    def _kinks(self):
        G, b = law_kinks(self.model.elements, self.n_dof, self.size)
        if self._jenkins.count:
            Gj, bj = self._jenkins.kinks(self.size)
            G, b = np.vstack([G, Gj]), np.concatenate([b, bj])
        return G, b

    # ------------------------------------------------------------ outputs
    @property
    def n_outputs(self) -> int:
        """Number of distinct element coordinates m."""
        return int(self._coords.shape[0])

    def output(self, S) -> np.ndarray:
        """Element coordinates u = Cd y from states.

        Parameters
        ----------
        S : (size, k) array

        Returns
        -------
        (m, k) array
        """
        return self._coords @ np.asarray(S)[:self.n_dof]

    def observables(self, T, S, Omega: float, coefficients: np.ndarray) -> dict:
        """Amplitude, peak and power flow over one period of N equidistant samples.

        ``amplitude`` and ``peak`` refer to the first element coordinate (as in
        :func:`hbcont.postprocess.power.mdof_observables`); ``P_in = <Re(F e^{i Omega t}) . y'>``,
        ``P_a = <sum_e f_e(u_e) c_e^T y'>`` (velocity elements; springs average to zero),
        ``P_fluid = <y'^T C y'>``, ``balance = (P_in - P_a - P_fluid) / |P_in|``
        (physical power units).

        Parameters
        ----------
        T : (N,) array
            Sample times.
        S : (size, N) array
            States at T.
        Omega : float
            Forcing frequency.
        coefficients : (m, 2H+1) or (2H+1,) array
            Real Fourier coefficients of the element coordinates.

        Returns
        -------
        dict of float
            ``amplitude``, ``peak``, ``P_in``, ``P_a``, ``P_fluid``, ``balance``.
        """
        n = self.n_dof
        S = np.asarray(S, dtype=float)
        v = S[n:2 * n]
        loads = self.load(self.forcing(Omega)[:, None], Omega * np.asarray(T)[None, :])
        P_in = time_mean(np.sum(loads * v, axis=0))
        Fd, Fv = self.element_forces(S)
        # memoryless springs have zero mean power over a period; dampers and Jenkins elements absorb
        P_a = time_mean(np.sum(Fv * (self._Dv @ v), axis=0) + np.sum(S[2 * n:] * (self._jenkins.D @ v), axis=0))
        P_fluid = time_mean(np.sum(v * (self.model.C @ v), axis=0))
        c = np.atleast_2d(coefficients)
        scale = max(abs(P_in), np.finfo(float).tiny)
        out = {
            "amplitude": float(np.hypot(c[0, 1], c[0, 2])),
            "peak": periodic_peak(self.output(S)[0]),
            "P_in": P_in,
            "P_a": P_a,
            "P_fluid": P_fluid,
            "balance": (P_in - P_a - P_fluid) / scale,
        }
        for o, name in enumerate(self.model.output_names):       # analysis.outputs: the first is "amplitude"
            yo = self.model.outputs[o] @ S[:n]
            co = fourier_coefficients(yo[None, :], 1)[0]
            out[f"amplitude_{name}"], out[f"peak_{name}"] = float(np.hypot(co[1], co[2])), periodic_peak(yo)
            if o == 0:
                out["amplitude"], out["peak"] = out[f"amplitude_{name}"], out[f"peak_{name}"]
        return out

    # ------------------------------------------------------------ harmonic start
    def state_from_harmonics(self, y: np.ndarray, Omega: float, theta: float = 0.0) -> np.ndarray:
        """State at phase theta from complex DOF harmonics.

        Parameters
        ----------
        y : (H+1, ndof) complex array
            Harmonics y_k (``y = Re sum_k y_k e^{i k theta}``).
        Omega : float
            Forcing frequency (for the velocities).
        theta : float
            Phase of the returned state (default 0).

        Returns
        -------
        (size,) array
            ``[y, y']``.
        """
        y = np.asarray(y, dtype=complex)
        k = np.arange(y.shape[0])
        e = np.exp(1j * k * theta)[:, None]
        return np.concatenate([np.real(np.sum(y * e, axis=0)),
                               np.real(np.sum(1j * k[:, None] * Omega * y * e, axis=0))])

    def state_from_hb(self, residual, x, Omega: float) -> np.ndarray:
        """The t = 0 state of the solution x of an :class:`MDOFHarmonicBalance` residual.

        Parameters
        ----------
        residual : MDOFHarmonicBalance
        x : array
            Its solution.
        Omega : float
            Forcing frequency (the state uses harmonics of Omega / residual.period).

        Returns
        -------
        (size,) array
        """
        s = self.state_from_harmonics(residual.linear_response(x, Omega), Omega / residual.period)
        if not self._jenkins.count:
            return s
        return np.concatenate([s, self._jenkins.initial(residual, x, Omega, self._coords)])
