"""Scene graphs at scale (in --scaling): N equal nodes of a resolution-2 teapot against the
same triangles merged into one mesh and drawn as one node, the floor a scene graph can
reach, in the same run; also the nodes drawn one call each (the renderer without
instancing), the instanced frame while the camera moves (the per-node work each frame) and,
when installed, a moderngl peer drawing the same nodes as one instanced draw (per-instance
model-view and normal matrices: `tools/peers/moderngl_peer.py`)."""

from __future__ import annotations

import math
import statistics
import sys
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from tools.bench.figures import Result, timing_of

NODE_COUNTS = ((10, 100, 1000, 10000), (10, 100, 1000))  # full, quick
NODE_FRAME = (400, 400)
EXTENT = 20.0  # the grid's side, world units, whatever the count: the same pixels are covered


def _placements(count: int) -> list[tuple[tuple[float, float, float], float]]:
    """(position, scale) of each node: a square grid of side EXTENT, each teapot in its cell."""
    side = math.ceil(math.sqrt(count))
    step = EXTENT / side
    return [((step * (i % side - (side - 1) / 2), step * (i // side - (side - 1) / 2), 0.0),
             0.3 * step) for i in range(count)]  # fmt: skip


def node_scene(count: int) -> object:
    """`count` teapot nodes (resolution 2, one material) on the grid, two lights."""
    from eggscene.scene import (
        Camera,
        Light,
        Lighting,
        Material,
        Node,
        Rotation,
        Scene,
        Teapot,
        Window,
    )

    material = Material(ambient=(0.2, 0.2, 0.2), diffuse=(0.8, 0.6, 0.3),
                        specular=(1.0, 1.0, 1.0), shininess=20.0)  # fmt: skip
    nodes = tuple(
        Node(f"pot{i}", shape=Teapot(resolution=2), material=material, position=position,
             rotation=Rotation((1.0, 0.0, 0.0), 0.4), scale=(scale,) * 3)  # fmt: skip
        for i, (position, scale) in enumerate(_placements(count))
    )
    lights = (
        Light("key", diffuse=(1.0, 1.0, 1.0), specular=(1.0, 1.0, 1.0), position=(10, 10, 30)),
        Light("fill", diffuse=(0.3, 0.3, 0.6), position=(-20, -5, 10)),
    )
    return Scene(title=f"{count} nodes", window=Window(NODE_FRAME, (0.0, 0.0, 0.0)),
                 camera=Camera(eye=(0.0, 0.0, 30.0), fov_y=math.radians(45)),
                 lighting=Lighting(), objects=nodes, lights=lights)  # fmt: skip


def merged_scene(scene: object) -> tuple[object, dict]:
    """`scene` with its nodes' triangles moved to world space and merged into one node's
    mesh: (the scene, the `Renderer` meshes that draw it)."""
    from dataclasses import replace

    from eggscene import geometry
    from eggscene.geometry import transform
    from eggscene.geometry.mesh import Mesh
    from eggscene.scene import Node, Shape

    @dataclass(frozen=True)
    class Merged(Shape):
        kind: ClassVar[str] = "merged"
        count: int = 0

        def vertex_count(self) -> int:
            return 0  # drawn from the mesh given to the renderer

        def build(self, dtype: type) -> Mesh:
            raise AssertionError("the merged mesh is given to the renderer, never built")

    items = scene.draw_items()
    parts = []
    for item in items:
        mesh = geometry.build(item.node.shape, np.float64)
        m = item.model_matrix
        normals = mesh.normals @ transform.normal_matrix(m).T
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        parts.append((mesh.positions @ m[:3, :3].T + m[:3, 3], normals, mesh.triangles))
    offsets = np.cumsum([0] + [len(p) for p, _, _ in parts[:-1]])
    merged = Mesh(
        np.vstack([p for p, _, _ in parts]).astype(np.float32),
        np.vstack([n for _, n, _ in parts]).astype(np.float32),
        np.vstack([t + o for (_, _, t), o in zip(parts, offsets, strict=True)]).astype(np.uint32),
        closed=False,  # as the teapot: nothing culled either way
    )
    shape = Merged(len(items))
    node = Node("merged", shape=shape, material=items[0].node.material)
    return replace(scene, objects=(node,)), {shape: merged}


def bench_nodes(quick: bool, moderngl_python: str = sys.executable) -> list[Result]:
    """Per node count: the instanced frame (drawn and read back at NODE_FRAME) against the
    merged mesh's, alternating rounds; the per-node and the moving-camera frames, and the
    moderngl instanced peer's (a child process, after them: not alternated), as extras."""
    from eggscene.gl import headless
    from tools import peers

    peer_missing = peers.available("moderngl", moderngl_python)

    headless.ensure_context()
    from eggscene.gl.renderer import Renderer

    results = []
    rounds, runs = (2, 3) if quick else (3, 5)
    target = headless.Offscreen(NODE_FRAME)
    for count in NODE_COUNTS[quick]:
        scene = node_scene(count)
        merged, meshes = merged_scene(scene)
        renderers = {
            "instanced": Renderer(scene),
            "merged": Renderer(merged, meshes=meshes),
            "per node": Renderer(scene, instancing=False),
        }
        frames = {name: (lambda r=r: (target.draw(r), target.read())) for name, r in
                  renderers.items()}  # fmt: skip
        frames["instanced, camera moving"] = _moving(renderers["instanced"], scene, target)
        samples: dict[str, list[float]] = {name: [] for name in frames}
        for _ in range(rounds):
            for name, frame in frames.items():
                slow = name == "per node" and count >= 10000  # seconds a frame
                samples[name] += _samples(frame, 1 if slow else runs)
        calls = renderers["instanced"].draw_calls, renderers["per node"].draw_calls
        target.draw(renderers["instanced"])
        ours_image = target.read()
        peer: dict = {"moderngl_instanced_ms": peer_missing or "not installed"}
        if peer_missing is None:
            got = peers.run("moderngl", moderngl_python, scene, NODE_FRAME, 3 if quick else 15,
                            peers.node_arrays(scene, NODE_FRAME))  # fmt: skip
            if isinstance(got, str):
                peer["moderngl_instanced_ms"] = got
            elif not peers.lit(ours_image, got.image)[0]:
                peer["moderngl_instanced_ms"] = "invalid: its picture is not lit"
            else:
                peer["moderngl_instanced_ms"] = statistics.median(got.samples) * 1e3
                peer["moderngl_max_difference"] = int(
                    np.abs(got.image.astype(int) - ours_image.astype(int)).max())
        for renderer in renderers.values():
            renderer.delete()
        ours, base = timing_of(samples["instanced"]), timing_of(samples["merged"])
        goal = count in (100, 1000)
        results.append(Result(
            "scaling", f"{count} nodes {NODE_FRAME[0]}x{NODE_FRAME[1]}: vs merged mesh", ours,
            "the same triangles merged into one mesh, one node", base,
            "<= 1.5x" if goal else None, ours.median <= 1.5 * base.median if goal else None,
            {"axis": "nodes", "value": count, "draw_calls": calls[0],
             "per_node_draw_calls": calls[1],
             "per_node_ms": timing_of(samples["per node"]).median * 1e3,
             "moving_camera_ms": timing_of(samples["instanced, camera moving"]).median * 1e3,
             **peer},
        ))  # fmt: skip
    target.close()
    return results


def _moving(renderer: object, scene: object, target: object) -> object:
    """A frame drawn from another camera each call, turning slowly about the grid: nothing
    view-dependent is cached, so each frame pays the per-node work."""
    from eggscene.geometry import transform

    view = scene.camera.view_matrix()
    projection = scene.camera.projection_matrix(1.0)
    turn = [0]

    def frame() -> None:
        turn[0] += 1
        spin = transform.rotate((0.0, 1.0, 0.0), 0.001 * turn[0])
        target.draw(renderer, camera=(view @ spin, projection))
        target.read()

    return frame


def _samples(frame: object, runs: int) -> list[float]:
    from tools.bench.figures import sample_runs

    return sample_runs(frame, runs, warmup=1)


def format_nodes(results: list[Result]) -> str:
    """The nodes table: ms per frame of each way, and the ratios to the merged mesh."""
    rows = [r for r in results if r.section == "scaling" and r.extra.get("axis") == "nodes"]
    if not rows:
        return ""
    lines = ["", f"frame time against nodes (resolution-2 teapots, {NODE_FRAME[0]}x"
             f"{NODE_FRAME[1]}, 2 lights; ratio to the merged mesh in the same run)",
             "| nodes | merged mesh | instanced | per node (no instancing) | instanced, camera "
             "moving | moderngl instanced | draw calls |",
             "|---|---|---|---|---|---|---|"]  # fmt: skip
    for r in rows:
        base = r.baseline_timing.median * 1e3
        cells = [f"{base:.2f} ms", f"{r.timing.median * 1e3:.2f} ms ({r.ratio:.2f}x)",
                 f"{r.extra['per_node_ms']:.2f} ms ({r.extra['per_node_ms'] / base:.2f}x)",
                 f"{r.extra['moving_camera_ms']:.2f} ms "
                 f"({r.extra['moving_camera_ms'] / base:.2f}x)",
                 _peer_cell(r.extra.get("moderngl_instanced_ms"), base),
                 f"{r.extra['draw_calls']} (per node {r.extra['per_node_draw_calls']})"]
        lines.append(f"| {r.extra['value']} | " + " | ".join(cells) + " |")  # fmt: skip
    return "\n".join(lines)


def _peer_cell(value: object, base: float) -> str:
    """The peer's ms and ratio to the merged mesh, or why it has none."""
    if isinstance(value, float):
        return f"{value:.2f} ms ({value / base:.2f}x)"
    return str(value or "skipped")
