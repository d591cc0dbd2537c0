"""Hostile students' files graded the default way (`grade.runner`: a worker process per file,
with its time and memory limits), in one call with good files: a loop that does not end, a
file that takes too long to compile, a macro that expands exponentially, a link out of the
submission; and the preprocessor's directives that could name a file.

llvmpipe ends any loop after 65535 iterations (gallivm's loop limiter), so `while (true) {}`
returns at once; a loop with a costly body at that many iterations, on every probe input and
pixel, is what loops for ever in practice (well over two minutes here)."""

from __future__ import annotations

import os
import re
import shutil
from pathlib import Path

import pytest

pytest.importorskip("eggscene.gl.headless", reason="pyglet's OpenGL (EGL) cannot be loaded here")
from eggscene.grade.runner import grade_files  # noqa: E402

CORPUS = Path(__file__).resolve().parents[1] / "data" / "light_term"
GOOD = CORPUS / "correct" / "plain.glsl"
AMBIENT = CORPUS / "mistakes" / "ambient.plain.glsl"
HEAD = "vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)\n{\n"
LIMIT = 20.0  # seconds: a correct file takes 1 to 5 here, loaded

# its end depends on an input (the compiler cannot remove it), 64 transcendental steps a turn
SPIN = HEAD + "    float x = P.x;\n    float i = 0.0;\n    while (i >= 0.0) {\n" \
    "        i += 1.0 + abs(V.z);\n" + "".join(
        f"        x = sin(x * 1.0001 + float({k})) * cos(x + N.y);\n" for k in range(64)
    ) + "    }\n    return m.kd * x;\n}\n"

# 5 KB that the preprocessor makes 80,000 sin calls: the compiler needs minutes, or more
# than the worker's memory
SLOW = ("#define S0(x) sin(x * 1.01 + 0.5)\n"
        "#define S1(x) S0(S0(S0(S0(S0(S0(S0(S0(x))))))))\n"
        "#define S2(x) S1(S1(S1(S1(S1(S1(S1(S1(x))))))))\n" + HEAD + "    float x = P.x;\n"
        + "".join(f"    x = S2(x + {k}.0);\n" for k in range(160)) + "    return m.kd * x;\n}\n")

# each level doubles the text: 2^27 copies of (x + x) from 800 bytes
BOMB = "#define A0(x) (x + x)\n" + "".join(
    f"#define A{k}(x) A{k - 1}(A{k - 1}(x))\n" for k in range(1, 27)
) + HEAD + "    return m.kd * A26(1.0);\n}\n"


def test_hostile_files_are_stopped_with_their_reason_and_the_others_graded(tmp_path):
    submission = tmp_path / "submission"
    submission.mkdir()
    files = {}
    for name, text in (("spin", SPIN), ("slow", SLOW), ("bomb", BOMB)):
        files[name] = submission / f"{name}.glsl"
        files[name].write_text(text)
    for name, source in (("good", GOOD), ("ambient", AMBIENT)):
        files[name] = submission / f"{name}.glsl"
        shutil.copy(source, files[name])
    # a model answer elsewhere on the grader's disk, linked to from the submission
    answer = tmp_path / "source" / "answer.glsl"
    answer.parent.mkdir()
    shutil.copy(GOOD, answer)
    files["link"] = submission / "link.glsl"
    os.symlink(answer, files["link"])
    order = ["spin", "good", "slow", "bomb", "ambient", "link"]
    results = grade_files([str(files[name]) for name in order], time_limit=LIMIT,
                          inside=str(submission))  # fmt: skip
    graded = {name: g.result for name, g in zip(order, results, strict=True)}

    assert graded["good"]["passed"] and graded["good"]["error"] is None
    assert [f["mistake"] for f in graded["ambient"]["findings"]][:1] == ["ambient"]
    spin = graded["spin"]
    assert spin["error"] == (f"{files['spin']}: stopped after {LIMIT:g} s (the function loops "
                             "for ever, or takes too long to compile or draw)")
    # the compiler ends in one of the two limits, by the machine's speed
    slow = graded["slow"]["error"]
    assert slow.startswith(f"{files['slow']}: stopped after {LIMIT:g} s") or slow.startswith(
        f"{files['slow']}: the grader's process was killed by SIG"), slow
    bomb = graded["bomb"]["error"]
    assert bomb.startswith(f"{files['bomb']}: the grader's process"), bomb
    assert "or it needed more than 3 GB" in bomb
    link = graded["link"]["error"]
    assert link.startswith(f"{files['link']}: not graded: it is {answer}, outside the "
                           f"submission's folder {submission}")
    for name in ("spin", "slow", "bomb", "link"):
        assert not graded[name]["passed"] and graded[name]["score"] == 0
        assert graded[name]["findings"] == []


@pytest.mark.parametrize(("lines", "says"), [
    # the only directive that could read a file: refused before any GL, at its line
    (["#include \"/etc/passwd\""], r"^x\.glsl:3: #include is not allowed"),
    (["  #  include </etc/passwd>"], r"^x\.glsl:3: #include is not allowed"),
    # ARB_shading_language_include would bring #include back: the compiler refuses it after
    # the first declaration, which a function's file always is
    (["#extension GL_ARB_shading_language_include : require"],
     r"^x\.glsl:3: .*(unexpected EXTENSION|#extension directive is not allowed)"),
    # a #line of the student's does not move the error off their line: it is located with
    # the directives taken out
    (["#line 100 7", "    return m.kd * dot(N, L);"], r"^x\.glsl:4: .*`L' undeclared"),
])
def test_directives_cannot_reach_a_file_nor_move_the_error(tmp_path, lines, says):
    path = tmp_path / "x.glsl"
    path.write_text(HEAD + "".join(f"{line}\n" for line in lines) + "    return m.kd;\n}\n")
    (graded,) = grade_files([str(path)], time_limit=60)
    assert graded.result["error"] is not None and not graded.result["passed"]
    assert re.search(says, graded.result["error"], re.MULTILINE), graded.result["error"]
