"""The result types of a parameter study: one case, and the whole study (plain data, no computation)."""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class CaseResult:
    """One case: its config text, ``status`` ("done" or "failed"), the error message and its branches."""

    name: str
    config_text: str
    status: str
    error: str = ""
    branches: list = field(default_factory=list)
    overrides: dict = field(default_factory=dict)
    seconds: float = 0.0


@dataclass
class StudyResult:
    """Finished cases (name -> CaseResult) of a study; ``missing`` lists cases not run (interrupted)."""

    cases: dict
    text: str = ""
    missing: list = field(default_factory=list)
    interrupted: bool = False

    @property
    def failed(self) -> list:
        return [n for n, c in self.cases.items() if c.status != "done"]

    @property
    def done(self) -> list:
        return [n for n, c in self.cases.items() if c.status == "done"]


__all__ = ["CaseResult", "StudyResult"]
