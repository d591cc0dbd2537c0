"""The objects of a frame as drawn, in runs of consecutive equal objects (instancing).

`Renderer` stacks what of the objects does not depend on the view (`Items`), turns it into
one `DrawnObject` per object each time the view changes, and groups those into `Batch`es:
a run of consecutive objects sharing a mesh, a material, a winding and culling is drawn in
one instanced call (`eggscene.gl.instances`), which gives the same pixels as drawing each
alone. Runs, not groups: the draws keep the objects' order, so a depth tie resolves as
before.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from eggscene.geometry import transform
from eggscene.gl.buffers import GpuMesh
from eggscene.gl.instances import Instances, instance_data

Uniforms = tuple[tuple[str, str, np.ndarray], ...]
"""(uniform, GLSL type, float32 value) of each uniform."""


@dataclass(frozen=True, eq=False)
class Items:
    """What of the objects does not depend on the view, at one time: stacked, so that a
    moving camera costs array operations, not Python per node.

    Attributes
    ----------
    meshes : per object, its GpuMesh
    materials : per object, its uniforms (one tuple per distinct material: compared by id)
    models : (N, 4, 4) float64, object -> world
    boxes : (N, 2, 3) float64, world-space boxes (`view_bounds.world_box`)
    corners : (N, 8, 3) float64, object-space box corners
    closed : (N,) bool
    """

    meshes: tuple[GpuMesh, ...]
    materials: tuple[Uniforms, ...]
    models: np.ndarray
    boxes: np.ndarray
    corners: np.ndarray
    closed: np.ndarray


@dataclass(frozen=True, eq=False)
class DrawnObject:
    """One object as drawn: its mesh, winding, culling and float32 uniforms, and how far from
    the eye its box reaches (eye space: the farthest point it can light)."""

    mesh: GpuMesh
    front_face: int
    cull: bool
    reach: float
    model_view: np.ndarray
    normal_matrix: np.ndarray
    material: Uniforms  # both sides

    def batch_key(self) -> tuple:
        """What an instanced draw shares: equal keys may be drawn in one call (equal
        materials share one uniforms tuple, `Renderer._items`)."""
        return (id(self.mesh), self.front_face, self.cull, id(self.material))


@dataclass(frozen=True, eq=False)
class Batch:
    """A run of consecutive objects drawn together: `instances` is None for a run of one
    (drawn with uniforms), else the buffer its matrices are in."""

    objects: tuple[DrawnObject, ...]
    instances: Instances | None


def normal_matrix(model_view: np.ndarray) -> np.ndarray:
    """(3, 3) float32; zero for a singular model-view (its normals light nothing)."""
    try:
        return transform.normal_matrix(model_view).astype(np.float32)
    except np.linalg.LinAlgError:
        return np.zeros((3, 3), dtype=np.float32)


def normal_matrices(model_views: np.ndarray) -> np.ndarray:
    """(N, 3, 3) float32, `normal_matrix` of each of (N, 4, 4) model-views at once (LAPACK
    inverts each one as it does alone: the same floats)."""
    try:
        inverse = np.linalg.inv(model_views[:, :3, :3])
    except np.linalg.LinAlgError:  # one singular among them: each on its own
        return np.array([normal_matrix(m) for m in model_views]).reshape(-1, 3, 3)
    # C order: `Program.matrix` hands OpenGL the memory as rows
    return np.ascontiguousarray(inverse.transpose(0, 2, 1), dtype=np.float32)


def batches(
    objects: Sequence[DrawnObject], instancing: bool, spare: list[Instances]
) -> tuple[list[Batch], list[Instances]]:
    """`objects` in runs of consecutive equal `batch_key`s (each its own run without
    `instancing`), and the instance buffers the runs longer than one use, in order: reused
    from `spare` (the last frame's) where the mesh is the same, so that a moving camera
    makes no new buffers. The buffers of `spare` left over are deleted."""
    runs: list[list[DrawnObject]] = []
    for obj in objects:
        if instancing and runs and runs[-1][0].batch_key() == obj.batch_key():
            runs[-1].append(obj)
        else:
            runs.append([obj])
    spare = list(spare)
    used: list[Instances] = []
    out = []
    for run in runs:
        instances = None
        if len(run) > 1:
            mesh = run[0].mesh
            instances = next((i for i in spare if i.mesh is mesh), None)
            if instances is None:
                instances = Instances(mesh)
            else:
                spare.remove(instances)
            instances.set(instance_data(np.array([o.model_view for o in run]),
                                        np.array([o.normal_matrix for o in run])))
            used.append(instances)
        out.append(Batch(tuple(run), instances))
    for instances in spare:
        instances.delete()
    return out, used
