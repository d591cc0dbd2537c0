"""The practical limit on this machine: a minimal Phong renderer in moderngl on a standalone
EGL context, drawing a scene exported by `tools.peers` (run by the interpreter that has
moderngl; it never imports eggscene).

    python moderngl_peer.py SCENE.npz WIDTH HEIGHT RUNS IMAGE.npy

With `instance_model_views` in SCENE.npz (a scene graph's N nodes of one mesh, `node_arrays`),
the mesh is drawn once per node in one instanced draw, each instance with its own model-view
and normal matrices as per-instance attributes: what a game engine does with such a graph.

The exercise's formula (SCENE_FORMAT.md) for point lights with attenuation, per fragment,
with none of eggscene's guards (normalize and pow as GLSL has them, no caps); the same mesh,
lights, back-face culling, depth test, RGBA8 target and RGB read-back as eggscene's headless
frame. Prints one JSON line: the frame times in seconds ("samples") and the GL renderer;
writes the last frame, (H, W, 3) uint8, top row first, to IMAGE.npy.
"""

import json
import sys
import time

import moderngl
import numpy as np

VERTEX = """
#version 330 core
layout(location = 0) in vec3 a_position;  // object space
layout(location = 1) in vec3 a_normal;    // object space
uniform mat4 u_model_view;
uniform mat4 u_projection;
uniform mat3 u_normal_matrix;
out vec3 v_position;  // eye space
out vec3 v_normal;    // eye space
void main()
{
    vec4 p = u_model_view * vec4(a_position, 1.0);
    v_position = p.xyz;
    v_normal = u_normal_matrix * a_normal;
    gl_Position = u_projection * p;
}
"""

FRAGMENT = """
#version 330 core
#define NUM_LIGHTS %d
in vec3 v_position;
in vec3 v_normal;
uniform vec3 u_ka, u_kd, u_ks, u_global_ambient;
uniform float u_shininess;
uniform vec3 u_light_position[NUM_LIGHTS];     // eye space
uniform vec3 u_light_ambient[NUM_LIGHTS];
uniform vec3 u_light_diffuse[NUM_LIGHTS];
uniform vec3 u_light_specular[NUM_LIGHTS];
uniform vec3 u_light_attenuation[NUM_LIGHTS];  // constant, linear, quadratic
out vec4 frag_color;
void main()
{
    vec3 n = normalize(v_normal);
    vec3 v = normalize(-v_position);
    vec3 color = u_ka * u_global_ambient;
    for (int i = 0; i < NUM_LIGHTS; ++i) {
        vec3 to_light = u_light_position[i] - v_position;
        float d = length(to_light);
        vec3 l = to_light / d;
        vec3 k = u_light_attenuation[i];
        float att = 1.0 / (k.x + k.y * d + k.z * d * d);
        color += u_ka * u_light_ambient[i];
        float n_dot_l = dot(n, l);
        if (n_dot_l > 0.0) {
            float s = max(dot(reflect(-l, n), v), 0.0);
            color += att * (u_kd * u_light_diffuse[i] * n_dot_l
                            + u_ks * u_light_specular[i] * pow(s, u_shininess));
        }
    }
    frag_color = vec4(clamp(color, 0.0, 1.0), 1.0);
}
"""


INSTANCED_VERTEX = """
#version 330 core
layout(location = 0) in vec3 a_position;  // object space
layout(location = 1) in vec3 a_normal;    // object space
layout(location = 2) in mat4 a_model_view;     // per instance: object -> eye space
layout(location = 6) in mat3 a_normal_matrix;  // per instance
uniform mat4 u_projection;
out vec3 v_position;  // eye space
out vec3 v_normal;    // eye space
void main()
{
    vec4 p = a_model_view * vec4(a_position, 1.0);
    v_position = p.xyz;
    v_normal = a_normal_matrix * a_normal;
    gl_Position = u_projection * p;
}
"""


def _matrix(m: np.ndarray) -> bytes:
    return np.ascontiguousarray(np.asarray(m, dtype="f4").T).tobytes()  # column-major


def main() -> None:
    data = np.load(sys.argv[1])
    w, h, runs, image_path = int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
    ctx = moderngl.create_standalone_context(backend="egl")
    count = len(data["light_positions"])
    instanced = "instance_model_views" in data.files
    program = ctx.program(vertex_shader=INSTANCED_VERTEX if instanced else VERTEX,
                          fragment_shader=FRAGMENT % count)  # fmt: skip
    program["u_projection"].write(_matrix(data["projection"]))
    if not instanced:
        program["u_model_view"].write(_matrix(data["model_view"]))
        program["u_normal_matrix"].write(_matrix(data["normal_matrix"]))
    for name in ("ka", "kd", "ks", "global_ambient"):
        program[f"u_{name}"].value = tuple(float(x) for x in data[name])
    program["u_shininess"].value = float(data["shininess"])
    for name in ("position", "ambient", "diffuse", "specular", "attenuation"):
        program[f"u_light_{name}"].write(np.asarray(data[f"light_{name}s"], dtype="f4").tobytes())
    vertices = np.hstack([data["positions"], data["normals"]]).astype("f4")
    vbo = ctx.buffer(vertices.tobytes())
    ibo = ctx.buffer(np.asarray(data["triangles"], dtype="u4").tobytes())
    layout = [(vbo, "3f 3f", "a_position", "a_normal")]
    instances = 1
    if instanced:  # column-major per instance, as GLSL reads a matrix attribute
        model_views = np.asarray(data["instance_model_views"], dtype="f4").transpose(0, 2, 1)
        normals = np.asarray(data["instance_normal_matrices"], dtype="f4").transpose(0, 2, 1)
        instances = len(model_views)
        per_instance = np.hstack([model_views.reshape(instances, 16),
                                  normals.reshape(instances, 9)])  # fmt: skip
        layout.append((ctx.buffer(np.ascontiguousarray(per_instance).tobytes()), "16f 9f/i",
                       "a_model_view", "a_normal_matrix"))  # fmt: skip
    vao = ctx.vertex_array(program, layout, ibo, 4)
    fbo = ctx.framebuffer(ctx.renderbuffer((w, h), 4), ctx.depth_renderbuffer((w, h)))
    ctx.enable(moderngl.DEPTH_TEST)
    if bool(data["closed"]):
        ctx.enable(moderngl.CULL_FACE)  # back faces, counter-clockwise front, as eggscene
    background = tuple(float(x) for x in data["background"])
    pixels = bytearray(w * h * 3)

    def frame() -> np.ndarray:
        fbo.use()
        fbo.clear(*background, 1.0, depth=1.0)
        vao.render(moderngl.TRIANGLES, instances=instances)
        fbo.read_into(pixels, components=3, alignment=1)
        return np.frombuffer(pixels, dtype=np.uint8).reshape(h, w, 3)[::-1].copy()

    for _ in range(3):
        frame()
    samples = []
    for _ in range(runs):
        start = time.perf_counter()
        image = frame()
        samples.append(time.perf_counter() - start)
    np.save(image_path, image)
    print(json.dumps({"samples": samples, "gl_renderer": ctx.info["GL_RENDERER"],
                      "version": moderngl.__version__}))  # fmt: skip


if __name__ == "__main__":
    main()
