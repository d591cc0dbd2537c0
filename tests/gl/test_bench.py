"""`python -m tools.bench --quick` produces every figure (no timing is asserted)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).parents[2]


def test_quick_bench_reports_every_figure(tmp_path: Path, gl_context):
    out = tmp_path / "bench.json"
    result = subprocess.run(
        [sys.executable, "-m", "tools.bench", "--quick", "--json", str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stderr
    data = json.loads(out.read_text())
    assert data["skipped"] == {}
    machine = data["machine"]
    for key in ("cpu", "cores", "python", "numpy", "pyglet", "gl_renderer", "gl_version", "commit"):
        assert machine[key]
    names = {row["name"] for row in data["results"]}
    expected = {
        "two_lights 800x800: vs empty frame",
        "two_lights 800x800: vs pyrender",
        "two_lights, 1 light 800x800: vs moderngl",
        "two_lights, 2 lights 800x800: vs moderngl",
        "two_lights, 4 lights 800x800: vs moderngl",
        "two_lights, 8 lights 800x800: vs moderngl",
        "teapot 800x800: vs empty frame",
        "two_lights, 1 light: shipped program vs unguarded",
        "two_lights, 8 lights: WIDE_RANGE program vs unguarded",
        "teapot 800x800: vs pyrender",
        "egg 64: vs cos/sin floor",
        "egg 64: vs per-vertex loop",
        "egg 256: vs cos/sin floor",
        "egg 256: vs per-vertex loop",
        "teapot 8 (default): vs per-vertex loop",
        "drag: Python per motion event, app window (100 events)",
        "drag: Python per frame (on_draw, HUD on), lights moving",
        "drag: frame with moved lights, 800x800 (on_draw + glFinish)",
        "drag: frame with the HUD and markers, 800x800 (on_draw + glFinish)",
        "drag: frame with a pick's live panel, 800x800 (on_draw + glFinish)",
        "eggscene check two_lights (cold process)",
        "eggscene render two_lights 800x800 (cold process)",
        "eggscene render two_lights 800x800 (cold process, shader cache warm)",
        "eggscene run two_lights: first frame on screen (cold process, shader cache off)",
        "eggscene run two_lights: first frame on screen (cold process, shader cache warm)",
        "file written -> new scene drawn (0.25 s polling)",
        "two_lights 800x800, one pixel: vs GPU frame",
        "two_lights 800x800, one pixel: vs CPU reference frame",
        "16 small scenes 200x200: default --jobs",
        "16 small scenes 200x200: --jobs 2",
        "4 animations 400x400 x 8 frames: default --jobs",
        "drag: page's frame, its own loop (two_lights, 800x800, SwiftShader)",
        "drag: page's frame through Playwright's mouse (frame interval)",
        "drag: page's frame with a picked point explained at each event",
        "drag: page's own loop, the egg's 32,256 triangles",
        "check 20,000 objects, half unnamed: vs 2,000",
        "check 3,000 near-miss material names: vs 300",
        "check and build the 25-level nested formula at 256: vs 12 levels",
        "refuse a formula over the budget at 2048: vs checking and building it at 64",
    }
    assert expected <= names, expected - names
    for row in data["results"]:
        timing = row["timing"]
        assert timing["median"] > 0 and timing["p25"] <= timing["median"] <= timing["p75"]
        if row["baseline_timing"] is not None:
            assert row["ratio"] == timing["median"] / row["baseline_timing"]["median"]
        # every figure is a ratio to a baseline measured in the same run (a peer's only when
        # it is installed; a peer whose picture is unlit is "invalid", which fails here)
        peer = row["name"].endswith(("vs pyrender", "vs moderngl"))
        skipped = peer and "skipped" in row["extra"]
        assert row["ratio"] is not None or skipped, row["name"]
    by_name = {row["name"]: row for row in data["results"]}
    drag = next(r for n, r in by_name.items() if n.startswith("drag: frame"))
    assert drag["extra"]["uploads"] == 0, "moving a light must update uniforms only"
    # counted on every glBufferData / glBufferSubData, not by the renderer itself
    assert drag["extra"]["all_buffer_uploads_hud_off"] == 0, "with the HUD off, nothing at all"
    assert drag["met"]
    page = by_name["drag: page's frame through Playwright's mouse (frame interval)"]
    assert page["extra"]["webgl_calls_during_drag"] == {}, "no upload, compile or read-back"
    assert page["met"]
    assert by_name["eggscene check two_lights (cold process)"]["met"], "check imported pyglet"
    assert "ratio = this figure's median / its baseline's median" in result.stdout
    assert "bench: mesh done in" in result.stderr, "progress goes to stderr"


def test_json_to_stdout_replaces_the_table(gl_context):
    result = subprocess.run(
        [sys.executable, "-m", "tools.bench", "--quick", "--only", "mesh", "--json", "--quiet"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    assert {row["section"] for row in data["results"]} == {"mesh"}
    assert result.stderr == ""


def test_the_upload_counter_sees_the_renderers_uploads_and_unpatches(gl_context):
    from pyglet import gl

    from eggscene.config.loader import load_scene
    from eggscene.gl.renderer import Renderer
    from tools.bench import UploadCounter

    original = gl.glBufferData
    counter = UploadCounter()
    try:
        renderer = Renderer(load_scene(ROOT / "scenes" / "teapot.yaml"))  # one mesh: 2 uploads
    finally:
        counter.close()
    assert counter.count == renderer.upload_count == 2
    assert gl.glBufferData is original
    renderer.delete()


def test_scaling_quick_prints_the_tables(gl_context):
    # only with --scaling; the mesh section keeps the rest of the run short
    result = subprocess.run(
        [sys.executable, "-m", "tools.bench", "--quick", "--scaling", "--only", "mesh",
         "--quiet"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stderr
    for axis in ("egg resolution", "lights", "image size"):
        assert f"frame time against {axis}" in result.stdout, axis
    assert "| egg resolution | eggscene" in result.stdout
    assert "finding: 4x the triangles costs" in result.stdout
    assert "-limited" in result.stdout
