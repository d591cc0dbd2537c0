"""Live reload: from writing a changed scene file to the new scene drawn."""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

from tools.bench.figures import SCENES, Result, measure, timing_of


def bench_reload(quick: bool) -> list[Result]:
    """Time from writing a changed scene file to the new scene drawn and read back, through
    the app's reloader (which polls every 0.25 s: that interval bounds the latency). The
    baseline is the same work without the file: load, set the scene, draw and read back."""
    from eggscene import load_scene
    from eggscene.app.reload import SceneReloader
    from eggscene.gl import headless

    runs = 3 if quick else 10
    text = (SCENES / "two_lights.yaml").read_text()
    target = headless.Offscreen((800, 800))
    samples = []
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "scene.yaml"
        path.write_text(text)
        reloader = SceneReloader(path, load_scene(path))
        renderer = headless.shared_renderer(reloader.scene)
        for i in range(runs):
            colour = "[1, 0, 0]" if i % 2 == 0 else "[1, 1, 0]"
            start = time.perf_counter()
            path.write_text(text.replace("color: [1, 1, 0]", f"color: {colour}"))
            while (event := reloader.poll()) is None:
                time.sleep(0.005)
            renderer.set_scene(event.scene)
            target.draw(renderer)
            target.read()
            samples.append(time.perf_counter() - start)

        def direct() -> None:
            renderer.set_scene(load_scene(path))
            target.draw(renderer)
            target.read()

        work = measure(direct, runs)
    target.close()
    median = statistics.median(samples)
    return [
        Result(
            "reload",
            "file written -> new scene drawn (0.25 s polling)",
            timing_of(samples),
            "load + set_scene + draw + read back, no file watching",
            work,
            goal="within about half a second",
            met=median <= 0.5,
        )
    ]
