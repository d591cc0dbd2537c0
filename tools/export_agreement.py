"""`python -m tools.export_agreement`: how closely the exported C and Python programs draw
what `eggscene render` draws, per scene: every shipped scene and the `CASES` below (each
light type and option), at a small window size, on a virtual X screen (Xvfb).

Each program is exported, built (C) and run with `--snapshot`; its frame is compared with
`eggscene render` of the scene set to what OpenGL 1.x draws (`lighting.model: blinn`,
`shading: gouraud`, `attenuate_ambient: true` where the export says so) on the CPU
reference's interior pixels. Prints a Markdown table; the exit status is 1 when a program
misses the goal (99 % of interior pixels within 1 level of 255, none over 3) or fails.

    python -m tools.export_agreement [--size 160] [--language c|py] [NAME ...]
    python -m tools.export_agreement --shot docs/export_lab_c.png   # the README's picture
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "scenes"
SIZE = 160  # pixels a side: small enough for two shared cores, large enough for the egg
LANGUAGES = ("c", "py")


@dataclass(frozen=True)
class Case:
    """A scene to export: a shipped file (`path`) or YAML `text` (written to a folder with
    `files`, e.g. a mesh it reads), `overrides` (--set), and the animation `time`."""

    name: str
    what: str
    path: Path | None = None
    text: str = ""
    overrides: tuple[str, ...] = ()
    time: float | None = None
    files: dict[str, str] = field(default_factory=dict)

    def scene_file(self, folder: Path) -> Path:
        if self.path is not None:
            return self.path
        for name, content in self.files.items():
            (folder / name).write_text(content)
        target = folder / f"{self.name}.yaml"
        target.write_text(self.text)
        return target


EGG_LIGHTS = """
materials:
  porcelain: {ambient: [0.3, 0.3, 0.3], diffuse: [0.9, 0.9, 0.9], specular: [0.7, 0.7, 0.7], shininess: 30}
  red: {ambient: [0.3, 0.05, 0.05], diffuse: [0.9, 0.15, 0.1], specular: [0.5, 0.5, 0.5], shininess: 10}
"""  # noqa: E501

OCTAHEDRON = """\
v 1 0 0
v -1 0 0
v 0 1 0
v 0 -1 0
v 0 0 1
v 0 0 -1
f 1 3 5
f 3 2 5
f 2 4 5
f 4 1 5
f 3 1 6
f 2 3 6
f 4 2 6
f 1 4 6
"""

CASES = (
    Case("spot_and_directional", "a fixed spot aimed at a target, a directional light by "
         "its direction, an infinite viewer, global ambient", text="""
title: spot and directional
camera: {eye: [0, 2, 16], fov_y: 55}
lighting: {viewer: infinite, global_ambient: [0.1, 0.1, 0.12]}
""" + EGG_LIGHTS + """
objects:
  - {name: egg, shape: egg, resolution: 64, material: porcelain, position: [0, -5, 0]}
lights:
  - {name: lamp, type: spot, color: [0.3, 1, 0.4], ambient: [0.05, 0.05, 0.05], position: [3, 9, 10],
     spot: {target: [0, 0, 0], cutoff: 25, exponent: 8}, attenuation: {constant: 1, linear: 0.01}}
  - {name: sun, type: directional, color: [0.9, 0.7, 0.5], direction: [-1, -0.5, -1]}
  - {name: cone, type: spot, color: [0.6, 0.2, 0.9], position: [-8, 0, 6], spot: {direction: [1, 0, -0.7], cutoff: 90, exponent: 2}}
"""),  # noqa: E501
    Case("two_sided_inside", "inside the egg: two-sided lighting, a back material, a light "
         "inside", text="""
title: inside the egg
camera: {eye: [0, -1, 2.5], target: [0, 0.5, -3], fov_y: 60, near: 0.1}
lighting: {two_sided: true}
""" + EGG_LIGHTS + """
objects:
  - {name: egg, shape: egg, resolution: 48, material: porcelain, back_material: red, position: [0, -5, 0]}
lights:
  - {name: inner, ambient: [0.1, 0.1, 0.1], position: [0.5, 1, 0.5]}
"""),  # noqa: E501
    Case("teapots", "glutSolidTeapot mirrored, two-sided; a teapot at resolution 5 "
         "(arrays); rotation, non-uniform scale, emission", text="""
title: teapots
camera: {eye: [0, 3, 12], fov_y: 50}
lighting: {two_sided: true}
""" + EGG_LIGHTS + """
objects:
  - {name: left, shape: teapot, size: 2, material: porcelain, back_material: red, position: [-2.6, 0, 0],
     scale: [-1, 1, 1], rotation: {axis: [0, 1, 0], angle: 30}}
  - {name: right, shape: teapot, size: 2, resolution: 5, position: [2.6, 0, 0], scale: [1, 1.5, 0.7],
     material: {diffuse: [0.2, 0.4, 0.9], specular: [1, 1, 1], shininess: 60, emission: [0.1, 0, 0]}}
lights:
  - {name: key, ambient: [0.1, 0.1, 0.1], position: [4, 6, 8], attenuation: {constant: 1, quadratic: 0.002}}
  - {name: rim, color: [0.4, 0.4, 0.6], position: [-6, 2, -6]}
"""),  # noqa: E501
    Case("normals_modes", "faceted and missing normals, given normals, a parametric surface "
         "with poles (a sphere, derived normals)", text="""
title: normals modes
camera: {eye: [0, 4, 14], fov_y: 60}
""" + EGG_LIGHTS + """
objects:
  - {name: facets, shape: egg, resolution: 16, normals: faceted, material: porcelain, position: [-4, -3, 0], scale: 0.6}
  - {name: flat, shape: parametric, x: "cos(2*pi*u)*sin(pi*v)", y: "cos(pi*v)", z: "sin(2*pi*u)*sin(pi*v)",
     resolution: [32, 16], normals: derived, material: red, position: [0, 2.5, 0], scale: 2}
  - {name: given, shape: parametric, x: "3*u - 1.5", y: "0.3*sin(6*u)*cos(5*v)", z: "3*v - 1.5", resolution: 24,
     normals: given, normal: ["-1.8*cos(6*u)*cos(5*v)", "3", "1.5*sin(6*u)*sin(5*v)"], material: porcelain,
     position: [3.5, -2, 0]}
  - {name: bare, shape: parametric, x: "cos(2*pi*u)", y: "v", z: "sin(2*pi*u)", v: [-1, 1], resolution: [24, 4],
     normals: none, material: red, position: [0, -3, -2]}
lights:
  - {name: key, ambient: [0.1, 0.1, 0.1], position: [5, 8, 10]}
"""),  # noqa: E501
    Case("animated", "a spin about a tilted axis and a light moving on its orbit, at "
         "t = 1.5 s", text="""
title: animated
""" + EGG_LIGHTS + """
objects:
  - name: spinner
    spin: {axis: [1, 1, 1], speed: 30}
    children:
      - {name: egg, shape: egg, resolution: 64, material: porcelain, position: [0, -5, 0]}
lights:
  - {name: moving, color: [1, 1, 0], ambient: [0.1, 0.1, 0.1], attenuation: {constant: 1, linear: 0.05},
     orbit: {radius: 12, azimuth: 30, elevation: 20, speed: {azimuth: 40, elevation: 10}}}
""", time=1.5),  # noqa: E501
    Case("preset", "lighting.preset: fixed-function (shininess 200 limited to 128), a "
         "disabled light", path=SCENES / "two_lights.yaml",
         overrides=("lighting={preset: fixed-function}", "materials.white_shiny.shininess=200",
                    "lights.yellow.enabled=false")),  # fmt: skip
    Case("mesh", "a mesh from an OBJ file (angle-weighted normals), fitted", text="""
title: a mesh
camera: {eye: [0, 2, 6], fov_y: 50}
""" + EGG_LIGHTS + """
objects:
  - {name: gem, shape: mesh, file: octahedron.obj, normals: angle_weighted, fit: 1.8, material: porcelain,
     rotation: {axis: [1, 1, 0], angle: 25}}
lights:
  - {name: key, ambient: [0.1, 0.1, 0.1], position: [3, 5, 6]}
""", files={"octahedron.obj": OCTAHEDRON}),  # noqa: E501
)


def all_cases() -> tuple[Case, ...]:
    """Every shipped scene, then `CASES`."""
    shipped = tuple(Case(p.stem, "shipped", path=p) for p in sorted(SCENES.glob("*.yaml")))
    return shipped + CASES


def measure(case: Case, language: str, display: str, folder: Path, size: int = SIZE):
    """The `Agreement` of `case`'s program in `language` (c or py), drawn on `display`."""
    from tools import program_agreement as agreement

    scene = case.scene_file(folder)
    overrides = [*case.overrides, f"window.size=[{size}, {size}]"]
    source = folder / f"{case.name}.{language}"
    agreement.export(scene, source, overrides)
    command = agreement.build(source)
    frame = agreement.snapshot(command, folder / f"{case.name}.{language}.ppm", display,
                               case.time)  # fmt: skip
    return agreement.compare(frame, agreement.reference_scene(scene, overrides), case.time or 0.0)


def window_shot(output: Path, scene: Path = SCENES / "two_lights.yaml", size: int = 400) -> None:
    """The C program of `scene` in its window on a virtual screen, grabbed into `output`
    (through the project's atomic writer)."""
    import subprocess

    from PIL import Image

    from eggscene.commands.common import write_atomically
    from eggscene.config.loader import load_scene
    from tools import program_agreement as agreement
    from tools import xscreen

    server, display = xscreen.start_xvfb("800x600x24")
    try:
        with tempfile.TemporaryDirectory(prefix="eggscene-shot-") as tmp:
            source = Path(tmp) / "lab.c"
            agreement.export(scene, source, [f"window.size=[{size}, {size}]"])
            process = subprocess.Popen(agreement.build(source), env=xscreen.display_env(display))
            try:
                title = load_scene(scene).title
                box = xscreen.geometry(display, xscreen.find_window(display, title))
                image = xscreen.wait_for_grab(lambda: xscreen.grab(display, box),
                                              lambda im: im.max() > 50, 20)  # fmt: skip
            finally:
                process.kill()
                process.wait()
    finally:
        xscreen.stop(server)
    if image is None:
        raise RuntimeError("the program's window showed nothing")
    picture = Image.fromarray(image.astype("uint8"))
    write_atomically(str(output), lambda f: picture.save(f, format="PNG"))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tools.export_agreement",
                                     description=__doc__.split("\n\n")[0])  # fmt: skip
    parser.add_argument("names", nargs="*", metavar="NAME", help="only these scenes / cases")
    parser.add_argument("--size", type=int, default=SIZE, help=f"window side (default {SIZE})")
    parser.add_argument("--language", choices=LANGUAGES, action="append",
                        help="c or py (default: both)")  # fmt: skip
    parser.add_argument("--shot", type=Path, metavar="OUT.png",
                        help="grab the C program of scenes/two_lights.yaml in its window")
    args = parser.parse_args(argv)
    if args.shot is not None:
        window_shot(args.shot)
        print(f"{args.shot}: the C program's window")
        return 0
    from eggscene.gl import headless

    headless.select_headless()
    from tools import xscreen

    cases = [c for c in all_cases() if not args.names or c.name in args.names]
    languages = args.language or list(LANGUAGES)
    server, display = xscreen.start_xvfb(f"{max(640, args.size)}x{max(480, args.size)}x24")
    status = 0
    print("| scene | what | interior pixels | "
          + " | ".join(f".{lang}: within 1 level, worst" for lang in languages) + " |")
    print("|---|---|---:|" + "---:|" * len(languages))
    try:
        with tempfile.TemporaryDirectory(prefix="eggscene-agreement-") as tmp:
            for case in cases:
                pixels, cells = 0, []
                for language in languages:
                    started = time.monotonic()
                    folder = Path(tmp) / f"{case.name}-{language}"
                    folder.mkdir()
                    try:
                        a = measure(case, language, display, folder, args.size)
                    except Exception as error:  # report it and go on with the others
                        cells.append(f"failed: {str(error).splitlines()[0]}")
                        status = 1
                        continue
                    status |= 0 if a.meets_goal else 1
                    pixels = a.pixels
                    cells.append(f"{100 * a.within_one:.2f} %, {a.worst}")
                    print(f"  {case.name}.{language}: {time.monotonic() - started:.1f} s",
                          file=sys.stderr)  # fmt: skip
                print(f"| {case.name} | {case.what} | {pixels} | {' | '.join(cells)} |",
                      flush=True)  # fmt: skip
    finally:
        xscreen.stop(server)
    return status


if __name__ == "__main__":
    sys.exit(main())
