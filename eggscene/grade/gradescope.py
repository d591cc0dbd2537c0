"""Gradescope: its `results.json` from the grades (one test per mistake class), and a
ready autograder (`setup.sh`, `run_autograder`) as its specification describes them
(https://gradescope-autograders.readthedocs.io/en/latest/specs/): the submission in
/autograder/submission, the results in /autograder/results/results.json."""

from __future__ import annotations

import os
from collections.abc import Sequence
from importlib import metadata

from eggscene.grade.mistakes import MISTAKES


def results(graded: Sequence[dict]) -> dict:
    """results.json for the grades of one submission's files: `score` (0..100, the files'
    mean) and per file one test per mistake class, failed when it was found (its findings
    as the output), and an `output` naming the files that do not compile."""
    tests, outputs = [], []
    for result in graded:
        # the file's name, not its path: the student sees /autograder/submission/ as noise
        prefix = f"{os.path.basename(result['file'])}: " if len(graded) > 1 else ""
        if result["error"]:
            outputs.append(result["error"])
        found: dict[str, list[str]] = {}
        for f in result["findings"]:
            found.setdefault(f["mistake"], []).append(
                f"{f['message']} (scene {f['scene']}, light {f['light']}, pixel "
                f"{f['pixel'][0]},{f['pixel'][1]}: expected {f['expected']}, got {f['got']})")
        for mistake in MISTAKES:
            failed = bool(result["error"]) or mistake.id in found
            tests.append({
                "name": f"{prefix}{mistake.id}",
                "score": 0.0 if failed else 1.0,
                "max_score": 1.0,
                "status": "failed" if failed else "passed",
                "output": "\n".join(found.get(mistake.id, [])) or
                          ("does not compile" if result["error"] else mistake.covers),
                "visibility": "visible",
            })  # fmt: skip
    score = sum(r["score"] for r in graded) / len(graded) if graded else 0.0
    out = {"score": round(float(score), 2), "tests": tests, "visibility": "visible"}
    if not graded:
        out["output"] = "no .glsl file in the submission"
    elif outputs:
        out["output"] = "\n\n".join(outputs)
    return out


SETUP = """#!/usr/bin/env bash
# Gradescope runs this once, as root, when it builds the autograder's image (Ubuntu 22.04 or
# later; the zip's files are in /autograder/source). EGGSCENE_AUTOGRADER_ROOT replaces
# /autograder (for testing this script elsewhere).
set -euo pipefail
root="${{EGGSCENE_AUTOGRADER_ROOT:-/autograder}}"
export DEBIAN_FRONTEND=noninteractive
apt-get update
# Mesa's EGL and llvmpipe: OpenGL 3.3 with no GPU and no display
apt-get install -y --no-install-recommends python3 python3-venv python3-pip \\
    libegl1 libegl-mesa0 libgl1-mesa-dri libgles2 libgl1
# eggscene needs Python 3.11: Ubuntu 24.04's python3 is 3.12, 22.04's is 3.10 beside python3.11
python=python3
if ! python3 -c 'import sys; sys.exit(sys.version_info < (3, 11))'; then
    python=python3.11
    apt-get install -y --no-install-recommends python3.11 python3.11-venv || {{
        echo "setup.sh: eggscene needs Python 3.11 or later: choose Ubuntu 22.04 or later" \\
            "as the autograder's base image" >&2
        exit 1
    }}
fi
"$python" -m venv "$root/venv"
"$root/venv/bin/pip" install --upgrade pip
# a wheel put in the zip beside this script (before a release on PyPI) wins
shopt -s nullglob
wheels=("$root"/source/eggscene-*.whl)
if [ ${{#wheels[@]}} -gt 0 ]; then
    "$root/venv/bin/pip" install "${{wheels[-1]}}"
else
    "$root/venv/bin/pip" install "eggscene=={version}"
fi
"""

RUN = """#!/usr/bin/env bash
# Gradescope runs this for each submission: every .glsl file the student handed in is
# graded (Mesa's llvmpipe through EGL: no display needed) into results/results.json.
# EGGSCENE_AUTOGRADER_ROOT replaces /autograder (for testing this script elsewhere).
set -uo pipefail
root="${{EGGSCENE_AUTOGRADER_ROOT:-/autograder}}"
python="${{EGGSCENE_AUTOGRADER_PYTHON:-$root/venv/bin/python}}"
mkdir -p "$root/results"
shopt -s nullglob
files=("$root"/submission/*.glsl)
if [ ${{#files[@]}} -eq 0 ]; then
    printf '%s\\n' '{{"score": 0, "output": "no .glsl file in the submission", "tests": []}}' \\
        > "$root/results/results.json"
    exit 0
fi
# --inside: a .glsl that is a link to a file outside the submission is not graded
"$python" -m eggscene grade --model {model} --gradescope "$root/results/results.json" \\
    --inside "$root/submission" "${{files[@]}}"
status=$?
# 1 is a graded submission with mistakes; anything else is the grader's own failure
[ $status -le 1 ] || exit $status
exit 0
"""


def autograder_files(model: str) -> list[tuple[str, str, int]]:
    """(file name, text, mode) of the autograder's two files."""
    return [("setup.sh", SETUP.format(version=metadata.version("eggscene")), 0o755),
            ("run_autograder", RUN.format(model=model), 0o755)]  # fmt: skip
