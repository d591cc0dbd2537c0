"""The scene's OpenGL 1.x calls, described once for both writers (`c`, `pyopengl`).

`describe(scene)` reads the validated scene through its public objects and returns a
`Program`: the statements of the program's init (light model, lights, shading), of each
frame (camera, light positions, the scene graph with its materials), the shapes, the mouse
bindings, and the `Note`s: what OpenGL 1.x cannot do, said once per key, with the `--set`
that makes `eggscene render` draw what the program draws. A key the export cannot carry
is `Refused`, naming it and why: the program never silently differs.

Statements hold numbers, GL names (`Enum`), 4-vectors (`Vec`) and `Code`: expressions in
the small arithmetic that C and Python write alike (numbers with a point, names, + - * /,
parentheses, cos and sin, `v[k]`), in the program's variables: `t` (the animation time,
seconds), `DEG` (radians per degree), `aspect`, and the `State` the mouse moves.
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass

import numpy as np

from eggscene.export import shapes as shape_adapter
from eggscene.scene import Light, Material, Node, Scene

GL_MAX_SHININESS = 128.0  # glMaterialf(GL_SHININESS) refuses more (GL_INVALID_VALUE)


class Refused(ValueError):
    """A scene key the export cannot carry into OpenGL 1.x: `key`, and `why`."""

    def __init__(self, key: str, why: str) -> None:
        super().__init__(f"{key}: {why}")
        self.key, self.why = key, why


@dataclass(frozen=True)
class Note:
    """What OpenGL 1.x cannot do for `key`, what the program draws instead (`message`), and
    the `--set KEY=VALUE` with which `eggscene render` draws the same."""

    key: str
    message: str
    setting: str


@dataclass(frozen=True)
class Enum:
    name: str  # GL_LIGHT0


@dataclass(frozen=True)
class Code:
    text: str  # an expression C and Python write alike


@dataclass(frozen=True)
class Vec:
    values: tuple[float | Code, ...]


Arg = float | int | Enum | Code | Vec


@dataclass(frozen=True)
class Call:
    """`function(*args)`; `key` is the scene key it comes from, `why` says more."""

    function: str
    args: tuple[Arg, ...] = ()
    key: str | None = None
    why: str | None = None


@dataclass(frozen=True)
class Comment:
    text: str


@dataclass(frozen=True)
class Local:
    """A 4-vector computed this frame: `name = (values)`."""

    name: str
    values: tuple[float | Code, ...]
    key: str | None = None


@dataclass(frozen=True)
class Draw:
    """Draw shape `shape` (an index into `Program.shapes`)."""

    shape: int


Statement = Call | Comment | Local | Draw


@dataclass(frozen=True)
class State:
    """A variable the mouse moves: `name`, its start `value` (degrees), from `key`."""

    name: str
    value: float
    key: str


@dataclass(frozen=True)
class Drag:
    """While `button` is held, horizontal motion changes `azimuth` and vertical motion
    `elevation` (state names) by `degrees_per_pixel`."""

    button: str
    azimuth: str
    elevation: str
    degrees_per_pixel: float
    key: str


@dataclass(frozen=True)
class ShapeDef:
    """A shape the program builds once: `name` (an identifier), the `key` of the first
    object drawing it, its keys in words, and how (`shapes.ShapeCode`)."""

    name: str
    key: str
    description: str
    code: shape_adapter.ShapeCode
    shape: object = dataclasses.field(default=None, compare=False)  # the scene's Shape


@dataclass(frozen=True)
class Program:
    title: str
    source: str
    size: tuple[int, int]
    start_time: float
    animated: bool
    notes: tuple[Note, ...]
    states: tuple[State, ...]
    drags: tuple[Drag, ...]
    setup: tuple[Statement, ...]
    projection: tuple[Statement, ...]
    camera: tuple[Statement, ...]
    lights: tuple[Statement, ...]
    objects: tuple[Statement, ...]
    shapes: tuple[ShapeDef, ...]

    @property
    def settings(self) -> list[str]:
        """The `--set`s with which `eggscene render` draws what this program draws."""
        return [note.setting for note in self.notes]


def nearest_settings(scene: Scene) -> list[str]:
    """`--set KEY=VALUE`s that make `eggscene render` draw what the exported program draws."""
    return [note.setting for note in notes(scene)]


# --- what OpenGL 1.x cannot do ----------------------------------------------------------------


def notes(scene: Scene) -> tuple[Note, ...]:
    """What the program draws differently from eggscene, once per key (see `Note`)."""
    lighting, out = scene.lighting, []
    if lighting.model != "blinn":
        out.append(Note("lighting.model", f"{lighting.model}: OpenGL 1.x has only Blinn's "
                        "specular term (N.H)^n, not Phong's (R.V)^n; the program draws blinn",
                        "lighting.model=blinn"))  # fmt: skip
    if lighting.shading == "phong":
        out.append(Note("lighting.shading", "phong: OpenGL 1.x cannot light each pixel; it "
                        "lights each vertex and interpolates the colours (glShadeModel("
                        "GL_SMOOTH)); the program draws gouraud", "lighting.shading=gouraud"))
    elif lighting.shading == "flat":
        out.append(Note("lighting.shading", "flat: eggscene lights each triangle once, at its "
                        "centroid with its face normal; GL_FLAT takes the colour lit at one of "
                        "its vertices with that vertex's normal; the program draws gouraud",
                        "lighting.shading=gouraud"))  # fmt: skip
    if not lighting.attenuate_ambient:
        touched = [light.name for light in scene.enabled_lights if _ambient_is_scaled(light)]
        if touched:
            out.append(Note("lighting.attenuate_ambient", "false: OpenGL 1.x multiplies each "
                            "light's ambient term by its attenuation and spot factor; the "
                            "program does so for " + ", ".join(touched),
                            "lighting.attenuate_ambient=true"))  # fmt: skip
    if scene.window.samples:
        out.append(Note("window.samples", f"{scene.window.samples}: the program's window is "
                        "not multisampled (edges only: no interior pixel changes)",
                        "window.samples=0"))  # fmt: skip
    return tuple(out)


def _ambient_is_scaled(light: Light) -> bool:
    """Whether OpenGL's attenuated (and spot-limited) ambient differs from eggscene's plain
    one for `light`."""
    if not any(c > 0 for c in light.ambient):
        return False
    cone = light.type == "spot" and light.spot is not None and (
        light.spot.cutoff < math.pi or light.spot.exponent > 0)  # fmt: skip
    return not light.attenuation.is_none or cone


# Fields each section may have that the export carries. Any other field with a value that is
# not its default is a key this export does not know yet (a newer scene format): refused, so
# that a program never silently draws something else.
_KNOWN = {
    "Scene": {"title", "window", "camera", "lighting", "materials", "objects", "lights",
              "source", "warnings"},
    "Window": {"size", "background", "samples"},
    "Camera": {"eye", "target", "up", "fov_y", "near", "far", "control"},
    "Lighting": {"model", "shading", "viewer", "global_ambient", "attenuate_ambient", "preset",
                 "shininess_limit", "two_sided"},
    "Light": {"name", "diffuse", "specular", "ambient", "attenuation", "enabled", "position",
              "orbit", "control", "type", "direction", "spot"},
    "Material": {"ambient", "diffuse", "specular", "shininess", "emission", "name"},
    "Node": {"name", "shape", "material", "back_material", "position", "rotation", "scale",
             "spin", "children"},
    "Control": {"button", "degrees_per_pixel"},
    "Orbit": {"radius", "azimuth", "elevation", "center", "speed"},
    "OrbitSpeed": {"azimuth", "elevation"},
    "Attenuation": {"constant", "linear", "quadratic"},
    "Spot": {"direction", "target", "cutoff", "exponent"},
}  # fmt: skip


def _check_known(obj: object, key: str) -> None:
    known = _KNOWN.get(type(obj).__name__)
    if known is None or not dataclasses.is_dataclass(obj):
        return
    for f in dataclasses.fields(obj):
        if f.name in known:
            continue
        value = getattr(obj, f.name)
        default = f.default if f.default is not dataclasses.MISSING else (
            f.default_factory() if f.default_factory is not dataclasses.MISSING else None)  # type: ignore[misc]
        if value != default:
            raise Refused(f"{key}.{f.name}", "this export does not know the key yet, so it "
                          "cannot draw it; remove it to export the rest")  # fmt: skip


def _check(scene: Scene) -> None:
    """Refuse what OpenGL 1.x cannot draw at all (see `Refused`)."""
    for obj, key in ((scene, "scene"), (scene.window, "window"), (scene.camera, "camera"),
                     (scene.lighting, "lighting")):  # fmt: skip
        _check_known(obj, key)
    for light in scene.lights:
        # the nested sections too: a new key there (attenuation.range) would be dropped
        for section, obj in (("", light), (".attenuation", light.attenuation),
                             (".orbit", light.orbit), (".spot", light.spot),
                             (".orbit.speed", light.orbit.speed if light.orbit else None)):
            if obj is not None:
                _check_known(obj, f"lights.{light.name}{section}")
    for item in scene.draw_items():
        node = item.node
        _check_known(node, f"objects.{node.name}")
        sides = [(node.material, "material")]
        if scene.lighting.two_sided and node.back_material is not None:
            sides.append((node.back_material, "back_material"))
        for material, which in sides:
            _check_known(material, material_key(node, material, which))
            n = scene.lighting.shininess(material)
            if not 0 <= n <= GL_MAX_SHININESS:
                raise Refused(material_key(node, material, which) + ".shininess",
                              f"{n:g} is more than OpenGL 1.x's largest GL_SHININESS, 128 "
                              "(glMaterialf refuses it); give 128 or less, or lighting: "
                              "{preset: fixed-function}, which limits it to 128")  # fmt: skip


def _degrees(radians: float) -> float:
    """Degrees as the scene file gave them: rounded to 12 digits, so that 30 degrees, kept
    as radians, comes back as 30.0 and not 29.999999999999996."""
    return float(f"{math.degrees(radians):.12g}")


def material_key(node: Node, material: Material, which: str = "material") -> str:
    """`materials.NAME`, or `objects.NODE.material` for an inline one."""
    return f"materials.{material.name}" if material.name else f"objects.{node.name}.{which}"


# --- the description -------------------------------------------------------------------------


def describe(scene: Scene, start_time: float = 0.0) -> Program:
    """The program that draws `scene` with OpenGL 1.x (see the module docstring); `Refused`
    for a key it cannot carry."""
    _check(scene)
    states: list[State] = []
    drags: list[Drag] = []
    camera = _camera(scene, states, drags)
    lights = _lights(scene, states, drags)
    shape_defs: list[ShapeDef] = []
    objects: list[Statement] = []
    for node in scene.objects:
        _node(scene, node, np.eye(4), objects, shape_defs)
    animated = any(n.spin is not None and n.spin.speed for n in _walk(scene.objects)) or any(
        light.orbit is not None and light.orbit.speed is not None for light in scene.lights)
    fov = _degrees(scene.camera.fov_y)
    projection = (Call("gluPerspective", (fov, Code("aspect"), scene.camera.near,
                                          scene.camera.far),
                       key="camera.fov_y, camera.near, camera.far",
                       why="the vertical field of view in degrees"),)  # fmt: skip
    return Program(
        title=scene.title, source=str(scene.source or ""), size=tuple(scene.window.size),
        start_time=start_time, animated=animated, notes=notes(scene), states=tuple(states),
        drags=tuple(drags), setup=tuple(_setup(scene)), projection=projection,
        camera=tuple(camera), lights=tuple(lights), objects=tuple(objects),
        shapes=tuple(shape_defs),
    )  # fmt: skip


def _walk(nodes: tuple[Node, ...]) -> list[Node]:
    """Every node, children included, depth first."""
    out = []
    for node in nodes:
        out += [node, *_walk(node.children)]
    return out


def identifier(name: str, prefix: str) -> str:
    """A C and Python identifier for a scene name: `prefix_name`, other characters as _."""
    return f"{prefix}_" + re.sub(r"\W", "_", name.lower(), flags=re.ASCII)


def _rgba(rgb: tuple[float, float, float]) -> Vec:
    return Vec((*(float(c) for c in rgb), 1.0))


def _setup(scene: Scene) -> list[Statement]:
    lighting = scene.lighting
    out: list[Statement] = [
        Call("glClearColor", (*(float(c) for c in scene.window.background), 1.0),
             key="window.background"),
        Call("glEnable", (Enum("GL_DEPTH_TEST"),), why="the z-buffer"),
        Call("glShadeModel", (Enum("GL_SMOOTH"),), key="lighting.shading",
             why="each vertex lit, the colours interpolated (gouraud)"),
        Call("glEnable", (Enum("GL_NORMALIZE"),),
             why="unit normals after scaling, as the formula takes N"),
        Call("glLightModelfv", (Enum("GL_LIGHT_MODEL_AMBIENT"), _rgba(lighting.global_ambient)),
             key="lighting.global_ambient", why="Ga, added as ka * Ga"),
        Call("glLightModeli", (Enum("GL_LIGHT_MODEL_LOCAL_VIEWER"),
                               1 if lighting.viewer == "local" else 0), key="lighting.viewer",
             why="V towards the eye" if lighting.viewer == "local" else "V along the view axis"),
        Call("glLightModeli", (Enum("GL_LIGHT_MODEL_TWO_SIDE"), int(lighting.two_sided)),
             key="lighting.two_sided",
             why="back faces lit with -N and GL_BACK's material" if lighting.two_sided
             else "one side lit: the front material everywhere"),
    ]  # fmt: skip
    for index, light in enumerate(scene.enabled_lights):
        gl, key = Enum(f"GL_LIGHT{index}"), f"lights.{light.name}"
        out.append(Comment(f"{key}: a {light.type} light, GL_LIGHT{index}"))
        out += [
            Call("glLightfv", (gl, Enum("GL_AMBIENT"), _rgba(light.ambient)), key=f"{key}.ambient",
                 why="Ia"),
            Call("glLightfv", (gl, Enum("GL_DIFFUSE"), _rgba(light.diffuse)), key=f"{key}.diffuse",
                 why="Id"),
            Call("glLightfv", (gl, Enum("GL_SPECULAR"), _rgba(light.specular)),
                 key=f"{key}.specular", why="Is"),
        ]  # fmt: skip
        if light.type != "directional":
            a = light.attenuation
            out += [
                Call("glLightf", (gl, Enum("GL_CONSTANT_ATTENUATION"), a.constant),
                     key=f"{key}.attenuation.constant", why="a in 1 / (a + b d + c d^2)"),
                Call("glLightf", (gl, Enum("GL_LINEAR_ATTENUATION"), a.linear),
                     key=f"{key}.attenuation.linear", why="b"),
                Call("glLightf", (gl, Enum("GL_QUADRATIC_ATTENUATION"), a.quadratic),
                     key=f"{key}.attenuation.quadratic", why="c"),
            ]  # fmt: skip
        if light.type == "spot":
            spot = light.spot
            out += [
                Call("glLightf", (gl, Enum("GL_SPOT_CUTOFF"), _degrees(spot.cutoff)),
                     key=f"{key}.spot.cutoff", why="the cone's half-angle, degrees"),
                Call("glLightf", (gl, Enum("GL_SPOT_EXPONENT"), float(spot.exponent)),
                     key=f"{key}.spot.exponent", why="max(-L.D, 0)^exponent"),
            ]  # fmt: skip
        out.append(Call("glEnable", (gl,), key=f"{key}.enabled"))
    for light in scene.lights:
        if not light.enabled:
            out.append(Comment(f"lights.{light.name}: enabled: false, so left out"))
    out.append(Call("glEnable", (Enum("GL_LIGHTING"),), why="the lighting formula"))
    return out


def _camera(scene: Scene, states: list[State], drags: list[Drag]) -> list[Statement]:
    c = scene.camera
    eye, target, up = (tuple(float(x) for x in v) for v in (c.eye, c.target, c.up))
    why = "the eye, the point it looks at, and up"
    if c.control is None:
        return [Call("gluLookAt", (*eye, *target, *up), key="camera.eye, camera.target, camera.up",
                     why=why)]  # fmt: skip
    # The camera on a sphere around its target, as the exercise moves a light: the mouse turns
    # its azimuth and elevation.
    offset = np.subtract(eye, target)
    radius = float(np.linalg.norm(offset))
    elevation = _degrees(math.asin(max(-1.0, min(1.0, offset[1] / radius))))
    azimuth = _degrees(math.atan2(offset[2], offset[0]))
    states += [State("camera_azimuth", azimuth, "camera.eye"),
               State("camera_elevation", elevation, "camera.eye")]  # fmt: skip
    drags.append(Drag(c.control.button, "camera_azimuth", "camera_elevation",
                      c.control.degrees_per_pixel, "camera.control"))  # fmt: skip
    at = _orbit_code(radius, "camera_azimuth", "camera_elevation", target)
    return [Local("camera_eye", (*at, 1.0), key="camera.eye"),
            Call("gluLookAt", (Code("camera_eye[0]"), Code("camera_eye[1]"),
                               Code("camera_eye[2]"), *target, *up),
                 key="camera.eye, camera.target, camera.up", why=why)]  # fmt: skip


def _orbit_code(radius: float, azimuth: str, elevation: str,
                center: tuple[float, float, float]) -> tuple[Code, Code, Code]:  # fmt: skip
    """x = cx + R cos(az) cos(el), y = cy + R sin(el), z = cz + R sin(az) cos(el)."""
    r, (cx, cy, cz) = shape_adapter.number(radius), (shape_adapter.number(c) for c in center)
    az, el = f"({azimuth}) * DEG", f"({elevation}) * DEG"
    return (Code(f"{cx} + {r} * cos({az}) * cos({el})"), Code(f"{cy} + {r} * sin({el})"),
            Code(f"{cz} + {r} * sin({az}) * cos({el})"))  # fmt: skip


def _lights(scene: Scene, states: list[State], drags: list[Drag]) -> list[Statement]:
    """Each light's GL_POSITION (and spot direction), set with the camera's matrix loaded so
    that they are world space, as the exercise sets them."""
    out: list[Statement] = []
    for index, light in enumerate(scene.enabled_lights):
        gl, key, name = Enum(f"GL_LIGHT{index}"), f"lights.{light.name}", identifier(
            light.name, "light")  # fmt: skip
        at: tuple[float | Code, ...]
        if light.orbit is not None:
            o = light.orbit
            az, el = f"{name}_azimuth", f"{name}_elevation"
            states += [State(az, _degrees(o.azimuth), f"{key}.orbit.azimuth"),
                       State(el, _degrees(o.elevation), f"{key}.orbit.elevation")]
            if light.control is not None:
                drags.append(Drag(light.control.button, az, el, light.control.degrees_per_pixel,
                                  f"{key}.control"))  # fmt: skip
            speed = o.speed
            if speed is not None and speed.azimuth:
                az = f"{az} + {shape_adapter.number(_degrees(speed.azimuth))} * t"
            if speed is not None and speed.elevation:
                el = f"{el} + {shape_adapter.number(_degrees(speed.elevation))} * t"
            center = tuple(float(c) for c in o.center)
            at = _orbit_code(o.radius, az, el, center)
            out.append(Local(f"{name}_at", (*at, 1.0), key=f"{key}.orbit"))
            at = tuple(Code(f"{name}_at[{k}]") for k in range(3))
        elif light.position is not None:
            center = (0.0, 0.0, 0.0)
            at = tuple(float(c) for c in light.position)
        else:
            center = (0.0, 0.0, 0.0)
            at = ()
        if light.type == "directional":
            if light.orbit is not None:  # shining from its orbit point towards the centre
                towards = (Code(f"{name}_at[{k}] - {shape_adapter.number(center[k])}")
                           for k in range(3))  # fmt: skip
                position = Vec((*towards, 0.0))
                why = "w = 0: at infinity, shining from its orbit point towards the centre"
            else:
                d = light.travel_direction()
                position = Vec((*(float(-c) for c in d), 0.0))
                why = "w = 0: at infinity, (-direction, 0)"
            out.append(Call("glLightfv", (gl, Enum("GL_POSITION"), position),
                            key=f"{key}.direction" if light.orbit is None else f"{key}.orbit",
                            why=why))  # fmt: skip
            continue
        where = f"{key}.orbit" if light.orbit is not None else f"{key}.position"
        out.append(Call("glLightfv", (gl, Enum("GL_POSITION"), Vec((*at, 1.0))), key=where,
                        why="w = 1: a point, world space (the camera's matrix is loaded)"))
        if light.type == "spot":
            spot = light.spot
            if spot.direction is not None:
                axis = Vec(tuple(float(c) for c in spot.direction))
                skey, why = f"{key}.spot.direction", "the cone's axis, world space"
            else:
                aim = spot.target if spot.target is not None else center
                skey = f"{key}.spot.target" if spot.target is not None else where
                why = "the cone's axis: towards " + ("its target" if spot.target is not None
                                                     else "its orbit's centre" if light.orbit
                                                     else "the origin")  # fmt: skip
                axis = Vec(tuple(_minus(float(aim[k]), at[k]) for k in range(3)))
            out.append(Call("glLightfv", (gl, Enum("GL_SPOT_DIRECTION"), axis), key=skey,
                            why=why))  # fmt: skip
    return out


def _minus(a: float, b: float | Code) -> float | Code:
    if isinstance(b, Code):
        return Code(f"{shape_adapter.number(a)} - {b.text}")
    return a - b


def _node(scene: Scene, node: Node, parent: np.ndarray, out: list[Statement],
          shape_defs: list[ShapeDef]) -> None:  # fmt: skip
    key = f"objects.{node.name}"
    out.append(Comment(key))
    out.append(Call("glPushMatrix"))
    if any(node.position):
        out.append(Call("glTranslated", tuple(float(c) for c in node.position),
                        key=f"{key}.position"))  # fmt: skip
    if node.rotation.angle:
        out.append(Call("glRotated", (_degrees(node.rotation.angle),
                                      *(float(c) for c in node.rotation.axis)),
                        key=f"{key}.rotation", why="degrees about the axis"))  # fmt: skip
    if node.spin is not None and node.spin.speed:
        speed = shape_adapter.number(_degrees(node.spin.speed))
        out.append(Call("glRotated", (Code(f"{speed} * t"), *(float(c) for c in node.spin.axis)),
                        key=f"{key}.spin", why="degrees per second, t seconds"))  # fmt: skip
    if tuple(node.scale) != (1.0, 1.0, 1.0):
        out.append(Call("glScaled", tuple(float(c) for c in node.scale), key=f"{key}.scale"))
    world = parent @ node.local_matrix(0.0)
    if node.shape is not None:
        _materials(scene, node, out)
        index = _shape_index(node, key, shape_defs)
        code = shape_defs[index].code
        mirrored = bool(np.linalg.det(world[:3, :3]) < 0)
        # freeglut's teapot is wound clockwise (GLUT documents glFrontFace(GL_CW) for it);
        # every other shape here counter-clockwise. A mirroring transform turns either round.
        clockwise = isinstance(code, shape_adapter.GlutTeapot) != mirrored
        if clockwise:
            why = ("the teapot is wound clockwise" if not mirrored else
                   "a negative scale mirrors it, winding its outside clockwise")
            out.append(Call("glFrontFace", (Enum("GL_CW"),), key=f"{key}.scale" if mirrored
                            else f"{key}.shape", why=why))  # fmt: skip
        out.append(Draw(index))
        if clockwise:
            out.append(Call("glFrontFace", (Enum("GL_CCW"),), why="back to GL's default"))
    for child in node.children:
        _node(scene, child, world, out, shape_defs)
    out.append(Call("glPopMatrix"))


def _materials(scene: Scene, node: Node, out: list[Statement]) -> None:
    sides = [(Enum("GL_FRONT"), node.material, "material")]
    if scene.lighting.two_sided:
        sides.append((Enum("GL_BACK"), node.back_material or node.material,
                      "back_material" if node.back_material is not None else "material"))
    for face, material, which in sides:
        key = material_key(node, material, which)
        out += [
            Call("glMaterialfv", (face, Enum("GL_AMBIENT"), _rgba(material.ambient)),
                 key=f"{key}.ambient", why="ka"),
            Call("glMaterialfv", (face, Enum("GL_DIFFUSE"), _rgba(material.diffuse)),
                 key=f"{key}.diffuse", why="kd"),
            Call("glMaterialfv", (face, Enum("GL_SPECULAR"), _rgba(material.specular)),
                 key=f"{key}.specular", why="ks"),
            Call("glMaterialf", (face, Enum("GL_SHININESS"),
                                 float(scene.lighting.shininess(material))),
                 key=f"{key}.shininess", why="n"),
            Call("glMaterialfv", (face, Enum("GL_EMISSION"), _rgba(material.emission)),
                 key=f"{key}.emission", why="ke"),
        ]  # fmt: skip


def _shape_index(node: Node, key: str, shape_defs: list[ShapeDef]) -> int:
    """The index of `node.shape` among the shapes, adding it the first time."""
    for k, existing in enumerate(shape_defs):
        if existing.shape == node.shape:
            return k
    name = identifier(node.name, f"shape{len(shape_defs)}")
    shape_defs.append(ShapeDef(name, f"{key}.shape", shape_adapter.describe(node.shape),
                                shape_adapter.shape_code(node.shape), node.shape))  # fmt: skip
    return len(shape_defs) - 1

