"""The regression cases: the benchmark branches whose results must not change by accident.

Each case is a small function returning a dict name -> Branch computed through the public
API only.  ``generate.py`` writes them to ``data/<case>.h5``; ``test_regression.py``
recomputes them and compares every stored array to 1e-12 relative.  A change that is meant
to alter a case's numbers regenerates its file in the same commit and says why.
"""
from __future__ import annotations

from pathlib import Path

import hbcont

REPO = Path(__file__).resolve().parents[2]
PAPER = REPO / "studies" / "paper" / "paper.toml"
DUFFING = REPO / "studies" / "examples" / "duffing.toml"
RIGID = REPO / "studies" / "stability" / "cases" / "rigid_p1_q2.toml"
FLEXIBLE = REPO / "studies" / "stability" / "cases" / "flexible_p1_q2.toml"
#: the p, q grid of studies/stability (flexible ship, H = 3, Omega from 0.2)
PQ_GRID = [(p, q) for p in (0.5, 1.0, 2.0) for q in (0.5, 1.0, 2.0)]


def _trace(cfg, **kw):
    return {"continuation": hbcont.trace(cfg, raise_on_failure=False, **kw)}


def duffing_h1():
    return _trace(DUFFING, harmonics=1)


def duffing_h5():
    return _trace(DUFFING, harmonics=5)


def ship_q2_h1():
    out = _trace(PAPER, harmonics=1)
    for direction in ("up", "down"):
        b = hbcont.sweep(PAPER, direction, 0.005, raise_on_failure=False)
        out[b.name] = b
    return out


def ship_paper_h1():
    return _trace(PAPER, harmonics=1, method="paper")


def ship_q2_h7():
    return _trace(PAPER, harmonics=7)


def rigid_q2_h7():
    return _trace(RIGID, harmonics=7)


def duffing_fold_curve():
    curves = hbcont.fold_curves(DUFFING, "duffing.damping", (0.02, 0.4), harmonics=1)
    return {c.name: c for c in curves}


def _pq_case(p, q):
    def case():
        cfg = hbcont.load_config(FLEXIBLE).set_value("isolator.p", p).set_value("isolator.q", q)
        return _trace(cfg, harmonics=3, omega_min=0.2)
    case.__name__ = f"pq_p{p:g}_q{q:g}"
    return case


CASES = {f.__name__: f for f in (duffing_h1, duffing_h5, ship_q2_h1, ship_paper_h1, ship_q2_h7, rigid_q2_h7, duffing_fold_curve)}
CASES.update({c.__name__: c for c in (_pq_case(p, q) for p, q in PQ_GRID)})
