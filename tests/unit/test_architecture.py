"""The house rules of src/hbcont, checked on the source (docs/architecture.md).

* imports flow one way through the layers below (a module may import its own layer
  or any layer below it, never one above), with no import cycle anywhere;
* ``continuation`` never imports ``hb``, ``models``, ``timedomain`` or ``stability``
  (it knows only the residual protocol);
* the numerical core (everything below ``io``) imports neither matplotlib, h5py nor
  argparse, and never calls ``print``;
* no module over 400 lines (all lines), no function over 60 lines of code (its docstring not counted);
* no tuning numbers in function bodies: numeric literals other than the structural
  ones below belong in an options class or a named constant.

Imports are read with ``ast`` (also those inside functions), relative ones resolved.
"""
from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[2] / "src" / "hbcont"

#: bottom to top; "" is the package facade hbcont/__init__.py, which may import anything
LAYERS = [
    {"_version", "limits", "errors", "checks", "options", "_typing", "branch", "branch_geometry", "table", "config",
     "config_keys", "progress", "textinput",
     "mdof_keys", "mdof_files", "toml_values"},
    {"solvers"},
    {"models"},
    {"hb"},
    {"timedomain"},
    {"continuation"},
    {"stability"},
    {"postprocess"},
    {"problem", "system"},
    {"analyses"},
    {"parametric"},
    {"io"},
    {"plotting"},
    {"cli"},
]
CORE_TOP = "parametric"          # the numerical core is everything up to this layer
MAX_MODULE_LINES = 400
MAX_FUNCTION_LINES = 60
#: numbers that are structure, not tuning (indices, halves, squares, beta^4 of the beam)
STRUCTURAL_NUMBERS = {0, 1, 2, 3, 4, -1, 0.5, 0.25, 1.5}


def modules():
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        yield ".".join(["hbcont"] + parts), path


def room(module: str) -> str:
    """The layer key of a module: its first component below hbcont ('' for the facade)."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def layer_of(module: str) -> int | None:
    r = room(module)
    for i, names in enumerate(LAYERS):
        if r in names:
            return i
    return None


def imports(module: str, path: Path) -> set:
    """hbcont modules imported by ``module`` (absolute names; ``from pkg import name`` counts as pkg.name
    when that is a module, else pkg)."""
    tree = ast.parse(path.read_text())
    is_pkg = path.name == "__init__.py"
    base = module.split(".") if is_pkg else module.split(".")[:-1]
    known = {m for m, _ in modules()}
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name.startswith("hbcont"))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                target = base[:len(base) - node.level + 1] + ([node.module] if node.module else [])
                name = ".".join(target)
            else:
                name = node.module or ""
            if not name.startswith("hbcont"):
                continue
            for a in node.names:
                sub = f"{name}.{a.name}"
                out.add(sub if sub in known else name)
    return out


def test_every_module_has_a_layer():
    missing = [m for m, _ in modules() if room(m) and layer_of(m) is None]
    assert not missing, f"modules outside every layer (add them to LAYERS and docs/architecture.md): {missing}"


def test_imports_flow_down_the_layers():
    bad = []
    for m, path in modules():
        lm = layer_of(m)
        if lm is None or not room(m):
            continue
        for imp in imports(m, path):
            li = layer_of(imp)
            if room(imp) == "" and room(m) != "cli":      # the command line drives the public API
                bad.append(f"{m} imports the package facade {imp}")
            elif li is not None and li > lm:
                bad.append(f"{m} (layer {lm}: {room(m)}) imports {imp} (layer {li}: {room(imp)})")
    assert not bad, "imports that run up the layers:\n" + "\n".join(bad)


def test_no_import_cycles():
    graph = {m: {i for i in imports(m, p) if i != m} for m, p in modules()}
    state, stack, cycles = {}, [], []

    def visit(m):
        state[m] = 1
        stack.append(m)
        for n in graph.get(m, ()):
            if n not in graph:
                continue
            if state.get(n) == 1:
                cycles.append(stack[stack.index(n):] + [n])
            elif n not in state:
                visit(n)
        stack.pop()
        state[m] = 2

    for m in graph:
        if m not in state:
            visit(m)
    # a package importing its own submodules (re-exports) is not a cycle of roles
    real = [c for c in cycles if not all(x == c[0] or x.startswith(c[0] + ".") or c[0].startswith(x + ".")
                                         for x in c)]
    assert not real, "import cycles:\n" + "\n".join(" -> ".join(c) for c in real)


def test_continuation_knows_only_the_residual_protocol():
    bad = [(m, i) for m, p in modules() if room(m) == "continuation" for i in imports(m, p)
           if room(i) in ("hb", "models", "timedomain", "stability", "problem")]
    assert not bad, f"continuation imports model or discretisation code: {bad}"


def _core(m):
    li = layer_of(m)
    return li is not None and li <= [i for i, names in enumerate(LAYERS) if CORE_TOP in names][0]


def test_core_imports_no_presentation_and_never_prints():
    bad = []
    for m, path in modules():
        if not _core(m) or not room(m):
            continue
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and not node.level:
                names = [node.module or ""]
            for n in names:
                if n.split(".")[0] in ("matplotlib", "h5py", "argparse"):
                    bad.append(f"{m}:{node.lineno} imports {n}")
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "print":
                bad.append(f"{m}:{node.lineno} calls print")
    assert not bad, "\n".join(bad)


def _docstring_lines(node) -> int:
    """Lines of the docstring of a module, class or function node (0 without one)."""
    body = node.body
    if body and isinstance(body[0], ast.Expr) and isinstance(getattr(body[0], "value", None), ast.Constant) \
            and isinstance(body[0].value.value, str):
        return body[0].end_lineno - body[0].lineno + 1
    return 0


def _function_lines(node) -> int:
    return node.end_lineno - node.lineno + 1 - _docstring_lines(node)


def test_modules_and_functions_are_small():
    bad = []
    for m, path in modules():
        text = path.read_text()
        if text.count("\n") > MAX_MODULE_LINES:
            bad.append(f"{m}: {text.count(chr(10))} lines")
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and _function_lines(node) > MAX_FUNCTION_LINES:
                bad.append(f"{m}.{node.name}: {_function_lines(node)} lines of code")
    assert not bad, "\n".join(bad)


def test_no_tuning_numbers_in_function_bodies():
    bad = []
    for m, path in modules():
        if room(m) in ("plotting", "cli"):   # presentation: figure geometry and layout, not numerics
            continue
        for fn in ast.walk(ast.parse(path.read_text())):
            if not isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            skip = {id(n) for d in fn.args.defaults + fn.args.kw_defaults if d is not None for n in ast.walk(d)}
            skip |= {id(n) for d in fn.decorator_list for n in ast.walk(d)}
            for node in ast.walk(fn):
                if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) \
                        and not isinstance(node.value, bool) and id(node) not in skip \
                        and node.value not in STRUCTURAL_NUMBERS:
                    bad.append(f"{m}:{node.lineno} {fn.name}: {node.value!r}")
    assert not bad, "numbers that belong in an options class or a named constant:\n" + "\n".join(bad)


@pytest.mark.parametrize("blocked", [("matplotlib", "h5py")])
def test_import_hbcont_without_matplotlib_and_h5py(blocked):
    code = ("import sys\n"
            f"for name in {list(blocked)}:\n"
            "    sys.modules[name] = None\n"
            "import hbcont\n"
            "b = hbcont.trace({'model': 'duffing', 'duffing': {'damping': 0.04, 'cubic': 1.0, 'force': 0.3},"
            " 'analysis': {'harmonics': 1, 'omega_min': 0.5, 'omega_max': 3.0}})\n"
            "print(len(b.folds))\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "2"
