"""Equations of motion in first-order form for the time domain.

Two systems share one small protocol (``size``, ``rhs(s, load)``,
``jacobian(s)``, ``forcing(Omega)``, ``load(A, theta)``, ``output(S)``,
``observables(...)``) used by :mod:`hbcont.timedomain.steady_state` and
:mod:`hbcont.timedomain.ramp`: :class:`ShipODE` for the paper's model and
:class:`MDOFODE` for a generic :class:`hbcont.models.mdof.MDOFModel`.

Ship model
----------

Nondimensional time T (unit 1/Omega0) and lengths in units of the wave
amplitude a, as in the paper's eqs. (10)–(12).  With n = N + 1 modes the
state is

    s = [Delta, Delta', q_0 .. q_N, q_0' .. q_N']          (size 2 + 2 n)

and the equations are

    f       = 2 eta Delta'|Delta'|^(p-1) + Delta|Delta|^(q-1)                (eq. 11)
    q_n''   = -2 xi_n Xi_n q_n' - Xi_n^2 q_n + gamma_n W_n(x_c) f + g_n(T)   (eq. 10b)
    z''     = -f                                                          (eq. 10c)
    Delta'' = z'' - sum_n W_n(x_c) q_n'' = -f - sum_n W_n(x_c) q_n''          (eqs. 10a, 10d)

with the modal wave load ``g_n(T) = Re(gQ_n(Omega) exp(i theta(T)))``
(:meth:`hbcont.models.ShipModel.wave_force`; ``theta = Omega T`` at a fixed
frequency, the integral of Omega(T) during a ramp).  The relative
displacement Delta is a state instead of the equipment displacement
``z = Delta + sum_n W_n(x_c) q_n``: the isolator acts on Delta directly, so
its force is not computed from the difference of two large numbers, and a
constant offset of z cannot drift.

The power laws are written sign-safe (``sign(v) |v|^p``), so they are finite
at v = 0 for every exponent > 0.  They are not differentiable there when
p < 1 or q < 1; explicit Runge–Kutta methods with tight tolerances still
integrate them (the step control shortens the steps near the crossings), and
the analytic Jacobian is offered only for p, q >= 1.

MDOF model
----------

For ``M y'' + C y' + K y + sum_e c_e f_e(c_e^T y or c_e^T y') = Re(F e^{i theta})``
(physical time t, Omega the forcing frequency itself) the state is
``s = [y, y']`` (size 2 ndof) and

    y'' = M^-1 (Re(F e^{i theta}) - C y' - K y - sum_e c_e f_e(u_e)),
    u_e = c_e^T y (``on="displacement"``) or c_e^T y' (``on="velocity"``).

The analysed coordinates are the distinct element directions
(:meth:`hbcont.models.mdof.MDOFModel.coordinates`), the unknowns of
:class:`hbcont.hb.mdof_residual.MDOFHarmonicBalance`.
"""
from __future__ import annotations

from ..models.mdof import MDOFModel
from ..models.ship import ShipModel
from .mdof_ode import MDOFODE
from .ship_ode import ShipODE
from .signals import fourier_coefficients, periodic_peak


def as_ode(system):
    """The time-domain equations of a model: :class:`ShipODE` or :class:`MDOFODE`.

    Parameters
    ----------
    system : ShipModel, MDOFModel, ShipODE or MDOFODE
        A model, or one of the two ODE classes (returned unchanged).

    Returns
    -------
    ShipODE or MDOFODE

    Raises
    ------
    TypeError
        For any other object.
    """
    if isinstance(system, (ShipODE, MDOFODE)):
        return system
    if isinstance(system, ShipModel):
        return ShipODE(system)
    if isinstance(system, MDOFModel):
        return MDOFODE(system)
    raise TypeError(f"expected a ShipModel, MDOFModel, ShipODE or MDOFODE, got {type(system).__name__}")


__all__ = ["ShipODE", "MDOFODE", "as_ode", "fourier_coefficients", "periodic_peak"]
