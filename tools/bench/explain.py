"""Explaining one pixel, against a GPU frame and the CPU reference's frame."""

from __future__ import annotations

from tools.bench.figures import SCENES, Result, measure


def bench_explain(quick: bool) -> list[Result]:
    """`eggscene explain`'s work for one pixel (rasterise on the CPU, the terms at that
    fragment), against a GPU frame of the same scene and size drawn and read back, and
    against the CPU reference's whole frame."""
    from eggscene import load_scene
    from eggscene.cpu import reference
    from eggscene.cpu.explain import explain
    from eggscene.gl import headless

    size = (800, 800)
    runs = 3 if quick else 15
    results = []
    target = headless.Offscreen(size)
    for name in ("two_lights", "teapot"):
        scene = load_scene(SCENES / f"{name}.yaml")
        renderer = headless.shared_renderer(scene)

        def frame(renderer=renderer) -> None:
            target.draw(renderer)
            target.read()

        def one_pixel(scene=scene) -> None:
            explain(scene, [(size[0] // 2, size[1] // 2)], size)

        ours = measure(one_pixel, runs, warmup=1)
        results.append(
            Result(
                "explain",
                f"{name} 800x800, one pixel: vs GPU frame",
                ours,
                "GPU frame drawn + read back",
                measure(frame, runs, warmup=3),
            )
        )
        cpu = measure(lambda scene=scene: reference.render_frame(scene, size), runs, warmup=1)
        results.append(
            Result(
                "explain",
                f"{name} 800x800, one pixel: vs CPU reference frame",
                ours,
                "reference.render_frame, the whole image",
                cpu,
            )
        )
    target.close()
    return results
