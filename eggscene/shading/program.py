"""The lit shader program a scene gets: its key and its defines. No GL here.

`ProgramKey` is both what produces the defines and the program cache's key: two scenes
with equal keys get the same program, so what is left out of a program (a second light,
attenuation, specular, emission) is exactly what the key says. `eggscene.shading.assemble`
turns a key into GLSL; `eggscene.shading.diagnostics` reads what the driver says of it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from eggscene.scene import MAX_LIGHTS, Scene
from eggscene.scene.options import ENCODINGS, MODELS, SHADINGS, VIEWERS
from eggscene.scene.output import SRGB_LINEAR_LIMIT, SRGB_SLOPE
from eggscene.shading import constants, lights, materials
from eggscene.shading.table import LIGHT_COUNT

USER_FUNCTION = "USER_FUNCTION"
"""The #define of a program that calls the student's `light_term` (`ProgramKey.function`)."""

FUNCTION_CHUNK = "light_function"
"""The chunk name the student's text is included under (`lighting_function.glsl` includes
it); compile errors name the student's file instead (`ShaderSource.labels`)."""


class ShaderError(Exception):
    """A shader chunk is missing, an include is malformed, or the driver rejected the GLSL."""


@dataclass(frozen=True)
class ProgramKey:
    """Everything that changes the lit program's text; equal keys share one program.

    Fields that cannot matter are normalised away in `__post_init__` (the specular model and
    the viewer without specular, attenuated ambient without attenuation), so that scenes that
    would compile to the same text get equal keys.

    Attributes
    ----------
    num_lights : int, 0..8, the scene's enabled lights (of every type: point, directional and
        spot), #defined as NUM_LIGHTS
    shading : 'phong' (per fragment), 'gouraud' (per vertex) or 'flat' (once per triangle)
    specular : 'phong' ((R.V)^n), 'blinn' ((N.H)^n) or None: no specular code at all
    viewer : 'local' or 'infinite' with specular, else None
    attenuation : bool, whether any light has attenuation other than (1, 0, 0)
    attenuate_ambient : bool, whether the light's ambient term is attenuated too
    emission : bool, whether any drawn material emits
    directional : bool, whether any light is directional (GL_POSITION w = 0)
    spot : bool, whether any light is a spot (its cone and exponent)
    two_sided : bool, back faces lit with -N and the back material (GL_LIGHT_MODEL_TWO_SIDE)
    clamp_output : bool, clamp the colour to [0, 1] (False only for NaN diagnostics, where
        a clamp would hide a NaN on drivers whose min/max drop NaN, as llvmpipe's do)
    wide_range : bool, the scene's values may overflow float32 in the formula's products or
        distances (`wide_range`): the program then caps every colour product and measures
        distances by their largest component (`lighting.glsl`, `safe_math.glsl`), which
        costs some 10 % of an 8-light frame, and without it needs neither
    function : (file name, GLSL text) of the student's `light_term` (`lighting.function`),
        or None: the built-in per-light term. A key with a function has every member of
        `Light` and `Material` (specular, attenuation, emission, directional and spot all
        on: zeros and defaults where the scene has none), so one file compiles for every
        scene, and its program includes `lighting_function` in place of `lighting`
    encoding : 'linear' or 'srgb' (`output.encoding`): the clamped colour IEC-encoded in the
        fragment stage, after interpolation, where an sRGB framebuffer would encode it;
        'linear' without `clamp_output`, since the float target holds linear values
    exposure : float, stops (`output.exposure`): the colour times 2^exposure before the clamp,
        in the stage that clamps it
    instanced : bool, the model-view and normal matrices are per-instance attributes (one
        draw for many nodes of one mesh and material) instead of uniforms
    """

    num_lights: int = 1
    shading: str = "phong"
    specular: str | None = "phong"
    viewer: str | None = "local"
    attenuation: bool = False
    attenuate_ambient: bool = False
    emission: bool = False
    directional: bool = False
    spot: bool = False
    two_sided: bool = False
    clamp_output: bool = True
    wide_range: bool = False
    # compared and hashed (the text is the program), but not printed: the text is long
    function: tuple[str, str] | None = field(default=None, repr=False)
    encoding: str = "linear"
    exposure: float = 0.0
    instanced: bool = False

    def __post_init__(self) -> None:
        if not 0 <= self.num_lights <= MAX_LIGHTS:
            raise ValueError(f"{self.num_lights} lights; between 0 and {MAX_LIGHTS} allowed")
        _check_choice("shading", self.shading, SHADINGS)
        if self.function is not None and self.num_lights == 0:
            object.__setattr__(self, "function", None)  # no light: light_term is never called
        if self.function is not None:
            # the student's function may read any member, so all of them exist
            if self.specular is None:
                object.__setattr__(self, "specular", "phong")
            _check_choice("specular", self.specular, MODELS)
            _check_choice("viewer", self.viewer, VIEWERS)
            for name in ("attenuation", "emission", "directional", "spot"):
                object.__setattr__(self, name, True)
            object.__setattr__(self, "attenuate_ambient", False)  # the function's to decide
            return
        if self.specular is None or self.num_lights == 0:
            object.__setattr__(self, "specular", None)
            object.__setattr__(self, "viewer", None)
        else:
            _check_choice("specular", self.specular, MODELS)
            _check_choice("viewer", self.viewer, VIEWERS)
        if self.num_lights == 0:
            for name in ("attenuation", "directional", "spot", "two_sided", "wide_range"):
                object.__setattr__(self, name, False)  # without lights both sides look alike
        if not self.attenuation:
            object.__setattr__(self, "attenuate_ambient", False)
        _check_choice("encoding", self.encoding, ENCODINGS)
        if not self.clamp_output:
            object.__setattr__(self, "encoding", "linear")

    @classmethod
    def for_scene(
        cls, scene: Scene, clamp_output: bool = True, wide: bool | None = None
    ) -> ProgramKey:
        """The key of the program that draws `scene`: only what its drawn objects need.
        `wide` forces `wide_range` on or off (tests, benchmarks); None: `wide_range(scene)`."""
        lights = scene.enabled_lights
        lighting = scene.lighting
        materials = [item.node.material for item in scene.draw_items()]
        if lighting.two_sided:
            materials += [item.node.back_material or item.node.material
                          for item in scene.draw_items()]
        specular = any(m.has_specular for m in materials) and any(
            any(c > 0 for c in light.specular) for light in lights
        )
        return cls(
            num_lights=len(lights),
            shading=lighting.shading,
            specular=lighting.model if specular or lighting.function else None,
            viewer=lighting.viewer,
            attenuation=any(not light.attenuation.is_none for light in lights),
            attenuate_ambient=lighting.attenuate_ambient,
            emission=any(m.has_emission for m in materials),
            directional=any(light.type == "directional" for light in lights),
            spot=any(light.type == "spot" for light in lights),
            two_sided=lighting.two_sided,
            clamp_output=clamp_output,
            wide_range=wide_range(scene) if wide is None else wide,
            function=(Path(lighting.function).name, lighting.function_source)
            if lighting.function else None,
            encoding=scene.output.encoding,
            exposure=scene.output.exposure,
        )

    @property
    def stages(self) -> tuple[str, ...]:
        """The program's stages in pipeline order: a geometry stage only for flat shading,
        which lights each triangle once there."""
        if self.shading == "flat":
            return ("vertex", "geometry", "fragment")
        return ("vertex", "fragment")

    def uniforms(self) -> tuple[str, ...]:
        """The uniforms the program must have, as glGetUniformLocation names them: exactly
        those its GLSL declares and uses under `defines()` (no u_ks without specular, no
        u_normal_matrix for flat shading, which lights with face normals); the material's and
        the lights' come from their tables (`materials`, `lights`). A linked program that
        lacks one is a `ShaderError` (`eggscene.gl.program`)."""
        # an instanced program's matrices are attributes, but flat's geometry stage reads
        # u_model_view's determinant
        per_draw = not self.instanced or self.shading == "flat"
        names = [*(["u_model_view"] if per_draw else []), "u_projection"]
        if self.function is not None:
            return tuple(names)  # the student's code may leave any other out
        names.append("u_global_ambient")
        if self.num_lights > 0 and self.shading != "flat" and not self.instanced:
            # Without lights the normals light nothing, and the linker drops them; flat
            # shading lights with face normals.
            names.append("u_normal_matrix")
        defines = dict(self.defines())
        return (*names, *materials.uniform_names(defines),
                *lights.uniform_names(self.num_lights, defines))  # fmt: skip

    def optional_uniforms(self) -> tuple[str, ...]:
        """The uniforms the program may have and is given if it has them: with the student's
        function, every material's and light's member (and the normal matrix, the global
        ambient), since a function that ignores one lets the driver drop it."""
        if self.function is None:
            return ()
        defines = dict(self.defines())
        return ("u_global_ambient", "u_normal_matrix", *materials.uniform_names(defines),
                *lights.uniform_names(self.num_lights, defines))  # fmt: skip

    def defines(self) -> tuple[tuple[str, str], ...]:
        """(name, value) pairs, in order, each becoming `#define NAME VALUE`: the key's,
        then the constants shared with Python (`eggscene.shading.constants`)."""
        out = [(LIGHT_COUNT, str(self.num_lights)), (f"SHADING_{self.shading}", "")]
        if self.specular is not None:
            out += [("USE_SPECULAR", ""), (f"SPECULAR_{self.specular}", "")]
            out.append((f"VIEWER_{self.viewer}", ""))
        if self.attenuation:
            out.append(("USE_ATTENUATION", ""))
        if self.attenuate_ambient:
            out.append(("ATTENUATE_AMBIENT", ""))
        if self.emission:
            out.append(("USE_EMISSION", ""))
        if self.directional:
            out.append(("USE_DIRECTIONAL", ""))
        if self.spot:
            out.append(("USE_SPOT", ""))
        if self.two_sided:
            out.append((materials.TWO_SIDED, ""))
        if self.clamp_output:
            out.append(("CLAMP_OUTPUT", ""))
        if self.wide_range:
            out.append(("WIDE_RANGE", ""))
        if self.function is not None:
            out.append((USER_FUNCTION, ""))
        if self.exposure != 0:
            out.append(("EXPOSURE", constants.glsl_float(2.0**self.exposure)))
        if self.encoding == "srgb":
            out += [("OUTPUT_SRGB", ""), ("SRGB_LINEAR_LIMIT", constants.glsl_float(
                SRGB_LINEAR_LIMIT)), ("SRGB_SLOPE", constants.glsl_float(SRGB_SLOPE))]
        if self.instanced:
            out.append(("INSTANCED", ""))
        return tuple((name.upper(), value) for name, value in out) + constants.defines()


RANGE_LIMIT = 1e12
"""The largest colour, position and far-plane distance that a program without WIDE_RANGE
takes: its products (colour x colour x att <= 1e12 * 1e12 * 1e6) stay far inside float32,
and so do its squared distances (a point in the view is at most far * max(1, tan(fov / 2))
* 2 * 512 from the eye, 512 being the widest aspect of the format's sizes)."""

NEAR_LIMIT = 1e-11
"""The smallest near plane a program without WIDE_RANGE takes. A scene drawn that close to
the eye is taken as one whose points may come within 1.1e-19 of a light, where a squared
distance falls below float32's normals and the plain program takes it as 0 (the light at
the point); the wide program keeps its direction."""

LIGHT_DISTANCE_LIMIT = 1e18
"""The largest light-to-point distance a frame without WIDE_RANGE may have (the renderer
checks each frame its lights against its objects' boxes, which hold every point lit:
fragments, gouraud's vertices, flat's centroids): its square, 1e36, is inside float32."""


def wide_range(scene: Scene) -> bool:
    """Whether `scene` may take the formula past float32 (`ProgramKey.wide_range`): a colour
    above RANGE_LIMIT, a light, orbit, eye, target or far plane beyond it (the far plane
    times tan(fov / 2) when the field of view is wider than 90 degrees), or a near plane
    below NEAR_LIMIT. The renderer also checks each frame's distances."""
    colours = [scene.lighting.global_ambient]
    for item in scene.draw_items():
        for m in (item.node.material, item.node.back_material):
            if m is not None:
                colours += materials.colours(m)
    for light in scene.enabled_lights:
        colours += [light.ambient, light.diffuse, light.specular]
    if any(abs(c) > RANGE_LIMIT for colour in colours for c in colour):
        return True
    camera = scene.camera
    reaches = [camera.far * max(1.0, math.tan(camera.fov_y / 2)), _norm(camera.eye),
               _norm(camera.target)]  # fmt: skip
    for light in scene.enabled_lights:
        if light.orbit is not None:
            reaches.append(_norm(light.orbit.center) + light.orbit.radius)
        elif light.position is not None:
            reaches.append(_norm(light.position))
    return camera.near < NEAR_LIMIT or max(reaches) > RANGE_LIMIT


def _norm(v: tuple[float, ...]) -> float:
    return math.sqrt(sum(x * x for x in v))


def _check_choice(name: str, value: object, choices: tuple[str, ...]) -> None:
    if value not in choices:
        raise ValueError(f"{name} {value!r}: expected one of {', '.join(choices)}")
