"""Grading one student's `light_term` in this process: the probe on random inputs
(`gl.probe`), the diagnosis (`grade.diagnose`), and the diagnostic scenes (`grade.scenes`)
for where each mistake shows in a picture. `grade.runner` runs it in a process of its own
per file, with a time limit: the text is hostile input."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from eggscene.files import Unreadable, read_regular
from eggscene.grade import scenes
from eggscene.grade.diagnose import Diagnosis, diagnose
from eggscene.grade.formula import term
from eggscene.grade.inputs import TYPES, Inputs, pack, random_inputs
from eggscene.grade.mistakes import IDS
from eggscene.scene.lighting import FUNCTION_BYTES, function_problem
from eggscene.shading.program import ShaderError


@dataclass
class Finding:
    """One mistake: its id, the line for the student, and where it shows."""

    mistake: str
    message: str
    scene: str
    light: str
    pixel: list[int]
    expected: list[float]
    got: list[float]
    variant: str = ""


@dataclass
class Result:
    """One file's grade (`to_json` gives the `--json` object)."""

    file: str
    passed: bool = False
    score: int = 0
    findings: list[Finding] = field(default_factory=list)
    error: str | None = None
    seconds: float = 0.0
    pictures: dict[str, dict[str, np.ndarray]] = field(default_factory=dict, repr=False)

    def to_json(self) -> dict:
        return {"file": self.file, "passed": self.passed, "score": self.score,
                "findings": [{k: v for k, v in vars(f).items() if k != "variant"}
                             for f in self.findings],
                "error": self.error}  # fmt: skip


def read_function(path: str | Path) -> str:
    """The file's text, bounded (`files.read_regular`).

    Raises
    ------
    Unreadable
        for a missing, unreadable, oversized or non-UTF-8 file
    """
    raw = read_regular(path, FUNCTION_BYTES, "GLSL", "one function fits in a few KB")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as error:
        raise Unreadable(f"not UTF-8 text (byte {error.start})") from None


def check_text(name: str, text: str) -> str | None:
    """A located message for a file that cannot be the function, else None
    (`scene.lighting.function_problem`)."""
    return function_problem(name, text)


def grade_text(name: str, text: str, model: str = "phong", pictures: bool = False,
               inputs: Inputs | None = None) -> Result:
    """Grade `text` (the file `name`) under `model`; `pictures` keeps the scenes' images
    (student, reference) for `--report`."""
    from eggscene.gl import probe  # GL only here: check_text needs none

    result = Result(name)
    message = check_text(name, text)
    if message is not None:
        result.error = message
        return result
    try:
        program = probe.compile_probe(name, text)
    except ShaderError as error:
        result.error = str(error)
        return result
    x = inputs if inputs is not None else random_inputs()
    got = probe.evaluate(program, pack(x)).astype(np.float64)
    program.delete()
    diagnosis = diagnose(x, got, model)
    images = _scene_images(name, text, model, result)
    if result.error is not None:
        return result
    result.findings = _findings(diagnosis, x, got, model, images)
    if pictures:
        result.pictures = images
    found = {f.mistake for f in result.findings}
    result.passed = not found
    result.score = round(100 * (len(IDS) - len(found)) / len(IDS)) if found else 100
    return result


def _scene_images(name: str, text: str, model: str, result: Result
                  ) -> dict[str, dict[str, np.ndarray]]:
    """Each diagnostic scene drawn with the built-in formula and with the student's."""
    from eggscene.gl import headless

    out = {}
    for scene_name in scenes.LIGHTS:
        try:
            theirs = headless.render(scenes.scene(scene_name, model, (name, text)), scenes.SIZE)
        except ShaderError as error:
            result.error = str(error)
            return out
        reference = headless.render(scenes.scene(scene_name, model, None), scenes.SIZE)
        out[scene_name] = {"student": theirs, "reference": reference}
    return out


SHOWS = 16
"""Levels of 255 by which a mistake shows in a picture."""


def _difference(images: dict[str, np.ndarray]) -> np.ndarray:
    """(H, W) the largest channel difference, student against reference, in levels."""
    return np.abs(images["student"].astype(int) - images["reference"].astype(int)).max(axis=2)


def _pixel_of(images: dict[str, np.ndarray]) -> tuple[list[int], list[int], list[int], int]:
    """The pixel where the student's picture differs most: (x, y), expected, got, levels."""
    diff = _difference(images)
    y, x = np.unravel_index(int(np.argmax(diff)), diff.shape)
    return ([int(x), int(y)], [int(v) for v in images["reference"][y, x]],
            [int(v) for v in images["student"][y, x]], int(diff[y, x]))  # fmt: skip


def _findings(d: Diagnosis, x: Inputs, got: np.ndarray, model: str,
              images: dict[str, dict[str, np.ndarray]]) -> list[Finding]:
    """A finding per change, then `nan` and `other`: in the diagnostic scene of the input's
    light type when that picture differs (at its most different pixel), else at the input of
    the probe (its pixel in the probe's framebuffer, the raw values)."""
    from eggscene.gl.probe import WIDTH

    out = []
    reference = term(x, model)

    def located(mistake: str, message: str, index: int, variant: str = "") -> Finding:
        kind = TYPES[int(x.kind[index])]
        # the scene of the input's light type, unless another shows more of a difference
        areas = {name: int((_difference(im) >= SHOWS).sum()) for name, im in images.items()}
        best = max(areas, key=lambda name: (areas[name], name == kind))
        scene = kind if areas[kind] > 0 or areas[best] == 0 else best
        pixel, expected, theirs, levels = _pixel_of(images[scene])
        if levels >= 1:
            return Finding(mistake, message, scene, scenes.light_name(scene), pixel,
                           expected, theirs, variant)  # fmt: skip
        return Finding(mistake, message, "probe", kind, [index % WIDTH, index // WIDTH],
                       [round(float(v), 4) for v in reference[index]],
                       [round(float(v), 4) for v in got[index]], variant)  # fmt: skip

    for variant, index in d.changes:
        out.append(located(variant.mistake, variant.message.replace("{model}", model), index,
                           variant.name))
    if d.not_finite.any():
        index = int(np.argmax(d.not_finite))
        out.append(located("nan", "NaN or infinity: pow of a negative base, a division by 0 "
                           "or normalize of a zero vector; clamp the base with max(x, 0.0)",
                           index))
    if d.unexplained.any() and not d.changes:
        index = int(np.argmax(d.unexplained))
        out.append(located("other", f"{int(d.unexplained.sum())} of {len(x)} inputs differ "
                           "from the formula in a way none of the known mistakes explains",
                           index))
    return out
