"""What a figure says about each quantity: titles, axis labels and units, taken from the branch's model.

The paper's ship is nondimensional inside (Omega = omega_e / Omega0, displacements over the wave
amplitude a, powers in M a^2 Omega0^3); its figures show powers in W (``attrs["power_scale"]``)
or, with ``db``, in dB re 1e-12 W, the paper's convention.  Every other model (Duffing, two-DOF,
a user's MDOF system) is in its own units: no dB re 1e-12 W, no Omega/Omega0, no E_k.
"""
from __future__ import annotations

import numpy as np

#: the paper's dB reference for power, 1e-12 W
DB_REF_W = 1e-12
#: the quantities a branch can be plotted against Omega
QUANTITIES = ("amplitude", "peak", "E_k", "P_in", "P_a", "P_e_peak", "P_a_peak", "e_k_peak", "force_peak")
POWERS = ("P_in", "P_a", "P_fluid", "P_e_peak", "P_a_peak")
#: amplitudes of field quantities: 20 log10 in dB (energies and powers 10 log10)
FIELDS = ("amplitude", "peak", "force_peak")
#: a power whose largest |value| is below this fraction of the largest input power is round-off
#: (a conservative element absorbs no power on average): its panel gets a note, not a curve of noise
NOISE_RTOL = 1e-9

_SHIP = {
    "amplitude": ("Isolator deflection, first harmonic", r"$\Delta_1 = |\delta_1| / a$",
                  r"$20\log_{10}\Delta_1$ [dB re wave amplitude $a$]"),
    "peak": ("Isolator deflection, peak", r"$\max|\delta| / a$", r"$20\log_{10}(\max|\delta|/a)$ [dB re $a$]"),
    "E_k": ("Kinetic energy of the equipment", r"$E_k = \frac{1}{2}\Omega^2|Z_1|^2$ [per unit mass, in $(a\Omega_0)^2$]",
            r"$10\log_{10}E_k$ [dB re $(a\Omega_0)^2$ per unit mass]"),
    "P_in": ("Input power (time average)", r"$\langle P_{in} \rangle$ [W]", r"$\langle P_{in} \rangle$ [dB re $10^{-12}$ W]"),
    "P_a": ("Power absorbed by the isolator", r"$\langle P_a \rangle$ [W]", r"$\langle P_a \rangle$ [dB re $10^{-12}$ W]"),
    "P_e_peak": ("Power into the equipment, peak over the period", r"$\max|P_e|$ [W] (eq. 50)",
                 r"$\max|P_e|$ [dB re $10^{-12}$ W]"),
    "P_a_peak": ("Power absorbed by the isolator, peak over the period", r"$\max P_a$ [W] (eq. 54)",
                 r"$\max P_a$ [dB re $10^{-12}$ W]"),
    "e_k_peak": ("Kinetic energy of the equipment, peak over the period",
                 r"$\max e_k$ [per unit mass, in $(a\Omega_0)^2$] (eq. 53a)",
                 r"$10\log_{10}\max e_k$ [dB re $(a\Omega_0)^2$ per unit mass]"),
    "force_peak": ("Isolator force, peak over the period", r"$\max|f_c|$ [in $M a \Omega_0^2$]",
                   r"$20\log_{10}\max|f_c|$ [dB re $M a \Omega_0^2$]"),
}
_OTHER = {
    "amplitude": ("Response amplitude, first harmonic", r"$|u_1|$ of element 1's coordinate [model units]",
                  r"$20\log_{10}|u_1|$ [dB re 1 model unit]"),
    "peak": ("Response amplitude, peak", r"$\max|u|$ of element 1's coordinate [model units]",
             r"$20\log_{10}\max|u|$ [dB re 1 model unit]"),
    "E_k": ("Kinetic energy", "E_k [model units]", "10 log10 E_k [dB re 1 model unit]"),
    "P_in": ("Input power (time average)", r"$\langle P_{in} \rangle$ [model units]",
             r"$10\log_{10}\langle P_{in} \rangle$ [dB re 1 model unit]"),
    "P_a": ("Power into the nonlinear elements", r"$\langle P_a \rangle$ [model units]",
            r"$10\log_{10}\langle P_a \rangle$ [dB re 1 model unit]"),
    "P_e_peak": ("Power into the equipment, peak over the period", r"$\max|P_e|$ [model units]",
                 r"$10\log_{10}\max|P_e|$ [dB re 1 model unit]"),
    "P_a_peak": ("Power into the nonlinear elements, peak over the period", r"$\max P_a$ [model units]",
                 r"$10\log_{10}\max P_a$ [dB re 1 model unit]"),
    "e_k_peak": ("Kinetic energy, peak over the period", r"$\max e_k$ [model units]",
                 r"$10\log_{10}\max e_k$ [dB re 1 model unit]"),
    "force_peak": ("Force of element 1, peak over the period", r"$\max|F_1|$ [model units]",
                   r"$20\log_{10}\max|F_1|$ [dB re 1 model unit]"),
}


def is_ship(branch) -> bool:
    """The branch comes from the paper's ship model (``attrs["model"]``, ``"ship"`` when absent).

    Parameters
    ----------
    branch : Branch

    Returns
    -------
    bool
    """
    return branch.attrs.get("model", "ship") == "ship"


def frequency_label(branch) -> str:
    """The x-axis label: the ship's nondimensional encounter frequency, else the model's forcing frequency.

    Parameters
    ----------
    branch : Branch

    Returns
    -------
    str
    """
    if is_ship(branch):
        return r"$\Omega = \omega_e / \Omega_0$ (encounter frequency / isolator frequency)"
    return r"forcing frequency $\Omega$ [rad per unit of the model's time]"


def describe(branch, quantity: str, db: bool = False) -> tuple:
    """(panel title, axis label) of ``quantity`` for ``branch``'s model.

    Parameters
    ----------
    branch : Branch
    quantity : str
        One of :data:`QUANTITIES`.
    db : bool
        The label of the decibel values.

    Returns
    -------
    (str, str)

    Raises
    ------
    ValueError
        For an unknown quantity.
    """
    if quantity not in QUANTITIES:
        raise ValueError(f"quantity: {quantity!r} is not allowed; use one of {list(QUANTITIES)}")
    title, label, db_label = (_SHIP if is_ship(branch) else _OTHER)[quantity]
    return title, db_label if db else label


def values(branch, quantity: str, db: bool = False) -> tuple[np.ndarray, str]:
    """The plotted values and axis label of ``quantity``.

    Ship powers are shown in W (times ``attrs["power_scale"]``), in dB re 1e-12 W with ``db``
    (the paper's convention); other models' powers in their own units, 10 log10 with ``db``.
    Amplitudes and peaks in dB are 20 log10, energies 10 log10.

    Parameters
    ----------
    branch : Branch
    quantity : str
        ``"amplitude"``, ``"peak"``, ``"E_k"``, ``"P_in"``, ``"P_a"`` or a per-point peak over the
        period ``"P_e_peak"``, ``"P_a_peak"``, ``"e_k_peak"``, ``"force_peak"`` (:data:`QUANTITIES`).
    db : bool
        Decibels.

    Returns
    -------
    (y, label)
        The values (n,) and the axis label.

    Raises
    ------
    ValueError
        For an unknown quantity, or one the branch does not store.
    """
    _, label = describe(branch, quantity, db)
    y = getattr(branch, quantity)
    if y is None:
        raise ValueError(f"quantity: {quantity!r} is not stored in branch {branch.name!r}")
    y = np.asarray(y, dtype=float)
    scale = float(branch.attrs.get("power_scale", 1.0)) if is_ship(branch) and quantity in POWERS else 1.0
    if not db:
        return y * scale, label
    with np.errstate(divide="ignore", invalid="ignore"):
        if quantity in POWERS:
            ref = DB_REF_W if is_ship(branch) else 1.0
            return 10.0 * np.log10(np.abs(y) * scale / ref), label
        factor = 20.0 if quantity in FIELDS else 10.0
        return factor * np.log10(np.abs(y)), label


def noise_note(branch, quantity: str) -> str:
    """A note when ``quantity`` is a power that is zero to round-off along the whole branch, else "".

    Parameters
    ----------
    branch : Branch
    quantity : str

    Returns
    -------
    str
        E.g. ``"<P_a> is zero to round-off (at most 3e-17 of the largest input power): the
        nonlinear element is conservative"``.
    """
    if quantity not in ("P_a", "P_fluid") or getattr(branch, quantity) is None or branch.P_in is None:
        return ""
    y, ref = np.abs(np.asarray(getattr(branch, quantity), float)), np.abs(np.asarray(branch.P_in, float))
    if not len(y) or not np.all(np.isfinite(y)) or np.max(ref, initial=0.0) == 0.0:
        return ""
    ratio = float(np.max(y) / np.max(ref))
    if ratio > NOISE_RTOL:
        return ""
    what = "the isolator stores" if is_ship(branch) else "the nonlinear elements store"
    sym = {"P_a": r"$\langle P_a \rangle$", "P_fluid": r"$\langle P_{fluid} \rangle$"}[quantity]
    return (f"{sym} is zero to round-off here\n(at most {ratio:.0e} of the largest input power):\n"
            f"{what} energy but dissipate none\non average (a conservative law)")


__all__ = ["DB_REF_W", "QUANTITIES", "POWERS", "FIELDS", "NOISE_RTOL", "is_ship", "frequency_label", "describe", "values",
           "noise_note"]
