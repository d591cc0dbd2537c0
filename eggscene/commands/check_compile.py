"""`eggscene check` compiling a scene's student function (`lighting.function`): the scene's lit
program, as `render` builds it, compiled in a process of its own
(`python -m eggscene.commands.check_compile`), so that `check` itself never loads pyglet or
numpy, and a file that takes minutes to compile (a macro that expands exponentially) is
stopped after `COMPILE_LIMIT` seconds. Without an offscreen OpenGL (no EGL) the file is not
compiled, and `check` says so in one line."""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Sequence
from dataclasses import dataclass

from eggscene.limits import child_limits

COMPILE_LIMIT = 60.0
"""Seconds the worker may take: start, context and compile (about 1 s for a page of GLSL)."""

MEMORY_LIMIT = 3 << 30
"""Bytes of address space the worker may map (llvmpipe's compiler included)."""

OUTPUT_LIMIT = 1 << 20
"""Bytes of the worker's answer read back (a compile error is a few KB)."""


@dataclass(frozen=True)
class Compiled:
    """What compiling said: `status` is "ok"; "error" (`message` the located error, as
    `render` reports it); "failed" (`message` why the compiler did not finish: stopped at
    the time limit, crashed or out of memory: the file cannot be drawn either); or "no-gl"
    (`message` why no offscreen OpenGL could be made here: not compiled)."""

    status: str
    message: str = ""


def compile_function(path: str, overrides: Sequence[str], text: str | None = None,
                     time_limit: float = COMPILE_LIMIT) -> Compiled:
    """Compile the lit program of the scene at `path` (with `--set` `overrides`; `text`: the
    scene's YAML when it came on standard input) in a worker process."""
    request = json.dumps({"path": path, "overrides": list(overrides), "text": text})
    command = [sys.executable, "-m", "eggscene.commands.check_compile"]
    try:
        done = subprocess.run(command, input=request.encode("utf-8"), capture_output=True,
                              timeout=time_limit, preexec_fn=child_limits(MEMORY_LIMIT),
                              check=False)  # fmt: skip
    except subprocess.TimeoutExpired:
        return Compiled("failed", f"stopped after {time_limit:g} s (the file takes too long to "
                        "compile)")
    try:
        answer = json.loads(done.stdout[:OUTPUT_LIMIT])
        return Compiled(str(answer["status"]), str(answer["message"]))
    except (ValueError, KeyError, TypeError):
        last = done.stderr.decode("utf-8", "replace").strip().splitlines()[-1:] or [""]
        return Compiled("failed", f"the compiling process failed (status {done.returncode}: "
                        f"the driver crashed on it, or it needed more than {MEMORY_LIMIT >> 30} "
                        f"GB) {last[0]}".strip())


def _compile(request: dict) -> Compiled:
    """In the worker: load the scene again, make a headless context, compile its program."""
    from eggscene.config.loader import load_scene, load_scene_bytes
    from eggscene.errors import SceneError

    try:
        if request["text"] is not None:
            scene = load_scene_bytes(request["text"].encode("utf-8"), "<stdin>",
                                     request["overrides"])  # fmt: skip
        else:
            scene = load_scene(request["path"], request["overrides"])
    except SceneError as error:  # the file changed since check loaded it
        return Compiled("error", str(error))
    from eggscene.commands.common import is_shader_exception, one_line
    from eggscene.gl import headless

    try:
        headless.ensure_context()
    except headless.HeadlessUnavailable as error:
        return Compiled("no-gl", f"no offscreen OpenGL here ({error})")
    from eggscene.gl.program import LitProgram
    from eggscene.shading.program import ProgramKey, ShaderError

    try:
        LitProgram.compile(ProgramKey.for_scene(scene)).delete()
    except ShaderError as error:
        return Compiled("error", str(error))
    except BaseException as error:  # pyglet's ShaderException is a BaseException
        if not is_shader_exception(error):
            raise
        return Compiled("error", f"the driver refused the shader: {one_line(error)}")
    return Compiled("ok")


def main() -> int:
    compiled = _compile(json.load(sys.stdin))
    json.dump({"status": compiled.status, "message": compiled.message}, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main())
