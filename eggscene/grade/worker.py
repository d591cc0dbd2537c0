"""One file graded in a process of its own (`python -m eggscene.grade.worker FILE`), run by
`grade.runner` with a time and a memory limit: what a hostile file does to the driver (loop
for ever, crash it) ends this process only. Prints the result as one JSON object; with
--pictures DIR writes the scenes' images there as .npy for the report."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from eggscene.files import Unreadable
from eggscene.grade.grader import Result, grade_text, read_function


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="eggscene.grade.worker")
    parser.add_argument("file")
    parser.add_argument("--name", help="the file's name in messages (default: FILE)")
    parser.add_argument("--model", choices=("phong", "blinn"), default="phong")
    parser.add_argument("--pictures", type=Path)
    args = parser.parse_args(argv)
    name = args.name or args.file
    start = time.monotonic()
    try:
        text = read_function(args.file)
    except Unreadable as error:
        result = Result(name, error=f"{name}: {error.message}")
    else:
        result = grade_text(Path(name).name, text, args.model, pictures=args.pictures is not None)
        result.file = name
    if args.pictures is not None:
        for scene, images in result.pictures.items():
            for who, image in images.items():
                np.save(args.pictures / f"{scene}.{who}.npy", image)
    out = result.to_json()
    out["seconds"] = round(time.monotonic() - start, 3)
    json.dump(out, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main())
