"""eggscene.export.gl1 and the `.c` / `.py` branch of `eggscene export` (no GL, no compiler):
what OpenGL 1.x cannot do said once per key, refused keys, the calls and their keys, the
writer and the inputs it will not overwrite."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from eggscene.cli import main
from eggscene.commands import export_program as command
from eggscene.config.loader import load_scene
from eggscene.export import c, gl1, pyopengl

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"


def test_what_gl_cannot_do_is_one_note_per_key_with_its_setting():
    scene = load_scene(SCENES / "two_lights.yaml")
    notes = gl1.notes(scene)
    assert [n.key for n in notes] == ["lighting.model", "lighting.shading",
                                      "lighting.attenuate_ambient"]  # fmt: skip
    assert gl1.nearest_settings(scene) == ["lighting.model=blinn", "lighting.shading=gouraud",
                                           "lighting.attenuate_ambient=true"]  # fmt: skip
    assert "blue, yellow" in notes[2].message
    nearest = load_scene(SCENES / "two_lights.yaml", overrides=gl1.nearest_settings(scene))
    assert gl1.notes(nearest) == ()  # eggscene then draws what OpenGL 1.x draws


@pytest.mark.parametrize(
    "setting, key, setting_back",
    [
        ("lighting.shading=flat", "lighting.shading", "lighting.shading=gouraud"),
        ("window.samples=4", "window.samples", "window.samples=0"),
    ],
)
def test_flat_shading_and_multisampling_are_notes_too(setting, key, setting_back):
    scene = load_scene(SCENES / "torus.yaml", overrides=[setting])
    (note,) = [n for n in gl1.notes(scene) if n.key == key]
    assert note.setting == setting_back


def test_an_unattenuated_light_needs_no_ambient_note():
    scene = load_scene(SCENES / "torus.yaml")  # its lights have no attenuation
    assert "lighting.attenuate_ambient" not in [n.key for n in gl1.notes(scene)]


def test_the_calls_name_their_keys():
    program = gl1.describe(load_scene(SCENES / "three_light_types.yaml"))
    calls = [s for s in program.setup + program.lights if isinstance(s, gl1.Call)]
    keyed = {(s.function, s.key) for s in calls}
    assert ("glLightf", "lights.spot.spot.cutoff") in keyed
    assert ("glLightfv", "lights.sky.orbit") in keyed  # w = 0, from its orbit point
    sky = next(s for s in calls if s.key == "lights.sky.orbit")
    assert sky.args[2].values[3] == 0.0
    assert [d.button for d in program.drags] == ["left", "middle", "right"]


def test_shininess_over_128_is_refused_naming_the_key(tmp_path, capsys):
    out = tmp_path / "lab.c"
    status = main(["export", str(SCENES / "two_lights.yaml"), "-o", str(out),
                   "--set", "materials.white_shiny.shininess=200"])  # fmt: skip
    assert status == 1 and not out.exists()
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert "materials.white_shiny.shininess: cannot be exported to OpenGL 1.x: 200 is more" in (
        err[0])  # fmt: skip


def test_a_key_the_export_does_not_know_is_refused():
    scene = load_scene(SCENES / "two_lights.yaml")
    newer = dataclasses.make_dataclass(
        "Lighting", [("model", str), ("encoding", str, dataclasses.field(default="linear"))])
    with pytest.raises(gl1.Refused, match="lighting.encoding"):
        gl1.describe(dataclasses.replace(scene, lighting=newer("blinn", "srgb")))
    gl1._check_known(newer("blinn"), "lighting")  # at its default it draws nothing else


def test_a_key_it_does_not_know_inside_a_lights_section_is_refused_too():
    scene = load_scene(SCENES / "two_lights.yaml")
    newer = dataclasses.make_dataclass(
        "Attenuation", [("constant", float), ("range", float, dataclasses.field(default=-1.0))])
    light = dataclasses.replace(scene.lights[0], attenuation=newer(1.0, 8.0))
    with pytest.raises(gl1.Refused, match=rf"lights.{light.name}.attenuation.range"):
        gl1.describe(dataclasses.replace(scene, lights=(light, *scene.lights[1:])))


def test_a_shape_kind_it_has_no_loops_for_is_described_by_its_own_keys():
    from eggscene.export import shapes
    from eggscene.scene.shape import Shape

    @dataclasses.dataclass(frozen=True)
    class Sphere(Shape):
        kind = "sphere"
        radius: float = 2.0
        resolution: int = 16

        def vertex_count(self) -> int:
            return 0

        def build(self, dtype: type):  # noqa: ANN202
            raise AssertionError("only described, never built")

    assert shapes.describe(Sphere()) == "sphere, radius 2.0, resolution 16"


@pytest.mark.parametrize("suffix", ["c", "py"])
def test_the_notes_go_to_stderr_once_and_into_the_program(tmp_path, capsys, suffix):
    out = tmp_path / f"lab.{suffix}"
    assert main(["export", str(SCENES / "two_lights.yaml"), "-o", str(out)]) == 0
    err = capsys.readouterr().err
    for key in ("lighting.model", "lighting.shading", "lighting.attenuate_ambient"):
        assert err.count(f": {key}: ") == 1
    text = out.read_text()
    assert "lighting.model: phong: OpenGL 1.x has only Blinn's" in " ".join(text.split())
    assert "--set lighting.model=blinn --set lighting.shading=gouraud" in text
    assert "glLightfv(GL_LIGHT0, GL_DIFFUSE" in text and "lights.blue.diffuse" in text
    if suffix == "py":
        compile(text, str(out), "exec")  # valid Python


def test_the_program_goes_through_the_atomic_writer(tmp_path, monkeypatch):
    written = []

    def record(path, write):
        written.append(path)
        with open(path, "wb") as f:
            write(f)

    monkeypatch.setattr(command, "write_atomically", record)
    out = tmp_path / "lab.c"
    assert main(["export", str(SCENES / "teapot.yaml"), "-o", str(out)]) == 0
    assert written == [str(out)] and "glutSolidTeapot(3.0)" in out.read_text()


def test_the_scene_file_is_never_overwritten(tmp_path, capsys):
    scene = tmp_path / "scene.c"  # a scene file whose name ends in .c
    scene.write_text((SCENES / "torus.yaml").read_text())
    before = scene.read_text()
    assert main(["export", str(scene), "-o", str(scene)]) == 2
    assert "is the scene file" in capsys.readouterr().err
    assert scene.read_text() == before


def test_object_selection_is_for_meshes(tmp_path, capsys):
    assert main(["export", str(SCENES / "torus.yaml"), "-o", str(tmp_path / "t.py"),
                 "--object", "torus"]) == 2  # fmt: skip
    assert "--object selects meshes" in capsys.readouterr().err


def test_both_writers_format_one_description():
    program = gl1.describe(load_scene(SCENES / "egg_yellow.yaml"))
    c_text, py_text = c.write(program), pyopengl.write(program)
    for s in program.setup:
        if isinstance(s, gl1.Call):
            assert f"{s.function}(" in c_text and f"{s.function}(" in py_text
    assert "glRotated(30.0 * t, 1.0, 1.0, 1.0)" in c_text
    assert "glRotated(30.0 * t, 1.0, 1.0, 1.0)" in py_text
