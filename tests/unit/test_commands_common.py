"""eggscene.commands.common: writing an image in the format of its extension (no GL)."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from eggscene.commands.common import IMAGE_FORMATS, image_format, output_image, save_image

# Extension -> what Pillow reads back; lossless formats must give back the very pixels.
WRITTEN = {
    "png": ("PNG", True),
    "jpg": ("JPEG", False),
    "jpeg": ("JPEG", False),
    "JPG": ("JPEG", False),
    "webp": ("WEBP", True),
    "bmp": ("BMP", True),
    "tif": ("TIFF", True),
    "tiff": ("TIFF", True),
}


def _picture(width: int = 48, height: int = 30) -> np.ndarray:
    """A smooth (H, W, 3) uint8 gradient, not square, so that width and height can't swap."""
    y, x = np.mgrid[0:height, 0:width]
    return np.stack([x * 255 // width, y * 255 // height, (x + y) % 256], axis=-1).astype(np.uint8)


@pytest.mark.parametrize("extension", WRITTEN)
def test_each_extension_writes_its_format(tmp_path: Path, capsys, extension):
    image = _picture()
    path = tmp_path / f"out.{extension}"
    assert save_image(image, str(path), "test") == 0
    assert capsys.readouterr().out == f"{path}: 48x30\n"
    format_, lossless = WRITTEN[extension]
    with Image.open(path) as written:
        assert written.format == format_
        assert written.size == (48, 30) and written.mode == "RGB"
        pixels = np.asarray(written)
    if lossless:
        assert np.array_equal(pixels, image)
    else:
        assert np.abs(pixels.astype(int) - image).mean() < 3  # JPEG at quality 95


def test_every_supported_extension_is_tested():
    assert {e.lower() for e in WRITTEN} == {e.lstrip(".") for e in IMAGE_FORMATS}


@pytest.mark.parametrize("name", ["out.gif", "out.png.txt", "out", "out.", "dir.png/out"])
def test_an_unknown_extension_is_status_2_and_writes_nothing(tmp_path: Path, capsys, name):
    path = tmp_path / name
    assert save_image(_picture(), str(path), "test") == 2
    err = capsys.readouterr().err
    assert err.startswith("test: ") and ".png, .jpg, .jpeg, .webp, .bmp, .tif, .tiff" in err
    assert not path.exists()


def test_the_message_names_the_extension():
    with pytest.raises(ValueError, match=r"cannot write '\.gif' images; the extension must be"):
        image_format("x.gif")
    with pytest.raises(ValueError, match=r"'x' has no extension"):
        image_format("x")


def test_output_image_is_an_argparse_type():
    assert output_image("a/b.TIFF") == "a/b.TIFF"
    with pytest.raises(argparse.ArgumentTypeError, match=r"'\.exr'"):
        output_image("b.exr")


def test_a_file_that_cannot_be_written_is_status_1(tmp_path: Path, capsys):
    path = tmp_path / "missing" / "out.png"
    assert save_image(_picture(), str(path), "test") == 1
    assert capsys.readouterr().err.startswith(f"test: cannot write {path}: ")
