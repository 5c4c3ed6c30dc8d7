"""``hbcont orbit``: the orbits at one frequency over a period, their instantaneous power flow and spectra."""
from __future__ import annotations

import json
from pathlib import Path

import hbcont as api

from ..errors import ConvergenceError
from .runtime import atomic_savefig, check_output, Failure, UsageError

HDF5_SUFFIXES = (".h5", ".hdf5")
FIGURE_SUFFIXES = (".png", ".pdf", ".svg")


def cmd_orbit(args, stop):
    """``hbcont orbit FILE.h5 --branch NAME --omega W`` / ``--index I``, or ``hbcont orbit CONFIG --omega W``."""
    if (args.omega is None) == (args.index is None):
        raise UsageError("give --omega W (every solution there) or --index I (a stored point), not both "
                         "(see `hbcont orbit --help`)")
    check_output(args.output)
    if args.figure and Path(args.figure).suffix.lower() not in FIGURE_SUFFIXES:
        raise UsageError(f"--figure {args.figure}: use a file name ending in {' or '.join(FIGURE_SUFFIXES)}")
    from ..options import OrbitOptions
    options = OrbitOptions(time_samples=args.samples) if args.samples else None
    kw = dict(stations=args.station, options=options, name=args.name)
    try:
        if Path(args.source).suffix.lower() in HDF5_SUFFIXES:
            given = [f for f, v in (("--harmonics", args.harmonics), ("--period", args.period)) if v is not None]
            if given:
                raise UsageError(f"a stored branch keeps its own settings; drop {', '.join(given)}")
            from ..io.hdf5 import load
            orbits = api.orbits(load(args.source, args.branch), args.omega, index=args.index, **kw)
        else:
            given = [f for f, v in (("--branch", args.branch), ("--index", args.index)) if v is not None]
            if given:
                raise UsageError(f"{', '.join(given)} select a stored branch: give an HDF5 file, not a config")
            orbits = api.orbits(args.source, args.omega, harmonics=args.harmonics, period=args.period, **kw)
    except ConvergenceError as exc:
        raise Failure(f"orbit failed: {exc}; nothing was saved") from None
    _report(orbits, args)


def _report(orbits, args):
    if args.output:
        from ..io.orbit_file import save_orbits
        save_orbits(orbits, args.output)
    if args.figure:
        import matplotlib
        matplotlib.use("Agg")
        from ..plotting import plot_orbit
        fig, _ = plot_orbit(orbits, nondimensional=args.nondimensional)
        atomic_savefig(fig, Path(args.figure))
    if args.json:
        print(json.dumps([o.summary() for o in orbits], indent=2, default=str))
        return
    print(f"orbit {args.source}: {len(orbits)} orbit(s) at Omega = {orbits[0].omega:.10g}")
    for o in orbits:
        print(orbit_line(o, args.nondimensional))
    if args.output:
        print(f"  saved to {args.output} (/orbits/<name>)")
    if args.figure:
        print(f"  wrote {args.figure}")


def orbit_line(o, nondimensional: bool = False, indent: str = "  ") -> str:
    """One line about an orbit: stability, peaks and the averaged powers, in SI units (ship) or as stored.

    Parameters
    ----------
    o : Orbit
    nondimensional : bool
        The stored nondimensional values instead of SI units.
    indent : str

    Returns
    -------
    str
    """
    st = o.attrs.get("stable")
    head = f"{indent}{o.name}: Omega = {o.omega:.8g}, H = {o.harmonics}" + (
        f", period {o.period}" if o.period > 1 else "") + ("" if st is None else (", stable" if st else ", unstable"))

    def q(name, text, how="max"):
        if name.endswith("_peak") and name not in o.attrs or not name.endswith("_peak") and name not in o.arrays:
            return None
        if name.endswith("_peak"):
            v, unit = o.scaled(name, nondimensional)
            return f"{text} {float(v):.4g}{' ' + unit if unit else ''}"
        v, unit = o.scaled(name, nondimensional)
        val = float(abs(v).max()) if how == "max" else float(v.mean())
        return f"{text} {val:.4g}{' ' + unit if unit else ''}"

    parts = [q("delta", "max|delta|" if o.ship else "max|u|"), q("force_peak", "max|f_c|" if o.ship else "max|force|"), q("P_e_peak", "max|P_e|"),
             q("P_a_peak", "max P_a"), q("e_k_peak", "max e_k"), q("P_in", "<P_in>", "mean"),
             q("P_a", "<P_a>", "mean")]
    return head + ": " + ", ".join(p for p in parts if p)
