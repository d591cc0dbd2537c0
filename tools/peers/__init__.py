"""Peer renderers for `tools.bench`: each runs in a child process of an interpreter that has
it (pyrender's pinned PyOpenGL and moderngl's glcontext live in venvs of their own, and
neither may meet pyglet's context), drawing a scene this module exports from eggscene's own
`Scene`: the same mesh (`geometry.build`), model, camera and lights, as uploaded.

    pyrender_peer.py : pyrender's OffscreenRenderer, lit (float colours, non-metallic)
    moderngl_peer.py : the practical limit, a minimal Phong renderer on moderngl's EGL context

A peer's timing counts only when its picture is lit (`lit`): a black egg is fast and proves
nothing.
"""

from __future__ import annotations

import json
import re
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
SCRIPTS = {"pyrender": HERE / "pyrender_peer.py", "moderngl": HERE / "moderngl_peer.py"}
IMPORTS = {"pyrender": "import pyrender, trimesh", "moderngl": "import moderngl"}

LIT_FRACTION = 0.25
"""A peer's picture is lit when its mean brightness over the egg's pixels is at least this
fraction of eggscene's over the same pixels (the black egg was under 1 %)."""


@dataclass
class PeerRun:
    samples: list[float]  # seconds per frame, after the peer's own warm-up
    image: np.ndarray  # (H, W, 3) uint8, top row first: the last frame
    gl_renderer: str
    version: str


def scene_arrays(scene: object, size: tuple[int, int]) -> dict[str, np.ndarray]:
    """What a peer needs to draw `scene`'s first object at `size` (width, height), as arrays:
    the mesh in object space, the matrices, the material, the lights in eye space (for the
    moderngl peer) and in world space (for pyrender, which places them by pose)."""
    from eggscene import geometry
    from eggscene.shading import lights
    from eggscene.shading.uploads import as_uploaded

    scene = as_uploaded(scene)
    item = scene.draw_items()[0]
    mesh = geometry.build(item.node.shape)
    material = item.node.material
    view = scene.camera.view_matrix()
    model_view = view @ item.model_matrix
    enabled = scene.enabled_lights
    if any(li.type != "point" for li in enabled):
        raise ValueError("the peers draw point lights only")
    centre = (item.model_matrix @ [0, 0, 0, 1])[:3]
    world = np.array([li.world_position() for li in enabled])
    ka = np.array(material.ambient)
    return {
        "positions": mesh.positions,
        "normals": mesh.normals,
        "triangles": mesh.triangles,
        "closed": np.array(mesh.closed),
        "model": item.model_matrix,
        "model_view": model_view,
        "projection": scene.camera.projection_matrix(size[0] / size[1]),
        "normal_matrix": np.linalg.inv(model_view[:3, :3]).T,
        "camera_pose": np.linalg.inv(view),
        "fov_y": np.array(scene.camera.fov_y),
        "near": np.array(scene.camera.near),
        "far": np.array(scene.camera.far),
        "background": np.array(scene.window.background[:3]),
        "ka": ka,
        "kd": np.array(material.diffuse),
        "ks": np.array(material.specular),
        "diffuse": np.array(material.diffuse),
        "shininess": np.array(material.shininess),
        "global_ambient": np.array(scene.lighting.global_ambient),
        "ambient_sum": ka * (np.array(scene.lighting.global_ambient)
                             + sum(np.array(li.ambient) for li in enabled)),  # fmt: skip
        "light_positions": np.array([lights.eye_geometry(li, view)[0][:3] for li in enabled]),
        "light_world_positions": world,
        "light_distances": np.linalg.norm(world - centre, axis=1),
        "light_ambients": np.array([li.ambient for li in enabled]),
        "light_diffuses": np.array([li.diffuse for li in enabled]),
        "light_diffuse": np.array([li.diffuse for li in enabled]),
        "light_speculars": np.array([li.specular for li in enabled]),
        "light_attenuations": np.array(
            [(li.attenuation.constant, li.attenuation.linear, li.attenuation.quadratic)
             for li in enabled]  # fmt: skip
        ),
    }


def node_arrays(scene: object, size: tuple[int, int]) -> dict[str, np.ndarray]:
    """`scene_arrays` of a scene graph whose nodes all draw one mesh (the nodes bench's),
    with each node's model-view (N, 4, 4) and normal matrix (N, 3, 3), eye space, for the
    moderngl peer's instanced draw."""
    arrays = scene_arrays(scene, size)
    view = scene.camera.view_matrix()
    model_views = np.array([view @ item.model_matrix for item in scene.draw_items()])
    arrays["instance_model_views"] = model_views
    arrays["instance_normal_matrices"] = np.linalg.inv(model_views[:, :3, :3]).transpose(0, 2, 1)
    return arrays


def available(peer: str, python: str) -> str | None:
    """None when `python` can import `peer`, else why not."""
    probe = subprocess.run([python, "-c", IMPORTS[peer]], capture_output=True, text=True)
    if probe.returncode != 0:
        return f"{peer} not importable by {python} (see the Makefile's .venv-{peer} target)"
    return None


def run(peer: str, python: str, scene: object, size: tuple[int, int], runs: int,
        arrays: dict[str, np.ndarray] | None = None) -> PeerRun | str:  # fmt: skip
    """`runs` frames of `scene` drawn and read back by `peer` in a child process of `python`
    (`arrays`: what it is given, `scene_arrays` of the scene unless said); a reason string
    when it failed."""
    with tempfile.TemporaryDirectory() as tmp:
        data, image = Path(tmp) / "scene.npz", Path(tmp) / "image.npy"
        np.savez(data, **(scene_arrays(scene, size) if arrays is None else arrays))
        command = [python, str(SCRIPTS[peer]), str(data), str(size[0]), str(size[1]),
                   str(runs), str(image)]  # fmt: skip
        out = subprocess.run(command, capture_output=True, text=True)
        if out.returncode != 0:
            return f"{peer} failed: {out.stderr.strip().splitlines()[-1:]}"
        d = json.loads(out.stdout.strip().splitlines()[-1])
        return PeerRun(d["samples"], np.load(image), d["gl_renderer"], d["version"])


def lit(ours: np.ndarray, theirs: np.ndarray) -> tuple[bool, float, float]:
    """Whether the peer's picture `theirs` is lit: (lit, its mean, ours), each the mean
    brightness (0..255) over the pixels eggscene drew (any channel above the background's
    black; with each light's ambient every egg pixel is)."""
    mask = ours.max(axis=2) > 0
    if not mask.any():
        return False, 0.0, 0.0
    mine, peer = float(ours[mask].mean()), float(theirs[mask].mean())
    return peer >= LIT_FRACTION * mine, peer, mine


def with_lights(text: str, count: int) -> str:
    """The scene text `text` (two_lights.yaml) with its lights replaced by `count` point
    lights: its own two first (one for count 1), then more of the same kind on the same
    orbits' radii, spread in azimuth and alternating in elevation. The ambient terms sum to
    two_lights' 0.2 and, past two lights, the colours are scaled by 2 / count, so that the
    picture stays lit but unsaturated (the cost does not depend on the values)."""
    head, _, _ = text.partition("\nlights:\n")
    own = [("[0, 0, 1]", 10, 45, 20), ("[1, 1, 0]", 12, 200, -10)]
    extra = [
        (("[1, 0, 0]", "[0, 1, 0]", "[1, 0, 1]", "[0, 1, 1]", "[1, 1, 1]", "[1, 0.5, 0]")[i % 6],
         10 + i % 3, (100 + 360 * i / max(count - 2, 1)) % 360, (30, -25, 5)[i % 3])
        for i in range(max(count - 2, 0))
    ]  # fmt: skip
    lines = ["", "lights:"]
    scale = min(1.0, 2 / count)
    ambient = 0.2 / count
    for i, (color, radius, azimuth, elevation) in enumerate((own + extra)[:count]):
        rgb = ", ".join(f"{float(c) * scale:g}" for c in color.strip("[]").split(","))
        lines += [
            f"  - name: light{i}",
            f"    color: [{rgb}]",
            f"    ambient: [{ambient:g}, {ambient:g}, {ambient:g}]",
            "    attenuation: {constant: 1, linear: 0.05, quadratic: 0.001}",
            f"    orbit: {{radius: {radius}, azimuth: {azimuth:g}, elevation: {elevation}}}",
        ]
    return re.sub(r"\n+$", "\n", head) + "\n".join(lines) + "\n"
