"""The ``hbcont`` command (design.md section 4.2).

Exit status: 0 success, 2 bad input (one line on stderr, no traceback),
1 numerical failure (what failed and where the partial result was saved),
130 interrupted (SIGINT/SIGTERM; the partial result is saved first).
"""
from __future__ import annotations

import argparse
import json
import signal
import sys
import time
from pathlib import Path

from .errors import ConvergenceError, InputError

EXIT_OK, EXIT_FAILURE, EXIT_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130


class _UsageError(Exception):
    """Bad command-line arguments (exit 2, one line)."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line instead of argparse's usage block
        raise _UsageError(f"{message} (see `{self.prog} --help`)")


class _StopFlag:
    """Turns SIGINT/SIGTERM into a polite stop request polled by the solvers."""

    def __init__(self):
        self.signal = None

    def __call__(self):
        return self.signal is not None

    def install(self):
        def handler(signum, frame):
            if self.signal is not None:  # second signal: give up at once
                raise KeyboardInterrupt
            self.signal = signum
        for s in (signal.SIGINT, signal.SIGTERM):
            signal.signal(s, handler)
        return self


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
    if not 1 <= v <= 100:
        raise argparse.ArgumentTypeError(f"{text!r} must be an integer from 1 to 100")
    return v


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="hbcont", description="Harmonic balance + continuation + stability + power flow.")
    from . import __version__
    p.add_argument("--version", action="version", version=f"hbcont {__version__}")
    sub = p.add_subparsers(dest="command", parser_class=_Parser)

    def common(sp, out_required=True):
        if out_required:
            sp.add_argument("config", help="TOML config file")
        else:
            sp.add_argument("config", nargs="?", help="TOML config file")
        sp.add_argument("-o", "--output", required=out_required, help="output HDF5 file")
        sp.add_argument("--harmonics", type=_harmonics, help="number of harmonics H")
        sp.add_argument("--omega-min", type=_positive_float, help="lowest Omega")
        sp.add_argument("--omega-max", type=_positive_float, help="highest Omega")
        sp.add_argument("--name", help="branch name in the file")

    t = sub.add_parser("trace", help="the response curve from omega_min to omega_max (arclength continuation)")
    common(t, out_required=False)
    t.add_argument("--no-stability", action="store_true", help="skip stability")
    t.add_argument("--direction", choices=("up", "down"), default="up", help="start at omega_min (up) or omega_max")
    t.add_argument("--resume", metavar="FILE", help="continue the stored branch of FILE from its last point")
    t.add_argument("--isolas", action="store_true",
                   help="also search for isolated closed branches (one amplitude scan per frequency, slower)")

    c = sub.add_parser("compare", help="continuation plus naive up and down sweeps, jumps matched to folds")
    common(c)
    c.add_argument("--step", type=_positive_float, help="sweep step (default analysis.sweep_step)")
    c.add_argument("--figure", help="also write the comparison figure (PNG/PDF/SVG)")
    c.add_argument("--quantity", choices=("amplitude", "peak", "E_k", "P_in", "P_a"), default="amplitude")

    s = sub.add_parser("sweep", help="naive up or down frequency sweep (the paper's method)")
    common(s)
    s.add_argument("--direction", choices=("up", "down"), required=True)
    s.add_argument("--step", type=_positive_float, help="frequency step (default analysis.sweep_step)")

    f = sub.add_parser("folds", help="continue the folds in (Omega, PARAM) and locate the cusps")
    f.add_argument("config", help="TOML config file")
    f.add_argument("--param", required=True, help="any numeric config key section.key, e.g. isolator.damping")
    f.add_argument("--range", nargs=2, type=float, required=True, metavar=("A", "B"), help="parameter window")
    f.add_argument("-o", "--output", required=True, help="output HDF5 file")
    f.add_argument("--harmonics", type=_harmonics, help="number of harmonics H")
    f.add_argument("--log", choices=("auto", "yes", "no"), default="auto",
                   help="continue in log(param) (auto: when the window spans a factor 10)")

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

    st = sub.add_parser("study", help="a parameter study: every case of a study file traced, in parallel")
    st.add_argument("study", help="study TOML file (a config plus a [study] table)")
    st.add_argument("-o", "--output", required=True, help="HDF5 study file (cases under /cases/<name>/)")
    st.add_argument("--workers", type=_positive_int, default=None,
                    help="worker processes (default: the CPU count, at most the number of cases; 1 = no pool)")
    st.add_argument("--resume", action="store_true",
                    help="keep the done cases of OUTPUT and run the failed and missing ones")
    r = sub.add_parser("run", help="trace a config end to end: HDF5 file, PNG figure and a summary")
    r.add_argument("config", help="TOML config file")
    r.add_argument("-o", "--output-dir", default="results", help="output folder (default: results)")

    i = sub.add_parser("info", help="describe an hbcont HDF5 file")
    i.add_argument("file")
    i.add_argument("--json", action="store_true", help="machine-readable output")

    pl = sub.add_parser("plot", help="plot the branches of an HDF5 file")
    pl.add_argument("file")
    pl.add_argument("-o", "--output", required=True, help="figure file (PNG, PDF, SVG)")
    pl.add_argument("--quantity", choices=("amplitude", "peak", "E_k", "P_in", "P_a"), default="amplitude")
    pl.add_argument("--db", action="store_true", help="decibels (powers re 1e-12 W)")
    pl.add_argument("--branch", action="append", help="only these branches (repeatable)")
    return p


# ------------------------------------------------------------------ commands


def _check_output(path, suffixes=(".h5", ".hdf5")):
    """Reject an unusable output path before any computation."""
    if path is None:
        return
    p = Path(path)
    if p.is_dir():
        raise _UsageError(f"-o {path}: is a directory; give a file name such as {p / 'out.h5'}")
    if p.suffix.lower() not in suffixes:
        raise _UsageError(f"-o {path}: use a file name ending in {' or '.join(suffixes)}")
    if p.exists() and suffixes[0] == ".h5":  # results are appended: the file must be an hbcont file
        from .io.hdf5 import _check_file
        _check_file(p)


def _save_partial(branch, output, config_text=None):
    from .io.hdf5 import save
    save(branch, output, config_text=config_text, append=True)
    return output


def _run_branch(compute, output, stop: _StopFlag, label: str):
    """Run ``compute(should_stop)``; save the branch (also a partial one) to ``output``."""
    try:
        branch = compute(stop)
    except ConvergenceError as exc:
        if exc.partial is not None and len(exc.partial):
            _save_partial(exc.partial, output)
            raise _Failure(f"{label} failed: {exc}; partial result ({len(exc.partial)} points) saved to {output}")
        raise _Failure(f"{label} failed: {exc}; nothing was saved")
    _save_partial(branch, output)
    if branch.termination == "user-stop":
        raise _Interrupted(f"{label} interrupted by signal {stop.signal}; partial result ({len(branch)} points) "
                           f"saved to {output}; resume with --resume (where supported) or rerun")
    return branch


class _Failure(Exception):
    pass


class _Interrupted(Exception):
    pass


def cmd_trace(args, stop):
    import hbcont as api
    if args.resume:
        from .io.hdf5 import load
        ignored = [flag for flag, v in (("CONFIG", args.config), ("--harmonics", args.harmonics),
                                        ("--omega-min", args.omega_min), ("--omega-max", args.omega_max),
                                        ("--no-stability", args.no_stability or None)) if v is not None]
        if ignored:
            raise _UsageError(f"--resume continues the stored branch with its own settings; drop {', '.join(ignored)}")
        output = args.output or args.resume
        _check_output(output)
        stored = load(args.resume, args.name)
        b = _run_branch(lambda st: api.resume(stored, should_stop=st), output, stop, "resume")
        print(_one_line(b, output))
        return
    if not args.config or not args.output:
        raise _UsageError("trace needs CONFIG and -o OUT.h5, or --resume FILE (see `hbcont trace --help`)")
    _check_output(args.output)
    api.load_config(args.config)  # validate before anything else
    b = _run_branch(lambda st: api.trace(args.config, harmonics=args.harmonics, omega_min=args.omega_min,
                                         omega_max=args.omega_max, stability=not args.no_stability,
                                         name=args.name, direction=args.direction, isolas=args.isolas,
                                         should_stop=st),
                    args.output, stop, "trace")
    print(_one_line(b, args.output))


def cmd_folds(args, stop):
    import hbcont as api
    from .io.hdf5 import save
    _check_output(args.output)
    cfg = api.load_config(args.config)
    cfg.set_value(args.param, args.range[0])  # validates the key and the value range
    cfg.set_value(args.param, args.range[1])
    log = {"auto": None, "yes": True, "no": False}[args.log]
    curves = api.fold_curves(cfg, args.param, tuple(args.range), harmonics=args.harmonics, log=log,
                             should_stop=stop)
    if not curves:
        raise _Failure(f"no fold found for {args.param} in [{args.range[0]:g}, {args.range[1]:g}] "
                       f"(the response curve has no jump there); nothing was saved")
    save(curves, args.output, append=True)
    for c in curves:
        pv = c.arrays["param_value"]
        print(f"{c.name}: {len(c)} points, {args.param} {pv.min():.6g}..{pv.max():.6g}, {c.termination}")
        for row in c.cusps.rows():
            print(f"  cusp at {args.param} = {row['param_value']:.10g}, Omega = {row['omega']:.10g} ({row['status']})")
    print(f"saved to {args.output}")
    if stop():
        raise _Interrupted(f"folds interrupted; partial fold curves saved to {args.output}")


def cmd_timesim(args, stop):
    import hbcont as api
    _check_output(args.output)
    b = _run_branch(lambda st: api.timesim(args.config, args.omega, harmonics=args.harmonics,
                                           start="hb" if args.from_hb else "rest",
                                           name=args.name or "timesim"), args.output, stop, "timesim")
    print(f"timesim at Omega = {args.omega:g}: {b.attrs.get('periods')} periods, amplitude {b.amplitude[0]:.6g}, "
          f"{b.termination}; saved to {args.output}")


def cmd_ramp(args, stop):
    import hbcont as api
    _check_output(args.output)
    b = _run_branch(lambda st: api.ramp(args.config, args.direction, rate=args.rate, name=args.name,
                                        start="rest" if args.from_rest else "hb",
                                        omega_min=args.omega_min, omega_max=args.omega_max),
                    args.output, stop, "ramp")
    print(_one_line(b, args.output))
    for j in b.jumps.rows():
        print(f"  jump at Omega = {j['omega']:.6g} (resolution {j['resolution']:.2g}): "
              f"amplitude {j['amplitude_before']:.4g} -> {j['amplitude_after']:.4g}")


def cmd_compare(args, stop):
    import hbcont as api
    from .io.hdf5 import save
    _check_output(args.output)
    if args.figure:
        _check_output(args.figure, (".png", ".pdf", ".svg"))
    branches = api.compare(args.config, step=args.step, harmonics=args.harmonics, omega_min=args.omega_min,
                           omega_max=args.omega_max, name=args.name or "continuation", raise_on_failure=False,
                           should_stop=stop)
    save(list(branches.values()), args.output, append=True)
    cont = branches["continuation"]
    print(f"compare: continuation {len(cont)} points, {len(cont.folds)} folds; saved to {args.output}")
    for key in ("sweep-up", "sweep-down"):
        for j in branches[key].jumps.rows():
            where = "inside the step" if j["within_step"] else f"{j['fold_distance']:.3g} outside the step"
            print(f"  {key} jump between Omega = {j['omega_before']:.6g} and {j['omega_after']:.6g}: "
                  f"nearest fold {j['nearest_fold']:.8g} ({where})")
    if args.figure:
        import matplotlib
        matplotlib.use("Agg")
        from .plotting import plot_comparison
        fig, _ = plot_comparison(branches, args.quantity, title=Path(args.config).stem)
        _atomic_savefig(fig, Path(args.figure))
        print(f"  wrote {args.figure}")
    failed = [b for b in branches.values() if not b.success and b.termination != "user-stop"]
    if stop():
        raise _Interrupted(f"compare interrupted; partial results saved to {args.output}")
    if failed:
        raise _Failure(f"{failed[0].name}: {failed[0].message}; partial results saved to {args.output}")


def cmd_sweep(args, stop):
    import hbcont as api
    _check_output(args.output)
    b = _run_branch(lambda st: api.sweep(args.config, args.direction, args.step, name=args.name,
                                         harmonics=args.harmonics, omega_min=args.omega_min,
                                         omega_max=args.omega_max, should_stop=st), args.output, stop, "sweep")
    print(_one_line(b, args.output))


def cmd_run(args, stop):
    import hbcont as api
    from .plotting import plot_overview
    import matplotlib
    matplotlib.use("Agg")
    cfg = api.load_config(args.config)
    out = Path(args.output_dir)
    out.mkdir(parents=True, exist_ok=True)
    stem = Path(args.config).stem
    h5 = out / f"{stem}.h5"
    t0 = time.perf_counter()
    b = _run_branch(lambda st: api.trace(cfg, should_stop=st), h5, stop, "trace")
    elapsed = time.perf_counter() - t0
    law = f"p = {b.attrs['p']:g}, q = {b.attrs['q']:g}, " if "p" in b.attrs else ""
    fig, _ = plot_overview([b], title=f"{stem}: {law}H = {b.attrs['harmonics']}")
    png = out / f"{stem}.png"
    _atomic_savefig(fig, png)
    print(f"hbcont run {args.config}: {len(b)} points in {elapsed:.2f} s ({b.termination})")
    print(_text_summary(b.summary(), indent="  "))
    print(f"  wrote {h5} and {png}")


def cmd_study(args, stop):
    from .io.hdf5 import load_study, save_study
    from .parametric import StudyResult, parse_study, study
    _check_output(args.output)
    spec = parse_study(args.study)
    output = Path(args.output)
    resume = None
    if output.exists():
        if not args.resume:
            raise _UsageError(f"-o {output}: exists; continue it with --resume, or choose another file")
        resume = load_study(output)
    saved = {"t": 0.0, "cases": dict(resume.cases) if resume else {}}

    def on_case(case):  # save as cases finish (at most every 2 s), so that a kill loses little
        saved["cases"][case.name] = case
        if time.monotonic() - saved["t"] >= 2.0:
            save_study(StudyResult({n: saved["cases"][n] for n in spec.cases if n in saved["cases"]}, spec.text),
                       output)
            saved["t"] = time.monotonic()

    res = study(spec, workers=args.workers, should_stop=stop, resume=resume, on_case=on_case)
    save_study(res, output)
    n = len(spec.cases)
    print(f"study {args.study}: {len(res.done)} of {n} cases done, {len(res.failed)} failed, "
          f"{len(res.missing)} not run -> {output}")
    for name in res.failed:
        print(f"  {name}: failed: {res.cases[name].error}")
    if res.interrupted:
        raise _Interrupted(f"study interrupted by signal {stop.signal}; {len(res.cases)} of {n} cases saved to "
                           f"{output}; continue with: hbcont study {args.study} -o {output} --resume")
    if res.failed:
        raise _Failure(f"{len(res.failed)} of {n} cases failed (listed above, kept with their partial branches "
                       f"in {output}); the other cases are done")


def cmd_info(args, stop):
    from .io.hdf5 import file_info, is_study_file, load_all, load_study
    info = file_info(args.file)
    branches = load_all(args.file)
    data = {"file": args.file, **info, "branches": [b.summary() for b in branches.values()]}
    study = load_study(args.file) if is_study_file(args.file) else None
    if study is not None:
        data["cases"] = [{"name": c.name, "status": c.status, "error": c.error, "overrides": c.overrides,
                          "seconds": c.seconds, "branches": [b.summary() for b in c.branches]}
                         for c in study.cases.values()]
    if args.json:
        print(json.dumps(data, indent=2, default=str))
        return
    print(f"{args.file}: hbcont {info.get('hbcont_version')} schema {info.get('schema_version')} "
          f"created {info.get('created')}")
    for s in data["branches"]:
        print(_text_summary(s, indent="  "))
    for c in data.get("cases", []):
        print(f"  case {c['name']}: {c['status']}" + (f" ({c['error']})" if c["error"] else "")
              + f", {c['seconds']:.2f} s")
        for s in c["branches"]:
            print(_text_summary(s, indent="    "))


def cmd_plot(args, stop):
    from .io.hdf5 import load_all
    from .plotting import plot_branches
    import matplotlib
    matplotlib.use("Agg")
    _check_output(args.output, (".png", ".pdf", ".svg"))
    branches = load_all(args.file)
    if not branches:
        branches = _study_branches(args.file)
    if not branches:
        raise InputError("file", args.file, "holds no branches to plot")
    if args.branch:
        missing = [n for n in args.branch if n not in branches]
        if missing:
            raise InputError("--branch", missing[0], f"the file holds branches {list(branches)}")
        branches = {n: branches[n] for n in args.branch}
    try:
        fig, _ = plot_branches(branches, args.quantity, db=args.db, title=Path(args.file).name)
    except ValueError as exc:
        raise InputError("--quantity", args.quantity, str(exc)) from None
    _atomic_savefig(fig, Path(args.output))
    print(f"wrote {args.output}")


def _study_branches(path) -> dict:
    """The branches of every case of a study file, labelled "<case> <branch>" (empty for other files)."""
    import copy

    from .io.hdf5 import is_study_file, load_study
    if not is_study_file(path):
        return {}
    out = {}
    for case in load_study(path).cases.values():
        for b in case.branches:
            labelled = copy.copy(b)
            labelled.name = f"{case.name} {b.name}"
            out[labelled.name] = labelled
    return out


def _atomic_savefig(fig, path: Path):
    import os
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}{path.suffix}")
    fig.savefig(tmp, dpi=150)
    os.replace(tmp, path)


def _one_line(b, output):
    extra = ""
    if len(b.folds):
        extra += f", {len(b.folds)} folds"
    if len(b.jumps):
        extra += f", {len(b.jumps)} jumps"
    return f"{b.kind} '{b.name}': {len(b)} points{extra}, {b.termination}; saved to {output}"


def _text_summary(s: dict, indent=""):
    law = f"p = {s['p']}, q = {s['q']}, " if s.get("p") is not None else ""
    lines = [f"{indent}branch '{s['name']}' ({s['kind']}): {s['points']} points, Omega "
             f"{s['omega_range'][0]:.4g}..{s['omega_range'][1]:.4g}, H = {s.get('harmonics')}, "
             f"{law}{s.get('termination')}" if s["points"] else
             f"{indent}branch '{s['name']}' ({s['kind']}): empty"]
    if s.get("max_amplitude"):
        m = s["max_amplitude"]
        lines.append(f"{indent}  max amplitude {m['amplitude']:.6g} at Omega = {m['omega']:.6g}")
    if s.get("max_power_balance_error") is not None:
        lines.append(f"{indent}  power balance closes to {s['max_power_balance_error']:.2e} (relative, worst point)")
    for f in s.get("folds", []):
        lines.append(f"{indent}  fold at Omega = {f['omega']:.10g}, amplitude {f['amplitude']:.6g}")
    for a, b in s.get("jump_regions", []):
        lines.append(f"{indent}  jump region (several solutions): Omega in [{a:.8g}, {b:.8g}]")
    for j in s.get("jumps", []):
        lines.append(f"{indent}  jump between Omega = {j['omega_before']:.6g} and {j['omega_after']:.6g}: "
                     f"amplitude {j['amplitude_before']:.4g} -> {j['amplitude_after']:.4g} ({j['cause']})")
    for bf in s.get("bifurcations", []):
        if bf["kind"] != "fold":  # folds are listed above
            lines.append(f"{indent}  {bf['kind']} at Omega = {bf['omega']:.10g}, amplitude {bf['amplitude']:.6g}")
    if s.get("param"):
        lines.append(f"{indent}  fold curve in {s['param']} over {s.get('param_range')}")
    for c in s.get("cusps", []):
        lines.append(f"{indent}  cusp at {s.get('param')} = {c['param_value']:.10g}, Omega = {c['omega']:.10g} "
                     f"({c['status']})")
    for seg in s.get("segments", []):
        lines.append(f"{indent}  {'stable  ' if seg['stable'] else 'unstable'} Omega {seg['omega_start']:.8g} -> "
                     f"{seg['omega_end']:.8g} ({seg['points']} points)")
    return "\n".join(lines)


COMMANDS = {"trace": cmd_trace, "compare": cmd_compare, "folds": cmd_folds, "timesim": cmd_timesim, "ramp": cmd_ramp,
            "sweep": cmd_sweep, "study": cmd_study, "run": cmd_run, "info": cmd_info, "plot": cmd_plot}


def main(argv=None) -> int:
    parser = build_parser()
    stop = _StopFlag()
    try:
        args = parser.parse_args(argv)
        if not args.command:
            raise _UsageError(f"give a command: one of {', '.join(COMMANDS)} (see `hbcont --help`)")
        if getattr(args, "name", None) is not None:
            from .branch import validate_name
            validate_name(args.name)
        stop.install()
        import warnings
        with warnings.catch_warnings():  # numerical trouble is reported through statuses, not numpy warnings
            warnings.simplefilter("ignore", RuntimeWarning)
            COMMANDS[args.command](args, stop)
        return EXIT_OK
    except (InputError, _UsageError) as exc:
        print(f"hbcont: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except _Failure as exc:
        print(f"hbcont: numerical failure: {exc}", file=sys.stderr)
        return EXIT_FAILURE
    except _Interrupted as exc:
        print(f"hbcont: {exc}", file=sys.stderr)
        return EXIT_INTERRUPTED
    except KeyboardInterrupt:
        print("hbcont: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # e.g. `hbcont info FILE | head`
        sys.stderr.close()
        return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
