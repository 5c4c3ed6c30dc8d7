"""Generic continuation over a residual ``R(x, lam)``; never imports ``hb``."""
from .sweep import SweepJump, SweepResult, natural_sweep, sweep_grid

__all__ = ["natural_sweep", "sweep_grid", "SweepResult", "SweepJump"]
