"""Whether a change left every picture byte-for-byte as it was: each shipped scene and a scene
per option, drawn headless by this checkout and by an earlier commit, compared exactly.

    python -m tools.same_pixels COMMIT [--size 300] [--time 0.7]

The earlier commit is checked out into a temporary git worktree and drawn in a process of its
own (its own `eggscene` first on the path), so the two programs never share a module. Prints
one line per case; exits 1 when any picture differs. For refactors that promise "pixels must
not change" (the gallery's tests allow half a level; this allows none).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

CASES: dict[str, tuple[str, tuple[str, ...]]] = {
    **{p.stem: (p.name, ()) for p in sorted((ROOT / "scenes").glob("*.yaml"))},
    "gouraud": ("two_lights.yaml", ("lighting.shading=gouraud",)),
    "flat": ("two_lights.yaml", ("lighting.shading=flat",)),
    "blinn, infinite viewer": ("two_lights.yaml", ("lighting.model=blinn",
                                                   "lighting.viewer=infinite")),
    "fixed-function preset": ("teapot.yaml", ("lighting.preset=fixed-function",)),
    "emission": ("teapot.yaml", ("materials.white.emission=[0.15, 0.3, 0]",)),
    "two-sided, inside": ("two_lights.yaml", ("lighting.two_sided=true", "camera.eye=[0, -1, 2.5]",
                                              "camera.target=[0, 0.5, -3]", "camera.near=0.1")),
    "srgb, exposure": ("two_lights.yaml", ("output.encoding=srgb", "output.exposure=0.5")),
}
"""Name: (scene in scenes/, overrides)."""

_DRAW = """
import sys, json, numpy as np
import pyglet
pyglet.options["headless"] = True
import eggscene
from eggscene.config.loader import load_scene
root, out, size, time = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
for i, (scene, sets) in enumerate(json.loads(sys.argv[5])):
    picture = eggscene.render(load_scene(f"{root}/scenes/{scene}", sets), (size, size), time=time)
    np.save(f"{out}/{i}.npy", picture)
"""


def draw(checkout: Path, out: Path, size: int, time: float) -> None:
    """Every case drawn by the eggscene of `checkout`, as `out`/i.npy."""
    import json

    env = {**os.environ, "PYTHONPATH": str(checkout)}
    cases = json.dumps([[scene, list(sets)] for scene, sets in CASES.values()])
    subprocess.run([sys.executable, "-c", _DRAW, str(checkout), str(out), str(size), str(time),
                    cases], check=True, env=env, cwd=checkout)  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tools.same_pixels")
    parser.add_argument("commit", help="the commit to compare with, e.g. main~3")
    parser.add_argument("--size", type=int, default=300)
    parser.add_argument("--time", type=float, default=0.7, help="animation time, seconds")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        tmp_path = Path(tmp)
        old, new, then = tmp_path / "old", tmp_path / "new", tmp_path / "checkout"
        old.mkdir()
        new.mkdir()
        subprocess.run(["git", "worktree", "add", "-q", "--detach", str(then), args.commit],
                       check=True, cwd=ROOT)  # fmt: skip
        try:
            draw(then, old, args.size, args.time)
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(then)], cwd=ROOT)
        draw(ROOT, new, args.size, args.time)
        differing = 0
        for i, name in enumerate(CASES):
            a, b = np.load(old / f"{i}.npy"), np.load(new / f"{i}.npy")
            if np.array_equal(a, b):
                print(f"{name:<28} identical")
                continue
            differing += 1
            changed = (a != b).any(axis=-1).sum()
            worst = np.abs(a.astype(int) - b.astype(int)).max()
            print(f"{name:<28} {changed} pixels differ, by up to {worst} levels")
    print(f"{len(CASES) - differing} of {len(CASES)} pictures identical to {args.commit}'s "
          f"({args.size}x{args.size}, t = {args.time:g} s)")  # fmt: skip
    return 1 if differing else 0


if __name__ == "__main__":
    sys.exit(main())
