"""A scene's student function (`lighting.function`) compiled before it is trusted: the scene's
lit program, as `render` builds it, compiled in a process of its own
(`python -m eggscene.gl.compile_check`), so that a file that takes minutes to compile, or all
the memory (a macro that expands exponentially), is stopped at `COMPILE_LIMIT` seconds or
`MEMORY_LIMIT` bytes and the caller goes on. `eggscene check` uses it (and so never loads
pyglet or numpy itself), and so does the window's reload thread, before the UI thread compiles
a changed function. Without an offscreen OpenGL (no EGL) nothing is compiled, and the caller
is told so.

This module imports no GL at module level (the worker does, when it runs)."""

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

WINDOW_COMPILE_LIMIT = 15.0
"""Seconds the window's reload thread lets a changed function compile: the UI thread then
compiles it again, and the frames would stop that long (`check` allows COMPILE_LIMIT)."""

CPU_MARGIN = 5.0
"""Seconds of CPU past the time limit after which the worker is ended by its own limit."""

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
    command = [sys.executable, "-m", "eggscene.gl.compile_check"]
    try:
        limits = child_limits(MEMORY_LIMIT, cpu_seconds=time_limit + CPU_MARGIN)
        done = subprocess.run(command, input=request.encode("utf-8"), capture_output=True,
                              timeout=time_limit, preexec_fn=limits, check=False)  # fmt: skip
    except subprocess.TimeoutExpired:
        return Compiled("failed", f"stopped after {time_limit:g} s (the file takes too long to "
                        "compile)")
    try:  # the answer is the last line: a library may have printed before it
        lines = done.stdout[-OUTPUT_LIMIT:].decode("utf-8", "replace").strip().splitlines()
        answer = json.loads(lines[-1] if lines else "")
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
    from eggscene.gl import headless

    try:
        headless.ensure_context()
    except headless.HeadlessUnavailable as error:
        return Compiled("no-gl", f"no offscreen OpenGL here ({error})")
    from pyglet.graphics.shader import ShaderException

    from eggscene.gl.program import LitProgram
    from eggscene.shading.program import ProgramKey, ShaderError

    try:
        LitProgram.compile(ProgramKey.for_scene(scene)).delete()
    except ShaderError as error:
        return Compiled("error", str(error))
    except ShaderException as error:  # a BaseException: LitProgram turns the known ones
        return Compiled("error", f"the driver refused the shader: {error}")
    return Compiled("ok")


def main() -> int:
    try:
        compiled = _compile(json.load(sys.stdin))
    except Exception as error:  # anything else (an OSError, the GL's own): said, not a crash
        compiled = Compiled("failed", f"{type(error).__name__}: {error}".splitlines()[0])
    print("\n" + json.dumps({"status": compiled.status, "message": compiled.message}),
          flush=True)  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
