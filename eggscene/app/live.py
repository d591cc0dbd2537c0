"""What the keys change in the scene itself, live, on top of the file: the shading (`G`), the
specular model (`M`) and the egg's and teapot's resolution (`+` / `-`). No GL: the window hands
`apply(file_scene)` to the renderer, whose program cache makes a shading or model switch a
lookup and whose mesh cache builds a new resolution once.

The file's scene stays the reloader's; a reloaded file gets the same live choices.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from eggscene.scene import Node, Scene, Shape
from eggscene.scene.options import MODELS, SHADINGS


def _shapes(nodes: tuple[Node, ...]) -> list[Shape]:
    """The shapes whose resolution `+` / `-` double and halve (`Shape.resizable`)."""
    found: list[Shape] = []
    for node in nodes:
        if node.shape is not None and node.shape.resizable:
            found.append(node.shape)
        found += _shapes(node.children)
    return found


def _map_nodes(nodes: tuple[Node, ...], steps: int) -> tuple[Node, ...]:
    out = []
    for node in nodes:
        shape = node.shape
        if shape is not None and shape.resizable:
            shape = shape.resized(steps)
        out.append(
            dataclasses.replace(node, shape=shape, children=_map_nodes(node.children, steps))
        )
    return tuple(out)


def _without_normals(nodes: tuple[Node, ...]) -> tuple[Node, ...]:
    """`nodes` with the egg's, the teapot's and parametric shapes' normals `none` (a mesh from
    a file has no such mode: it keeps its own)."""
    out = []
    for node in nodes:
        shape = node.shape
        if shape is not None and shape.kind != "mesh" and shape.normals != "none":
            shape = dataclasses.replace(shape, normals="none")
        out.append(dataclasses.replace(node, shape=shape, children=_without_normals(node.children)))
    return tuple(out)


@dataclass(frozen=True)
class Live:
    """The keys' changes: `shading` and `model` (None: the file's) and `steps`, how many times
    the resolutions were doubled (< 0: halved)."""

    shading: str | None = None
    model: str | None = None
    steps: int = 0
    no_normals: bool = False  # `X`: every shape lit with normals: none (Fig. 3's flat look)

    def apply(self, scene: Scene) -> Scene:
        """`scene` (the file's) with these changes."""
        if self.no_normals:
            scene = dataclasses.replace(scene, objects=_without_normals(scene.objects))
        lighting = scene.lighting
        if self.shading is not None or self.model is not None:
            lighting = dataclasses.replace(
                lighting,
                shading=self.shading or lighting.shading,
                model=self.model or lighting.model,
            )
        objects = _map_nodes(scene.objects, self.steps) if self.steps else scene.objects
        return dataclasses.replace(scene, lighting=lighting, objects=objects)

    def other_normals(self) -> Live:
        """The scene's normals <-> none (Fig. 4 against Fig. 3)."""
        return dataclasses.replace(self, no_normals=not self.no_normals)

    def next_shading(self, scene: Scene) -> Live:
        """phong -> gouraud -> flat -> phong, from what `scene` (the file's) is drawn with."""
        current = self.shading or scene.lighting.shading
        return dataclasses.replace(self, shading=SHADINGS[(SHADINGS.index(current) + 1) % 3])

    def other_model(self, scene: Scene) -> Live:
        """phong <-> blinn."""
        current = self.model or scene.lighting.model
        return dataclasses.replace(self, model=MODELS[1 - MODELS.index(current)])

    def resolution(self, scene: Scene, factor: int) -> Live:
        """Resolutions doubled (`factor` 2) or halved (-2), if any egg or teapot of `scene`
        (the file's) can still change: a step past every limit is not counted, so that the
        other key answers at once."""
        steps = self.steps + (1 if factor > 0 else -1)
        shapes = _shapes(scene.objects)
        if any(s.resized(steps) != s.resized(self.steps) for s in shapes):
            return dataclasses.replace(self, steps=steps)
        return self


def resolutions(scene: Scene) -> list[str]:
    """'egg 128 (4-2048)' for each distinct egg or teapot resolution of `scene`, for the HUD."""
    seen = []
    for shape in _shapes(scene.objects):
        low, high = shape.resolution_limits()
        text = f"{shape.kind} {shape.resolution} ({low}-{high})"
        if text not in seen:
            seen.append(text)
    return seen
