"""GL entry points without pyglet's per-call error check, for the per-frame hot path.

pyglet (with `debug_gl`, its default) gives every GL function an `errcheck` that calls
glGetError after it: a second trip through ctypes on each call. `raw(f)` is the same entry
point without it; whoever calls raw functions calls `check()` once after them, which
raises pyglet's `GLException` for an error as the per-call check would have (only later).
"""

from __future__ import annotations

import ctypes
from collections.abc import Callable

from pyglet.gl import lib


def raw(func: Callable) -> Callable:
    """`func` (a pyglet GL function) without its error check; `func` itself when it is not a
    ctypes function (a missing function's stand-in)."""
    if not isinstance(func, ctypes._CFuncPtr):  # noqa: SLF001 - ctypes' one base class
        return func
    bare = type(func)(ctypes.cast(func, ctypes.c_void_p).value)
    bare.argtypes, bare.restype = func.argtypes, func.restype
    return bare


def check(where: str = "GL") -> None:
    """Raise pyglet's `GLException` if an error is pending (when pyglet checks errors)."""
    if lib._debug_gl:  # noqa: SLF001 - pyglet's own switch (pyglet.options debug_gl)
        lib.errcheck(None, where, ())
