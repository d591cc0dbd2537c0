"""`eggscene grade --report DIR`'s pages: with NVIDIA's flip-evaluator (the `flip` extra, in
the `test` extra too) each finding has FLIP's error map of the student's picture against the
reference's, bright where they differ and dark where they agree; without it, a note says
how to get it and the other pictures are there."""

from __future__ import annotations

import base64
import html
import io
import re
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

pytest.importorskip("eggscene.gl.headless", reason="pyglet's OpenGL (EGL) cannot be loaded here")
from eggscene.cli import main  # noqa: E402

CORPUS = Path(__file__).resolve().parents[1] / "data" / "light_term"
SPOT = CORPUS / "mistakes" / "spot.plain.glsl"


def _images(page: str) -> dict[str, np.ndarray]:
    """The page's pictures by their alt text."""
    found = re.findall(r"<img src='data:image/png;base64,([^']+)' alt='([^']*)'>", page)
    return {html.unescape(alt): np.asarray(Image.open(io.BytesIO(base64.b64decode(data))))
            for data, alt in found}  # fmt: skip


def _report(tmp_path: Path) -> str:
    folder = tmp_path / "report"
    assert main(["grade", "--report", str(folder), str(SPOT)]) == 1
    return (folder / "001-spot.plain.html").read_text()


def test_each_finding_has_flips_error_map(tmp_path):
    pytest.importorskip("flip_evaluator", reason="NVIDIA's flip-evaluator is not installed "
                        "(pip install 'eggscene[flip]'; the test extra has it)")
    page = _report(tmp_path)
    assert "needs NVIDIA" not in page
    images = _images(page)
    (caption,) = [alt for alt in images if alt.startswith("FLIP ")]
    mean = float(caption.split()[1])
    assert 0.01 < mean < 1, caption
    flip = images[caption][..., :3].astype(int)
    student, reference = images["the student's"], images["the reference's"]
    differs = np.abs(student[..., :3].astype(int) - reference[..., :3].astype(int)).max(axis=2)
    # magma: near black where FLIP is 0, towards light yellow where the pictures differ most
    assert flip[differs == 0].sum(axis=1).mean() < 40  # the black background, in both
    assert flip[differs > 64].sum(axis=1).mean() > 300
    assert "0 alike" in caption


def test_without_flip_evaluator_a_note_says_how_to_get_it(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "flip_evaluator", None)  # import fails: not installed
    page = _report(tmp_path)
    assert "(FLIP's error map needs NVIDIA's flip-evaluator: pip install 'eggscene[flip]')" \
        in html.unescape(page)
    images = _images(page)
    assert not [alt for alt in images if alt.startswith("FLIP")]
    assert {"the student's", "the reference's", "difference x4"} <= set(images)
