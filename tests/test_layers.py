"""The package's layers (README, "Layout"): config <- model <- control <- hybrid <- {gaitopt, analysis,
controllers} <- app <- envs (the Gymnasium environments, a user of the API).  Read from the source with ``ast``: every import of ``contourwalk.*`` in a module,
at its top or inside a function, goes to the module's own subpackage or to a lower layer, and no chain of
imports leads back to where it started."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SOURCES = {"contourwalk": ROOT / "src" / "contourwalk", "contourwalk.controllers": ROOT / "controllers"}
LAYERS = {"config": 0, "model": 1, "control": 2, "hybrid": 3, "gaitopt": 4, "analysis": 4, "controllers": 4,
          "app": 5, "envs": 6}
TOP = 7  # contourwalk/__init__.py: the public API (lazy names), above everything
MAX_LINES = 500  # a module longer than this does more than one job (issue 17)


def modules() -> dict[str, Path]:
    """Dotted module name -> file, for every module of the package (controllers/ as contourwalk.controllers)."""
    out = {}
    for package, folder in SOURCES.items():
        for path in sorted(folder.rglob("*.py")):
            parts = path.relative_to(folder).with_suffix("").parts
            if parts[-1] == "__init__":
                parts = parts[:-1]
            name = ".".join((package, *parts))
            if package == "contourwalk" and name.startswith("contourwalk.controllers"):
                continue
            out[name] = path
    return out


def imports(name: str, path: Path) -> set[str]:
    """The contourwalk modules that ``name`` imports anywhere in its source (relative imports resolved)."""
    is_package = path.name == "__init__.py"
    here = name.split(".") if is_package else name.split(".")[:-1]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(here[:len(here) - node.level + 1] + ([base] if base else []))
            found.add(base)
            found |= {f"{base}.{a.name}" for a in node.names}  # ``from package import module``
    return {m for m in found if m == "contourwalk" or m.startswith("contourwalk.")}


def layer(module: str) -> int:
    parts = module.split(".")
    return LAYERS[parts[1]] if len(parts) > 1 and parts[1] in LAYERS else TOP


def subpackage(module: str) -> str:
    return ".".join(module.split(".")[:2])


def graph() -> dict[str, set[str]]:
    mods = modules()
    return {name: {m for m in imports(name, path) if m in mods and m != name} for name, path in mods.items()}


def test_every_module_is_in_a_layer():
    unplaced = [m for m in modules() if m != "contourwalk" and layer(m) == TOP]
    assert not unplaced, f"modules outside the layers {sorted(LAYERS)}: {unplaced}"


def test_imports_go_down_the_layers():
    # (``from contourwalk import __version__``: the root package imports nothing of its own on import)
    wrong = [f"{name} (layer {layer(name)}) imports {m} (layer {layer(m)})"
             for name, targets in graph().items() for m in sorted(targets)
             if m != "contourwalk" and subpackage(m) != subpackage(name) and layer(m) >= layer(name)]
    assert not wrong, "imports against the layers:\n" + "\n".join(wrong)


def test_no_import_cycle():
    g = graph()
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    path: list[str] = []
    cycles = []

    def visit(node):
        state[node] = 1
        path.append(node)
        for nxt in sorted(g[node]):
            if state.get(nxt) == 1:
                cycles.append(" -> ".join(path[path.index(nxt):] + [nxt]))
            elif nxt not in state:
                visit(nxt)
        path.pop()
        state[node] = 2

    for node in sorted(g):
        if node not in state:
            visit(node)
    assert not cycles, "import cycles:\n" + "\n".join(cycles)


def test_the_check_sees_imports():
    """The reading of imports that the tests above rely on: absolute, relative, inside functions."""
    g = graph()
    assert "contourwalk.config.errors" in g["contourwalk.app.cli"]  # inside a function
    assert "contourwalk.controllers.base" in g["contourwalk.controllers.contouring"]  # relative
    assert "contourwalk.model.biped" in g["contourwalk.control.outputs"]


def _outside_main(tree: ast.Module):
    """The nodes of a module but its ``if __name__ == "__main__":`` block (a command, not the library)."""
    for stmt in tree.body:
        if isinstance(stmt, ast.If) and "__main__" in ast.unparse(stmt.test):
            continue
        yield from ast.walk(stmt)


def test_the_library_below_the_app_never_prints_or_exits():
    """Below contourwalk.app nothing calls print, exit, sys.exit or writes to sys.stdout/stderr: the library
    raises (ConfigError, SimulationFault) and the commands (contourwalk.app.cli) say it."""
    found = []
    for name, path in modules().items():
        if layer(name) >= LAYERS["app"]:
            continue
        for node in _outside_main(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Call):
                call = ast.unparse(node.func)
                if call in ("print", "exit", "quit", "sys.exit", "os._exit") or call.startswith(("sys.stdout",
                                                                                                "sys.stderr")):
                    found.append(f"{name}:{node.lineno}: {call}(...)")
            elif isinstance(node, ast.keyword) and node.arg == "file" and ast.unparse(node.value) in (
                    "sys.stdout", "sys.stderr"):
                found.append(f"{name}:{node.value.lineno}: file={ast.unparse(node.value)}")
    assert not found, "the library prints or exits:\n" + "\n".join(found)


def test_no_module_over_500_lines():
    long = {name: n for name, path in modules().items() if (n := len(path.read_text().splitlines())) > MAX_LINES}
    assert not long, f"modules over {MAX_LINES} lines: {long}"
