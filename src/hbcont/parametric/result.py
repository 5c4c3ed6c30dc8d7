"""The result types of a parameter study: one case, and the whole study (plain data, no computation)."""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class CaseResult:
    """One case of a study: its config, outcome and branches.

    Attributes
    ----------
    name : str
        The case name (``p=0.5,q=2`` for grid cases).
    config_text : str
        The case's TOML config.
    status : str
        ``"done"`` or ``"failed"``.
    error : str
        The failure message ("" when done).
    branches : list of Branch
        The traced (or swept) branch; a failed case keeps its partial branch, if any.
    overrides : dict
        The study values of the case (``"section.key" -> value``).
    seconds : float
        Wall-clock time of the case.
    """

    name: str
    config_text: str
    status: str
    error: str = ""
    branches: list = field(default_factory=list)
    overrides: dict = field(default_factory=dict)
    seconds: float = 0.0


@dataclass
class StudyResult:
    """The finished cases of a study.

    Attributes
    ----------
    cases : dict
        Case name -> :class:`CaseResult`, in study order.
    text : str
        The study file's text (stored in the HDF5 file).
    missing : list of str
        Cases not run (the study was interrupted).
    interrupted : bool
    """

    cases: dict
    text: str = ""
    missing: list = field(default_factory=list)
    interrupted: bool = False

    @property
    def failed(self) -> list:
        """Names of the cases whose status is not ``"done"``."""
        return [n for n, c in self.cases.items() if c.status != "done"]

    @property
    def done(self) -> list:
        """Names of the cases with status ``"done"``."""
        return [n for n, c in self.cases.items() if c.status == "done"]


__all__ = ["CaseResult", "StudyResult"]
