"""`eggscene explain SCENE --pixel X,Y`: why a pixel has its colour, term by term.

The CPU reference evaluates the formula where the rasteriser put the pixel
(`eggscene.cpu.explain`); the text reads as the formula with the numbers put in, one block per
light; `--json` gives the same numbers. The GPU's own pixel (drawn headless at the same size
and time) is printed beside it, with the difference in levels.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from collections.abc import Callable
from pathlib import Path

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
    strict_json,
)
from eggscene.commands.compare import add_compare_argument, differing, load_sides
from eggscene.commands.explain_plot import plot_available
from eggscene.cpu.explain import explain, number, vector
from eggscene.cpu.formula import TERMS, UNLIT
from eggscene.files import Unwritable
from eggscene.scene.formula import attenuation
from eggscene.shading import lights as light_table
from eggscene.shading import materials as material_table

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
    add_compare_argument(parser)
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
    compare = getattr(args, "compare", [])
    if compare and args.plot:
        print(f"{PROG}: --plot draws one side; leave out --compare or --plot", file=sys.stderr)
        return 2
    sides = load_sides(args.scene, args.overrides, compare) if compare else None
    scene = load_or_report(args.scene, args.overrides) if not compare else (
        None if sides is None else sides[0])  # fmt: skip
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
    if sides is not None:
        return _compared(args, sides, size, gpu or gpu_image)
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


def _compared(args: argparse.Namespace, sides: tuple, size: tuple[int, int],
              draw: GpuImage) -> int:  # fmt: skip
    """`--compare`: each pixel explained on both sides, and the terms that differ."""
    documents, texts = [], []
    for x, y in args.pixels:
        out, text = {}, []
        for name, scene in zip(("left", "right"), sides, strict=True):
            e = explain(scene, [(x, y)], size, args.time)[0]
            pixel = None
            if not args.no_gpu:
                image = _gpu(draw, scene, size, args.time)
                if image is None:
                    return 1
                pixel = image[y, x]
            out[name] = to_json(e, scene, pixel)
            text.append(to_text(e, scene, args.time, pixel))
        gpu_only = {"gpu_rgb8", "difference"}
        differ = differing({k: v for k, v in out["left"].items() if k not in gpu_only},
                           {k: v for k, v in out["right"].items() if k not in gpu_only})
        documents.append({"pixel": [x, y], "compare": list(args.compare), **out,
                          "differ": differ})  # fmt: skip
        with_ = ", ".join(args.compare)
        texts.append(f"left, the scene:\n{text[0]}\n\nright, with {with_}:\n{text[1]}\n\n"
                     f"differ: {', '.join(differ) if differ else 'nothing'}")
    if args.json:
        print(json.dumps(strict_json(documents), indent=2, allow_nan=False))
    else:
        print("\n\n".join(texts))
    return 0


def _gpu(draw: GpuImage, scene, size: tuple[int, int], time: float) -> np.ndarray | None:
    """The GPU image, or None after saying on stderr why it could not be drawn."""
    _, image = guarded_gl(PROG, lambda: draw(scene, size, time), " (--no-gpu explains without it)")
    return image


# --- the JSON form ----------------------------------------------------------------------------


def _list(a) -> list | None:
    return None if a is None else [float(v) for v in np.asarray(a, dtype=np.float64)]


def _json(term, value) -> object:
    """A term's value as JSON: a list for a vector or a colour, else the number (or None)."""
    return value if term.kind == "scalar" else _list(value)


def _coefficients(light, show: Callable[[float], object]) -> dict:
    """The light's attenuation coefficients by their field names, each through `show`."""
    a = light.attenuation
    return {f.name: show(getattr(a, f.name)) for f in dataclasses.fields(a)}


def _light_json(part, model: str) -> dict:
    light = part.light
    return {
        "name": light.name,
        "type": light.type,
        "attenuation_coefficients": _coefficients(light, float),
        **{t.key_for(model): _json(t, getattr(part, t.name)) for t in TERMS},
    }


def _sample_json(sample, model: str) -> dict:
    return {
        "point": _list(sample.point),
        "normal": _list(sample.normal),
        "view": _list(sample.view),
        "lights": [_light_json(p, model) for p in sample.lights],
        **{t.key_for(model): _json(t, getattr(sample, t.name)) for t in UNLIT},
        "sum": _list(sample.unclamped),
        "clamped": _list(sample.clamped),
    }


def to_json(e, scene, gpu_pixel) -> dict:
    """One pixel's explanation as a JSON object: the pixel, where the formula was evaluated,
    each light's terms (keyed as `cpu.formula.TERMS` says), the sums and the GPU's pixel."""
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
    out["encoding"] = scene.output.encoding
    out["encoded"] = _list(e.encoded)
    out["rgb8"] = [int(v) for v in e.rgb8]
    out["gpu_rgb8"] = None if gpu_pixel is None else [int(v) for v in gpu_pixel]
    if lighting.function:
        out["function"] = lighting.function  # the GPU pixel is the student's light_term's
    out["difference"] = (
        None if gpu_pixel is None else [int(g) - int(r) for g, r in zip(gpu_pixel, e.rgb8,
                                                                       strict=True)]
    )  # fmt: skip
    return out


# --- the text form ----------------------------------------------------------------------------
# One line per term of `TERMS` (and of `UNLIT`), in their order: the formula with the numbers
# put in where a term has its own line below, `symbol = value` for any other.

_n, _v = number, vector

SPECULAR_FACTOR = next(t for t in TERMS if t.name == "specular_factor")


def _value(term, value) -> str:
    return _n(value) if term.kind == "scalar" else _v(value)


def _spot(part) -> str:
    """The spot factor in a term's product: '*spot' for a spot light, else nothing."""
    return "*spot" if part.light.type == "spot" else ""


def _to_light(part, material, lighting) -> str:
    if part.distance is None:
        return f"L = {_v(part.to_light)}  (towards the light, at infinity)"
    return f"L = {_v(part.to_light)}  (unit, towards the light),  d = {_n(part.distance)}"


def _attenuation(part, material, lighting) -> str:
    if part.distance is None:
        return "att = 1  (a directional light is not attenuated)"
    text = attenuation(_coefficients(part.light, _n), _n(part.distance))
    return f"att = {text} = {_n(part.attenuation)}"


def _spot_factor(part, material, lighting) -> str:
    return (f"spot = (-L.D)^{_n(part.light.spot.exponent)} inside the cone, 0 outside"
            f" = {_n(part.spot)}")  # fmt: skip


def _reflected(part, material, lighting) -> str:
    if lighting.model == "phong":
        return f"R = reflect(-L, N) = 2(N.L)N - L = {_v(part.reflected)},  R.V = {_n(part.s)}"
    return f"H = unit(L + V) = {_v(part.reflected)},  N.H = {_n(part.s)}"


def _specular_factor(part, material, lighting) -> str:
    label = SPECULAR_FACTOR.symbol_for(lighting.model)
    if part.n_dot_l <= 0:
        return f"{label} = 0  (N.L <= 0: the light is behind the surface)"
    n = lighting.shininess(material)
    return f"{label} = max({_n(part.s)}, 0)^{_n(n)} = {_n(part.specular_factor)}"


def _ambient(part, material, lighting) -> str:
    att = "*att" if lighting.attenuate_ambient else ""
    return f"ambient  = ka*Ia{_spot(part)}{att} = {_v(part.ambient)}"


def _lit(part, product: str, material_colour, light_colour, factor: float) -> str:
    """A diffuse or specular term's product, att*spot*k*I*factor, and its numbers."""
    spot = f"*{_n(part.spot)}" if _spot(part) else ""
    return (f"att{_spot(part)}*{product} = {_n(part.attenuation)}{spot}*{_v(material_colour)}*"
            f"{_v(light_colour)}*{_n(factor)}")  # fmt: skip


def _diffuse(part, material, lighting) -> str:
    product = _lit(part, "kd*Id*max(N.L, 0)", material.diffuse, part.light.diffuse,
                   max(part.n_dot_l, 0.0))  # fmt: skip
    return f"diffuse  = {product} = {_v(part.diffuse)}"


def _specular(part, material, lighting) -> str:
    label = SPECULAR_FACTOR.symbol_for(lighting.model)
    product = _lit(part, f"ks*Is*{label}", material.specular, part.light.specular,
                   part.specular_factor)  # fmt: skip
    return f"specular = {product} = {_v(part.specular)}"


def _said(part, material, lighting) -> None:
    """A term written on the line of the one before it (d with L, S with R or H)."""
    return None


_LIGHT_TEXT = {
    "to_light": _to_light, "distance": _said, "attenuation": _attenuation,
    "spot": _spot_factor, "reflected": _reflected, "s": _said,
    "specular_factor": _specular_factor, "ambient": _ambient, "diffuse": _diffuse,
    "specular": _specular,
}
"""The terms whose line writes the formula out; the others read `symbol = value`."""


def _light_text(part, material, lighting) -> list[str]:
    light = part.light
    colours = ", ".join(f"{m.symbol} = {_v(m.scene_value(light))}"
                        for m in light_table.MEMBERS if m.symbol)  # fmt: skip
    lines = [f"  light {light.name} ({light.type}): {colours}"]
    for t in TERMS:
        if not t.applies(light):
            continue
        text = _LIGHT_TEXT.get(t.name)
        line = (text(part, material, lighting) if text is not None else
                f"{t.symbol_for(lighting.model)} = {_value(t, getattr(part, t.name))}")
        if line is not None:
            lines.append(f"    {line}")
    return lines


_UNLIT_TEXT = {
    "emission": lambda sample, material, lighting: f"emission ke = {_v(sample.emission)}",
    "global_ambient": lambda sample, material, lighting: (
        f"global ambient ka*Ga = {_v(material.ambient)}*{_v(lighting.global_ambient)} = "
        f"{_v(sample.global_ambient)}"),
}  # fmt: skip
"""The same for the terms of `UNLIT`: the others read `name symbol = value`."""


def _unlit_text(sample, material, lighting) -> list[str]:
    lines = []
    for t in UNLIT:
        text = _UNLIT_TEXT.get(t.name)
        line = (text(sample, material, lighting) if text is not None else
                f"{t.name} {t.symbol} = {_v(getattr(sample, t.name))}")
        lines.append(f"  {line}")
    return lines


def _sum(lighting) -> str:
    """The sum's terms: 'ke + ka*Ga + sum over lights [ambient + diffuse + specular]'."""
    colours = " + ".join(t.symbol_for(lighting.model) for t in TERMS if t.kind == "colour")
    return " + ".join([*(t.symbol for t in UNLIT), f"sum over lights [{colours}]"])


def _sample_text(sample, material, lighting, normal_says: str, exposure: float = 0.0
                 ) -> list[str]:  # fmt: skip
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
    lines += _unlit_text(sample, material, lighting)
    unlit = " + ".join(t.symbol for t in UNLIT)
    lines.append(f"  I = {unlit} + sum of the lights' terms = {_v(sample.unclamped)}")
    exposed = f"times 2^{_n(exposure)} (exposure), " if exposure else ""
    lines.append(f"  {exposed}clamped to [0, 1]: {_v(sample.clamped)}")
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
        lines = [f"{head}: the background {_v(e.background)}", _stored(e, scene)]
        return "\n".join(lines + ([f"  {gpu}"] if gpu else []))
    lighting = scene.lighting
    m = e.material
    side = "front face" if e.front else "back face (lit with -N and the back material)"
    where = "interior" if e.interior else "near a silhouette (rasterisers may differ)"
    limited = lighting.limited(m)
    coefficients = ", ".join(f"{c.symbol} = {_value_of(c, limited)}"
                             for c in material_table.MEMBERS)  # fmt: skip
    lines = [
        f"{head}: {e.object}, {side}, {where}",
        f"  shading {lighting.shading}, model {lighting.model}, viewer {lighting.viewer}; "
        f"I = {_sum(lighting)}",
        f"  material: {coefficients}",
    ]
    if e.vertices:
        for i, vertex in enumerate(e.vertices):
            lines.append(f" vertex {i + 1} of the triangle, weight {_n(vertex.weight)}:")
            lines += ["  " + line for line in _sample_text(
                vertex, m, lighting, "unit vertex normal", scene.output.exposure)]
        mix = " + ".join(f"{_n(v.weight)}*{_v(v.clamped)}" for v in e.vertices)
        lines.append(f"  gouraud: the clamped vertex colours interpolated at the pixel, "
                     f"I = {mix} = {_v(e.color)}")  # fmt: skip
    else:
        lines += _sample_text(e.sample, m, lighting, NORMAL_SAYS[lighting.shading],
                              scene.output.exposure)  # fmt: skip
    lines.append(_stored(e, scene))
    if gpu_pixel is not None:
        diff = tuple(int(g) - int(r) for g, r in zip(gpu_pixel, e.rgb8, strict=True))
        if lighting.function:
            # the terms above are the reference's; the GPU drew the student's light_term
            name = Path(lighting.function).name
            lines.append(f"  student's light_term ({name}) on the GPU: "
                         f"{tuple(int(v) for v in gpu_pixel)}, student - reference = {diff} "
                         "levels")
        else:
            lines.append(f"  {gpu}, GPU - formula = {diff} levels")
    return "\n".join(lines)


def _stored(e, scene) -> str:
    """The line saying what the picture stores: the linear value, encoded, in 8 bits."""
    rgb8 = tuple(e.rgb8.tolist())
    if scene.output.encoding == "srgb":
        return (f"  linear I = {_v(e.color)}, sRGB-encoded (IEC 61966-2-1) {_v(e.encoded)}; "
                f"8-bit: round(255*encoded) = {rgb8}")
    return f"  8-bit: round(255*I) = {rgb8}"


def _value_of(member, obj) -> str:
    """A table member's value on `obj`, as the text writes it: a colour or a number."""
    value = member.value(obj)
    return _v(value) if member.glsl_type == "vec3" else _n(value)
