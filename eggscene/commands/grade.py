"""`eggscene grade FILE.glsl... [--json] [--gradescope OUT.json] [--report DIR] [--model M]`:
grade students' `light_term` files (`lighting.function`) against the CPU reference, each in a
process of its own with a time limit (`eggscene.grade.runner`), naming each mistake;
`--template` prints a starter file, `--autograder DIR` writes a Gradescope autograder."""

from __future__ import annotations

import argparse
import json
import os
import sys

from eggscene.files import same_file, write_atomically
from eggscene.grade import gradescope
from eggscene.grade.runner import TIME_LIMIT, grade_files
from eggscene.grade.template import template


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("files", nargs="*", metavar="FILE.glsl",
                        help="students' light_term files, each graded on its own")
    parser.add_argument("--template", action="store_true",
                        help="print a starter light_term file, its signature documented")
    parser.add_argument("--json", action="store_true",
                        help="print a JSON list, one object per file: file, passed, score "
                        "(0..100), findings (mistake, message, scene, light, pixel, expected, "
                        "got), error")
    parser.add_argument("--gradescope", metavar="OUT.json",
                        help="write Gradescope's results.json: the score and one test per "
                        "mistake class")
    parser.add_argument("--report", metavar="DIR",
                        help="write an HTML page per file into DIR: the student's picture, "
                        "the reference's, their difference and Fig. 2 at each finding")
    parser.add_argument("--model", choices=("phong", "blinn"), default="phong",
                        help="the specular model graded (default phong: (R.V)^n)")
    parser.add_argument("--autograder", metavar="DIR",
                        help="write a Gradescope autograder (setup.sh, run_autograder) into "
                        "DIR and exit")
    parser.add_argument("--inside", metavar="DIR",
                        help="grade only files that are in DIR once links are followed (the "
                        "autograder's submission folder); any other is reported, not read")
    parser.add_argument("--time-limit", type=float, default=TIME_LIMIT, metavar="S",
                        help=f"seconds each file may take (default {TIME_LIMIT:g})")


def _write_text(path: str, text: str) -> None:
    write_atomically(path, lambda f: f.write(text.encode("utf-8")))


def run(args: argparse.Namespace) -> int:
    """0 when every file passes, 1 when any fails or does not compile, 2 on usage errors."""
    if args.template:
        sys.stdout.write(template())
        return 0
    if args.autograder:
        os.makedirs(args.autograder, exist_ok=True)
        for name, text, mode in gradescope.autograder_files(args.model):
            path = os.path.join(args.autograder, name)
            _write_text(path, text)
            os.chmod(path, mode)
        print(f"wrote {args.autograder}: setup.sh, run_autograder (zip the two, not the folder)")
        return 0
    if not args.files:
        print("eggscene grade: give FILE.glsl files to grade, or --template", file=sys.stderr)
        return 2
    for output in (args.gradescope,):
        if output and any(same_file(output, f) for f in args.files):
            print(f"eggscene grade: {output} is one of the files to grade", file=sys.stderr)
            return 2
    if not args.time_limit > 0:
        print("eggscene grade: --time-limit must be above 0", file=sys.stderr)
        return 2
    results, pictures = [], {}
    for graded in grade_files(args.files, args.model, pictures=bool(args.report),
                              time_limit=args.time_limit, inside=args.inside):
        results.append(graded.result)
        pictures[graded.result["file"]] = graded.pictures
        if not args.json:
            print(summary(graded.result))
    if args.json:
        json.dump([{k: v for k, v in r.items() if k != "seconds"} for r in results],
                  sys.stdout, indent=1)
        print()
    if args.gradescope:
        _write_text(args.gradescope, json.dumps(gradescope.results(results), indent=1) + "\n")
    if args.report:
        from eggscene.commands.grade_report import write_report

        write_report(args.report, results, pictures, args.model)
    return 0 if all(r["passed"] for r in results) else 1


def summary(result: dict) -> str:
    """A file's result as text: a head line, then a line per finding."""
    if result["error"]:
        return f"{result['file']}: does not grade (score 0)\n  {result['error']}".replace(
            "\n", "\n  ").replace("\n    ", "\n  ", 1)
    if result["passed"]:
        return f"{result['file']}: passed (score 100)"
    lines = [f"{result['file']}: {len(result['findings'])} mistake"
             f"{'s' if len(result['findings']) > 1 else ''} (score {result['score']})"]
    for f in result["findings"]:
        x, y = f["pixel"]
        lines.append(f"  {f['mistake']}: {f['message']}")
        lines.append(f"    scene {f['scene']}, light {f['light']}, pixel {x},{y}: expected "
                     f"{tuple(f['expected'])}, got {tuple(f['got'])}")
    return "\n".join(lines)
