"""`eggscene explain`: the JSON and text forms, the terms adding up to the reference's pixel,
and the argument errors; no GL (the GPU image is injected, or --no-gpu)."""

from __future__ import annotations

import dataclasses
import json
import re
from pathlib import Path

import numpy as np
import pytest

from eggscene.cli import main
from eggscene.commands import explain as command
from eggscene.config.loader import load_scene
from eggscene.cpu import reference
from eggscene.cpu.explain import explain
from eggscene.cpu.formula import TERMS, UNLIT
from eggscene.scene import Attenuation

ROOT = Path(__file__).resolve().parents[2]
SCENE = str(ROOT / "scenes" / "two_lights.yaml")
LIGHT_TYPES = str(ROOT / "scenes" / "three_light_types.yaml")
SIZE = (64, 64)
KEYS = {"pixel", "object", "point", "normal", "view", "lights", "color", "rgb8", "gpu_rgb8"}
LIGHT_KEYS = {"name", "L", "distance", "attenuation", "n_dot_l", "ambient", "diffuse",
              "specular"}  # fmt: skip


@pytest.fixture
def fake_gpu(monkeypatch):
    """The GPU image replaced by the CPU reference's, plus one level on red: (calls, image)."""
    calls = []

    def draw(scene, size, time):
        calls.append((size, time))
        image = np.round(reference.render(scene, size, time) * 255).astype(np.uint8)
        image[..., 0] = np.minimum(image[..., 0].astype(int) + 1, 255)
        return image

    monkeypatch.setattr(command, "gpu_image", draw)
    return calls


def run_json(capsys, *args: str) -> list[dict]:
    assert main(["explain", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def interior_pixels(scene, count: int, seed: int = 0) -> list[tuple[int, int]]:
    frame = reference.render_frame(scene, SIZE)
    ys, xs = np.nonzero(frame.interior)
    pick = np.random.default_rng(seed).choice(len(xs), count, replace=False)
    return [(int(xs[i]), int(ys[i])) for i in pick]


@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
@pytest.mark.parametrize("path", [SCENE, LIGHT_TYPES])
def test_the_explanation_is_the_reference_pixel_everywhere(path, shading):
    # Every pixel of the image, background and silhouettes included, two-sided on.
    scene = load_scene(path, [f"lighting.shading={shading}", "lighting.two_sided=true"])
    frame = reference.render_frame(scene, SIZE)
    pixels = [(x, y) for y in range(SIZE[1]) for x in range(SIZE[0])]
    out = explain(scene, pixels, SIZE)
    colors = np.array([e.color for e in out]).reshape(SIZE[1], SIZE[0], 3)
    np.testing.assert_allclose(colors, frame.color, rtol=0, atol=1e-12)
    drawn = np.array([e.object is not None for e in out]).reshape(SIZE[1], SIZE[0])
    np.testing.assert_array_equal(drawn, frame.covered)
    interior = np.array([e.interior for e in out]).reshape(SIZE[1], SIZE[0])
    np.testing.assert_array_equal(interior, frame.interior)
    assert frame.covered.sum() > 200


@pytest.mark.parametrize("model", ["phong", "blinn"])
def test_the_terms_add_up_to_the_sum_and_the_json_has_every_key(capsys, fake_gpu, model):
    scene = load_scene(LIGHT_TYPES, [f"lighting.model={model}"])
    (x, y), (bx, by) = interior_pixels(scene, 1)[0], (0, 0)
    doc = run_json(capsys, LIGHT_TYPES, "--size", "64x64", "--set", f"lighting.model={model}",
                   "--pixel", f"{x},{y}", "--pixel", f"{bx},{by}")  # fmt: skip
    assert fake_gpu == [((64, 64), 0.0)]
    lit, background = doc
    assert KEYS <= set(lit) and KEYS <= set(background)
    assert lit["pixel"] == [x, y] and lit["object"] == "egg"
    assert [li["name"] for li in lit["lights"]] == ["lamp", "sky", "spot"]
    total = np.add(lit["emission"], lit["global_ambient"])
    for li in lit["lights"]:
        assert LIGHT_KEYS <= set(li)
        assert ("R" in li) == (model == "phong") and ("H" in li) == (model == "blinn")
        total = total + np.add(li["ambient"], li["diffuse"]) + li["specular"]
        assert np.isclose(np.linalg.norm(li["L"]), 1)
        if li["type"] == "directional":
            assert li["distance"] is None and li["attenuation"] == 1
        else:
            a = li["attenuation_coefficients"]
            d = li["distance"]
            assert set(a) == {f.name for f in dataclasses.fields(Attenuation)}
            att = 1 / (a["constant"] + a["linear"] * d + a["quadratic"] * d * d)
            assert np.isclose(li["attenuation"], att)
        assert np.isclose(li["n_dot_l"], np.dot(lit["normal"], li["L"]))
    np.testing.assert_allclose(total, lit["sum"], atol=1e-12)
    np.testing.assert_allclose(np.clip(total, 0, 1), lit["color"], atol=1e-12)
    assert lit["rgb8"] == [round(c * 255) for c in lit["color"]]
    expected = reference.render_frame(scene, SIZE).color[y, x]
    np.testing.assert_allclose(lit["color"], expected, atol=1e-12)
    assert lit["gpu_rgb8"][0] == min(lit["rgb8"][0] + 1, 255)
    assert lit["difference"][1:] == [0, 0]
    eye = np.array(scene.camera.eye)
    np.testing.assert_allclose(lit["view"], (eye - lit["point"]) / np.linalg.norm(
        eye - lit["point"]))  # fmt: skip
    assert np.isclose(np.linalg.norm(lit["normal"]), 1)
    assert background["object"] is None and background["lights"] == []
    assert background["background"] == list(scene.window.background)


def test_gouraud_gives_three_vertices_whose_weights_mix_the_clamped_colours(capsys, fake_gpu):
    scene = load_scene(SCENE, ["lighting.shading=gouraud"])
    x, y = interior_pixels(scene, 1, seed=3)[0]
    (doc,) = run_json(capsys, SCENE, "--size", "64x64", "--set", "lighting.shading=gouraud",
                      "--pixel", f"{x},{y}")  # fmt: skip
    vertices = doc["vertices"]
    assert len(vertices) == 3 and np.isclose(sum(v["weight"] for v in vertices), 1)
    assert [v["weight"] for v in vertices] == doc["weights"]
    mixed = sum(v["weight"] * np.array(v["clamped"]) for v in vertices)
    np.testing.assert_allclose(mixed, doc["color"], atol=1e-12)


def test_the_text_reads_as_the_formula(capsys, fake_gpu):
    scene = load_scene(SCENE)
    x, y = interior_pixels(scene, 1)[0]
    assert main(["explain", SCENE, "--size", "64x64", "--pixel", f"{x},{y}", "--pixel", "0,0"]) == 0
    out = capsys.readouterr().out
    assert f"pixel {x},{y} of 64x64 at t = 0: egg, front face, interior" in out
    for text in ("light blue (point)", "light yellow (point)", "att = 1 / (1 + 0.05*",
                 "R = reflect(-L, N)", "(R.V)^n", "diffuse  = att*kd*Id*max(N.L, 0) =",
                 "I = ke + ka*Ga + sum", "clamped to [0, 1]", "8-bit: round(255*I)",
                 "GPU - formula = (1, 0, 0) levels", "pixel 0,0 of 64x64 at t = 0: the "
                 "background (0, 0, 0)"):  # fmt: skip
        assert text in out, text


def test_no_gpu_draws_nothing(capsys, fake_gpu):
    (doc,) = run_json(capsys, SCENE, "--size", "32x32", "--pixel", "16,16", "--no-gpu")
    assert fake_gpu == [] and doc["gpu_rgb8"] is None


@pytest.mark.parametrize(
    "args, message",
    [(["--pixel", "64,0"], "pixel 64,0 is outside the 64x64 image"),
     (["--pixel", "3,64"], "pixel 3,64 is outside the 64x64 image")],
)  # fmt: skip
def test_a_pixel_outside_the_image_is_a_usage_error(capsys, fake_gpu, args, message):
    assert main(["explain", SCENE, "--size", "64x64", *args]) == 2
    assert message in capsys.readouterr().err and fake_gpu == []


@pytest.mark.parametrize("pixel", ["3", "a,b", "1,2,3", "-1,4", "4,-1"])
def test_a_malformed_pixel_is_an_argparse_error(capsys, pixel):
    with pytest.raises(SystemExit) as exit_:
        main(["explain", SCENE, f"--pixel={pixel}"])
    assert exit_.value.code == 2
    assert "argument --pixel" in capsys.readouterr().err


def test_a_pixel_is_required(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["explain", SCENE])
    assert exit_.value.code == 2


def test_a_scene_error_is_located(tmp_path, capsys, fake_gpu):
    bad = tmp_path / "bad.yaml"
    bad.write_text("objects:\n  - shape: egg\n    colour: [1, 0, 0]\n")
    assert main(["explain", str(bad), "--pixel", "1,1"]) == 1
    err = capsys.readouterr().err
    assert f"{bad}:3:5" in err and "colour" in err and fake_gpu == []


def test_plot_draws_the_arrows_on_the_image(tmp_path, capsys, fake_gpu):
    pytest.importorskip("matplotlib")
    from PIL import Image

    out = tmp_path / "fig2.png"
    assert main(["explain", SCENE, "--size", "64x64", "--pixel", "34,24", "--plot", str(out),
                 "--no-gpu"]) == 0  # fmt: skip
    picture = np.asarray(Image.open(out).convert("RGB")).astype(int)
    assert picture.shape[0] >= 64
    white = np.all(picture > 240, axis=2)  # N is drawn in white; the scene has no white
    assert white.sum() > 20


JSON_LIGHT_KEYS = {
    "phong": ["name", "type", "attenuation_coefficients", "L", "distance", "attenuation",
              "spot", "n_dot_l", "R", "r_dot_v", "specular_factor", "ambient", "diffuse",
              "specular"],
    "blinn": ["name", "type", "attenuation_coefficients", "L", "distance", "attenuation",
              "spot", "n_dot_l", "H", "n_dot_h", "specular_factor", "ambient", "diffuse",
              "specular"],
}  # fmt: skip
"""The keys users and tests read: a change here is a change of the JSON format."""


@pytest.mark.parametrize("model", ["phong", "blinn"])
def test_the_json_keys_are_the_terms_and_stay_what_they_were(capsys, fake_gpu, model):
    scene = load_scene(LIGHT_TYPES, [f"lighting.model={model}", "lighting.shading=gouraud"])
    x, y = interior_pixels(scene, 1)[0]
    (doc,) = run_json(capsys, LIGHT_TYPES, "--size", "64x64", "--pixel", f"{x},{y}", "--set",
                      f"lighting.model={model}", "--set", "lighting.shading=gouraud")  # fmt: skip
    sample_keys = ["point", "normal", "view", "lights", "emission", "global_ambient", "sum",
                   "clamped"]  # fmt: skip
    for sample in (doc, *doc["vertices"]):
        assert [k for k in sample if k in sample_keys] == sample_keys
        for light in sample["lights"]:
            assert list(light) == JSON_LIGHT_KEYS[model]
    assert [t.key_for(model) for t in TERMS] == JSON_LIGHT_KEYS[model][3:]


def test_the_text_has_a_line_for_every_term(capsys, fake_gpu):
    scene = load_scene(LIGHT_TYPES)
    x, y = interior_pixels(scene, 1)[0]
    (e,) = explain(scene, [(x, y)], SIZE)
    text = command.to_text(e, scene, 0.0, None)
    for part in e.sample.lights:
        block = text.split(f"light {part.light.name} ")[1].split("\n  light ")[0]
        if part.light.type == "directional":  # at infinity: no d
            assert "towards the light, at infinity" in block
            continue
        for t in TERMS:
            symbol = t.symbol_for(scene.lighting.model)
            assert (re.search(rf"(^|\W){re.escape(symbol)}\s*=", block) is not None
                    ) == t.applies(part.light), (part.light.name, symbol)  # fmt: skip
    for t in UNLIT:
        assert f" {t.symbol} = " in text
