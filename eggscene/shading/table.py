"""What the uniform tables share: a row from a scene value to a GLSL field, and the conditions
the declarations sit under. No GL here.

`lights.MEMBERS` (GLSL's `struct Light`) and `materials.MEMBERS` (`struct Material`) are rows
of `Member`. From each table follow the GLSL declarations (a generated chunk), the uniforms a
program must have (`ProgramKey.uniforms`), what the upload policy clips (`uploads`) and what
the renderer packs.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from itertools import groupby

LIGHT_COUNT = "NUM_LIGHTS"
"""The #define that gives the number of enabled lights, of every type. As a member's
`define` it means: at least one light (``#if NUM_LIGHTS > 0``)."""


@dataclass(frozen=True)
class Member:
    """One field of a GLSL struct, filled from a scene dataclass.

    Attributes
    ----------
    name : the GLSL field's name
    glsl_type : 'vec4', 'vec3' or 'float'
    source : the attribute path of its value on the scene object (already
        `uploads.as_uploaded`), e.g. 'attenuation.linear'; None for the members set each
        frame (the lights' position and spot axis, moved into eye space)
    define : the #define it exists under: its name (``#if defined(NAME)``), LIGHT_COUNT (at
        least one light), or None (always); so that a program without specular neither
        declares nor expects a specular colour
    comment : what it is, for the declaration
    default : the value when `source` passes through None (a point light's `spot`, in a
        program that also draws a spot): the one that changes nothing
    convert : applied to the scene's value before it is uploaded (math.cos for the cutoff)
    symbol : what the formula calls it (`Ia`, `ka`), for `eggscene explain`'s text; None: it
        is not printed there
    """

    name: str
    glsl_type: str
    source: str | None
    define: str | None
    comment: str
    default: object = None
    convert: Callable[[float], float] | None = None
    symbol: str | None = None

    def scene_value(self, obj: object) -> object:
        """The scene's value (before `convert`), or None when `source` passes through None."""
        if self.source is None:
            raise ValueError(f"{self.name} is set each frame, not read off the scene")
        value: object = obj
        for part in self.source.split("."):
            if value is None:
                return None
            value = getattr(value, part)
        return value

    def value(self, obj: object) -> object:
        """Its uploaded value for `obj`: a (3,) tuple for a vec3, a float for a float."""
        value = self.scene_value(obj)
        if value is None:
            value = self.default
        return self.convert(value) if self.convert is not None else value

    def replaced(self, obj: object, value: object) -> object:
        """`obj` with this member's scene value replaced by `value` (for the upload policy);
        `obj` itself when it has none (a light without `spot`)."""
        if self.source is None:
            raise ValueError(f"{self.name} is not a value of the scene")
        if self.scene_value(obj) is None:
            return obj
        return _replaced(obj, self.source, value)

    def exists(self, defines: Mapping[str, str]) -> bool:
        """Whether a program with these #defines (names to values, as `ProgramKey.defines`
        gives them) has this member."""
        if self.define is None:
            return True
        if self.define == LIGHT_COUNT:
            return int(defines[LIGHT_COUNT]) > 0
        return self.define in defines


def _replaced(obj: object, path: str, value: object) -> object:
    head, _, rest = path.partition(".")
    inner = _replaced(getattr(obj, head), rest, value) if rest else value
    return dataclasses.replace(obj, **{head: inner})


def uploaded(obj: object, members: Iterable[Member], clip: Callable[[object], object]) -> object:
    """`obj` with `clip` applied to every scene value of `members` (not those set each
    frame)."""
    for m in members:
        if m.source is not None and m.scene_value(obj) is not None:
            obj = m.replaced(obj, clip(m.scene_value(obj)))
    return obj


def condition(define: str) -> str:
    """The preprocessor expression of a member's `define`."""
    return f"{define} > 0" if define == LIGHT_COUNT else f"defined({define})"


def guarded(members: Iterable[Member], line: Callable[[Member], str]) -> list[str]:
    """`line(m)` for each member, each run of members with the same `define` inside its
    ``#if ... #endif``."""
    out = []
    for define, group in groupby(members, key=lambda m: m.define):
        if define is not None:
            out.append(f"#if {condition(define)}")
        out += [line(m) for m in group]
        if define is not None:
            out.append("#endif")
    return out
