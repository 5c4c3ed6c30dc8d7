"""Every public function, class and method of src/hbcont has a numpydoc docstring (read with ``ast``).

Public means a name without a leading underscore: module-level functions and
classes, and the methods of public classes.  The rules:

* every public function, class and method has a docstring;
* a public function or method that takes arguments (besides ``self``/``cls``)
  has a ``Parameters`` section that names every argument (``*args`` and
  ``**kwargs`` included; ``a, b : float`` documents both);
* one with a return annotation other than ``None`` has a ``Returns`` (or
  ``Yields``) section;
* a public class whose own ``__init__`` takes arguments documents them in a
  ``Parameters`` section of the class docstring (or of ``__init__``).

Exempt from the section rules (a one-line docstring is enough): properties and
their setters, dunder methods, the ``cmd_*`` functions of :mod:`hbcont.cli`
(their arguments are always ``args, stop``) and the methods of classes that
derive from ``typing.Protocol``.

``PENDING`` lists modules that another developer is editing right now; they are
skipped until that work lands (then remove them from the list).
"""
from __future__ import annotations

import ast
import re
import textwrap
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[2] / "src" / "hbcont"

#: modules (relative to src/hbcont) whose docstrings are pending: owned by another developer right now
PENDING = []

_SECTION = r"^{}\n-{{3,}}[ \t]*$"
_PROPERTY_DECORATORS = ("property", "cached_property", "functools.cached_property")


def _has_section(doc: str, *names: str) -> bool:
    return any(re.search(_SECTION.format(n), doc, re.M) for n in names)


def _parameters_section(doc: str) -> str:
    """The text of the Parameters section (up to the next section header or the end)."""
    m = re.search(_SECTION.format("Parameters"), doc, re.M)
    if not m:
        return ""
    rest = doc[m.end():]
    nxt = re.search(r"^\S[^\n]*\n-{3,}[ \t]*$", rest, re.M)
    return rest[:nxt.start()] if nxt else rest


def _documented_names(doc: str) -> set:
    """Argument names of the Parameters section: the unindented entry lines ``a, b : type`` or ``**kw``."""
    names = set()
    for line in _parameters_section(doc).splitlines():
        if not line.strip() or line[:1].isspace():
            continue
        head = line.split(" : ")[0] if " : " in line else line.rstrip(":")
        for part in head.split(","):
            part = part.strip().lstrip("*").strip()
            if part.isidentifier():
                names.add(part)
    return names


def _arguments(fn) -> list:
    a = fn.args
    names = [x.arg for x in a.posonlyargs + a.args + a.kwonlyargs]
    if a.vararg:
        names.append(a.vararg.arg)
    if a.kwarg:
        names.append(a.kwarg.arg)
    return [n for n in names if n not in ("self", "cls")]


def _is_property(fn) -> bool:
    for d in fn.decorator_list:
        text = ast.unparse(d)
        if text in _PROPERTY_DECORATORS or text.endswith((".setter", ".getter", ".deleter")):
            return True
    return False


def _is_protocol(cls) -> bool:
    return any(ast.unparse(b).split("[")[0] in ("Protocol", "typing.Protocol") for b in cls.bases)


def _function_problems(fn, where: str, exempt: bool) -> list:
    doc = ast.get_docstring(fn)
    if not doc:
        return [f"{where}: no docstring"]
    if exempt:
        return []
    out = []
    args = _arguments(fn)
    if args:
        if not _has_section(doc, "Parameters"):
            out.append(f"{where}: no Parameters section (arguments {args})")
        else:
            missing = [n for n in args if n not in _documented_names(doc)]
            if missing:
                out.append(f"{where}: Parameters section does not name {missing}")
    if fn.returns is not None and ast.unparse(fn.returns) not in ("None", "'None'", '"None"') \
            and not _has_section(doc, "Returns", "Yields"):
        out.append(f"{where}: no Returns section (returns {ast.unparse(fn.returns)})")
    return out


def _class_problems(cls, where: str) -> list:
    doc = ast.get_docstring(cls)
    out = [] if doc else [f"{where}: no docstring"]
    protocol = _is_protocol(cls)
    init = next((n for n in cls.body if isinstance(n, ast.FunctionDef) and n.name == "__init__"), None)
    if init is not None and doc and _arguments(init):
        init_doc = ast.get_docstring(init) or ""
        documented = _documented_names(doc) | _documented_names(init_doc)
        missing = [n for n in _arguments(init) if n not in documented]
        if missing:
            out.append(f"{where}: the Parameters of the class docstring do not name {missing} (its __init__ "
                       f"arguments)")
    for node in cls.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and not node.name.startswith("_"):
            exempt = protocol or _is_property(node)
            out.extend(_function_problems(node, f"{where}.{node.name}", exempt))
    return out


def problems(source: str, module: str) -> list:
    """Every rule violation of one module's source, as readable lines."""
    tree = ast.parse(source)
    in_cli = module.startswith("hbcont.cli")
    out = []
    for node in tree.body:
        if getattr(node, "name", "_").startswith("_"):
            continue
        where = f"{module}.{node.name}" if hasattr(node, "name") else module
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            exempt = in_cli and node.name.startswith("cmd_")
            out.extend(_function_problems(node, where, exempt))
        elif isinstance(node, ast.ClassDef):
            out.extend(_class_problems(node, where))
    return out


def _modules():
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC).as_posix()
        parts = [p for p in Path(rel).with_suffix("").parts if p != "__init__"]
        yield rel, ".".join(["hbcont", *parts]), path


def test_pending_modules_exist():
    known = {rel for rel, _, _ in _modules()}
    stale = [p for p in PENDING if p not in known]
    assert not stale, f"PENDING names modules that no longer exist (remove them): {stale}"


@pytest.mark.parametrize("rel,module,path", [m for m in _modules() if m[0] not in PENDING],
                         ids=[m[0] for m in _modules() if m[0] not in PENDING])
def test_public_api_has_numpydoc_docstrings(rel, module, path):
    found = problems(path.read_text(encoding="utf-8"), module)
    assert not found, f"{len(found)} docstring problem(s) in {rel}:\n" + "\n".join(found)


# ------------------------------------------------------------ the checker itself

GOOD = textwrap.dedent('''
    """A module."""
    from typing import Protocol


    def f(x, *, y=1, **kw) -> float:
        """Sum.

        Parameters
        ----------
        x, y : float
        **kw
            Ignored.

        Returns
        -------
        float
        """


    def g():
        """No arguments, no annotation: a summary is enough."""


    def _private(x):
        pass


    class A:
        """A class.

        Parameters
        ----------
        a : int
        """

        def __init__(self, a):
            self.a = a

        @property
        def b(self) -> int:
            """A property: one line."""

        def m(self, z) -> None:
            """A method.

            Parameters
            ----------
            z : float
            """


    class P(Protocol):
        """A protocol."""

        def r(self, x) -> float:
            """One line."""
    ''')


def test_checker_accepts_complete_docstrings():
    assert problems(GOOD, "m") == []


@pytest.mark.parametrize("broken,expected", [
    (GOOD.replace('"""No arguments, no annotation: a summary is enough."""', "pass"), "m.g: no docstring"),
    (GOOD.replace('"""A property: one line."""', "pass"), "m.A.b: no docstring"),
    (GOOD.replace('"""One line."""', "pass"), "m.P.r: no docstring"),
    (GOOD.replace("    Parameters\n    ----------\n    a : int\n", ""), "do not name ['a']"),
    (GOOD.replace("    x, y : float\n", "    x : float\n"), "does not name ['y']"),
    (GOOD.replace("    Returns\n    -------\n    float\n", ""), "m.f: no Returns section"),
    (GOOD.replace("        Parameters\n        ----------\n        z : float\n", ""),
     "m.A.m: no Parameters section"),
])
def test_checker_reports_what_is_missing(broken, expected):
    found = problems(broken, "m")
    assert any(expected in line for line in found), found
