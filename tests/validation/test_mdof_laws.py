"""Each element law of ``model = "mdof"`` against time integration (shooting), NLvib's classic systems.

A harmonic-balance solution is checked against the exact periodic orbit of the equations of
motion near it: Newton on the period map (:func:`hbcont.stability.exact_orbit.shooting`,
the time integrator with its restarts at the laws' kinks, the Jenkins force as a state)
converges from the HB state, and ``hb_error`` is the largest difference of the Fourier
coefficients (element coordinates) of the two.  Shooting rather than a steady state from
the HB start: points inside a multi-valued region lie near folds, where transients decay
slowly, and the middle solution is unstable (shooting finds it all the same).

Systems and the source of their parameters:

* cubic: NLvib example 02 (``twoDOFoscillator_cubicSpring.m``, Krack & Gross 2019): M =
  diag(1, 0.05), chain springs [1, 0.0453], dampers [0.002, 0.013], cubic springs 1 (x1 to
  ground) and 0.0042 (x1 - x2), force 0.11 on x1, H = 7 as in NLvib.  Three solutions at
  Omega = 1.21 (folds at 1.206 and 1.215).  Smooth law: HB error 7e-11 measured at H = 7.
* gap: the system of the issue's TOML (cubic 0.5 on DOF 0, gap 0.05 / stiffness 10 on DOF 1,
  H = 9), traced through the real command line (``tests/validation/test_mdof_input.py``
  covers the parsing); three solutions at Omega = 0.568.  A kinked law: the HB error falls
  with H (measured 4e-3 at worst at H = 9 on the unstable middle orbit).
* tanh-friction: NLvib example 05's system (``twoDOFoscillator_tanhDryFriction_NM.m``: masses
  0.02 and 1, springs [0, 40, 600], muN = 5 on the light DOF); NLvib computes its nonlinear
  modes, here it is forced (10 on the heavy DOF) with Rayleigh damping beta = 2e-3 and
  eps = 2 (our choices).  Friction softens and damps: one solution per Omega, no fold.
* jenkins, power, user law: one-DOF systems of studies/examples (no multi-valued region for
  the Jenkins element at this force; the saturating user spring has one).
"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import hbcont
from hbcont.options import NewtonOptions
from hbcont.solvers.newton import newton
from hbcont.stability.exact_orbit import shooting

EXAMPLES = Path(__file__).resolve().parents[2] / "studies" / "examples"
ISSUE_TOML = (EXAMPLES / "mdof_gap.toml").read_text(encoding="utf-8")


def refined(system, x0, omega):
    """Newton on the system's residual at omega from x0 (an interpolated branch state)."""
    r = newton(lambda z: system.linearize(z, omega, False)[:2], x0, NewtonOptions(),
               residual=lambda z: system.residual(z, omega))
    assert r.converged, r.message
    return r.x


def shoot_all(system, X, omega):
    """(hb_error, stable) of the exact orbit near each HB solution in X."""
    out = []
    for x in X:
        sh = shooting(system, refined(system, x, omega), omega)
        assert sh.converged, sh.message
        out.append((sh.hb_error, sh.is_stable()))
    return out


def test_cubic_nlvib02_three_solutions_equal_the_exact_orbits():
    cfg = hbcont.load_config(EXAMPLES / "mdof_cubic_nlvib02.toml")
    b = hbcont.trace(cfg, stability=False)
    system = hbcont.build_system(cfg)
    X = b.at(1.21)
    assert len(X) == 3, f"expected three solutions at Omega = 1.21, found {len(X)}"
    res = shoot_all(system, X, 1.21)
    assert [s for _, s in res] == [True, False, True], res
    assert max(e for e, _ in res) <= 1e-8, res


@pytest.mark.slow
def test_gap_from_the_command_line_inside_the_multivalued_region(tmp_path):
    """The issue's exact TOML through ``hbcont trace`` (window cut to the first fold pair)."""
    cfg = tmp_path / "issue.toml"
    cfg.write_text(ISSUE_TOML, encoding="utf-8")
    out = tmp_path / "out.h5"
    p = subprocess.run([sys.executable, "-m", "hbcont.cli", "trace", str(cfg), "-o", str(out), "--no-stability",
                        "--omega-max", "0.6"], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    b = hbcont.load(out)
    assert len(b.folds) == 2 and 0.56 < min(b.folds.omega) < 0.568 < max(b.folds.omega) < 0.58, b.folds.omega
    system = hbcont.build_system(hbcont.load_config(cfg))
    res = shoot_all(system, b.at(0.568), 0.568)
    assert len(res) == 3 and res[-1][1] and not res[1][1], res
    assert max(e for e, _ in res) <= 5e-3, res
    # the kinked law converges in H: at H = 15 the lowest orbit is closer to the exact one
    x9 = refined(system, b.at(0.568)[-1], 0.568)
    s15 = hbcont.build_system(hbcont.load_config(cfg).with_overrides(harmonics=15))
    x15 = np.zeros(s15.n_unknowns)
    m, nb9, nb15 = 2, 19, 31
    for j in range(m):
        x15[j * nb15:j * nb15 + nb9] = x9[j * nb9:(j + 1) * nb9]
    e15 = shooting(s15, refined(s15, x15, 0.568), 0.568).hb_error
    assert e15 < 0.5 * res[-1][0], (e15, res[-1][0])


@pytest.mark.parametrize("example, omega, tol", [
    ("mdof_friction.toml", 24.0, 1e-6),     # smooth (tanh), H = 9: measured 1.1e-7
    ("mdof_jenkins.toml", 1.1, 2e-4),       # stick-slip kinks, N = 1024 march, H = 7: measured 6.7e-5
    ("mdof_power.toml", 1.1, 2e-5),         # u|u|^0.5 (kink in the slope), H = 5: measured 3.7e-6
])
def test_law_equals_the_exact_orbit(example, omega, tol):
    cfg = hbcont.load_config(EXAMPLES / example)
    system = hbcont.build_system(cfg)
    pts = hbcont.solve(cfg, omega, stability=False)
    res = shoot_all(system, pts.coefficients, omega)
    assert all(s for _, s in res), res
    assert max(e for e, _ in res) <= tol, res


def test_user_law_from_a_python_file_equals_the_exact_orbit():
    cfg = hbcont.load_config(EXAMPLES / "mdof_user_law.toml")
    system = hbcont.build_system(cfg)
    pts = hbcont.solve(cfg, 0.85, stability=False)
    res = shoot_all(system, pts.coefficients, 0.85)
    assert max(e for e, _ in res) <= 1e-5, res     # smooth law, uniform AFT, H = 7: measured 1.9e-6


def test_user_law_object_equals_the_built_in_law():
    """A Python object reproducing the cubic law gives the built-in cubic's branch."""
    class Cubic:
        def force(self, u):
            return 0.5 * u ** 3

        def derivative(self, u):
            return 1.5 * u ** 2

    args = (np.eye(2), [[0.04, -0.02], [-0.02, 0.04]], [[2.0, -1.0], [-1.0, 1.0]])
    own = hbcont.MDOFSystem(*args, [{"law": Cubic(), "dof": 0}], [0.1, 0.0], harmonics=5,
                             omega_min=0.5, omega_max=1.0)
    ref = hbcont.MDOFSystem(*args, [{"law": "cubic", "dof": 0, "coefficient": 0.5}], [0.1, 0.0], harmonics=5,
                             omega_min=0.5, omega_max=1.0)
    a = hbcont.solve(own, 0.7, stability=False)
    b = hbcont.solve(ref, 0.7, stability=False)
    assert np.allclose(a.coefficients, b.coefficients, rtol=0, atol=1e-12)
