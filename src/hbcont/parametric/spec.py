"""A study file: a config plus a ``[study]`` table of what varies, validated into case configs before anything runs."""
from __future__ import annotations

import itertools
import warnings
from dataclasses import dataclass
from pathlib import Path

from ..checks import nesting
from ..config import Config, load_config, parse_config
from ..errors import InputError
from ..limits import MAX_NESTING
from ..textinput import read_text_file, read_toml

TASKS = ("trace", "sweep-up", "sweep-down")
_STUDY_KEYS = ("base", "task", "stability", "grid", "cases")


@dataclass
class StudySpec:
    """A validated study: the case configs and what to run.

    Attributes
    ----------
    cases : dict
        Case name -> :class:`~hbcont.config.Config`, in run order.
    overrides : dict
        Case name -> its study values (``"section.key" -> value``).
    task : str
        ``"trace"`` (default), ``"sweep-up"`` or ``"sweep-down"``.
    stability : bool
        Compute stability along each branch (default True).
    text : str
        The study file's text.
    source : str
        Where it came from (a path or ``"<dict>"``).
    """

    cases: dict
    overrides: dict
    task: str = "trace"
    stability: bool = True
    text: str = ""
    source: str = "<dict>"


#: a study above this many cases gets a warning (not a refusal): it takes long and makes a big file
WARN_CASES = 1000
#: ... or above this estimated file size [bytes]
WARN_BYTES = 2 ** 30
_MIB = 2 ** 20
#: the estimate: points per branch (a typical trace), values per point besides the 2H+1 coefficients
#: (observables, a small ship's multipliers), 8 bytes each
TYPICAL_POINTS = 1000
EXTRA_VALUES = 40
BYTES_PER_VALUE = 8
#: the most cases a study may have (a grid is counted before it is built)
MAX_CASES = 10 ** 5


class StudyWarning(UserWarning):
    """A study that will take long or write a big file (more than :data:`WARN_CASES` cases or
    an estimated :data:`WARN_BYTES`); the CLI prints it as one ``hbcont: warning:`` line."""


def _value_text(v) -> str:
    """The value as written in a case name: ``0.5``, ``2``, ``1e-06``; exact (``repr``) where ``:g`` rounds."""
    if isinstance(v, float):
        short = f"{v:g}"
        return short if float(short) == v else repr(v)
    return str(v)


def _case_names(keys, combos) -> list:
    """Readable names: ``p=0.5,q=2`` (the key's last part, or the whole key where two would clash).

    Each value is written exactly (:func:`_value_text`), so two cases share a name only when their
    values print alike (``1`` and ``1.0``): that is refused, naming both.
    """
    short = [k.rpartition(".")[2] for k in keys]
    labels = [k if short.count(s) > 1 else s for k, s in zip(keys, short)]
    names, seen = [], {}
    for combo in combos:
        name = ",".join(f"{lab}={_value_text(v)}" for lab, v in zip(labels, combo))
        if name in seen:
            first = dict(zip(keys, seen[name]))
            raise InputError(f"study.grid: case {name!r}", dict(zip(keys, combo)),
                             f"two grid cases get the same name (the other has {first}); make the grid values "
                             "distinct as written (e.g. not both 1 and 1.0)")
        seen[name] = combo
        names.append(name)
    return names


def _warn_if_large(cases: dict) -> None:
    """A :class:`StudyWarning` above :data:`WARN_CASES` cases or an estimated :data:`WARN_BYTES`."""
    per_case = [TYPICAL_POINTS * BYTES_PER_VALUE * (2 * c.analysis["harmonics"] + 1 + EXTRA_VALUES)
                for c in cases.values()]
    size = sum(per_case)
    if len(cases) > WARN_CASES or size > WARN_BYTES:
        warnings.warn(f"the study has {len(cases)} cases (a file of about {size / _MIB:.0f} MiB at "
                      f"{TYPICAL_POINTS} points per branch); this takes long: check the grid, or run it in parts",
                      StudyWarning, stacklevel=3)


def parse_study(source) -> StudySpec:
    """Read and validate a study file (path) or dict; every case config is built and checked here.

    Parameters
    ----------
    source : path or dict

    Returns
    -------
    StudySpec

    Raises
    ------
    InputError
        A missing file, a TOML error, an unknown ``[study]`` key, a bad task, grid or case, or
        a case whose config is invalid (one line naming the case and the key).
    """
    data, text, where, path = _read(source)
    spec = data.pop("study", None)
    if not isinstance(spec, dict):
        raise InputError("study", "missing", "a study file needs a [study] table (see docs/usage.md, studies)")
    for k in spec:
        if k not in _STUDY_KEYS:
            raise InputError(f"study.{k}", spec[k], f"unknown key; the [study] table takes {list(_STUDY_KEYS)}")
    task = spec.get("task", "trace")
    if task not in TASKS:
        raise InputError("study.task", task, f"use one of {list(TASKS)}")
    stability = spec.get("stability", True)
    if not isinstance(stability, bool):
        raise InputError("study.stability", stability, "use true or false")
    base = _base_config(spec.get("base"), data, path)
    overrides = _case_overrides(spec.get("grid", {}), spec.get("cases", {}))
    cases = {}
    for name, values in overrides.items():
        if not name or "/" in name or name.startswith("."):
            raise InputError(f"study.cases.{name}", name, "use a case name without '/' that does not start with '.'")
        cfg = base
        for key, value in values.items():
            try:
                cfg = cfg.set_value(key, value)
            except InputError as exc:
                raise InputError(f"study case {name!r}: {exc.field}", exc.value, exc.allowed) from None
        cases[name] = cfg
    _warn_if_large(cases)
    return StudySpec(cases, overrides, task, stability, text, where)


def _read(source):
    """(data, text, where, path) of a study given as a dict or a TOML file."""
    if isinstance(source, dict):
        nesting("study", source, MAX_NESTING)
        return dict(source), "", "<dict>", None
    if not isinstance(source, (str, Path)):
        raise InputError("study", type(source).__name__, "give a path to a study TOML file or a dict")
    path = Path(source)
    text = read_text_file(path, "study", "study TOML file")
    data = read_toml(text, "study", str(path))
    nesting("study", data, MAX_NESTING)
    return data, text, str(path), path


def _case_overrides(grid, named) -> dict:
    """Case name -> {key: value}: every combination of the grid, then the named cases."""
    if not isinstance(grid, dict):
        raise InputError("study.grid", grid, 'use a table of "section.key" = [values]')
    if not isinstance(named, dict) or not all(isinstance(v, dict) for v in named.values()):
        raise InputError("study.cases", named, 'use tables [study.cases.NAME] of "section.key" = value')
    for k, values in grid.items():
        if not isinstance(values, list) or not values:
            raise InputError(f"study.grid.{k}", values, "use a non-empty list of values")
    overrides = {}
    total = 1
    for values in grid.values():
        total *= len(values)
    if total + len(named) > MAX_CASES:
        raise InputError("study.grid", f"{total} cases", f"a study may have at most {MAX_CASES} cases; run it in parts")
    if grid:
        keys = list(grid)
        combos = list(itertools.product(*(grid[k] for k in keys)))
        for name, combo in zip(_case_names(keys, combos), combos):
            overrides[name] = dict(zip(keys, combo))
    for name, values in named.items():
        if name in overrides:
            raise InputError(f"study.cases.{name}", "duplicate", "a named case has the name of a grid case")
        overrides[name] = dict(values)
    if not overrides:
        overrides["base"] = {}
    return overrides


def _base_config(base, inline: dict, path) -> Config:
    if base is None:
        return parse_config(inline, source=str(path or "<dict>"))
    if not isinstance(base, str):
        raise InputError("study.base", base, "give the path of a config TOML file")
    where = (path.parent / base) if path is not None and not Path(base).is_absolute() else Path(base)
    cfg = load_config(where)
    for section, table in inline.items():  # inline sections refine the base config
        if not isinstance(table, dict):
            raise InputError(section, table, "next to study.base only [section] tables may refine the base config")
        for key, value in table.items():
            cfg = cfg.set_value(f"{section}.{key}", value)
    return cfg


__all__ = ["StudySpec", "StudyWarning", "parse_study", "TASKS", "WARN_CASES", "WARN_BYTES"]
