"""The paper's equipment – nonlinear isolator – flexible ship – wave model.

Dimensional model (paper eqs. 1–3, SI units): a uniform free–free beam of
length L, mass per length rho_b = M_b / L and bending stiffness EI floats in
water (buoyancy k_w = rho g B per length, added mass rho_a, fluid damping b)
and is loaded by the head wave xi(x, t) = a sin(k x - omega_e t).  Equipment
of mass M sits at x_c on an isolator with force

    f_c = C d' |d'|^(p-1) + K d |d|^(q-1),   d = z - w(x_c, t).

Expanding w in the dry modes (eq. 8) gives the modal equations (9b)

    M_n q_n'' + C_n q_n' + K_n q_n = Q_n(t) + f_c W_n(x_c)

with the generalised quantities of eq. (9c) and the equipment equation
M z'' = -f_c.  :class:`ShipModel` holds their nondimensional form (eqs. 10–12):
length scale a, time scale 1/Omega0, Omega0 = sqrt(K a^(q-1) / M), force scale
M a Omega0^2, power scale M a^2 Omega0^3.

Complex harmonics follow ``u(T) = Re(U exp(i Omega T))`` throughout.  The wave
load on mode n, divided by M_n a Omega0^2 (i.e. gamma_n times the paper's
Q_n-bar), is

    gQ_n(Omega) = (k_w - rho_a omega_e^2 + i b omega_e) (S4_n + i S2_n) / (M_n Omega0^2),

S2_n, S4_n the wave integrals of eq. (13b) in metres.  This is the corrected
eq. (13a); see ``docs/theory.md`` for the paper's sign and index misprints.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .beam import FreeFreeBeamModes
from .ship_parameters import EquipmentParameters, IsolatorParameters, ShipParameters, WaveParameters, check_scales


@dataclass(frozen=True)
class ShipModel:
    """Nondimensional modal model of the paper (eqs. 10–13).

    Arrays have one entry per retained mode: heave, pitch, then the elastic
    modes.  Build it with :meth:`from_parameters`.

    Attributes
    ----------
    ship, equipment, isolator, wave : parameter sets
        The SI parameters it was built from.
    modes : FreeFreeBeamModes
        The dry modes of the hull.
    Omega0 : float
        Time scale sqrt(K a^(q-1) / M) [rad/s]; Omega = omega_e / Omega0.
    eta : float
        Nondimensional isolator damping C a^(p-1) Omega0^(p-2) / (2 M) (eq. 12).
    Xi : (n_modes,) array
        Natural frequencies omega_n / Omega0 of the hull in water, with buoyancy (eq. 12).
    two_zeta_Xi : (n_modes,) array
        Modal damping 2 xi_n Xi_n = b / ((rho_a + rho_b) Omega0).
    gamma : (n_modes,) array
        M / M_n with M_n = (rho_a + rho_b) int W_n^2 dx.
    Wc : (n_modes,) array
        W_n(x_c), the mode shapes at the equipment.
    wave_shape : (n_modes,) complex array
        (S4 + i S2) / (M_n Omega0^2) [m^2/N]; multiplied by
        ``k_w - rho_a omega^2 + i b omega`` it gives gQ_n (module docstring).
    wave_c0, wave_c1, wave_c2 : float
        k_w - rho_a omega_e^2 + i b omega_e written in Omega as
        ``c0 - c2 Omega^2 + i c1 Omega``.
    p, q : float
        The isolator exponents (eq. 11).
    power_scale : float
        Watts per nondimensional power unit.

    Examples
    --------
    >>> from hbcont.models.ship import ShipModel
    >>> m = ShipModel.from_parameters()
    >>> m.n_modes, round(m.Omega0, 4), m.Xi.round(4)
    (5, 14.1421, array([0.0807, 0.0807, 0.452 , 1.2285, 2.4045]))
    """

    ship: ShipParameters
    equipment: EquipmentParameters
    isolator: IsolatorParameters
    wave: WaveParameters
    modes: FreeFreeBeamModes = field(repr=False)
    Omega0: float
    eta: float
    Xi: np.ndarray = field(repr=False)
    two_zeta_Xi: np.ndarray = field(repr=False)
    gamma: np.ndarray = field(repr=False)
    Wc: np.ndarray = field(repr=False)
    wave_shape: np.ndarray = field(repr=False)
    # coefficients of k_w - rho_a omega^2 + i b omega in Omega: c0 - c2 W^2 + i c1 W
    wave_c0: float
    wave_c1: float
    wave_c2: float

    @classmethod
    def from_parameters(cls, ship=None, equipment=None, isolator=None, wave=None) -> "ShipModel":
        """Build the nondimensional model from SI parameter sets (eqs. 7–13).

        Parameters
        ----------
        ship : ShipParameters, optional
        equipment : EquipmentParameters, optional
        isolator : IsolatorParameters, optional
        wave : WaveParameters, optional
            Each defaults to its class's defaults (the paper's ship with a linear
            isolator, a wave of length L and amplitude 1 m).

        Returns
        -------
        ShipModel
        """
        ship = ship or ShipParameters()
        equipment = equipment or EquipmentParameters()
        isolator = isolator or IsolatorParameters()
        wave = wave or WaveParameters()
        check_scales(ship, equipment, wave)
        a = wave.amplitude
        M = equipment.mass
        modes = FreeFreeBeamModes(ship.length, ship.elastic_modes)
        rho_b = ship.mass / ship.length
        rho_v = rho_b + ship.added_mass
        k_w = ship.water_density * ship.gravity * ship.breadth
        Omega0 = float(np.sqrt(isolator.stiffness * a ** (isolator.q - 1.0) / M))
        eta = isolator.damping * a ** (isolator.p - 1.0) * Omega0 ** (isolator.p - 2.0) / (2.0 * M)
        m_int = modes.modal_mass_integral
        Mn = rho_v * m_int
        omega_n = np.sqrt((ship.EI * modes.beta ** 4 + k_w) / rho_v)
        k = 2.0 * np.pi / wave.wavelength
        S = modes.wave_integrals(k)  # S2 - i S4
        S2, S4 = S.real, -S.imag
        return cls(
            ship=ship, equipment=equipment, isolator=isolator, wave=wave, modes=modes,
            Omega0=Omega0, eta=float(eta),
            Xi=omega_n / Omega0,
            two_zeta_Xi=np.full(modes.n_modes, ship.fluid_damping / (rho_v * Omega0)),
            gamma=M / Mn,
            Wc=modes.shape(equipment.position * ship.length),
            wave_shape=(S4 + 1j * S2) / (Mn * Omega0 ** 2),
            wave_c0=k_w, wave_c1=ship.fluid_damping * Omega0,
            wave_c2=ship.added_mass * Omega0 ** 2,
        )

    # ----------------------------------------------------------------- scales
    @property
    def p(self) -> float:
        """Damping exponent p of the isolator."""
        return float(self.isolator.p)

    @property
    def q(self) -> float:
        """Stiffness exponent q of the isolator."""
        return float(self.isolator.q)

    @property
    def n_modes(self) -> int:
        """Number of hull modes (heave, pitch and the elastic ones)."""
        return int(self.Xi.size)

    @property
    def power_scale(self) -> float:
        """Watts per nondimensional power unit, M a^2 Omega0^3."""
        return float(self.equipment.mass * self.wave.amplitude ** 2 * self.Omega0 ** 3)

    @property
    def natural_frequencies_hz(self) -> np.ndarray:
        """omega_n / 2 pi [Hz] of the hull in water (buoyancy, added mass)."""
        return self.Xi * self.Omega0 / (2.0 * np.pi)

    @property
    def dry_frequencies_hz(self) -> np.ndarray:
        """Dry in-vacuo frequencies sqrt(EI/rho_b) beta_n^2 / 2 pi [Hz] (eq. 7a)."""
        rho_b = self.ship.mass / self.ship.length
        return np.sqrt(self.ship.EI / rho_b) * self.modes.beta ** 2 / (2.0 * np.pi)

    # ---------------------------------------------------------------- physics
    def receptance(self, w) -> np.ndarray:
        """Modal receptances H_n(w) = 1 / (Xi_n^2 - w^2 + i 2 xi_n Xi_n w).

        Parameters
        ----------
        w : float or array_like
            Nondimensional frequencies (k Omega for harmonic k).

        Returns
        -------
        complex array of shape ``w.shape + (n_modes,)``
        """
        w = np.asarray(w, dtype=float)[..., None]
        return 1.0 / (self.Xi ** 2 - w * w + 1j * self.two_zeta_Xi * w)

    def wave_force(self, Omega: float) -> np.ndarray:
        """gQ_n(Omega): the wave's modal load divided by M_n a Omega0^2 (corrected eq. 13a).

        Parameters
        ----------
        Omega : float
            Nondimensional encounter frequency omega_e / Omega0.

        Returns
        -------
        (n_modes,) complex array
            ``wave_shape (c0 - c2 Omega^2 + i c1 Omega)``; the load on mode n is
            ``Re(gQ_n e^{i Omega T})``.
        """
        return self.wave_shape * complex(self.wave_c0 - self.wave_c2 * Omega ** 2, self.wave_c1 * Omega)

    def wave_force_derivative(self, Omega: float) -> np.ndarray:
        """d gQ_n / d Omega.

        Parameters
        ----------
        Omega : float
            Nondimensional encounter frequency.

        Returns
        -------
        (n_modes,) complex array
        """
        return self.wave_shape * complex(-2.0 * self.wave_c2 * Omega, self.wave_c1)

    def modal_response(self, Omega: float, isolator_force: np.ndarray, period: int = 1) -> np.ndarray:
        """Complex modal amplitudes q_n,k for harmonics k = 0..H of Omega / period.

        ``q_nk = H_n(k Omega / n) (gamma_n W_n(x_c) F_k + delta_kn gQ_n(Omega))``: the hull's
        response (eq. 10b) to the isolator force and, at k = n (the forcing frequency), the wave;
        n = ``period`` (1 unless the orbit is a period-n one).

        Parameters
        ----------
        Omega : float
            Nondimensional encounter frequency.
        isolator_force : (H+1,) complex array
            Complex harmonics F_k of the nondimensional isolator force, k = 0..H
            (``f = Re sum_k F_k e^{i k Omega T / n}``).
        period : int
            n of period-n orbits (default 1).

        Returns
        -------
        (H+1, n_modes) complex array
            q_nk, in units of the wave amplitude a.
        """
        F = np.asarray(isolator_force, dtype=complex)
        kw = np.arange(F.size) * Omega / period
        load = (self.gamma * self.Wc)[None, :] * F[:, None]
        if F.size > period:
            load[period] += self.wave_force(Omega)
        return self.receptance(kw) * load

    def hull_displacement(self, x_over_L, modal: np.ndarray) -> np.ndarray:
        """Complex harmonics of the hull displacement w(x)/a from modal amplitudes.

        Parameters
        ----------
        x_over_L : float or (npos,) array_like
            Positions x / L along the hull.
        modal : (..., n_modes) complex array
            Modal harmonics, e.g. (H+1, n_modes) from :meth:`modal_response`, or
            one harmonic (n_modes,).

        Returns
        -------
        complex array
            ``sum_n q_n W_n(x)``: shape ``modal.shape[:-1] + (npos,)`` for an array of
            positions, ``modal.shape[:-1]`` for one position.
        """
        W = self.modes.shape(np.asarray(x_over_L) * self.ship.length)
        return modal @ W.T if W.ndim == 2 else modal @ W

    def wave_load_density(self, x_over_L, Omega: float) -> np.ndarray:
        """Complex amplitude of the wave load per length, f_xi-bar = f_xi / (M Omega0^2).

        Nondimensional like the paper's eq. (46a), with x-bar = x / a so that
        integrating over x-bar gives the modal loads.

        Parameters
        ----------
        x_over_L : float or array_like
            Positions x / L along the hull.
        Omega : float
            Nondimensional encounter frequency.

        Returns
        -------
        complex array, the shape of ``x_over_L``
            ``(k_w - rho_a omega_e^2 + i b omega_e) i a e^{-i k x} / (M Omega0^2)``.
        """
        x = np.asarray(x_over_L) * self.ship.length
        k = 2.0 * np.pi / self.wave.wavelength
        fac = complex(self.wave_c0 - self.wave_c2 * Omega ** 2, self.wave_c1 * Omega)
        # xi = Re(i a e^{-ikx} e^{i omega t})
        a = self.wave.amplitude
        return fac * 1j * a * np.exp(-1j * k * x) / (self.equipment.mass * self.Omega0 ** 2)
