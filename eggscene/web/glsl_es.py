"""The desktop program's GLSL (330 core) as GLSL ES 3.00 for WebGL2. No GL here.

The page compiles the very text the assembler gives the desktop renderer for the scene's
`ProgramKey` (the same chunks, the same `#define`s), changed only where the two languages
differ:

- `#version 330 core` becomes `#version 300 es`, followed by `precision highp` for floats
  and ints: ES has no default float precision in the fragment stage, and highp is float32,
  what the desktop computes in;
- flat shading: WebGL2 has no geometry stage, where the desktop lights each triangle once
  at its centroid with its face normal (`lit_geometry.glsl`). Its vertex stage is
  `FLAT_VERTEX` instead, an entry chunk that receives the triangle's three corners with
  every vertex (the page unwelds the mesh) and lights it the same way, with the same
  included chunks, so that each corner computes the same colour and `flat` interpolation
  hands it to the whole triangle.

The `#line` directives stay: GLSL ES 3.00 has them with source string numbers, so a
compile error in the page names the chunk's own line, as on the desktop.
"""

from __future__ import annotations

import re

DESKTOP_VERSION = re.compile(r"\A#version 330 core\n")
ES_PREAMBLE = "#version 300 es\nprecision highp float;\nprecision highp int;\n"

FLAT_VERTEX = """#version 330 core
// The flat-shading program's vertex stage for WebGL2 (no geometry stage): what
// lit_geometry.glsl does once per triangle, done at each of its three corners, which all
// get the triangle's corners a, b, c as attributes and so compute the one colour.

layout(location = 0) in vec3 a_position;  // object space: this corner
layout(location = 1) in vec3 a_corner_a;  // object space: the triangle's corners in the
layout(location = 2) in vec3 a_corner_b;  //   mesh's winding order
layout(location = 3) in vec3 a_corner_c;

uniform mat4 u_model_view;  // object -> eye space
uniform mat4 u_projection;  // eye -> clip space

#include <safe_math>
#include <material_pars>
#include <lights_pars>
#include <lighting>
#include <face_normal>

flat out vec3 g_color;  // the triangle's lit colour, clamped as the framebuffer would
#if defined(TWO_SIDED)
flat out vec3 g_back_color;
#endif

void main()
{
    gl_Position = u_projection * (u_model_view * vec4(a_position, 1.0));  // clip space
    vec3 a = (u_model_view * vec4(a_corner_a, 1.0)).xyz;  // eye space
    vec3 b = (u_model_view * vec4(a_corner_b, 1.0)).xyz;
    vec3 c = (u_model_view * vec4(a_corner_c, 1.0)).xyz;
    vec3 n = face_normal(a, b, c);  // eye space
    // a mirroring model-view reverses the winding in eye space (as lit_geometry)
    if (determinant(mat3(u_model_view)) < 0.0) {
        n = -n;
    }
    g_color = shade((a + b + c) / 3.0, n, front_material());  // at the centroid, eye space
#if defined(TWO_SIDED)
    g_back_color = shade((a + b + c) / 3.0, -n, back_material());
#endif
#if defined(EXPOSURE)
    g_color *= EXPOSURE;  // 2^output.exposure, before the clamp (as lit_geometry)
#if defined(TWO_SIDED)
    g_back_color *= EXPOSURE;
#endif
#endif
#if defined(CLAMP_OUTPUT)
    g_color = clamp(g_color, 0.0, 1.0);
#if defined(TWO_SIDED)
    g_back_color = clamp(g_back_color, 0.0, 1.0);
#endif
#endif
}
"""
"""The flat program's vertex entry chunk (it replaces `lit_vertex` for flat shading only)."""


def to_es(text: str) -> str:
    """An assembled desktop stage as GLSL ES 3.00 (see the module's docstring).

    Raises
    ------
    ValueError
        for a text that does not start with `#version 330 core`, which the assembler
        always writes first: anything else is not its output.
    """
    if not DESKTOP_VERSION.match(text):
        raise ValueError("expected an assembled stage starting with '#version 330 core'")
    # The two precision lines join source string 0, the preamble; the first #line after it
    # renumbers the chunks, so their lines are unchanged.
    return DESKTOP_VERSION.sub(ES_PREAMBLE, text, count=1)
