"""`eggscene shader SCENE`: print the GLSL program the scene gets (no GL needed)."""

from __future__ import annotations

import argparse

from eggscene.commands.common import add_scene_argument, load_or_report
from eggscene.program import ProgramKey, ShaderError, assemble, preprocess


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_scene_argument(parser)
    parser.add_argument(
        "--stage",
        choices=("vertex", "fragment", "both"),
        default="both",
        help="which stage to print (default both)",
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
    stages = ("vertex", "fragment") if args.stage == "both" else (args.stage,)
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
