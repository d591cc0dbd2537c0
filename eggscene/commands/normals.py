"""`eggscene normals SCENE`: are the normals each object draws right? (`eggscene.normals`)

Every grid vertex and some random points of each object: the angle of its drawn normal to the
exact one, NaN, zero and inward normals counted as failures, the worst points listed; the
exit status 0 when every object passes, 1 when one does not, 2 for a usage error or a scene
that does not load. `--plot` draws the error as a heat map on each surface (the exercise's
Fig. 3 against Fig. 4: `normals: given` formulas that point inward show at once).
"""

from __future__ import annotations

import argparse
import json
import sys

from eggscene.commands.common import (
    add_set_argument,
    load_or_report,
    shown,
    strict_json,
    write_atomically,
)
from eggscene.commands.progress import Bar
from eggscene.commands.table import fmt, table

PROG = "eggscene normals"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from eggscene.normals.check import RANDOM_POINTS

    parser.add_argument("scene", help="a scene file (YAML, see docs/scene-format.md)")
    add_set_argument(parser)
    parser.add_argument(
        "--random", type=_count, default=RANDOM_POINTS, metavar="N",
        help=f"random points per object, besides every grid vertex (default {RANDOM_POINTS})",
    )  # fmt: skip
    parser.add_argument("--seed", type=int, default=0, help="of the random points (default 0)")
    parser.add_argument(
        "--json", metavar="FILE", nargs="?", const="-", default=None,
        help="write the results as JSON to FILE ('-' or no FILE: stdout, instead of the text)",
    )  # fmt: skip
    parser.add_argument(
        "--plot", metavar="OUT.png", default=None,
        help="draw each object coloured by its normals' error into OUT.png",
    )  # fmt: skip
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def _count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 0, not {text!r}")
    return value


def run(args: argparse.Namespace) -> int:
    from eggscene.normals import check

    scene = load_or_report(args.scene, args.overrides)
    if scene is None:
        return 2
    bar = Bar(PROG, len(scene.draw_items()), quiet=args.quiet)
    checks = check.check_scene(scene, args.random, args.seed, step=bar.step)
    seconds = bar.done()
    data = check.report(checks)
    if args.json is not None:
        text = json.dumps(strict_json(data), indent=2, allow_nan=False) + "\n"
        if args.json == "-":
            sys.stdout.write(text)
        elif _write(args.json, lambda f: f.write(text.encode())):
            return 1
    if args.json != "-":
        print(f"Normals of {shown(args.scene)}: the angle of each drawn normal to the exact "
              f"one; every grid vertex and {args.random} random points per object "
              f"({seconds:.1f} s).")  # fmt: skip
        print_report(data)
    if args.plot:
        from eggscene.normals.plot import plot

        if _write(args.plot, lambda f: plot(checks, f)):
            return 1
        print(f"{shown(args.plot)}: the error of each object's normals")
    return 0 if data["ok"] else 1


def _write(path: str, write: object) -> bool:
    """Write `path` atomically; True (after one line on stderr) when it failed."""
    try:
        write_atomically(path, write)
    except OSError as error:
        print(f"{PROG}: cannot write {shown(path)}: {error.strerror or error}", file=sys.stderr)
        return True
    return False




def print_report(data: dict) -> None:
    """Each object's line, its worst points and failures, and the verdict."""
    for o in data["objects"]:
        f = o["failures"]
        print(f"\n{o['name']} ({o['kind']}, normals: {o['normals']}): {o['points']} points, "
              f"angle median {fmt(o['median'])} max {fmt(o['max'])} rad "
              f"(tolerance {fmt(o['tolerance'])}); "
              f"NaN {f['nan']}, zero {f['zero']}, inward {f['inward']}")  # fmt: skip
        for method, m in o["methods"].items():
            if m:
                print(f"  positions alone, {method}: median {fmt(m['median'])} "
                      f"max {fmt(m['max'])} rad")  # fmt: skip
        rows = [[w["at"], w["angle"], w["tolerance"]] for w in o["worst"]]
        if rows:
            print(table(["worst points", "angle (rad)", "tolerance"], rows))
        for kind, where in o["failed_at"].items():
            print(f"  {kind}, e.g. at: " + "; ".join(where))
        verdict = "ok" if o["ok"] else "FAIL"
        why = []
        if f["nan"] or f["zero"] or f["inward"]:
            why.append(f"{f['nan'] + f['zero'] + f['inward']} NaN, zero or inward normals")
        if o["over_tolerance"]:
            why.append(f"{o['over_tolerance']} points beyond the tolerance")
        print(f"  {verdict}" + (": " + ", ".join(why) if why else ""))
    print(
        "\nOK: every object's normals are within tolerance"
        if data["ok"]
        else "\nFAIL: " + ", ".join(o["name"] for o in data["objects"] if not o["ok"])
    )
