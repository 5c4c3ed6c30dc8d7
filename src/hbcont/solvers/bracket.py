"""The Illinois variant of regula falsi: the bracket update shared by the fold and bifurcation locators.

Regula falsi takes s = (a f(b) - b f(a)) / (f(b) - f(a)); when the same end is kept twice in a
row its function value is halved (Dowell & Jarratt 1971), which restores superlinear convergence.
"""
from __future__ import annotations


def falsi_point(a: float, fa: float, b: float, fb: float) -> float:
    """The regula falsi point of the bracket [a, b] with values fa, fb of opposite sign."""
    return (a * fb - b * fa) / (fb - fa)


def illinois_update(a, fa, b, fb, s, fs, side):
    """The new bracket after evaluating f(s) = fs: ``(a, fa, b, fb, side)``.

    ``side`` records which end moved last (-1: b, +1: a, 0: none yet); the end kept twice in a
    row has its value halved.
    """
    if fs * fb > 0:
        b, fb = s, fs
        if side == -1:
            fa *= 0.5
        side = -1
    else:
        a, fa = s, fs
        if side == 1:
            fb *= 0.5
        side = 1
    return a, fa, b, fb, side
