"""The layers' imports, read from the source (every module under eggscene/, every import in
it, at the top or inside a function): pyglet's GL is confined to eggscene/gl/, pyglet to
eggscene/gl/ and the window, and the layers below the GL know nothing of it. No module of
eggscene/ or tools/ imports itself round a circle, and eggscene's layers import only the
layers below them, in one declared order (`LAYERS`); imports under `if TYPE_CHECKING:` are
for annotations only and never run, so they do not count."""

from __future__ import annotations

import ast
from collections.abc import Iterable, Mapping
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "eggscene"
TOOLS = ROOT / "tools"

FACADE = "__init__"
LAYERS = (
    "errors", "options", "files", "limits", "resources", "plotting", "expression", "geometry",
    "scene", "config", "shading", "cpu", "normals", "export", "gl", "web", "grade", "app",
    "commands", FACADE, "cli", "__main__",
)  # fmt: skip
"""eggscene's layers, lowest first: a sub-package (`eggscene/scene/`) or a top-level module
(`eggscene/errors.py`); each imports only those before it. The package's own `__init__` (the
facade: `load_scene`, `render`, `__version__`) is for users: only the command line above it
imports it."""

GL_MODULES = ("pyglet.gl", "pyglet.graphics")  # pyglet's OpenGL, in any form
NO_GL_LAYERS = ("scene", "config", "geometry", "shading", "cpu", "normals", "export")
"""Layers that run without a context: no pyglet at all, nor the layers that use it."""


def _is(module: str, prefix: str) -> bool:
    return module == prefix or module.startswith(prefix + ".")


def imported(path: str, source: str) -> list[tuple[int, str]]:
    """(line, module) of every module `source` imports, `path` (eggscene/...) giving the
    package of relative imports: `from pyglet import gl` imports pyglet and pyglet.gl; an
    attribute `pyglet.gl` or `pyglet.graphics` and importlib.import_module("...") count
    as imports too (pyglet loads its submodules on attribute access)."""
    package = Path(path).with_suffix("").parts[:-1]
    if Path(path).name == "__init__.py":
        package = Path(path).parts[:-1]
    found: list[tuple[int, str]] = []
    for node in ast.walk(ast.parse(source, path)):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package[: len(package) - node.level + 1]
                base = ".".join((*parts, *([base] if base else [])))
            found.append((node.lineno, base))
            found += [(node.lineno, f"{base}.{alias.name}") for alias in node.names]
        elif (
            isinstance(node, ast.Attribute)
            and isinstance(node.value, ast.Name)
            and node.value.id == "pyglet"
        ):
            found.append((node.lineno, f"pyglet.{node.attr}"))
        elif (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute)
            and node.func.attr == "import_module"
            and node.args
            and isinstance(node.args[0], ast.Constant)
            and isinstance(node.args[0].value, str)
        ):
            found.append((node.lineno, node.args[0].value))
    return found


def violations(path: str, source: str) -> list[str]:
    """`path:line: what` for each import the layers forbid in the module at `path`."""
    parts = Path(path).parts  # ('eggscene', layer, ...)
    layer = parts[1] if len(parts) > 2 else None
    out = []
    for line, module in imported(path, source):
        where = f"{path}:{line}"
        if any(_is(module, gl) for gl in GL_MODULES) and layer != "gl":
            out.append(f"{where}: imports {module}: pyglet's GL belongs in eggscene/gl/")
        elif _is(module, "pyglet") and layer != "gl" and path != "eggscene/app/window.py":
            out.append(f"{where}: imports {module}: pyglet belongs in eggscene/gl/ and the window")
        if layer in NO_GL_LAYERS and (_is(module, "eggscene.gl") or _is(module, "eggscene.app")):
            out.append(f"{where}: imports {module}: eggscene/{layer} runs without GL or a window")
    return out


def modules() -> list[Path]:
    return sorted(PACKAGE.rglob("*.py"))


def test_the_package_keeps_its_layers():
    problems = []
    for path in modules():
        relative = path.relative_to(ROOT).as_posix()
        problems += violations(relative, path.read_text(encoding="utf-8"))
    assert not problems, "\n".join(problems)


def test_every_layer_is_walked():
    layers = {p.relative_to(PACKAGE).parts[0] for p in modules() if p.parent != PACKAGE}
    assert {*NO_GL_LAYERS, "gl", "app"} <= layers
    window = PACKAGE / "app" / "window.py"
    assert any(_is(m, "pyglet") for _, m in imported("eggscene/app/window.py", window.read_text()))


@pytest.mark.parametrize(
    ("path", "source", "expected"),
    [
        ("eggscene/app/window.py", "from pyglet import gl", "pyglet.gl: pyglet's GL"),
        ("eggscene/app/window.py", "import pyglet.gl", "pyglet.gl: pyglet's GL"),
        ("eggscene/app/window.py", "from pyglet.gl import glFinish", "pyglet.gl: pyglet's GL"),
        ("eggscene/app/window.py", "import pyglet\nb = pyglet.graphics.Batch()",
         ":2: imports pyglet.graphics: pyglet's GL"),
        ("eggscene/app/window.py", "from pyglet.graphics.shader import Shader",
         "pyglet.graphics.shader: pyglet's GL"),
        ("eggscene/app/hud.py", "import pyglet.text", "pyglet.text: pyglet belongs"),
        ("eggscene/commands/run.py", "def f():\n    import pyglet", ":2: imports pyglet:"),
        ("eggscene/shading/program.py", "from eggscene.gl.renderer import Renderer",
         "eggscene.gl.renderer: eggscene/shading runs without GL"),
        ("eggscene/cpu/reference.py", "from ..app import window",
         "eggscene.app: eggscene/cpu runs without GL"),
        ("eggscene/scene/light.py", "import importlib\nimportlib.import_module('pyglet.gl')",
         ":2: imports pyglet.gl"),
    ],
)  # fmt: skip
def test_an_added_violation_is_reported_with_its_file_and_line(path, source, expected):
    found = violations(path, source)
    assert found, f"{source!r} in {path} was not reported"
    assert all(message.startswith(f"{path}:") for message in found)
    assert any(expected in message for message in found), found


def test_what_is_allowed_is_not_reported():
    assert violations("eggscene/gl/renderer.py", "from pyglet import gl\nimport pyglet") == []
    assert violations("eggscene/app/window.py", "import pyglet.text\nimport pyglet.shapes") == []
    assert violations("eggscene/app/window.py", "from eggscene.gl import screen") == []
    assert violations("eggscene/shading/lights.py", "from eggscene.scene import Light") == []


# --- import circles and the layers' order ------------------------------------------------


def _type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _statements(tree: ast.AST) -> Iterable[ast.Import | ast.ImportFrom]:
    """Every import statement of `tree`, at any depth, except under `if TYPE_CHECKING:`."""
    stack = [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, ast.Import | ast.ImportFrom):
            yield node
        if isinstance(node, ast.If) and _type_checking(node):
            stack += node.orelse  # the else branch does run
            continue
        stack += ast.iter_child_nodes(node)


def module_name(path: str) -> str:
    """eggscene/scene/__init__.py -> eggscene.scene; tools/bench.py -> tools.bench."""
    parts = Path(path).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports(path: str, source: str, known: Iterable[str]) -> list[tuple[int, str]]:
    """(line, module) of each module of `known` that `source` (the module at `path`) imports
    when it runs: `from eggscene.scene import shape` is eggscene.scene.shape, `from
    eggscene.scene import Scene` the package eggscene.scene, `from . import x` relative to
    `path`'s package. An import of a package's module is not counted as one of the package
    itself (Python runs the package's __init__ first, but that __init__ importing its own
    modules is no circle)."""
    known = set(known)
    package = module_name(path).split(".")
    if Path(path).name != "__init__.py":
        package = package[:-1]

    def within(name: str) -> str | None:
        while name and name not in known:
            name = name.rpartition(".")[0]
        return name or None

    found: list[tuple[int, str]] = []
    tree = ast.parse(source, path)
    for node in sorted(_statements(tree), key=lambda n: (n.lineno, n.col_offset)):
        if isinstance(node, ast.Import):
            targets = [within(alias.name) for alias in node.names]
        else:
            base = node.module or ""
            if node.level:
                base = ".".join([*package[: len(package) - node.level + 1], *[base] * bool(base)])
            targets = [
                f"{base}.{alias.name}" if f"{base}.{alias.name}" in known else within(base)
                for alias in node.names
            ]
        found += [(node.lineno, t) for t in dict.fromkeys(targets) if t is not None]
    return found


def sources() -> dict[str, tuple[str, str]]:
    """module -> (path relative to the repository, source), for eggscene/ and tools/."""
    out = {}
    for path in sorted([*PACKAGE.rglob("*.py"), *TOOLS.rglob("*.py")]):
        relative = path.relative_to(ROOT).as_posix()
        out[module_name(relative)] = (relative, path.read_text(encoding="utf-8"))
    return out


def graph(modules: Mapping[str, tuple[str, str]]) -> dict[str, list[tuple[int, str]]]:
    """module -> (line, module) of each module of `modules` it imports (itself excluded)."""
    return {
        name: [(line, t) for line, t in imports(path, source, modules) if t != name]
        for name, (path, source) in modules.items()
    }


def cycles(edges: Mapping[str, Iterable[tuple[int, str]]]) -> list[list[str]]:
    """The import circles of `edges`: for each strongly connected set of two or more modules,
    one circle through it, as [a, b, ..., a] (Tarjan's algorithm, then a shortest way back)."""
    succ = {m: [t for _, t in ts] for m, ts in edges.items()}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    groups: list[set[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in succ.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = set()
            while True:
                w = stack.pop()
                on.discard(w)
                group.add(w)
                if w == v:
                    break
            if len(group) > 1:
                groups.append(group)

    for v in sorted(succ):
        if v not in index:
            visit(v)
    out = []
    for group in groups:
        start = min(group)
        paths = {start: [start]}
        queue = [start]
        while queue:  # breadth first, within the group, back to `start`
            v = queue.pop(0)
            nxt = [w for w in succ[v] if w in group]
            if start in nxt:
                out.append([*paths[v], start])
                break
            for w in nxt:
                if w not in paths:
                    paths[w] = [*paths[v], w]
                    queue.append(w)
    return sorted(out)


def layer(module: str) -> str | None:
    """The layer of an eggscene module (`scene` for eggscene.scene.shape, `errors` for
    eggscene.errors), `FACADE` for the package eggscene itself, None outside eggscene."""
    parts = module.split(".")
    if parts[0] != "eggscene":
        return None
    return parts[1] if len(parts) > 1 else FACADE


def layer_violations(edges: Mapping[str, Iterable[tuple[int, str]]],
                     paths: Mapping[str, str]) -> list[str]:  # fmt: skip
    """`path:line: what` for each import of a layer not below the importer's in `LAYERS`
    (or from a layer `LAYERS` does not place); tools/ may import any layer."""
    out = []
    for module, targets in edges.items():
        mine = layer(module)
        if mine is None:
            continue
        for line, target in targets:
            theirs = layer(target)
            where = f"{paths[module]}:{line}: imports {target}"
            if theirs is None or theirs == mine:
                continue
            if mine not in LAYERS or theirs not in LAYERS:
                unplaced = mine if mine not in LAYERS else theirs
                out.append(f"{where}: the layer {unplaced!r} has no place in LAYERS")
            elif theirs == FACADE and LAYERS.index(mine) < LAYERS.index(FACADE):
                out.append(f"{where}, the package's facade: import the module that defines "
                           "the name (e.g. eggscene.errors, eggscene.gl.headless)")
            elif LAYERS.index(theirs) > LAYERS.index(mine):
                out.append(f"{where}: {mine} is below {theirs}; move what it needs down")
    return sorted(out)


def test_no_module_imports_itself_round_a_circle():
    modules = sources()
    found = cycles(graph(modules))
    assert not found, "import circles (every import counts, but TYPE_CHECKING's):\n" + "\n".join(
        " -> ".join(c) for c in found)


def test_each_layer_imports_only_the_layers_below_it():
    modules = sources()
    problems = layer_violations(graph(modules), {m: p for m, (p, _) in modules.items()})
    assert not problems, f"LAYERS: {' < '.join(LAYERS)}\n" + "\n".join(problems)


def test_every_layer_has_its_place():
    present = {layer(m) for m in sources()} - {None}
    assert present <= set(LAYERS), f"place {sorted(present - set(LAYERS))} in LAYERS"
    assert len(set(LAYERS)) == len(LAYERS)


def test_imports_are_resolved_as_python_runs_them():
    known = {"eggscene", "eggscene.scene", "eggscene.scene.shape", "eggscene.geometry",
             "eggscene.geometry.egg", "eggscene.errors"}  # fmt: skip
    source = (
        "from typing import TYPE_CHECKING\n"
        "from eggscene.scene import shape, Scene\n"
        "import eggscene.geometry.egg as egg\n"
        "if TYPE_CHECKING:\n    from eggscene.errors import Problem\n"
        "else:\n    import json\n"
        "def f():\n    from ..errors import SceneError\n"
        "import numpy\n"
    )
    assert imports("eggscene/geometry/teapot.py", source, known) == [
        (2, "eggscene.scene.shape"), (2, "eggscene.scene"), (3, "eggscene.geometry.egg"),
        (9, "eggscene.errors"),
    ]  # fmt: skip


def test_a_circle_is_reported_through_every_module_on_it():
    edges = {"a": [(1, "b")], "b": [(1, "c")], "c": [(4, "a"), (5, "d")], "d": [], "e": [(1, "e")]}
    assert cycles(edges) == [["a", "b", "c", "a"]]
    assert cycles({"a": [(1, "b")], "b": []}) == []


@pytest.mark.parametrize(
    ("module", "target", "expected"),
    [
        ("eggscene.geometry.mesh", "eggscene.scene", "geometry is below scene"),
        ("eggscene.scene.shape", "eggscene.config.files", "scene is below config"),
        ("eggscene.app.panel", "eggscene.commands.explain", "app is below commands"),
        ("eggscene.config.walker", "eggscene", "the package's facade"),
        ("eggscene.newlayer.x", "eggscene.errors", "'newlayer' has no place in LAYERS"),
    ],
)  # fmt: skip
def test_an_import_against_the_order_is_reported_with_its_file_and_line(module, target, expected):
    path = module.replace(".", "/") + ".py"
    (found,) = layer_violations({module: [(7, target)]}, {module: path})
    assert found.startswith(f"{path}:7: imports {target}") and expected in found, found


def test_what_the_order_allows_is_not_reported():
    edges = {
        "eggscene.scene.node": [(1, "eggscene.geometry.transform"), (2, "eggscene.scene.shape")],
        "eggscene.config.walker": [(1, "eggscene.scene"), (2, "eggscene.errors")],
        "eggscene": [(1, "eggscene.gl.headless")],
        "eggscene.cli": [(1, "eggscene"), (2, "eggscene.commands.run")],
        "tools.bench": [(1, "eggscene"), (2, "eggscene.app.window")],
    }
    assert layer_violations(edges, {m: m for m in edges}) == []
