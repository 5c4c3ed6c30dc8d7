"""The argument parser of the ``hbcont`` command (design.md section 4.2)."""
from __future__ import annotations

import argparse

from ..limits import MAX_HARMONICS
from .runtime import UsageError


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line instead of argparse's usage block
        raise UsageError(f"{message} (see `{self.prog} --help`)")


def _positive_float(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not v > 0:
        raise argparse.ArgumentTypeError(f"{text!r} must be > 0")
    return v


def _positive_int(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"{text!r} must be >= 1")
    return v


def _harmonics(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if not 1 <= v <= MAX_HARMONICS:
        raise argparse.ArgumentTypeError(f"{text!r} must be an integer from 1 to {MAX_HARMONICS}")
    return v


QUANTITIES = ("amplitude", "peak", "E_k", "P_in", "P_a", "P_e_peak", "P_a_peak", "e_k_peak", "force_peak")


def _common(sp, out_required=True):
    """CONFIG, -o, --harmonics, --omega-min, --omega-max, --name."""
    if out_required:
        sp.add_argument("config", help="TOML config file")
    else:
        sp.add_argument("config", nargs="?", help="TOML config file")
    sp.add_argument("-o", "--output", required=out_required, help="output HDF5 file")
    sp.add_argument("--harmonics", type=_harmonics, help="number of harmonics H")
    sp.add_argument("--period", type=_positive_int,
                    help="period-N orbits (N forcing periods; H counts harmonics of Omega/N)")
    sp.add_argument("--omega-min", type=_positive_float, help="lowest Omega")
    sp.add_argument("--omega-max", type=_positive_float, help="highest Omega")
    sp.add_argument("--name", help="branch name in the file")


def _continuation_commands(sub):
    t = sub.add_parser("trace", help="the response curve from omega_min to omega_max (arclength continuation)")
    _common(t, out_required=False)
    t.add_argument("--no-stability", action="store_true", help="skip stability")
    t.add_argument("--direction", choices=("up", "down"), default="up", help="start at omega_min (up) or omega_max")
    t.add_argument("--resume", metavar="FILE", help="continue the stored branch of FILE from its last point")
    t.add_argument("--scan", type=int, metavar="K", help="with --period N > 1: start-scan frequencies "
                   "(default SeedOptions.scan_points; 0: seed from period doublings and landings only)")
    t.add_argument("--scan-at", type=_positive_float, nargs="+", metavar="W",
                   help="with --period N > 1: further start-scan frequencies (e.g. where a time integration found one)")
    t.add_argument("--isolas", action="store_true",
                   help="also search for isolated closed branches (one amplitude scan per frequency, slower)")

    c = sub.add_parser("compare", help="continuation plus naive up and down sweeps, jumps matched to folds")
    _common(c)
    c.add_argument("--step", type=_positive_float, help="sweep step (default analysis.sweep_step)")
    c.add_argument("--figure", help="also write the comparison figure (PNG/PDF/SVG)")
    c.add_argument("--quantity", choices=QUANTITIES, default="amplitude")
    c.add_argument("--db", action="store_true", help="the figure in decibels (ship powers re 1e-12 W)")
    c.add_argument("--zoom", action="store_true", help="the figure with a panel zooming on each jump region")
    c.add_argument("--landings", action="store_true",
                   help="also integrate from every fold, NS and PD point to where the response lands")

    s = sub.add_parser("sweep", help="naive up or down frequency sweep (the paper's method)")
    _common(s)
    s.add_argument("--direction", choices=("up", "down"), required=True)
    s.add_argument("--step", type=_positive_float, help="frequency step (default analysis.sweep_step)")

    la = sub.add_parser("landings", help="where the response goes from each fold, NS and PD point (time domain)")
    _common(la)
    la.add_argument("--no-seed", action="store_true", help="do not trace the branches the landings reach")

    sw = sub.add_parser("switch", help="the branch born at a branch point or period doubling of a stored branch")
    sw.add_argument("file", help="HDF5 file with the traced branch")
    sw.add_argument("--branch", help="branch name (default: the file's only branch)")
    sw.add_argument("--at", type=int, required=True, help="point index of the branch point or period doubling")
    sw.add_argument("-o", "--output", required=True, help="output HDF5 file (appended to)")
    sw.add_argument("--name", help="name of the new branch")

    f = sub.add_parser("folds", help="continue the folds in (Omega, PARAM) and locate the cusps")
    f.add_argument("config", help="TOML config file")
    f.add_argument("--param", required=True, help="any numeric config key section.key, e.g. isolator.damping")
    f.add_argument("--range", nargs=2, type=float, required=True, metavar=("A", "B"), help="parameter window")
    f.add_argument("-o", "--output", required=True, help="output HDF5 file")
    f.add_argument("--harmonics", type=_harmonics, help="number of harmonics H")
    f.add_argument("--log", choices=("auto", "yes", "no"), default="auto",
                   help="continue in log(param) (auto: when the window spans a factor 10)")


def _time_domain_commands(sub):
    ts = sub.add_parser("timesim", help="time-domain steady state at one frequency")
    ts.add_argument("config", help="TOML config file")
    ts.add_argument("--omega", type=_positive_float, required=True, help="frequency Omega")
    ts.add_argument("-o", "--output", required=True, help="output HDF5 file")
    ts.add_argument("--harmonics", type=_harmonics, help="harmonics kept in the stored coefficients")
    ts.add_argument("--from-hb", action="store_true", help="start from the harmonic-balance solution, not from rest")
    ts.add_argument("--name", help="branch name in the file")

    rp = sub.add_parser("ramp", help="slow frequency ramp in the time domain (physical jumps)")
    rp.add_argument("config", help="TOML config file")
    rp.add_argument("--direction", choices=("up", "down"), required=True)
    rp.add_argument("-o", "--output", required=True, help="output HDF5 file")
    rp.add_argument("--rate", type=_positive_float, help="dOmega/dT (default 1e-4)")
    rp.add_argument("--from-rest", action="store_true",
                    help="start from the steady state reached from rest (default: the harmonic-balance solution)")
    rp.add_argument("--omega-min", type=_positive_float, help="lowest Omega")
    rp.add_argument("--omega-max", type=_positive_float, help="highest Omega")
    rp.add_argument("--name", help="branch name in the file")


def _file_commands(sub):
    st = sub.add_parser("study", help="a parameter study: every case of a study file traced, in parallel")
    st.add_argument("study", help="study TOML file (a config plus a [study] table)")
    st.add_argument("-o", "--output", required=True, help="HDF5 study file (cases under /cases/<name>/)")
    st.add_argument("--workers", type=_positive_int, default=None,
                    help="worker processes (default: the CPU count, at most the number of cases; 1 = no pool)")
    st.add_argument("--resume", action="store_true",
                    help="keep the done cases of OUTPUT and run the failed and missing ones")
    st.add_argument("--scheduler", metavar="ADDRESS",
                    help="run the cases on a Dask cluster: a scheduler address (tcp://host:8786), or local:N for a "
                         "LocalCluster of N worker processes (needs `pip install \"hbcont[dask]\"`)")
    r = sub.add_parser("run", help="trace a config end to end: HDF5 file, PNG figure and a summary")
    r.add_argument("config", help="TOML config file")
    r.add_argument("-o", "--output-dir", default="results", help="output folder (default: results)")

    i = sub.add_parser("info", help="describe an hbcont HDF5 file")
    i.add_argument("file")
    i.add_argument("--json", action="store_true", help="machine-readable output")

    pl = sub.add_parser("plot", help="plot the branches of an HDF5 file (a study file: one curve per case; "
                                     "fold curves: the (Omega, parameter) plane)")
    pl.add_argument("file")
    pl.add_argument("-o", "--output", required=True, help="figure file (PNG, PDF, SVG)")
    pl.add_argument("--quantity", choices=QUANTITIES, action="append",
                    help="what to plot (default amplitude); repeat for one panel per quantity")
    pl.add_argument("--db", action="store_true",
                    help="decibels: the ship's powers in dB re 1e-12 W (the paper's convention), others 20 log10")
    pl.add_argument("--zoom", action="store_true", help="add a panel that zooms on each jump region")
    pl.add_argument("--branch", action="append", help="only these branches (repeatable)")

    ex = sub.add_parser("export", help="write every branch of an HDF5 file as CSV (one file per branch)")
    ex.add_argument("file")
    ex.add_argument("--csv", required=True, metavar="DIR", help="output folder (created if missing)")


def _orbit_command(sub):
    o = sub.add_parser("orbit", help="the orbits at one frequency over a period: time histories, instantaneous "
                                     "power flow, spectra, <p_in> along the hull")
    o.add_argument("source", help="TOML config (solved at --omega) or an hbcont HDF5 file (its --branch)")
    o.add_argument("--branch", help="branch of FILE (default: its first continuation branch)")
    o.add_argument("--omega", type=_positive_float, help="frequency Omega: every solution (every point of the branch)")
    o.add_argument("--index", type=int, help="one stored point of the branch of FILE instead of --omega")
    o.add_argument("--station", action="append", metavar="X",
                   help="hull station x/L in [0, 1], 'equipment' or 'midship' (repeatable; default 0, x_c/L, 0.5, 1)")
    o.add_argument("--harmonics", type=_harmonics, help="number of harmonics H (CONFIG only)")
    o.add_argument("--period", type=_positive_int, help="period-N orbits (CONFIG only)")
    o.add_argument("--samples", type=_positive_int, help="time samples per period (default 512)")
    o.add_argument("-o", "--output", help="HDF5 file the orbits are added to, under /orbits/<name>")
    o.add_argument("--figure", help="figure of the orbits (PNG, PDF, SVG)")
    o.add_argument("--nondimensional", action="store_true", help="the paper's nondimensional values, not SI units")
    o.add_argument("--name", help="prefix of the orbit names (default the branch name, or 'point')")
    o.add_argument("--json", action="store_true", help="machine-readable summary")


def build_parser() -> argparse.ArgumentParser:
    """The ``hbcont`` parser with every subcommand (``hbcont --help``).

    Returns
    -------
    argparse.ArgumentParser
        Bad arguments raise :class:`~hbcont.cli.runtime.UsageError` (one line) instead of exiting.
    """
    from .._version import __version__

    p = _Parser(prog="hbcont", description="Harmonic balance + continuation + stability + power flow.")
    p.add_argument("--version", action="version", version=f"hbcont {__version__}")
    sub = p.add_subparsers(dest="command", parser_class=_Parser)
    _continuation_commands(sub)
    _time_domain_commands(sub)
    _file_commands(sub)
    _orbit_command(sub)
    for sp in sub.choices.values():
        sp.add_argument("-v", "--verbose", action="count", default=0,
                        help="log what the solvers decide: -v folds, bifurcations, fresh starts; -vv every step")
        sp.add_argument("-q", "--quiet", action="store_true", help="no progress bars")
    return p
