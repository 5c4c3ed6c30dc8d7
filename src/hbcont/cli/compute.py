"""The commands that compute: trace, folds, timesim, ramp, compare, sweep, run."""
from __future__ import annotations

import time
from pathlib import Path

import hbcont as api

from .runtime import atomic_savefig, check_output, Failure, Interrupted, run_branch, UsageError
from .text import one_line, text_summary


def cmd_trace(args, stop):
    """``hbcont trace CONFIG -o OUT.h5`` (or ``--resume FILE``): the response curve by continuation."""
    if args.resume:
        from ..io.hdf5 import load
        ignored = [flag for flag, v in (("CONFIG", args.config), ("--harmonics", args.harmonics),
                                        ("--omega-min", args.omega_min), ("--omega-max", args.omega_max),
                                        ("--no-stability", args.no_stability or None)) if v is not None]
        if ignored:
            raise UsageError(f"--resume continues the stored branch with its own settings; drop {', '.join(ignored)}")
        output = args.output or args.resume
        check_output(output)
        stored = load(args.resume, args.name)
        b = run_branch(lambda st: api.resume(stored, should_stop=st, progress=args.progress), output, stop, "resume")
        print(one_line(b, output))
        return
    if not args.config or not args.output:
        raise UsageError("trace needs CONFIG and -o OUT.h5, or --resume FILE (see `hbcont trace --help`)")
    if args.period and args.period > 1:
        from .orbits import cmd_trace_period
        return cmd_trace_period(args, stop)
    if args.scan is not None or args.scan_at:
        raise UsageError("--scan and --scan-at go with --period N > 1")
    check_output(args.output)
    api.load_config(args.config)  # validate before anything else
    b = run_branch(lambda st: api.trace(args.config, harmonics=args.harmonics, period=args.period,
                                        omega_min=args.omega_min, omega_max=args.omega_max,
                                        stability=not args.no_stability, name=args.name, direction=args.direction,
                                        isolas=args.isolas, should_stop=st, progress=args.progress),
                   args.output, stop, "trace")
    print(one_line(b, args.output))


def cmd_folds(args, stop):
    """``hbcont folds CONFIG --param KEY --range A B -o OUT.h5``: fold curves and cusps."""
    from ..io.hdf5 import save
    check_output(args.output)
    cfg = api.load_config(args.config)
    cfg.set_value(args.param, args.range[0])  # validates the key and the value range
    cfg.set_value(args.param, args.range[1])
    log = {"auto": None, "yes": True, "no": False}[args.log]
    curves = api.fold_curves(cfg, args.param, tuple(args.range), harmonics=args.harmonics, log=log,
                             should_stop=stop, progress=args.progress)
    if not curves:
        raise Failure(f"no fold found for {args.param} in [{args.range[0]:g}, {args.range[1]:g}] "
                       f"(the response curve has no jump there); nothing was saved")
    save(curves, args.output, append=True)
    for c in curves:
        pv = c.arrays["param_value"]
        print(f"{c.name}: {len(c)} points, {args.param} {pv.min():.6g}..{pv.max():.6g}, {c.termination}")
        for row in c.cusps.rows():
            print(f"  cusp at {args.param} = {row['param_value']:.10g}, Omega = {row['omega']:.10g} ({row['status']})")
    print(f"saved to {args.output}")
    if stop():
        raise Interrupted(f"folds interrupted; partial fold curves saved to {args.output}")


def cmd_timesim(args, stop):
    """``hbcont timesim CONFIG --omega W -o OUT.h5``: the time-domain steady state at one frequency."""
    check_output(args.output)
    b = run_branch(lambda st: api.timesim(args.config, args.omega, harmonics=args.harmonics,
                                           start="hb" if args.from_hb else "rest",
                                           name=args.name or "timesim", progress=args.progress),
                   args.output, stop, "timesim")
    print(f"timesim at Omega = {args.omega:g}: {b.attrs.get('periods')} periods, amplitude {b.amplitude[0]:.6g}, "
          f"{b.termination}; saved to {args.output}")


def cmd_ramp(args, stop):
    """``hbcont ramp CONFIG --direction up|down -o OUT.h5``: a slow frequency ramp in the time domain."""
    check_output(args.output)
    b = run_branch(lambda st: api.ramp(args.config, args.direction, rate=args.rate, name=args.name,
                                        start="rest" if args.from_rest else "hb",
                                        omega_min=args.omega_min, omega_max=args.omega_max, progress=args.progress),
                    args.output, stop, "ramp")
    print(one_line(b, args.output))
    for j in b.jumps.rows():
        print(f"  jump at Omega = {j['omega']:.6g} (resolution {j['resolution']:.2g}): "
              f"amplitude {j['amplitude_before']:.4g} -> {j['amplitude_after']:.4g}")


def cmd_compare(args, stop):
    """``hbcont compare CONFIG -o OUT.h5``: continuation plus both naive sweeps, jumps matched to folds."""
    from ..io.hdf5 import save
    check_output(args.output)
    if args.figure:
        check_output(args.figure, (".png", ".pdf", ".svg"))
    branches = api.compare(args.config, step=args.step, harmonics=args.harmonics, period=args.period,
                           omega_min=args.omega_min, omega_max=args.omega_max, name=args.name or "continuation",
                           raise_on_failure=False, should_stop=stop, progress=args.progress)
    if args.landings:
        landed = api.landings(branch=branches["continuation"], should_stop=stop)
        branches.update({b.name: b for b in landed[1:]})
    save(list(branches.values()), args.output, append=True)
    cont = branches["continuation"]
    print(f"compare: continuation {len(cont)} points, {len(cont.folds)} folds; saved to {args.output}")
    for key in ("sweep-up", "sweep-down"):
        for j in branches[key].jumps.rows():
            where = "inside the step" if j["within_step"] else f"{j['fold_distance']:.3g} outside the step"
            print(f"  {key} jump between Omega = {j['omega_before']:.6g} and {j['omega_after']:.6g}: "
                  f"nearest fold {j['nearest_fold']:.8g} ({where})")
    for line in cont.attrs.get("landings", []):
        print(f"  {line}")
    if args.figure:
        import matplotlib
        matplotlib.use("Agg")
        from ..plotting import plot_comparison
        fig, _ = plot_comparison(branches, args.quantity, db=args.db, zoom=args.zoom, title=Path(args.config).stem)
        atomic_savefig(fig, Path(args.figure))
        print(f"  wrote {args.figure}")
    failed = [b for b in branches.values() if not b.success and b.termination != "user-stop"]
    if stop():
        raise Interrupted(f"compare interrupted; partial results saved to {args.output}")
    if failed:
        raise Failure(f"{failed[0].name}: {failed[0].message}; partial results saved to {args.output}")


def cmd_sweep(args, stop):
    """``hbcont sweep CONFIG --direction up|down -o OUT.h5``: the paper's naive sweep."""
    check_output(args.output)
    b = run_branch(lambda st: api.sweep(args.config, args.direction, args.step, name=args.name,
                                         harmonics=args.harmonics, period=args.period, omega_min=args.omega_min,
                                         omega_max=args.omega_max, should_stop=st, progress=args.progress),
                   args.output, stop, "sweep")
    print(one_line(b, args.output))


def cmd_run(args, stop):
    """``hbcont run CONFIG``: trace end to end; HDF5 file, PNG overview and a summary in ``-o DIR``."""
    from ..plotting import plot_overview
    import matplotlib
    matplotlib.use("Agg")
    cfg = api.load_config(args.config)
    out = Path(args.output_dir)
    out.mkdir(parents=True, exist_ok=True)
    stem = Path(args.config).stem
    h5 = out / f"{stem}.h5"
    t0 = time.perf_counter()
    b = run_branch(lambda st: api.trace(cfg, should_stop=st, progress=args.progress), h5, stop, "trace")
    elapsed = time.perf_counter() - t0
    law = f"p = {b.attrs['p']:g}, q = {b.attrs['q']:g}, " if "p" in b.attrs else ""
    fig, _ = plot_overview([b], title=f"{stem}: {law}H = {b.attrs['harmonics']}")
    png = out / f"{stem}.png"
    atomic_savefig(fig, png)
    print(f"hbcont run {args.config}: {len(b)} points in {elapsed:.2f} s ({b.termination})")
    print(text_summary(b.summary(), indent="  "))
    print(f"  wrote {h5} and {png}")


