"""The commands that follow where the response goes: landings, switch, and trace --period N."""
from __future__ import annotations

import hbcont as api

from ..analyses.landings import describe
from .runtime import Failure, Interrupted, check_output
from .text import one_line


def _save_all(branches, output, stop, label):
    from ..io.hdf5 import save
    save(list(branches), output, append=True)
    for b in branches:
        print(one_line(b, output))
        for seed in b.attrs.get("seeds", []):
            print(f"  seeded by the {seed}")
    if stop():
        raise Interrupted(f"{label} interrupted; the branches found so far are saved to {output}")
    failed = [b for b in branches if not b.success and b.termination is not None and b.termination != "user-stop"]
    if failed:
        raise Failure(f"{failed[0].name}: {failed[0].message}; every branch found is saved to {output}")


def cmd_landings(args, stop):
    """``hbcont landings CONFIG -o OUT.h5``: where the response goes from every fold, NS and PD point."""
    check_output(args.output)
    api.load_config(args.config)  # validate before anything else
    out = api.landings(args.config, seed=not args.no_seed, should_stop=stop, harmonics=args.harmonics,
                       period=args.period, omega_min=args.omega_min, omega_max=args.omega_max)
    if args.name:
        out[0].name = args.name
    for row in out[0].landings.rows():
        print(describe(row))
    _save_all(out, args.output, stop, "landings")


def cmd_switch(args, stop):
    """``hbcont switch FILE --branch NAME --at INDEX -o OUT.h5``: the branch born at a BP or PD point."""
    from ..io.hdf5 import load
    check_output(args.output)
    stored = load(args.file, args.branch)
    b = api.switch(stored, args.at, name=args.name, should_stop=stop)
    _save_all([b], args.output, stop, "switch")


def cmd_trace_period(args, stop):
    """``hbcont trace CONFIG --period N -o OUT.h5`` (N > 1): every period-N branch reachable in the window."""
    from ..options import SeedOptions
    check_output(args.output)
    api.load_config(args.config)
    scan = {} if args.scan is None else {"scan_points": args.scan}
    seeds = SeedOptions(**scan, scan_frequencies=tuple(args.scan_at or ()))
    out = api.period_branches(args.config, args.period, seed_options=seeds, should_stop=stop,
                              harmonics=args.harmonics, omega_min=args.omega_min, omega_max=args.omega_max)
    if len(out) == 1:
        print(f"no period-{args.period} branch found from {len(out[0].bifurcations)} bifurcations, the landings "
              f"and the start scan")
    _save_all(out, args.output, stop, "trace --period")
