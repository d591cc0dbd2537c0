"""`eggscene.show` as a notebook displays it, and the example notebook run by nbclient."""

from __future__ import annotations

import html
import re
from pathlib import Path

import pytest

import eggscene
from eggscene.errors import SceneError
from eggscene.web.notebook import Shown, show

ROOT = Path(__file__).resolve().parents[2]
TWO_LIGHTS = ROOT / "scenes" / "two_lights.yaml"


def test_repr_html_is_the_page_in_an_iframe_srcdoc():
    shown = eggscene.show(TWO_LIGHTS, "window.size=[320, 240]", "lights.blue.orbit.azimuth=90")
    text = shown._repr_html_()
    match = re.fullmatch(r'<iframe srcdoc="([^"]*)" width="320" height="240" .*></iframe>', text,
                         re.S)  # fmt: skip
    assert match, text[:200]
    assert html.unescape(match.group(1)) == shown.html()
    assert shown.scene.lights[0].orbit.azimuth == pytest.approx(1.5707963267948966)


def test_a_scene_object_shows_as_it_is_or_reloads_its_file_for_overrides():
    scene = eggscene.load_scene(TWO_LIGHTS)
    assert show(scene).scene is scene
    moved = show(scene, "camera.fov_y=40").scene
    assert moved.camera.fov_y == pytest.approx(0.6981317007977318)
    with pytest.raises(ValueError, match="no file"):
        show(eggscene.load_scene_text("objects: []\nlights: []\n"), "camera.fov_y=40")


def test_a_broken_override_is_the_usual_located_error():
    located = r"--set #1: lights\[0\].orbit.radius"
    with pytest.raises(SceneError, match=located):
        show(TWO_LIGHTS, "lights.blue.orbit.radius=-1")


def test_repr_png_is_renders_picture(gl_context):
    import io

    import numpy as np
    from PIL import Image

    shown = show(TWO_LIGHTS, "window.size=[64, 48]")
    assert isinstance(shown, Shown)
    picture = np.asarray(Image.open(io.BytesIO(shown._repr_png_())).convert("RGB"))
    np.testing.assert_array_equal(picture, eggscene.render(shown.scene))


def test_the_example_notebook_runs_and_shows_page_and_picture(gl_context):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    notebook = nbformat.read(ROOT / "notebooks" / "eggscene.ipynb", as_version=4)
    client = nbclient.NotebookClient(notebook, timeout=300, kernel_name="python3",
                                     resources={"metadata": {"path": str(ROOT / "notebooks")}})
    client.execute()
    shown = [output["data"] for cell in notebook.cells if cell.cell_type == "code"
             for output in cell.outputs if output.get("output_type") == "execute_result"]
    assert len(shown) == 2
    for data in shown:
        assert data["text/html"].startswith("<iframe srcdoc=")
        assert data["image/png"]  # base64 PNG: render's picture, for front ends without JS
    assert "bytes" in notebook.cells[-1].outputs[0]["text"]
