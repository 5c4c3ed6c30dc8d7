"""Plain-text summaries of branches for the terminal (``hbcont info``, the lines after a run)."""
from __future__ import annotations

import logging

from ..analyses.landings import describe

#: a message longer than this is cut at a clause boundary on stderr; the whole text goes to the log (-v)
MESSAGE_CHARS = 240
log = logging.getLogger("hbcont.cli")


def short_message(message: str, limit: int = MESSAGE_CHARS) -> str:
    """``message`` cut to its first clauses (``"; "``-separated) within ``limit`` characters.

    A cut message ends with a pointer to ``-v``, and the whole message is logged (INFO), so
    that ``-v`` shows it; a message within the limit is returned as it is.

    Parameters
    ----------
    message : str
    limit : int
        Characters kept at most (default :data:`MESSAGE_CHARS`), the first clause always.

    Returns
    -------
    str
    """
    message = " ".join(str(message).split())
    if len(message) <= limit:
        return message
    clauses = message.split("; ")
    kept = clauses[0]
    for c in clauses[1:]:
        if len(kept) + 2 + len(c) > limit:
            break
        kept += "; " + c
    log.info("the whole message: %s", message)
    return kept + " [...; the whole message with -v]"


def one_line(b, output):
    """The one-line report printed after a run: kind, name, points, folds, jumps, termination, file.

    Parameters
    ----------
    b : Branch
    output : str or Path
        Where it was saved.

    Returns
    -------
    str
    """
    extra = ""
    if len(b.folds):
        extra += f", {len(b.folds)} folds"
    if len(b.jumps):
        extra += f", {len(b.jumps)} jumps"
    return f"{b.kind} '{b.name}': {len(b)} points{extra}, {b.termination}; saved to {output}"


def text_summary(s: dict, indent=""):
    """Plain-text lines of a branch summary (:meth:`Branch.summary`) for ``hbcont info`` and ``hbcont run``.

    Parameters
    ----------
    s : dict
        The summary.
    indent : str
        Prefix of every line (default "").

    Returns
    -------
    str
    """
    law = f"p = {s['p']}, q = {s['q']}, " if s.get("p") is not None else ""
    if int(s.get("period") or 1) > 1:
        law = f"period {s['period']} (harmonics of Omega/{s['period']}), " + law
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
    for seed in s.get("seeds", []):
        lines.append(f"{indent}  seeded by the {seed}")
    if s.get("switched_from"):
        w = s["switched_from"]
        lines.append(f"{indent}  switched from the {w['kind']} at Omega = {w['omega']:.10g} of {w['branch']} "
                     f"(point {w['index']})")
    for row in s.get("landings", []):
        lines.append(f"{indent}  {describe(row)}")
    for seg in s.get("segments", []):
        lines.append(f"{indent}  {'stable  ' if seg['stable'] else 'unstable'} Omega {seg['omega_start']:.8g} -> "
                     f"{seg['omega_end']:.8g} ({seg['points']} points)")
    return "\n".join(lines)


