"""Draw a scene through OpenGL 1.x fixed-function lighting: what the exercise's C program showed.

A test helper, not part of the package. `render_fixed_function` packs the scene (meshes already
built, matrices composed, lights in world space) into an ``.npz`` file and runs this file as a
script in a subprocess, which:

- opens a compatibility-profile context with PyOpenGL on EGL (Mesa's surfaceless platform,
  ``eglBindAPI(EGL_OPENGL_API)``), so it never meets pyglet's context in the test process;
- draws into an RGBA8 framebuffer object (a default pbuffer may be RGB565);
- sets the lights with glLightfv while the view matrix is loaded (world-space lights, as the
  exercise does: GL_POSITION with w = 0 for a directional light, GL_SPOT_DIRECTION /
  GL_SPOT_CUTOFF / GL_SPOT_EXPONENT for a spot), the material with glMaterialfv (GL_FRONT and
  GL_BACK, the node's back_material), the light model with glLightModel (global ambient,
  local or infinite viewer, GL_LIGHT_MODEL_TWO_SIDE), glShadeModel(GL_SMOOTH), and
  glFrontFace(GL_CW) for a mirrored node, as the renderer does;
- draws each mesh with client vertex arrays (glVertexPointer / glNormalPointer), the same
  triangles the other renderers draw;
- writes glReadPixels' RGB bytes, top row first, to an ``.npy`` file.

Fixed-function OpenGL can only draw what OpenGL 1.x computes: Blinn-Phong specular, per-vertex
(Gouraud) shading, attenuated light ambient, shininess in [0, 128]. Scenes that ask for
anything else are refused with `ValueError` rather than drawn differently.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from eggscene.geometry.mesh import Mesh
from eggscene.scene import MAX_LIGHTS, Scene, Shape

# Exit status of the child when no compatibility context can be made (a skip, not a failure).
EXIT_NO_CONTEXT = 3


class FixedFunctionUnavailable(RuntimeError):
    """No OpenGL compatibility-profile context could be created on this machine."""


def render_fixed_function(
    scene: Scene,
    size: tuple[int, int] | None = None,
    time: float = 0.0,
    *,
    meshes: Mapping[Shape, Mesh] | None = None,
    timeout: float = 120.0,
) -> np.ndarray:
    """Draw `scene` with fixed-function OpenGL lighting in a subprocess.

    Parameters
    ----------
    scene : a scene whose lighting fixed-function OpenGL can express (see the module notes)
    size : (width, height) in pixels; default ``scene.window.size``
    time : animation time in seconds
    meshes : meshes to draw instead of building the scene's shapes (float32 by default,
        as the GPU renderer builds them)
    timeout : seconds before the child is abandoned

    Returns
    -------
    (H, W, 3) uint8 RGB, top row first

    Raises
    ------
    ValueError
        The scene asks for lighting OpenGL 1.x cannot compute.
    FixedFunctionUnavailable
        No compatibility-profile EGL context is available.
    """
    width, height = size if size is not None else scene.window.size
    (image,) = render_fixed_function_many(
        [scene], (width, height), [time], meshes=meshes, timeout=timeout
    )
    return image


def render_fixed_function_many(
    scenes: list[Scene],
    size: tuple[int, int],
    times: list[float] | None = None,
    *,
    meshes: Mapping[Shape, Mesh] | None = None,
    timeout: float = 120.0,
) -> list[np.ndarray]:
    """`render_fixed_function` for many scenes in one child and one context (a property test
    draws hundreds): a list of (H, W, 3) uint8 images, in order."""
    times = list(times) if times is not None else [0.0] * len(scenes)
    with tempfile.TemporaryDirectory(prefix="eggscene-ff-") as tmp:
        args = []
        for i, (scene, time) in enumerate(zip(scenes, times, strict=True)):
            req_path, out_path = Path(tmp) / f"request{i}.npz", Path(tmp) / f"image{i}.npy"
            np.savez(req_path, **pack_scene(scene, size, time, meshes=meshes))
            args += [str(req_path), str(out_path)]
        env = dict(os.environ, PYOPENGL_PLATFORM="egl")
        proc = subprocess.run(
            [sys.executable, str(Path(__file__).resolve()), *args],
            env=env,
            capture_output=True,
            text=True,
            timeout=timeout,
        )
        if proc.returncode == EXIT_NO_CONTEXT:
            raise FixedFunctionUnavailable(proc.stderr.strip().splitlines()[-1])
        if proc.returncode != 0:
            raise RuntimeError(f"fixed-function child failed ({proc.returncode}):\n{proc.stderr}")
        return [np.load(path) for path in args[1::2]]


def pack_scene(
    scene: Scene,
    size: tuple[int, int],
    time: float = 0.0,
    *,
    meshes: Mapping[Shape, Mesh] | None = None,
) -> dict[str, np.ndarray]:
    """The flat arrays the child draws from: everything composed, nothing left to interpret."""
    lighting = scene.lighting
    problems = []
    if lighting.model != "blinn":
        problems.append(f"model {lighting.model!r} (OpenGL 1.x computes blinn)")
    if lighting.shading != "gouraud":
        problems.append(f"shading {lighting.shading!r} (glShadeModel(GL_SMOOTH) is gouraud)")
    lights = scene.enabled_lights
    if not lighting.attenuate_ambient and any(
        any(c > 0 for c in light.ambient) and not light.attenuation.is_none for light in lights
    ):
        problems.append("unattenuated light ambient (OpenGL attenuates it)")
    if len(lights) > MAX_LIGHTS:
        problems.append(f"{len(lights)} lights (at most {MAX_LIGHTS})")
    items = scene.draw_items(time)
    for item in items:
        n = lighting.shininess(item.node.material)
        if not 0 <= n <= 128:
            problems.append(f"{item.node.name}: shininess {n} outside OpenGL's [0, 128]")
    if problems:
        raise ValueError("fixed-function OpenGL cannot draw this scene: " + "; ".join(problems))

    width, height = size
    camera = scene.camera
    out: dict[str, np.ndarray] = {
        "size": np.array([width, height]),
        "background": np.asarray(scene.window.background, dtype=np.float32),
        "view": camera.view_matrix(),
        "projection": camera.projection_matrix(width / height),
        "global_ambient": np.asarray(lighting.global_ambient, dtype=np.float32),
        "local_viewer": np.array(lighting.viewer == "local"),
        "two_sided": np.array(lighting.two_sided),
        "light_count": np.array(len(lights)),
        "item_count": np.array(len(items)),
    }
    for i, light in enumerate(lights):
        a = light.attenuation
        # world space, as GL_POSITION: w = 0 for a directional light, towards it
        if light.type == "directional":
            out[f"light{i}_position"] = np.append(-light.travel_direction(), 0.0)
        else:
            out[f"light{i}_position"] = np.append(light.world_position(), 1.0)
        if light.type == "spot":
            out[f"light{i}_spot_direction"] = light.travel_direction()  # world space
            out[f"light{i}_spot_cutoff"] = np.array(np.degrees(light.spot.cutoff))
            out[f"light{i}_spot_exponent"] = np.array(light.spot.exponent)
        out[f"light{i}_ambient"] = np.asarray(light.ambient, dtype=np.float32)
        out[f"light{i}_diffuse"] = np.asarray(light.diffuse, dtype=np.float32)
        out[f"light{i}_specular"] = np.asarray(light.specular, dtype=np.float32)
        out[f"light{i}_attenuation"] = np.array([a.constant, a.linear, a.quadratic])

    built: dict[Shape, Mesh] = dict(meshes or {})
    for i, item in enumerate(items):
        shape, material = item.node.shape, item.node.material
        back = item.node.back_material or material
        if shape not in built:
            from eggscene import geometry

            built[shape] = geometry.build(shape)
        mesh = built[shape]
        out[f"item{i}_model"] = item.model_matrix
        out[f"item{i}_positions"] = np.ascontiguousarray(mesh.positions, dtype=np.float32)
        out[f"item{i}_normals"] = np.ascontiguousarray(mesh.normals, dtype=np.float32)
        out[f"item{i}_triangles"] = np.ascontiguousarray(mesh.triangles, dtype=np.uint32)
        for key in ("ambient", "diffuse", "specular", "emission"):
            out[f"item{i}_{key}"] = np.asarray(getattr(material, key), dtype=np.float32)
            out[f"item{i}_back_{key}"] = np.asarray(getattr(back, key), dtype=np.float32)
        out[f"item{i}_shininess"] = np.array(lighting.shininess(material))
        out[f"item{i}_back_shininess"] = np.array(lighting.shininess(back))
        n = lighting.shininess(back)
        if not 0 <= n <= 128:
            raise ValueError(f"{item.node.name}: back shininess {n} outside OpenGL's [0, 128]")
    return out


# ---------------------------------------------------------------------------------------------
# The child: everything below runs only in the subprocess, where OpenGL is imported.


def _rgba(rgb: np.ndarray) -> tuple[float, float, float, float]:
    return (*(float(c) for c in rgb), 1.0)


def _make_context(width: int, height: int) -> None:
    """Bind a compatibility-profile context on Mesa's surfaceless EGL platform."""
    import ctypes

    from OpenGL import EGL
    from OpenGL.EGL.EXT.platform_base import eglGetPlatformDisplayEXT

    egl_platform_surfaceless_mesa = 0x31DD
    try:
        display = eglGetPlatformDisplayEXT(
            egl_platform_surfaceless_mesa, EGL.EGL_DEFAULT_DISPLAY, None
        )
        major, minor = EGL.EGLint(), EGL.EGLint()
        if not EGL.eglInitialize(display, ctypes.pointer(major), ctypes.pointer(minor)):
            raise RuntimeError("eglInitialize failed")
        # The surfaceless platform has no window configs (the default surface type).
        attribs = (EGL.EGLint * 5)(
            EGL.EGL_SURFACE_TYPE,
            EGL.EGL_PBUFFER_BIT,
            EGL.EGL_RENDERABLE_TYPE,
            EGL.EGL_OPENGL_BIT,
            EGL.EGL_NONE,
        )
        config, count = EGL.EGLConfig(), EGL.EGLint()
        EGL.eglChooseConfig(display, attribs, ctypes.pointer(config), 1, ctypes.pointer(count))
        if count.value < 1:
            raise RuntimeError("no EGL config renders desktop OpenGL")
        if not EGL.eglBindAPI(EGL.EGL_OPENGL_API):
            raise RuntimeError("eglBindAPI(EGL_OPENGL_API) failed")
        # 2.1 has no profiles, so Mesa answers with its compatibility profile.
        ctx_attribs = (EGL.EGLint * 5)(
            EGL.EGL_CONTEXT_MAJOR_VERSION, 2, EGL.EGL_CONTEXT_MINOR_VERSION, 1, EGL.EGL_NONE
        )
        context = EGL.eglCreateContext(display, config, EGL.EGL_NO_CONTEXT, ctx_attribs)
        if not context or not EGL.eglMakeCurrent(
            display, EGL.EGL_NO_SURFACE, EGL.EGL_NO_SURFACE, context
        ):
            raise RuntimeError("no surfaceless desktop OpenGL context")
    except Exception as exc:  # any EGL failure means: this machine cannot run the check
        print(f"no fixed-function OpenGL context: {exc}", file=sys.stderr)
        sys.exit(EXIT_NO_CONTEXT)


def _draw(req: Mapping[str, np.ndarray]) -> np.ndarray:
    from OpenGL import GL

    width, height = (int(v) for v in req["size"])

    fbo = GL.glGenFramebuffers(1)
    GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, fbo)
    color_rb, depth_rb = GL.glGenRenderbuffers(2)
    for rb, fmt, attachment in (
        (color_rb, GL.GL_RGBA8, GL.GL_COLOR_ATTACHMENT0),
        (depth_rb, GL.GL_DEPTH_COMPONENT24, GL.GL_DEPTH_ATTACHMENT),
    ):
        GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, rb)
        GL.glRenderbufferStorage(GL.GL_RENDERBUFFER, fmt, width, height)
        GL.glFramebufferRenderbuffer(GL.GL_FRAMEBUFFER, attachment, GL.GL_RENDERBUFFER, rb)
    status = GL.glCheckFramebufferStatus(GL.GL_FRAMEBUFFER)
    if status != GL.GL_FRAMEBUFFER_COMPLETE:
        raise RuntimeError(f"framebuffer incomplete: 0x{status:x}")

    GL.glViewport(0, 0, width, height)
    GL.glClearColor(*_rgba(req["background"]))
    GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
    GL.glEnable(GL.GL_DEPTH_TEST)
    GL.glDepthFunc(GL.GL_LESS)
    GL.glShadeModel(GL.GL_SMOOTH)
    GL.glEnable(GL.GL_LIGHTING)
    # The formula takes N as a unit vector; without this a scaled node would light differently.
    GL.glEnable(GL.GL_NORMALIZE)
    GL.glLightModelfv(GL.GL_LIGHT_MODEL_AMBIENT, _rgba(req["global_ambient"]))
    GL.glLightModeli(GL.GL_LIGHT_MODEL_LOCAL_VIEWER, int(bool(req["local_viewer"])))
    GL.glLightModeli(GL.GL_LIGHT_MODEL_TWO_SIDE, int(bool(req["two_sided"])))

    GL.glMatrixMode(GL.GL_PROJECTION)
    GL.glLoadMatrixd(np.ascontiguousarray(req["projection"].T))  # GL wants column-major
    GL.glMatrixMode(GL.GL_MODELVIEW)
    view = req["view"]
    GL.glLoadMatrixd(np.ascontiguousarray(view.T))
    for i in range(int(req["light_count"])):
        light = GL.GL_LIGHT0 + i
        # Transformed by the modelview now loaded: the position is in world space.
        GL.glLightfv(light, GL.GL_POSITION, tuple(float(c) for c in req[f"light{i}_position"]))
        for key, name in (
            ("ambient", GL.GL_AMBIENT),
            ("diffuse", GL.GL_DIFFUSE),
            ("specular", GL.GL_SPECULAR),
        ):
            GL.glLightfv(light, name, _rgba(req[f"light{i}_{key}"]))
        c, lin, q = (float(v) for v in req[f"light{i}_attenuation"])
        GL.glLightf(light, GL.GL_CONSTANT_ATTENUATION, c)
        GL.glLightf(light, GL.GL_LINEAR_ATTENUATION, lin)
        GL.glLightf(light, GL.GL_QUADRATIC_ATTENUATION, q)
        if f"light{i}_spot_direction" in req:  # world space, moved by the view as loaded
            direction = tuple(float(c) for c in req[f"light{i}_spot_direction"])
            GL.glLightfv(light, GL.GL_SPOT_DIRECTION, direction)
            GL.glLightf(light, GL.GL_SPOT_CUTOFF, float(req[f"light{i}_spot_cutoff"]))
            GL.glLightf(light, GL.GL_SPOT_EXPONENT, float(req[f"light{i}_spot_exponent"]))
        else:
            GL.glLightf(light, GL.GL_SPOT_CUTOFF, 180.0)
            GL.glLightf(light, GL.GL_SPOT_EXPONENT, 0.0)
        GL.glEnable(light)

    GL.glEnableClientState(GL.GL_VERTEX_ARRAY)
    GL.glEnableClientState(GL.GL_NORMAL_ARRAY)
    for i in range(int(req["item_count"])):
        model_view = view @ req[f"item{i}_model"]
        GL.glLoadMatrixd(np.ascontiguousarray(model_view.T))
        # A mirroring transform winds the outside clockwise on screen: front as the renderer.
        GL.glFrontFace(GL.GL_CW if np.linalg.det(model_view[:3, :3]) < 0 else GL.GL_CCW)
        for face, prefix in ((GL.GL_FRONT, ""), (GL.GL_BACK, "back_")):
            for key, name in (
                ("ambient", GL.GL_AMBIENT),
                ("diffuse", GL.GL_DIFFUSE),
                ("specular", GL.GL_SPECULAR),
                ("emission", GL.GL_EMISSION),
            ):
                GL.glMaterialfv(face, name, _rgba(req[f"item{i}_{prefix}{key}"]))
            GL.glMaterialf(face, GL.GL_SHININESS, float(req[f"item{i}_{prefix}shininess"]))
        positions = np.ascontiguousarray(req[f"item{i}_positions"], dtype=np.float32)
        normals = np.ascontiguousarray(req[f"item{i}_normals"], dtype=np.float32)
        triangles = np.ascontiguousarray(req[f"item{i}_triangles"], dtype=np.uint32)
        GL.glVertexPointer(3, GL.GL_FLOAT, 0, positions)
        GL.glNormalPointer(GL.GL_FLOAT, 0, normals)
        GL.glDrawElements(GL.GL_TRIANGLES, triangles.size, GL.GL_UNSIGNED_INT, triangles)
    GL.glFinish()
    error = GL.glGetError()
    if error != GL.GL_NO_ERROR:
        raise RuntimeError(f"OpenGL error 0x{error:x}")

    GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
    data = GL.glReadPixels(0, 0, width, height, GL.GL_RGB, GL.GL_UNSIGNED_BYTE)
    image = np.frombuffer(data, dtype=np.uint8).reshape(height, width, 3)
    GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, 0)
    GL.glDeleteRenderbuffers(2, [color_rb, depth_rb])
    GL.glDeleteFramebuffers(1, [fbo])
    for i in range(int(req["light_count"])):  # the next request starts from GL's defaults
        GL.glDisable(GL.GL_LIGHT0 + i)
    return image[::-1].copy()  # glReadPixels starts at the bottom row


def _main(argv: list[str]) -> int:
    """argv: request.npz image.npy pairs, drawn in one context."""
    _make_context(1, 1)
    for request_path, out_path in zip(argv[::2], argv[1::2], strict=True):
        with np.load(request_path) as req:
            image = _draw(dict(req))
        np.save(out_path, image)
    return 0


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))
