"""Benchmarks: each figure the median of repeated runs after a warm-up, with its spread, as a
ratio to a baseline measured in the same run.

    python -m tools.bench            # the full run (a few minutes on 2 cores)
    python -m tools.bench --quick    # a short version (what the tests run)
    python -m tools.bench --json results.json
    python -m tools.bench --scaling  # also frame time against resolution, lights, image size

Sections: headless frames (against an empty frame, a lit pyrender and the practical limit, a
minimal moderngl Phong renderer, at 1, 2, 4 and 8 lights: see tools/peers), the NaN guards'
cost (the shipped and the WIDE_RANGE program against the unguarded formula in the same
renderer, alternating frame by frame), mesh
building (egg and teapot against per-vertex Python loops, the egg also against a cos/sin
floor), interaction (1000 drag events through the app's own window, headless, with every
buffer upload counted), start-up (cold processes), the window (a cold `eggscene run` until
its first frame is on an Xvfb screen, against a bare pyglet window's), live reload,
explaining one pixel (against a GPU frame and the CPU reference's frame), a batch of
scenes (2 jobs against 1), the exported page (a drag in headless Chromium against the
window's drag frame in the same run, every WebGL upload, compile and read-back counted) and
loading hostile scenes (20,000 objects, 3,000 near-miss names, against a tenth of each;
the red team's nested formula against half its levels, a formula over the budget refused
at 2048 against the same at 64).
Timings are wall clock; no figure here is a pass/fail test, the goals are printed beside
them. The machine, the versions, the GL renderer and the commit are
printed at the top.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

from tools.bench.batch import bench_batch
from tools.bench.explain import bench_explain
from tools.bench.figures import Result
from tools.bench.frames import bench_frames
from tools.bench.guards import bench_guards
from tools.bench.interaction import bench_interaction
from tools.bench.loading import bench_loading
from tools.bench.machine import machine
from tools.bench.mesh import bench_meshes
from tools.bench.page import bench_page
from tools.bench.reload import bench_reload
from tools.bench.report import format_table, ms, to_json
from tools.bench.scaling import bench_scaling, format_scaling
from tools.bench.startup import bench_startup
from tools.bench.window import bench_window
from tools.web_browser import BrowserUnavailable
from tools.xscreen import XScreenError

SECTIONS = {
    "frames": bench_frames,
    "guards": bench_guards,
    "mesh": bench_meshes,
    "interaction": bench_interaction,
    "startup": bench_startup,
    "window": bench_window,
    "reload": bench_reload,
    "explain": bench_explain,
    "batch": bench_batch,
    "page": bench_page,
    "loading": bench_loading,
}
GL_SECTIONS = {"frames", "guards", "interaction", "reload", "explain", "page"}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m tools.bench",
        description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--quick", action="store_true", help="a short run (fewer repeats)")
    parser.add_argument(
        "--json",
        metavar="FILE",
        nargs="?",
        const="-",
        help="write the results as JSON to FILE ('-' or no FILE: stdout, instead of the table)",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress on stderr")
    parser.add_argument(
        "--only",
        action="append",
        choices=sorted(SECTIONS),
        help="run only these sections (repeatable)",
    )
    parser.add_argument(
        "--pyrender-python",
        default=sys.executable,
        metavar="PYTHON",
        help="the interpreter that has pyrender (its pins clash with the test "
        "extra, so it may live in a venv of its own); default: this one",
    )
    parser.add_argument(
        "--moderngl-python",
        default=sys.executable,
        metavar="PYTHON",
        help="the interpreter that has moderngl, for the practical-limit peer (the Makefile's "
        ".venv-moderngl); default: this one",
    )
    parser.add_argument(
        "--scaling",
        action="store_true",
        help="also the scaling tables: frame time against egg resolution, lights and image "
        "size, for eggscene and the installed peers (off by default: minutes)",
    )
    parser.add_argument(
        "--images",
        metavar="DIR",
        type=Path,
        help="save each peer's last frame beside ours in DIR (NAME-eggscene.png, NAME-PEER.png)",
    )
    args = parser.parse_args(argv)
    # Every program compiled afresh, in this process and the peers' (which inherit it): a
    # warm shader cache would make the cold-process figures depend on earlier runs.
    os.environ["MESA_SHADER_CACHE_DISABLE"] = "true"
    # Cold processes as a user's are: with Python's bytecode cache. Where it is off
    # (PYTHONDONTWRITEBYTECODE, as on this project's machine) every process compiles some 50
    # modules from source again, about 45 ms of a cold render; the warm-up run writes it.
    bytecode = os.environ.pop("PYTHONDONTWRITEBYTECODE", None)
    info = machine()
    info["bytecode_cache"] = "on" + (" (PYTHONDONTWRITEBYTECODE unset for the run)"
                                     if bytecode else "")  # fmt: skip
    gl_ok = not info["gl_renderer"].startswith("unavailable")
    results: list[Result] = []
    skipped: dict[str, str] = {}
    for name in args.only or list(SECTIONS):
        if name in GL_SECTIONS and not gl_ok:
            skipped[name] = info["gl_renderer"]
            continue
        if not args.quiet:
            print(f"bench: {name} ...", file=sys.stderr, flush=True)
        started = time.perf_counter()
        if name == "frames":
            section = bench_frames(args.quick, args.pyrender_python, args.moderngl_python,
                                   args.images)  # fmt: skip
        else:
            try:
                section = SECTIONS[name](args.quick)
            except XScreenError as error:  # the window section, without Xvfb or xdotool
                skipped[name] = str(error)
                continue
            except BrowserUnavailable as error:  # the page section, without Chromium
                skipped[name] = str(error)
                continue
        results += section
        if not args.quiet:
            for r in section:
                ratio = f", {r.ratio:.3g}x its baseline" if r.ratio is not None else ""
                print(f"bench:   {r.name}: {ms(r.timing.median).strip()}{ratio}", file=sys.stderr)
            print(f"bench: {name} done in {time.perf_counter() - started:.1f} s", file=sys.stderr)
    if args.scaling and gl_ok:
        if not args.quiet:
            print("bench: scaling ...", file=sys.stderr, flush=True)
        results += bench_scaling(args.quick, args.pyrender_python, args.moderngl_python)
    elif args.scaling:
        skipped["scaling"] = info["gl_renderer"]
    info["load_average_at_end"] = " ".join(f"{x:.2f}" for x in os.getloadavg())
    document = json.dumps(to_json(info, results, skipped), indent=2)
    if args.json == "-":
        print(document)
    else:
        print(format_table(info, results, skipped))
        if args.scaling:
            print(format_scaling(results))
        if args.json:
            Path(args.json).write_text(document)
    return 0
