"""The lighting formula's text, read from where it is written once: the comment block atop
the shader chunk that computes its parts, `eggscene/shading/glsl/formula.glsl`.

docs/scene-format.md and the README's block are generated with it (`python -m tools.docs`),
the CPU reference's docstring (`eggscene.cpu.formula`) and the GLSL's header show it, and
`eggscene explain` prints att's line with the numbers put in (`attenuation`). Reading a file,
not importing the shading package: this module sits below everything that shows the text.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from pathlib import Path

CHUNK = Path(__file__).resolve().parents[1] / "shading" / "glsl" / "formula.glsl"
"""The chunk whose comment holds the formula, between two ``// FORMULA`` lines."""

_MARK = "// FORMULA"
_INDENT = "//   "


def _read() -> str:
    lines = CHUNK.read_text(encoding="utf-8").splitlines()
    begin = lines.index(_MARK)
    end = lines.index(_MARK, begin + 1)
    block = lines[begin + 1 : end]
    if not all(line.startswith(_INDENT) or line == "//" for line in block):
        raise ValueError(f"{CHUNK.name}: every line of the formula starts with {_INDENT!r}")
    return "".join(line[len(_INDENT):] + "\n" for line in block)


FORMULA = _read()
"""The colour of a point p, per channel, every vector unit and in eye space (the eye at the
origin, looking down -z); the sum is clamped to [0, 1]. Lines of at most 95 characters."""

_ATT = next(line for line in FORMULA.splitlines() if line.startswith("att = "))[len("att = "):]


def attenuation(values: Mapping[str, str] | None = None, d: str = "d") -> str:
    """att's right-hand side, as the formula writes it, with each name of `values` (an
    attenuation coefficient's field name, e.g. `linear`) and the distance `d` replaced by
    their text, e.g. numbers for `eggscene explain`: ``1 / (1 + 0.05*7.2 + 0.001*7.2^2)``."""
    names = {"d": d, **(values or {})}
    pattern = re.compile(r"\b(" + "|".join(map(re.escape, names)) + r")\b")
    return pattern.sub(lambda m: names[m.group(1)], _ATT)
