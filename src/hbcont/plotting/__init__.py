"""matplotlib figures of branches; imported only when plotting is asked for."""
from .compare import plot_comparison
from .figures import plot_branches, plot_overview, zoom_regions
from .frf import plot_branch, values
from .marks import mark_legend
from .orbit import plot_orbit
from .study import plot_fold_curves, plot_study

__all__ = ["plot_comparison", "plot_branch", "plot_branches", "plot_overview", "values", "zoom_regions",
           "mark_legend", "plot_fold_curves", "plot_study", "plot_orbit"]
