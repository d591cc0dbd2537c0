"""Run the pipeline's extreme cases and report each as pass/fail with its measured figure.

    python -m tools.stiff                 # every case, headless (EGL)
    python -m tools.stiff --quick         # smaller images and resolutions (the tests' run)
    python -m tools.stiff --case shininess --json out.json

Each rendered case is drawn headless twice: into an RGBA8 target (the picture) and into an
RGBA32F one without the final clamp (`headless.render_float`), where a NaN or infinity the
lighting produced would show. It passes when nothing raised, no pixel of the float image is
NaN, and on chosen pixels the picture matches the formula (`eggscene.cpu.reference`, float64) to
within `MAX_LEVELS` of 255 and the float image matches the unclamped formula to within a
relative `FLOAT_RTOL` (so that colours far above 1, which saturate the picture, are checked
too); the formula is given the inputs as the renderer uploads them (`eggscene.shading.uploads`: a
value beyond float32's range is clipped to its largest). The chosen pixels are the interior
ones (away from silhouettes) where the reference image is smooth (no neighbour more than
`SMOOTH_LEVELS` away), since a highlight one pixel wide or a jump of a saturated colour says
more about where a pixel centre falls than about the arithmetic. Two cases need no GL:
float32 geometry at the polynomial's roots, and orbit positions at and beyond the poles of
the light's sphere.

Exit status: 0 when every case passes, 1 otherwise, 2 on a usage error.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from eggscene.config.loader import load_scene_text
from eggscene.cpu import reference
from eggscene.geometry import egg
from eggscene.geometry.orbit import orbit_position
from eggscene.gl import headless
from eggscene.scene import Scene
from eggscene.shading import uploads
from tools import _report, numerics

MAX_LEVELS = 2.0
"""Largest allowed |picture - formula| on a chosen pixel, levels of 255 (as the GPU-vs-
reference tests: float32 against float64, plus the 8-bit rounding)."""

FLOAT_RTOL = 1e-4
"""Largest allowed |raw - formula| / max(|formula|, 1) on a chosen pixel of the unclamped
float image. Why 1e-4: the GPU works in float32 (unit roundoff u = 2^-24 ~ 6e-8) on the same
float32 vertices as the reference, and a colour is some 50 roundings deep (model-view
transform, perspective-correct interpolation, normalisations, dot products, the attenuation
polynomial, the sums), so each factor is good to ~50 u ~ 3e-6; the specular power s^n has n
times the relative error of s, ~1e-5 at the highlight for these scenes' n = 30. Measured
worst (llvmpipe): 8.5e-6 (72 float32 ulps) with --quick and 7.8e-6 in the full run, at the
brightest chosen pixels of the bright-light cases; 1e-4 leaves a factor ~10 for other
drivers and for N.L, which loses 1/(N.L) near the terminator. Below 1 the error is taken as
absolute (the scale is never under 1): there a cancelling sum of small terms has no relative
accuracy to speak of, and the 8-bit picture is held to `MAX_LEVELS` anyway. A float image
off by 1 % (or a float16 stage, eps ~1e-3) fails."""

SMOOTH_LEVELS = 8.0
"""A pixel is chosen only where the reference differs from each 4-neighbour by at most this."""

MAX_CHOSEN = 400


@dataclass
class Result:
    """One case: whether it passed, its headline figure, and the details."""

    group: str
    name: str
    passed: bool
    figure: str
    details: dict = field(default_factory=dict)
    seconds: float = 0.0


# ------------------------------------------------------------------------------ scenes

MATERIAL = {"ambient": [0.3, 0.3, 0.3], "diffuse": [0.6, 0.5, 0.4], "specular": [0.8, 0.8, 0.8],
            "shininess": 30}  # fmt: skip
KEY_LIGHT = {"name": "key", "color": [1, 1, 1], "ambient": [0.1, 0.1, 0.1],
             "position": [6, 8, 12]}  # fmt: skip
EGG_AT = [0, -5, 0]  # the egg's bottom pole; it spans y in [-5, 5], centred on the origin


def scene_dict(
    size: int,
    shape: dict | None = None,
    material: dict | None = None,
    lights: list[dict] | None = None,
    lighting: dict | None = None,
) -> dict:
    """A scene file's contents: the egg (or `shape`) seen from +z, one light by default."""
    node = {"name": "obj", "shape": "egg", "resolution": 64, "material": "m",
            "position": EGG_AT}  # fmt: skip
    node.update(shape or {})
    return {
        "title": "stiff",
        "window": {"size": [size, size]},
        "camera": {"eye": [0, 0, 14], "fov_y": 50},
        "lighting": lighting or {},
        "materials": {"m": {**MATERIAL, **(material or {})}},
        "objects": [node],
        "lights": lights or [KEY_LIGHT],
    }


def load(contents: dict) -> Scene:
    """Through the loader, as a user's file would go: the limits are the format's."""
    return load_scene_text(yaml.safe_dump(contents, sort_keys=False), name="<stiff>")


def light(**keys: object) -> dict:
    """The key light with `keys` replaced; `orbit` replaces its fixed position."""
    out = {**KEY_LIGHT, **keys}
    if "orbit" in keys:
        out.pop("position")
    return out


def spot(cutoff: float, exponent: float, position: list[float] | None = None,
         target: list[float] | None = None) -> dict:
    """A spot at the key light's place (or `position`) aimed at the egg's centre (or
    `target`)."""
    cone = {"cutoff": cutoff, "exponent": exponent, "target": target or [0, 0, 0]}
    return light(type="spot", position=position or KEY_LIGHT["position"], spot=cone)


def _surface_point(u: float, v: float) -> list[float]:
    """World position of egg (u, v), the egg placed at `EGG_AT`."""
    return [float(c) for c in egg.position(u, v) + np.asarray(EGG_AT, dtype=float)]


def cases(quick: bool) -> dict[str, list[tuple[str, Callable[[], dict]]]]:
    """Every case by group: (name, a function returning the scene file's contents)."""
    size = 64 if quick else 128
    high_egg = 512 if quick else 2048
    high_teapot = 64 if quick else 256
    on_surface = _surface_point(0.75, 0.5)  # a grid vertex facing the camera (resolution % 4)
    out: dict[str, list[tuple[str, Callable[[], dict]]]] = {
        "resolution": [
            (f"egg resolution {high_egg}",
             lambda: scene_dict(size, {"resolution": high_egg})),
            (f"teapot resolution {high_teapot}",
             lambda: scene_dict(size, {"shape": "teapot", "resolution": high_teapot,
                                       "size": 3.5, "position": [0, 0, 0]})),
        ],
        "shininess": [
            (f"shininess {n}", lambda n=n: scene_dict(size, material={"shininess": n}))
            for n in (0, 1, 128, 10000)
        ],
        "attenuation": [
            (f"attenuation {c:g}/{lin:g}/{q:g}",
             lambda c=c, lin=lin, q=q: scene_dict(size, lights=[light(attenuation={
                 "constant": c, "linear": lin, "quadratic": q})]))
            for c, lin, q in ((1e-12, 0, 0), (0, 0, 1e-12), (0, 1e-12, 0), (1e6, 1e6, 1e6),
                              (0, 1, 0), (0, 0, 1e6))
        ],
        "light place": [
            ("light on the surface",
             lambda: scene_dict(size, lights=[light(position=on_surface)])),
            ("light on the surface, constant 0",
             lambda: scene_dict(size, lights=[light(position=on_surface, attenuation={
                 "constant": 0, "linear": 1, "quadratic": 0})])),
            ("light inside the egg", lambda: scene_dict(size, lights=[light(position=[0, 0, 0])])),
            ("light at radius 1e6",
             lambda: scene_dict(size, lights=[light(orbit={"radius": 1e6, "azimuth": 90,
                                                           "elevation": 20})])),
        ],
        "elevation": [
            (f"orbit elevation {e}",
             lambda e=e: scene_dict(size, lights=[light(orbit={"radius": 12, "azimuth": 90,
                                                               "elevation": e})]))
            for e in (90, -90, 135, 270, 450)
        ],
        "colour": [
            ("light colour 1000",
             lambda: scene_dict(size, lights=[light(color=[1000, 1000, 1000])])),
            ("ambient 50, emission 20",
             lambda: scene_dict(size, material={"emission": [20, 20, 20]},
                                lights=[light(ambient=[50, 50, 50])])),
            ("colour 1000, gouraud",
             lambda: scene_dict(size, lights=[light(color=[1000, 1000, 1000])],
                                lighting={"shading": "gouraud"})),
            ("light colour 1e39 (beyond float32)",
             lambda: scene_dict(size, lights=[light(color=[1e39, 1e39, 1e39])])),
            # kd * Id = 4e38 overflows float32 though kd * Id * N.L may not: the shader
            # multiplies N.L into kd before Id (lighting.glsl)
            ("material diffuse 4, light 1e38",
             lambda: scene_dict(size, material={"diffuse": [4, 4, 4], "specular": [0, 0, 0]},
                                lights=[light(color=[1e38, 1e38, 1e38])])),
        ],
        "light types": [
            *((f"spot cutoff {c:g}",
               lambda c=c: scene_dict(size, lights=[spot(cutoff=c, exponent=2)]))
              for c in (0, 89.999, 90, 180)),
            *((f"spot exponent {e:g}",
               lambda e=e: scene_dict(size, lights=[spot(cutoff=30, exponent=e)]))
              for e in (0, 128)),
            ("spot on the surface",
             lambda: scene_dict(size, lights=[spot(position=on_surface, cutoff=90,
                                                   exponent=0, target=[0, 0, 0])])),
            ("directional light at grazing incidence",  # along the view's silhouette
             lambda: scene_dict(size, lights=[{"name": "sun", "type": "directional",
                                                "direction": [1, 0, 1e-7]}])),
            ("two-sided, the teapot's open rim",
             lambda: scene_dict(size, {"shape": "teapot", "resolution": 8, "size": 3.5,
                                       "position": [0, 0, 0], "rotation": {"axis": [1, 0, 0],
                                                                           "angle": 60},
                                       "back_material": {"diffuse": [1, 0, 0]}},
                                lighting={"two_sided": True})),
        ],
    }  # fmt: skip
    return out


# ------------------------------------------------------------------------------ checks


def chosen_pixels(frame: reference.Frame) -> np.ndarray:
    """(H, W) bool: interior pixels where the reference image is smooth (see module doc)."""
    levels = frame.color * 255
    smooth = np.ones(levels.shape[:2], dtype=bool)
    pad = np.pad(levels, ((1, 1), (1, 1), (0, 0)), mode="edge")
    h, w = smooth.shape
    for dy, dx in ((0, 1), (0, -1), (1, 0), (-1, 0)):
        neighbour = pad[1 + dy : 1 + dy + h, 1 + dx : 1 + dx + w]
        smooth &= np.abs(neighbour - levels).max(axis=-1) <= SMOOTH_LEVELS
    chosen = frame.interior & smooth
    where = np.flatnonzero(chosen)
    if where.size > MAX_CHOSEN:  # spread evenly over the picture
        keep = where[np.linspace(0, where.size - 1, MAX_CHOSEN).astype(int)]
        chosen = np.zeros(chosen.size, dtype=bool)
        chosen[keep] = True
        chosen = chosen.reshape(h, w)
    return chosen


def float_relative_error(raw: np.ndarray, formula: np.ndarray) -> float:
    """max |raw - formula| / max(|formula|, 1) over (N, 3) colours (see `FLOAT_RTOL`); NaN
    when there are none or a value is NaN, so that the check fails.

    `formula` is rounded to float32 first, the nearest a float32 target can hold: a value
    past float32's range is inf there, and an inf the GPU drew agrees with it."""
    if raw.size == 0:
        return float("nan")
    with np.errstate(invalid="ignore", over="ignore"):
        expected = formula.astype(np.float32).astype(np.float64)
        got = raw.astype(np.float64)
        error = np.abs(got - expected) / np.maximum(np.abs(expected), 1.0)
    error = np.where(got == expected, 0.0, error)  # equal infinities included
    return float(error.max()) if not np.isnan(error).any() else float("nan")


def check_render(scene: Scene, save: str | None = None) -> tuple[bool, str, dict]:
    """Draw `scene` headless (RGBA8 and unclamped RGBA32F) and hold it to the formula; with
    `save`, write the picture and the reference side by side to that PNG."""
    size = scene.window.size
    image = headless.render(scene, size)
    picture = image.astype(np.float64)
    raw = headless.render_float(scene, size, clamp=False)
    formula = uploads.as_uploaded(scene)  # a float32 uniform cannot hold more
    frame = reference.render_frame(formula, size)
    unclamped = reference.render_frame(formula, size, clamp=False).color
    chosen = chosen_pixels(frame)
    nan = int(np.isnan(raw).any(axis=-1).sum())
    inf = int(np.isinf(raw).any(axis=-1).sum())
    error = np.abs(picture - frame.color * 255)[chosen]
    worst = float(error.max()) if error.size else float("nan")
    rel_worst = float_relative_error(raw[chosen], unclamped[chosen])
    details = {
        "nan_pixels": nan,
        "inf_pixels": inf,
        "covered_pixels": int(frame.covered.sum()),
        "chosen_pixels": int(chosen.sum()),
        "max_levels": worst,
        "mean_levels": float(error.mean()) if error.size else float("nan"),
        "float_rel_error": rel_worst,
        "float_max": float(np.nanmax(np.where(np.isinf(raw), np.nan, raw))),
        "formula_max": float(unclamped.max()),
        "inputs_clipped": formula is not scene,
        "picture_mean": float(picture.mean()),
    }
    if save:
        from PIL import Image

        expected = np.round(frame.color * 255).astype(np.uint8)
        Image.fromarray(np.concatenate([image, expected], axis=1)).save(save)
    passed = nan == 0 and error.size > 0 and worst <= MAX_LEVELS and rel_worst <= FLOAT_RTOL
    figure = (f"max |gpu - formula| {worst:.2f} levels, unclamped rel {rel_worst:.1e} "
              f"(tol {FLOAT_RTOL:.0e}) on {chosen.sum()} px; NaN px {nan}")  # fmt: skip
    if inf:
        figure += f"; inf px {inf}"
    if formula is not scene:
        figure += "; inputs beyond float32 clipped to its largest, as uploaded"
    if error.size == 0:
        figure += "; no pixel to check"
    return passed, figure, details


def check_float32_roots() -> tuple[bool, str, dict]:
    """float32 positions and normals at the float32 neighbours of u = 0, 1/2, 1."""
    f32 = np.float32
    u = []
    for root in (0.0, 0.5, 1.0):
        x = f32(root)
        for direction in (-np.inf, np.inf):
            y = x
            for _ in range(8):  # the nearest floats, one ulp at a time
                y = np.nextafter(y, f32(direction))
                u.append(y)
        u += [f32(root + s * 10.0**-k) for k in range(1, 16) for s in (1, -1)]
    u = np.array([x for x in u if 0 <= x <= 1], dtype=f32)
    v = np.random.default_rng(0).random(u.size).astype(f32)
    n = egg.normal(u, v, f32)
    p = egg.position(u, v, f32)
    ref = numerics.exact_egg(u.astype(float), v.astype(float))
    bad = numerics.classify(n, ref)
    angle = numerics.angle_to_reference(n, ref.pair)
    length = np.abs(np.linalg.norm(n.astype(float), axis=-1) - 1)
    p64 = egg.position(u.astype(float), v.astype(float))
    eps, tiny = float(np.finfo(f32).eps), float(np.finfo(f32).smallest_normal)
    pos_ulps = np.max(np.abs(p - p64) / (eps * np.abs(p64) + tiny))
    failed = {k: int(m.sum()) for k, m in bad.items()}
    limit = numerics.tolerance(f32)
    passed = not any(failed.values()) and bool(np.all(np.isfinite(p))) and angle.max() <= limit
    passed &= bool(length.max() <= 2 * eps)
    figure = (f"max angle {angle.max() / eps:.2f} ulps (tol {numerics.ANALYTIC_TOLERANCE_ULPS}), "
              f"position {pos_ulps:.1f} ulps, {u.size} points")  # fmt: skip
    return passed, figure, {"points": int(u.size), "max_angle": float(angle.max()),
                            "failures": failed, "max_length_error": float(length.max()),
                            "max_position_ulps": float(pos_ulps)}  # fmt: skip


def check_orbit_poles() -> tuple[bool, str, dict]:
    """Orbit positions at elevation +-90 and beyond: on the sphere, and 450 is 90."""
    radius = 1e6
    worst_radius, worst_wrap = 0.0, 0.0
    for az in np.radians([0.0, 45.0, 90.0, 200.0]):
        for el in (90.0, -90.0, 135.0, 270.0, 450.0, -450.0):
            p = orbit_position(radius, az, math.radians(el))
            worst_radius = max(worst_radius, abs(np.linalg.norm(p) - radius) / radius)
            same = orbit_position(radius, az, math.radians(el - 360.0))
            worst_wrap = max(worst_wrap, float(np.linalg.norm(p - same)) / radius)
    top = orbit_position(radius, 0.3, math.radians(90.0))
    off_axis = float(np.hypot(top[0], top[2])) / radius
    passed = worst_radius < 1e-15 and worst_wrap < 1e-14 and off_axis < 1e-15
    figure = (f"|p| - R {worst_radius:.1e} R, el vs el-360 {worst_wrap:.1e} R, "
              f"off-axis at 90: {off_axis:.1e} R")  # fmt: skip
    return passed, figure, {"radius_error": worst_radius, "wrap_error": worst_wrap,
                            "off_axis_at_90": off_axis}  # fmt: skip


def run(
    quick: bool = False,
    groups: Sequence[str] | None = None,
    progress: _report.Progress | None = None,
    images: str | None = None,
) -> list[Result]:
    """Run the cases of `groups` (default all); never raises for a case, it fails instead.
    With `images` (a directory), each rendered case's picture | reference is saved there."""
    plan: list[tuple[str, str, Callable[[], tuple[bool, str, dict]]]] = []
    wanted = set(groups) if groups else None
    if wanted is None or "geometry" in wanted:
        plan.append(("geometry", "float32 near the roots", check_float32_roots))
    if wanted is None or "elevation" in wanted:
        plan.append(("elevation", "orbit positions at the poles", check_orbit_poles))
    for group, items in cases(quick).items():
        if wanted is not None and group not in wanted:
            continue
        for name, make in items:
            save = None
            if images:
                slug = "".join(c if c.isalnum() else "_" for c in name).strip("_")
                save = str(Path(images) / f"{slug}.png")
            plan.append((group, name, lambda m=make, s=save: check_render(load(m()), s)))
    results = []
    for group, name, check in plan:
        if progress:
            progress.step(name)
        start = time.perf_counter()
        try:
            passed, figure, details = check()
        except headless.HeadlessUnavailable:
            raise
        except Exception as error:  # a crash is this case's failure, not the tool's
            passed, figure = False, f"raised {type(error).__name__}: {error}"
            details = {"traceback": traceback.format_exc()}
        results.append(Result(group, name, bool(passed), figure, details,
                              time.perf_counter() - start))  # fmt: skip
    return results


GROUPS = ("geometry", "resolution", "shininess", "attenuation", "light place", "elevation",
          "colour", "light types")  # fmt: skip


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m tools.stiff",
        description="Render the extreme cases headless (float32 at the roots, resolution 2048, "
        "shininess 0..10000, attenuation limits, lights on / inside / far from the egg, orbit "
        "poles, colours far above 1) and check them: no NaN, the formula at chosen pixels.",
        epilog="Exit status 1 when a case fails.",
    )
    p.add_argument(
        "--quick",
        action="store_true",
        help="64x64 images, egg 512 and teapot 64 instead of 2048 and 256",
    )
    p.add_argument(
        "--case",
        dest="groups",
        action="append",
        choices=GROUPS,
        help="only this group (repeatable)",
    )
    p.add_argument("--images", metavar="DIR",
                   help="save each rendered case as DIR/CASE.png: picture | formula")  # fmt: skip
    _report.add_output_arguments(p)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run the cases, print the table (or JSON); 1 if any case fails."""
    p = parser()
    args = p.parse_args(argv)
    _report.check_plot_available(args, p)
    if not args.groups or "geometry" in args.groups:  # its exact normals are mpmath's
        try:
            import mpmath  # noqa: F401
        except ImportError:
            p.error("the exact references need mpmath: reinstall eggscene (pip install mpmath)")
    try:
        headless.ensure_context()
    except headless.HeadlessUnavailable as error:
        print(f"tools.stiff: {error}", file=sys.stderr)
        return 1
    groups = args.groups or None
    total = sum(len(v) for k, v in cases(args.quick).items() if not groups or k in groups)
    total += sum(1 for g in ("geometry", "elevation") if not groups or g in groups)
    progress = _report.Progress("stiff", total, quiet=args.quiet)
    if args.images:
        Path(args.images).mkdir(parents=True, exist_ok=True)
    results = run(args.quick, groups, progress, args.images)
    progress.done()
    failed = [r for r in results if not r.passed]

    if args.json is not None:
        _report.write_json({"tool": "stiff", "quick": args.quick, "max_levels": MAX_LEVELS,
                            "results": [r.__dict__ for r in results], "failed": len(failed),
                            "ok": not failed}, args.json)  # fmt: skip
    if args.json != "-":
        print(_report.table(
            ["group", "case", "result", "figure", "s"],
            [[r.group, r.name, "pass" if r.passed else "FAIL", r.figure, round(r.seconds, 2)]
             for r in results],
        ))  # fmt: skip
        print(f"\n{len(results) - len(failed)} of {len(results)} cases pass"
              + (": " + ", ".join(r.name for r in failed) if failed else ""))  # fmt: skip
    if args.plot:
        plot(results, args.plot)
    return 1 if failed else 0


def plot(results: Sequence[Result], path: str) -> None:
    """The rendered cases' worst errors on chosen pixels against their limits, one bar each:
    the 8-bit picture in levels, and the unclamped float image relative to the formula."""
    plt = _report.pyplot()
    rendered = [r for r in results if "max_levels" in r.details]
    fig, (ax_l, ax_r) = plt.subplots(1, 2, figsize=(12, 0.3 * len(rendered) + 1.8), sharey=True)
    names = [r.name for r in rendered]
    colors = ["C2" if r.passed else "C3" for r in rendered]
    floor = 1e-9  # where an exact match is drawn on the log axis, below every measured error
    levels = [_finite(r.details["max_levels"], 0.0) for r in rendered]
    rel = [max(_finite(r.details.get("float_rel_error"), 1.0), floor) for r in rendered]
    ax_l.barh(names, levels, color=colors)
    ax_l.axvline(MAX_LEVELS, color="k", ls="--", label=f"limit {MAX_LEVELS:g} levels")
    ax_l.set(xlabel="max |GPU - formula|, 8-bit picture (levels of 255)",
             title="picture (RGBA8, clamped)")  # fmt: skip
    ax_r.barh(names, rel, color=colors)
    ax_r.axvline(FLOAT_RTOL, color="k", ls="--", label=f"limit {FLOAT_RTOL:.0e}")
    ax_r.set_xscale("log")
    ax_r.set_xlim(floor / 2, 1.0)
    ax_r.set(xlabel="max |GPU - formula| / max(|formula|, 1), float image",
             title="unclamped float image (RGBA32F)")  # fmt: skip
    for y, (a, b) in enumerate(zip(levels, rel, strict=True)):  # a zero bar is no bar
        ax_l.annotate(f"{a:.2f}", (a, y), xytext=(3, 0), textcoords="offset points",
                      va="center", fontsize=7)  # fmt: skip
        ax_r.annotate(f"{b:.1e}", (b, y), xytext=(3, 0), textcoords="offset points",
                      va="center", fontsize=7)  # fmt: skip
    ax_l.invert_yaxis()
    for ax in (ax_l, ax_r):
        ax.grid(True, axis="x", alpha=0.3)
        ax.legend(loc="lower right", fontsize=8)
    fig.suptitle("tools.stiff: rendered extreme cases, worst error on chosen pixels "
                 "(green: pass, red: fail)")  # fmt: skip
    _report.save_figure(fig, path)


def _finite(value: float | None, instead: float) -> float:
    """`value`, or `instead` where it is missing, NaN or infinite (a failed case's bar)."""
    return instead if value is None or not math.isfinite(value) else value


if __name__ == "__main__":
    sys.exit(main())
