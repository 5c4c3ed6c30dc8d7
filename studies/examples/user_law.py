"""A user force law for studies/examples/mdof_user_law.toml: a saturating spring f(u) = F tanh(k u / F).

Any object (or class, instantiated with the element's ``parameters``) with vectorised
``force(u)`` and ``derivative(u)`` will do; hbcont integrates it by the uniform AFT.
"""
import numpy as np


class SaturatingSpring:
    """f(u) = F tanh(k u / F): stiffness k at small u, force saturating at +-F."""

    def __init__(self, stiffness=1.0, limit=0.1):
        self.k, self.F = float(stiffness), float(limit)

    def force(self, u):
        return self.F * np.tanh(self.k * np.asarray(u) / self.F)

    def derivative(self, u):
        return self.k / np.cosh(self.k * np.asarray(u) / self.F) ** 2
