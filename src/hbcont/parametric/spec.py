"""A study file: a config plus a ``[study]`` table of what varies, validated into case configs before anything runs."""
from __future__ import annotations

import itertools
import tomllib
from dataclasses import dataclass
from pathlib import Path

from ..config import Config, load_config, parse_config
from ..errors import InputError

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


def _value_text(v) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def _case_names(keys, combos) -> list:
    """Readable names: ``p=0.5,q=2`` (the key's last part, or the whole key where two would clash)."""
    short = [k.rpartition(".")[2] for k in keys]
    labels = [k if short.count(s) > 1 else s for k, s in zip(keys, short)]
    return [",".join(f"{lab}={_value_text(v)}" for lab, v in zip(labels, combo)) for combo in combos]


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
    return StudySpec(cases, overrides, task, stability, text, where)


def _read(source):
    """(data, text, where, path) of a study given as a dict or a TOML file."""
    if isinstance(source, dict):
        return dict(source), "", "<dict>", None
    if not isinstance(source, (str, Path)):
        raise InputError("study", type(source).__name__, "give a path to a study TOML file or a dict")
    path = Path(source)
    if not path.is_file():
        raise InputError("study", str(source), "no such file; give the path of a study TOML file")
    text = path.read_text(encoding="utf-8")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError("study", str(path), f"TOML syntax error: {exc}") from None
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


__all__ = ["StudySpec", "parse_study", "TASKS"]
