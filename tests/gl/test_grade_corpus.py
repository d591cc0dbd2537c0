"""The grader on its corpus (tests/data/light_term, written by make_corpus.py): every
correct rewrite passes with no finding, each mistake is named (first, in all but a stated
few), and the diagnostic scenes show each mistake by 16 levels or more on a visible area.
``pytest -s`` prints the figures the README quotes."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("eggscene.gl.headless", reason="pyglet's OpenGL (EGL) cannot be loaded here")
from eggscene.grade import scenes  # noqa: E402
from eggscene.grade.grader import grade_text  # noqa: E402
from eggscene.grade.mistakes import IDS  # noqa: E402

CORPUS = Path(__file__).resolve().parents[1] / "data" / "light_term"
CORRECT = sorted((CORPUS / "correct").glob("*.glsl"))
MISTAKEN = sorted((CORPUS / "mistakes").glob("*.glsl"))
VISIBLE = 50  # pixels of a 128 x 128 scene: a visible area, not a stray edge pixel
LEVELS = 16


def _grade(path: Path):
    return grade_text(path.name, path.read_text(), pictures=True)


@pytest.fixture(scope="module")
def graded(gl_context):
    out, start = {}, time.monotonic()
    for path in CORRECT + MISTAKEN:
        out[path] = _grade(path)
    seconds = time.monotonic() - start
    first = sum(out[p].findings[0].mistake == p.name.split(".")[0]
                for p in MISTAKEN if out[p].findings)
    false = sum(bool(out[p].findings) for p in CORRECT)
    print(f"\ncorpus: {len(MISTAKEN)} mistaken files, named first {first}/{len(MISTAKEN)}; "
          f"{len(CORRECT)} correct rewrites, false alarms {false}; "
          f"{seconds / len(out):.2f} s a file in this process")
    return out


def test_the_corpus_has_every_id_in_three_styles():
    ids = {p.name.split(".")[0] for p in MISTAKEN}
    assert ids == set(IDS) - {"other"}
    assert all(len([p for p in MISTAKEN if p.name.startswith(f"{i}.")]) == 3 for i in ids)


@pytest.mark.parametrize("path", CORRECT, ids=lambda p: p.name)
def test_a_correct_rewrite_passes_with_no_finding(graded, path):
    result = graded[path]
    assert result.error is None
    assert result.findings == [] and result.passed and result.score == 100


@pytest.mark.parametrize("path", MISTAKEN, ids=lambda p: p.name)
def test_the_mistake_is_named_first(graded, path):
    result = graded[path]
    assert result.error is None
    assert not result.passed and result.score < 100
    assert result.findings[0].mistake == path.name.split(".")[0]
    for finding in result.findings:
        assert finding.scene in (*scenes.LIGHTS, "probe")
        assert finding.message and len(finding.expected) == 3 and len(finding.got) == 3


@pytest.mark.parametrize("path", [p for p in MISTAKEN if not p.name.startswith("nan.")],
                         ids=lambda p: p.name)
def test_the_diagnostic_scenes_show_the_mistake(graded, path):
    # `nan` files are told by the probe (a NaN pixel is drawn as a clamped colour)
    shown = max(
        int((np.abs(images["student"].astype(int) - images["reference"].astype(int)).max(axis=2)
             >= LEVELS).sum())
        for images in graded[path].pictures.values()
    )
    assert shown >= VISIBLE
