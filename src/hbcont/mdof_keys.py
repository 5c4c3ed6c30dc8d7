"""The ``[mdof]`` section of ``model = "mdof"`` and its ``[[mdof.element]]`` tables, validated.

Unlike the flat sections of the other models (:mod:`hbcont.config_keys`) this one holds
matrices (:mod:`hbcont.mdof_files`), an array of element tables and sub-tables; it is
validated by :data:`MDOF_SECTION`, which :func:`hbcont.config.parse_config` calls for it.
Besides the structured values the validated section carries every numeric parameter
under a flat name (``force_scale``, ``rayleigh.alpha``, ``element.0.coefficient``, ...): the
keys ``Config.set_value`` (studies, fold curves) may change.
"""
from __future__ import annotations

import copy
from pathlib import Path

import scipy.sparse as sp

from .checks import check, count, flag, integer, real
from .errors import InputError
from .limits import MAX_EXPONENT
from .mdof_files import check_positive_definite, check_symmetric, matrix, vector

#: the keys of [mdof]
TOP_KEYS = ("M", "C", "K", "force", "force_scale", "rayleigh", "modal_damping", "dof_names", "element",
            "reduction")
#: reduction methods (see docs/usage.md: Craig–Bampton onto the element DOFs)
REDUCTIONS = ("auto", "none", "craig-bampton")
#: default number of fixed-interface modes of a Craig–Bampton reduction
DEFAULT_MODES = 20
ON = ("displacement", "velocity")


def _num(lo=None, gt=None, unit=""):
    """A numeric parameter check: ``(name, value) -> float``."""
    def test(name, v):
        allowed = f"use a number{f' > {gt:g}' if gt is not None else ''}{f' >= {lo:g}' if lo is not None else ''}" \
                  f"{f' ({unit})' if unit else ''}"
        x = real(name, v, allowed)
        check(name, v, (gt is None or x > gt) and (lo is None or x >= lo), allowed)
        return x
    return test


def _exponent(name, v):
    allowed = f"use an exponent with 0 < value <= {MAX_EXPONENT:g}"
    x = real(name, v, allowed)
    check(name, v, 0 < x <= MAX_EXPONENT, allowed)
    return x


def _text(name, v):
    check(name, v, isinstance(v, str) and ":" in v, 'use "file.py:name" or "package.module:name"')
    return v


def _table(name, v):
    check(name, v, isinstance(v, dict), "use a table of keyword arguments")
    return dict(v)


#: law -> {parameter: (check, required, default)}; every law also takes law, dof/between/direction, on, name
LAWS = {
    "power": {"coefficient": (_num(unit="c of c u|u|^(e-1)"), True, None), "exponent": (_exponent, True, None)},
    "cubic": {"coefficient": (_num(unit="c of c u^3"), True, None)},
    "gap": {"gap": (_num(unit="clearance g"), True, None), "stiffness": (_num(gt=0, unit="contact stiffness k"),
                                                                         True, None),
            "two_sided": (flag, False, False)},
    "tanh-friction": {"coefficient": (_num(gt=0, unit="friction force F"), True, None),
                      "epsilon": (_num(gt=0, unit="regularising velocity eps"), True, None)},
    "jenkins": {"stiffness": (_num(gt=0, unit="stuck stiffness k"), True, None),
                "limit": (_num(gt=0, unit="slip force F_s"), True, None)},
    "python": {"object": (_text, True, None), "parameters": (_table, False, {})},
}
#: where a law acts by default
DEFAULT_ON = {"tanh-friction": "velocity"}
_PLACE = ("dof", "between", "direction")
_COMMON = ("law", "on", "name") + _PLACE


def _index(name, v, n):
    allowed = f"use a DOF index 0..{n - 1}"
    i = integer(name, v, allowed)
    check(name, v, 0 <= i < n, allowed)
    return i


def _direction(name, e, n) -> dict:
    """The element direction as {DOF index: coefficient}."""
    given = [k for k in _PLACE if k in e]
    check(name, "none" if not given else "+".join(given), len(given) == 1,
          "give exactly one of dof = i, between = [i, j] or direction = [c_0, ..., c_n-1] / {i = c_i}")
    key = given[0]
    v = e[key]
    where = f"{name}.{key}"
    if key == "dof":
        return {_index(where, v, n): 1.0}
    if key == "between":
        check(where, v, isinstance(v, (list, tuple)) and len(v) == 2, "use two DOF indices [i, j]")
        i, j = _index(where, v[0], n), _index(where, v[1], n)
        check(where, v, i != j, "use two different DOFs")
        return {i: 1.0, j: -1.0}
    if isinstance(v, dict):
        pairs = [(_index(f"{where}.{k}", int(k) if str(k).lstrip("-").isdigit() else k, n),
                  real(f"{where}.{k}", c, "use a number")) for k, c in v.items()]
    else:
        check(where, f"length {len(v)}" if isinstance(v, (list, tuple)) else v,
              isinstance(v, (list, tuple)) and len(v) == n, f"use a list of {n} numbers or a table {{i = c_i}}")
        pairs = [(i, real(where, c, "use numbers")) for i, c in enumerate(v)]
    out = {i: c for i, c in pairs if c != 0.0}
    check(where, v, bool(out), "use a direction that is not zero")
    return out


def _law(name, e):
    law = e.get("law", None)
    if law is None:
        raise InputError(f"{name}.law", "missing", f"give a law: one of {list(LAWS)}, or a Python object")
    if isinstance(law, str):
        check(f"{name}.law", law, law in LAWS, f"use one of {list(LAWS)} (or pass a Python object)")
        return law, LAWS[law]
    check(f"{name}.law", type(law).__name__, callable(getattr(law, "force", None))
          and callable(getattr(law, "derivative", None)),
          f"use one of {list(LAWS)}, or an object with vectorised force(u) and derivative(u)")
    return law, {}


def _python_object(name, text, base: Path) -> str:
    """``"file.py:name"`` with the file made absolute (checked to exist), or ``"package.module:name"``."""
    where, _, attr = text.rpartition(":")
    check(name, text, bool(where) and attr.isidentifier(), 'use "file.py:name" or "package.module:name"')
    if not where.endswith(".py"):
        return text
    path = Path(where).expanduser()
    path = path if path.is_absolute() else base / path
    check(name, text, path.is_file(), f"no such file (looked for {path})")
    return f"{path.resolve()}:{attr}"


def element(name: str, e, n: int, base: Path = Path(".")) -> dict:
    """One validated element table.

    Parameters
    ----------
    name : str
        ``"mdof.element[i]"`` (for messages).
    e : dict
        The table: ``law``, one of ``dof``/``between``/``direction``, ``on``, ``name`` and the law's parameters.
    n : int
        The number of DOFs.
    base : Path
        Folder of a user law's ``object = "file.py:name"``.

    Returns
    -------
    dict
        ``law`` (a name or the user's object), ``params``, ``direction`` ({index: coefficient}),
        ``on`` and ``name``.

    Raises
    ------
    InputError
        An unknown law or key, a missing parameter, a bad value, a DOF out of range.
    """
    check(name, e, isinstance(e, dict), "use a table [[mdof.element]] with law = ... and where it acts")
    law, spec = _law(name, e)
    for k in e:
        if k not in _COMMON and k not in spec:
            raise InputError(f"{name}.{k}", e[k], f"unknown key; law {law if isinstance(law, str) else 'object'!r} "
                             f"takes {sorted(set(_COMMON) | set(spec))}")
    params = {}
    for k, (test, required, default) in spec.items():
        if k in e:
            params[k] = test(f"{name}.{k}", e[k])
        elif required:
            raise InputError(f"{name}.{k}", "missing", f"law {law!r} needs {k}")
        else:
            params[k] = copy.copy(default)
    if law == "python":
        params["object"] = _python_object(f"{name}.object", params["object"], base)
    law_name = law if isinstance(law, str) else "object"
    on = e.get("on", DEFAULT_ON.get(law_name, "displacement"))
    check(f"{name}.on", on, on in ON, 'use "displacement" or "velocity"')
    check(f"{name}.on", on, not (law_name == "jenkins" and on != "displacement"),
          'a Jenkins element acts on a displacement: use on = "displacement"')
    label = e.get("name", f"element {name.rpartition('[')[2].rstrip(']')}")
    check(f"{name}.name", label, isinstance(label, str), "use a string")
    return {"law": law, "params": params, "direction": _direction(name, e, n), "on": on, "name": label}


def _damping(raw, base, n):
    """("matrix", C) | ("rayleigh", (alpha, beta)) | ("modal", zetas) | ("none", None) and the kept C value."""
    given = [k for k in ("C", "rayleigh", "modal_damping") if k in raw]
    check("mdof.C", "+".join(given), len(given) <= 1, "give at most one of C, rayleigh or modal_damping")
    if not given:
        return ("none", None), None
    key = given[0]
    v = raw[key]
    if key == "C":
        C, keep = matrix("mdof.C", v, base)
        check("mdof.C", f"{C.shape[0]}x{C.shape[0]}", C.shape[0] == n, f"give a {n}x{n} matrix like M and K")
        return ("matrix", C), keep
    if key == "rayleigh":
        if isinstance(v, (list, tuple)):
            check("mdof.rayleigh", v, len(v) == 2, "use [alpha, beta] or { alpha = ..., beta = ... }")
            v = {"alpha": v[0], "beta": v[1]}
        check("mdof.rayleigh", v, isinstance(v, dict) and set(v) <= {"alpha", "beta"},
              "use { alpha = ..., beta = ... } (C = alpha M + beta K)")
        ab = tuple(_num(lo=0)(f"mdof.rayleigh.{k}", v.get(k, 0.0)) for k in ("alpha", "beta"))
        return ("rayleigh", ab), dict(v)
    zetas = v if isinstance(v, (list, tuple)) else [v]
    check("mdof.modal_damping", v, len(zetas) >= 1, "use a damping ratio or a list of them (lowest modes first)")
    return ("modal", tuple(_num(lo=0)("mdof.modal_damping", z) for z in zetas)), v


def _reduction(v):
    v = {} if v is None else v
    check("mdof.reduction", v, isinstance(v, dict), "use a table { method = ..., modes = ..., static_load = ... }")
    for k in v:
        if k not in ("method", "modes", "static_load"):
            raise InputError(f"mdof.reduction.{k}", v[k], "unknown key; use method, modes, static_load")
    method = v.get("method", "auto")
    check("mdof.reduction.method", method, method in REDUCTIONS, f"use one of {list(REDUCTIONS)}")
    return {"method": method, "modes": count("mdof.reduction.modes", v.get("modes", DEFAULT_MODES), 0),
            "static_load": flag("mdof.reduction.static_load", v.get("static_load", True))}


class MDOFSection:
    """Validator of the ``[mdof]`` section (the schema entry of ``SECTIONS["mdof"]["mdof"]``)."""

    def __iter__(self):
        """The keys of ``[mdof]`` (:data:`TOP_KEYS`), as iterating any other key table gives its keys."""
        return iter(TOP_KEYS)

    def validate(self, raw, base: Path):
        """The validated section and the raw table to keep.

        Parameters
        ----------
        raw : dict or None
            The parsed ``[mdof]`` table (TOML) or the values a Python caller gave.
        base : Path
            Folder of relative file names (the config file's).

        Returns
        -------
        (dict, dict, bool)
            The validated section (see the module docstring), the raw table with file names
            made absolute, and whether any name was relative (then the config text is regenerated).

        Raises
        ------
        InputError
            One line naming the first key at fault.
        """
        check("mdof", raw, isinstance(raw, dict), "model = \"mdof\" needs a table [mdof] with M, K, force, elements")
        for k in raw:
            if k not in TOP_KEYS:
                raise InputError(f"mdof.{k}", raw[k], f"unknown key; known keys of [mdof] are {list(TOP_KEYS)}")
        for k in ("M", "K", "force", "element"):
            if k not in raw:
                raise InputError(f"mdof.{k}", "missing", "this key is required (see docs/usage.md, model = \"mdof\")")
        keep = dict(raw)
        M, keep["M"] = matrix("mdof.M", raw["M"], base)
        K, keep["K"] = matrix("mdof.K", raw["K"], base)
        n = M.shape[0]
        check("mdof.K", f"{K.shape[0]}x{K.shape[0]}", K.shape[0] == n, f"give a {n}x{n} matrix like M")
        check_symmetric("mdof.M", M)
        check_symmetric("mdof.K", K)
        check_positive_definite("mdof.M", M)
        damping, kept_c = _damping(raw, base, n)
        if damping[0] == "matrix":
            keep["C"] = kept_c
        f, keep["force"] = vector("mdof.force", raw["force"], n, base)
        els = raw["element"]
        check("mdof.element", els, isinstance(els, (list, tuple)) and len(els) >= 1,
              "give at least one [[mdof.element]] table")
        out = {"M": M, "K": K, "damping": damping, "force": f, "n": n, "sparse": sp.issparse(M) or sp.issparse(K),
               "force_scale": _num()("mdof.force_scale", raw.get("force_scale", 1.0)),
               "dof_names": self._names(raw.get("dof_names"), n), "reduction": _reduction(raw.get("reduction")),
               "elements": [element(f"mdof.element[{i}]", e, n, base) for i, e in enumerate(els)]}
        out.update(self._flat(out))
        moved = any(isinstance(raw.get(k), str) and keep[k] != raw[k] for k in ("M", "K", "C", "force"))
        objects = [e["params"].get("object") for e in out["elements"]]
        if any(o is not None and o != r.get("object") for o, r in zip(objects, els)):
            keep["element"] = [dict(r, object=o) if o is not None else r for o, r in zip(objects, els)]
            moved = True
        return out, keep, moved

    @staticmethod
    def _names(v, n):
        if v is None:
            return ()
        check("mdof.dof_names", v, isinstance(v, (list, tuple)) and len(v) == n
              and all(isinstance(s, str) and s for s in v) and len(set(v)) == n,
              f"use {n} different non-empty strings")
        return tuple(v)

    @staticmethod
    def _flat(out) -> dict:
        flat = {}
        kind, value = out["damping"]
        if kind == "rayleigh":
            flat["rayleigh.alpha"], flat["rayleigh.beta"] = value
        if kind == "modal" and len(value) == 1:
            flat["modal_damping"] = value[0]
        for i, e in enumerate(out["elements"]):
            for k, v in e["params"].items():
                if isinstance(v, float):
                    flat[f"element.{i}.{k}"] = v
        return flat

    def set_value(self, raw, key: str, value) -> dict:
        """A copy of the raw ``[mdof]`` table with one parameter changed (``Config.set_value``).

        Parameters
        ----------
        raw : dict
            The raw table.
        key : str
            ``force_scale``, ``rayleigh.alpha``, ``rayleigh.beta``, ``modal_damping`` or
            ``element.<i>.<parameter>``.
        value : object
            The new value (validated when the config is parsed again).

        Returns
        -------
        dict

        Raises
        ------
        InputError
            A key that is not one of these.
        """
        raw = dict(raw or {})
        parts = key.split(".")
        known = "force_scale, rayleigh.alpha, rayleigh.beta, modal_damping, element.<i>.<parameter>"
        if parts == ["force_scale"] or parts == ["modal_damping"]:
            raw[parts[0]] = value
        elif len(parts) == 2 and parts[0] == "rayleigh" and parts[1] in ("alpha", "beta"):
            r = raw.get("rayleigh", {})
            r = {"alpha": r[0], "beta": r[1]} if isinstance(r, (list, tuple)) and len(r) == 2 else dict(r)
            r[parts[1]] = value
            raw["rayleigh"] = r
        elif len(parts) == 3 and parts[0] == "element" and parts[1].isdigit() \
                and int(parts[1]) < len(raw.get("element", ())) and parts[2] not in _COMMON:
            els = [dict(e) for e in raw["element"]]
            els[int(parts[1])][parts[2]] = value
            raw["element"] = els
        else:
            raise InputError("param", f"mdof.{key}", f"use one of mdof.{{{known}}}")
        return raw


#: the validator of [mdof] (the schema entry of model "mdof")
MDOF_SECTION = MDOFSection()

__all__ = ["MDOF_SECTION", "MDOFSection", "LAWS", "REDUCTIONS", "element"]
