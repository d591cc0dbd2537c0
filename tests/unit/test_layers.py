"""The layers' imports, read from the source (every module under eggscene/, every import in
it, at the top or inside a function): pyglet's GL is confined to eggscene/gl/, pyglet to
eggscene/gl/ and the window, and the layers below the GL know nothing of it."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "eggscene"

GL_MODULES = ("pyglet.gl", "pyglet.graphics")  # pyglet's OpenGL, in any form
NO_GL_LAYERS = ("scene", "config", "geometry", "shading", "cpu")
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
