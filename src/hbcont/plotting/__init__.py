"""matplotlib figures of branches; imported only when plotting is asked for."""
from .compare import plot_comparison
from .frf import plot_branch, plot_branches, plot_overview, values
from .orbit import plot_orbit

__all__ = ["plot_comparison", "plot_branch", "plot_branches", "plot_overview", "values", "plot_orbit"]
