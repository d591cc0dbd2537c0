"""The scene format's names and limits, where the scene's concepts import them from; their
home is `eggscene.options`, below the geometry that shares them."""

from eggscene.options import (
    BUTTONS,
    ENCODINGS,
    LIGHT_TYPES,
    MAX_LIGHTS,
    MESH_FORMATS,
    MESH_NORMALS,
    MODELS,
    NORMAL_MODES,
    PARAMETRIC_NORMALS,
    PRESETS,
    RGB,
    SAMPLES,
    SHADINGS,
    VIEWERS,
    WINDOW_SIZES,
    Vec3,
)

__all__ = [
    "BUTTONS", "ENCODINGS", "LIGHT_TYPES", "MAX_LIGHTS", "MESH_FORMATS", "MESH_NORMALS", "MODELS",
    "NORMAL_MODES", "PARAMETRIC_NORMALS", "PRESETS", "RGB", "SAMPLES", "SHADINGS", "VIEWERS",
    "WINDOW_SIZES", "Vec3",
]
