"""`eggscene explain SCENE --pixel X,Y`: why a pixel has its colour, term by term.

The CPU reference evaluates the formula where the rasteriser put the pixel
(`eggscene.cpu.explain`); the text reads as the formula with the numbers put in, one block per
light; `--json` gives the same numbers. The GPU's own pixel (drawn headless at the same size
and time) is printed beside it, with the difference in levels.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable

import numpy as np

from eggscene.commands.common import (
    accept_negative_numbers,
    add_scene_argument,
    finite_float,
    guarded_gl,
    inputs,
    load_or_report,
    output_image,
    parse_size,
    refuse_output,
)
from eggscene.commands.explain_plot import plot_available
from eggscene.files import Unwritable

PROG = "eggscene explain"

GpuImage = Callable[[object, tuple[int, int], float], np.ndarray]


def parse_pixel(text: str) -> tuple[int, int]:
    """`X,Y` -> (X, Y), image pixels from the top-left corner, for --pixel."""
    try:
        x, y = (int(part) for part in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected X,Y (image pixels from the top-left corner), e.g. 400,300, not {text!r}"
        ) from None
    if x < 0 or y < 0:
        raise argparse.ArgumentTypeError(f"pixel {x},{y}: X and Y are >= 0 (top-left origin)")
    return x, y


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_scene_argument(parser)
    accept_negative_numbers(parser)  # --time -1e308
    parser.add_argument(
        "--pixel", dest="pixels", action="append", required=True, type=parse_pixel,
        metavar="X,Y", help="a pixel of the image, top-left origin, as in the PNG `eggscene "
        "render` writes at the same size (repeatable)",
    )  # fmt: skip
    parser.add_argument(
        "--size", type=parse_size, metavar="WxH", help="image size (default: the window size)"
    )
    parser.add_argument(
        "--time", type=finite_float, default=0.0, metavar="T", help="animation time in seconds"
    )
    parser.add_argument("--json", action="store_true", help="print JSON, one object a pixel")
    parser.add_argument(
        "--no-gpu", action="store_true",
        help="do not draw the scene on the GPU to compare (no OpenGL needed)",
    )  # fmt: skip
    parser.add_argument(
        "--plot", type=output_image, metavar="OUT.png",
        help="also draw the GPU image with each pixel's N, V, L and R (or H) arrows "
        "(the exercise's Fig. 2; needs matplotlib)",
    )  # fmt: skip


def gpu_image(scene, size: tuple[int, int], time: float) -> np.ndarray:
    """The GPU's picture, (H, W, 3) uint8, top row first (`eggscene.render`)."""
    from eggscene.gl.headless import render

    return render(scene, size=size, time=time)


def run(args: argparse.Namespace, gpu: GpuImage | None = None) -> int:
    """Explain the pixels; `gpu` replaces `gpu_image` (tests without GL)."""
    if args.plot and not plot_available(PROG):  # before any work, not a traceback after it
        return 2
    scene = load_or_report(args.scene, args.overrides)
    if scene is None:
        return 1
    if args.plot and refuse_output(PROG, args.plot, scene, args.scene):
        return 2
    size = args.size or tuple(scene.window.size)
    width, height = size
    for x, y in args.pixels:
        if x >= width or y >= height:
            print(f"{PROG}: pixel {x},{y} is outside the {width}x{height} image (x 0..{width - 1}"
                  f", y 0..{height - 1}, from the top-left corner)", file=sys.stderr)  # fmt: skip
            return 2
    from eggscene.cpu.explain import explain

    explanations = explain(scene, list(args.pixels), size, args.time)
    image = None
    if not args.no_gpu or args.plot:
        image = _gpu(gpu or gpu_image, scene, size, args.time)
        if image is None:
            return 1
    gpu_pixels = [None if image is None else image[y, x] for x, y in args.pixels]
    if args.json:
        document = [to_json(e, scene, g) for e, g in zip(explanations, gpu_pixels, strict=True)]
        print(json.dumps(strict_json(document), indent=2, allow_nan=False))
    else:
        print("\n\n".join(to_text(e, scene, args.time, g)
                          for e, g in zip(explanations, gpu_pixels, strict=True)))  # fmt: skip
    if args.plot:
        from eggscene.commands.explain_plot import plot

        try:
            plot(image, scene, explanations, args.plot, inputs(scene, args.scene))
        except (OSError, ValueError, Unwritable) as error:
            print(f"{PROG}: cannot write {args.plot}: {error}", file=sys.stderr)
            return 1
        print(f"{args.plot}: {width}x{height}, {len(explanations)} pixel(s) marked",
              file=sys.stderr)  # fmt: skip
    return 0


def _gpu(draw: GpuImage, scene, size: tuple[int, int], time: float) -> np.ndarray | None:
    """The GPU image, or None after saying on stderr why it could not be drawn."""
    _, image = guarded_gl(PROG, lambda: draw(scene, size, time), " (--no-gpu explains without it)")
    return image


# --- the JSON form ----------------------------------------------------------------------------


def strict_json(value: object) -> object:
    """`value` with every non-finite number as null: JSON has no NaN or Infinity (Python's
    json writes them, and strict parsers refuse the document)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: strict_json(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [strict_json(v) for v in value]
    return value


def _list(a) -> list | None:
    return None if a is None else [float(v) for v in np.asarray(a, dtype=np.float64)]


def _light_json(part, model: str) -> dict:
    light = part.light
    a = light.attenuation
    return {
        "name": light.name,
        "type": light.type,
        "L": _list(part.to_light),
        "distance": part.distance,
        "attenuation": part.attenuation,
        "attenuation_coefficients": [a.constant, a.linear, a.quadratic],
        "spot": part.spot,
        "n_dot_l": part.n_dot_l,
        ("R" if model == "phong" else "H"): _list(part.reflected),
        ("r_dot_v" if model == "phong" else "n_dot_h"): part.s,
        "specular_factor": part.specular_factor,
        "ambient": _list(part.ambient),
        "diffuse": _list(part.diffuse),
        "specular": _list(part.specular),
    }


def _sample_json(sample, model: str) -> dict:
    return {
        "point": _list(sample.point),
        "normal": _list(sample.normal),
        "view": _list(sample.view),
        "lights": [_light_json(p, model) for p in sample.lights],
        "emission": _list(sample.emission),
        "global_ambient": _list(sample.global_ambient),
        "sum": _list(sample.unclamped),
        "clamped": _list(sample.clamped),
    }


def to_json(e, scene, gpu_pixel) -> dict:
    """One pixel's explanation as a JSON object (see the module's docstring)."""
    lighting = scene.lighting
    out: dict = {"pixel": list(e.pixel), "size": list(e.size), "object": e.object}
    if e.sample is None:
        out.update(point=None, normal=None, view=None, lights=[],
                   background=_list(e.background))  # fmt: skip
    else:
        out.update(
            shading=lighting.shading, model=lighting.model, viewer=lighting.viewer,
            front=e.front, interior=e.interior, edge_distance=e.edge_distance,
            weights=_list(e.weights), **_sample_json(e.sample, lighting.model),
        )  # fmt: skip
        if e.vertices:
            out["vertices"] = [
                {"weight": v.weight, **_sample_json(v, lighting.model)} for v in e.vertices
            ]
    out["color"] = _list(e.color)
    out["rgb8"] = [int(v) for v in e.rgb8]
    out["gpu_rgb8"] = None if gpu_pixel is None else [int(v) for v in gpu_pixel]
    out["difference"] = (
        None if gpu_pixel is None else [int(g) - int(r) for g, r in zip(gpu_pixel, e.rgb8,
                                                                       strict=True)]
    )  # fmt: skip
    return out


# --- the text form ----------------------------------------------------------------------------


def _n(x: float) -> str:
    return f"{x:.4g}"


def _v(a) -> str:
    return "(" + ", ".join(_n(float(v)) for v in np.asarray(a)) + ")"


# The window's panel (app.panel) prints its numbers with these, so that the two agree.
number, vector = _n, _v


def _light_text(part, material, lighting) -> list[str]:
    light = part.light
    model = lighting.model
    n = lighting.shininess(material)
    a = light.attenuation
    lines = [f"  light {light.name} ({light.type}): Ia = {_v(light.ambient)}, "
             f"Id = {_v(light.diffuse)}, Is = {_v(light.specular)}"]  # fmt: skip
    if part.distance is None:
        lines.append(f"    L = {_v(part.to_light)}  (towards the light, at infinity)")
        lines.append("    att = 1  (a directional light is not attenuated)")
    else:
        d = part.distance
        lines.append(f"    L = {_v(part.to_light)}  (unit, towards the light),  d = {_n(d)}")
        lines.append(f"    att = 1 / ({_n(a.constant)} + {_n(a.linear)}*{_n(d)} + "
                     f"{_n(a.quadratic)}*{_n(d)}^2) = {_n(part.attenuation)}")  # fmt: skip
    if light.type == "spot":
        lines.append(f"    spot = (-L.D)^{_n(light.spot.exponent)} inside the cone, 0 outside"
                     f" = {_n(part.spot)}")  # fmt: skip
    lines.append(f"    N.L = {_n(part.n_dot_l)}")
    if model == "phong":
        lines.append(f"    R = reflect(-L, N) = 2(N.L)N - L = {_v(part.reflected)},  "
                     f"R.V = {_n(part.s)}")  # fmt: skip
        label = "(R.V)^n"
    else:
        lines.append(f"    H = unit(L + V) = {_v(part.reflected)},  N.H = {_n(part.s)}")
        label = "(N.H)^n"
    if part.n_dot_l <= 0:
        lines.append(f"    {label} = 0  (N.L <= 0: the light is behind the surface)")
    else:
        lines.append(f"    {label} = max({_n(part.s)}, 0)^{_n(n)} = {_n(part.specular_factor)}")
    att = "*att" if lighting.attenuate_ambient else ""
    spot = "*spot" if light.type == "spot" else ""
    lines.append(f"    ambient  = ka*Ia{spot}{att} = {_v(part.ambient)}")
    lines.append(
        f"    diffuse  = att{spot}*kd*Id*max(N.L, 0) = {_n(part.attenuation)}"
        f"{'*' + _n(part.spot) if spot else ''}*{_v(material.diffuse)}*"
        f"{_v(light.diffuse)}*{_n(max(part.n_dot_l, 0.0))} = {_v(part.diffuse)}"
    )
    lines.append(f"    specular = att{spot}*ks*Is*{label} = "
                 f"{_n(part.attenuation)}{'*' + _n(part.spot) if spot else ''}*"
                 f"{_v(material.specular)}*{_v(light.specular)}*{_n(part.specular_factor)} = "
                 f"{_v(part.specular)}")  # fmt: skip
    return lines


def _sample_text(sample, material, lighting, normal_says: str) -> list[str]:
    lines = [
        f"  P = {_v(sample.point)}  "
        + ("the triangle's centroid" if lighting.shading == "flat" else "the surface point")
        + ", world space",
        f"  N = {_v(sample.normal)}  {normal_says}",
        f"  V = {_v(sample.view)}  unit, towards the eye"
        + (" (the view axis: infinite viewer)" if lighting.viewer == "infinite" else ""),
    ]
    for part in sample.lights:
        lines += _light_text(part, material, lighting)
    if not sample.lights:
        lines.append("  no enabled light")
    lines.append(f"  emission ke = {_v(sample.emission)}")
    lines.append(f"  global ambient ka*Ga = {_v(material.ambient)}*{_v(lighting.global_ambient)}"
                 f" = {_v(sample.global_ambient)}")  # fmt: skip
    lines.append(f"  I = ke + ka*Ga + sum of the lights' terms = {_v(sample.unclamped)}")
    lines.append(f"  clamped to [0, 1]: {_v(sample.clamped)}")
    return lines


NORMAL_SAYS = {
    "phong": "unit normal: the vertex normals interpolated and renormalised (phong shading)",
    "flat": "unit face normal; flat shading lights the triangle once, at its centroid P",
    "gouraud": "unit normal at the pixel (for reference: gouraud lights the vertices)",
}


def to_text(e, scene, time: float, gpu_pixel) -> str:
    """One pixel's explanation as the formula with the numbers put in."""
    width, height = e.size
    x, y = e.pixel
    head = f"pixel {x},{y} of {width}x{height} at t = {_n(time)}"
    gpu = "" if gpu_pixel is None else f"GPU pixel: {tuple(int(v) for v in gpu_pixel)}"
    if e.sample is None:
        lines = [f"{head}: the background {_v(e.background)}, 8-bit {tuple(e.rgb8.tolist())}"]
        return "\n".join(lines + ([f"  {gpu}"] if gpu else []))
    lighting = scene.lighting
    m = e.material
    side = "front face" if e.front else "back face (lit with -N and the back material)"
    where = "interior" if e.interior else "near a silhouette (rasterisers may differ)"
    lines = [
        f"{head}: {e.object}, {side}, {where}",
        f"  shading {lighting.shading}, model {lighting.model}, viewer {lighting.viewer}; "
        f"I = ke + ka*Ga + sum over lights [ambient + diffuse + specular]",
        f"  material: ka = {_v(m.ambient)}, kd = {_v(m.diffuse)}, ks = {_v(m.specular)}, "
        f"n = {_n(lighting.shininess(m))}, ke = {_v(m.emission)}",
    ]
    if e.vertices:
        for i, vertex in enumerate(e.vertices):
            lines.append(f" vertex {i + 1} of the triangle, weight {_n(vertex.weight)}:")
            lines += ["  " + line for line in _sample_text(vertex, m, lighting,
                                                           "unit vertex normal")]  # fmt: skip
        mix = " + ".join(f"{_n(v.weight)}*{_v(v.clamped)}" for v in e.vertices)
        lines.append(f"  gouraud: the clamped vertex colours interpolated at the pixel, "
                     f"I = {mix} = {_v(e.color)}")  # fmt: skip
    else:
        lines += _sample_text(e.sample, m, lighting, NORMAL_SAYS[lighting.shading])
    lines.append(f"  8-bit: round(255*I) = {tuple(e.rgb8.tolist())}")
    if gpu_pixel is not None:
        diff = tuple(int(g) - int(r) for g, r in zip(gpu_pixel, e.rgb8, strict=True))
        lines.append(f"  {gpu}, GPU - formula = {diff} levels")
    return "\n".join(lines)
