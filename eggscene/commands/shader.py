"""`eggscene shader SCENE`: print the GLSL program the scene gets (no GL needed)."""

from __future__ import annotations

import argparse
import sys

from eggscene.commands.common import add_scene_argument, load_or_report
from eggscene.shading.assemble import assemble
from eggscene.shading.diagnostics import preprocess
from eggscene.shading.program import ProgramKey, ShaderError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_scene_argument(parser)
    parser.add_argument(
        "--stage",
        choices=("vertex", "geometry", "fragment", "all"),
        default="all",
        help="which stage to print (default all: vertex, fragment, and geometry for flat "
        "shading)",
    )
    parser.add_argument(
        "--preprocessed",
        action="store_true",
        help="leave out the lines that the scene's #defines disable, as the compiler does",
    )


def run(args: argparse.Namespace) -> int:
    scene = load_or_report(args.scene, args.overrides)
    if scene is None:
        return 1
    key = ProgramKey.for_scene(scene)
    stages = key.stages if args.stage == "all" else (args.stage,)
    if stages[0] not in key.stages:
        print(
            f"the {key.shading} shading program has no {stages[0]} stage "
            "(only flat shading has a geometry stage)",
            file=sys.stderr,
        )
        return 1
    print(f"// {key}")
    for stage in stages:
        try:
            source = assemble(key, stage)
        except ShaderError as error:
            print(error)
            return 1
        text = preprocess(source.text) if args.preprocessed else source.text
        print(f"// ---- {stage} shader ----")
        print(text)
    return 0
