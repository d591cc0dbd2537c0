"""Everything the page needs from the rest of eggscene, in one place. No GL here.

The page is written from public objects only: `load_scene`, `ProgramKey.for_scene`, the
assembler's `assemble`, `Scene.draw_items`, `geometry.build` and the light table
`shading.lights.MEMBERS`. Whatever else in `eggscene.web` touches the scene does so through
the plain data `scene_document` returns, so that a refactor of the scene, shading or
geometry packages meets the page here and nowhere else.
"""

from __future__ import annotations

import base64
import dataclasses
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from eggscene import geometry
from eggscene.config.loader import load_scene
from eggscene.cpu.explain import INTERIOR_REACH
from eggscene.geometry.bounds import scene_sphere
from eggscene.geometry.mesh import Mesh
from eggscene.geometry.transform import MAX_FOCAL
from eggscene.gl import overlay_shapes
from eggscene.scene import Light, Material, Node, Scene, Shape
from eggscene.scene.output import SRGB_LINEAR_LIMIT, SRGB_SLOPE
from eggscene.shading import constants, lights, materials
from eggscene.shading.assemble import FUNCTION_CHUNK, ShaderSource, assemble, program_sources
from eggscene.shading.program import ProgramKey, ShaderError  # noqa: F401 (web.function's)

MATERIAL_UNIFORMS = tuple((m.name, m.source) for m in materials.MEMBERS if m.glsl_type == "vec3")
"""The material's vec3 uniforms (`u_` + name, `u_back_` + name with two-sided lighting) and
the material field each comes from, read off the materials' table as the renderer packs them;
`u_shininess` besides (the page limits it as the preset says)."""


def load(path: str | Path, overrides: Sequence[str] = ()) -> Scene:
    """The validated scene at `path` with `--set` overrides (SceneError, located, if not)."""
    return load_scene(path, overrides=list(overrides))


def program_key(scene: Scene) -> ProgramKey:
    """The key of the program the desktop renderer draws `scene` with."""
    return ProgramKey.for_scene(scene)


def with_every_value_term(key: ProgramKey, scene: Scene) -> ProgramKey:
    """`key` with the terms that a colour or a number can switch on compiled in (specular,
    emission, attenuation): the page draws with it once its `?set=` has changed a light or
    a material, since it cannot build the key again. Where the scene's values make a term
    zero the program adds exact zeros (att is exactly 1), so its pixels are the key's."""
    lighting = scene.lighting
    return dataclasses.replace(
        key, specular=key.specular or lighting.model, viewer=key.viewer or lighting.viewer,
        emission=True, attenuation=True, attenuate_ambient=lighting.attenuate_ambient,
    )  # fmt: skip


def stage_sources(key: ProgramKey, flat_vertex_chunk: str) -> dict[str, str]:
    """The desktop program's GLSL (330 core) for `key` by stage, as the assembler gives it:
    'vertex' and 'fragment'. Flat shading lights each triangle in a geometry stage, which
    WebGL2 lacks; its vertex stage is then `flat_vertex_chunk`, an entry chunk that lights
    the triangle's three corners (given as attributes) the way `lit_geometry` does, with the
    same included chunks."""
    if key.shading == "flat":
        vertex = assemble(key, "vertex", {"lit_vertex": flat_vertex_chunk})
    else:
        vertex = assemble(key, "vertex")
    return {"vertex": vertex.text, "fragment": assemble(key, "fragment").text}


def function_stages(key: ProgramKey, flat_vertex_chunk: str) -> list[ShaderSource]:
    """The stages of the page's program for `key` that include the student's
    `light_term` (`key.function`), as the assembler gives them (GLSL 3.30): with flat
    shading the vertex stage is `flat_vertex_chunk` (see `stage_sources`)."""
    chunks = {"lit_vertex": flat_vertex_chunk} if key.shading == "flat" else None
    return [s for s in program_sources(key, chunks)
            if s.stage != "geometry" and FUNCTION_CHUNK in s.chunks]  # fmt: skip


def light_table(key: ProgramKey) -> list[dict]:
    """The members of GLSL's `struct Light` the key's program has, for the page to upload
    each light by walking it: name, GLSL type, the light's attribute path (None: set each
    frame, eye space), its default and the conversion (a `math` function's name)."""
    defined = {name for name, _ in key.defines()}
    return [
        {"name": m.name, "type": m.glsl_type, "source": m.source, "default": m.default,
         "convert": None if m.convert is None else m.convert.__name__,
         "uniform": lights.uniform_name(0, m).replace("[0]", "[{i}]")}
        for m in lights.members(defined)
    ]  # fmt: skip


def key_fields(key: ProgramKey) -> dict:
    """The key's fields, for the page's HUD and tests."""
    return dataclasses.asdict(key)


def _material(m: Material) -> dict:
    """The material's values the shader takes, under the scene's names, read off the
    materials' table (a new member reaches the page without an edit here)."""
    values = {member.source: member.scene_value(m) for member in materials.MEMBERS}
    return {"name": m.name,
            **{k: list(v) if isinstance(v, tuple) else v for k, v in values.items()}}


def _lighting(scene: Scene) -> dict:
    """The lighting section; the student's function by its file name only (the page, sent
    on, should not carry the exporter's folders; its text is in the program)."""
    out = dataclasses.asdict(scene.lighting)
    out.pop("function_source", None)
    if out["function"] is not None:
        out["function"] = Path(out["function"]).name
    return out


def _light(light: Light) -> dict:
    out = dataclasses.asdict(light)
    out["type"] = light.type
    return out


def _node(node: Node, shapes: dict[Shape, int]) -> dict:
    return {
        "name": node.name,
        "mesh": None if node.shape is None else shapes[node.shape],
        "material": _material(node.material),
        "back_material": None if node.back_material is None else _material(node.back_material),
        "position": list(node.position),
        "rotation": {"axis": list(node.rotation.axis), "angle": node.rotation.angle},
        "scale": list(node.scale),
        "spin": None if node.spin is None else dataclasses.asdict(node.spin),
        "children": [_node(child, shapes) for child in node.children],
    }


def _b64(array: np.ndarray) -> str:
    return base64.b64encode(np.ascontiguousarray(array).tobytes()).decode("ascii")


def _mesh(shape: Shape) -> dict:
    """The float32 mesh the renderer uploads, as little-endian base64 (the page's typed
    arrays read the bytes as they are); indices as uint16 where they fit (a third less)."""
    mesh = geometry.build(shape, np.float32)
    index_type = np.uint16 if mesh.vertex_count <= 0xFFFF else np.uint32
    return {
        "vertices": mesh.vertex_count,
        "triangles": mesh.triangle_count,
        "closed": bool(mesh.closed),
        "positions": _b64(mesh.positions.astype("<f4")),
        "normals": _b64(mesh.normals.astype("<f4")),
        "indices": _b64(mesh.triangles.astype(np.dtype(index_type).newbyteorder("<"))),
        "index_type": "uint16" if index_type is np.uint16 else "uint32",
    }


def scene_document(scene: Scene) -> dict:
    """The scene as plain data for the page: every section with angles in radians (as the
    `Scene` holds them), each node's material resolved, and each distinct shape's mesh once
    (nodes name it by index)."""
    order: dict[Shape, int] = {}
    for item in scene.draw_items():
        order.setdefault(item.node.shape, len(order))
    camera = dataclasses.asdict(scene.camera)
    return {
        "title": scene.title,
        "window": {"size": list(scene.window.size), "background": list(scene.window.background),
                   "samples": scene.window.samples},  # fmt: skip
        "camera": camera,
        "lighting": _lighting(scene),
        "output": dataclasses.asdict(scene.output),
        "materials": {m.name: _material(m) for m in scene.materials if m.name},
        "objects": [_node(node, order) for node in scene.objects],
        "lights": [_light(light) for light in scene.lights],
        "meshes": [_mesh(shape) for shape in order],
    }


def sphere(scene: Scene) -> dict | None:
    """The sphere around the objects (world space) where the camera's zoom stops, as the
    window's `CameraOrbit` has it; None without objects."""
    if not scene.objects:
        return None
    center, radius = scene_sphere(scene)
    return {"center": [float(c) for c in center], "radius": radius}


def numbers() -> dict:
    """The constants the page's formula and uploads share with Python's."""
    return {
        "FLOAT32_MAX": constants.FLOAT32_MAX,
        "MIN_ATTENUATION_DENOMINATOR": constants.MIN_ATTENUATION_DENOMINATOR,
        "INTERIOR_REACH": INTERIOR_REACH,
        "MAX_FOCAL": MAX_FOCAL,
        "SRGB_LINEAR_LIMIT": SRGB_LINEAR_LIMIT,
        "SRGB_SLOPE": SRGB_SLOPE,
    }


def markers() -> dict:
    """The lights' markers as the window draws them (`gl.overlays`, `gl.overlay_shapes`,
    numpy only): their program's GLSL 3.30 stages, each light type's shape (positions in
    marker radii, triangles, and the edges the hidden part is outlined with: WebGL2 has no
    polygon mode) and the numbers `overlay_shapes.placement` and `in_view` place them by."""

    def shape(mesh: Mesh) -> dict:
        triangles = mesh.triangles.astype(np.int64)
        pairs = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
        edges = np.unique(np.sort(pairs, axis=1), axis=0)
        return {"positions": mesh.positions.astype(float).ravel().tolist(),
                "triangles": triangles.ravel().tolist(), "edges": edges.ravel().tolist()}

    return {
        "vertex": overlay_shapes.MARKER_VERTEX,
        "fragment": overlay_shapes.MARKER_FRAGMENT,
        "uniforms": list(overlay_shapes.MARKER_UNIFORMS),
        "shapes": {"point": shape(overlay_shapes.octahedron()),
                   "spot": shape(overlay_shapes.spot_marker()),
                   "directional": shape(overlay_shapes.arrow())},
        "size": overlay_shapes.MARKER_SIZE,
        "arrow_length": overlay_shapes.ARROW_LENGTH,
        "outside": overlay_shapes.OUTSIDE,
        "inset": overlay_shapes.INSET,
    }  # fmt: skip
