"""Every output through the one writer (`eggscene.files.write_atomically`): never over an
input, whole or not at all, with the umask's or the replaced file's mode, through symlinks;
and the commands that write (export, explain --plot, schema -o) follow the same rule."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from eggscene.cli import main
from eggscene.files import Unwritable, check_output, write_atomically

ROOT = Path(__file__).resolve().parents[2]
MESH_SCENE = """\
objects:
  - shape: mesh
    file: tri.obj
lights: []
"""
TRIANGLE = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"


def test_a_failed_write_leaves_the_old_file_whole_and_no_temporary(tmp_path):
    path = tmp_path / "out.bin"
    path.write_bytes(b"old")

    def fail(f) -> None:  # noqa: ANN001
        f.write(b"half")
        raise OSError("disk full")

    with pytest.raises(OSError):
        write_atomically(path, fail)
    assert path.read_bytes() == b"old" and os.listdir(tmp_path) == ["out.bin"]


def test_a_new_file_gets_the_umask_and_a_replaced_one_keeps_its_mode(tmp_path):
    old = os.umask(0o022)
    try:
        new = tmp_path / "new.bin"
        write_atomically(new, lambda f: f.write(b"x"))
        assert stat.S_IMODE(new.stat().st_mode) == 0o644  # not mkstemp's 0600
        new.chmod(0o640)
        write_atomically(new, lambda f: f.write(b"y"))
        assert stat.S_IMODE(new.stat().st_mode) == 0o640
    finally:
        os.umask(old)


def test_a_symlink_is_written_through(tmp_path):
    target = tmp_path / "real.txt"
    target.write_text("old")
    link = tmp_path / "link.txt"
    link.symlink_to(target)
    write_atomically(link, lambda f: f.write(b"new"))
    assert link.is_symlink() and target.read_text() == "new"


def test_an_input_a_folder_or_a_missing_folder_is_no_output(tmp_path):
    scene = tmp_path / "s.yaml"
    scene.write_text("x")
    (tmp_path / "hard.yaml").hardlink_to(scene)
    for path, message in ((scene, "is an input"), (tmp_path / "hard.yaml", "is an input"),
                          (tmp_path, "is a directory"),
                          (tmp_path / "no" / "x.png", "does not exist")):  # fmt: skip
        with pytest.raises(Unwritable, match=message):
            check_output(path, [scene])


@pytest.fixture
def mesh_scene(tmp_path: Path) -> Path:
    (tmp_path / "tri.obj").write_text(TRIANGLE)
    path = tmp_path / "s.yaml"
    path.write_text(MESH_SCENE)
    return path


def test_export_refuses_to_overwrite_the_scenes_mesh_file(mesh_scene, capsys):
    mesh = mesh_scene.parent / "tri.obj"
    assert main(["export", str(mesh_scene), "-o", str(mesh)]) == 2
    assert "is an input" in capsys.readouterr().err
    assert mesh.read_text() == TRIANGLE


def test_explain_plot_refuses_to_overwrite_the_scene(mesh_scene, capsys):
    link = mesh_scene.parent / "s.png"
    link.symlink_to(mesh_scene)  # a .png name, but the scene file behind it
    status = main(["explain", str(mesh_scene), "--pixel", "1,1", "--no-gpu", "--plot",
                   str(link)])  # fmt: skip
    assert status == 2 and "is an input" in capsys.readouterr().err
    assert mesh_scene.read_text() == MESH_SCENE


def test_exported_files_get_the_umask(mesh_scene):
    out = mesh_scene.parent / "out.obj"
    old = os.umask(0o022)
    try:
        assert main(["export", str(mesh_scene), "-o", str(out)]) == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE(out.stat().st_mode) == 0o644


def test_a_name_with_a_newline_cannot_add_lines_to_an_obj(mesh_scene):
    out = mesh_scene.parent / "out.obj"
    mesh_scene.write_text(MESH_SCENE.replace("  - shape", '  - name: "a\\nv 9 9 9\\nb"\n'
                                                           "    shape"))  # fmt: skip
    assert main(["export", str(mesh_scene), "-o", str(out)]) == 0
    lines = out.read_text().splitlines()
    assert r"o a\x0av 9 9 9\x0ab" in lines
    assert len([line for line in lines if line.startswith("v ")]) == 3  # no "v 9 9 9"
    assert "v 9 9 9" not in lines


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--check", "/dev/zero"], "is a character device, not a schema file"),
        (["--check", "FOLDER"], "is a directory, not a schema file"),
        (["--check", "FIFO"], "is a FIFO"),
        (["--check", "LATIN1"], "out of date"),
        (["-o", "FOLDER/no/x.json"], "does not exist"),
        (["-o", "FOLDER"], "is a directory"),
    ],
)
def test_schema_reads_and_writes_through_the_bounded_reader_and_the_writer(
    tmp_path, capsys, args, message
):
    os.mkfifo(tmp_path / "fifo")
    (tmp_path / "latin1.json").write_bytes("caf\xe9".encode("latin-1"))
    names = {"FOLDER": str(tmp_path), "FIFO": str(tmp_path / "fifo"),
             "LATIN1": str(tmp_path / "latin1.json")}  # fmt: skip
    args = [next((a.replace(k, v) for k, v in names.items() if a.startswith(k)), a)
            for a in args]  # fmt: skip
    assert main(["schema", *args]) == 1
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_schema_output_is_written_atomically(tmp_path):
    out = tmp_path / "schema.json"
    assert main(["schema", "-o", str(out)]) == 0
    assert main(["schema", "--check", str(out)]) == 0
    assert [p.name for p in tmp_path.iterdir()] == ["schema.json"]


def test_a_missing_matplotlib_is_one_line_before_any_work(mesh_scene, capsys, monkeypatch):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "matplotlib" else real(name, *a))
    out = mesh_scene.parent / "plot.png"
    status = main(["explain", str(mesh_scene), "--pixel", "1,1", "--no-gpu", "--plot",
                   str(out)])  # fmt: skip
    captured = capsys.readouterr()
    assert status == 2 and captured.out == "" and not out.exists()
    (line,) = captured.err.strip().splitlines()
    assert "needs matplotlib" in line and "eggscene[plot]" in line


GLSL = (ROOT / "tests" / "data" / "light_term" / "correct").glob("*.glsl")


@pytest.mark.parametrize("jobs", ["1", "2"])
def test_a_batch_never_writes_over_a_file_its_scenes_read(tmp_path, capsys, jobs):
    """Each scene of a batch writes DIR/<stem>.png; here a's mesh file and b's lighting
    function are links to exactly those outputs (the links' names are the formats the
    scenes use): both scenes are refused before they are drawn, in this process (--jobs 1)
    or in workers, and the files they read are as they were."""
    out = tmp_path / "out"
    out.mkdir()
    (out / "a.png").write_text(TRIANGLE)
    (tmp_path / "tri.obj").symlink_to(out / "a.png")
    (tmp_path / "a.yaml").write_text(MESH_SCENE)
    glsl = next(iter(GLSL)).read_text()
    (out / "b.png").write_text(glsl)
    (tmp_path / "term.glsl").symlink_to(out / "b.png")
    (tmp_path / "b.yaml").write_text("lighting: {function: term.glsl}\nobjects: [{shape: egg}]\n"
                                     "lights: [{position: [0, 0, 10]}]\n")  # fmt: skip
    assert main(["check", str(tmp_path / "b.yaml")]) == 0  # a scene that would draw
    capsys.readouterr()
    status = main(["render", str(tmp_path / "a.yaml"), str(tmp_path / "b.yaml"),
                   "-o", f"{out}/", "--jobs", jobs])  # fmt: skip
    err = capsys.readouterr().err
    assert status == 1 and err.count("is an input") == 2, err
    assert "2 of 2 scenes failed" in err and "Traceback" not in err
    assert (out / "a.png").read_text() == TRIANGLE and (out / "b.png").read_text() == glsl
    assert sorted(p.name for p in out.iterdir()) == ["a.png", "b.png"]


def test_a_batch_refuses_a_scene_that_reads_another_scenes_output(tmp_path, capsys):
    """c's mesh is where the batch writes d's picture: c is refused before it is drawn (the
    scene that writes there, d, is another job: see the report of issue 24 for why d is not
    stopped too)."""
    out = tmp_path / "out"
    out.mkdir()
    (out / "d.png").write_text(TRIANGLE)
    (tmp_path / "tri.obj").symlink_to(out / "d.png")
    (tmp_path / "c.yaml").write_text(MESH_SCENE)
    (tmp_path / "d.yaml").write_text("camera: {fov_y: 400}\n")  # not drawn: no GL here
    status = main(["render", str(tmp_path / "c.yaml"), str(tmp_path / "d.yaml"),
                   "-o", f"{out}/", "--jobs", "1"])  # fmt: skip
    err = capsys.readouterr().err
    assert status == 1 and "which" in err and "is where the batch writes" in err, err


def test_a_batch_refuses_an_output_that_is_one_of_its_scene_files(tmp_path, capsys):
    """`render x.png y.yaml -o DIR/`: x.png is a scene (YAML, whatever its name), and DIR/x.png
    its output: refused before any work, the scene file whole."""
    scene = tmp_path / "x.png"
    scene.write_text(MESH_SCENE)
    (tmp_path / "tri.obj").write_text(TRIANGLE)
    (tmp_path / "y.yaml").write_text(MESH_SCENE)
    status = main(["render", str(scene), str(tmp_path / "y.yaml"), "-o", f"{tmp_path}/"])
    assert status == 2 and "is an input" in capsys.readouterr().err
    assert scene.read_text() == MESH_SCENE and not (tmp_path / "y.png").exists()


def test_render_and_export_refuse_to_write_over_the_lighting_function(tmp_path, capsys):
    """The student's lighting.function is an input like the scene and its meshes
    (`Scene.files`): an output named as an image or a mesh but linked to it is refused."""
    glsl = next(iter(GLSL)).read_text()
    (tmp_path / "term.glsl").write_text(glsl)
    scene = tmp_path / "s.yaml"
    scene.write_text("lighting: {function: term.glsl}\nobjects: [{shape: egg}]\n"
                     "lights: [{position: [0, 0, 10]}]\n")  # fmt: skip
    for command, name in (("render", "x.png"), ("export", "x.obj")):
        (tmp_path / name).symlink_to(tmp_path / "term.glsl")
        assert main([command, str(scene), "-o", str(tmp_path / name)]) == 2
        assert "is an input" in capsys.readouterr().err
    assert (tmp_path / "term.glsl").read_text() == glsl
