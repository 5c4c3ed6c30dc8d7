"""The commands that read and write files: study, info, plot."""
from __future__ import annotations

import contextlib
import json
import time
from pathlib import Path

from ..errors import InputError
from .cluster import dask_client
from .runtime import atomic_savefig, check_output, Failure, Interrupted, UsageError
from .text import short_message, text_summary


def cmd_study(args, stop):
    """``hbcont study STUDY.toml -o OUT.h5``: every case of a study, saved as cases finish."""
    from ..io.study_file import load_study, save_study
    from ..parametric import StudyResult, parse_study, study
    check_output(args.output)
    spec = parse_study(args.study)
    output = Path(args.output)
    resume = None
    if output.exists():
        if not args.resume:
            raise UsageError(f"-o {output}: exists; continue it with --resume, or choose another file")
        resume = load_study(output)
    saved = {"t": 0.0, "cases": dict(resume.cases) if resume else {}}

    def on_case(case):  # save as cases finish (at most every 2 s), so that a kill loses little
        saved["cases"][case.name] = case
        if time.monotonic() - saved["t"] >= 2.0:
            save_study(StudyResult({n: saved["cases"][n] for n in spec.cases if n in saved["cases"]}, spec.text),
                       output)
            saved["t"] = time.monotonic()

    if args.scheduler and args.workers:
        raise UsageError("--workers sets the local process pool; with --scheduler the cluster has its workers")
    with contextlib.ExitStack() as stack:
        client = stack.enter_context(dask_client(args.scheduler)) if args.scheduler else None
        res = study(spec, workers=args.workers, client=client, should_stop=stop, resume=resume, on_case=on_case,
                    progress=args.progress)
    save_study(res, output)
    n = len(spec.cases)
    print(f"study {args.study}: {len(res.done)} of {n} cases done, {len(res.failed)} failed, "
          f"{len(res.missing)} not run -> {output}")
    for name in res.failed:
        print(f"  {name}: failed: {short_message(res.cases[name].error)}")
    if res.interrupted:
        raise Interrupted(f"study interrupted by signal {stop.signal}; {len(res.cases)} of {n} cases saved to "
                           f"{output}; continue with: hbcont study {args.study} -o {output} --resume")
    if res.failed:
        raise Failure(f"{len(res.failed)} of {n} cases failed (listed above, kept with their partial branches "
                       f"in {output}); the other cases are done")


def cmd_info(args, stop):
    """``hbcont info FILE``: describe an hbcont HDF5 file (``--json`` for machine-readable output)."""
    from ..io.hdf5 import file_info, load_all
    from ..io.orbit_file import load_orbits
    from ..io.study_file import is_study_file, load_study
    from .orbit import orbit_line
    info = file_info(args.file)
    branches = load_all(args.file)
    data = {"file": args.file, **info, "branches": [b.summary() for b in branches.values()]}
    orbits = load_orbits(args.file)
    if orbits:
        data["orbits"] = [o.summary() for o in orbits.values()]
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
        print(text_summary(s, indent="  "))
    for o in orbits.values():
        print(orbit_line(o, indent="  orbit "))
    for c in data.get("cases", []):
        print(f"  case {c['name']}: {c['status']}" + (f" ({c['error']})" if c["error"] else "")
              + f", {c['seconds']:.2f} s")
        for s in c["branches"]:
            print(text_summary(s, indent="    "))


def cmd_plot(args, stop):
    """``hbcont plot FILE -o FIG``: the branches of a file; a study file's cases; fold curves in (Omega, param)."""
    from ..io.hdf5 import load_all
    from ..plotting import plot_branches, plot_fold_curves, plot_study
    import matplotlib
    matplotlib.use("Agg")
    check_output(args.output, (".png", ".pdf", ".svg"))
    branches = load_all(args.file)
    study = not branches
    if study:
        branches = study_branches(args.file)
    if not branches:
        raise InputError("file", args.file, "holds no branches to plot")
    if args.branch:
        missing = [n for n in args.branch if n not in branches]
        if missing:
            raise InputError("--branch", missing[0], f"the file holds branches {list(branches)}")
        branches = {n: branches[n] for n in args.branch}
    quantities = args.quantity or ["amplitude"]
    title = Path(args.file).name
    try:
        if all(b.kind == "fold-curve" for b in branches.values()) and not args.quantity:
            fig, _ = plot_fold_curves(branches, title=f"{title}: folds in (Omega, parameter), cusps marked")
        elif study:
            fig, _ = plot_study(_one_per_case(branches), quantities, db=args.db, zoom=args.zoom, title=title)
        else:
            fig, _ = plot_branches(branches, quantities, db=args.db, zoom=args.zoom, title=title)
    except ValueError as exc:
        raise InputError("--quantity", ",".join(quantities), str(exc)) from None
    atomic_savefig(fig, Path(args.output))
    print(f"wrote {args.output}")


def _one_per_case(branches: dict) -> dict:
    """Study branches labelled by their case alone when every case has one branch."""
    cases = [label.rsplit(" ", 1)[0] for label in branches]
    if len(set(cases)) == len(cases):
        return dict(zip(cases, branches.values()))
    return branches


def study_branches(path) -> dict:
    """The branches of every case of a study file, labelled "<case> <branch>".

    Parameters
    ----------
    path : str or Path
        An hbcont HDF5 file.

    Returns
    -------
    dict
        Label -> Branch; empty for a file that is not a study file.
    """
    import copy

    from ..io.study_file import is_study_file, load_study
    if not is_study_file(path):
        return {}
    out = {}
    for case in load_study(path).cases.values():
        for b in case.branches:
            labelled = copy.copy(b)
            labelled.name = f"{case.name} {b.name}"
            out[labelled.name] = labelled
    return out




def cmd_export(args, stop):
    """``hbcont export FILE --csv DIR``: every branch (of every case of a study file) as CSV files."""
    from ..io.csv_export import export_csv
    from ..io.hdf5 import load_all
    if Path(args.csv).exists() and not Path(args.csv).is_dir():
        raise UsageError(f"--csv {args.csv}: exists and is not a folder")
    branches = load_all(args.file) or study_branches(args.file)
    if not branches:
        raise InputError("file", args.file, "holds no branches to export")
    try:
        written = export_csv(branches, args.csv)
    except ValueError as exc:
        raise InputError("file", args.file, str(exc)) from None
    print(f"wrote {len(written)} CSV files to {args.csv} ({len(branches)} branches)")
    for p in written:
        print(f"  {p.name}")
