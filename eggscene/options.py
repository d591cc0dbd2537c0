"""Names and limits of the scene format that more than one layer uses, each written once.

Plain constants, below every layer (the geometry checks its normal modes and mesh formats
against them, the scene's tables offer them): `eggscene.scene.options` re-exports them."""

from __future__ import annotations

Vec3 = tuple[float, float, float]
RGB = tuple[float, float, float]

BUTTONS = ("left", "middle", "right")
WINDOW_SIZES = (16, 8192)  # pixels, each side
SAMPLES = (0, 2, 4, 8)  # multisample counts of window.samples and --samples
MAX_LIGHTS = 8  # as OpenGL 1.x guarantees; the loader, the program and the reference obey it
NORMAL_MODES = ("analytic", "none", "faceted")  # an object's `normals`
PARAMETRIC_NORMALS = ("derived", "given", "faceted", "none")  # a parametric shape's `normals`
MESH_NORMALS = ("file", "angle_weighted", "area_weighted", "faceted")  # a mesh's `normals`
MESH_FORMATS = ("obj", "ply", "stl", "glb", "gltf")  # a mesh file's name ends in one of them
MODELS = ("phong", "blinn")  # lighting.model: the specular term
SHADINGS = ("phong", "gouraud", "flat")  # lighting.shading: where the formula is evaluated
VIEWERS = ("local", "infinite")  # lighting.viewer
PRESETS = ("fixed-function",)  # lighting.preset
ENCODINGS = ("linear", "srgb")  # output.encoding and output.input_colors
LIGHT_TYPES = ("point", "directional", "spot")  # lights[].type
