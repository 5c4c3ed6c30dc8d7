"""Options of the harmonic-balance discretisation."""
from __future__ import annotations

from dataclasses import dataclass

from ..checks import check, count, positive
from .base import _Options

#: the quadratures of :func:`hbcont.hb.aft.make_quadrature`
QUADRATURES = ("auto", "uniform", "zero-crossing", "closed-form", "graded")


@dataclass(frozen=True)
class HBOptions(_Options):
    """The harmonic-balance discretisation (:mod:`hbcont.hb`).

    Attributes
    ----------
    time_samples : int
        N of the sample grid that carries the uniform AFT and brackets the zero
        crossings; 0 (default) takes ``max(min_time_samples, samples_per_coefficient (2H+1))``.
    min_time_samples, samples_per_coefficient : int
        See ``time_samples`` (defaults 64 and 8).
    quadrature : {"auto", "uniform", "zero-crossing", "graded"}
        How force laws are integrated (:func:`hbcont.hb.aft.make_quadrature`): "auto"
        (default) is exact for linear laws, the minimal uniform grid for polynomial
        laws, the closed form between zero crossings for even integer power laws
        (u|u|, u|u|^3, ...: :mod:`hbcont.hb.polynomial_force`), the graded zero-crossing
        quadrature for laws with an unbounded slope (exponent < 1, :mod:`hbcont.hb.graded`),
        the zero-crossing Gauss–Jacobi quadrature otherwise; "closed-form" forces the closed
        form (even integer exponents only); "graded" uses the graded quadrature for every
        non-polynomial law; "zero-crossing" uses the plain Gauss–Jacobi rule for every
        non-linear law (not accurate next to a grazing point, kept for comparisons).
    nodes : int
        Gauss–Jacobi nodes per interval between zero crossings; 0 (default) takes
        ``max(min_nodes, nodes_per_harmonic H)``.
    min_nodes, nodes_per_harmonic : int
        See ``nodes`` (defaults 32 and 4: at H = 41, 32 nodes left errors of 1e-4).
    zero_iterations : int
        Newton iterations (safeguarded by bisection) refining each zero crossing (default 40).
    zero_step : float
        A zero is converged when the Newton step in the phase is below ``zero_step / sqrt(H)``
        (default 1e-8: the next error is about H step^2, i.e. 1e-16).
    closed_form_zero_tol : float
        The closed form accepts a zero crossing when its next Newton step is below this
        [rad] (default 1e-8: a zero error delta changes the Jacobian by about 4 delta^2
        relative, the force by O(delta^3), measured on the ship's orbits).
    closed_form_polish : int
        Newton steps of the closed form's zero search before the safeguarded Newton of the
        Gauss–Jacobi quadrature takes over (default 6).
    slope_floor : float
        Where a one-signed power law with exponent < 1 has its slope evaluated on the
        grid, |u| is floored at this fraction of max |u| (default 1e-12; the documented
        regularisation of an orbit that touches zero between samples).
    grazing_threshold : float
        A law with exponent < 1 "grazes" zero when its signal's smallest |local extremum|
        is below this fraction of its maximum (default 1e-4).
    grazing_samples : int
        Samples per period of the grazing diagnostic (default 8192).
    scan_per_decade, scan_decades : float
        Amplitude scan of the fresh starts of one-coordinate MDOF models: points per decade
        (default 40) over this many decades around the linear response (default 9).
    peak_samples_per_harmonic : int
        Grid of the peak search max |u(theta)| per harmonic (default 64; refined by Newton).
    peak_newton : int
        Newton steps refining the peak (default 4).
    graded_estimate_tol : float
        Graded quadrature (:mod:`hbcont.hb.graded`): an interval between zero crossings keeps
        the plain n-point Gauss–Jacobi rule when the embedded n/2-point rule agrees with it
        to this, relative to the largest force coefficient (default 1e-7: with spectral
        convergence the n-point error is then ~1e-14) and no geometric trigger fires ...
    graded_estimate_tol2 : float
        ... a 2n-point rule when the estimate is below this, the interval has no narrow feature
        and the 2n-point rule is resolved (default 1e-4); graded panels otherwise.
    graded_target : float
        The 2n-point rule is resolved when its difference d to the n-point rule satisfies
        d^2 / estimate < graded_target (default 1e-15: the next error for a convergence rate that
        does not slow down with n).
    graded_trigger : float
        A complex zero a + ib of u (or a valley of |u| of scale l) inside an interval of length L
        is a narrow feature when b (or l) < graded_trigger L (default 0.25) ...
    graded_trigger_zero : float
        ... and a zero crossing whose nearest other zero (real, complex or of the local cubic
        Taylor model) lies within graded_trigger_zero L (default 0.05).
    graded_ratio : float
        Geometric grading factor of the panels towards a near-singular point (default 4).
    graded_panel_nodes : int
        Gauss nodes per graded panel (default 16).
    graded_strip : float
        Complex zeros with 0 < Im theta < graded_strip are considered (default 1.6).
    graded_min_scale : float
        Smallest resolved scale in theta (default 1e-12; the floor at an exact tangency).
    graded_triple_scale : float
        A root of the local cubic Taylor polynomial at a zero crossing counts (a zero where an
        extremum pair is being born) when it lies within graded_triple_scale / H (default 0.5).
    graded_grid_scale : float
        One-signed signals keep the trapezoidal rule on the grid when every valley of |u| has a
        scale above graded_grid_scale / N (default 40: the rule's error is then ~e^-40).
    graded_coefficient_floor : float
        Polynomial coefficients below this fraction of the largest are dropped before the
        complex zeros are computed (default 1e-14).
    graded_same_zero : float
        A complex zero closer than this to the real axis and to a real zero crossing is that
        crossing (default 1e-6).
    hysteresis_samples : int
        N of the grid on which a hysteretic law (the Jenkins element) is marched
        (:mod:`hbcont.hb.hysteresis`); 0 (default) takes
        ``max(min_hysteresis_samples, hysteresis_per_coefficient (2H+1))``.
    min_hysteresis_samples, hysteresis_per_coefficient : int
        See ``hysteresis_samples`` (defaults 1024 and 32: the stick-slip transitions fall
        between samples, so the error falls like N^-2, about 1e-5 relative at N = 1024).
    hysteresis_reset : float
        In the variational equations, the perturbation of a slipping Jenkins element's force
        decays at this rate times the fastest harmonic of the coefficients (default 4: the
        jump to zero at the start of slip, :mod:`hbcont.hb.mdof_variational`).
    ramp_first, ramp_growth, ramp_min_growth : float
        The force-ramp start of MDOF models (:func:`hbcont.hb.mdof_starts.force_ramp_start`):
        the first fraction of the force (default 1e-3), the factor between fractions
        (default 4, square-rooted after a failed solve) and the factor below which the
        ramp gives up (default 1.001).
    """

    time_samples: int = 0
    min_time_samples: int = 64
    samples_per_coefficient: int = 8
    quadrature: str = "auto"
    nodes: int = 0
    min_nodes: int = 32
    nodes_per_harmonic: int = 4
    zero_iterations: int = 40
    zero_step: float = 1e-8
    closed_form_zero_tol: float = 1e-8
    closed_form_polish: int = 6
    slope_floor: float = 1e-12
    grazing_threshold: float = 1e-4
    grazing_samples: int = 8192
    scan_per_decade: int = 40
    scan_decades: float = 9.0
    peak_samples_per_harmonic: int = 64
    peak_newton: int = 4
    graded_estimate_tol: float = 1e-7
    graded_estimate_tol2: float = 1e-4
    graded_target: float = 1e-15
    graded_trigger: float = 0.25
    graded_trigger_zero: float = 0.05
    graded_ratio: float = 4.0
    graded_panel_nodes: int = 16
    graded_strip: float = 1.6
    graded_min_scale: float = 1e-12
    graded_triple_scale: float = 0.5
    graded_grid_scale: float = 40.0
    graded_coefficient_floor: float = 1e-14
    graded_same_zero: float = 1e-6
    hysteresis_samples: int = 0
    min_hysteresis_samples: int = 1024
    hysteresis_per_coefficient: int = 32
    hysteresis_reset: float = 4.0
    ramp_first: float = 1e-3
    ramp_growth: float = 4.0
    ramp_min_growth: float = 1.001

    def __post_init__(self):
        count("hb.time_samples", self.time_samples, 0)
        count("hb.nodes", self.nodes, 0)
        count("hb.hysteresis_samples", self.hysteresis_samples, 0)
        for name in ("min_time_samples", "samples_per_coefficient", "min_nodes", "nodes_per_harmonic",
                     "zero_iterations", "closed_form_polish", "grazing_samples", "scan_per_decade",
                     "peak_samples_per_harmonic", "peak_newton", "graded_panel_nodes", "min_hysteresis_samples",
                     "hysteresis_per_coefficient"):
            count(f"hb.{name}", getattr(self, name), 1)
        for name in ("zero_step", "closed_form_zero_tol", "slope_floor", "grazing_threshold", "scan_decades",
                     "graded_estimate_tol", "graded_estimate_tol2", "graded_target", "graded_trigger",
                     "graded_trigger_zero", "graded_strip", "graded_min_scale", "graded_triple_scale",
                     "graded_grid_scale", "graded_coefficient_floor", "graded_same_zero", "hysteresis_reset",
                     "ramp_first"):
            positive(f"hb.{name}", getattr(self, name))
        check("hb.graded_ratio", self.graded_ratio, self.graded_ratio > 1.0, "use a grading factor > 1")
        for name in ("ramp_growth", "ramp_min_growth"):
            check(f"hb.{name}", getattr(self, name), getattr(self, name) > 1.0, "use a factor above 1")
        check("hb.quadrature", self.quadrature, self.quadrature in QUADRATURES, f"use one of {list(QUADRATURES)}")

    def samples(self, H: int) -> int:
        """The AFT grid size N for H harmonics.

        Parameters
        ----------
        H : int
            Number of harmonics.

        Returns
        -------
        int
            ``time_samples`` if set, else ``max(min_time_samples, samples_per_coefficient (2H+1))``
            (64 for H <= 3 with the defaults).

        Examples
        --------
        >>> from hbcont.options import HBOptions
        >>> HBOptions().samples(3), HBOptions().samples(7), HBOptions(time_samples=256).samples(7)
        (64, 120, 256)
        """
        return self.time_samples or max(self.min_time_samples, self.samples_per_coefficient * (2 * H + 1))

    def nodes_for(self, H: int) -> int:
        """Gauss–Jacobi nodes per interval between zero crossings for H harmonics.

        Parameters
        ----------
        H : int
            Number of harmonics.

        Returns
        -------
        int
            ``nodes`` if set, else ``max(min_nodes, nodes_per_harmonic H)``.
        """
        return self.nodes or max(self.min_nodes, self.nodes_per_harmonic * H)

    def hysteresis_samples_for(self, H: int) -> int:
        """The grid size of a hysteretic law for H harmonics.

        Parameters
        ----------
        H : int
            Number of harmonics.

        Returns
        -------
        int
            ``hysteresis_samples`` if set, else
            ``max(min_hysteresis_samples, hysteresis_per_coefficient (2H+1))``.
        """
        return self.hysteresis_samples or max(self.min_hysteresis_samples,
                                              self.hysteresis_per_coefficient * (2 * H + 1))
