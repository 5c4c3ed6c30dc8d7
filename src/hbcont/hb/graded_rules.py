"""The rules of the graded zero-crossing quadrature: Gauss–Jacobi panels and geometric meshes.

A panel [a, b] is integrated by an n-point rule in tau = (2 theta - a - b) / (b - a) whose
weight absorbs the singular factor of a power law at the panel's ends: ``"left"``
(1 + tau)^(e-1) for a panel that starts at a zero crossing, ``"right"`` (1 - tau)^(e-1),
``"both"`` (1 - tau^2)^(e-1) and ``"none"`` (Gauss–Legendre).  The weights are stored divided
by the Jacobi weight, so a rule integrates ``g(u(theta)) phi(theta)`` directly.

:func:`graded_panels` builds the classical geometric ("hp") mesh for an algebraic
near-singularity at one end of an interval: panels of length L/r, L/r^2, ... down to the
singularity's scale l (Babuška & Guo; Schwab, *p- and hp-Finite Element Methods*, 1998), which
converges exponentially in the number of panels whatever l.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.special import roots_jacobi, roots_legendre

#: the panel kinds of a rule set, by (starts at a zero crossing, ends at one)
SIDES = {(True, True): "both", (True, False): "left", (False, True): "right", (False, False): "none"}


def jacobi_rules(nodes: int, e: float) -> dict:
    """Rules on [-1, 1] for the four panel kinds, weights divided by the Jacobi weight.

    Parameters
    ----------
    nodes : int
        Points per rule.
    e : float
        The law's exponent (the singular factor |u|^(e-1) at a simple zero).

    Returns
    -------
    dict
        ``kind -> (tau, weight)`` for kind in ``"none"``, ``"left"``, ``"right"``, ``"both"``.
    """
    tl, wl = roots_legendre(nodes)
    t_l, w_l = roots_jacobi(nodes, 0.0, e - 1.0)            # weight (1 + tau)^(e-1)
    t_r, w_r = roots_jacobi(nodes, e - 1.0, 0.0)            # weight (1 - tau)^(e-1)
    t_b, w_b = roots_jacobi(nodes, e - 1.0, e - 1.0)
    return {"none": (tl, wl), "left": (t_l, w_l * (1.0 + t_l) ** (1.0 - e)),
            "right": (t_r, w_r * (1.0 - t_r) ** (1.0 - e)), "both": (t_b, w_b * (1.0 - t_b * t_b) ** (1.0 - e))}


class PanelRules:
    """The rule sets of one graded quadrature: ``main`` (n points), ``panel`` (graded panels),
    ``double`` (2n points), ``half`` (n/2, the embedded estimate).

    Parameters
    ----------
    n : int
        Nodes of the plain rule per interval between zero crossings.
    panel_nodes : int
        Nodes per graded panel.
    e : float
        The law's exponent.
    ratio : float
        Geometric grading factor.
    min_scale : float
        Smallest resolved scale.
    """

    def __init__(self, n: int, panel_nodes: int, e: float, ratio: float, min_scale: float):
        self.main = jacobi_rules(n, e)
        self.panel = jacobi_rules(panel_nodes, e)
        self.double = {"both": jacobi_rules(2 * n, e)["both"]}
        self.half = jacobi_rules(max(n // 2, 1), e)["both"]
        tau, w = self.main["both"]
        #: the plain rule followed by the embedded half rule (one synthesis for both), and n
        self.embedded = (np.concatenate([tau, self.half[0]]), np.concatenate([w, self.half[1]]), tau.size)
        self.ratio = ratio
        self.min_scale = min_scale

    def panel_nodes(self, a: float, b: float, size: str, side: str, out: list):
        """Append the (theta, weight) of one panel [a, b] with rule set ``size`` and kind ``side``.

        Parameters
        ----------
        a, b : float
            The panel's ends.
        size : {"main", "panel", "double"}
        side : {"none", "left", "right", "both"}
        out : list
            Receives ``(theta, weight)``.
        """
        tau, w = getattr(self, size)[side]
        mid, half = 0.5 * (a + b), 0.5 * (b - a)
        out.append((mid + half * tau, half * w))

    def _levels(self, length: float, scale: float) -> np.ndarray:
        """Distances L/r, L/r^2, ..., down to the scale (at least one level)."""
        r = self.ratio
        k = max(int(math.ceil(math.log(length / (r * max(scale, self.min_scale))) / math.log(r))), 0)
        return (length / r) * r ** -np.arange(0, k + 1, dtype=float)

    def graded(self, a: float, b: float, end_a: tuple, end_b: tuple, out: list):
        """Append the panels of [a, b], graded towards the ends that carry a near-singularity.

        Parameters
        ----------
        a, b : float
            The interval.
        end_a, end_b : (bool, float, float)
            Per end: (is a zero crossing, scale l of the nearby singularity (inf: none), trigger:
            the end is graded when l < trigger (b - a)).
        out : list
            Receives ``(theta, weight)`` pairs.
        """
        length = b - a
        ga = end_a[1] < end_a[2] * length
        gb = end_b[1] < end_b[2] * length
        if ga and gb:                                   # split in the middle, grade each half
            m = 0.5 * (a + b)
            smooth = (False, math.inf, 0.0)
            self.graded(a, m, end_a, smooth, out)
            self.graded(m, b, smooth, end_b, out)
            return
        if not (ga or gb):
            self.panel_nodes(a, b, "main", SIDES[(end_a[0], end_b[0])], out)
            return
        if ga:
            edges = a + self._levels(length, end_a[1])[::-1]         # a + L/r^(K+1), ..., a + L/r
            self.panel_nodes(a, edges[0], "panel", SIDES[(end_a[0], False)], out)
            for lo, hi in zip(edges[:-1], edges[1:]):
                self.panel_nodes(lo, hi, "panel", "none", out)
            self.panel_nodes(edges[-1], b, "main", SIDES[(False, end_b[0])], out)
            return
        edges = b - self._levels(length, end_b[1])                   # b - L/r, ..., b - L/r^(K+1)
        self.panel_nodes(a, edges[0], "main", SIDES[(end_a[0], False)], out)
        for lo, hi in zip(edges[:-1], edges[1:]):
            self.panel_nodes(lo, hi, "panel", "none", out)
        self.panel_nodes(edges[-1], b, "panel", SIDES[(False, end_b[0])], out)


__all__ = ["PanelRules", "jacobi_rules", "SIDES"]
