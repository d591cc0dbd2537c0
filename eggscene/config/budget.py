"""The mesh budget: how many vertices the shapes of one scene may build, counted at load.

A small file can ask for billions of vertices (1,000 eggs of distinct resolutions fit in
47 KB), which the driver would answer with an out-of-memory error. Each distinct shape is
one mesh (equal shapes share it, the renderer's cache key), so the cost of a scene is the sum
of the distinct shapes' vertex counts (`Shape.vertex_count`), computed from their fields
without building anything; a scene over the budget is refused at the object that crosses
it, saying what it would cost.
"""

from __future__ import annotations

from yaml.nodes import Node

from eggscene.config.readers import Validator
from eggscene.scene.shape import Shape

# Five million vertices (about 120 MB of float32 positions and normals): one egg at the
# largest resolution (2048: 4.2 million) fits, with room for a few ordinary shapes.
MAX_VERTICES = 5_000_000
BYTES_PER_VERTEX = 24  # float32 position and normal


class MeshBudget:
    """The distinct shapes of one load and their vertices; reports the first over budget."""

    def __init__(self, limit: int = MAX_VERTICES) -> None:
        self.limit = limit
        self.shapes: set[Shape] = set()
        self.total = 0
        self.reported = False

    def add(self, shape: Shape, node: Node, path: str, r: Validator) -> None:
        if shape in self.shapes:
            return
        self.shapes.add(shape)
        self.total += shape.vertex_count()
        if self.total > self.limit and not self.reported:
            self.reported = True
            megabytes = self.total * BYTES_PER_VERTEX / 1e6
            r.error(node, path, f"the scene's meshes would have {self.total:,} vertices "
                    f"(about {megabytes:,.0f} MB), over the budget of {self.limit:,}",
                    "lower the resolutions; equal shapes share one mesh")  # fmt: skip
