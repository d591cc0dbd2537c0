"""pyrender's OffscreenRenderer drawing a scene exported by `tools.peers` (run by the
interpreter that has pyrender; it never imports eggscene).

    python pyrender_peer.py SCENE.npz WIDTH HEIGHT RUNS IMAGE.npy

Prints one JSON line: the frame times in seconds ("samples") and the GL renderer; writes the
last frame, (H, W, 3) uint8, to IMAGE.npy.
"""

import json
import os
import sys
import time

os.environ["PYOPENGL_PLATFORM"] = "egl"

import numpy as np  # noqa: E402
import pyrender  # noqa: E402
import trimesh  # noqa: E402


def main() -> None:
    data = np.load(sys.argv[1])
    w, h, runs, image_path = int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
    # Cull back faces exactly where eggscene does (closed meshes), so neither draws more.
    cull = bool(data["closed"])
    flags = pyrender.RenderFlags.NONE if cull else pyrender.RenderFlags.SKIP_CULL_FACES
    mesh = trimesh.Trimesh(data["positions"], data["triangles"],
                           vertex_normals=data["normals"], process=False)  # fmt: skip
    # Floats: pyrender divides integer colours by 255 (utils.format_color_vector). Not metallic:
    # its default metallicFactor 1.0 removes the diffuse term, and the egg would be black.
    material = pyrender.MetallicRoughnessMaterial(
        baseColorFactor=[float(x) for x in data["diffuse"]] + [1.0],
        metallicFactor=0.0,
        roughnessFactor=0.5,
    )
    scene = pyrender.Scene(ambient_light=[float(x) for x in data["ambient_sum"]],
                           bg_color=[float(x) for x in data["background"]] + [1.0])  # fmt: skip
    scene.add(pyrender.Mesh.from_trimesh(mesh, material=material, smooth=True),
              pose=data["model"])  # fmt: skip
    scene.add(pyrender.PerspectiveCamera(yfov=float(data["fov_y"]), aspectRatio=w / h,
                                         znear=float(data["near"]), zfar=float(data["far"])),
              pose=data["camera_pose"])  # fmt: skip
    for position, color, distance in zip(data["light_world_positions"], data["light_diffuse"],
                                         data["light_distances"], strict=True):  # fmt: skip
        pose = np.eye(4)
        pose[:3, 3] = position
        # intensity / d^2 = 1 at the light's distance from the object's centre
        scene.add(pyrender.PointLight(color=[float(c) for c in color],
                                      intensity=float(distance) ** 2), pose=pose)  # fmt: skip
    renderer = pyrender.OffscreenRenderer(w, h)
    for _ in range(3):
        renderer.render(scene, flags=flags)
    samples = []
    for _ in range(runs):
        start = time.perf_counter()
        color, _depth = renderer.render(scene, flags=flags)
        samples.append(time.perf_counter() - start)
    np.save(image_path, np.ascontiguousarray(color[:, :, :3]))
    from OpenGL import GL

    renderer_name = GL.glGetString(GL.GL_RENDERER).decode()
    print(json.dumps({"samples": samples, "gl_renderer": renderer_name,
                      "version": pyrender.__version__}))  # fmt: skip
    renderer.delete()


if __name__ == "__main__":
    main()
