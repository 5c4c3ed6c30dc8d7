"""The ``hbcont`` command (design.md section 4.2).

Exit status: 0 success, 2 bad input (one line on stderr, no traceback),
1 numerical failure (what failed and where the partial result was saved),
130 interrupted (SIGINT/SIGTERM; the partial result is saved first).
"""
from __future__ import annotations

import sys

from ..errors import InputError
from .compute import cmd_compare, cmd_folds, cmd_ramp, cmd_run, cmd_sweep, cmd_timesim, cmd_trace
from .files import cmd_export, cmd_info, cmd_plot, cmd_study
from .orbits import cmd_landings, cmd_switch
from .orbit import cmd_orbit
from .parser import build_parser
from .progress import ProgressBars, bars_wanted, configure_logging, reset_logging
from .runtime import EXIT_FAILURE, EXIT_INPUT, EXIT_INTERRUPTED, EXIT_OK, Failure, Interrupted, StopFlag, UsageError


COMMANDS = {"trace": cmd_trace, "compare": cmd_compare, "folds": cmd_folds, "timesim": cmd_timesim, "ramp": cmd_ramp,
            "sweep": cmd_sweep, "landings": cmd_landings, "switch": cmd_switch, "study": cmd_study, "run": cmd_run,
            "info": cmd_info, "plot": cmd_plot, "export": cmd_export, "orbit": cmd_orbit}


def main(argv=None) -> int:
    """Run the ``hbcont`` command with ``argv`` (default ``sys.argv[1:]``).

    Parameters
    ----------
    argv : list of str, optional

    Returns
    -------
    int
        The exit status: 0 success, 2 bad input, 1 numerical failure, 130 interrupted.
    """
    parser = build_parser()
    stop = StopFlag()
    try:
        args = parser.parse_args(argv)
        if not args.command:
            raise UsageError(f"give a command: one of {', '.join(COMMANDS)} (see `hbcont --help`)")
        if getattr(args, "name", None) is not None:
            from ..branch import validate_name
            validate_name(args.name)
        configure_logging(getattr(args, "verbose", 0))
        stop.install()
        import warnings
        with warnings.catch_warnings(), ProgressBars(bars_wanted(args)) as bars:
            warnings.simplefilter("ignore", RuntimeWarning)  # numerical trouble is reported through statuses
            args.progress = bars
            COMMANDS[args.command](args, stop)
        return EXIT_OK
    except (InputError, UsageError) as exc:
        print(f"hbcont: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except Failure as exc:
        print(f"hbcont: numerical failure: {exc}", file=sys.stderr)
        return EXIT_FAILURE
    except Interrupted as exc:
        print(f"hbcont: {exc}", file=sys.stderr)
        return EXIT_INTERRUPTED
    except KeyboardInterrupt:
        print("hbcont: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # e.g. `hbcont info FILE | head`
        sys.stderr.close()
        return EXIT_OK
    finally:
        reset_logging()

