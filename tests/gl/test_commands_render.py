"""`eggscene render`'s arguments: a time that is not a finite number, or an output whose
extension names no image format, is a usage error (exit status 2, one line from argparse),
before any scene is loaded or anything drawn; the output's format is its extension's."""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from eggscene import cli
from eggscene.commands import common
from eggscene.commands.common import finite_float
from eggscene.config.loader import load_scene
from eggscene.errors import Problem
from eggscene.gl import headless

SCENE = str(Path(__file__).parents[2] / "scenes" / "two_lights.yaml")


@pytest.mark.parametrize(
    "time",
    [["--time", "nan"], ["--time", "inf"], ["--time", "1e400"], ["--time=-inf"],
     ["--time=-1e400"], ["--time", "NaN"], ["--time", "soon"]],
    ids=" ".join,
)  # fmt: skip
def test_a_time_that_is_not_finite_is_a_usage_error(tmp_path, capsys, time):
    out = tmp_path / "x.png"
    with pytest.raises(SystemExit) as exit_:
        cli.main(["render", SCENE, "-o", str(out), *time])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    value = time[-1].split("=")[-1]
    assert f"error: argument --time: expected a finite number, not {value!r}" in err
    assert "Traceback" not in err and not out.exists()


def test_minus_inf_as_its_own_word_is_a_usage_error_too(tmp_path, capsys):
    # argparse takes "-inf" for an option (it is no negative number to it): still status 2.
    with pytest.raises(SystemExit) as exit_:
        cli.main(["render", SCENE, "-o", str(tmp_path / "x.png"), "--time", "-inf"])
    assert exit_.value.code == 2
    assert "argument --time" in capsys.readouterr().err


@pytest.mark.parametrize(("text", "value"), [("0.5", 0.5), ("-2", -2.0), ("1e3", 1000.0)])
def test_finite_float_takes_finite_numbers(text, value):
    assert finite_float(text) == value


@pytest.mark.parametrize("text", ["nan", "-nan", "inf", "-Infinity", "1e400", "", "1,5"])
def test_finite_float_refuses_the_rest(text):
    with pytest.raises(argparse.ArgumentTypeError, match="expected a finite number, not "):
        finite_float(text)


# The output's format comes from its extension: what Pillow reads back from each.
FORMATS = {"png": "PNG", "jpg": "JPEG", "jpeg": "JPEG", "webp": "WEBP", "bmp": "BMP",
           "tif": "TIFF", "tiff": "TIFF", "JPG": "JPEG"}  # fmt: skip


@pytest.fixture(scope="module")
def png_pixels(tmp_path_factory) -> np.ndarray:
    out = tmp_path_factory.mktemp("png") / "x.png"
    assert cli.main(["render", SCENE, "-o", str(out), "--size", "64x40"]) == 0
    with Image.open(out) as image:
        return np.asarray(image.convert("RGB"))


@pytest.mark.parametrize("extension", FORMATS)
def test_render_writes_the_format_of_the_extension(tmp_path, capsys, png_pixels, extension):
    out = tmp_path / f"x.{extension}"
    assert cli.main(["render", SCENE, "-o", str(out), "--size", "64x40"]) == 0
    assert capsys.readouterr().out.strip() == f"{out}: 64x40"
    with Image.open(out) as image:
        assert image.format == FORMATS[extension]
        assert image.size == (64, 40) and image.mode == "RGB"
        pixels = np.asarray(image)
    # The same picture: exactly, but for JPEG's loss.
    error = np.abs(pixels.astype(int) - png_pixels)
    assert error.max() == 0 if FORMATS[extension] != "JPEG" else error.mean() < 4


@pytest.mark.parametrize("name", ["x.gif", "x.svg", "x", "x.png.bak"])
def test_an_unknown_extension_is_refused_before_loading_or_drawing(
    tmp_path, capsys, monkeypatch, name
):
    def no_render(*args, **kwargs):
        raise AssertionError("rendered despite an output it cannot write")

    monkeypatch.setattr(headless, "render", no_render)
    out = tmp_path / name
    missing_scene = str(tmp_path / "not-there.yaml")  # not even read: exit 2, not 1
    for scene in (SCENE, missing_scene):
        with pytest.raises(SystemExit) as exit_:
            cli.main(["render", scene, "-o", str(out)])
        assert exit_.value.code == 2
        err = capsys.readouterr().err
        assert "error: argument -o/--output: " in err
        assert ".png, .jpg, .jpeg, .webp, .bmp, .tif, .tiff" in err
        assert (f"'{Path(name).suffix}'" if Path(name).suffix else "has no extension") in err
        assert not out.exists()


def test_render_prints_the_scenes_warnings_and_still_draws(tmp_path, capsys, monkeypatch):
    warning = Problem(SCENE, 7, 3, "camera.fov_y", "0.7854 looks like radians",
                      "angles are degrees")  # fmt: skip

    def loader(path, overrides=()):
        return dataclasses.replace(load_scene(path, overrides=overrides), warnings=(warning,))

    monkeypatch.setattr(common, "load_scene", loader)
    out = tmp_path / "x.png"
    assert cli.main(["render", SCENE, "-o", str(out), "--size", "32x32"]) == 0
    captured = capsys.readouterr()
    assert captured.err == (
        f"{SCENE}:7:3: camera.fov_y: warning: 0.7854 looks like radians (angles are degrees)\n"
    )
    assert captured.out == f"{out}: 32x32\n" and out.exists()


_HERE = Path(__file__).resolve().parents[2] / "scenes"


def test_several_scenes_into_one_file_is_a_usage_error_not_a_folder(tmp_path, capsys):
    out = tmp_path / "x.png"
    with pytest.raises(SystemExit) as exited:
        cli.main(["render", str(_HERE / "teapot.yaml"), str(_HERE / "torus.yaml"), "-o", str(out)])
    assert exited.value.code == 2 and not out.exists()
    assert "2 scenes are written into a folder, not one file" in capsys.readouterr().err


def test_an_output_in_a_missing_folder_makes_the_folder(gl_context, tmp_path, capsys):
    out = tmp_path / "new" / "dir" / "x.png"
    assert cli.main(["render", str(_HERE / "teapot.yaml"), "--size", "32x32", "-o", str(out)]) == 0
    assert out.is_file()
    blocked = tmp_path / "file"
    blocked.write_text("")
    assert cli.main(["render", str(_HERE / "teapot.yaml"), "-o", str(blocked / "x.png")]) == 1
    (line,) = capsys.readouterr().err.splitlines()
    assert line.startswith(f"eggscene render: cannot make the folder {blocked}")


def test_render_dash_reads_the_scene_from_standard_input(gl_context, tmp_path, monkeypatch):
    import io
    import sys

    text = (_HERE / "teapot.yaml").read_bytes()
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(text)))
    out = tmp_path / "stdin.png"
    assert cli.main(["render", "-", "--size", "32x32", "-o", str(out)]) == 0
    file_out = tmp_path / "file.png"
    assert cli.main(["render", str(_HERE / "teapot.yaml"), "--size", "32x32", "-o",
                     str(file_out)]) == 0  # fmt: skip
    assert np.array_equal(np.asarray(Image.open(out)), np.asarray(Image.open(file_out)))


def test_samples_over_the_drivers_limit_say_so_in_one_line(gl_context, tmp_path, capsys):
    limit = headless.max_samples()
    if limit >= 8:
        pytest.skip(f"this driver allows {limit} samples: 8 is not over its limit")
    out = tmp_path / "s.png"
    assert cli.main(["render", str(_HERE / "teapot.yaml"), "--samples", "8", "-o", str(out)]) == 1
    (line,) = capsys.readouterr().err.splitlines()
    assert line.startswith("eggscene render: 8 samples a pixel asked for")
    assert line.endswith(f"allows at most {limit} (GL_MAX_SAMPLES): use --samples {limit}")
