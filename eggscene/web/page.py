"""The scene as one self-contained HTML page: WebGL2, the scene's own program, no network.

`page_html(scene)` writes the page: the scene as data (`adapter.scene_document`, meshes as
base64 float32), the program the desktop draws it with as GLSL ES 3.00 (`glsl_es`), and the
page's script (`page.js`, beside this module), all inline, so the file works from a course
page, an e-mail or a notebook's iframe without fetching anything. The script repeats in
JavaScript what the window does each frame (matrices, lights, the mouse bindings) and what
`eggscene explain` computes for a pixel, on the same float32 meshes, so that its pictures
and numbers are the command line's (`tests/web` checks both in a real browser).
"""

from __future__ import annotations

import dataclasses
import html
import json
import math
from collections.abc import Callable
from functools import cache
from pathlib import Path

from eggscene.scene import Scene
from eggscene.web import adapter, function, glsl_es

SCRIPT = Path(__file__).with_name("page.js")
SIZE_LIMIT = 2 * 1024 * 1024
"""Bytes a shipped scene's page stays within (tests/unit/test_web_page.py checks it)."""

STYLE = """html, body { margin: 0; padding: 0; background: #000; overflow: hidden; }
canvas { display: block; }
#overlay { position: absolute; left: 0; top: 0; pointer-events: none; }
#hud, #panel, #error { position: absolute; font: 12px/1.35 monospace; color: #eee;
  background: rgba(0, 0, 0, 0.6); padding: 4px 6px; white-space: pre; pointer-events: none; }
#hud { left: 0; top: 0; }
#panel { left: 0; right: 0; bottom: 0; display: none; font-size: 11px; white-space: pre-wrap; }
#error { left: 0; top: 0; color: #f88; display: none; white-space: pre-wrap; }
#explain-json { display: none; }"""


@cache
def _script() -> str:
    return SCRIPT.read_text(encoding="utf-8")


def programs(scene: Scene, check: Callable[[adapter.ShaderSource], None] | None = None) -> dict:
    """The page's programs: 'scene', the desktop's for the scene's key, and 'values', the
    same with every term a colour or number can switch on (`adapter.with_every_value_term`),
    which the page uses once a `?set=` has changed a light or a material. Each has its
    GLSL ES stages, the uniforms it must have (and may have: with the student's function,
    the driver drops what it leaves unread) and the light table it is uploaded by.

    With `lighting.function`, `check` compiles a GLSL ES stage (raising a located
    `ShaderError`) and decides the student's text (`function.page_key`); without one, the
    text with its integer literals as floats is taken unchecked (`function.float_literals`).
    """
    key = adapter.program_key(scene)
    if key.function is not None:
        if check is not None:
            key = function.page_key(key, check, glsl_es.FLAT_VERTEX)
        else:
            name, text = key.function
            key = dataclasses.replace(key, function=(name, function.float_literals(text)))
    out = {}
    for name, k in (("scene", key), ("values", adapter.with_every_value_term(key, scene))):
        stages = adapter.stage_sources(k, glsl_es.FLAT_VERTEX)
        out[name] = {
            "vertex": glsl_es.to_es(stages["vertex"]),
            "fragment": glsl_es.to_es(stages["fragment"]),
            "uniforms": list(k.uniforms()),
            "optional_uniforms": list(k.optional_uniforms()),
            "lights": adapter.light_table(k),
            "key": adapter.key_fields(k),
        }
    return out


def document(scene: Scene, check: Callable[[adapter.ShaderSource], None] | None = None) -> dict:
    """Everything the page's script reads: the scene, its programs and the shared numbers
    (`check`: see `programs`)."""
    return {
        "scene": adapter.scene_document(scene),
        "programs": programs(scene, check),
        "numbers": adapter.numbers(),
        "sphere": adapter.sphere(scene),
        "material_uniforms": [list(pair) for pair in adapter.MATERIAL_UNIFORMS],
        "markers": _markers(),
    }


def _finite(value: object) -> object:
    """`value` with every infinite or NaN float as a string JSON can hold: a NUL, then
    "Infinity", "-Infinity" or "NaN", which the page's reader turns back into the number (no
    text of a scene can start with a NUL: names refuse control characters)."""
    if isinstance(value, float) and not math.isfinite(value):
        return "\0" + repr(value).replace("inf", "Infinity").replace("nan", "NaN")
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    return value


def _markers() -> dict:
    """`adapter.markers` with its program as GLSL ES 3.00."""
    out = adapter.markers()
    out["vertex"], out["fragment"] = glsl_es.to_es(out["vertex"]), glsl_es.to_es(out["fragment"])
    return out


def _json_in_script(data: dict) -> str:
    """JSON that cannot end its <script> element early nor open a comment in it."""
    text = json.dumps(_finite(data), separators=(",", ":"), allow_nan=False)
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


def page_html(scene: Scene, check: Callable[[adapter.ShaderSource], None] | None = None) -> str:
    """The page for `scene`: one HTML document with everything inline (see the module);
    `check` compiles the student's function's GLSL ES stages at export (see `programs`)."""
    data = _json_in_script(document(scene, check))
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta http-equiv="Content-Security-Policy" content="default-src 'none'; \
script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data:">
<title>{html.escape(scene.title)}</title>
<style>
{STYLE}
</style>
</head>
<body data-frame="0">
<canvas id="scene"></canvas>
<canvas id="overlay"></canvas>
<div id="hud"></div>
<div id="panel"></div>
<div id="error"></div>
<pre id="explain-json"></pre>
<script type="application/json" id="eggscene-data">{data}</script>
<script>
{_script()}
</script>
</body>
</html>
"""
