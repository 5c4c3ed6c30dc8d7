"""A whole response curve: its first piece, disconnected pieces at the window ends, isolated branches.

A frequency response can enter the window in several disconnected pieces (past a fold
that lies outside the window, or on both sides of a point the corrector cannot cross),
and it can have isolated closed branches (isolas) that touch neither end.  The functions
here find them with the fresh starts of the system (:meth:`candidate_starts`: the linear
response and every first-harmonic solution of an amplitude scan), trace each by
:func:`~hbcont.continuation.palc.continue_branch`, and join the pieces into one
:class:`~hbcont.continuation.palc.ContinuationResult` whose ``counters["piece_starts"]``
marks where each piece starts.

Generic over :class:`hbcont._typing.StartingResidual`: never imports ``hb``.
"""
from __future__ import annotations

import logging

import numpy as np

from ..errors import Termination
from ..options import ContinuationOptions, NewtonOptions, PieceOptions
from ..solvers.newton import newton
from .palc import ContinuationResult, continue_branch
from .through import continue_through, is_closed  # noqa: F401  (re-exported: the jumps study uses them here)

log = logging.getLogger(__name__)

TINY = np.finfo(float).tiny


def continue_explained(system, x0, lam0, lam1, opts: ContinuationOptions, should_stop,
                       progress=None) -> ContinuationResult:
    """:func:`continue_branch` in Omega; a collapsed step size is explained where the system can
    (``system.stall_note``: e.g. a force law grazing zero).

    Parameters
    ----------
    system : StartingResidual
    x0 : (n,) array
        Start point, corrected at fixed ``lam0``.
    lam0, lam1 : float
        Start frequency Omega and the end aimed at.
    opts : ContinuationOptions
    should_stop : callable or None
        ``should_stop() -> bool``, polled before every step.
    progress : callable, optional
        ``progress(Progress)`` after every accepted point (:mod:`hbcont.progress`).

    Returns
    -------
    ContinuationResult
    """
    result = continue_branch(system, x0, lam0, lam1, options=opts, should_stop=should_stop, lam_name="Omega",
                             progress=progress)
    if result.termination in (Termination.DS_BELOW_MIN, Termination.MAX_STEPS) and len(result.lam):
        note = system.stall_note(result.x[-1], result.lam[-1])
        if note:
            log.info("why the step size collapsed: %s", note)
            result.message += "; " + note
    return result


def start_and_continue(system, lam0, lam1, opts: ContinuationOptions, should_stop,
                       progress=None) -> ContinuationResult:
    """Continue from the first candidate start at lam0 that converges (the linear response first).

    Parameters
    ----------
    system : StartingResidual
    lam0, lam1 : float
        Start frequency Omega and the end aimed at.
    opts : ContinuationOptions
    should_stop : callable or None
    progress : callable, optional
        As for :func:`continue_explained`.

    Returns
    -------
    ContinuationResult or None
        The first run that did not end with ``START_FAILED``, else the last one (``START_FAILED``);
        None when the system proposes no start.
    """
    result = None
    for x0 in system.candidate_starts(lam0):
        result = continue_explained(system, x0, lam0, lam1, opts, should_stop, progress)
        if result.termination is not Termination.START_FAILED:
            break
        log.info("start at Omega = %.10g did not converge; trying the next candidate start", lam0)
    return result


def add_other_pieces(system, first, lam0, lam1, opts, should_stop, options: PieceOptions = PieceOptions(),
                     progress=None):
    """Trace the solutions at the window ends that the first piece does not contain.

    At ``lam1``, then at ``lam0``, every candidate start is corrected by Newton at that frequency;
    a converged solution that is not a stored point of a piece (:func:`has_point`) is continued
    towards the other end and kept as a piece when the run has more than one point.

    Parameters
    ----------
    system : StartingResidual
    first : ContinuationResult
        The piece traced from ``lam0``.
    lam0, lam1 : float
        The window ends (frequency Omega), as given to :func:`trace_window`.
    opts : ContinuationOptions
    should_stop : callable or None
        ``should_stop() -> bool``, polled before every start and step.
    options : PieceOptions
        ``max_pieces`` (pieces in all, ``first`` included), ``point_rtol``, ``lam_rtol``.
    progress : callable, optional
        As for :func:`continue_explained`.

    Returns
    -------
    ContinuationResult
        ``first`` itself when no piece was added, else :func:`join_pieces` of all (``first`` first).
    """
    pieces = [first]
    for edge, other in ((lam1, lam0), (lam0, lam1)):
        for x0 in system.candidate_starts(edge):
            if len(pieces) >= options.max_pieces or (should_stop is not None and should_stop()):
                break
            sol = newton(lambda z: system.linearize(z, edge, False)[:2], x0, NewtonOptions(),
                         residual=lambda z: system.residual(z, edge))
            if not sol.converged or any(has_point(p, sol.x, edge, options) for p in pieces):
                continue
            piece = continue_explained(system, sol.x, edge, other, opts, should_stop, progress)
            if len(piece.lam) > 1:
                log.info("another piece from Omega = %.10g: %d points", edge, len(piece.lam))
                pieces.append(piece)
    return pieces[0] if len(pieces) == 1 else join_pieces(pieces)


def crossing_states(result: ContinuationResult, lam) -> list:
    """Interpolated branch states where the branch crosses ``lam`` (never across pieces).

    Parameters
    ----------
    result : ContinuationResult
        Its ``counters["piece_starts"]`` (if any) mark where the pieces start.
    lam : float
        The frequency Omega.

    Returns
    -------
    list of (n,) arrays
        Linear between consecutive points on either side of ``lam`` (or on it), in point order; a
        point exactly at ``lam`` comes once for each segment it ends.
    """
    starts = set(result.counters.get("piece_starts", [0])[1:])
    d = result.lam - lam
    out = []
    for i in np.nonzero(np.sign(d[:-1]) * np.sign(d[1:]) <= 0)[0]:
        if i + 1 in starts or d[i] == d[i + 1]:
            continue
        s = d[i] / (d[i] - d[i + 1])
        out.append(result.x[i] + s * (result.x[i + 1] - result.x[i]))
    return out


def distinct_solutions(system, lam, options: PieceOptions = PieceOptions()) -> list:
    """Every distinct solution at ``lam`` reached by Newton from the system's candidate starts.

    Parameters
    ----------
    system : StartingResidual
    lam : float
        The frequency Omega (fixed during Newton).
    options : PieceOptions
        ``same_rtol``: a solution closer than this (relative to its size) to an earlier one is the same.

    Returns
    -------
    list of (n,) arrays
    """
    sols = []
    for x0 in system.candidate_starts(lam):
        r = newton(lambda z: system.linearize(z, lam, False)[:2], x0, NewtonOptions(),
                   residual=lambda z: system.residual(z, lam))
        if r.converged and not any(np.linalg.norm(r.x - s) <= options.same_rtol * max(np.linalg.norm(s), TINY)
                                   for s in sols):
            sols.append(r.x)
    return sols


def add_isolas(system, result, lam0, lam1, opts, should_stop, options: PieceOptions = PieceOptions(),
               progress=None):
    """Trace solutions that the branch does not contain (isolated closed curves).

    At ``options.isola_frequencies`` frequencies spread over the window, the solutions
    reachable from the fresh starts are counted and compared with the branch's crossings;
    every solution the branch misses starts a new piece, followed until it closes.

    Parameters
    ----------
    system : StartingResidual
    result : ContinuationResult
        The curve traced so far (it may already hold several pieces).
    lam0, lam1 : float
        The window ends (frequency Omega), either order.
    opts : ContinuationOptions
    should_stop : callable or None
        ``should_stop() -> bool``, polled at every frequency and step.
    options : PieceOptions
        ``isola_frequencies``, ``max_isolas``, ``same_rtol``, ``on_piece_rtol``, ``min_isola_points``.
    progress : callable, optional
        As for :func:`continue_explained`.

    Returns
    -------
    ContinuationResult
        ``result`` itself when no isola was found, else all pieces joined (:func:`join_pieces`).
    """
    lo, hi = min(lam0, lam1), max(lam0, lam1)
    pieces = [result]
    grid = np.linspace(lo, hi, options.isola_frequencies + 2)[1:-1]
    for lam in grid:
        if len(pieces) > options.max_isolas or (should_stop is not None and should_stop()):
            break
        sols = distinct_solutions(system, lam, options)
        while True:
            on = [x for p in pieces for x in crossing_states(p, lam)]
            if len(sols) <= len(on):
                break
            dist = [min((np.linalg.norm(x - y) / max(np.linalg.norm(x), TINY) for y in on), default=np.inf)
                    for x in sols]
            k = int(np.argmax(dist))
            if dist[k] < options.on_piece_rtol:  # every solution is (to interpolation accuracy) on a traced piece
                break
            iso = continue_branch(system, sols[k], lam, hi, options=opts, should_stop=should_stop,
                                  window=(lo, hi), lam_name="Omega", closed=True, progress=progress)
            if len(iso.lam) < options.min_isola_points:
                break
            log.info("isola through Omega = %.10g: %d points", lam, len(iso.lam))
            pieces.append(iso)
    return pieces[0] if len(pieces) == 1 else join_pieces(flatten_pieces(pieces))


def flatten_pieces(pieces) -> list:
    """Split already-joined results back into their pieces (for a new join).

    Parameters
    ----------
    pieces : list of ContinuationResult

    Returns
    -------
    list of ContinuationResult
        Unjoined results as they are; a joined one split at its ``piece_starts`` (fold indices from each piece's
        start), each piece with the joined termination, message and counters (without ``piece_starts``).
    """
    out = []
    for p in pieces:
        starts = p.counters.get("piece_starts", [0])
        if len(starts) == 1:
            out.append(p)
            continue
        ends = list(starts[1:]) + [len(p.lam)]
        for a, b in zip(starts, ends):
            folds = [(i - a, f) for i, f in p.folds if a <= i < b]
            out.append(ContinuationResult(p.lam[a:b], p.x[a:b], p.tangent[a:b], folds, p.termination, p.message,
                                          {k: v for k, v in p.counters.items() if k != "piece_starts"}))
    return out


def has_point(piece, x, lam, options: PieceOptions = PieceOptions()) -> bool:
    """Is (x, lam) one of the stored points of ``piece``?

    Parameters
    ----------
    piece : ContinuationResult
    x : (n,) array
    lam : float
    options : PieceOptions
        A point matches when its parameter is within ``lam_rtol`` (relative to max(1, |lam|)) and
        its state within ``point_rtol`` (relative to |x|, 2-norms).

    Returns
    -------
    bool
    """
    at = np.nonzero(np.abs(piece.lam - lam) <= options.lam_rtol * max(1.0, abs(lam)))[0]
    scale = max(np.linalg.norm(x), TINY)
    return any(np.linalg.norm(piece.x[i] - x) <= options.point_rtol * scale for i in at)


def join_pieces(pieces) -> ContinuationResult:
    """Disconnected pieces of one response curve; ``counters["piece_starts"]`` marks where each starts.

    The termination is the first failing piece's, else ``REACHED_END`` if any piece reached
    the end of the window, else the first piece's.

    Parameters
    ----------
    pieces : list of ContinuationResult

    Returns
    -------
    ContinuationResult
        Points and tangents concatenated, fold indices shifted, numeric counters summed (``last_ds``
        the last piece's), the message ``"<k> pieces; piece 1: ...; piece 2: ..."``.
    """
    starts, folds, lams, xs, ts, msgs = [], [], [], [], [], []
    counters = {}
    n = 0
    for k, p in enumerate(pieces):
        starts.append(n)
        folds.extend((i + n, f) for i, f in p.folds)
        lams.append(p.lam)
        xs.append(p.x)
        ts.append(p.tangent)
        msgs.append(f"piece {k + 1}: {p.message}")
        for key, v in p.counters.items():
            if isinstance(v, (int, float)) and key != "last_ds":
                counters[key] = counters.get(key, 0) + v
        n += len(p.lam)
    counters["piece_starts"] = starts
    counters["last_ds"] = pieces[-1].counters.get("last_ds")
    failed = [p.termination for p in pieces if not p.termination.success]
    term = failed[0] if failed else pieces[0].termination
    if not failed and any(p.termination is Termination.REACHED_END for p in pieces):
        term = Termination.REACHED_END
    return ContinuationResult(np.concatenate(lams), np.concatenate(xs), np.concatenate(ts), folds, term,
                              f"{len(pieces)} pieces; " + "; ".join(msgs), counters)


def trace_window(system, lam0, lam1, opts: ContinuationOptions, should_stop, *, pieces: bool = True,
                 isolas: bool = False, piece_options: PieceOptions = PieceOptions(),
                 progress=None) -> ContinuationResult:
    """The whole response curve in the window from lam0 towards lam1.

    The first piece from the first converging start at lam0; then (``pieces``) the
    solutions at both window ends that it misses, each traced into the window (also
    when the first piece stalled inside the window: the rest is traced from the other
    end); then (``isolas``) the isolated branches (:func:`add_isolas`).

    Parameters
    ----------
    system : StartingResidual
    lam0, lam1 : float
        Start and far end of the window in frequency Omega.
    opts : ContinuationOptions
    should_stop : callable or None
        ``should_stop() -> bool``, polled before every step.
    pieces : bool
        Add the pieces at the window ends (default True).
    isolas : bool
        Search for isolas (default False; only when the curve so far ended successfully).
    piece_options : PieceOptions
    progress : callable, optional
        ``progress(Progress)`` after every accepted point of every piece (:mod:`hbcont.progress`).

    Returns
    -------
    ContinuationResult
        With ``counters["piece_starts"]`` when pieces were joined.
    """
    result = start_and_continue(system, lam0, lam1, opts, should_stop, progress)
    if pieces and (result.termination in (Termination.LEFT_WINDOW, Termination.REACHED_END)
                   or (result.termination is Termination.DS_BELOW_MIN and len(result.lam))):
        result = add_other_pieces(system, result, lam0, lam1, opts, should_stop, piece_options, progress)
    if isolas and result.termination.success:
        result = add_isolas(system, result, lam0, lam1, opts, should_stop, piece_options, progress)
    return result


__all__ = ["trace_window", "start_and_continue", "continue_explained", "add_other_pieces", "add_isolas",
           "continue_through", "is_closed",
           "crossing_states", "distinct_solutions", "flatten_pieces", "join_pieces", "has_point"]
